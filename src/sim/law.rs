//! The true cell's own reading of a motion's time law: λ(t), λ̇(t), λ̈(t) on [0, t_f] from the
//! public data of a [`TimeLaw`], without calling its methods, and the law's own smooth segments.
//!
//! - BANG-zero-BANG (§4.1, Fig. 4), from `acceleration` a, `deceleration` d, `peak_speed` v and
//!   the phase durations t_a, t_c, t_d: λ = at²/2 on [0, t_a]; λ = at_a²/2 + v(t − t_a) on
//!   [t_a, t_a + t_c]; λ = 1 − d r²/2 with r = t_f − t on the last phase.
//! - Cubic spline (§4.2.1, eq. 33), from the knots Λ_j, knot times t_j and knot accelerations
//!   A_j: on [t_j, t_{j+1}], τ = t − t_j, h = t_{j+1} − t_j,
//!   λ = (h−τ)³/(6h)A_j + τ³/(6h)A_{j+1} + (Λ_{j+1}/h − hA_{j+1}/6)τ + (Λ_j/h − hA_j/6)(h−τ).
//! - Analytic thermal optimum (§4.1.2, eq. 21–22), from the duration t_f and rate u = √r. The
//!   paper's λ̇ = ζ sinh(ut) + ν(cosh(ut) − 1) with its ζ, ν and Δq = 1 is, with y = u t_f/2,
//!   z = ut − y and E₁ = y cosh y − sinh y,
//!   λ̇ = u(cosh y − cosh z)/(2E₁), λ̈ = −u² sinh z/(2E₁),
//!   λ = [cosh y (w − sinh w) + sinh y (cosh w − 1)]/(2E₁), w = ut.
//!   For y < [`SERIES_THRESHOLD`] these are written with σ = t/t_f, sinhc x = sinh x / x and the
//!   series e₁ = E₁/y³, s₁(w) = (sinh w − w)/w³ (so r = 0 gives λ = 3σ² − 2σ³):
//!   λ̇ = (2/t_f)σ(1−σ) sinhc(yσ) sinhc(y(1−σ))/e₁, λ̈ = (2/t_f²)(1−2σ) sinhc z/e₁,
//!   λ = [2σ² sinhc y · sinhc²(w/2)/2 − 4σ³ cosh y · s₁(w)]/e₁;
//!   above it, divided through by cosh y so nothing overflows. λ is taken on σ ≤ 1/2 and
//!   mirrored, λ(t_f − t) = 1 − λ(t).
//!
//! - Piecewise-constant path acceleration (the convex generator), from the abscissae s_j,
//!   times t_j, speeds v_j and accelerations a_j: on [t_j, t_{j+1}], τ = t − t_j,
//!   λ = s_j + v_jτ + a_jτ²/2, λ̇ = v_j + a_jτ, λ̈ = a_j.
//!
//! A speed within rounding of 0 ([`REST_SPEED_TOLERANCE`]) is 0: the rests of a rest-to-rest
//! law stay rests, with no Coulomb friction.

use crate::profile::TimeLaw;

/// Below this y = u t_f/2 the analytic law is evaluated through its series forms [-].
pub(crate) const SERIES_THRESHOLD: f64 = 1.0;
/// A series stops when its term falls under this fraction of its sum [-].
const SERIES_CUTOFF: f64 = 1e-18;
/// Most terms of a series (converged long before for the arguments below 1 it sees).
const SERIES_MAX_TERMS: usize = 40;
/// A path speed with |λ̇|·t_f at most this is rounding of a rest and is taken as 0, so that
/// sign(q̇) = 0 (no Coulomb friction) where a rest-to-rest spline starts and stops [-].
pub(crate) const REST_SPEED_TOLERANCE: f64 = 1e-12;
/// Distances from each end of an analytic law, in units of 1/u, where it is cut into segments:
/// its speed has boundary layers of width ~1/u there.
const ANALYTIC_LAYER_CUTS: [f64; 2] = [1.0, 8.0];

/// λ, λ̇, λ̈ at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct LawPoint {
    /// Abscissa λ [-].
    pub position: f64,
    /// Path speed λ̇ [1/s].
    pub speed: f64,
    /// Path acceleration λ̈ [1/s²].
    pub acceleration: f64,
}

/// A smooth segment [start, end] of a law and the formula that holds on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    /// Start [s].
    pub start: f64,
    /// End [s].
    pub end: f64,
    /// Formula: the phase (0, 1, 2) of a BANG-zero-BANG law, the interval j of a spline, 0 for
    /// the analytic law.
    pub formula: usize,
}

/// A time law as the true cell runs it.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum MotionLaw {
    /// Accelerate, cruise, decelerate.
    BangZeroBang {
        /// a [1/s²].
        acceleration: f64,
        /// d [1/s²].
        deceleration: f64,
        /// v [1/s].
        peak_speed: f64,
        /// t_a, t_c, t_d [s].
        phases: [f64; 3],
    },
    /// Cubic pieces of eq. (33).
    Spline {
        /// Λ_j [-].
        knots: Vec<f64>,
        /// t_j [s], from 0.
        times: Vec<f64>,
        /// A_j [1/s²].
        accelerations: Vec<f64>,
    },
    /// Constant path acceleration between grid abscissae.
    PiecewiseAcceleration {
        /// s_j [-].
        abscissae: Vec<f64>,
        /// t_j [s], from 0.
        times: Vec<f64>,
        /// v_j [1/s].
        speeds: Vec<f64>,
        /// a_j of each interval [1/s²].
        accelerations: Vec<f64>,
    },
    /// Eq. (21–22).
    Analytic {
        /// t_f [s].
        duration: f64,
        /// u [1/s].
        rate: f64,
    },
}

/// A field of the law (`law.accel_time`) and what is wrong with it.
pub(crate) type LawFault = (String, String);

fn fault(field: impl Into<String>, reason: impl Into<String>) -> LawFault {
    (format!("law.{}", field.into()), reason.into())
}

fn finite(field: &str, value: f64) -> Result<(), LawFault> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(fault(field, format!("{value} must be finite")))
    }
}

impl MotionLaw {
    /// Reads a request's law, checking that its data describe a law of positive duration.
    pub fn read(law: &TimeLaw) -> Result<Self, LawFault> {
        let out = match law {
            TimeLaw::BangZeroBang(law) => {
                finite("acceleration", law.acceleration)?;
                finite("deceleration", law.deceleration)?;
                finite("peak_speed", law.peak_speed)?;
                let phases = [law.accel_time, law.cruise_time, law.decel_time];
                for (name, t) in ["accel_time", "cruise_time", "decel_time"]
                    .into_iter()
                    .zip(phases)
                {
                    if !(t.is_finite() && t >= 0.0) {
                        return Err(fault(name, format!("{t} s must be finite and >= 0")));
                    }
                }
                Self::BangZeroBang {
                    acceleration: law.acceleration,
                    deceleration: law.deceleration,
                    peak_speed: law.peak_speed,
                    phases,
                }
            }
            TimeLaw::Spline(law) => {
                let n = law.knots.len();
                if n < 2 {
                    return Err(fault(
                        "knots",
                        format!("has {n} entries, at least 2 needed"),
                    ));
                }
                for (name, len) in [
                    ("times", law.times.len()),
                    ("knot_accelerations", law.knot_accelerations.len()),
                ] {
                    if len != n {
                        return Err(fault(name, format!("has {len} entries, the knots {n}")));
                    }
                }
                for j in 0..n {
                    finite(&format!("knots[{j}]"), law.knots[j])?;
                    finite(
                        &format!("knot_accelerations[{j}]"),
                        law.knot_accelerations[j],
                    )?;
                    let t = law.times[j];
                    let ok = if j == 0 {
                        t == 0.0
                    } else {
                        t.is_finite() && t > law.times[j - 1]
                    };
                    if !ok {
                        return Err(fault(
                            format!("times[{j}]"),
                            format!(
                                "{t} s must be {}",
                                if j == 0 { "0" } else { "finite and increasing" }
                            ),
                        ));
                    }
                }
                Self::Spline {
                    knots: law.knots.clone(),
                    times: law.times.clone(),
                    accelerations: law.knot_accelerations.clone(),
                }
            }
            TimeLaw::PiecewiseAcceleration(law) => {
                let n = law.abscissae.len();
                if n < 2 {
                    return Err(fault(
                        "abscissae",
                        format!("has {n} entries, at least 2 needed"),
                    ));
                }
                for (name, len, expected) in [
                    ("times", law.times.len(), n),
                    ("speeds", law.speeds.len(), n),
                    ("accelerations", law.accelerations.len(), n - 1),
                ] {
                    if len != expected {
                        return Err(fault(
                            name,
                            format!("has {len} entries, expected {expected}"),
                        ));
                    }
                }
                for j in 0..n {
                    finite(&format!("abscissae[{j}]"), law.abscissae[j])?;
                    finite(&format!("speeds[{j}]"), law.speeds[j])?;
                    if j + 1 < n {
                        finite(&format!("accelerations[{j}]"), law.accelerations[j])?;
                    }
                    let t = law.times[j];
                    let ok = if j == 0 {
                        t == 0.0
                    } else {
                        t.is_finite() && t > law.times[j - 1]
                    };
                    if !ok {
                        return Err(fault(
                            format!("times[{j}]"),
                            format!(
                                "{t} s must be {}",
                                if j == 0 { "0" } else { "finite and increasing" }
                            ),
                        ));
                    }
                }
                Self::PiecewiseAcceleration {
                    abscissae: law.abscissae.clone(),
                    times: law.times.clone(),
                    speeds: law.speeds.clone(),
                    accelerations: law.accelerations.clone(),
                }
            }
            TimeLaw::Analytic(law) => {
                if !(law.rate.is_finite() && law.rate >= 0.0) {
                    return Err(fault(
                        "rate",
                        format!("{} must be finite and >= 0", law.rate),
                    ));
                }
                Self::Analytic {
                    duration: law.duration,
                    rate: law.rate,
                }
            }
        };
        let duration = out.duration();
        if !(duration.is_finite() && duration > 0.0) {
            return Err((
                "law".into(),
                format!("duration {duration} s must be finite and > 0"),
            ));
        }
        Ok(out)
    }

    /// Duration t_f [s].
    pub fn duration(&self) -> f64 {
        match self {
            Self::BangZeroBang { phases, .. } => phases[0] + phases[1] + phases[2],
            Self::Spline { times, .. } | Self::PiecewiseAcceleration { times, .. } => {
                times[times.len() - 1]
            }
            Self::Analytic { duration, .. } => *duration,
        }
    }

    /// The smooth segments of the law, in time order, covering [0, t_f].
    pub fn segments(&self) -> Vec<Segment> {
        match self {
            Self::BangZeroBang { phases, .. } => {
                let ends = [phases[0], phases[0] + phases[1], self.duration()];
                let mut out = Vec::with_capacity(3);
                let mut start = 0.0;
                for (formula, end) in ends.into_iter().enumerate() {
                    if end > start {
                        out.push(Segment {
                            start,
                            end,
                            formula,
                        });
                        start = end;
                    }
                }
                out
            }
            Self::Spline { times, .. } | Self::PiecewiseAcceleration { times, .. } => times
                .windows(2)
                .enumerate()
                .map(|(formula, w)| Segment {
                    start: w[0],
                    end: w[1],
                    formula,
                })
                .collect(),
            Self::Analytic { duration, rate } => {
                let half = 0.5 * duration;
                let mut cuts = vec![0.0];
                for c in ANALYTIC_LAYER_CUTS {
                    let t = c / rate;
                    if t < half {
                        cuts.push(t);
                    }
                }
                let inner = cuts.len();
                cuts.push(half);
                for i in (1..inner).rev() {
                    cuts.push(duration - cuts[i]);
                }
                cuts.push(*duration);
                cuts.windows(2)
                    .map(|w| Segment {
                        start: w[0],
                        end: w[1],
                        formula: 0,
                    })
                    .collect()
            }
        }
    }

    /// λ, λ̇, λ̈ at `t` by the formula of a segment (see [`Segment::formula`]), ends included.
    pub fn state_on(&self, formula: usize, t: f64) -> LawPoint {
        let mut point = self.formula_state(formula, t);
        if point.speed.abs() * self.duration() <= REST_SPEED_TOLERANCE {
            point.speed = 0.0;
        }
        point
    }

    fn formula_state(&self, formula: usize, t: f64) -> LawPoint {
        match self {
            Self::BangZeroBang {
                acceleration,
                deceleration,
                peak_speed,
                phases,
            } => match formula {
                0 => LawPoint {
                    position: 0.5 * acceleration * t * t,
                    speed: acceleration * t,
                    acceleration: *acceleration,
                },
                1 => LawPoint {
                    position: 0.5 * acceleration * phases[0] * phases[0]
                        + peak_speed * (t - phases[0]),
                    speed: *peak_speed,
                    acceleration: 0.0,
                },
                _ => {
                    let remaining = (self.duration() - t).max(0.0);
                    LawPoint {
                        position: 1.0 - 0.5 * deceleration * remaining * remaining,
                        speed: deceleration * remaining,
                        acceleration: -deceleration,
                    }
                }
            },
            Self::Spline {
                knots,
                times,
                accelerations,
            } => {
                let j = formula.min(times.len() - 2);
                spline_piece(
                    (knots[j], knots[j + 1]),
                    times[j + 1] - times[j],
                    (accelerations[j], accelerations[j + 1]),
                    t - times[j],
                )
            }
            Self::PiecewiseAcceleration {
                abscissae,
                times,
                speeds,
                accelerations,
            } => {
                let j = formula.min(times.len() - 2);
                let tau = (t - times[j]).clamp(0.0, times[j + 1] - times[j]);
                let a = accelerations[j];
                LawPoint {
                    position: abscissae[j] + speeds[j] * tau + 0.5 * a * tau * tau,
                    speed: speeds[j] + a * tau,
                    acceleration: a,
                }
            }
            Self::Analytic { duration, rate } => analytic(*duration, *rate, t),
        }
    }

    /// λ, λ̇, λ̈ at `t` in [0, t_f]; a segment boundary belongs to the later segment.
    pub fn state(&self, t: f64) -> LawPoint {
        let segments = self.segments();
        let segment = segments
            .iter()
            .find(|s| t < s.end)
            .or(segments.last())
            .map_or(0, |s| s.formula);
        self.state_on(segment, t)
    }
}

/// Eq. (33) and its derivatives on one interval: knots (Λ_j, Λ_{j+1}), length h, knot
/// accelerations (A_j, A_{j+1}), at τ = t − t_j.
fn spline_piece(knots: (f64, f64), h: f64, accel: (f64, f64), tau: f64) -> LawPoint {
    let (l0, l1) = knots;
    let (a0, a1) = accel;
    let back = h - tau;
    let slope1 = l1 / h - h * a1 / 6.0;
    let slope0 = l0 / h - h * a0 / 6.0;
    LawPoint {
        position: back.powi(3) / (6.0 * h) * a0
            + tau.powi(3) / (6.0 * h) * a1
            + slope1 * tau
            + slope0 * back,
        speed: -back * back / (2.0 * h) * a0 + tau * tau / (2.0 * h) * a1 + slope1 - slope0,
        acceleration: back / h * a0 + tau / h * a1,
    }
}

/// Σ_{k ≥ first} coef(k)·x2^{k − first}, until the terms vanish.
fn series(x2: f64, first: usize, coef: impl Fn(usize) -> f64) -> f64 {
    let mut sum = 0.0;
    let mut power = 1.0;
    for k in first..first + SERIES_MAX_TERMS {
        let term = coef(k) * power;
        sum += term;
        if term.abs() <= SERIES_CUTOFF * sum.abs() {
            break;
        }
        power *= x2;
    }
    sum
}

/// 1/n! for the series coefficients.
fn inverse_factorial(n: usize) -> f64 {
    (1..=n).fold(1.0, |acc, i| acc / i as f64)
}

/// sinh x / x, 1 at 0.
fn sinhc(x: f64) -> f64 {
    if x == 0.0 { 1.0 } else { x.sinh() / x }
}

/// e₁(y) = (y cosh y − sinh y)/y³ = Σ_{k≥1} 2k y^{2k−2}/(2k+1)!.
fn e1_series(y: f64) -> f64 {
    series(y * y, 1, |k| 2.0 * k as f64 * inverse_factorial(2 * k + 1))
}

/// s₁(w) = (sinh w − w)/w³ = Σ_{k≥1} w^{2k−2}/(2k+1)!.
fn s1_series(w: f64) -> f64 {
    series(w * w, 1, |k| inverse_factorial(2 * k + 1))
}

/// sinh p · sinh q / cosh(p + q) for p, q ≥ 0, without overflow.
fn sinh_product_over_cosh(p: f64, q: f64) -> f64 {
    (-2.0 * p).exp_m1() * (-2.0 * q).exp_m1() / (2.0 * (1.0 + (-2.0 * (p + q)).exp()))
}

/// sinh z / cosh y for |z| ≤ y, without overflow.
fn sinh_over_cosh(z: f64, y: f64) -> f64 {
    let a = z.abs();
    z.signum() * (a - y).exp() * -(-2.0 * a).exp_m1() / (1.0 + (-2.0 * y).exp())
}

/// The analytic law of duration t_f and rate u at `t` (module doc).
fn analytic(duration: f64, rate: f64, t: f64) -> LawPoint {
    let sigma = (t / duration).clamp(0.0, 1.0);
    let y = 0.5 * rate * duration;
    // λ is computed on the first half and mirrored, which keeps λ(t_f) = 1 to rounding.
    let (mirror, near) = if sigma > 0.5 {
        (true, 1.0 - sigma)
    } else {
        (false, sigma)
    };
    let z = y * (2.0 * sigma - 1.0);
    let w = 2.0 * y * near;
    let (position, speed, acceleration);
    if y < SERIES_THRESHOLD {
        let e1 = e1_series(y);
        speed =
            2.0 / duration * sigma * (1.0 - sigma) * sinhc(y * sigma) * sinhc(y * (1.0 - sigma))
                / e1;
        acceleration = 2.0 / (duration * duration) * (1.0 - 2.0 * sigma) * sinhc(z) / e1;
        let half = sinhc(0.5 * w);
        position = (2.0 * near * near * sinhc(y) * 0.5 * half * half
            - 4.0 * near.powi(3) * y.cosh() * s1_series(w))
            / e1;
    } else {
        // E₁/cosh y = y − tanh y.
        let reduced = y - y.tanh();
        speed = 2.0 * y / duration * sinh_product_over_cosh(y * sigma, y * (1.0 - sigma)) / reduced;
        acceleration = -2.0 * y * y / (duration * duration) * sinh_over_cosh(z, y) / reduced;
        position = (w - y.tanh() - sinh_over_cosh(w - y, y)) / (2.0 * reduced);
    }
    LawPoint {
        position: if mirror { 1.0 - position } else { position },
        speed,
        acceleration,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper's eq. (21–22) for Δq = 1, as printed: λ̇ = ζ sinh(ut) + ν cosh(ut) − C/r.
    fn paper_speed(duration: f64, rate: f64, t: f64) -> f64 {
        let (u, tf) = (rate, duration);
        let denominator = -2.0 * (u * tf).cosh() + 2.0 + tf * u * (u * tf).sinh();
        let zeta = u * ((u * tf).cosh() - 1.0) / denominator;
        let nu = -u * (u * tf).sinh() / denominator;
        zeta * (u * t).sinh() + nu * (u * t).cosh() - nu
    }

    #[test]
    fn analytic_speed_matches_the_paper_on_both_branches() {
        for (duration, rate) in [(1.4, 0.3), (1.4, 1.0 / 1.4 * 2.0 * 0.999), (1.4, 3.0)] {
            for i in 0..=20 {
                let t = duration * i as f64 / 20.0;
                let got = analytic(duration, rate, t).speed;
                let want = paper_speed(duration, rate, t);
                assert!(
                    (got - want).abs() < 1e-12 / duration,
                    "{rate} {t}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn analytic_law_is_consistent_across_the_series_switch() {
        let duration = 2.0;
        let below = SERIES_THRESHOLD * (1.0 - 1e-12) * 2.0 / duration;
        let above = SERIES_THRESHOLD * (1.0 + 1e-12) * 2.0 / duration;
        for i in 0..=16 {
            let t = duration * i as f64 / 16.0;
            let (a, b) = (analytic(duration, below, t), analytic(duration, above, t));
            assert!((a.position - b.position).abs() < 1e-13);
            assert!((a.speed - b.speed).abs() < 1e-13);
            assert!((a.acceleration - b.acceleration).abs() < 1e-12);
        }
    }

    #[test]
    fn analytic_law_derivatives_match_finite_differences() {
        for rate in [0.0, 0.5, 4.0, 80.0] {
            let duration = 1.5;
            let step = 1e-6;
            for i in 1..40 {
                let t = duration * i as f64 / 40.0;
                let (m, p) = (
                    analytic(duration, rate, t - step),
                    analytic(duration, rate, t + step),
                );
                let here = analytic(duration, rate, t);
                let speed = (p.position - m.position) / (2.0 * step);
                let accel = (p.speed - m.speed) / (2.0 * step);
                let scale = 1.0 + rate;
                assert!((speed - here.speed).abs() < 1e-6 * scale, "{rate} {t}");
                assert!(
                    (accel - here.acceleration).abs() < 1e-5 * scale * scale,
                    "{rate} {t}"
                );
            }
            let end = analytic(duration, rate, duration);
            assert!((end.position - 1.0).abs() < 1e-15 && end.speed.abs() < 1e-15);
            assert!(analytic(duration, rate, 0.0).position.abs() < 1e-15);
        }
    }

    #[test]
    fn zero_rate_is_the_cubic() {
        for i in 0..=10 {
            let s = i as f64 / 10.0;
            let p = analytic(2.0, 0.0, 2.0 * s);
            assert!((p.position - (3.0 * s * s - 2.0 * s * s * s)).abs() < 1e-15);
            assert!((p.speed - 6.0 * s * (1.0 - s) / 2.0).abs() < 1e-15);
            assert!((p.acceleration - 6.0 * (1.0 - 2.0 * s) / 4.0).abs() < 1e-15);
        }
    }

    #[test]
    fn spline_piece_reproduces_a_cubic() {
        // λ = 3s² − 2s³ on knots at any times is a cubic with A = λ̈ at the knots.
        let lambda = |t: f64| 3.0 * t * t - 2.0 * t * t * t;
        let accel = |t: f64| 6.0 - 12.0 * t;
        let (t0, t1) = (0.2, 0.7);
        for i in 0..=10 {
            let t = t0 + (t1 - t0) * i as f64 / 10.0;
            let p = spline_piece(
                (lambda(t0), lambda(t1)),
                t1 - t0,
                (accel(t0), accel(t1)),
                t - t0,
            );
            assert!((p.position - lambda(t)).abs() < 1e-15);
            assert!((p.speed - (6.0 * t - 6.0 * t * t)).abs() < 1e-14);
            assert!((p.acceleration - accel(t)).abs() < 1e-14);
        }
    }
}

#[cfg(test)]
mod cross_checks {
    //! The sim's own law evaluation against the profile module's methods on the same data.
    use super::*;
    use crate::profile::{AnalyticLaw, BangZeroBang, CubicSplineLaw};

    fn compare(law: &TimeLaw) {
        let own = MotionLaw::read(law).unwrap();
        let duration = own.duration();
        assert!((duration - law.duration()).abs() <= 1e-15 * duration);
        for i in 0..=200 {
            let t = duration * i as f64 / 200.0;
            let a = own.state(t);
            let theirs = crate::profile::Profile {
                law: law.clone(),
                active_limit: crate::profile::ActiveLimit::None,
            }
            .at(t);
            if i == 0 || i == 200 {
                // The profile reports rest at the ends; the law's own one-sided state is here.
                continue;
            }
            let scale = 1.0 / duration;
            assert!(
                (a.position - theirs.position).abs() < 1e-12,
                "{law:?} t = {t}"
            );
            assert!(
                (a.speed - theirs.speed).abs() < 1e-11 * scale,
                "{law:?} t = {t}"
            );
            assert!(
                (a.acceleration - theirs.acceleration).abs()
                    < 1e-10 * scale * scale * (1.0 + theirs.acceleration.abs()),
                "{law:?} t = {t}: {} vs {}",
                a.acceleration,
                theirs.acceleration
            );
        }
    }

    #[test]
    fn own_laws_agree_with_the_profile_module() {
        compare(&TimeLaw::PiecewiseAcceleration(
            crate::profile::PiecewiseAccelerationLaw::new(
                vec![0.0, 0.05, 0.3, 0.7, 0.95, 1.0],
                vec![0.0, 0.9, 1.6, 1.5, 0.7, 0.0],
            )
            .unwrap(),
        ));
        compare(&TimeLaw::BangZeroBang(
            BangZeroBang::new(1.3, 2.0, 3.5).unwrap(),
        ));
        compare(&TimeLaw::BangZeroBang(
            BangZeroBang::new(5.0, 2.0, 3.5).unwrap(),
        ));
        compare(&TimeLaw::Spline(
            CubicSplineLaw::new(
                vec![0.0, 0.05, 0.3, 0.5, 0.8, 0.97, 1.0],
                vec![0.2, 0.3, 0.15, 0.4, 0.3, 0.25],
                0.0,
                0.0,
            )
            .unwrap(),
        ));
        for rate in [0.0, 0.4, 1.3, 7.0, 90.0] {
            compare(&TimeLaw::Analytic(AnalyticLaw::new(1.6, rate).unwrap()));
        }
    }
}
