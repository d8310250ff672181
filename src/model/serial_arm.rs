//! Serial arms of revolute joints: inverse dynamics Γ = M(q)q̈ + N(q, q̇)q̇ + G(q) + H(q̇) (eq. 23)
//! by the recursive Newton–Euler algorithm.
//!
//! A chain of n links; link i carries a frame F_i and is moved by joint i, a revolute joint
//! about a unit axis z_i through a point p_i. Inputs are q, q̇, q̈ ∈ ℝⁿ [rad, rad/s, rad/s²]; the
//! output is the joint torque Γ ∈ ℝⁿ [N·m]. Each link has a mass m_i [kg], a centre of mass c_i
//! [m] and an inertia tensor I_i about c_i [kg·m²], both in F_i. A motor of rotor inertia J_m
//! [kg·m²] behind a gear of ratio G adds J_m·G²·q̈_i to joint i (the rotor's gyroscopic coupling
//! is neglected, as in Corke's Robotics Toolbox). Friction is viscous F_v·q̇ plus Coulomb
//! F_s·sign(q̇), on the joint side.
//!
//! Kinematics come from Denavit–Hartenberg parameters in either convention
//! ([`DhConvention::Standard`]: F_{i-1}→F_i = Rz(θ)·Tz(d)·Tx(a)·Rx(α), joint i turns about
//! z_{i-1}; [`DhConvention::Modified`] (Craig): Rx(α)·Tx(a)·Rz(θ)·Tz(d), joint i turns about z_i),
//! or from a URDF chain. Both become the same internal form: F_i = F_{i-1}·pre_i·Rot(axis_i,
//! q_i + offset_i)·post_i.
//!
//! The recursion runs in base coordinates: velocities and accelerations outwards from the base
//! (gravity enters as a base acceleration −g), forces and moments inwards from the flange
//! (Luh, Walker, Paul 1980; Siciliano et al., *Robotics*, §7.5).

use nalgebra::{DVector, Isometry3, Matrix3, Point3, SymmetricEigen, Translation3, Unit, Vector3};
use serde::{Deserialize, Serialize};

use super::dynamics::{Friction, JointLimits, RobotDynamics};
use super::error::{ModelError, finite, non_negative};

/// Relative tolerance on the triangle inequality of principal moments, to accept thin rods and
/// flat plates exactly at the limit (e.g. I_zz = I_xx + I_yy) despite rounding.
const TRIANGLE_TOLERANCE: f64 = 1e-9;

/// Standard gravity [m/s²].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Which Denavit–Hartenberg convention the link parameters follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum DhConvention {
    /// Distal (Denavit–Hartenberg 1955, Paul, Corke's `Link`): Rz(θ)·Tz(d)·Tx(a)·Rx(α).
    #[default]
    Standard,
    /// Proximal (Craig 1986): Rx(α_{i-1})·Tx(a_{i-1})·Rz(θ_i)·Tz(d_i).
    Modified,
}

/// Inertia tensor about the centre of mass, in the link frame [kg·m²]; symmetric by construction.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Inertia {
    /// I_xx [kg·m²].
    pub ixx: f64,
    /// I_yy [kg·m²].
    pub iyy: f64,
    /// I_zz [kg·m²].
    pub izz: f64,
    /// I_xy [kg·m²].
    #[serde(default)]
    pub ixy: f64,
    /// I_xz [kg·m²].
    #[serde(default)]
    pub ixz: f64,
    /// I_yz [kg·m²].
    #[serde(default)]
    pub iyz: f64,
}

impl Inertia {
    /// Diagonal tensor with principal moments along the frame axes [kg·m²].
    pub fn diagonal(ixx: f64, iyy: f64, izz: f64) -> Self {
        Self {
            ixx,
            iyy,
            izz,
            ..Self::default()
        }
    }

    /// The tensor as a symmetric 3×3 matrix [kg·m²].
    pub fn matrix(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.ixx, self.ixy, self.ixz, self.ixy, self.iyy, self.iyz, self.ixz, self.iyz,
            self.izz,
        )
    }

    fn from_matrix(m: &Matrix3<f64>) -> Self {
        // Average the off-diagonal pairs so that rounding in R·I·Rᵀ cannot break symmetry.
        Self {
            ixx: m[(0, 0)],
            iyy: m[(1, 1)],
            izz: m[(2, 2)],
            ixy: 0.5 * (m[(0, 1)] + m[(1, 0)]),
            ixz: 0.5 * (m[(0, 2)] + m[(2, 0)]),
            iyz: 0.5 * (m[(1, 2)] + m[(2, 1)]),
        }
    }

    /// Checks physical consistency: all zero (point mass), or positive definite with principal
    /// moments obeying the triangle inequality I₁ ≤ I₂ + I₃.
    pub fn validate(&self, field: &str) -> Result<(), ModelError> {
        for (name, v) in [
            ("ixx", self.ixx),
            ("iyy", self.iyy),
            ("izz", self.izz),
            ("ixy", self.ixy),
            ("ixz", self.ixz),
            ("iyz", self.iyz),
        ] {
            finite(format!("{field}.{name}"), v)?;
        }
        let m = self.matrix();
        if m.iter().all(|v| *v == 0.0) {
            return Ok(());
        }
        let moments = SymmetricEigen::new(m).eigenvalues;
        let smallest = moments.min();
        if smallest <= 0.0 {
            return Err(ModelError::Invalid {
                field: field.to_string(),
                reason: format!(
                    "inertia tensor must be positive definite, its smallest principal moment is {smallest}"
                ),
            });
        }
        let sum: f64 = moments.sum();
        for k in 0..3 {
            // I_k ≤ I_other1 + I_other2  ⇔  2·I_k ≤ trace.
            if 2.0 * moments[k] > sum * (1.0 + TRIANGLE_TOLERANCE) {
                return Err(ModelError::Invalid {
                    field: field.to_string(),
                    reason: format!(
                        "principal moments {:.6e}, {:.6e}, {:.6e} violate the triangle inequality: no real body has them",
                        moments[0], moments[1], moments[2]
                    ),
                });
            }
        }
        Ok(())
    }
}

/// A rigid body attached to a link frame: a link itself or a payload on the flange.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct RigidBody {
    /// Mass [kg].
    pub mass: f64,
    /// Centre of mass in the link (or flange) frame [m].
    pub center_of_mass: [f64; 3],
    /// Inertia tensor about the centre of mass, in the link (or flange) frame [kg·m²].
    pub inertia: Inertia,
}

impl RigidBody {
    /// Checks mass ≥ 0, a finite centre of mass and a physically consistent inertia tensor.
    pub fn validate(&self, prefix: &str) -> Result<(), ModelError> {
        non_negative(format!("{prefix}.mass"), self.mass)?;
        for (k, v) in self.center_of_mass.iter().enumerate() {
            finite(format!("{prefix}.center_of_mass[{k}]"), *v)?;
        }
        self.inertia.validate(&format!("{prefix}.inertia"))
    }

    fn com(&self) -> Vector3<f64> {
        Vector3::from(self.center_of_mass)
    }

    /// The same body seen from a frame in which its own frame sits at `pose`.
    pub(crate) fn transformed(&self, pose: &Isometry3<f64>) -> Self {
        let rot = pose.rotation.to_rotation_matrix();
        let com = pose * Point3::from(self.com());
        Self {
            mass: self.mass,
            center_of_mass: [com.x, com.y, com.z],
            inertia: Inertia::from_matrix(
                &(rot.matrix() * self.inertia.matrix() * rot.matrix().transpose()),
            ),
        }
    }

    /// The single body equivalent to `self` and `other` rigidly joined (parallel-axis theorem).
    pub(crate) fn combined(&self, other: &Self) -> Self {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return Self {
                mass: 0.0,
                center_of_mass: [0.0; 3],
                inertia: Inertia::from_matrix(&(self.inertia.matrix() + other.inertia.matrix())),
            };
        }
        let com = (self.com() * self.mass + other.com() * other.mass) / mass;
        let shift = |m: f64, d: Vector3<f64>| {
            (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * m
        };
        let inertia = self.inertia.matrix()
            + shift(self.mass, self.com() - com)
            + other.inertia.matrix()
            + shift(other.mass, other.com() - com);
        Self {
            mass,
            center_of_mass: [com.x, com.y, com.z],
            inertia: Inertia::from_matrix(&inertia),
        }
    }
}

/// One link of a Denavit–Hartenberg arm with its joint, motor and friction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DhLink {
    /// Link length a [m].
    pub a: f64,
    /// Link twist α [rad].
    pub alpha: f64,
    /// Link offset d [m].
    pub d: f64,
    /// Joint angle offset: θ = q + offset [rad].
    #[serde(default)]
    pub offset: f64,
    /// Mass, centre of mass and inertia of the link, in its DH frame.
    pub body: RigidBody,
    /// Rotor inertia of the motor, motor side [kg·m²].
    #[serde(default)]
    pub rotor_inertia: f64,
    /// Gear ratio G = motor speed / joint speed; the joint sees J_m·G² [-].
    #[serde(default = "unit_ratio")]
    pub gear_ratio: f64,
    /// Viscous friction, joint side [N·m·s/rad].
    #[serde(default)]
    pub viscous: f64,
    /// Coulomb friction, joint side [N·m].
    #[serde(default)]
    pub coulomb: f64,
    /// Position, velocity, acceleration and torque limits of the joint.
    pub limits: JointLimits,
}

fn unit_ratio() -> f64 {
    1.0
}

fn standard_gravity() -> [f64; 3] {
    [0.0, 0.0, -STANDARD_GRAVITY]
}

/// Serde-friendly description of a serial arm from Denavit–Hartenberg parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SerialArmSpec {
    /// DH convention of `links`.
    #[serde(default)]
    pub convention: DhConvention,
    /// Gravity vector in the base frame [m/s²]; (0, 0, −9.80665) by default (z up).
    #[serde(default = "standard_gravity")]
    pub gravity: [f64; 3],
    /// Links from the base to the flange.
    pub links: Vec<DhLink>,
    /// Payload on the flange (last link frame), if any.
    #[serde(default)]
    pub payload: Option<RigidBody>,
}

/// One moving link in the internal form F_i = F_{i-1}·pre·Rot(axis, q + offset)·post.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ChainJoint {
    pub(crate) pre: Isometry3<f64>,
    pub(crate) axis: Unit<Vector3<f64>>,
    pub(crate) offset: f64,
    pub(crate) post: Isometry3<f64>,
    pub(crate) body: RigidBody,
    /// J_m·G² [kg·m²].
    pub(crate) reflected_inertia: f64,
}

/// Where link i is at configuration q: its joint axis and its frame, in base coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct LinkPose {
    /// A point on the axis of joint i [m].
    pub axis_point: Vector3<f64>,
    /// Unit direction of the axis of joint i [-].
    pub axis: Vector3<f64>,
    /// Pose of the link frame F_i in the base frame.
    pub frame: Isometry3<f64>,
}

/// A serial arm of revolute joints with rigid links, motors and friction.
#[derive(Debug, Clone, PartialEq)]
pub struct SerialArm {
    joints: Vec<ChainJoint>,
    /// Body of the last link without payload, kept so that the payload can be changed.
    bare_last_body: RigidBody,
    payload: Option<RigidBody>,
    gravity: Vector3<f64>,
    friction: Friction,
    limits: Vec<JointLimits>,
}

impl SerialArm {
    /// Builds an arm from DH parameters; rejects invalid links naming them (`links[2].body.mass`).
    pub fn new(spec: &SerialArmSpec) -> Result<Self, ModelError> {
        if spec.links.is_empty() {
            return Err(ModelError::Invalid {
                field: "links".into(),
                reason: "at least one link is needed".into(),
            });
        }
        let mut joints = Vec::with_capacity(spec.links.len());
        let mut viscous = Vec::new();
        let mut coulomb = Vec::new();
        let mut limits = Vec::new();
        for (i, link) in spec.links.iter().enumerate() {
            let prefix = format!("links[{i}]");
            finite(format!("{prefix}.a"), link.a)?;
            finite(format!("{prefix}.alpha"), link.alpha)?;
            finite(format!("{prefix}.d"), link.d)?;
            finite(format!("{prefix}.offset"), link.offset)?;
            link.body.validate(&format!("{prefix}.body"))?;
            let reflected = motor_inertia(&prefix, link.rotor_inertia, link.gear_ratio)?;
            non_negative(format!("{prefix}.viscous"), link.viscous)?;
            non_negative(format!("{prefix}.coulomb"), link.coulomb)?;
            link.limits.validate(&format!("{prefix}.limits"))?;
            let twist = Isometry3::rotation(Vector3::x() * link.alpha);
            let (pre, post) = match spec.convention {
                DhConvention::Standard => (
                    Isometry3::from_parts(Translation3::new(0.0, 0.0, link.d), Default::default()),
                    Isometry3::from_parts(Translation3::new(link.a, 0.0, 0.0), Default::default())
                        * twist,
                ),
                DhConvention::Modified => (
                    twist
                        * Isometry3::from_parts(
                            Translation3::new(link.a, 0.0, link.d),
                            Default::default(),
                        ),
                    Isometry3::identity(),
                ),
            };
            joints.push(ChainJoint {
                pre,
                axis: Vector3::z_axis(),
                offset: link.offset,
                post,
                body: link.body,
                reflected_inertia: reflected,
            });
            viscous.push(link.viscous);
            coulomb.push(link.coulomb);
            limits.push(link.limits.clone());
        }
        Self::from_chain(joints, spec.gravity, viscous, coulomb, limits, spec.payload)
    }

    pub(crate) fn from_chain(
        joints: Vec<ChainJoint>,
        gravity: [f64; 3],
        viscous: Vec<f64>,
        coulomb: Vec<f64>,
        limits: Vec<JointLimits>,
        payload: Option<RigidBody>,
    ) -> Result<Self, ModelError> {
        for (k, g) in gravity.iter().enumerate() {
            finite(format!("gravity[{k}]"), *g)?;
        }
        let n = joints.len();
        let bare_last_body = joints[n - 1].body;
        let mut arm = Self {
            joints,
            bare_last_body,
            payload: None,
            gravity: Vector3::from(gravity),
            friction: Friction {
                viscous: DVector::from_vec(viscous),
                coulomb: DVector::from_vec(coulomb),
            },
            limits,
        };
        arm.set_payload(payload)?;
        Ok(arm)
    }

    /// Sets or removes the payload on the flange (the last link frame); rejects an invalid one.
    pub fn set_payload(&mut self, payload: Option<RigidBody>) -> Result<(), ModelError> {
        if let Some(p) = &payload {
            p.validate("payload")?;
        }
        let last = self.joints.len() - 1;
        self.joints[last].body = match &payload {
            Some(p) => self.bare_last_body.combined(p),
            None => self.bare_last_body,
        };
        self.payload = payload;
        Ok(())
    }

    /// The same arm carrying `payload` on its flange.
    pub fn with_payload(mut self, payload: Option<RigidBody>) -> Result<Self, ModelError> {
        self.set_payload(payload)?;
        Ok(self)
    }

    /// The payload currently on the flange.
    pub fn payload(&self) -> Option<&RigidBody> {
        self.payload.as_ref()
    }

    /// Gravity vector in the base frame [m/s²].
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// Limits of each joint.
    pub fn limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// Rigid body of each link in its own frame, payload merged into the last one.
    pub fn bodies(&self) -> Vec<RigidBody> {
        self.joints.iter().map(|j| j.body).collect()
    }

    /// Rotor inertia seen at each joint, J_m·G² [kg·m²].
    pub fn reflected_rotor_inertia(&self) -> Vec<f64> {
        self.joints.iter().map(|j| j.reflected_inertia).collect()
    }

    /// Forward kinematics: joint axes and link frames at configuration `q` [rad].
    pub fn link_poses(&self, q: &DVector<f64>) -> Vec<LinkPose> {
        let mut frame = Isometry3::identity();
        self.joints
            .iter()
            .enumerate()
            .map(|(i, joint)| {
                let joint_frame = frame * joint.pre;
                let axis = joint_frame.rotation * joint.axis.into_inner();
                let axis_point = joint_frame.translation.vector;
                frame = joint_frame
                    * Isometry3::rotation(joint.axis.into_inner() * (q[i] + joint.offset))
                    * joint.post;
                LinkPose {
                    axis_point,
                    axis,
                    frame,
                }
            })
            .collect()
    }
}

/// J_m·G² after checking both.
fn motor_inertia(prefix: &str, rotor_inertia: f64, gear_ratio: f64) -> Result<f64, ModelError> {
    non_negative(format!("{prefix}.rotor_inertia"), rotor_inertia)?;
    if !gear_ratio.is_finite() || gear_ratio == 0.0 {
        return Err(ModelError::OutOfRange {
            field: format!("{prefix}.gear_ratio"),
            value: gear_ratio,
            requirement: "must be finite and non-zero",
        });
    }
    Ok(rotor_inertia * gear_ratio * gear_ratio)
}

/// Links held on the stack by the inverse dynamics; longer chains use the heap.
const INLINE_LINKS: usize = 8;

/// Runs `f` on `n` default values, on the stack when `n` ≤ [`INLINE_LINKS`]: the inverse
/// dynamics runs thousands of times per verified profile, and its per-link scratch must not
/// cost an allocation each time.
fn with_scratch<T: Copy + Default, R>(n: usize, f: impl FnOnce(&mut [T]) -> R) -> R {
    if n <= INLINE_LINKS {
        let mut inline = [T::default(); INLINE_LINKS];
        f(&mut inline[..n])
    } else {
        f(&mut vec![T::default(); n])
    }
}

/// What the passes of the recursion share at one configuration: link i's joint axis z_i, a
/// point p_i on it, its centre of mass relative to p_i and its inertia tensor, in base
/// coordinates.
#[derive(Debug, Clone, Copy, Default)]
struct LinkGeometry {
    axis_point: Vector3<f64>,
    axis: Vector3<f64>,
    com_offset: Vector3<f64>,
    inertia: Matrix3<f64>,
}

/// Force on the centre of mass and moment about it of one link, from the outward pass.
#[derive(Debug, Clone, Copy, Default)]
struct LinkLoad {
    force: Vector3<f64>,
    moment: Vector3<f64>,
}

impl SerialArm {
    /// Fills `out` with the geometry of every link at `q`: the forward kinematics of
    /// [`SerialArm::link_poses`], operation for operation, without its vector.
    fn geometry(&self, q: &[f64], out: &mut [LinkGeometry]) {
        let mut frame = Isometry3::identity();
        for (i, (joint, link)) in self.joints.iter().zip(out.iter_mut()).enumerate() {
            let joint_frame = frame * joint.pre;
            let axis = joint_frame.rotation * joint.axis.into_inner();
            let axis_point = joint_frame.translation.vector;
            frame = joint_frame
                * Isometry3::rotation(joint.axis.into_inner() * (q[i] + joint.offset))
                * joint.post;
            let rot = frame.rotation.to_rotation_matrix();
            let com = frame * Point3::from(joint.body.com());
            *link = LinkGeometry {
                axis_point,
                axis,
                com_offset: com.coords - axis_point,
                inertia: rot.matrix() * joint.body.inertia.matrix() * rot.matrix().transpose(),
            };
        }
    }

    /// Newton–Euler recursion on precomputed `geometry`: writes M(q)q̈ + N(q, q̇)q̇ (+ G(q)) to
    /// `torque`.
    fn recursion(
        &self,
        geometry: &[LinkGeometry],
        qd: &[f64],
        qdd: &[f64],
        with_gravity: bool,
        torque: &mut [f64],
    ) {
        let n = geometry.len();
        with_scratch(n, |loads: &mut [LinkLoad]| {
            // Outward pass. The base does not move; gravity is a fictitious upward acceleration
            // of the base, so every inertial force below includes the weight.
            let mut omega = Vector3::zeros();
            let mut omega_dot = Vector3::zeros();
            let mut point_accel = if with_gravity {
                -self.gravity
            } else {
                Vector3::zeros()
            };
            let mut previous_point = geometry[0].axis_point;
            for (i, ((joint, link), load)) in self
                .joints
                .iter()
                .zip(geometry)
                .zip(loads.iter_mut())
                .enumerate()
            {
                // p_i is fixed in link i-1 (and in link i), so it moves with link i-1.
                let r = link.axis_point - previous_point;
                point_accel += omega_dot.cross(&r) + omega.cross(&omega.cross(&r));
                let z = link.axis;
                omega_dot += z * qdd[i] + omega.cross(&(z * qd[i]));
                omega += z * qd[i];
                let rc = link.com_offset;
                let com_accel = point_accel + omega_dot.cross(&rc) + omega.cross(&omega.cross(&rc));
                let inertia = link.inertia;
                *load = LinkLoad {
                    force: com_accel * joint.body.mass,
                    moment: inertia * omega_dot + omega.cross(&(inertia * omega)),
                };
                previous_point = link.axis_point;
            }
            // Inward pass: force f and moment n (about p_i) that link i-1 exerts on link i.
            let mut force = Vector3::zeros();
            let mut moment = Vector3::zeros();
            let mut next_point = geometry[n - 1].axis_point;
            for i in (0..n).rev() {
                let link = &geometry[i];
                let p = link.axis_point;
                moment = loads[i].moment
                    + link.com_offset.cross(&loads[i].force)
                    + moment
                    + (next_point - p).cross(&force);
                force += loads[i].force;
                next_point = p;
                torque[i] = link.axis.dot(&moment) + self.joints[i].reflected_inertia * qdd[i];
            }
        });
    }
}

impl RobotDynamics for SerialArm {
    fn axes(&self) -> usize {
        self.joints.len()
    }

    fn rigid_torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        with_gravity: bool,
    ) -> DVector<f64> {
        let n = self.joints.len();
        let mut torque = DVector::zeros(n);
        with_scratch(n, |geometry: &mut [LinkGeometry]| {
            self.geometry(q.as_slice(), geometry);
            self.recursion(
                geometry,
                qd.as_slice(),
                qdd.as_slice(),
                with_gravity,
                torque.as_mut_slice(),
            );
        });
        torque
    }

    fn path_torques(
        &self,
        q: &DVector<f64>,
        tangent: &DVector<f64>,
        curvature: &DVector<f64>,
    ) -> [DVector<f64>; 3] {
        // The three recursions of the default share one forward kinematics here: the same
        // values to the bit as three `rigid_torque` calls, at about a third of the kinematics.
        let n = self.joints.len();
        let mut out = [DVector::zeros(n), DVector::zeros(n), DVector::zeros(n)];
        with_scratch(n, |geometry: &mut [LinkGeometry]| {
            self.geometry(q.as_slice(), geometry);
            with_scratch(n, |zero: &mut [f64]| {
                let [inertia, quadratic, gravity] = &mut out;
                let (tangent, curvature) = (tangent.as_slice(), curvature.as_slice());
                self.recursion(geometry, zero, tangent, false, inertia.as_mut_slice());
                self.recursion(
                    geometry,
                    tangent,
                    curvature,
                    false,
                    quadratic.as_mut_slice(),
                );
                self.recursion(geometry, zero, zero, true, gravity.as_mut_slice());
            });
        });
        out
    }

    fn friction(&self) -> &Friction {
        &self.friction
    }
}
