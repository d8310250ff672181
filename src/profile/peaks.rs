//! Peaks of a profile's joint quantities: max over t ∈ [0, t_f] of |q̇_k|, |q̈_k| and |Γ_k|,
//! as maxima of the law, not of samples.
//!
//! Along the path (eq. 30–32, 37): q̇ = Q'λ̇, q̈ = Q''λ̇² + Q'λ̈ and, while the robot moves
//! (λ̇ > 0), Γ = mλ̈ + cλ̇² + (F_v∘Q')λ̇ + F_s∘sign(Q') + g. At t = 0⁺ and t_f⁻ the speed tends
//! to 0 but sign(q̇) is the direction of motion, so the Coulomb torque is on there: the torque
//! limits hold for the one-sided limits, which is what a drive sees as it starts and stops.
//!
//! Each smooth piece of the law (between its breakpoints, where λ̈ may jump) is evaluated with
//! the piece's own formula, both ends included, on a grid of [`DENSE_SAMPLES`] intervals. Every
//! grid maximum that could hold the peak — its value plus the rise a function of the grid's
//! curvature can make between samples, [`PEAK_CURVATURE_SAFETY`] × |Δ²|/8, reaches the best
//! sample — is refined by Brent's maximization (golden section with parabolic steps, Brent
//! 1973, ch. 5) on the two grid intervals around it, down to [`PEAK_TIME_TOLERANCE`] of the
//! piece. For a quantity that is a polynomial of degree ≤ 2 on a piece (BANG-zero-BANG and
//! cubic-spline laws along a straight path with constant dynamics, eq. 8) the rise bound is
//! exact and the search returns the vertex, so the peak is the true maximum to rounding; for
//! other smooth laws it is the maximum up to extrema closer together than one grid interval.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::law::{DENSE_SAMPLES, PathState, TimeLaw};
use crate::model::{PathDynamics, PathTerms};

/// Width of the final bracket of a peak search, relative to its piece [-] (Brent adds √ε·|t|):
/// the peak value is then exact to about ½·|g''|·width², far below rounding of the limits.
pub const PEAK_TIME_TOLERANCE: f64 = 1e-9;
/// Safety factor on the grid's second differences when deciding which grid maxima to refine:
/// exact (1) for quadratics, generous for smooth non-polynomial laws.
pub const PEAK_CURVATURE_SAFETY: f64 = 4.0;
/// Second differences under this fraction of the value are rounding of an affine quantity [-].
const LINEAR_PIECE_TOLERANCE: f64 = 1e-12;
/// Most iterations of one Brent maximization (it needs about 40 at the tolerance above).
const PEAK_MAX_ITERATIONS: usize = 100;

/// Largest |value| of one joint quantity and the time it is reached.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Peak {
    /// Largest absolute value [rad/s, rad/s² or N·m].
    pub value: f64,
    /// Time at which it is reached [s]; 0⁺ and t_f⁻ are reported as 0 and t_f.
    pub time: f64,
}

/// Whether a generator must respect the cell's joint velocity, acceleration and torque limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointLimitMode {
    /// Respect them: a motion over a limit is never returned (the default).
    #[default]
    Enforce,
    /// Do not respect them; the answer lists every limit the motion exceeds.
    Ignore,
}

/// A joint quantity that has a limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LimitKind {
    /// Joint velocity |q̇| [rad/s].
    Velocity,
    /// Joint acceleration |q̈| while the joint speeds up [rad/s²].
    Acceleration,
    /// Joint deceleration |q̈| while the joint slows down [rad/s²].
    Deceleration,
    /// Joint torque |Γ| [N·m].
    Torque,
}

impl LimitKind {
    /// The name used in messages and fields (`velocity`).
    pub fn name(self) -> &'static str {
        match self {
            Self::Velocity => "velocity",
            Self::Acceleration => "acceleration",
            Self::Deceleration => "deceleration",
            Self::Torque => "torque",
        }
    }

    /// The unit of the quantity.
    pub fn unit(self) -> &'static str {
        match self {
            Self::Velocity => "rad/s",
            Self::Acceleration | Self::Deceleration => "rad/s²",
            Self::Torque => "N·m",
        }
    }
}

/// A joint limit a profile exceeds, with the exact peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LimitExcess {
    /// Joint index, from 0.
    pub joint: usize,
    /// Which limit.
    pub quantity: LimitKind,
    /// Largest |value| of the quantity over the motion [rad/s, rad/s² or N·m].
    pub peak: f64,
    /// The joint's limit [same unit].
    pub limit: f64,
    /// When the peak is reached [s].
    pub time: f64,
}

/// Peaks per axis of the joint velocity, acceleration and torque.
#[derive(Debug, Clone, PartialEq)]
pub struct JointPeaks {
    /// Peak |q̇_k| per axis [rad/s].
    pub velocity: Vec<Peak>,
    /// Peak |q̈_k| per axis [rad/s²]: the larger of `speeding_up` and `braking`.
    pub acceleration: Vec<Peak>,
    /// Peak |q̈_k| per axis while the joint speeds up or starts (q̈_k·q̇_k ≥ 0) [rad/s²].
    pub speeding_up: Vec<Peak>,
    /// Peak |q̈_k| per axis while the joint slows down (q̈_k·q̇_k < 0) [rad/s²].
    pub braking: Vec<Peak>,
    /// Per axis, whether the joint turns back somewhere along the path (q̇_k changes sign),
    /// where it slows down and speeds up at the same instant.
    pub reverses: Vec<bool>,
    /// Peak |Γ_k| per axis, Coulomb friction on while moving [N·m].
    pub torque: Vec<Peak>,
}

/// The quantities [`joint_peaks`] maximizes, in the order of its search.
const VELOCITY: usize = 0;
const SPEEDING_UP: usize = 1;
const BRAKING: usize = 2;
const TORQUE: usize = 3;

/// Quantity `quantity` of axis `k` of a moving robot (Coulomb friction in the direction of
/// motion) in path state `path`, from the path terms and curvature there: |q̇|, |q̈| while
/// speeding up (0 otherwise), |q̈| while braking (0 otherwise), |Γ|. q̈·Q' has the sign of q̈·q̇
/// while moving and tells a start (q̈ along the motion) from a stop at the ends, where λ̇ = 0.
fn quantity_at(
    terms: &PathTerms,
    curvature: &DVector<f64>,
    path: PathState,
    quantity: usize,
    k: usize,
) -> f64 {
    // The operations of Q'λ̇, Q''λ̇² + Q'λ̈ and mλ̈ + cλ̇² + F_vλ̇ + F_s + g in the order of
    // their vector form, the same values to the bit, one axis at a time: this runs for every
    // grid point and every step of the peak searches, and allocates nothing.
    let acceleration =
        || curvature[k] * (path.speed * path.speed) + terms.tangent[k] * path.acceleration;
    match quantity {
        VELOCITY => (terms.tangent[k] * path.speed).abs(),
        SPEEDING_UP | BRAKING => {
            let a = acceleration();
            match quantity {
                SPEEDING_UP if a * terms.tangent[k] >= 0.0 => a.abs(),
                BRAKING if a * terms.tangent[k] < 0.0 => a.abs(),
                _ => 0.0,
            }
        }
        TORQUE => {
            let speed = path.speed.max(0.0);
            (terms.inertia[k] * path.acceleration
                + terms.quadratic[k] * (speed * speed)
                + terms.viscous[k] * speed
                + terms.coulomb[k]
                + terms.gravity[k])
                .abs()
        }
        _ => 0.0,
    }
}

/// Peaks of |q̇|, |q̈| (speeding up and braking apart) and |Γ| per axis of `law` along
/// `dynamics`' path.
pub fn joint_peaks(law: &TimeLaw, dynamics: &dyn PathDynamics) -> JointPeaks {
    let axes = dynamics.axes();
    let breaks = law.breakpoints();
    let pieces = breaks.len().saturating_sub(1);
    let samples = DENSE_SAMPLES + 1;
    // times[piece][i] on DENSE_SAMPLES + 1 points, ends included; values holds, per piece,
    // sample, quantity and axis, the quantity's value there, and tangents Q' per sample and
    // axis. Consecutive pieces meet at one abscissa (λ is continuous): the path terms there,
    // the costly part of a sample, are computed once for both one-sided states.
    let mut times = vec![vec![0.0; samples]; pieces];
    let mut values = vec![0.0; pieces * samples * 4 * axes];
    let mut tangents = vec![0.0; pieces * samples * axes];
    let at = |p: usize, i: usize, quantity: usize, k: usize| {
        ((p * samples + i) * 4 + quantity) * axes + k
    };
    let mut last: Option<(u64, PathTerms, DVector<f64>)> = None;
    for (p, piece_times) in times.iter_mut().enumerate() {
        let (a, b) = (breaks[p], breaks[p + 1]);
        for (i, time) in piece_times.iter_mut().enumerate() {
            let t = if i == DENSE_SAMPLES {
                b
            } else {
                a + (b - a) * i as f64 / DENSE_SAMPLES as f64
            };
            *time = t;
            let state = law.piece_state(p, t);
            let key = state.position.to_bits();
            let (_, terms, curvature) = match last.take() {
                Some(hit) if hit.0 == key => last.insert(hit),
                _ => last.insert((
                    key,
                    dynamics.terms(state.position),
                    dynamics.path().second_derivative(state.position),
                )),
            };
            for quantity in 0..4 {
                for k in 0..axes {
                    values[at(p, i, quantity, k)] =
                        quantity_at(terms, curvature, state, quantity, k);
                }
            }
            tangents[(p * samples + i) * axes..][..axes].copy_from_slice(terms.tangent.as_slice());
        }
    }
    let zero = Peak {
        value: 0.0,
        time: 0.0,
    };
    let mut out = [
        vec![zero; axes],
        vec![zero; axes],
        vec![zero; axes],
        vec![zero; axes],
    ];
    for (quantity, peaks) in out.iter_mut().enumerate() {
        for (k, peak) in peaks.iter_mut().enumerate() {
            let value = |p: usize, i: usize| values[at(p, i, quantity, k)];
            for (p, piece) in times.iter().enumerate() {
                for (i, t) in piece.iter().enumerate() {
                    if value(p, i) > peak.value {
                        *peak = Peak {
                            value: value(p, i),
                            time: *t,
                        };
                    }
                }
            }
            let best_sample = peak.value;
            for (p, piece) in times.iter().enumerate() {
                let last = piece.len() - 1;
                let second_difference = |i: usize| {
                    if i == 0 || i == last {
                        0.0
                    } else {
                        (value(p, i - 1) - 2.0 * value(p, i) + value(p, i + 1)).abs()
                    }
                };
                for i in 0..=last {
                    let left = i.saturating_sub(1);
                    let right = (i + 1).min(last);
                    if value(p, i) < value(p, left) || value(p, i) < value(p, right) {
                        continue;
                    }
                    let curvature = (left..=right).map(second_difference).fold(0.0, f64::max);
                    // Zero second differences: the quantity is affine on the bracket (a cruise,
                    // a BANG phase along a straight path) and the samples hold its maximum.
                    if curvature <= LINEAR_PIECE_TOLERANCE * value(p, i)
                        || value(p, i) + PEAK_CURVATURE_SAFETY * curvature / 8.0 < best_sample
                    {
                        continue;
                    }
                    let (a, b) = (piece[left], piece[right]);
                    let f = |t: f64| {
                        let state = law.piece_state(p, t);
                        let terms = dynamics.terms(state.position);
                        let curvature = dynamics.path().second_derivative(state.position);
                        quantity_at(&terms, &curvature, state, quantity, k)
                    };
                    let tolerance = PEAK_TIME_TOLERANCE * (piece[last] - piece[0]);
                    let (t, v) = brent_maximum(&f, a, b, tolerance);
                    if v > peak.value {
                        *peak = Peak { value: v, time: t };
                    }
                }
            }
        }
    }
    let reverses = (0..axes)
        .map(|k| {
            let (mut forward, mut backward) = (false, false);
            for q in tangents.iter().skip(k).step_by(axes) {
                forward |= *q > 0.0;
                backward |= *q < 0.0;
            }
            forward && backward
        })
        .collect();
    let [velocity, speeding_up, braking, torque] = out;
    let acceleration = speeding_up
        .iter()
        .zip(&braking)
        .map(|(up, down)| if down.value > up.value { *down } else { *up })
        .collect();
    JointPeaks {
        velocity,
        acceleration,
        speeding_up,
        braking,
        reverses,
        torque,
    }
}

/// Brent's maximization of f on [a, b] (Brent 1973, ch. 5, `localmin` on −f): (argmax, max),
/// the ends included.
pub(crate) fn brent_maximum(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tolerance: f64) -> (f64, f64) {
    let golden = 0.5 * (3.0 - 5f64.sqrt());
    let g = |t: f64| -f(t);
    let (mut lo, mut hi) = (a.min(b), a.max(b));
    let mut x = lo + golden * (hi - lo);
    let (mut w, mut v) = (x, x);
    let mut fx = g(x);
    let (mut fw, mut fv) = (fx, fx);
    let (mut d, mut e): (f64, f64) = (0.0, 0.0);
    for _ in 0..PEAK_MAX_ITERATIONS {
        let m = 0.5 * (lo + hi);
        let tol = f64::EPSILON.sqrt() * x.abs() + tolerance / 3.0;
        let t2 = 2.0 * tol;
        if (x - m).abs() <= t2 - 0.5 * (hi - lo) {
            break;
        }
        let mut golden_step = true;
        if e.abs() > tol {
            let r = (x - w) * (fx - fv);
            let mut q = (x - v) * (fx - fw);
            let mut p = (x - v) * q - (x - w) * r;
            q = 2.0 * (q - r);
            if q > 0.0 {
                p = -p;
            } else {
                q = -q;
            }
            let r = e;
            e = d;
            if p.abs() < (0.5 * q * r).abs() && p > q * (lo - x) && p < q * (hi - x) {
                d = p / q;
                let u = x + d;
                if u - lo < t2 || hi - u < t2 {
                    d = if x < m { tol } else { -tol };
                }
                golden_step = false;
            }
        }
        if golden_step {
            e = if x < m { hi - x } else { lo - x };
            d = golden * e;
        }
        let u = if d.abs() >= tol {
            x + d
        } else if d > 0.0 {
            x + tol
        } else {
            x - tol
        };
        let fu = g(u);
        if fu <= fx {
            if u < x {
                hi = x;
            } else {
                lo = x;
            }
            v = w;
            fv = fw;
            w = x;
            fw = fx;
            x = u;
            fx = fu;
        } else {
            if u < x {
                lo = u;
            } else {
                hi = u;
            }
            if fu <= fw || w == x {
                v = w;
                fv = fw;
                w = u;
                fw = fu;
            } else if fu <= fv || v == x || v == w {
                v = u;
                fv = fu;
            }
        }
    }
    let mut best = (x, -fx);
    for end in [a, b] {
        let value = f(end);
        if value > best.1 {
            best = (end, value);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_the_vertex_of_a_parabola_and_the_ends() {
        let (t, v) = brent_maximum(&|t| 2.0 - (t - 0.3).powi(2), 0.0, 1.0, 1e-12);
        assert!((t - 0.3).abs() < 1e-7, "{t}");
        assert!((v - 2.0).abs() < 1e-14, "{v}");
        let (t, v) = brent_maximum(&|t| t * t, -0.5, 1.0, 1e-12);
        assert_eq!((t, v), (1.0, 1.0));
        let (t, v) = brent_maximum(&|t: f64| (3.0 * t).sin(), 0.0, 1.0, 1e-12);
        assert!((t - std::f64::consts::FRAC_PI_6).abs() < 1e-6, "{t}");
        assert!((v - 1.0).abs() < 1e-13, "{v}");
    }
}
