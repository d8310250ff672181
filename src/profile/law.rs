//! The profile value every generator returns: a time law λ(t) on [0, t_f] with λ(0) = 0,
//! λ(t_f) = 1, plus what it means along a path (eq. 30–32 and 37):
//! q = Q(λ), q̇ = Q'λ̇, q̈ = Q''λ̇² + Q'λ̈, Γ = mλ̈ + cλ̇² + f(λ̇) + g.
//!
//! The thermal integrals ∫Γ_k² dt and ∫q̇_k² dt of constraint (35) are computed by
//! Gauss–Legendre quadrature of order [`GAUSS_POINTS`] on every smooth piece of the law, each
//! piece cut into half of [`EVALUATION_PANELS`] panels, then doubling until two estimates agree
//! within [`THERMAL_INTEGRAL_TOLERANCE`], the finer one kept (at most [`MAX_EVALUATION_PANELS`]):
//! exact at the first comparison for the polynomial laws along a straight path with constant
//! dynamics, and controlled to ≤ 1e-8 relative where Γ² oscillates (a payload off a continuous
//! joint's axis turning many times). Peaks and the joint-limit checks are maxima of the law on each smooth piece, its
//! one-sided ends included, Coulomb friction on while moving (`peaks.rs`); boundary conditions,
//! monotone progress and positions are checked on [`DENSE_SAMPLES`] points per piece.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::analytic::AnalyticLaw;
use super::bang_zero_bang::BangZeroBang;
use super::error::{ProfileError, positive};
use super::grid::PiecewiseAccelerationLaw;
use super::peaks::{JointPeaks, LimitExcess, LimitKind, Peak, joint_peaks};
use super::spline::CubicSplineLaw;
use crate::model::{JointLimits, PathDynamics, ThermalModel};

/// Number of Gauss–Legendre points per panel; exact for polynomials of degree 2·5 − 1 = 9.
pub const GAUSS_POINTS: usize = 5;
/// Panels per smooth piece of a time law in the first estimate kept of the thermal integrals of
/// a returned profile; checked against half as many, and doubled until two estimates agree.
pub const EVALUATION_PANELS: usize = 4;
/// Agreement [-] between the thermal integrals of a smooth piece on N and 2N panels at which
/// the 2N estimate is kept. Gauss–Legendre on 5 points gains 2¹⁰ per doubling once resolved,
/// so the kept estimate is well within 1e-8 relative.
pub const THERMAL_INTEGRAL_TOLERANCE: f64 = 1e-9;
/// Most panels per smooth piece in the thermal integrals (4·2¹⁰): about 80 Γ² oscillations
/// per piece resolved to the tolerance; beyond it the finest estimate is kept as is.
pub const MAX_EVALUATION_PANELS: usize = 4096;
/// Integrals below this fraction of the largest axis's are refined to
/// [`THERMAL_INTEGRAL_TOLERANCE`] of that fraction of the largest rather than of themselves [-].
const COMPONENT_FLOOR: f64 = 1e-6;
/// Grid intervals per smooth piece in the dense verification and the peak search.
pub const DENSE_SAMPLES: usize = 24;
/// The end of a smooth piece is sampled this fraction of its length before the breakpoint [-],
/// so the one-sided state of the piece is seen.
const PIECE_END_SIDE: f64 = 1e-9;
/// Boundary conditions hold when |λ(0)|, |λ(t_f) − 1|, |λ̇(0)| t_f, |λ̇(t_f)| t_f are under this.
pub const BOUNDARY_TOLERANCE: f64 = 1e-8;
/// Relative slack on joint velocity, acceleration and torque limits in the dense verification.
pub const LIMIT_TOLERANCE: f64 = 1e-6;
/// Slack on the thermal constraint in the dense verification, relative to headroom·t_f [K·s].
pub const THERMAL_TOLERANCE: f64 = 1e-6;
/// Most samples a single request may ask for.
pub const MAX_SAMPLES: usize = 1_000_000;

/// Gauss–Legendre nodes on [−1, 1] for [`GAUSS_POINTS`] = 5 (Abramowitz & Stegun, Table 25.4).
const GAUSS_NODES: [f64; GAUSS_POINTS] = [
    -0.906_179_845_938_664,
    -0.538_469_310_105_683_1,
    0.0,
    0.538_469_310_105_683_1,
    0.906_179_845_938_664,
];
/// Gauss–Legendre weights matching [`GAUSS_NODES`].
const GAUSS_WEIGHTS: [f64; GAUSS_POINTS] = [
    0.236_926_885_056_189_1,
    0.478_628_670_499_366_5,
    0.568_888_888_888_888_9,
    0.478_628_670_499_366_5,
    0.236_926_885_056_189_1,
];

/// Nodes on [0, 1] and weights summing to 1 of the Gauss–Legendre rule.
pub(crate) fn unit_gauss_rule() -> [(f64, f64); GAUSS_POINTS] {
    let mut rule = [(0.0, 0.0); GAUSS_POINTS];
    for (i, r) in rule.iter_mut().enumerate() {
        *r = (0.5 * (GAUSS_NODES[i] + 1.0), 0.5 * GAUSS_WEIGHTS[i]);
    }
    rule
}

/// Position, speed and acceleration along the path at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PathState {
    /// Abscissa λ ∈ [0, 1] [-].
    pub position: f64,
    /// Path speed λ̇ [1/s].
    pub speed: f64,
    /// Path acceleration λ̈ [1/s²].
    pub acceleration: f64,
}

/// Which limit shapes a profile, named after what it reaches.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ActiveLimit {
    /// The thermal budget of problem (6) is reached.
    Thermal,
    /// A velocity limit is reached (BANG-zero-BANG cruise or a joint velocity limit).
    Velocity,
    /// An acceleration limit is reached without reaching the velocity limit (triangular profile).
    Acceleration,
    /// A joint torque limit is reached.
    Torque,
    /// No limit is reached.
    None,
}

/// A time law λ(t) of one of the generators.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum TimeLaw {
    /// Accelerate, cruise, decelerate (§4.1, Fig. 4).
    BangZeroBang(BangZeroBang),
    /// The analytic thermal optimum of one axis (§4.1.2, eq. 21–22).
    Analytic(AnalyticLaw),
    /// Non-uniform cubic spline on fixed abscissae (§4.2, eq. 33–34).
    Spline(CubicSplineLaw),
    /// Constant path acceleration between grid abscissae (the convex generator).
    PiecewiseAcceleration(PiecewiseAccelerationLaw),
}

impl TimeLaw {
    /// Duration t_f [s].
    pub fn duration(&self) -> f64 {
        match self {
            Self::BangZeroBang(law) => law.duration(),
            Self::Analytic(law) => law.duration(),
            Self::Spline(law) => law.duration(),
            Self::PiecewiseAcceleration(law) => law.duration(),
        }
    }

    /// λ, λ̇, λ̈ at time `t` [s], for t in [0, t_f].
    fn state_inside(&self, t: f64) -> PathState {
        match self {
            Self::BangZeroBang(law) => law.state(t),
            Self::Analytic(law) => law.state(t),
            Self::Spline(law) => law.state(t),
            Self::PiecewiseAcceleration(law) => law.state(t),
        }
    }

    /// λ, λ̇, λ̈ at `t` by the formula of smooth piece `piece` (between breakpoints `piece`
    /// and `piece + 1`), its ends included: the one-sided state at a breakpoint.
    pub fn piece_state(&self, piece: usize, t: f64) -> PathState {
        match self {
            Self::BangZeroBang(law) => {
                // Called for every sample of the peak search: the breakpoints without a vector.
                let (breaks, count) = law.breakpoint_array();
                let mid = if piece + 1 < count {
                    0.5 * (breaks[piece] + breaks[piece + 1])
                } else {
                    t
                };
                law.phase_state(law.phase_at(mid), t)
            }
            Self::Analytic(law) => law.state(t.clamp(0.0, law.duration())),
            Self::Spline(law) => law.segment_state_at(piece, t),
            Self::PiecewiseAcceleration(law) => law.piece_state(piece, t),
        }
    }

    /// Times [s] that cut the law into smooth pieces, 0 and t_f included.
    pub fn breakpoints(&self) -> Vec<f64> {
        match self {
            Self::BangZeroBang(law) => law.breakpoints(),
            Self::Analytic(law) => law.breakpoints(),
            Self::Spline(law) => law.breakpoints(),
            Self::PiecewiseAcceleration(law) => law.breakpoints(),
        }
    }
}

/// Joint-space state at one instant.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointState {
    /// Time [s].
    pub time: f64,
    /// Path state λ, λ̇, λ̈.
    pub path: PathState,
    /// Joint positions q [rad].
    pub position: Vec<f64>,
    /// Joint velocities q̇ [rad/s].
    pub velocity: Vec<f64>,
    /// Joint accelerations q̈ [rad/s²].
    pub acceleration: Vec<f64>,
    /// Joint torques Γ of eq. (37) [N·m].
    pub torque: Vec<f64>,
}

/// What a profile does to the robot and to its temperature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileEvaluation {
    /// Duration t_f [s].
    pub duration: f64,
    /// ∫Γ_k² dt per axis [N²·m²·s].
    pub int_sq_torque: Vec<f64>,
    /// ∫q̇_k² dt per axis [rad²/s].
    pub int_sq_velocity: Vec<f64>,
    /// Row of problem (6) per thermal point: ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f [K·s].
    pub constraint: Vec<f64>,
    /// Stabilized temperature per point if the motion alone were repeated forever [°C].
    pub stabilized_temperature_c: Vec<f64>,
    /// Peak |Γ_k| per axis [N·m].
    pub peak_torque: Vec<f64>,
    /// Peak |q̇_k| per axis [rad/s].
    pub peak_velocity: Vec<f64>,
    /// Peak |q̈_k| per axis [rad/s²].
    pub peak_acceleration: Vec<f64>,
}

/// Joint limits a profile must respect, each optional [SI, per axis].
#[derive(Debug, Clone, Default, PartialEq)]
pub(crate) struct LimitSet {
    pub velocity: Option<DVector<f64>>,
    /// |q̈| while speeding up; also while braking when `deceleration` is `None`.
    pub acceleration: Option<DVector<f64>>,
    /// |q̈| while braking.
    pub deceleration: Option<DVector<f64>>,
    pub torque: Option<DVector<f64>>,
    pub position: Option<(DVector<f64>, DVector<f64>)>,
}

impl LimitSet {
    /// All limits of the given joints.
    pub fn all(limits: &[JointLimits]) -> Self {
        let n = limits.len();
        Self {
            velocity: Some(DVector::from_fn(n, |k, _| limits[k].velocity)),
            acceleration: Some(DVector::from_fn(n, |k, _| limits[k].acceleration)),
            deceleration: Some(DVector::from_fn(n, |k, _| limits[k].braking())),
            torque: Some(DVector::from_fn(n, |k, _| limits[k].torque)),
            position: Some((
                DVector::from_fn(n, |k, _| limits[k].position_min),
                DVector::from_fn(n, |k, _| limits[k].position_max),
            )),
        }
    }
}

/// A generated motion along a path: plain data, sampled on demand.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Profile {
    /// The time law λ(t).
    pub law: TimeLaw,
    /// The limit that shapes it.
    pub active_limit: ActiveLimit,
}

impl Profile {
    /// Duration t_f [s].
    pub fn duration(&self) -> f64 {
        self.law.duration()
    }

    /// λ, λ̇, λ̈ at time `t` [s]; before 0 the motion has not started, after t_f it is over.
    pub fn at(&self, t: f64) -> PathState {
        let duration = self.duration();
        if t <= 0.0 {
            PathState {
                position: 0.0,
                speed: 0.0,
                acceleration: 0.0,
            }
        } else if t >= duration {
            PathState {
                position: 1.0,
                speed: 0.0,
                acceleration: 0.0,
            }
        } else {
            self.law.state_inside(t)
        }
    }

    /// λ, λ̇, λ̈ at `t`, one-sided at the ends so the boundary accelerations are visible.
    fn at_closed(&self, t: f64) -> PathState {
        self.law.state_inside(t.clamp(0.0, self.duration()))
    }

    /// q, q̇, q̈ and Γ at time `t` [s] along `dynamics`' path.
    pub fn joint_state(&self, dynamics: &dyn PathDynamics, t: f64) -> JointState {
        let path = self.at(t);
        joint_state_at(dynamics, t, path)
    }

    /// Samples every `period` [s] from 0 up to and including t_f.
    pub fn sample(
        &self,
        dynamics: &dyn PathDynamics,
        period: f64,
    ) -> Result<Vec<JointState>, ProfileError> {
        Ok(self
            .sample_times(period)?
            .into_iter()
            .map(|t| self.joint_state(dynamics, t))
            .collect())
    }

    /// The instants [`Profile::sample`] uses: every `period` [s] from 0, and t_f last.
    pub fn sample_times(&self, period: f64) -> Result<Vec<f64>, ProfileError> {
        positive("sample_period", period)?;
        let duration = self.duration();
        let count = (duration / period).floor() as usize + 1;
        if count + 1 > MAX_SAMPLES {
            return Err(ProfileError::OutOfRange {
                field: "sample_period".into(),
                value: period,
                requirement: "is too small: more than 1000000 samples",
            });
        }
        let mut times: Vec<f64> = (0..count).map(|i| i as f64 * period).collect();
        if (count - 1) as f64 * period < duration * (1.0 - 1e-12) {
            times.push(duration);
        }
        Ok(times)
    }

    /// Thermal integrals, constraint row of problem (6), stabilized temperatures and peaks.
    pub fn evaluate(
        &self,
        dynamics: &dyn PathDynamics,
        thermal: &ThermalModel,
    ) -> ProfileEvaluation {
        self.evaluate_with(dynamics, thermal, &self.joint_peaks(dynamics))
    }

    /// Peaks of |q̇|, |q̈| and |Γ| per axis, maxima of the law with their times (`peaks.rs`).
    pub fn joint_peaks(&self, dynamics: &dyn PathDynamics) -> JointPeaks {
        joint_peaks(&self.law, dynamics)
    }

    /// Every joint limit of `limits` (one per axis) the profile exceeds beyond
    /// [`LIMIT_TOLERANCE`], with its exact peak.
    pub fn limit_excesses(
        &self,
        dynamics: &dyn PathDynamics,
        limits: &[JointLimits],
    ) -> Vec<LimitExcess> {
        excesses(&self.joint_peaks(dynamics), limits)
    }

    fn evaluate_with(
        &self,
        dynamics: &dyn PathDynamics,
        thermal: &ThermalModel,
        peaks: &JointPeaks,
    ) -> ProfileEvaluation {
        let duration = self.duration();
        let (int_sq_torque, int_sq_velocity) = self.thermal_integrals(dynamics);
        let constraint = thermal.constraint(&int_sq_torque, &int_sq_velocity, duration);
        let mean_t = &int_sq_torque / duration;
        let mean_v = &int_sq_velocity / duration;
        let temperature = thermal.stabilized_temperature(&mean_t, &mean_v);
        let [peak_torque, peak_velocity, peak_acceleration] = peak_values(peaks);
        ProfileEvaluation {
            duration,
            int_sq_torque: int_sq_torque.iter().copied().collect(),
            int_sq_velocity: int_sq_velocity.iter().copied().collect(),
            constraint: constraint.iter().copied().collect(),
            stabilized_temperature_c: temperature.iter().copied().collect(),
            peak_torque,
            peak_velocity,
            peak_acceleration,
        }
    }

    /// ∫Γ_k² dt and ∫q̇_k² dt per axis by per-panel Gauss–Legendre quadrature, each smooth
    /// piece refined until doubling its panels changes no integral by more than
    /// [`THERMAL_INTEGRAL_TOLERANCE`] (relative), at most [`MAX_EVALUATION_PANELS`] panels.
    pub fn thermal_integrals(&self, dynamics: &dyn PathDynamics) -> (DVector<f64>, DVector<f64>) {
        let axes = dynamics.axes();
        let mut torque_sq = DVector::zeros(axes);
        let mut velocity_sq = DVector::zeros(axes);
        let breaks = self.law.breakpoints();
        for piece in breaks.windows(2) {
            let (t, v) = self.piece_integrals(dynamics, piece[0], piece[1]);
            torque_sq += t;
            velocity_sq += v;
        }
        (torque_sq, velocity_sq)
    }

    /// ∫Γ² and ∫q̇² over one smooth piece [start, end] of the law, refined by doubling panels.
    fn piece_integrals(
        &self,
        dynamics: &dyn PathDynamics,
        start: f64,
        end: f64,
    ) -> (DVector<f64>, DVector<f64>) {
        // The first estimate kept is on EVALUATION_PANELS panels, checked against half as many:
        // a law that the rule integrates exactly keeps the value of the fixed rule.
        let mut panels = EVALUATION_PANELS / 2;
        let mut coarse = self.panel_integrals(dynamics, start, end, panels);
        while panels < MAX_EVALUATION_PANELS {
            panels *= 2;
            let fine = self.panel_integrals(dynamics, start, end, panels);
            // Relative per axis; an axis far below the largest one (a joint that barely moves)
            // is held to the tolerance of COMPONENT_FLOOR times the largest, not of its own
            // rounding noise.
            let settled = |a: &DVector<f64>, b: &DVector<f64>| {
                let floor = COMPONENT_FLOOR * b.amax();
                a.iter()
                    .zip(b.iter())
                    .all(|(x, y)| (x - y).abs() <= THERMAL_INTEGRAL_TOLERANCE * y.abs().max(floor))
            };
            let done = settled(&coarse.0, &fine.0) && settled(&coarse.1, &fine.1);
            coarse = fine;
            if done {
                break;
            }
        }
        coarse
    }

    /// ∫Γ² and ∫q̇² over [start, end] by the Gauss rule on `panels` equal panels.
    fn panel_integrals(
        &self,
        dynamics: &dyn PathDynamics,
        start: f64,
        end: f64,
        panels: usize,
    ) -> (DVector<f64>, DVector<f64>) {
        let axes = dynamics.axes();
        let mut torque_sq = DVector::zeros(axes);
        let mut velocity_sq = DVector::zeros(axes);
        let width = (end - start) / panels as f64;
        for p in 0..panels {
            let left = start + p as f64 * width;
            for &(node, weight) in &unit_gauss_rule() {
                let path = self.law.state_inside(left + node * width);
                let terms = dynamics.terms(path.position);
                // Axis by axis, the operations of `PathTerms::torque`, Q'λ̇ and the weighted
                // squares in the order of their vector form (the same values to the bit),
                // without a temporary vector per term: this runs at every Gauss node.
                let (speed, accel) = (path.speed, path.acceleration);
                let coulomb_on = if speed > 0.0 { 1.0 } else { 0.0 };
                let factor = weight * width;
                for k in 0..axes {
                    let torque = terms.inertia[k] * accel
                        + terms.quadratic[k] * (speed * speed)
                        + terms.viscous[k] * speed
                        + terms.coulomb[k] * coulomb_on
                        + terms.gravity[k];
                    let velocity = terms.tangent[k] * speed;
                    torque_sq[k] += torque * torque * factor;
                    velocity_sq[k] += velocity * velocity * factor;
                }
            }
        }
        (torque_sq, velocity_sq)
    }

    /// Times of the dense verification grid, breakpoints included.
    fn dense_times(&self) -> Vec<f64> {
        let breaks = self.law.breakpoints();
        let mut times = Vec::with_capacity(breaks.len() * (DENSE_SAMPLES + 1));
        for piece in breaks.windows(2) {
            let length = piece[1] - piece[0];
            for i in 0..DENSE_SAMPLES {
                times.push(piece[0] + length * i as f64 / DENSE_SAMPLES as f64);
            }
            // The law at a breakpoint is the next piece's, so the end of this piece (where a
            // BANG phase reaches its largest speed, and friction its largest torque) is taken
            // from just inside it.
            times.push(piece[1] - PIECE_END_SIDE * length);
        }
        times.push(*breaks.last().unwrap_or(&0.0));
        times
    }

    /// Dense verification: boundary conditions, monotone progress, joint limits, thermal budget.
    pub(crate) fn verify(
        &self,
        dynamics: &dyn PathDynamics,
        limits: &LimitSet,
        thermal: Option<(&ThermalModel, f64)>,
    ) -> Result<ProfileEvaluation, ProfileError> {
        let peaks = self.verify_limits(dynamics, limits)?;
        let evaluation = match thermal {
            Some((model, _)) => self.evaluate_with(dynamics, model, &peaks),
            None => self.evaluate_without_thermal(dynamics, &peaks),
        };
        if let Some((model, budget)) = thermal {
            let duration = self.duration();
            let headroom = model.headroom();
            for (j, &c) in evaluation.constraint.iter().enumerate() {
                let limit = budget + THERMAL_TOLERANCE * headroom[j] * duration;
                if !(c <= limit) {
                    return Err(verification(
                        &format!("thermal constraint of point {j}"),
                        c,
                        budget,
                    ));
                }
            }
        }
        Ok(evaluation)
    }

    /// The checks of [`Profile::verify`] without the thermal budget (boundary conditions,
    /// monotone progress, joint limits), in the same order; returns the joint peaks checked, so
    /// that a caller who needs neither the thermal integrals nor the peaks again computes them
    /// not at all, or once.
    pub(crate) fn verify_limits(
        &self,
        dynamics: &dyn PathDynamics,
        limits: &LimitSet,
    ) -> Result<JointPeaks, ProfileError> {
        let duration = self.duration();
        if !(duration.is_finite() && duration > 0.0) {
            return Err(verification("duration", duration, 0.0));
        }
        let start = self.law.state_inside(0.0);
        let end = self.law.state_inside(duration);
        let boundary = [
            ("lambda(0)", start.position.abs()),
            ("lambda(t_f) - 1", (end.position - 1.0).abs()),
            ("lambda_dot(0)·t_f", start.speed.abs() * duration),
            ("lambda_dot(t_f)·t_f", end.speed.abs() * duration),
        ];
        for (name, value) in boundary {
            if !(value <= BOUNDARY_TOLERANCE) {
                return Err(verification(name, value, BOUNDARY_TOLERANCE));
            }
        }
        for t in self.dense_times() {
            let path = self.at_closed(t);
            if !(path.speed >= -BOUNDARY_TOLERANCE / duration) {
                return Err(verification(
                    &format!("path speed at t = {t:.6} s"),
                    path.speed,
                    0.0,
                ));
            }
            if let Some((low, high)) = &limits.position {
                check_position(dynamics, t, path.position, low, high)?;
            }
        }
        let peaks = joint_peaks(&self.law, dynamics);
        check_peaks(&peaks, limits)?;
        Ok(peaks)
    }

    /// Peaks and integrals when no thermal model is at hand (constraint rows left empty).
    fn evaluate_without_thermal(
        &self,
        dynamics: &dyn PathDynamics,
        peaks: &JointPeaks,
    ) -> ProfileEvaluation {
        let (int_sq_torque, int_sq_velocity) = self.thermal_integrals(dynamics);
        let [peak_torque, peak_velocity, peak_acceleration] = peak_values(peaks);
        ProfileEvaluation {
            duration: self.duration(),
            int_sq_torque: int_sq_torque.iter().copied().collect(),
            int_sq_velocity: int_sq_velocity.iter().copied().collect(),
            constraint: Vec::new(),
            stabilized_temperature_c: Vec::new(),
            peak_torque,
            peak_velocity,
            peak_acceleration,
        }
    }
}

/// Joint state from a path state, eq. (30–32) and (37).
pub(crate) fn joint_state_at(dynamics: &dyn PathDynamics, t: f64, path: PathState) -> JointState {
    let terms = dynamics.terms(path.position);
    let geometry = dynamics.path();
    let position = geometry.position(path.position);
    let curvature = geometry.second_derivative(path.position);
    let velocity = &terms.tangent * path.speed;
    let acceleration = curvature * (path.speed * path.speed) + &terms.tangent * path.acceleration;
    let torque = terms.torque(path.speed.max(0.0), path.acceleration);
    JointState {
        time: t,
        path,
        position: position.iter().copied().collect(),
        velocity: velocity.iter().copied().collect(),
        acceleration: acceleration.iter().copied().collect(),
        torque: torque.iter().copied().collect(),
    }
}

/// Peak values in the order of [`ProfileEvaluation`]: torque, velocity, acceleration.
fn peak_values(peaks: &JointPeaks) -> [Vec<f64>; 3] {
    let values = |p: &[Peak]| p.iter().map(|p| p.value).collect::<Vec<f64>>();
    [
        values(&peaks.torque),
        values(&peaks.velocity),
        values(&peaks.acceleration),
    ]
}

/// The acceleration checks of joint `k` under an acceleration and a deceleration limit:
/// (kind, peak, limit) pairs. A joint that turns back slows down and speeds up at the same
/// instant, so its every |q̈| is held to the smaller of the two.
fn acceleration_checks(
    peaks: &JointPeaks,
    k: usize,
    acceleration: Option<f64>,
    deceleration: Option<f64>,
) -> Vec<(LimitKind, Peak, f64)> {
    let deceleration = deceleration.or(acceleration);
    let (Some(all), Some(up), Some(down)) = (
        peaks.acceleration.get(k),
        peaks.speeding_up.get(k),
        peaks.braking.get(k),
    ) else {
        return Vec::new();
    };
    if peaks.reverses.get(k) == Some(&true) {
        return match (acceleration, deceleration) {
            (Some(a), Some(d)) if d < a => vec![(LimitKind::Deceleration, *all, d)],
            (Some(a), _) => vec![(LimitKind::Acceleration, *all, a)],
            (None, Some(d)) => vec![(LimitKind::Deceleration, *all, d)],
            (None, None) => Vec::new(),
        };
    }
    let mut checks = Vec::new();
    if let Some(a) = acceleration {
        checks.push((LimitKind::Acceleration, *up, a));
    }
    if let Some(d) = deceleration {
        checks.push((LimitKind::Deceleration, *down, d));
    }
    checks
}

fn check_peaks(peaks: &JointPeaks, limits: &LimitSet) -> Result<(), ProfileError> {
    let bound = |b: &Option<DVector<f64>>, k: usize| b.as_ref().map(|b| b[k]);
    let mut checks = Vec::new();
    for k in 0..peaks.velocity.len() {
        if let Some(limit) = bound(&limits.velocity, k) {
            checks.push((k, LimitKind::Velocity, peaks.velocity[k], limit));
        }
        let accelerations = acceleration_checks(
            peaks,
            k,
            bound(&limits.acceleration, k),
            bound(&limits.deceleration, k),
        );
        checks.extend(
            accelerations
                .into_iter()
                .map(|(kind, peak, limit)| (k, kind, peak, limit)),
        );
        if let Some(limit) = bound(&limits.torque, k) {
            checks.push((k, LimitKind::Torque, peaks.torque[k], limit));
        }
    }
    // Velocities first, then accelerations, then torques, the order messages have named them.
    checks.sort_by_key(|(_, kind, _, _)| match kind {
        LimitKind::Velocity => 0,
        LimitKind::Acceleration | LimitKind::Deceleration => 1,
        LimitKind::Torque => 2,
    });
    for (k, kind, peak, limit) in checks {
        if !(peak.value <= limit * (1.0 + LIMIT_TOLERANCE)) {
            return Err(verification(
                &format!("{} of joint {k} at t = {:.6} s", kind.name(), peak.time),
                peak.value,
                limit,
            ));
        }
    }
    Ok(())
}

/// The limits of `limits` (one per axis, or none) that `peaks` exceed beyond [`LIMIT_TOLERANCE`].
pub(crate) fn excesses(peaks: &JointPeaks, limits: &[JointLimits]) -> Vec<LimitExcess> {
    let mut out = Vec::new();
    for (k, joint) in limits.iter().enumerate() {
        let mut checks = Vec::new();
        if let Some(peak) = peaks.velocity.get(k) {
            checks.push((LimitKind::Velocity, *peak, joint.velocity));
        }
        checks.extend(acceleration_checks(
            peaks,
            k,
            Some(joint.acceleration),
            Some(joint.braking()),
        ));
        if let Some(peak) = peaks.torque.get(k) {
            checks.push((LimitKind::Torque, *peak, joint.torque));
        }
        for (quantity, peak, limit) in checks {
            if !(peak.value <= limit * (1.0 + LIMIT_TOLERANCE)) {
                out.push(LimitExcess {
                    joint: k,
                    quantity,
                    peak: peak.value,
                    limit,
                    time: peak.time,
                });
            }
        }
    }
    out
}

fn check_position(
    dynamics: &dyn PathDynamics,
    t: f64,
    lambda: f64,
    low: &DVector<f64>,
    high: &DVector<f64>,
) -> Result<(), ProfileError> {
    let position = dynamics.path().position(lambda);
    for (k, q) in position.iter().enumerate() {
        let slack = LIMIT_TOLERANCE * (high[k] - low[k]);
        if !(*q >= low[k] - slack && *q <= high[k] + slack) {
            return Err(verification(
                &format!("position of joint {k} at t = {t:.6} s"),
                *q,
                if *q < low[k] { low[k] } else { high[k] },
            ));
        }
    }
    Ok(())
}

pub(crate) fn verification(check: &str, value: f64, limit: f64) -> ProfileError {
    ProfileError::Verification {
        check: check.into(),
        value,
        limit,
    }
}
