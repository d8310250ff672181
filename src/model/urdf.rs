//! Serial arms from URDF robot descriptions.
//!
//! The URDF must describe one unbranched chain from a root link to a tip: revolute and
//! continuous joints move, fixed joints weld their child link to its parent (its inertia is
//! merged by the parallel-axis theorem); prismatic, floating, planar and spherical joints are
//! rejected. Each moving link frame is F_i = F_{i-1}·(fixed transforms)·origin_i·Rot(axis_i, q_i),
//! as the URDF specification defines it; the inertial block (origin xyz/rpy, mass, inertia about
//! the centre of mass) is expressed in that frame. Joint `<dynamics damping friction>` become
//! the viscous and Coulomb friction; `<limit lower upper effort velocity>` the joint limits.
//! Bodies before the first moving joint are fixed to the base and do not contribute.

use std::collections::HashMap;

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::dynamics::JointLimits;
use super::error::{ModelError, finite, non_negative};
use super::serial_arm::{ChainJoint, Inertia, RigidBody, STANDARD_GRAVITY, SerialArm};

/// Position range given to continuous joints, which have no position limit [rad].
pub const CONTINUOUS_JOINT_RANGE: f64 = 1.0e3;

/// What a URDF does not say about a robot and cycletune needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UrdfOptions {
    /// Gravity vector in the root link frame [m/s²].
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 3],
    /// Rotor inertia per moving joint, motor side [kg·m²]; empty means none.
    #[serde(default)]
    pub rotor_inertia: Vec<f64>,
    /// Gear ratio per moving joint [-]; empty means 1.
    #[serde(default)]
    pub gear_ratio: Vec<f64>,
    /// Acceleration limit for joints whose URDF gives none [rad/s²].
    #[serde(default)]
    pub default_acceleration: Option<f64>,
    /// Acceleration limit per moving joint, as the controller's data sheet gives them
    /// [rad/s²]; when set, one per moving joint, and it wins over the URDF and
    /// `default_acceleration`. Empty means those.
    #[serde(default)]
    pub acceleration: Vec<f64>,
    /// Deceleration limit per moving joint, for controllers that brake at another rate than
    /// they speed up [rad/s²]; when set, one per moving joint. Empty means the acceleration
    /// limits cap braking too.
    #[serde(default)]
    pub deceleration: Vec<f64>,
    /// Payload on the flange, in the frame of the tip link (the last link of the chain, past
    /// any fixed flange or tool links).
    #[serde(default)]
    pub payload: Option<RigidBody>,
}

fn default_gravity() -> [f64; 3] {
    [0.0, 0.0, -STANDARD_GRAVITY]
}

impl Default for UrdfOptions {
    fn default() -> Self {
        Self {
            gravity: default_gravity(),
            rotor_inertia: Vec::new(),
            gear_ratio: Vec::new(),
            default_acceleration: None,
            acceleration: Vec::new(),
            deceleration: Vec::new(),
            payload: None,
        }
    }
}

fn pose_isometry(pose: &urdf_rs::Pose) -> Isometry3<f64> {
    // URDF rpy are fixed-axis roll, pitch, yaw: R = Rz(yaw)·Ry(pitch)·Rx(roll).
    Isometry3::from_parts(
        Translation3::new(pose.xyz[0], pose.xyz[1], pose.xyz[2]),
        UnitQuaternion::from_euler_angles(pose.rpy[0], pose.rpy[1], pose.rpy[2]),
    )
}

fn check_pose(field: &str, pose: &urdf_rs::Pose) -> Result<(), ModelError> {
    for k in 0..3 {
        finite(format!("{field}.xyz[{k}]"), pose.xyz[k])?;
        finite(format!("{field}.rpy[{k}]"), pose.rpy[k])?;
    }
    Ok(())
}

fn link_body(link: &urdf_rs::Link) -> Result<RigidBody, ModelError> {
    let field = format!("links[{}].inertial", link.name);
    let inertial = &link.inertial;
    check_pose(&format!("{field}.origin"), &inertial.origin)?;
    let i = &inertial.inertia;
    let at_origin = RigidBody {
        mass: inertial.mass.value,
        center_of_mass: [0.0; 3],
        inertia: Inertia {
            ixx: i.ixx,
            iyy: i.iyy,
            izz: i.izz,
            ixy: i.ixy,
            ixz: i.ixz,
            iyz: i.iyz,
        },
    };
    at_origin.validate(&field)?;
    Ok(at_origin.transformed(&pose_isometry(&inertial.origin)))
}

impl SerialArm {
    /// Builds an arm from a URDF document; rejects loops, branches, missing links and
    /// unsupported joints, naming the joint or link (`joints[elbow].child`).
    pub fn from_urdf(xml: &str, options: &UrdfOptions) -> Result<Self, ModelError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| ModelError::Invalid {
            field: "urdf".into(),
            reason: format!("not a readable URDF document: {e}"),
        })?;
        let mut links: HashMap<&str, &urdf_rs::Link> = HashMap::new();
        for link in &robot.links {
            if links.insert(link.name.as_str(), link).is_some() {
                return Err(ModelError::Invalid {
                    field: format!("links[{}]", link.name),
                    reason: "two links have this name".into(),
                });
            }
        }
        if links.is_empty() {
            return Err(ModelError::Invalid {
                field: "links".into(),
                reason: "the URDF has no link".into(),
            });
        }
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        let mut child_joints: HashMap<&str, Vec<&urdf_rs::Joint>> = HashMap::new();
        for joint in &robot.joints {
            for (role, name) in [("parent", &joint.parent.link), ("child", &joint.child.link)] {
                if !links.contains_key(name.as_str()) {
                    return Err(ModelError::Invalid {
                        field: format!("joints[{}].{role}", joint.name),
                        reason: format!("names link '{name}', which the URDF does not define"),
                    });
                }
            }
            if joint.parent.link == joint.child.link {
                return Err(ModelError::Invalid {
                    field: format!("joints[{}].child", joint.name),
                    reason: "a joint cannot connect a link to itself (closed loop)".into(),
                });
            }
            if let Some(other) = parent_joint.insert(joint.child.link.as_str(), joint) {
                return Err(ModelError::Invalid {
                    field: format!("joints[{}].child", joint.name),
                    reason: format!(
                        "link '{}' is already the child of joint '{}': the joints form a closed loop",
                        joint.child.link, other.name
                    ),
                });
            }
            child_joints
                .entry(joint.parent.link.as_str())
                .or_default()
                .push(joint);
        }
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|name| !parent_joint.contains_key(name))
            .collect();
        let root = match roots.as_slice() {
            [root] => *root,
            [] => {
                return Err(ModelError::Invalid {
                    field: "joints".into(),
                    reason: "every link has a parent: the joints form a closed loop".into(),
                });
            }
            [first, second, ..] => {
                return Err(ModelError::Invalid {
                    field: format!("links[{second}]"),
                    reason: format!(
                        "links '{first}' and '{second}' both have no parent: the URDF is not one connected chain"
                    ),
                });
            }
        };

        let mut chain = Vec::new();
        let mut viscous = Vec::new();
        let mut coulomb = Vec::new();
        let mut limits = Vec::new();
        // Fixed transform from the current moving link frame (or the root) to the next joint.
        let mut pending = Isometry3::identity();
        let mut current = root;
        let mut visited = 1;
        loop {
            let joint = match child_joints.get(current).map(Vec::as_slice) {
                None | Some([]) => break,
                Some([joint]) => *joint,
                Some([first, second, ..]) => {
                    return Err(ModelError::Invalid {
                        field: format!("links[{current}]"),
                        reason: format!(
                            "link '{current}' has two child joints '{}' and '{}': only unbranched chains are supported",
                            first.name, second.name
                        ),
                    });
                }
            };
            visited += 1;
            let field = format!("joints[{}]", joint.name);
            check_pose(&format!("{field}.origin"), &joint.origin)?;
            let child = links[joint.child.link.as_str()];
            let origin = pose_isometry(&joint.origin);
            match joint.joint_type {
                urdf_rs::JointType::Fixed => {
                    let body = link_body(child)?;
                    pending *= origin;
                    if let Some(last) = chain.last_mut() {
                        let last: &mut ChainJoint = last;
                        last.body = last.body.combined(&body.transformed(&pending));
                    }
                }
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    let k = chain.len();
                    let axis =
                        Vector3::new(joint.axis.xyz[0], joint.axis.xyz[1], joint.axis.xyz[2]);
                    for c in 0..3 {
                        finite(format!("{field}.axis[{c}]"), axis[c])?;
                    }
                    let axis = nalgebra::Unit::try_new(axis, 1e-12).ok_or_else(|| {
                        ModelError::Invalid {
                            field: format!("{field}.axis"),
                            reason: "the joint axis must be a non-zero vector".into(),
                        }
                    })?;
                    let rotor = options.rotor_inertia.get(k).copied().unwrap_or(0.0);
                    let ratio = options.gear_ratio.get(k).copied().unwrap_or(1.0);
                    non_negative(format!("options.rotor_inertia[{k}]"), rotor)?;
                    if !ratio.is_finite() || ratio == 0.0 {
                        return Err(ModelError::OutOfRange {
                            field: format!("options.gear_ratio[{k}]"),
                            value: ratio,
                            requirement: "must be finite and non-zero",
                        });
                    }
                    let (damping, friction) = joint
                        .dynamics
                        .as_ref()
                        .map_or((0.0, 0.0), |d| (d.damping, d.friction));
                    non_negative(format!("{field}.dynamics.damping"), damping)?;
                    non_negative(format!("{field}.dynamics.friction"), friction)?;
                    let limit = &joint.limit;
                    let (lower, upper) = if joint.joint_type == urdf_rs::JointType::Continuous {
                        (-CONTINUOUS_JOINT_RANGE, CONTINUOUS_JOINT_RANGE)
                    } else {
                        (limit.lower, limit.upper)
                    };
                    let acceleration = if let Some(&a) = options.acceleration.get(k) {
                        if !(a.is_finite() && a > 0.0) {
                            return Err(ModelError::OutOfRange {
                                field: format!("options.acceleration[{k}]"),
                                value: a,
                                requirement: "must be finite and positive",
                            });
                        }
                        a
                    } else if !options.acceleration.is_empty() {
                        // A list shorter than the chain: it is refused below, once the chain's
                        // length is known; any valid value stands in until then.
                        1.0
                    } else if limit.acceleration.is_finite() && limit.acceleration > 0.0 {
                        limit.acceleration
                    } else {
                        options.default_acceleration.ok_or_else(|| ModelError::Invalid {
                            field: format!("{field}.limit.acceleration"),
                            reason: "the URDF gives no acceleration limit and options.default_acceleration is not set".into(),
                        })?
                    };
                    let deceleration = match options.deceleration.get(k) {
                        Some(&d) if !(d.is_finite() && d > 0.0) => {
                            return Err(ModelError::OutOfRange {
                                field: format!("options.deceleration[{k}]"),
                                value: d,
                                requirement: "must be finite and positive",
                            });
                        }
                        other => other.copied(),
                    };
                    let joint_limits = JointLimits {
                        position_min: lower,
                        position_max: upper,
                        velocity: limit.velocity,
                        acceleration,
                        deceleration,
                        torque: limit.effort,
                    };
                    joint_limits.validate(&format!("{field}.limit"))?;
                    chain.push(ChainJoint {
                        pre: pending * origin,
                        axis,
                        offset: 0.0,
                        post: Isometry3::identity(),
                        body: link_body(child)?,
                        reflected_inertia: rotor * ratio * ratio,
                    });
                    pending = Isometry3::identity();
                    viscous.push(damping);
                    coulomb.push(friction);
                    limits.push(joint_limits);
                }
                ref other => {
                    return Err(ModelError::Invalid {
                        field: format!("{field}.type"),
                        reason: format!(
                            "{other:?} joints are not supported: only revolute, continuous and fixed"
                        ),
                    });
                }
            }
            current = joint.child.link.as_str();
        }
        if visited < robot.links.len() {
            return Err(ModelError::Invalid {
                field: "joints".into(),
                reason: format!(
                    "only {visited} of {} links hang from root link '{root}': the others form a closed loop",
                    robot.links.len()
                ),
            });
        }
        if chain.is_empty() {
            return Err(ModelError::Invalid {
                field: "joints".into(),
                reason: "the URDF has no revolute or continuous joint".into(),
            });
        }
        if options.rotor_inertia.len() > chain.len() {
            return Err(ModelError::Shape {
                field: "options.rotor_inertia".into(),
                expected: chain.len(),
                actual: options.rotor_inertia.len(),
            });
        }
        if !options.acceleration.is_empty() && options.acceleration.len() != chain.len() {
            return Err(ModelError::Shape {
                field: "options.acceleration".into(),
                expected: chain.len(),
                actual: options.acceleration.len(),
            });
        }
        if !options.deceleration.is_empty() && options.deceleration.len() != chain.len() {
            return Err(ModelError::Shape {
                field: "options.deceleration".into(),
                expected: chain.len(),
                actual: options.deceleration.len(),
            });
        }
        if options.gear_ratio.len() > chain.len() {
            return Err(ModelError::Shape {
                field: "options.gear_ratio".into(),
                expected: chain.len(),
                actual: options.gear_ratio.len(),
            });
        }
        // `pending` now leads from the last moving link to the tip link, past the fixed flange
        // and tool links: the payload is given in the tip link's frame, as documented.
        let payload = options.payload.map(|body| body.transformed(&pending));
        SerialArm::from_chain(chain, options.gravity, viscous, coulomb, limits, payload)
    }
}
