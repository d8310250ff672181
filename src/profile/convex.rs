//! Convex time-optimal generator: problem (6) along a fixed path in the variables of
//! Verscheure et al. (IEEE TAC 2009) and TOPP-RA, solved by sequential convex programming with
//! convex–concave linearizations (Debrouwere et al., IEEE T-RO 2013); clarabel solves the
//! second-order cone programs.
//!
//! Grid 0 = s_0 < … < s_N = 1 (Chebyshev–Lobatto, s_i = (1 − cos πi/N)/2: dense at both ends
//! where the motion is slow), b_i = λ̇² at s_i with b_0 = b_N = 0, and on each interval the
//! constant path acceleration a_i = (b_{i+1} − b_i)/(2Δs_i): the law `grid.rs` returns. On
//! interval i it lasts Δt_i = 2Δs_i/(√b_i + √b_{i+1}), and along a straight path with the
//! dynamics of eq. (8) Γ and q̇ are affine in time there, so the thermal integrals are exact:
//!
//!   ∫Γ_k² dt = Δt_i (Γ_s² + Γ_sΓ_e + Γ_e²)/3,  Γ_s, Γ_e = Γ_k at both ends with λ̈ = a_i,
//!   ∫q̇_k² dt = q'_k² Δt_i (b_i + √(b_i b_{i+1}) + b_{i+1})/3,
//!
//! with Γ = m(s)a + c(s)b + F_v q'(s)√b + F_s sign(q') + g(s) (eq. 37). The same formulas,
//! with the path terms at the grid points, are the model along any path.
//!
//! Convex parts, kept exact in each subproblem, with c_i ≤ √b_i (c_i² ≤ b_i, a cone):
//! - the duration Σ2Δs_i d_i, d_i(c_i + c_{i+1}) ≥ 1 (rotated cones);
//! - the torque heating η_ik ≥ (2Δs_i/3)(Γ_s² + Γ_sΓ_e + Γ_e²)/(c_i + c_{i+1}), a
//!   quadratic-over-linear cone per interval and axis; A_jk < 0 is taken as 0 (more heat);
//! - velocity, acceleration and torque limits at both ends of every interval, linear in (a, b).
//!
//! Concave parts, linearized at the current iterate b̄ (√b ≤ √b̄ + (b − b̄)/(2√b̄)):
//! - the headroom term −h_j Σ Δt_i(b) of each thermal row (Δt convex, its tangent is below it);
//! - the velocity heating, concave in b (its tangent is above it);
//! - viscous friction F_v q'√b in the torque limits: the tangent where it raises |Γ|, c_i
//!   where it lowers it, both on the safe side; in the torque heating the tangent (exact to
//!   second order, the only part that is not a bound).
//!
//! So each subproblem's solution satisfies the grid model (up to the viscous heating, checked
//! and backtracked), the iterate stays feasible and the duration decreases monotonically;
//! iterations stop when it decreases by less than [`CONVERGENCE_TOLERANCE`], when the decreases
//! shrink geometrically to a negligible predicted sum, or after one subproblem without any
//! linearized term (limits only, thermal rows far under the budget: the grid model itself).
//! The start is the one-third trapezoid stretched by dichotomy until the grid model holds
//! (§4.2.2); when no
//! stretch meets the budget, the same iterations minimize the largest thermal row instead and
//! give the smallest feasible budget. The returned law is verified densely like every other.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverStatus,
    SupportedConeT::{NonnegativeConeT, SecondOrderConeT},
};
use serde::{Deserialize, Serialize};

use super::error::{ProfileError, finite, shape};
use super::grid::PiecewiseAccelerationLaw;
use super::law::{ActiveLimit, LimitSet, Profile, ProfileEvaluation, TimeLaw};
use super::peaks::LimitKind;
use crate::model::{JointLimits, PathDynamics, ThermalModel};
use crate::optim::sqp::SqpStatus;

/// Fewest grid points (both ends included).
pub const MIN_GRID_POINTS: usize = 8;
/// Most grid points.
pub const MAX_GRID_POINTS: usize = 8192;
/// Relative decrease of the duration under which the iterations stop [-].
pub const CONVERGENCE_TOLERANCE: f64 = 1e-11;
/// The iterations also stop when the decreases shrink geometrically (each under
/// [`GEOMETRIC_RATIO`] of the one before) and their predicted sum, gain·r/(1 − r) with r the
/// last ratio, is under this fraction of the objective [-].
const REMAINING_TOLERANCE: f64 = 1e-9;
/// Largest ratio of two successive decreases trusted to predict the rest [-].
const GEOMETRIC_RATIO: f64 = 0.8;
/// Slack of the grid model's rows when an iterate is accepted, relative to each row's scale [-].
const MODEL_TOLERANCE: f64 = 1e-8;
/// A row within this fraction of its scale from its bound is reported active [-].
const ACTIVE_TOLERANCE: f64 = 1e-5;
/// Each subproblem keeps b_i within this factor of the iterate's (a trust region that only
/// bounds the first steps from a slow start) [-].
const TRUST_FACTOR: f64 = 16.0;
/// A subproblem's solution this fraction inside its trust region is not held by it [-].
const TRUST_MARGIN: f64 = 1e-3;
/// Acceleration and torque rows under this fraction of their limit at the iterate are left out
/// of a first solve of each subproblem (later solves add the rows near the limit at a
/// candidate that broke one, and the last keeps them all) [-].
const ROW_SCREEN: f64 = 0.5;
/// Thermal rows this fraction of headroom·duration or more under the budget at the iterate are
/// left out of a first solve of each subproblem, with their heat cones; the candidate is then
/// checked against the whole grid model [-].
const THERMAL_SCREEN: f64 = 0.25;
/// Solves of one subproblem with screened rows, each adding the rows the previous candidate
/// came near or broke, before one with every row.
const SCREEN_ROUNDS: usize = 3;
/// Halvings of a step whose viscous heating model was too optimistic.
const MAX_BACKTRACKS: usize = 12;
/// Bisection steps of the feasible-start dichotomy.
const DICHOTOMY_STEPS: usize = 40;
/// Largest power of two tried as a stretch of the start.
const MAX_STRETCH_EXPONENT: i32 = 40;

/// Settings of the convex generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ConvexSettings {
    /// Grid points N + 1, both ends included, in [8, 8192].
    pub grid_points: usize,
    /// Enforce the joint velocity limits; `false` opts out. Moot without limits.
    pub enforce_velocity: bool,
    /// Enforce the joint acceleration limits; `false` opts out.
    pub enforce_acceleration: bool,
    /// Enforce the joint torque limits, Coulomb friction at 0⁺ and t_f⁻ included.
    pub enforce_torque: bool,
    /// Most convex subproblems solved.
    pub max_iterations: usize,
}

impl Default for ConvexSettings {
    fn default() -> Self {
        Self {
            grid_points: 100,
            enforce_velocity: true,
            enforce_acceleration: true,
            enforce_torque: true,
            max_iterations: 60,
        }
    }
}

/// The convex generator's verified profile and how the iterations went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvexOutcome {
    /// The verified profile.
    pub profile: Profile,
    /// Its dense evaluation (integrals, constraint rows, temperatures, peaks).
    pub evaluation: ProfileEvaluation,
    /// Why the iterations stopped.
    pub status: SqpStatus,
    /// Convex subproblems solved.
    pub iterations: usize,
    /// Duration of the feasible start [s].
    pub start_duration: f64,
    /// Factor ≥ 1 the result had to be slowed by to pass the dense verification [-].
    pub safety_stretch: f64,
}

/// Path terms of eq. (30–32, 37) at one grid point, one entry per axis.
struct PointTerms {
    tangent: Vec<f64>,
    curvature: Vec<f64>,
    inertia: Vec<f64>,
    quadratic: Vec<f64>,
    viscous: Vec<f64>,
    /// Coulomb friction plus gravity: the torque that does not depend on the motion [N·m].
    constant: Vec<f64>,
}

/// An affine expression Σ coef·x[index] + constant of the subproblem's variables.
#[derive(Debug, Clone, Default)]
struct Affine {
    terms: Vec<(usize, f64)>,
    constant: f64,
}

impl Affine {
    fn constant(value: f64) -> Self {
        Self {
            terms: Vec::new(),
            constant: value,
        }
    }

    fn variable(index: usize, coef: f64) -> Self {
        Self {
            terms: vec![(index, coef)],
            constant: 0.0,
        }
    }

    /// self + factor·other.
    fn add(mut self, factor: f64, other: &Affine) -> Self {
        if factor != 0.0 {
            self.terms
                .extend(other.terms.iter().map(|&(i, c)| (i, factor * c)));
            self.constant += factor * other.constant;
        }
        self
    }

    fn scaled(self, factor: f64) -> Self {
        Affine::default().add(factor, &self)
    }
}

/// What the subproblem minimizes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Goal {
    /// The duration, every thermal row within the budget.
    Duration,
    /// The largest thermal row (the smallest feasible budget).
    Budget,
}

/// Which rows a screened subproblem keeps.
struct Screen {
    /// Acceleration and torque rows under this fraction of their limit at the iterate and at
    /// every speeds² of `near` are left out [-].
    fraction: f64,
    /// Candidates of earlier solves of the same subproblem that broke a limit.
    near: Vec<Vec<f64>>,
    /// Whether the thermal rows and their heat cones are kept.
    thermal: bool,
}

/// The grid model of one request.
struct GridProblem<'a> {
    abscissae: Vec<f64>,
    steps: Vec<f64>,
    axes: usize,
    points: Vec<PointTerms>,
    thermal: &'a ThermalModel,
    headroom: Vec<f64>,
    budget: f64,
    velocity: Option<Vec<f64>>,
    acceleration: Option<Vec<f64>>,
    torque: Option<Vec<f64>>,
}

/// The grid model at one iterate b.
struct ModelValue {
    duration: f64,
    /// Thermal rows of problem (6) [K·s].
    rows: Vec<f64>,
    /// Largest |value|/limit of each enforced limit kind (velocity, acceleration, torque).
    limit_ratio: [f64; 3],
    /// Where the largest torque ratio is reached (joint, grid point).
    torque_place: (usize, usize),
}

impl ModelValue {
    fn limits_hold(&self) -> bool {
        self.limit_ratio.iter().all(|&r| r <= 1.0 + MODEL_TOLERANCE)
    }
}

impl<'a> GridProblem<'a> {
    fn intervals(&self) -> usize {
        self.steps.len()
    }

    /// Γ_k at grid point p with path speed² b and path acceleration a [N·m].
    fn torque(&self, p: usize, k: usize, b: f64, a: f64) -> f64 {
        let t = &self.points[p];
        t.inertia[k] * a + t.quadratic[k] * b + t.viscous[k] * b.sqrt() + t.constant[k]
    }

    /// The grid model at speeds² `b` (N + 1 values, 0 at both ends).
    fn evaluate(&self, b: &[f64]) -> ModelValue {
        let n = self.intervals();
        let a_mat = self.thermal.torque_resistance();
        let b_mat = self.thermal.velocity_resistance();
        let mut rows = vec![0.0; self.headroom.len()];
        let mut duration = 0.0;
        let mut ratio = [0.0f64; 3];
        let mut torque_place = (0, 0);
        for i in 0..n {
            let (v0, v1) = (b[i].sqrt(), b[i + 1].sqrt());
            let dt = 2.0 * self.steps[i] / (v0 + v1);
            let accel = (b[i + 1] - b[i]) / (2.0 * self.steps[i]);
            duration += dt;
            let speed_sq = (b[i] + v0 * v1 + b[i + 1]) / 3.0;
            for k in 0..self.axes {
                let gs = self.torque(i, k, b[i], accel);
                let ge = self.torque(i + 1, k, b[i + 1], accel);
                let heat = dt * (gs * gs + gs * ge + ge * ge) / 3.0;
                let tangent_sq = 0.5
                    * (self.points[i].tangent[k].powi(2) + self.points[i + 1].tangent[k].powi(2));
                let speed_heat = dt * tangent_sq * speed_sq;
                for (j, row) in rows.iter_mut().enumerate() {
                    *row += a_mat[(j, k)] * heat + b_mat[(j, k)] * speed_heat;
                }
                for (e, g) in [(i, gs), (i + 1, ge)] {
                    let t = &self.points[e];
                    if let Some(limit) = &self.velocity {
                        ratio[0] = ratio[0].max((t.tangent[k] * b[e].sqrt()).abs() / limit[k]);
                    }
                    if let Some(limit) = &self.acceleration {
                        let qdd = t.curvature[k] * b[e] + t.tangent[k] * accel;
                        ratio[1] = ratio[1].max(qdd.abs() / limit[k]);
                    }
                    if let Some(limit) = &self.torque
                        && g.abs() / limit[k] > ratio[2]
                    {
                        ratio[2] = g.abs() / limit[k];
                        torque_place = (k, e);
                    }
                }
            }
        }
        for (row, h) in rows.iter_mut().zip(&self.headroom) {
            *row -= h * duration;
        }
        ModelValue {
            duration,
            rows,
            limit_ratio: ratio,
            torque_place,
        }
    }

    /// Whether the grid model holds at `b` within [`MODEL_TOLERANCE`] (thermal rows against
    /// `budget` when given).
    fn feasible(&self, value: &ModelValue, budget: Option<f64>) -> bool {
        let thermal = match budget {
            Some(p) => value
                .rows
                .iter()
                .zip(&self.headroom)
                .all(|(r, h)| *r <= p + MODEL_TOLERANCE * h * value.duration),
            None => true,
        };
        thermal && value.limits_hold() && value.duration.is_finite()
    }

    /// Solves the convex subproblem linearized at `b_bar` (speeds², 0 at both ends); with a
    /// `screen`, the acceleration and torque rows under its fraction of their limit at `b_bar`
    /// and at each of its speeds² are left out, and the thermal rows too unless it keeps them;
    /// returns the new speeds² and whether they solve the grid model exactly (no linearized term
    /// and no trust-region row involved), or `None` when clarabel finds no solution.
    fn step(
        &self,
        b_bar: &[f64],
        goal: Goal,
        heat_scale: &[f64],
        screen: Option<&Screen>,
    ) -> Option<(Vec<f64>, bool)> {
        let n = self.intervals();
        let axes = self.axes;
        let inner = n - 1;
        // Time unit: the iterate's duration, so that every variable is of order 1.
        let t0 = self.evaluate(b_bar).duration;
        let beta_bar: Vec<f64> = b_bar.iter().map(|b| b * t0 * t0).collect();
        let root_bar: Vec<f64> = beta_bar.iter().map(|b| b.sqrt()).collect();
        let a_plus = self.thermal.torque_resistance().map(|x| x.max(0.0));
        let b_plus = self.thermal.velocity_resistance().map(|x| x.max(0.0));
        let thermal = goal == Goal::Budget || screen.is_none_or(|s| s.thermal);
        let heat_axes: Vec<usize> = (0..axes)
            .filter(|&k| thermal && (0..a_plus.nrows()).any(|j| a_plus[(j, k)] > 0.0))
            .collect();
        // The points at which a row's value decides whether a screened solve keeps it.
        let probes: Vec<(&[f64], Vec<f64>)> = std::iter::once(b_bar)
            .chain(screen.iter().flat_map(|s| s.near.iter().map(Vec::as_slice)))
            .map(|b| {
                let accel = (0..n)
                    .map(|i| (b[i + 1] - b[i]) / (2.0 * self.steps[i]))
                    .collect();
                (b, accel)
            })
            .collect();
        // Variables: β (inner), γ (inner), δ (n), η (n × heat axes), π (budget goal).
        let beta_index = |p: usize| p - 1;
        let gamma_index = |p: usize| inner + p - 1;
        let delta_index = |i: usize| 2 * inner + i;
        let eta_index = |i: usize, kk: usize| 2 * inner + n + i * heat_axes.len() + kk;
        let budget_index = 2 * inner + n + n * heat_axes.len();
        let vars = budget_index + usize::from(goal == Goal::Budget);

        let interior = |p: usize| p > 0 && p < n;
        let beta = |p: usize| {
            if interior(p) {
                Affine::variable(beta_index(p), 1.0)
            } else {
                Affine::default()
            }
        };
        let gamma = |p: usize| {
            if interior(p) {
                Affine::variable(gamma_index(p), 1.0)
            } else {
                Affine::default()
            }
        };
        // Tangent of √β at β̄: an upper bound of √β, exact at β̄.
        let root_tangent = |p: usize| {
            if interior(p) {
                Affine::constant(0.5 * root_bar[p])
                    .add(0.5 / root_bar[p], &Affine::variable(beta_index(p), 1.0))
            } else {
                Affine::default()
            }
        };
        // Path acceleration of interval i, in units of 1/t0².
        let alpha = |i: usize| beta(i + 1).add(-1.0, &beta(i)).scaled(0.5 / self.steps[i]);
        let unit2 = 1.0 / (t0 * t0);
        let unit = 1.0 / t0;
        // Γ_k at point p with λ̈ of interval i and the given stand-in for √β [N·m].
        let torque = |p: usize, i: usize, k: usize, root: &Affine| {
            let t = &self.points[p];
            Affine::constant(t.constant[k])
                .add(t.inertia[k] * unit2, &alpha(i))
                .add(t.quadratic[k] * unit2, &beta(p))
                .add(t.viscous[k] * unit, root)
        };

        let mut linear: Vec<Affine> = Vec::new();
        let mut torque_rows = 0usize;
        let mut cones: Vec<Vec<Affine>> = Vec::new();

        // Trust region.
        for (p, &bar) in beta_bar.iter().enumerate().take(n).skip(1) {
            linear.push(Affine::constant(TRUST_FACTOR).add(-1.0 / bar, &beta(p)));
            linear.push(
                beta(p)
                    .scaled(1.0 / bar)
                    .add(-1.0 / TRUST_FACTOR, &Affine::constant(1.0)),
            );
        }
        // Velocity: |q'_k| √b ≤ v_k, i.e. β ≤ t0² min_k (v_k/q'_k)².
        if let Some(limit) = &self.velocity {
            for p in 1..n {
                let t = &self.points[p];
                let bound = (0..axes)
                    .filter(|&k| t.tangent[k] != 0.0)
                    .map(|k| (limit[k] / t.tangent[k]).powi(2))
                    .fold(f64::INFINITY, f64::min)
                    * t0
                    * t0;
                if bound.is_finite() {
                    linear.push(Affine::constant(1.0).add(-1.0 / bound, &beta(p)));
                }
            }
        }
        for i in 0..n {
            for p in [i, i + 1] {
                let t = &self.points[p];
                for k in 0..axes {
                    // Rows far from their limit at the iterate (and at the candidates that
                    // broke a screened solve) are left out when screening; the caller solves
                    // again with more rows if the step breaks one.
                    let kept = |value: &dyn Fn(&[f64], f64) -> f64, limit: f64| {
                        screen.is_none_or(|s| {
                            probes
                                .iter()
                                .any(|(b, accel)| value(b, accel[i]).abs() >= s.fraction * limit)
                        })
                    };
                    if let Some(limit) = &self.acceleration
                        && (t.tangent[k] != 0.0 || t.curvature[k] != 0.0)
                        && kept(
                            &|b, accel| t.curvature[k] * b[p] + t.tangent[k] * accel,
                            limit[k],
                        )
                    {
                        let qdd = Affine::default()
                            .add(t.curvature[k] * unit2, &beta(p))
                            .add(t.tangent[k] * unit2, &alpha(i));
                        linear.push(Affine::constant(1.0).add(-1.0 / limit[k], &qdd));
                        linear.push(Affine::constant(1.0).add(1.0 / limit[k], &qdd));
                    }
                    if let Some(limit) = &self.torque
                        && kept(&|b, accel| self.torque(p, k, b[p], accel), limit[k])
                    {
                        torque_rows += 1;
                        // Viscous friction raises Γ where F_v q' > 0: the tangent bounds it
                        // from above there, γ ≤ √β from below.
                        let (up, down) = if t.viscous[k] >= 0.0 {
                            (root_tangent(p), gamma(p))
                        } else {
                            (gamma(p), root_tangent(p))
                        };
                        linear.push(
                            Affine::constant(1.0).add(-1.0 / limit[k], &torque(p, i, k, &up)),
                        );
                        linear.push(
                            Affine::constant(1.0).add(1.0 / limit[k], &torque(p, i, k, &down)),
                        );
                    }
                }
            }
        }
        // Thermal rows, each divided by h_j t0.
        for (j, &h) in self.headroom.iter().enumerate().filter(|_| thermal) {
            let mut row = Affine::default();
            for i in 0..n {
                for (kk, &k) in heat_axes.iter().enumerate() {
                    // η is ∫Γ² dt in units of heat_scale_k² t0.
                    row = row.add(
                        a_plus[(j, k)] * heat_scale[k].powi(2) / h,
                        &Affine::variable(eta_index(i, kk), 1.0),
                    );
                }
                let (x, y) = (root_bar[i], root_bar[i + 1]);
                let sum = x + y;
                let ds = self.steps[i];
                // Δt/t0 = 2Δs/(√β_i + √β_{i+1}) and its tangent.
                let mut time = Affine::constant(2.0 * ds / sum);
                // F = (β_i + √(β_iβ_{i+1}) + β_{i+1})/(√β_i + √β_{i+1}), ∫ṡ² dt = (2Δs/3) F/t0.
                let mut speed = Affine::constant((x * x + x * y + y * y) / sum);
                for (p, own, other) in [(i, x, y), (i + 1, y, x)] {
                    if interior(p) {
                        let shift = Affine::variable(beta_index(p), 1.0)
                            .add(-beta_bar[p], &Affine::constant(1.0));
                        time = time.add(-ds / (sum * sum * own), &shift);
                        speed = speed.add((own + 2.0 * other) / (2.0 * sum * sum), &shift);
                    }
                }
                row = row.add(-1.0, &time);
                let speed_weight: f64 = (0..axes)
                    .map(|k| {
                        b_plus[(j, k)]
                            * 0.5
                            * (self.points[i].tangent[k].powi(2)
                                + self.points[i + 1].tangent[k].powi(2))
                    })
                    .sum();
                row = row.add(speed_weight * 2.0 * ds / 3.0 * unit2 / h, &speed);
            }
            let bound = match goal {
                Goal::Duration => Affine::constant(self.budget / (h * t0)),
                Goal::Budget => Affine::variable(budget_index, 1.0 / h),
            };
            linear.push(bound.add(-1.0, &row));
        }
        // γ_p² ≤ β_p: ‖(2γ, β − 1)‖ ≤ β + 1.
        for p in 1..n {
            cones.push(vec![
                beta(p).add(1.0, &Affine::constant(1.0)),
                gamma(p).scaled(2.0),
                beta(p).add(-1.0, &Affine::constant(1.0)),
            ]);
        }
        for i in 0..n {
            let y = gamma(i).add(1.0, &gamma(i + 1));
            let delta = Affine::variable(delta_index(i), 1.0);
            // δ_i y_i ≥ 1: ‖(2, δ − y)‖ ≤ δ + y.
            cones.push(vec![
                delta.clone().add(1.0, &y),
                Affine::constant(2.0),
                delta.add(-1.0, &y),
            ]);
            let weight = (2.0 * self.steps[i] / 3.0).sqrt();
            for (kk, &k) in heat_axes.iter().enumerate() {
                let scale = 1.0 / heat_scale[k];
                let start = torque(i, i, k, &root_tangent(i)).scaled(scale);
                let end = torque(i + 1, i, k, &root_tangent(i + 1)).scaled(scale);
                // Γ_s² + Γ_sΓ_e + Γ_e² = (Γ_s + Γ_e/2)² + (√3/2 Γ_e)²; η y ≥ weight²·that.
                let z1 = start.add(0.5, &end).scaled(2.0 * weight);
                let z2 = end.scaled(3f64.sqrt() * weight);
                let eta = Affine::variable(eta_index(i, kk), 1.0);
                cones.push(vec![eta.clone().add(1.0, &y), z1, z2, eta.add(-1.0, &y)]);
            }
        }

        let mut objective = vec![0.0; vars];
        match goal {
            Goal::Duration => {
                for (i, ds) in self.steps.iter().enumerate() {
                    objective[delta_index(i)] = 2.0 * ds;
                }
            }
            Goal::Budget => objective[budget_index] = 1.0,
        }
        // Clarabel's form: A x + s = b, s in the cones; each expression e(x) is the slack s.
        let (mut ai, mut aj, mut av, mut rhs) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut cone_types = vec![NonnegativeConeT(linear.len())];
        let mut push = |row: usize, e: &Affine| {
            for &(j, c) in &e.terms {
                ai.push(row);
                aj.push(j);
                av.push(-c);
            }
            rhs.push(e.constant);
        };
        let mut row = 0;
        for e in &linear {
            push(row, e);
            row += 1;
        }
        for cone in &cones {
            cone_types.push(SecondOrderConeT(cone.len()));
            for e in cone {
                push(row, e);
                row += 1;
            }
        }
        let a = CscMatrix::new_from_triplets(row, vars, ai, aj, av);
        let p = CscMatrix::zeros((vars, vars));
        // Iterative refinement of the KKT solves costs about a third of clarabel's time here and
        // the candidate is checked against the grid model anyway: it is only turned on to
        // retry a solve that failed without it.
        let x = [false, true].into_iter().find_map(|refine| {
            let settings = DefaultSettings {
                verbose: false,
                max_iter: 200,
                iterative_refinement_enable: refine,
                ..DefaultSettings::default()
            };
            let mut solver =
                DefaultSolver::new(&p, &objective, &a, &rhs, &cone_types, settings).ok()?;
            solver.solve();
            matches!(
                solver.solution.status,
                SolverStatus::Solved | SolverStatus::AlmostSolved
            )
            .then(|| std::mem::take(&mut solver.solution.x))
        })?;
        let mut b = vec![0.0; n + 1];
        for p in 1..n {
            b[p] = x[beta_index(p)].max(0.0) * unit2;
        }
        // Without thermal rows and torque rows the subproblem is the grid model itself (the
        // velocity and acceleration rows are linear in b, the duration is convex): away from
        // the trust region's rows its solution is the grid model's optimum.
        let inside = (1..n).all(|p| {
            let ratio = x[beta_index(p)] / beta_bar[p];
            ratio < TRUST_FACTOR * (1.0 - TRUST_MARGIN) && ratio * TRUST_FACTOR > 1.0 + TRUST_MARGIN
        });
        Some((b, !thermal && torque_rows == 0 && inside))
    }

    /// Sequential convex programming from the model-feasible `start`: (speeds², iterations,
    /// status).
    fn iterate(
        &self,
        start: Vec<f64>,
        goal: Goal,
        max_iterations: usize,
        heat_scale: &[f64],
    ) -> (Vec<f64>, usize, SqpStatus) {
        let objective = |v: &ModelValue| match goal {
            Goal::Duration => v.duration,
            Goal::Budget => v.rows.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b)),
        };
        // The budget goal only keeps the limits; its objective is the largest row.
        let allowed = match goal {
            Goal::Duration => Some(self.budget),
            Goal::Budget => None,
        };
        let mut current = start;
        let mut value = self.evaluate(&current);
        let mut iterations = 0;
        let mut status = SqpStatus::MaxIterations;
        let mut previous_gain = f64::INFINITY;
        while iterations < max_iterations {
            iterations += 1;
            // Thermal rows far under the budget are left out of the screened solves (the
            // limits alone shape the motion); a candidate that breaks one brings them back.
            let mut screen = Screen {
                fraction: ROW_SCREEN,
                near: Vec::new(),
                thermal: goal == Goal::Budget
                    || value
                        .rows
                        .iter()
                        .zip(&self.headroom)
                        .any(|(r, h)| *r > self.budget - THERMAL_SCREEN * h * value.duration),
            };
            let mut screened = None;
            for _ in 0..SCREEN_ROUNDS {
                let Some((b, exact)) = self.step(&current, goal, heat_scale, Some(&screen)) else {
                    break;
                };
                let trial = self.evaluate(&b);
                // With the thermal rows kept, the viscous heating is left to the backtracking.
                let thermal_holds = screen.thermal || self.feasible(&trial, allowed);
                if trial.limits_hold() && thermal_holds {
                    screened = Some((b, exact));
                    break;
                }
                screen.thermal |= !thermal_holds;
                if !trial.limits_hold() {
                    screen.near.push(b);
                }
            }
            let Some((candidate, exact)) =
                screened.or_else(|| self.step(&current, goal, heat_scale, None))
            else {
                status = SqpStatus::NoProgress;
                break;
            };
            let scale = match goal {
                Goal::Duration => value.duration,
                Goal::Budget => {
                    self.headroom.iter().fold(0.0f64, |a, &h| a.max(h)) * value.duration
                }
            };
            // The viscous heating is linearized, not bounded: halve a step it spoils.
            let mut accepted = None;
            let mut theta = 1.0;
            for _ in 0..=MAX_BACKTRACKS {
                let trial: Vec<f64> = current
                    .iter()
                    .zip(&candidate)
                    .map(|(c, n)| c + theta * (n - c))
                    .collect();
                let trial_value = self.evaluate(&trial);
                // Near the optimum the gain is rounding, of either sign.
                if self.feasible(&trial_value, allowed)
                    && objective(&trial_value) <= objective(&value) + CONVERGENCE_TOLERANCE * scale
                {
                    accepted = Some((trial, trial_value));
                    break;
                }
                theta *= 0.5;
            }
            let Some((next, next_value)) = accepted else {
                status = SqpStatus::NoProgress;
                break;
            };
            let gain = objective(&value) - objective(&next_value);
            // The whole step of an exact subproblem is the grid model's optimum.
            let optimal = exact && theta == 1.0 && self.feasible(&next_value, allowed);
            if gain > 0.0 {
                current = next;
                value = next_value;
            }
            let ratio = gain / previous_gain;
            let remaining = (gain > 0.0 && previous_gain.is_finite() && ratio < GEOMETRIC_RATIO)
                .then(|| gain * ratio / (1.0 - ratio));
            previous_gain = gain;
            if optimal
                || gain <= CONVERGENCE_TOLERANCE * scale
                || remaining.is_some_and(|r| r <= REMAINING_TOLERANCE * scale)
            {
                status = SqpStatus::Converged;
                break;
            }
        }
        (current, iterations, status)
    }
}

/// Grid abscissae s_i = (1 − cos(πi/N))/2 of `count` points.
pub fn chebyshev_grid(count: usize) -> Vec<f64> {
    let n = count - 1;
    (0..count)
        .map(|i| {
            if i == 0 {
                0.0
            } else if i == n {
                1.0
            } else {
                0.5 * (1.0 - (std::f64::consts::PI * i as f64 / n as f64).cos())
            }
        })
        .collect()
}

/// Speeds² of the one-third trapezoid of duration 1 at the abscissae [1/s²]:
/// accelerate at 4.5 to 1.5 by λ = 1/4, cruise, decelerate from λ = 3/4.
fn trapezoid_speeds_sq(abscissae: &[f64]) -> Vec<f64> {
    abscissae
        .iter()
        .map(|&s| (9.0 * s).min(2.25).min(9.0 * (1.0 - s)).max(0.0))
        .collect()
}

/// Fastest motion along `dynamics`' path under the thermal budget `budget` [K·s] of problem
/// (6) and the enforced joint `limits` (one per axis, or none), by sequential convex
/// programming on a grid of `settings.grid_points`.
pub fn convex_optimum(
    dynamics: &dyn PathDynamics,
    thermal: &ThermalModel,
    budget: f64,
    limits: &[JointLimits],
    settings: &ConvexSettings,
) -> Result<ConvexOutcome, ProfileError> {
    finite("budget", budget)?;
    let axes = dynamics.axes();
    shape("thermal.axes", axes, thermal.axes())?;
    if !(MIN_GRID_POINTS..=MAX_GRID_POINTS).contains(&settings.grid_points) {
        return Err(ProfileError::OutOfRange {
            field: "settings.grid_points".into(),
            value: settings.grid_points as f64,
            requirement: "must be in [8, 8192]",
        });
    }
    if settings.max_iterations == 0 {
        return Err(ProfileError::OutOfRange {
            field: "settings.max_iterations".into(),
            value: 0.0,
            requirement: "must be >= 1",
        });
    }
    if !limits.is_empty() {
        shape("limits", axes, limits.len())?;
        for (k, l) in limits.iter().enumerate() {
            l.validate(&format!("limits[{k}]"))?;
        }
    }
    let abscissae = chebyshev_grid(settings.grid_points);
    let points: Vec<PointTerms> = abscissae
        .iter()
        .map(|&s| {
            let t = dynamics.terms(s);
            let curvature = dynamics.path().second_derivative(s);
            let v = |x: &nalgebra::DVector<f64>| x.iter().copied().collect::<Vec<f64>>();
            PointTerms {
                tangent: v(&t.tangent),
                curvature: v(&curvature),
                inertia: v(&t.inertia),
                quadratic: v(&t.quadratic),
                viscous: v(&t.viscous),
                constant: v(&(&t.coulomb + &t.gravity)),
            }
        })
        .collect();
    let per_axis = |enforced: bool, get: fn(&JointLimits) -> f64| {
        (enforced && !limits.is_empty()).then(|| limits.iter().map(get).collect::<Vec<f64>>())
    };
    let problem = GridProblem {
        steps: abscissae.windows(2).map(|w| w[1] - w[0]).collect(),
        abscissae,
        axes,
        points,
        thermal,
        headroom: thermal.headroom().iter().copied().collect(),
        budget,
        velocity: per_axis(settings.enforce_velocity, |l| l.velocity),
        acceleration: per_axis(settings.enforce_acceleration, JointLimits::either_way),
        torque: per_axis(settings.enforce_torque, |l| l.torque),
    };

    // Feasible start by dichotomy on the stretch κ of the trapezoid (§4.2.2): b = b_T/κ².
    let shape_sq = trapezoid_speeds_sq(&problem.abscissae);
    let scaled =
        |kappa: f64| -> Vec<f64> { shape_sq.iter().map(|b| b / (kappa * kappa)).collect() };
    let fits = |kappa: f64, budget: Option<f64>| {
        problem.feasible(&problem.evaluate(&scaled(kappa)), budget)
    };
    let exponents =
        (0..=2 * MAX_STRETCH_EXPONENT).map(|e| if e % 2 == 1 { (e + 1) / 2 } else { -(e / 2) });
    let find = |budget: Option<f64>| -> Option<f64> {
        let mut high = exponents
            .clone()
            .map(|e| 2f64.powi(e))
            .find(|&k| fits(k, budget))?;
        let mut low = 0.5 * high;
        for _ in 0..MAX_STRETCH_EXPONENT {
            if !fits(low, budget) {
                break;
            }
            high = low;
            low *= 0.5;
        }
        for _ in 0..DICHOTOMY_STEPS {
            let mid = (low * high).sqrt();
            if fits(mid, budget) {
                high = mid;
            } else {
                low = mid;
            }
        }
        Some(high)
    };
    let heat_reference = |b: &[f64]| -> Vec<f64> {
        let n = problem.intervals();
        let mut peak = vec![0.0f64; axes];
        for i in 0..n {
            let accel = (b[i + 1] - b[i]) / (2.0 * problem.steps[i]);
            for (k, value) in peak.iter_mut().enumerate() {
                for p in [i, i + 1] {
                    *value = value.max(problem.torque(p, k, b[p], accel).abs());
                }
            }
        }
        let largest = peak.iter().fold(0.0f64, |a, &b| a.max(b));
        peak.iter()
            .map(|&v| {
                if v > 1e-9 * largest && v > 0.0 {
                    v
                } else {
                    largest.max(1.0)
                }
            })
            .collect()
    };
    let mut iterations = 0;
    let start = match find(Some(budget)) {
        Some(kappa) => scaled(kappa),
        None => {
            // No stretch of the trapezoid meets the budget: either the limits cannot be met at
            // all, or the smallest feasible budget is found by minimizing the largest row.
            let Some(kappa) = find(None) else {
                let slowest = problem.evaluate(&scaled(2f64.powi(MAX_STRETCH_EXPONENT)));
                let (k, p) = slowest.torque_place;
                return Err(ProfileError::Infeasible {
                    constraint: format!(
                        "torque of joint {k} at λ = {:.6} (Coulomb friction and gravity alone)",
                        problem.abscissae[p]
                    ),
                    budget,
                    smallest_budget: None,
                });
            };
            // Start from the stretch with the least largest row: every stretch from the
            // slowest one the limits allow up to 2^40 times slower, by factors of two.
            let largest_row = |kappa: f64| {
                problem
                    .evaluate(&scaled(kappa))
                    .rows
                    .iter()
                    .fold(f64::NEG_INFINITY, |a, &b| a.max(b))
            };
            let kappa = (0..=2 * MAX_STRETCH_EXPONENT)
                .map(|e| kappa * 2f64.powi(e))
                .min_by(|a, b| largest_row(*a).total_cmp(&largest_row(*b)))
                .unwrap_or(kappa);
            let start = scaled(kappa);
            let scale = heat_reference(&start);
            let (least, used, _) =
                problem.iterate(start, Goal::Budget, settings.max_iterations, &scale);
            iterations += used;
            let value = problem.evaluate(&least);
            let smallest = value.rows.iter().fold(f64::NEG_INFINITY, |a, &b| a.max(b));
            if smallest > budget {
                let worst = (0..value.rows.len())
                    .max_by(|&a, &b| value.rows[a].total_cmp(&value.rows[b]))
                    .unwrap_or(0);
                // The least row of the grid model; the law reaching it is checked densely, and
                // its own row is reported if larger.
                let dense = PiecewiseAccelerationLaw::new(
                    problem.abscissae.clone(),
                    least.iter().map(|b| b.sqrt()).collect(),
                )
                .map(|law| {
                    Profile {
                        law: TimeLaw::PiecewiseAcceleration(law),
                        active_limit: ActiveLimit::Thermal,
                    }
                    .evaluate(dynamics, thermal)
                    .constraint
                    .iter()
                    .fold(f64::NEG_INFINITY, |a, &b| a.max(b))
                })
                .unwrap_or(smallest);
                return Err(ProfileError::Infeasible {
                    constraint: format!("thermal point {worst}"),
                    budget,
                    smallest_budget: Some(smallest.max(dense)),
                });
            }
            least
        }
    };
    let start_duration = problem.evaluate(&start).duration;
    let scale = heat_reference(&start);
    let (best, used, status) =
        problem.iterate(start, Goal::Duration, settings.max_iterations, &scale);
    iterations += used;
    let value = problem.evaluate(&best);
    let active_limit = active_limit(&problem, &value);

    let checks = LimitSet {
        velocity: problem
            .velocity
            .as_ref()
            .map(|v| nalgebra::DVector::from_vec(v.clone())),
        acceleration: problem
            .acceleration
            .as_ref()
            .map(|v| nalgebra::DVector::from_vec(v.clone())),
        deceleration: None,
        torque: problem
            .torque
            .as_ref()
            .map(|v| nalgebra::DVector::from_vec(v.clone())),
        position: None,
    };
    let law = PiecewiseAccelerationLaw::new(
        problem.abscissae.clone(),
        best.iter().map(|b| b.sqrt()).collect(),
    )?;
    let verify =
        |law: &PiecewiseAccelerationLaw| -> Result<(Profile, ProfileEvaluation), ProfileError> {
            let profile = Profile {
                law: TimeLaw::PiecewiseAcceleration(law.clone()),
                active_limit,
            };
            let evaluation = profile.verify(dynamics, &checks, Some((thermal, budget)))?;
            Ok((profile, evaluation))
        };
    let (profile, evaluation, safety_stretch) = match verify(&law) {
        Ok((p, e)) => (p, e, 1.0),
        Err(first_error) => {
            // Along a curved path or with varying dynamics the grid model misses what happens
            // between the grid points: slow the result down uniformly until the dense check passes.
            let mut found = None;
            for i in 0..24 {
                let kappa = 1.0 + 1e-6 * 2f64.powi(i);
                if verify(&law.stretched(kappa)?).is_ok() {
                    found = Some(kappa);
                    break;
                }
            }
            let Some(mut high) = found else {
                let slowest = Profile {
                    law: TimeLaw::PiecewiseAcceleration(law.stretched(1.0 + 1e-6 * 2f64.powi(23))?),
                    active_limit,
                };
                let enforced = |kind: LimitKind| match kind {
                    LimitKind::Velocity => settings.enforce_velocity,
                    LimitKind::Acceleration | LimitKind::Deceleration => {
                        settings.enforce_acceleration
                    }
                    LimitKind::Torque => settings.enforce_torque,
                };
                return match slowest
                    .limit_excesses(dynamics, limits)
                    .into_iter()
                    .find(|e| enforced(e.quantity))
                {
                    Some(excess) => Err(ProfileError::LimitExceeded {
                        excess,
                        advice: "no slower motion along the grid respects it either".into(),
                    }),
                    None => Err(first_error),
                };
            };
            let mut low = 1.0;
            for _ in 0..DICHOTOMY_STEPS / 2 {
                let mid = 0.5 * (low + high);
                if verify(&law.stretched(mid)?).is_ok() {
                    high = mid;
                } else {
                    low = mid;
                }
            }
            let (p, e) = verify(&law.stretched(high)?)?;
            (p, e, high)
        }
    };
    Ok(ConvexOutcome {
        profile,
        evaluation,
        status,
        iterations,
        start_duration,
        safety_stretch,
    })
}

/// The limit that shapes the grid solution: a thermal row at the budget first, then torque,
/// velocity, acceleration limits reached.
fn active_limit(problem: &GridProblem, value: &ModelValue) -> ActiveLimit {
    let thermal = value
        .rows
        .iter()
        .zip(&problem.headroom)
        .any(|(r, h)| *r > problem.budget - ACTIVE_TOLERANCE * h * value.duration);
    let reached = |kind: usize| value.limit_ratio[kind] > 1.0 - ACTIVE_TOLERANCE;
    if thermal {
        ActiveLimit::Thermal
    } else if reached(2) {
        ActiveLimit::Torque
    } else if reached(0) {
        ActiveLimit::Velocity
    } else if reached(1) {
        ActiveLimit::Acceleration
    } else {
        ActiveLimit::None
    }
}
