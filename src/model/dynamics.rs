//! Robot dynamics Γ = M(q)q̈ + N(q, q̇)q̇ + G(q) + H(q̇) (eq. 23) and its reduction along a fixed
//! path to Γ = m(λ)λ̈ + c(λ)λ̇² + f(λ̇) + g(λ) (eq. 37).
//!
//! Friction H is per joint: viscous F_v·q̇ plus Coulomb F_s·sign(q̇), as in eq. (8). Along a path
//! with λ̇ ≥ 0, q̇ = Q'λ̇, so f(λ̇) = (F_v∘Q')λ̇ + F_s∘sign(Q') — linear in λ̇, which is what
//! eq. (39) uses.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::error::{ModelError, finite, non_negative, positive};
use super::path::GeometricPath;

/// Joint friction: viscous F_v [N·m·s/rad] and Coulomb F_s [N·m] per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Friction {
    /// Viscous coefficient per axis [N·m·s/rad].
    pub viscous: DVector<f64>,
    /// Coulomb friction per axis [N·m].
    pub coulomb: DVector<f64>,
}

impl Friction {
    /// Friction torque F_v·q̇ + F_s·sign(q̇) [N·m]; zero Coulomb term at rest.
    pub fn torque(&self, qd: &DVector<f64>) -> DVector<f64> {
        DVector::from_fn(qd.len(), |k, _| {
            self.viscous[k] * qd[k] + self.coulomb[k] * sign(qd[k])
        })
    }
}

/// Sign of a velocity, 0 at rest, used for Coulomb friction.
pub(crate) fn sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Inverse dynamics of a robot.
pub trait RobotDynamics: Send + Sync {
    /// Number of joints.
    fn axes(&self) -> usize;
    /// Rigid-body torque M(q)q̈ + N(q, q̇)q̇ + G(q) [N·m], with gravity only when `with_gravity`.
    fn rigid_torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        with_gravity: bool,
    ) -> DVector<f64>;
    /// Joint friction model.
    fn friction(&self) -> &Friction;
    /// Full joint torque of eq. (23) [N·m], friction included.
    fn torque(&self, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
        self.rigid_torque(q, qd, qdd, true) + self.friction().torque(qd)
    }
    /// The rigid-torque coefficients of eq. (37) at `q` along a path of tangent Q' and
    /// curvature Q'': [M Q', M Q'' + N(q, Q')Q', G(q)] [N·m]. Because N(q, q̇)q̇ is quadratic in
    /// q̇, three inverse-dynamics calls give them; a robot whose calls can share their
    /// kinematics overrides this with the same values.
    fn path_torques(
        &self,
        q: &DVector<f64>,
        tangent: &DVector<f64>,
        curvature: &DVector<f64>,
    ) -> [DVector<f64>; 3] {
        let zero = DVector::zeros(q.len());
        [
            self.rigid_torque(q, &zero, tangent, false),
            self.rigid_torque(q, tangent, curvature, false),
            self.rigid_torque(q, &zero, &zero, true),
        ]
    }
}

/// Forwards the dynamics of a shared or boxed robot, so that one model can serve many paths.
macro_rules! forward_robot_dynamics {
    ($($wrapper:ty),*) => {$(
        impl<T: RobotDynamics + ?Sized> RobotDynamics for $wrapper {
            fn axes(&self) -> usize {
                (**self).axes()
            }
            fn rigid_torque(
                &self,
                q: &DVector<f64>,
                qd: &DVector<f64>,
                qdd: &DVector<f64>,
                with_gravity: bool,
            ) -> DVector<f64> {
                (**self).rigid_torque(q, qd, qdd, with_gravity)
            }
            fn friction(&self) -> &Friction {
                (**self).friction()
            }
            fn torque(&self, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
                (**self).torque(q, qd, qdd)
            }
            fn path_torques(
                &self,
                q: &DVector<f64>,
                tangent: &DVector<f64>,
                curvature: &DVector<f64>,
            ) -> [DVector<f64>; 3] {
                (**self).path_torques(q, tangent, curvature)
            }
        }
    )*};
}

forward_robot_dynamics!(&T, Box<T>, std::sync::Arc<T>);

/// Coefficients of eq. (37) at one abscissa λ: Γ = m·λ̈ + c·λ̇² + viscous·λ̇ + coulomb + g for λ̇ > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct PathTerms {
    /// Q'(λ) [rad]; the joint velocity is Q'·λ̇.
    pub tangent: DVector<f64>,
    /// m(λ) = M(q)Q' [N·m].
    pub inertia: DVector<f64>,
    /// c(λ) = M(q)Q'' + N(q, Q')Q' [N·m].
    pub quadratic: DVector<f64>,
    /// F_v∘Q' [N·m·s].
    pub viscous: DVector<f64>,
    /// F_s∘sign(Q') [N·m].
    pub coulomb: DVector<f64>,
    /// g(λ) = G(Q(λ)) [N·m].
    pub gravity: DVector<f64>,
}

impl PathTerms {
    /// Joint torque for path speed λ̇ ≥ 0 and path acceleration λ̈, eq. (37) [N·m].
    pub fn torque(&self, speed: f64, accel: f64) -> DVector<f64> {
        let coulomb_on = if speed > 0.0 { 1.0 } else { 0.0 };
        &self.inertia * accel
            + &self.quadratic * (speed * speed)
            + &self.viscous * speed
            + &self.coulomb * coulomb_on
            + &self.gravity
    }
}

/// Anything that yields the coefficients of eq. (37) along a path.
pub trait PathDynamics: Send + Sync {
    /// Number of joints.
    fn axes(&self) -> usize;
    /// The path the dynamics are reduced along.
    fn path(&self) -> &dyn GeometricPath;
    /// Coefficients of eq. (37) at abscissa `s` ∈ [0, 1].
    fn terms(&self, s: f64) -> PathTerms;
}

/// Forwards path dynamics through references, boxes and shared pointers.
macro_rules! forward_path_dynamics {
    ($($wrapper:ty),*) => {$(
        impl<T: PathDynamics + ?Sized> PathDynamics for $wrapper {
            fn axes(&self) -> usize {
                (**self).axes()
            }
            fn path(&self) -> &dyn GeometricPath {
                (**self).path()
            }
            fn terms(&self, s: f64) -> PathTerms {
                (**self).terms(s)
            }
        }
    )*};
}

forward_path_dynamics!(&T, Box<T>, std::sync::Arc<T>);

/// A robot's dynamics reduced along a geometric path (eq. 37), from its inverse dynamics.
#[derive(Debug, Clone)]
pub struct ReducedPath<R, P> {
    robot: R,
    path: P,
}

impl<R: RobotDynamics, P: GeometricPath> ReducedPath<R, P> {
    /// Reduces `robot` along `path`; both must have the same number of joints.
    pub fn new(robot: R, path: P) -> Result<Self, ModelError> {
        super::error::shape("path", robot.axes(), path.axes())?;
        Ok(Self { robot, path })
    }

    /// The robot.
    pub fn robot(&self) -> &R {
        &self.robot
    }
}

impl<R: RobotDynamics, P: GeometricPath> PathDynamics for ReducedPath<R, P> {
    fn axes(&self) -> usize {
        self.robot.axes()
    }

    fn path(&self) -> &dyn GeometricPath {
        &self.path
    }

    fn terms(&self, s: f64) -> PathTerms {
        let n = self.robot.axes();
        let q = self.path.position(s);
        let tangent = self.path.first_derivative(s);
        let curvature = self.path.second_derivative(s);
        // With q̇ = Q'λ̇ and q̈ = Q''λ̇² + Q'λ̈ the rigid torque is M Q' λ̈ + (M Q'' + N(q,Q')Q') λ̇² + G.
        let [inertia, quadratic, gravity] = self.robot.path_torques(&q, &tangent, &curvature);
        let friction = self.robot.friction();
        let viscous = DVector::from_fn(n, |k, _| friction.viscous[k] * tangent[k]);
        let coulomb = DVector::from_fn(n, |k, _| friction.coulomb[k] * sign(tangent[k]));
        PathTerms {
            tangent,
            inertia,
            quadratic,
            viscous,
            coulomb,
            gravity,
        }
    }
}

/// Joint limits of one axis, as a robot controller states them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointLimits {
    /// Lowest joint position [rad].
    pub position_min: f64,
    /// Highest joint position [rad].
    pub position_max: f64,
    /// Largest joint speed [rad/s].
    pub velocity: f64,
    /// Largest joint acceleration [rad/s²]; it also caps braking when `deceleration` is unset.
    pub acceleration: f64,
    /// Largest joint deceleration, while the joint slows down (q̈·q̇ < 0) [rad/s²]; unset means
    /// `acceleration`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub deceleration: Option<f64>,
    /// Largest joint torque [N·m].
    pub torque: f64,
}

impl JointLimits {
    /// Checks the limits of one axis, naming fields under `prefix` (`axes[2]`).
    pub fn validate(&self, prefix: &str) -> Result<(), ModelError> {
        finite(format!("{prefix}.position_min"), self.position_min)?;
        finite(format!("{prefix}.position_max"), self.position_max)?;
        if self.position_max <= self.position_min {
            return Err(ModelError::Invalid {
                field: format!("{prefix}.position_max"),
                reason: format!(
                    "position_max {} must be greater than position_min {}",
                    self.position_max, self.position_min
                ),
            });
        }
        positive(format!("{prefix}.velocity"), self.velocity)?;
        positive(format!("{prefix}.acceleration"), self.acceleration)?;
        if let Some(deceleration) = self.deceleration {
            positive(format!("{prefix}.deceleration"), deceleration)?;
        }
        positive(format!("{prefix}.torque"), self.torque)
    }

    /// The limit on |q̈| while the joint slows down [rad/s²].
    pub fn braking(&self) -> f64 {
        self.deceleration.unwrap_or(self.acceleration)
    }

    /// The limit on |q̈| that holds whichever way the joint moves: the smaller of the
    /// acceleration and deceleration limits [rad/s²]. Generators whose constraints cannot tell
    /// speeding up from slowing down (the splines, the convex grid) enforce it.
    pub fn either_way(&self) -> f64 {
        self.acceleration.min(self.braking())
    }
}

/// One axis with the dynamics of eq. (8): Γ = J q̈ + F_v q̇ + F_s sign(q̇).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisModel {
    /// Inertia J seen at the joint, rotor through the gear included [kg·m²].
    pub inertia: f64,
    /// Viscous friction F_v [N·m·s/rad].
    pub viscous: f64,
    /// Coulomb friction F_s [N·m].
    pub coulomb: f64,
    /// Joint limits.
    pub limits: JointLimits,
}

impl AxisModel {
    /// Checks the axis, naming fields under `prefix` (`axes[2]`).
    pub fn validate(&self, prefix: &str) -> Result<(), ModelError> {
        positive(format!("{prefix}.inertia"), self.inertia)?;
        non_negative(format!("{prefix}.viscous"), self.viscous)?;
        non_negative(format!("{prefix}.coulomb"), self.coulomb)?;
        self.limits.validate(&format!("{prefix}.limits"))
    }
}

/// A robot made of decoupled axes, each with the dynamics of eq. (8) and no gravity
/// (horizontal axes, such as the paper's Rx90 axis 1 in flat configuration).
#[derive(Debug, Clone, PartialEq)]
pub struct IndependentAxes {
    axes: Vec<AxisModel>,
    friction: Friction,
}

impl IndependentAxes {
    /// Builds the robot; rejects an empty axis list and invalid axes.
    pub fn new(axes: Vec<AxisModel>) -> Result<Self, ModelError> {
        if axes.is_empty() {
            return Err(ModelError::Invalid {
                field: "axes".into(),
                reason: "at least one axis is needed".into(),
            });
        }
        for (k, axis) in axes.iter().enumerate() {
            axis.validate(&format!("axes[{k}]"))?;
        }
        let friction = Friction {
            viscous: DVector::from_iterator(axes.len(), axes.iter().map(|a| a.viscous)),
            coulomb: DVector::from_iterator(axes.len(), axes.iter().map(|a| a.coulomb)),
        };
        Ok(Self { axes, friction })
    }

    /// The axes.
    pub fn axis_models(&self) -> &[AxisModel] {
        &self.axes
    }
}

impl RobotDynamics for IndependentAxes {
    fn axes(&self) -> usize {
        self.axes.len()
    }

    fn rigid_torque(
        &self,
        _q: &DVector<f64>,
        _qd: &DVector<f64>,
        qdd: &DVector<f64>,
        _with_gravity: bool,
    ) -> DVector<f64> {
        DVector::from_fn(self.axes.len(), |k, _| self.axes[k].inertia * qdd[k])
    }

    fn path_torques(
        &self,
        _q: &DVector<f64>,
        tangent: &DVector<f64>,
        curvature: &DVector<f64>,
    ) -> [DVector<f64>; 3] {
        // The default's three calls without their zero vectors: independent axes have no
        // gravity and no coupling, so the rigid torque is J q̈ alone.
        let n = self.axes.len();
        [
            DVector::from_fn(n, |k, _| self.axes[k].inertia * tangent[k]),
            DVector::from_fn(n, |k, _| self.axes[k].inertia * curvature[k]),
            DVector::zeros(n),
        ]
    }

    fn friction(&self) -> &Friction {
        &self.friction
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::LinearPath;

    fn axis(inertia: f64, viscous: f64, coulomb: f64) -> AxisModel {
        AxisModel {
            inertia,
            viscous,
            coulomb,
            limits: JointLimits {
                position_min: -3.0,
                position_max: 3.0,
                velocity: 4.0,
                acceleration: 20.0,
                deceleration: None,
                torque: 300.0,
            },
        }
    }

    #[test]
    fn reduced_single_axis_matches_equation_8() {
        // Γ = J q̈ + F_v q̇ + F_s along q = -2.26 + 4.52 λ: q̇ = 4.52 λ̇, q̈ = 4.52 λ̈.
        let robot = IndependentAxes::new(vec![axis(2.0, 0.5, 3.0)]).unwrap();
        let path = LinearPath::new(
            DVector::from_vec(vec![-2.26]),
            DVector::from_vec(vec![2.26]),
        )
        .unwrap();
        let reduced = ReducedPath::new(robot, path).unwrap();
        let (speed, accel) = (0.3, -1.7);
        let got = reduced.terms(0.4).torque(speed, accel)[0];
        let expected = 2.0 * 4.52 * accel + 0.5 * 4.52 * speed + 3.0;
        assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
    }

    #[test]
    fn non_positive_inertia_is_rejected_by_name() {
        let err = IndependentAxes::new(vec![axis(1.0, 0.0, 0.0), axis(0.0, 0.0, 0.0)]).unwrap_err();
        assert_eq!(err.field(), "axes[1].inertia");
    }
}
