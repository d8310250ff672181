//! Analytic thermal optimum of one axis (§4.1.2): the fastest motion of an axis with the
//! dynamics of eq. (8), Γ = Jq̈ + F_v q̇ + F_s, from rest to rest, under the thermal budget of
//! problem (6): ∫(aΓ² + bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p.
//!
//! Written along the abscissa λ (q = q₀ + λΔq) the dynamics keep the form of eq. (8) with
//! m = JΔq, f = F_vΔq, s = F_s·sign(Δq), and b' = bΔq². For a fixed duration the
//! Euler–Lagrange equation of the isoperimetric problem (12) is, in the path speed x = λ̇,
//! x'' − r x = C with r = (af² + b')/(am²) (eq. 20 — the paper prints q̈ where the third
//! derivative q⃛ belongs, and C lacks the factor t_f of its λ₂ term; neither changes the
//! solution). With x(0) = x(t_f) = 0 and ∫x = 1 the solution (21–22) is symmetric:
//!
//!   x(t) = sinh(ut/2)·sinh(u(t_f − t)/2) / Ψ,  u = √r,  Ψ = ∫₀^{t_f} sinh(ut/2) sinh(u(t_f − t)/2) dt,
//!
//! which is eq. (22) rewritten (ν = −ζ coth(u t_f/2) < 0, C = rν, checked in the tests).
//! With y = u t_f/2 and E₁ = y cosh y − sinh y, E₂ = 2y cosh²y − 3 sinh y cosh y + y,
//! E₃ = sinh y cosh y − y the integrals are closed form:
//! ∫x² = y E₂/(2 t_f E₁²), ∫ẋ² = 2y³E₃/(t_f³ E₁²), and the thermal row is
//! G(t_f) = a(m²∫ẋ² + f²∫x² + s² t_f + 2fs) + b'∫x² − h t_f (∫xẋ = ∫ẋ = 0).
//! G is the least heating of any motion of duration t_f, so the optimum is the smallest root of
//! G(t_f) = p, found by bracketing and Brent's method. When a s² ≥ h (Coulomb friction alone
//! eats the headroom) G has a minimum; below it no motion exists and its value is the smallest
//! feasible budget.
//!
//! Transversality (15) is stated at t = 0; for a free final time it belongs at t_f (the same
//! here by symmetry). With the constraint written as in problem (6) it gives the multiplier
//! μ = 1/(a m² λ̈(t_f)² + h − a s²), and μ = −1/G'(t_f) — a test checks this identity.

use serde::{Deserialize, Serialize};

use super::error::{ProfileError, finite};
use super::law::{ActiveLimit, LimitSet, PathState, Profile, TimeLaw};
use crate::model::{JointLimits, PathDynamics, ThermalModel};

/// Below this y = u t_f/2 the hyperbolic functions are replaced by their Taylor series.
const SERIES_THRESHOLD: f64 = 1.0;
/// Relative tolerance on t_f of the root finder.
pub const ROOT_TOLERANCE: f64 = 1e-13;
/// Relative tolerance for "constant" path terms of a single axis.
const CONSTANT_TERMS_TOLERANCE: f64 = 1e-9;
/// Most bracket expansions before a budget is declared out of reach.
const MAX_BRACKET_STEPS: usize = 400;

/// The analytic optimal time law along λ: x(t) = ψ(t)/Ψ with rate u = √r.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AnalyticLaw {
    /// Duration t_f [s].
    pub duration: f64,
    /// Rate u = √r of eq. (20–21) [1/s].
    pub rate: f64,
}

impl AnalyticLaw {
    /// The optimal law shape of eq. (21–22) for a duration [s] and rate u = √r [1/s].
    pub fn new(duration: f64, rate: f64) -> Result<Self, ProfileError> {
        super::error::positive("duration", duration)?;
        finite("rate", rate)?;
        if rate < 0.0 {
            return Err(ProfileError::OutOfRange {
                field: "rate".into(),
                value: rate,
                requirement: "must be >= 0",
            });
        }
        Ok(Self { duration, rate })
    }

    /// Duration [s].
    pub fn duration(&self) -> f64 {
        self.duration
    }

    fn half_angle(&self) -> f64 {
        0.5 * self.rate * self.duration
    }

    /// Ψ = ∫ψ dt with ψ = sinh(ut/2) sinh(u(t_f − t)/2)/cosh y, in units of u² for small y.
    fn normalizer(&self) -> f64 {
        let y = self.half_angle();
        let tf = self.duration;
        if y < SERIES_THRESHOLD {
            // Ψ = (t_f/2)(y − tanh y)/y = (t_f/2) y² e₁(y)/cosh y
            0.5 * tf * y * y * series_e1(y) / y.cosh()
        } else {
            0.5 * tf * (y - y.tanh()) / y
        }
    }

    /// λ, λ̇, λ̈ at `t` in [0, t_f].
    pub fn state(&self, t: f64) -> PathState {
        let tf = self.duration;
        let y = self.half_angle();
        if y < 1e-6 {
            // r = 0 or nearly: the parabolic speed 6t(t_f − t)/t_f³ (error O(y²)).
            let s = t / tf;
            return PathState {
                position: s * s * (3.0 - 2.0 * s),
                speed: 6.0 * s * (1.0 - s) / tf,
                acceleration: 6.0 * (1.0 - 2.0 * s) / (tf * tf),
            };
        }
        let u = self.rate;
        let norm = self.normalizer();
        let psi =
            |t: f64| (-u * t).exp_m1() * (-u * (tf - t)).exp_m1() / (2.0 * (1.0 + (-u * tf).exp()));
        let speed = psi(t) / norm;
        let acceleration = 0.5 * u * scaled_sinh(u * (0.5 * tf - t), y) / norm;
        // λ is odd about t_f/2 (λ(t_f − t) = 1 − λ(t)), which keeps λ(t_f) = 1 exact.
        let (mirror, tt) = if t > 0.5 * tf {
            (true, tf - t)
        } else {
            (false, t)
        };
        let partial = if y < SERIES_THRESHOLD {
            gauss_integral(&psi, tt) / norm
        } else {
            let num = tt - (scaled_sinh(u * (tt - 0.5 * tf), y) + y.tanh()) / u;
            num / (tf - 2.0 * y.tanh() / u)
        };
        let position = if mirror { 1.0 - partial } else { partial };
        PathState {
            position,
            speed,
            acceleration,
        }
    }

    /// Quadrature pieces [s]: graded towards both ends where the speed has layers of width 1/u.
    pub fn breakpoints(&self) -> Vec<f64> {
        let tf = self.duration;
        let half = 0.5 * tf;
        let mut left = vec![0.0];
        if self.rate > 0.0 {
            let mut w = 0.25 / self.rate;
            while w < half && left.len() < 64 {
                left.push(w);
                w *= 2.0;
            }
        }
        left.push(half);
        let mut out = left.clone();
        for &t in left.iter().rev().skip(1) {
            out.push(tf - t);
        }
        out
    }

    /// ∫λ̇² dt [1/s] and ∫λ̈² dt [1/s³] in closed form.
    pub fn integrals(&self) -> (f64, f64) {
        let tf = self.duration;
        let y = self.half_angle();
        let (speed_ratio, accel_ratio) = if y < SERIES_THRESHOLD {
            let e1 = series_e1(y);
            (series_e2(y) / (e1 * e1), series_e3(y) / (e1 * e1))
        } else {
            let th = y.tanh();
            let sech2 = 1.0 / (y.cosh() * y.cosh());
            let e1 = y - th;
            let e2 = 2.0 * y - 3.0 * th + y * sech2;
            let e3 = th - y * sech2;
            (y * e2 / (e1 * e1), y * y * y * e3 / (e1 * e1))
        };
        (speed_ratio / (2.0 * tf), 2.0 * accel_ratio / (tf * tf * tf))
    }
}

/// sinh(z)/cosh(y) for |z| ≤ y without overflow.
fn scaled_sinh(z: f64, y: f64) -> f64 {
    let a = z.abs();
    z.signum() * (a - y).exp() * -(-2.0 * a).exp_m1() / (1.0 + (-2.0 * y).exp())
}

/// ∫₀^t f by two panels of the 5-point Gauss–Legendre rule; f is entire and smooth here.
fn gauss_integral(f: &dyn Fn(f64) -> f64, t: f64) -> f64 {
    let rule = super::law::unit_gauss_rule();
    let half = 0.5 * t;
    let mut sum = 0.0;
    for p in 0..2 {
        for &(node, weight) in &rule {
            sum += weight * half * f((p as f64 + node) * half);
        }
    }
    sum
}

/// Sums Σ_k coef(k) y^{2(k − k₀)} for k from k₀ until the terms vanish.
fn series(y: f64, first: usize, coef: impl Fn(usize) -> f64) -> f64 {
    let y2 = y * y;
    let mut sum = 0.0;
    let mut power = 1.0;
    for k in first..first + 30 {
        let term = coef(k) * power;
        sum += term;
        if term.abs() < 1e-18 * sum.abs() {
            break;
        }
        power *= y2;
    }
    sum
}

fn factorial(n: usize) -> f64 {
    (1..=n).map(|i| i as f64).product()
}

/// e₁ = E₁/y³ = Σ_{k≥1} 2k y^{2k−2}/(2k+1)!.
fn series_e1(y: f64) -> f64 {
    series(y, 1, |k| 2.0 * k as f64 / factorial(2 * k + 1))
}

/// e₂ = E₂/y⁵ = Σ_{k≥2} 2^{2k+1}(k−1) y^{2k−4}/(2k+1)!.
fn series_e2(y: f64) -> f64 {
    series(y, 2, |k| {
        2f64.powi(2 * k as i32 + 1) * (k - 1) as f64 / factorial(2 * k + 1)
    })
}

/// e₃ = E₃/y³ = Σ_{k≥1} 2^{2k} y^{2k−2}/(2k+1)!.
fn series_e3(y: f64) -> f64 {
    series(y, 1, |k| 2f64.powi(2 * k as i32) / factorial(2 * k + 1))
}

/// Constants of one axis along its path and of one thermal point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct AxisThermal {
    /// m = JΔq [N·m].
    pub inertia: f64,
    /// f = F_vΔq [N·m·s].
    pub viscous: f64,
    /// s = F_s sign(Δq) [N·m].
    pub coulomb: f64,
    /// a = A_j0 [K/(N·m)²].
    pub torque_resistance: f64,
    /// b' = B_j0 Δq² [K·s²].
    pub speed_resistance: f64,
    /// h = T_max − γ − T_amb [K].
    pub headroom: f64,
}

impl AxisThermal {
    /// u = √r, r = (a f² + b')/(a m²) of eq. (20) [1/s].
    pub fn rate(&self) -> f64 {
        let a = self.torque_resistance;
        ((a * self.viscous.powi(2) + self.speed_resistance) / (a * self.inertia.powi(2))).sqrt()
    }

    /// Row of problem (6) for a law of duration t_f and rate u [K·s].
    pub fn row(&self, law: &AnalyticLaw) -> f64 {
        let (speed_sq, accel_sq) = law.integrals();
        let tf = law.duration;
        let a = self.torque_resistance;
        let torque_sq = self.inertia.powi(2) * accel_sq
            + self.viscous.powi(2) * speed_sq
            + self.coulomb.powi(2) * tf
            + 2.0 * self.viscous * self.coulomb;
        a * torque_sq + self.speed_resistance * speed_sq - self.headroom * tf
    }

    /// G(t_f): least heating row over all motions of duration t_f [K·s].
    pub fn least_row(&self, duration: f64) -> f64 {
        self.row(&AnalyticLaw {
            duration,
            rate: self.rate(),
        })
    }
}

/// Reads the constants of eq. (8) off a single-axis path with constant terms.
pub(crate) fn single_axis_terms(
    dynamics: &dyn PathDynamics,
) -> Result<(f64, f64, f64, f64), ProfileError> {
    if dynamics.axes() != 1 {
        return Err(ProfileError::Invalid {
            field: "robot".into(),
            reason: format!(
                "the analytic optimum is for one axis, the robot has {}",
                dynamics.axes()
            ),
        });
    }
    let t0 = dynamics.terms(0.0);
    for s in [0.25, 0.5, 1.0] {
        let t = dynamics.terms(s);
        let same =
            |a: f64, b: f64| (a - b).abs() <= CONSTANT_TERMS_TOLERANCE * a.abs().max(b.abs());
        let scale = t0.inertia[0].abs() + t0.viscous[0].abs() + t0.coulomb[0].abs();
        if !(same(t.inertia[0], t0.inertia[0])
            && same(t.viscous[0], t0.viscous[0])
            && same(t.coulomb[0], t0.coulomb[0])
            && same(t.tangent[0], t0.tangent[0])
            && t.quadratic[0].abs() <= CONSTANT_TERMS_TOLERANCE * scale
            && t.gravity[0].abs() <= CONSTANT_TERMS_TOLERANCE * scale)
        {
            return Err(ProfileError::Invalid {
                field: "path".into(),
                reason: "the analytic optimum needs the dynamics of eq. (8) along a straight \
                         path: constant inertia, no gravity, no centrifugal term"
                    .into(),
            });
        }
    }
    if t0.tangent[0] == 0.0 {
        return Err(ProfileError::Invalid {
            field: "path".into(),
            reason: "the path does not move the axis".into(),
        });
    }
    Ok((t0.tangent[0], t0.inertia[0], t0.viscous[0], t0.coulomb[0]))
}

/// Brent's method for f(x) = 0 on [a, b] with f(a) f(b) ≤ 0 (Brent 1973, ch. 4).
pub(crate) fn brent(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64, rel_tol: f64) -> f64 {
    let mut fa = f(a);
    let mut fb = f(b);
    if fa == 0.0 {
        return a;
    }
    if fb == 0.0 {
        return b;
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for _ in 0..200 {
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * rel_tol * b.abs();
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol * m.signum() };
        fb = f(b);
    }
    b
}

/// Golden-section minimum of a unimodal f on [a, b]: (argmin, min).
fn golden_minimum(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> (f64, f64) {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = b - ratio * (b - a);
    let mut x2 = a + ratio * (b - a);
    let (mut f1, mut f2) = (f(x1), f(x2));
    while (b - a) > 1e-10 * b.abs() {
        if f1 < f2 {
            b = x2;
            x2 = x1;
            f2 = f1;
            x1 = b - ratio * (b - a);
            f1 = f(x1);
        } else {
            a = x1;
            x1 = x2;
            f1 = f2;
            x2 = a + ratio * (b - a);
            f2 = f(x2);
        }
    }
    if f1 < f2 { (x1, f1) } else { (x2, f2) }
}

/// Outcome of the duration search for one thermal point.
enum Duration {
    Found(f64),
    Infeasible(Option<f64>),
}

/// Smallest t_f with G(t_f) ≤ budget for one point.
fn optimal_duration(axis: &AxisThermal, budget: f64) -> Duration {
    let g = |t: f64| axis.least_row(t) - budget;
    // Scale where the inertial heating a m²·12/t³ equals the headroom h·t.
    let mut t = (12.0 * axis.torque_resistance * axis.inertia.powi(2) / axis.headroom).powf(0.25);
    if !(t.is_finite() && t > 0.0) {
        t = 1.0;
    }
    let mut low = t;
    let mut steps = 0;
    while g(low) <= 0.0 {
        low *= 0.5;
        steps += 1;
        if steps > MAX_BRACKET_STEPS {
            return Duration::Found(low);
        }
    }
    let mut high = low;
    let mut previous = g(high);
    for _ in 0..MAX_BRACKET_STEPS {
        let next_t = high * 2.0;
        let next = g(next_t);
        if next <= 0.0 {
            return Duration::Found(brent(&g, high, next_t, ROOT_TOLERANCE));
        }
        if next > previous {
            // G rises again: Coulomb friction a·s² ≥ h dominates; G is convex, its minimum
            // lies in [high/2, 2·high].
            let mut left = 0.5 * high;
            for _ in 0..MAX_BRACKET_STEPS {
                if g(0.5 * left) >= g(left) {
                    break;
                }
                left *= 0.5;
            }
            let (arg, min) = golden_minimum(&g, left, next_t);
            if min <= 0.0 {
                let mut a = arg;
                while g(a) <= 0.0 {
                    a *= 0.5;
                }
                return Duration::Found(brent(&g, a, arg, ROOT_TOLERANCE));
            }
            return Duration::Infeasible(Some(min + budget));
        }
        high = next_t;
        previous = next;
    }
    Duration::Infeasible(None)
}

/// Analytic optimum (§4.1.2) of a single axis with the dynamics of eq. (8) along a straight
/// path, under the thermal budget `budget` [K·s] of problem (6). `limits` (empty or one entry)
/// are enforced: an optimum over a joint limit is [`ProfileError::LimitExceeded`].
pub fn analytic_optimum(
    dynamics: &dyn PathDynamics,
    thermal: &ThermalModel,
    budget: f64,
    limits: &[JointLimits],
) -> Result<Profile, ProfileError> {
    finite("budget", budget)?;
    let (tangent, inertia, viscous, coulomb) = single_axis_terms(dynamics)?;
    super::error::shape("thermal.axes", 1, thermal.axes())?;
    let headroom = thermal.headroom();
    let axes_of = |j: usize| AxisThermal {
        inertia,
        viscous,
        coulomb,
        torque_resistance: thermal.torque_resistance()[(j, 0)],
        speed_resistance: thermal.velocity_resistance()[(j, 0)] * tangent * tangent,
        headroom: headroom[j],
    };
    let mut best: Option<(usize, f64)> = None;
    for j in 0..thermal.points() {
        let axis = axes_of(j);
        if !(axis.torque_resistance > 0.0) {
            continue;
        }
        match optimal_duration(&axis, budget) {
            Duration::Found(t) => {
                if best.is_none_or(|(_, bt)| t > bt) {
                    best = Some((j, t));
                }
            }
            Duration::Infeasible(smallest) => {
                return Err(ProfileError::Infeasible {
                    constraint: format!("thermal point {j}"),
                    budget,
                    smallest_budget: if thermal.points() == 1 {
                        smallest
                    } else {
                        None
                    },
                });
            }
        }
    }
    let Some((active, duration)) = best else {
        return Err(ProfileError::Invalid {
            field: "thermal.a".into(),
            reason: "no thermal point sees the axis torque (a = 0): the thermal optimum is \
                     undefined"
                .into(),
        });
    };
    let law = AnalyticLaw::new(duration, axes_of(active).rate())?;
    for j in 0..thermal.points() {
        let row = axes_of(j).row(&law);
        if row > budget + super::law::THERMAL_TOLERANCE * headroom[j] * duration {
            return Err(ProfileError::Invalid {
                field: "thermal".into(),
                reason: format!(
                    "thermal points {active} and {j} are active together; the analytic optimum \
                     covers one active point, use the spline generator"
                ),
            });
        }
    }
    let profile = Profile {
        law: TimeLaw::Analytic(law),
        active_limit: ActiveLimit::Thermal,
    };
    if !limits.is_empty() {
        super::error::shape("limits", 1, limits.len())?;
        // The law is the thermal optimum only while no joint limit binds; past one, the
        // optimum under the limits is another law (the spline generator enforces them).
        if let Some(excess) = profile.limit_excesses(dynamics, limits).first() {
            return Err(ProfileError::LimitExceeded {
                excess: *excess,
                advice: "the analytic thermal optimum of §4.1 holds only while no joint limit \
                         binds; use the spline generator, which enforces the joint limits, a \
                         smaller budget, or joint_limits \"ignore\""
                    .into(),
            });
        }
    }
    let checks = if limits.is_empty() {
        LimitSet::default()
    } else {
        LimitSet::all(limits)
    };
    profile.verify(dynamics, &checks, Some((thermal, budget)))?;
    Ok(profile)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_match_closed_forms_at_the_switch() {
        let y: f64 = 1.0;
        let (c, s) = (y.cosh(), y.sinh());
        let e1 = (y * c - s) / y.powi(3);
        let e2 = (2.0 * y * c * c - 3.0 * s * c + y) / y.powi(5);
        let e3 = (s * c - y) / y.powi(3);
        assert!((series_e1(y) - e1).abs() < 1e-13 * e1);
        assert!((series_e2(y) - e2).abs() < 1e-12 * e2);
        assert!((series_e3(y) - e3).abs() < 1e-13 * e3);
    }

    #[test]
    fn integrals_are_continuous_across_the_series_switch() {
        let below = AnalyticLaw::new(2.0, 1.0 - 1e-9).unwrap().integrals();
        let above = AnalyticLaw::new(2.0, 1.0 + 1e-9).unwrap().integrals();
        assert!((below.0 - above.0).abs() < 1e-8 * below.0);
        assert!((below.1 - above.1).abs() < 1e-8 * below.1);
    }
}
