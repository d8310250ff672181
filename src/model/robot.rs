//! Serde-friendly descriptions of a cell's robot and of a motion's path, as a user posts them,
//! and the models they build. Validation errors name the offending field inside the
//! description (`links[2].body.inertia`), for the HTTP layer to prefix.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::builtin::{BuiltinRobot, puma560, rx90_axis1};
use super::dynamics::{AxisModel, Friction, IndependentAxes, JointLimits, RobotDynamics};
use super::error::ModelError;
use super::path::{GeometricPath, LinearPath};
use super::serial_arm::{RigidBody, SerialArm, SerialArmSpec};
use super::spline_path::{KnotSpacing, SplineEnds, SplinePath};
use super::urdf::UrdfOptions;

/// A robot model, in one of the kinds cycletune accepts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum RobotSpec {
    /// Decoupled axes with the dynamics of eq. (8), no gravity.
    IndependentAxes {
        /// The axes.
        axes: Vec<AxisModel>,
    },
    /// Serial arm from Denavit–Hartenberg parameters.
    SerialArm(SerialArmSpec),
    /// Serial arm from a URDF document.
    Urdf {
        /// The URDF XML text.
        urdf: String,
        /// What the URDF does not say (gravity, rotors, acceleration limits, payload).
        #[serde(default)]
        options: UrdfOptions,
    },
    /// One of the built-in models.
    Builtin {
        /// Which one.
        model: BuiltinRobot,
        /// Payload on the flange (serial arms only).
        #[serde(default)]
        payload: Option<RigidBody>,
    },
}

impl RobotSpec {
    /// Builds and validates the model.
    pub fn build(&self) -> Result<Robot, ModelError> {
        match self {
            Self::IndependentAxes { axes } => {
                Ok(Robot::IndependentAxes(IndependentAxes::new(axes.clone())?))
            }
            Self::SerialArm(spec) => Ok(Robot::SerialArm(SerialArm::new(spec)?)),
            Self::Urdf { urdf, options } => {
                Ok(Robot::SerialArm(SerialArm::from_urdf(urdf, options)?))
            }
            Self::Builtin { model, payload } => {
                let mut robot = match model {
                    BuiltinRobot::Rx90Axis1 => Robot::IndependentAxes(rx90_axis1()),
                    BuiltinRobot::Puma560 => Robot::SerialArm(puma560()),
                };
                robot.set_payload(*payload)?;
                Ok(robot)
            }
        }
    }
}

/// A built robot model of any kind.
#[derive(Debug, Clone, PartialEq)]
// A cell holds one robot; boxing the arm would only add an indirection to every dynamics call.
#[allow(clippy::large_enum_variant)]
pub enum Robot {
    /// Decoupled axes (eq. 8).
    IndependentAxes(IndependentAxes),
    /// Serial arm (eq. 23).
    SerialArm(SerialArm),
}

impl Robot {
    /// Limits of each joint.
    pub fn limits(&self) -> Vec<JointLimits> {
        match self {
            Self::IndependentAxes(r) => r.axis_models().iter().map(|a| a.limits.clone()).collect(),
            Self::SerialArm(r) => r.limits().to_vec(),
        }
    }

    /// Sets the payload on the flange; only serial arms carry one.
    pub fn set_payload(&mut self, payload: Option<RigidBody>) -> Result<(), ModelError> {
        match self {
            Self::SerialArm(arm) => arm.set_payload(payload),
            Self::IndependentAxes(_) if payload.is_some() => Err(ModelError::Invalid {
                field: "payload".into(),
                reason: "independent axes carry no payload: put its inertia in the axis inertia"
                    .into(),
            }),
            Self::IndependentAxes(_) => Ok(()),
        }
    }
}

impl RobotDynamics for Robot {
    fn axes(&self) -> usize {
        match self {
            Self::IndependentAxes(r) => r.axes(),
            Self::SerialArm(r) => r.axes(),
        }
    }

    fn rigid_torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        with_gravity: bool,
    ) -> DVector<f64> {
        match self {
            Self::IndependentAxes(r) => r.rigid_torque(q, qd, qdd, with_gravity),
            Self::SerialArm(r) => r.rigid_torque(q, qd, qdd, with_gravity),
        }
    }

    fn path_torques(
        &self,
        q: &DVector<f64>,
        tangent: &DVector<f64>,
        curvature: &DVector<f64>,
    ) -> [DVector<f64>; 3] {
        match self {
            Self::IndependentAxes(r) => r.path_torques(q, tangent, curvature),
            Self::SerialArm(r) => r.path_torques(q, tangent, curvature),
        }
    }

    fn friction(&self) -> &Friction {
        match self {
            Self::IndependentAxes(r) => r.friction(),
            Self::SerialArm(r) => r.friction(),
        }
    }
}

/// A geometric path in joint space, as a user posts it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum PathSpec {
    /// Straight line between two configurations [rad].
    Linear {
        /// Start configuration [rad].
        start: Vec<f64>,
        /// End configuration [rad].
        end: Vec<f64>,
    },
    /// C² cubic spline through waypoints [rad].
    Spline {
        /// Waypoints, first = start, last = end [rad].
        waypoints: Vec<Vec<f64>>,
        /// Knot placement; chord length by default.
        #[serde(default)]
        knots: KnotSpacing,
        /// End conditions; natural by default.
        #[serde(default)]
        ends: SplineEnds,
    },
}

impl PathSpec {
    /// Builds and validates the path.
    pub fn build(&self) -> Result<SpecPath, ModelError> {
        match self {
            Self::Linear { start, end } => Ok(SpecPath::Linear(LinearPath::new(
                DVector::from_column_slice(start),
                DVector::from_column_slice(end),
            )?)),
            Self::Spline {
                waypoints,
                knots,
                ends,
            } => Ok(SpecPath::Spline(SplinePath::new(waypoints, *knots, ends)?)),
        }
    }
}

/// A built path of any kind.
#[derive(Debug, Clone, PartialEq)]
pub enum SpecPath {
    /// Straight line.
    Linear(LinearPath),
    /// Cubic spline through waypoints.
    Spline(SplinePath),
}

impl GeometricPath for SpecPath {
    fn axes(&self) -> usize {
        match self {
            Self::Linear(p) => p.axes(),
            Self::Spline(p) => p.axes(),
        }
    }

    fn position(&self, s: f64) -> DVector<f64> {
        match self {
            Self::Linear(p) => p.position(s),
            Self::Spline(p) => p.position(s),
        }
    }

    fn first_derivative(&self, s: f64) -> DVector<f64> {
        match self {
            Self::Linear(p) => p.first_derivative(s),
            Self::Spline(p) => p.first_derivative(s),
        }
    }

    fn second_derivative(&self, s: f64) -> DVector<f64> {
        match self {
            Self::Linear(p) => p.second_derivative(s),
            Self::Spline(p) => p.second_derivative(s),
        }
    }
}
