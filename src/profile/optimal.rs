//! Optimal spline time law (§4.2.1–4.2.2): the interval lengths h ∈ ℝ^{n−1} [s] of a cubic
//! spline λ(t) through fixed abscissae Λ_i minimize t_f = Σh subject to, per thermal point j,
//!
//!   Σ_k A_jk ∫Γ_k² dt + B_jk ∫q̇_k² dt − (T_max − γ − T_amb)_j Σh ≤ p      (35)/(6)
//!
//! and, optionally, |q̇_k| ≤ v_k, |q̈_k| ≤ a_k, |Γ_k| ≤ τ_k at every knot and at the middle
//! (in time) of every segment, with λ̇ ≥ 0 at the knots (the motion never backs up, as eq. 39
//! assumes). The returned profile is checked densely between those points; a small overshoot
//! there is removed by the least uniform slow-down that passes the check (reported).
//!
//! The integrals are Gauss–Legendre quadratures of order [`super::GAUSS_POINTS`] per segment — exact
//! along a straight path with constant dynamics (Γ² is then a polynomial of degree ≤ 8 in t),
//! unlike the trapezoid rule of eq. (36). The path terms m, c, f, g, Q', Q'' of eq. (37) are
//! evaluated once per solve at every knot and segment midpoint and interpolated quadratically
//! in λ inside each segment, which gives their λ-derivatives for the gradient; the returned
//! profile is then verified with the exact terms.
//!
//! Gradients (eq. 38–39, corrected): at a point of segment j at fixed fraction θ,
//! ∂Γ/∂h_k = m ∂λ̈/∂h_k + (2cλ̇ + F_v∘Q') ∂λ̇/∂h_k + (dΓ/dλ) ∂λ/∂h_k. Eq. (38) prints ∂λ̇ in
//! the first term where ∂λ̈ belongs, and eq. (39) ∂Λ_j/∂h_k (zero: the Λ_j are fixed) where
//! ∂Λ̇_j/∂h_k belongs; the last term vanishes at the knots. The derivatives of λ, λ̇, λ̈ in h
//! go through eq. (34) (see `spline.rs`).
//!
//! Knot placement: Λ_i = λ_T(i·t_f/(n−1)) for the trapezoid λ_T that accelerates, cruises and
//! decelerates for a third of the time each, i.e. knots uniform in time for a motion shaped
//! like the optimum; they crowd near both ends where λ moves slowly and the torque changes
//! most, which a uniform λ-grid would resolve poorly.
//!
//! Start (§4.2.2): the BANG-zero-BANG profile of the enforced joint limits (or the trapezoid
//! above when none is enforced) sampled at the knots, stretched or compressed by a factor κ
//! found by dichotomy so that it satisfies every constraint.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::bang_zero_bang::{BangZeroBang, BangZeroBangLimits, bang_zero_bang};
use super::error::{ProfileError, finite, shape};
use super::law::{ActiveLimit, LimitSet, Profile, ProfileEvaluation, TimeLaw, unit_gauss_rule};
use super::peaks::LimitKind;
use super::spline::{CubicSplineLaw, accelerations_with_sensitivity, segment_state};
use crate::model::{JointLimits, PathDynamics, ThermalModel};
use crate::optim::sqp::{
    self, HessianApproximation, SqpEvaluation, SqpProblem, SqpSettings, SqpStatus,
};

/// Fewest knots of a spline time law.
pub const MIN_KNOTS: usize = 4;
/// Most knots of a spline time law.
pub const MAX_KNOTS: usize = 512;
/// Smallest interval length, relative to the start's mean interval [-].
const MIN_INTERVAL_FRACTION: f64 = 1e-6;
/// Bisection steps of the feasible-start dichotomy (relative precision 2^-40 on κ).
const DICHOTOMY_STEPS: usize = 40;
/// Largest power of two tried when looking for a feasible stretch factor.
const MAX_STRETCH_EXPONENT: i32 = 40;
/// A constraint closer to its bound than this (scaled units) is reported active.
const ACTIVE_TOLERANCE: f64 = 1e-5;

/// Settings of the spline generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SplineSettings {
    /// Number of knots n (abscissae Λ_i), in [4, 512].
    pub knots: usize,
    /// Enforce the joint velocity limits (SQP rows at the knots and segment midpoints, exact
    /// peaks checked); `false` opts out. Moot without limits.
    pub enforce_velocity: bool,
    /// Enforce the joint acceleration limits, as the velocity limits; `false` opts out.
    pub enforce_acceleration: bool,
    /// Enforce the joint torque limits, Coulomb friction at 0⁺ and t_f⁻ included; `false` opts out.
    pub enforce_torque: bool,
    /// Most SQP iterations.
    pub max_iterations: usize,
}

impl Default for SplineSettings {
    fn default() -> Self {
        Self {
            knots: 32,
            enforce_velocity: true,
            enforce_acceleration: true,
            enforce_torque: true,
            max_iterations: 200,
        }
    }
}

/// The optimal spline profile and how the optimizer got there.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplineOutcome {
    /// The verified profile.
    pub profile: Profile,
    /// Its dense evaluation (integrals, constraint rows, temperatures, peaks).
    pub evaluation: ProfileEvaluation,
    /// Why the SQP stopped.
    pub status: SqpStatus,
    /// SQP iterations.
    pub iterations: usize,
    /// Duration of the feasible start [s].
    pub start_duration: f64,
    /// Factor ≥ 1 the SQP result had to be slowed by to pass the dense verification [-].
    pub safety_stretch: f64,
}

/// Knot abscissae uniform in time along the one-third trapezoid.
pub fn default_knots(count: usize) -> Vec<f64> {
    let law = third_trapezoid(1.0);
    let last = count - 1;
    (0..count)
        .map(|i| {
            if i == last {
                1.0
            } else {
                law.state(i as f64 / last as f64).position
            }
        })
        .collect()
}

/// BANG-zero-BANG law of duration `duration` [s] with three equal phases.
fn third_trapezoid(duration: f64) -> BangZeroBang {
    // v·(2t_f/3) = 1 and a = v/(t_f/3).
    let speed = 1.5 / duration;
    let accel = 3.0 * speed / duration;
    BangZeroBang {
        acceleration: accel,
        deceleration: accel,
        peak_speed: speed,
        accel_time: duration / 3.0,
        cruise_time: duration / 3.0,
        decel_time: duration / 3.0,
    }
}

/// The seven path fields of eq. (30–32, 37) stored per abscissa, axis-major.
const FIELDS: usize = 7;
const TANGENT: usize = 0;
const INERTIA: usize = 1;
const QUADRATIC: usize = 2;
const VISCOUS: usize = 3;
const COULOMB: usize = 4;
const GRAVITY: usize = 5;
const CURVATURE: usize = 6;

/// Kind of a row of the SQP constraints.
#[derive(Debug, Clone, Copy)]
enum Row {
    Thermal(usize),
    /// `point` 2i is knot i, 2i + 1 the middle (θ = 1/2) of segment i.
    Velocity {
        point: usize,
        axis: usize,
        sign: f64,
    },
    Acceleration {
        point: usize,
        axis: usize,
        sign: f64,
    },
    Torque {
        point: usize,
        axis: usize,
        sign: f64,
    },
    Monotone {
        knot: usize,
    },
}

/// Problem (6) over the interval lengths of a spline with fixed knots.
struct SplineProblem<'a> {
    knots: Vec<f64>,
    axes: usize,
    /// Fields at abscissae Λ_0, mid_0, Λ_1, mid_1, …, Λ_{n−1}: table[2i] at knot i.
    table: Vec<[Vec<f64>; FIELDS]>,
    thermal: &'a ThermalModel,
    headroom: DVector<f64>,
    budget: f64,
    rows: Vec<Row>,
    /// Scale of the thermal rows (headroom·t₀) [K·s].
    thermal_scale: DVector<f64>,
    /// Duration of the reference start, scale of the monotonicity rows [s].
    time_scale: f64,
    velocity: DVector<f64>,
    acceleration: DVector<f64>,
    torque: DVector<f64>,
    min_interval: f64,
}

/// Values of the fields and their λ-derivatives at one abscissa.
struct Local {
    value: [[f64; 8]; FIELDS],
    slope: [[f64; 8]; FIELDS],
}

impl<'a> SplineProblem<'a> {
    fn fields_at(dynamics: &dyn PathDynamics, s: f64) -> [Vec<f64>; FIELDS] {
        let t = dynamics.terms(s);
        let curvature = dynamics.path().second_derivative(s);
        let v = |x: &DVector<f64>| x.iter().copied().collect::<Vec<f64>>();
        [
            v(&t.tangent),
            v(&t.inertia),
            v(&t.quadratic),
            v(&t.viscous),
            v(&t.coulomb),
            v(&t.gravity),
            v(&curvature),
        ]
    }

    /// Quadratic interpolation of the fields inside segment j at abscissa λ.
    fn local(&self, j: usize, lambda: f64, out: &mut Local) {
        let x0 = self.knots[j];
        let x1 = self.knots[j + 1];
        let width = x1 - x0;
        let s = (lambda - x0) / width;
        let l0 = 2.0 * (s - 0.5) * (s - 1.0);
        let lm = -4.0 * s * (s - 1.0);
        let l1 = 2.0 * s * (s - 0.5);
        let d0 = (4.0 * s - 3.0) / width;
        let dm = (4.0 - 8.0 * s) / width;
        let d1 = (4.0 * s - 1.0) / width;
        let (a, m, b) = (
            &self.table[2 * j],
            &self.table[2 * j + 1],
            &self.table[2 * j + 2],
        );
        for f in 0..FIELDS {
            for k in 0..self.axes {
                out.value[f][k] = l0 * a[f][k] + lm * m[f][k] + l1 * b[f][k];
                out.slope[f][k] = d0 * a[f][k] + dm * m[f][k] + d1 * b[f][k];
            }
        }
    }

    fn evaluate_inner(&self, h: &[f64], with_gradient: bool) -> SqpEvaluation {
        let n = self.knots.len();
        let vars = n - 1;
        let axes = self.axes;
        let points = self.thermal.points();
        let (accel, sens) = accelerations_with_sensitivity(&self.knots, h, 0.0, 0.0);
        let duration: f64 = h.iter().sum();
        let a_mat = self.thermal.torque_resistance();
        let b_mat = self.thermal.velocity_resistance();
        let mut integral = vec![0.0; points];
        let mut grad_h = vec![vec![0.0; vars]; points];
        let mut grad_a = vec![vec![0.0; n]; points];
        let mut local = Local {
            value: [[0.0; 8]; FIELDS],
            slope: [[0.0; 8]; FIELDS],
        };
        let rule = unit_gauss_rule();
        let mut torque = [0.0; 8];
        let mut d_torque = [[0.0; 3]; 8];
        let mut qd = [0.0; 8];
        let mut d_qd = [[0.0; 3]; 8];
        for j in 0..vars {
            for &(theta, weight) in &rule {
                let seg = segment_state(
                    self.knots[j],
                    self.knots[j + 1],
                    h[j],
                    accel[j],
                    accel[j + 1],
                    theta,
                );
                let (lam, speed, acc) =
                    (seg.state.position, seg.state.speed, seg.state.acceleration);
                self.local(j, lam, &mut local);
                let v = &local.value;
                let sl = &local.slope;
                for k in 0..axes {
                    torque[k] = v[INERTIA][k] * acc
                        + v[QUADRATIC][k] * speed * speed
                        + v[VISCOUS][k] * speed
                        + v[COULOMB][k]
                        + v[GRAVITY][k];
                    d_torque[k] = [
                        sl[INERTIA][k] * acc
                            + sl[QUADRATIC][k] * speed * speed
                            + sl[VISCOUS][k] * speed
                            + sl[COULOMB][k]
                            + sl[GRAVITY][k],
                        2.0 * v[QUADRATIC][k] * speed + v[VISCOUS][k],
                        v[INERTIA][k],
                    ];
                    qd[k] = v[TANGENT][k] * speed;
                    d_qd[k] = [sl[TANGENT][k] * speed, v[TANGENT][k], 0.0];
                }
                let w = weight * h[j];
                for p in 0..points {
                    let mut f = 0.0;
                    let mut df = [0.0; 3];
                    for k in 0..axes {
                        let (ak, bk) = (a_mat[(p, k)], b_mat[(p, k)]);
                        f += ak * torque[k] * torque[k] + bk * qd[k] * qd[k];
                        for (c, d) in df.iter_mut().enumerate() {
                            *d += 2.0 * (ak * torque[k] * d_torque[k][c] + bk * qd[k] * d_qd[k][c]);
                        }
                    }
                    integral[p] += w * f;
                    if with_gradient {
                        let dot = |d: &[f64; 3]| df[0] * d[0] + df[1] * d[1] + df[2] * d[2];
                        grad_h[p][j] += weight * f + w * dot(&seg.d_h);
                        grad_a[p][j] += w * dot(&seg.d_a0);
                        grad_a[p][j + 1] += w * dot(&seg.d_a1);
                    }
                }
            }
        }
        let m = self.rows.len();
        let mut constraints = DVector::zeros(m);
        let mut jacobian = if with_gradient {
            DMatrix::zeros(m, vars)
        } else {
            DMatrix::zeros(0, 0)
        };
        for (r, row) in self.rows.iter().enumerate() {
            match *row {
                Row::Thermal(p) => {
                    let scale = self.thermal_scale[p];
                    constraints[r] =
                        (integral[p] - self.headroom[p] * duration - self.budget) / scale;
                    if with_gradient {
                        for k in 0..vars {
                            let mut g = grad_h[p][k] - self.headroom[p];
                            for i in 0..n {
                                g += grad_a[p][i] * sens[i][k];
                            }
                            jacobian[(r, k)] = g / scale;
                        }
                    }
                }
                Row::Velocity { point, axis, sign }
                | Row::Acceleration { point, axis, sign }
                | Row::Torque { point, axis, sign } => {
                    // Even points are knots, odd points segment midpoints (θ = 1/2).
                    let (seg_index, theta) = if point % 2 == 1 {
                        ((point - 1) / 2, 0.5)
                    } else if point / 2 + 1 < n {
                        (point / 2, 0.0)
                    } else {
                        (n - 2, 1.0)
                    };
                    let seg = segment_state(
                        self.knots[seg_index],
                        self.knots[seg_index + 1],
                        h[seg_index],
                        accel[seg_index],
                        accel[seg_index + 1],
                        theta,
                    );
                    self.local(seg_index, seg.state.position, &mut local);
                    let (f, sl) = (&local.value, &local.slope);
                    let (speed, acc) = (seg.state.speed, seg.state.acceleration);
                    let k = axis;
                    // (value, ∂/∂λ, ∂/∂λ̇, ∂/∂λ̈, limit)
                    let (value, d_pos, d_speed, d_acc, limit) = match *row {
                        Row::Velocity { .. } => (
                            f[TANGENT][k] * speed,
                            sl[TANGENT][k] * speed,
                            f[TANGENT][k],
                            0.0,
                            self.velocity[k],
                        ),
                        Row::Acceleration { .. } => (
                            f[CURVATURE][k] * speed * speed + f[TANGENT][k] * acc,
                            sl[CURVATURE][k] * speed * speed + sl[TANGENT][k] * acc,
                            2.0 * f[CURVATURE][k] * speed,
                            f[TANGENT][k],
                            self.acceleration[k],
                        ),
                        _ => (
                            f[INERTIA][k] * acc
                                + f[QUADRATIC][k] * speed * speed
                                + f[VISCOUS][k] * speed
                                + f[COULOMB][k]
                                + f[GRAVITY][k],
                            sl[INERTIA][k] * acc
                                + sl[QUADRATIC][k] * speed * speed
                                + sl[VISCOUS][k] * speed
                                + sl[COULOMB][k]
                                + sl[GRAVITY][k],
                            2.0 * f[QUADRATIC][k] * speed + f[VISCOUS][k],
                            f[INERTIA][k],
                            self.torque[k],
                        ),
                    };
                    constraints[r] = sign * value / limit - 1.0;
                    if with_gradient {
                        let scale = sign / limit;
                        self.knot_gradient(&mut jacobian, r, seg_index, &seg, &sens, |d| {
                            scale * (d_pos * d[0] + d_speed * d[1] + d_acc * d[2])
                        });
                    }
                }
                Row::Monotone { knot } => {
                    let seg = segment_state(
                        self.knots[knot],
                        self.knots[knot + 1],
                        h[knot],
                        accel[knot],
                        accel[knot + 1],
                        0.0,
                    );
                    constraints[r] = -seg.state.speed * self.time_scale;
                    if with_gradient {
                        let scale = -self.time_scale;
                        self.knot_gradient(&mut jacobian, r, knot, &seg, &sens, |d| scale * d[1]);
                    }
                }
            }
        }
        SqpEvaluation {
            objective: duration,
            gradient: DVector::from_element(vars, 1.0),
            constraints,
            jacobian,
        }
    }

    /// Row gradient of a quantity of segment j's state: explicit in h_j, through A elsewhere.
    fn knot_gradient(
        &self,
        jacobian: &mut DMatrix<f64>,
        row: usize,
        j: usize,
        seg: &super::spline::SegmentState,
        sens: &[Vec<f64>],
        project: impl Fn(&[f64; 3]) -> f64,
    ) {
        let vars = self.knots.len() - 1;
        let via_a0 = project(&seg.d_a0);
        let via_a1 = project(&seg.d_a1);
        for k in 0..vars {
            jacobian[(row, k)] = via_a0 * sens[j][k] + via_a1 * sens[j + 1][k];
        }
        jacobian[(row, j)] += project(&seg.d_h);
    }

    fn feasible(&self, h: &[f64]) -> bool {
        let eval = self.evaluate_inner(h, false);
        eval.constraints.iter().all(|&c| c <= 0.0)
    }
}

impl SqpProblem for SplineProblem<'_> {
    fn dimension(&self) -> usize {
        self.knots.len() - 1
    }

    fn constraint_count(&self) -> usize {
        self.rows.len()
    }

    fn lower_bounds(&self) -> DVector<f64> {
        DVector::from_element(self.knots.len() - 1, self.min_interval)
    }

    fn evaluate(&self, x: &DVector<f64>) -> SqpEvaluation {
        self.evaluate_inner(x.as_slice(), true)
    }
}

/// Fastest spline time law along `dynamics`' path under the thermal budget `budget` [K·s] of
/// problem (6); `limits` (one per joint, or empty when none is enforced) are the cell's joint
/// limits, all enforced unless the settings opt out of some.
pub fn optimal_spline(
    dynamics: &dyn PathDynamics,
    thermal: &ThermalModel,
    budget: f64,
    limits: &[JointLimits],
    settings: &SplineSettings,
) -> Result<SplineOutcome, ProfileError> {
    finite("budget", budget)?;
    let axes = dynamics.axes();
    shape("thermal.axes", axes, thermal.axes())?;
    if axes > 8 {
        return Err(ProfileError::Invalid {
            field: "robot".into(),
            reason: format!("the spline generator handles up to 8 axes, the robot has {axes}"),
        });
    }
    if !(MIN_KNOTS..=MAX_KNOTS).contains(&settings.knots) {
        return Err(ProfileError::OutOfRange {
            field: "settings.knots".into(),
            value: settings.knots as f64,
            requirement: "must be in [4, 512]",
        });
    }
    // Limits given are enforced unless a setting opts out; without limits there is none.
    let settings = &SplineSettings {
        enforce_velocity: settings.enforce_velocity && !limits.is_empty(),
        enforce_acceleration: settings.enforce_acceleration && !limits.is_empty(),
        enforce_torque: settings.enforce_torque && !limits.is_empty(),
        ..settings.clone()
    };
    let enforce_any =
        settings.enforce_velocity || settings.enforce_acceleration || settings.enforce_torque;
    if enforce_any {
        shape("limits", axes, limits.len())?;
        for (k, l) in limits.iter().enumerate() {
            l.validate(&format!("limits[{k}]"))?;
        }
    }
    let knots = default_knots(settings.knots);
    let n = knots.len();
    let per_axis = |get: fn(&JointLimits) -> f64| {
        DVector::from_fn(axes, |k, _| limits.get(k).map_or(f64::INFINITY, get))
    };

    // Start shape: the BANG-zero-BANG law of the enforced joint limits, else the trapezoid.
    let base_law = if settings.enforce_velocity || settings.enforce_acceleration {
        let velocity = per_axis(|l| l.velocity);
        let acceleration = per_axis(|l| l.acceleration);
        let deceleration = per_axis(JointLimits::braking);
        let big = |enforced: bool, v: &DVector<f64>| -> Vec<f64> {
            v.iter().map(|&x| if enforced { x } else { 1e12 }).collect()
        };
        let profile = bang_zero_bang(
            dynamics,
            &[],
            &BangZeroBangLimits::Joint {
                velocity: big(settings.enforce_velocity, &velocity),
                acceleration: big(settings.enforce_acceleration, &acceleration),
                deceleration: big(settings.enforce_acceleration, &deceleration),
            },
        )?;
        match profile.law {
            TimeLaw::BangZeroBang(law) => law,
            _ => unreachable!("bang_zero_bang returns a BANG-zero-BANG law"),
        }
    } else {
        third_trapezoid(1.0)
    };
    let base: Vec<f64> = knots
        .windows(2)
        .map(|w| base_law.time_at(w[1]) - base_law.time_at(w[0]))
        .collect();
    let base_duration: f64 = base.iter().sum();
    let floor = 1e-9 * base_duration;
    let base: Vec<f64> = base.iter().map(|h| h.max(floor)).collect();

    let mut table = Vec::with_capacity(2 * n - 1);
    for i in 0..n {
        table.push(SplineProblem::fields_at(dynamics, knots[i]));
        if i + 1 < n {
            table.push(SplineProblem::fields_at(
                dynamics,
                0.5 * (knots[i] + knots[i + 1]),
            ));
        }
    }
    let headroom = thermal.headroom();
    let mut rows: Vec<Row> = (0..thermal.points()).map(Row::Thermal).collect();
    for point in 0..2 * n - 1 {
        let boundary = point == 0 || point == 2 * n - 2;
        for axis in 0..axes {
            for sign in [1.0, -1.0] {
                if settings.enforce_velocity && !boundary {
                    rows.push(Row::Velocity { point, axis, sign });
                }
                if settings.enforce_acceleration {
                    rows.push(Row::Acceleration { point, axis, sign });
                }
                if settings.enforce_torque {
                    rows.push(Row::Torque { point, axis, sign });
                }
            }
        }
    }
    for knot in 1..n - 1 {
        rows.push(Row::Monotone { knot });
    }
    let mut problem = SplineProblem {
        knots: knots.clone(),
        axes,
        table,
        thermal,
        headroom: headroom.clone(),
        budget,
        rows,
        thermal_scale: headroom.map(|h| h * base_duration),
        time_scale: base_duration,
        velocity: per_axis(|l| l.velocity),
        acceleration: per_axis(JointLimits::either_way),
        torque: per_axis(|l| l.torque),
        min_interval: 0.0,
    };

    // Feasible start by dichotomy on the stretch factor κ (§4.2.2).
    let scaled = |kappa: f64| -> Vec<f64> { base.iter().map(|h| h * kappa).collect() };
    let mut feasible_kappa = None;
    for e in 0..=2 * MAX_STRETCH_EXPONENT {
        // 1, 2, 1/2, 4, 1/4, …
        let exponent = if e % 2 == 1 { (e + 1) / 2 } else { -(e / 2) };
        let kappa = 2f64.powi(exponent);
        if problem.feasible(&scaled(kappa)) {
            feasible_kappa = Some(kappa);
            break;
        }
    }
    let Some(mut high) = feasible_kappa else {
        let eval = problem.evaluate_inner(&scaled(1.0), false);
        let worst = (0..problem.rows.len())
            .max_by(|&a, &b| eval.constraints[a].total_cmp(&eval.constraints[b]))
            .unwrap_or(0);
        return Err(ProfileError::Infeasible {
            constraint: describe(&problem.rows[worst]),
            budget,
            smallest_budget: None,
        });
    };
    let mut low = 0.5 * high;
    for _ in 0..MAX_STRETCH_EXPONENT {
        if !problem.feasible(&scaled(low)) {
            break;
        }
        high = low;
        low *= 0.5;
    }
    for _ in 0..DICHOTOMY_STEPS {
        let mid = (low * high).sqrt();
        if problem.feasible(&scaled(mid)) {
            high = mid;
        } else {
            low = mid;
        }
    }
    let start = scaled(high);
    let start_duration: f64 = start.iter().sum();
    problem.min_interval = MIN_INTERVAL_FRACTION * start_duration / (n - 1) as f64;
    problem.thermal_scale = headroom.map(|h| h * start_duration);
    problem.time_scale = start_duration;

    let sqp_settings = SqpSettings {
        max_iterations: settings.max_iterations,
        hessian: HessianApproximation::FiniteDifferences,
        ..SqpSettings::default()
    };
    let result =
        sqp::minimize(&problem, DVector::from_vec(start.clone()), &sqp_settings).map_err(|e| {
            ProfileError::Invalid {
                field: "settings".into(),
                reason: e.to_string(),
            }
        })?;
    let mut best = result
        .best_feasible
        .as_ref()
        .map(|(x, _)| x.iter().copied().collect::<Vec<f64>>())
        .unwrap_or_else(|| start.clone());
    // The last iterate may sit a hair outside the feasible set (the SQP converges to the
    // boundary from both sides); the smallest uniform stretch that makes it feasible often beats
    // the best strictly feasible iterate.
    let last: Vec<f64> = result.x.iter().copied().collect();
    if result.evaluation.max_violation() > 0.0 {
        let stretched = |kappa: f64| -> Vec<f64> { last.iter().map(|h| h * kappa).collect() };
        let mut high = 1.0 + 1e-9;
        let mut found = false;
        for _ in 0..30 {
            if problem.feasible(&stretched(high)) {
                found = true;
                break;
            }
            high = 1.0 + 2.0 * (high - 1.0);
        }
        if found {
            let mut low = 1.0;
            for _ in 0..DICHOTOMY_STEPS {
                let mid = 0.5 * (low + high);
                if problem.feasible(&stretched(mid)) {
                    high = mid;
                } else {
                    low = mid;
                }
            }
            let candidate = stretched(high);
            if candidate.iter().sum::<f64>() < best.iter().sum::<f64>() {
                best = candidate;
            }
        }
    } else if result.evaluation.objective < best.iter().sum::<f64>() {
        best = last;
    }

    let checks = LimitSet {
        velocity: settings.enforce_velocity.then(|| problem.velocity.clone()),
        acceleration: settings
            .enforce_acceleration
            .then(|| problem.acceleration.clone()),
        deceleration: None,
        torque: settings.enforce_torque.then(|| problem.torque.clone()),
        position: None,
    };
    let final_eval = problem.evaluate_inner(&best, false);
    let active_limit = active_limit(&problem.rows, &final_eval.constraints);
    let build = |h: &[f64]| -> Result<Profile, ProfileError> {
        Ok(Profile {
            law: TimeLaw::Spline(CubicSplineLaw::new(knots.clone(), h.to_vec(), 0.0, 0.0)?),
            active_limit,
        })
    };
    let verify = |h: &[f64]| -> Result<(Profile, ProfileEvaluation), ProfileError> {
        let profile = build(h)?;
        let evaluation = profile.verify(dynamics, &checks, Some((thermal, budget)))?;
        Ok((profile, evaluation))
    };
    let (profile, evaluation, safety_stretch) = match verify(&best) {
        Ok((p, e)) => (p, e, 1.0),
        Err(first_error) => {
            // The model (interpolated terms, limits at knots and midpoints only) let a small violation
            // through: slow the result down uniformly until the dense check passes.
            let stretched = |kappa: f64| -> Vec<f64> { best.iter().map(|h| h * kappa).collect() };
            let mut found = None;
            for i in 0..20 {
                let kappa = 1.0 + 1e-4 * 2f64.powi(i);
                if verify(&stretched(kappa)).is_ok() {
                    found = Some(kappa);
                    break;
                }
            }
            let Some(mut high) = found else {
                // What no slow-down removes (Coulomb friction or gravity over a torque limit
                // between the knots) is a limit of the cell, not a fault of the request.
                let slowest = build(&stretched(1.0 + 1e-4 * 2f64.powi(19)))?;
                let enforced = |kind: LimitKind| match kind {
                    LimitKind::Velocity => settings.enforce_velocity,
                    LimitKind::Acceleration | LimitKind::Deceleration => {
                        settings.enforce_acceleration
                    }
                    LimitKind::Torque => settings.enforce_torque,
                };
                let excesses = slowest.limit_excesses(dynamics, limits);
                return match excesses.into_iter().find(|e| enforced(e.quantity)) {
                    Some(excess) => Err(ProfileError::LimitExceeded {
                        excess,
                        advice: "no slower spline respects it either".into(),
                    }),
                    None => Err(first_error),
                };
            };
            let mut low = 1.0;
            for _ in 0..DICHOTOMY_STEPS / 2 {
                let mid = 0.5 * (low + high);
                if verify(&stretched(mid)).is_ok() {
                    high = mid;
                } else {
                    low = mid;
                }
            }
            let (p, e) = verify(&stretched(high))?;
            (p, e, high)
        }
    };
    Ok(SplineOutcome {
        profile,
        evaluation,
        status: result.status,
        iterations: result.iterations,
        start_duration,
        safety_stretch,
    })
}

fn describe(row: &Row) -> String {
    match *row {
        Row::Thermal(p) => format!("thermal point {p}"),
        Row::Velocity { point, axis, .. } => {
            format!("velocity of joint {axis} at {}", place(point))
        }
        Row::Acceleration { point, axis, .. } => {
            format!("acceleration of joint {axis} at {}", place(point))
        }
        Row::Torque { point, axis, .. } => format!("torque of joint {axis} at {}", place(point)),
        Row::Monotone { knot } => format!("path speed at knot {knot}"),
    }
}

fn place(point: usize) -> String {
    if point.is_multiple_of(2) {
        format!("knot {}", point / 2)
    } else {
        format!("the middle of segment {}", point / 2)
    }
}

fn active_limit(rows: &[Row], constraints: &DVector<f64>) -> ActiveLimit {
    let active = |pred: &dyn Fn(&Row) -> bool| {
        rows.iter()
            .zip(constraints.iter())
            .any(|(r, &c)| pred(r) && c > -ACTIVE_TOLERANCE)
    };
    if active(&|r| matches!(r, Row::Thermal(_))) {
        ActiveLimit::Thermal
    } else if active(&|r| matches!(r, Row::Torque { .. })) {
        ActiveLimit::Torque
    } else if active(&|r| matches!(r, Row::Velocity { .. })) {
        ActiveLimit::Velocity
    } else if active(&|r| matches!(r, Row::Acceleration { .. })) {
        ActiveLimit::Acceleration
    } else {
        ActiveLimit::None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{LinearPath, ReducedPath, puma560, puma560_thermal};

    /// The analytic Jacobian (eq. 38–39 corrected, through eq. 34) against central differences
    /// of the constraint values, on the six-axis arm where the path terms vary along λ.
    #[test]
    fn jacobian_matches_finite_differences_on_a_six_axis_arm() {
        let arm = puma560();
        let limits = arm.limits().to_vec();
        let start = DVector::from_vec(vec![-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]);
        let end = DVector::from_vec(vec![1.2, 0.3, -0.5, 0.9, -0.4, 1.0]);
        let robot = ReducedPath::new(arm, LinearPath::new(start, end).unwrap()).unwrap();
        let thermal = puma560_thermal();
        let knots = default_knots(9);
        let n = knots.len();
        let mut table = Vec::new();
        for i in 0..n {
            table.push(SplineProblem::fields_at(&robot, knots[i]));
            if i + 1 < n {
                table.push(SplineProblem::fields_at(
                    &robot,
                    0.5 * (knots[i] + knots[i + 1]),
                ));
            }
        }
        let mut rows: Vec<Row> = (0..thermal.points()).map(Row::Thermal).collect();
        for point in 1..2 * n - 2 {
            for axis in 0..6 {
                rows.push(Row::Velocity {
                    point,
                    axis,
                    sign: 1.0,
                });
                rows.push(Row::Acceleration {
                    point,
                    axis,
                    sign: -1.0,
                });
                rows.push(Row::Torque {
                    point,
                    axis,
                    sign: 1.0,
                });
            }
        }
        rows.push(Row::Monotone { knot: 3 });
        let per_axis = |f: fn(&JointLimits) -> f64| DVector::from_fn(6, |k, _| f(&limits[k]));
        let headroom = thermal.headroom();
        let problem = SplineProblem {
            knots,
            axes: 6,
            table,
            thermal: &thermal,
            headroom: headroom.clone(),
            budget: 1.0,
            rows,
            thermal_scale: headroom.map(|h| h * 0.8),
            time_scale: 0.8,
            velocity: per_axis(|l| l.velocity),
            acceleration: per_axis(JointLimits::either_way),
            torque: per_axis(|l| l.torque),
            min_interval: 0.0,
        };
        let h: Vec<f64> = (0..n - 1)
            .map(|j| 0.08 + 0.01 * ((j * 7) % 5) as f64)
            .collect();
        let eval = problem.evaluate_inner(&h, true);
        for k in 0..n - 1 {
            let step = 1e-6;
            let mut hp = h.clone();
            hp[k] += step;
            let mut hm = h.clone();
            hm[k] -= step;
            let cp = problem.evaluate_inner(&hp, false).constraints;
            let cm = problem.evaluate_inner(&hm, false).constraints;
            for r in 0..problem.rows.len() {
                let fd = (cp[r] - cm[r]) / (2.0 * step);
                let an = eval.jacobian[(r, k)];
                assert!(
                    (fd - an).abs() <= 1e-5 * (1.0 + fd.abs()),
                    "row {r} ({}) h[{k}]: analytic {an} vs finite differences {fd}",
                    describe(&problem.rows[r])
                );
            }
        }
    }

    #[test]
    fn default_knots_increase_from_0_to_1_and_crowd_at_the_ends() {
        let knots = default_knots(16);
        assert_eq!(knots[0], 0.0);
        assert_eq!(knots[15], 1.0);
        assert!(knots.windows(2).all(|w| w[1] > w[0]));
        assert!(knots[1] - knots[0] < knots[8] - knots[7]);
    }
}
