//! Non-uniform cubic spline time law (§4.2.1, eq. 33–34, following [LLO91]): fixed abscissae
//! Λ_1 = 0 < … < Λ_n = 1, variable interval lengths h_j = t_{j+1} − t_j [s], boundary speeds
//! v_1, v_n [1/s]. On [t_j, t_{j+1}], with τ = t − t_j and A_j = λ̈(t_j) (the paper's Λ̈_j):
//!
//!   λ = (h−τ)³/(6h) A_j + τ³/(6h) A_{j+1} + (Λ_{j+1}/h − hA_{j+1}/6) τ + (Λ_j/h − hA_j/6)(h − τ)
//!
//! (eq. 33; the paper writes t_i where t_j is meant). Continuity of λ̇ at the knots gives the
//! tridiagonal system C(h)A = d(h) of eq. (34), symmetric and diagonally dominant, solved by
//! the Thomas algorithm. Eq. (34)'s last row reads v_n − (Λ_n − Λ_{n−1})/h_{n−1}; the paper's
//! h_n is a misprint (there are n − 1 intervals).
//!
//! Sensitivities for the SQP (eq. 38–39): writing (34) as R(A, h) = C(h)A − d(h) = 0,
//! dA/dh_k = −C⁻¹ ∂R/∂h_k, where ∂R/∂h_k has two entries: row k, 2A_k + A_{k+1} + 6ΔΛ_k/h_k²,
//! and row k+1, A_k + 2A_{k+1} − 6ΔΛ_k/h_k².

use serde::{Deserialize, Serialize};

use super::error::{ProfileError, positive};
use super::law::PathState;

/// A cubic spline λ(t) through fixed abscissae.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CubicSplineLaw {
    /// Abscissae Λ_i, from 0 to 1, increasing [-].
    pub knots: Vec<f64>,
    /// Interval lengths h_j = t_{j+1} − t_j [s].
    pub intervals: Vec<f64>,
    /// Path speed at the start v_1 [1/s].
    pub start_speed: f64,
    /// Path speed at the end v_n [1/s].
    pub end_speed: f64,
    /// Path accelerations A_i = λ̈(t_i) at the knots, from eq. (34) [1/s²].
    pub knot_accelerations: Vec<f64>,
    /// Knot times t_i [s].
    pub times: Vec<f64>,
}

impl CubicSplineLaw {
    /// Spline through `knots` with interval lengths `intervals` [s] and boundary speeds [1/s].
    pub fn new(
        knots: Vec<f64>,
        intervals: Vec<f64>,
        start_speed: f64,
        end_speed: f64,
    ) -> Result<Self, ProfileError> {
        validate_knots(&knots)?;
        if intervals.len() + 1 != knots.len() {
            return Err(ProfileError::Invalid {
                field: "intervals".into(),
                reason: format!(
                    "has {} entries, expected {} (one per pair of knots)",
                    intervals.len(),
                    knots.len() - 1
                ),
            });
        }
        for (j, &h) in intervals.iter().enumerate() {
            positive(format!("intervals[{j}]"), h)?;
        }
        super::error::finite("start_speed", start_speed)?;
        super::error::finite("end_speed", end_speed)?;
        let knot_accelerations = solve_accelerations(&knots, &intervals, start_speed, end_speed);
        let mut times = Vec::with_capacity(knots.len());
        let mut t = 0.0;
        times.push(0.0);
        for h in &intervals {
            t += h;
            times.push(t);
        }
        Ok(Self {
            knots,
            intervals,
            start_speed,
            end_speed,
            knot_accelerations,
            times,
        })
    }

    /// Duration t_f = Σh [s].
    pub fn duration(&self) -> f64 {
        *self.times.last().unwrap_or(&0.0)
    }

    /// Segment index and fraction θ ∈ [0, 1] of time `t`.
    fn locate(&self, t: f64) -> (usize, f64) {
        let last = self.intervals.len() - 1;
        let j = match self.times.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        let theta = ((t - self.times[j]) / self.intervals[j]).clamp(0.0, 1.0);
        (j, theta)
    }

    /// λ, λ̇, λ̈ at `t` in [0, t_f] (eq. 33 and its derivatives).
    pub fn state(&self, t: f64) -> PathState {
        let (j, theta) = self.locate(t);
        self.cubic(j, theta)
    }

    /// λ, λ̇, λ̈ at `t` by the cubic of segment `segment`, its ends included.
    pub fn segment_state_at(&self, segment: usize, t: f64) -> PathState {
        let j = segment.min(self.intervals.len() - 1);
        let theta = ((t - self.times[j]) / self.intervals[j]).clamp(0.0, 1.0);
        self.cubic(j, theta)
    }

    /// λ, λ̇, λ̈ of segment `j` at the fraction `theta` of its interval.
    fn cubic(&self, j: usize, theta: f64) -> PathState {
        segment_state(
            self.knots[j],
            self.knots[j + 1],
            self.intervals[j],
            self.knot_accelerations[j],
            self.knot_accelerations[j + 1],
            theta,
        )
        .state
    }

    /// Knot times [s]: the spline is a cubic between them.
    pub fn breakpoints(&self) -> Vec<f64> {
        self.times.clone()
    }
}

/// Knots must start at 0, end at 1 and increase.
pub(crate) fn validate_knots(knots: &[f64]) -> Result<(), ProfileError> {
    if knots.len() < 3 {
        return Err(ProfileError::Invalid {
            field: "knots".into(),
            reason: format!("has {} entries, at least 3 are needed", knots.len()),
        });
    }
    if knots[0] != 0.0 || knots[knots.len() - 1] != 1.0 {
        return Err(ProfileError::Invalid {
            field: "knots".into(),
            reason: "must start at 0 and end at 1".into(),
        });
    }
    for i in 1..knots.len() {
        if !(knots[i] > knots[i - 1]) {
            return Err(ProfileError::OutOfRange {
                field: format!("knots[{i}]"),
                value: knots[i],
                requirement: "must be greater than the previous knot",
            });
        }
    }
    Ok(())
}

/// λ, λ̇, λ̈ at fraction θ of a segment, with their partial derivatives in (h, A_j, A_{j+1}).
#[derive(Debug, Clone, Copy)]
pub(crate) struct SegmentState {
    pub state: PathState,
    /// ∂(λ, λ̇, λ̈)/∂h at fixed θ.
    pub d_h: [f64; 3],
    /// ∂(λ, λ̇, λ̈)/∂A_j.
    pub d_a0: [f64; 3],
    /// ∂(λ, λ̇, λ̈)/∂A_{j+1}.
    pub d_a1: [f64; 3],
}

/// Eq. (33) at τ = θh and its derivatives.
pub(crate) fn segment_state(
    l0: f64,
    l1: f64,
    h: f64,
    a0: f64,
    a1: f64,
    theta: f64,
) -> SegmentState {
    let u = 1.0 - theta;
    let dl = l1 - l0;
    let c0 = (u * u * u - u) / 6.0;
    let c1 = (theta * theta * theta - theta) / 6.0;
    let s0 = -0.5 * u * u + 1.0 / 6.0;
    let s1 = 0.5 * theta * theta - 1.0 / 6.0;
    let position = l0 * u + l1 * theta + h * h * (c0 * a0 + c1 * a1);
    let speed = dl / h + h * (s0 * a0 + s1 * a1);
    let acceleration = u * a0 + theta * a1;
    SegmentState {
        state: PathState {
            position,
            speed,
            acceleration,
        },
        d_h: [
            2.0 * h * (c0 * a0 + c1 * a1),
            -dl / (h * h) + s0 * a0 + s1 * a1,
            0.0,
        ],
        d_a0: [h * h * c0, h * s0, u],
        d_a1: [h * h * c1, h * s1, theta],
    }
}

/// Diagonal, off-diagonal and right-hand side of eq. (34).
fn system(knots: &[f64], h: &[f64], v1: f64, vn: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = knots.len();
    let mut diag = vec![0.0; n];
    let mut off = vec![0.0; n - 1];
    let mut rhs = vec![0.0; n];
    let slope = |j: usize| (knots[j + 1] - knots[j]) / h[j];
    diag[0] = 2.0 * h[0];
    rhs[0] = 6.0 * (slope(0) - v1);
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = 6.0 * (slope(i) - slope(i - 1));
    }
    diag[n - 1] = 2.0 * h[n - 2];
    rhs[n - 1] = 6.0 * (vn - slope(n - 2));
    off.copy_from_slice(h);
    (diag, off, rhs)
}

/// Factorization of the symmetric tridiagonal C(h) for repeated solves (Thomas algorithm).
pub(crate) struct Tridiagonal {
    /// Modified upper diagonal c'_i.
    upper: Vec<f64>,
    /// Pivots of the forward sweep.
    pivot: Vec<f64>,
    /// Sub-diagonal.
    lower: Vec<f64>,
}

impl Tridiagonal {
    pub fn new(diag: &[f64], off: &[f64]) -> Self {
        let n = diag.len();
        let mut upper = vec![0.0; n.saturating_sub(1)];
        let mut pivot = vec![0.0; n];
        pivot[0] = diag[0];
        for i in 1..n {
            upper[i - 1] = off[i - 1] / pivot[i - 1];
            pivot[i] = diag[i] - off[i - 1] * upper[i - 1];
        }
        Self {
            upper,
            pivot,
            lower: off.to_vec(),
        }
    }

    pub fn solve(&self, rhs: &mut [f64]) {
        let n = rhs.len();
        rhs[0] /= self.pivot[0];
        for i in 1..n {
            rhs[i] = (rhs[i] - self.lower[i - 1] * rhs[i - 1]) / self.pivot[i];
        }
        for i in (0..n - 1).rev() {
            rhs[i] -= self.upper[i] * rhs[i + 1];
        }
    }
}

/// Knot accelerations A of eq. (34).
pub(crate) fn solve_accelerations(knots: &[f64], h: &[f64], v1: f64, vn: f64) -> Vec<f64> {
    let (diag, off, mut rhs) = system(knots, h, v1, vn);
    Tridiagonal::new(&diag, &off).solve(&mut rhs);
    rhs
}

/// Knot accelerations A and their sensitivities S[i][k] = ∂A_i/∂h_k (n × (n−1), row-major).
pub(crate) fn accelerations_with_sensitivity(
    knots: &[f64],
    h: &[f64],
    v1: f64,
    vn: f64,
) -> (Vec<f64>, Vec<Vec<f64>>) {
    let n = knots.len();
    let (diag, off, mut accel) = system(knots, h, v1, vn);
    let factor = Tridiagonal::new(&diag, &off);
    factor.solve(&mut accel);
    let mut sens = vec![vec![0.0; n - 1]; n];
    let mut column = vec![0.0; n];
    for k in 0..n - 1 {
        column.iter_mut().for_each(|v| *v = 0.0);
        let dl = knots[k + 1] - knots[k];
        let q = 6.0 * dl / (h[k] * h[k]);
        column[k] = -(2.0 * accel[k] + accel[k + 1] + q);
        column[k + 1] = -(accel[k] + 2.0 * accel[k + 1] - q);
        factor.solve(&mut column);
        for i in 0..n {
            sens[i][k] = column[i];
        }
    }
    (accel, sens)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly() {
        // λ(t) = 3t² − 2t³ on [0, 1] is a cubic with λ̇(0) = λ̇(1) = 0: any knots reproduce it.
        let times = [0.0, 0.15, 0.4, 0.55, 0.8, 1.0];
        let knots: Vec<f64> = times
            .iter()
            .map(|t| 3.0 * t * t - 2.0 * t * t * t)
            .collect();
        let h: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        let law = CubicSplineLaw::new(knots, h, 0.0, 0.0).unwrap();
        for t in [0.0, 0.1, 0.33, 0.5, 0.77, 0.99, 1.0] {
            let s = law.state(t);
            assert!((s.position - (3.0 * t * t - 2.0 * t * t * t)).abs() < 1e-12);
            assert!((s.speed - (6.0 * t - 6.0 * t * t)).abs() < 1e-12);
            assert!((s.acceleration - (6.0 - 12.0 * t)).abs() < 1e-11);
        }
    }

    #[test]
    fn sensitivity_matches_finite_differences() {
        let knots = vec![0.0, 0.1, 0.35, 0.7, 0.9, 1.0];
        let h = vec![0.3, 0.2, 0.25, 0.4, 0.35];
        let (_, sens) = accelerations_with_sensitivity(&knots, &h, 0.0, 0.2);
        for k in 0..h.len() {
            let step = 1e-6;
            let mut hp = h.clone();
            hp[k] += step;
            let mut hm = h.clone();
            hm[k] -= step;
            let ap = solve_accelerations(&knots, &hp, 0.0, 0.2);
            let am = solve_accelerations(&knots, &hm, 0.0, 0.2);
            for i in 0..knots.len() {
                let fd = (ap[i] - am[i]) / (2.0 * step);
                assert!(
                    (fd - sens[i][k]).abs() < 1e-5 * (1.0 + fd.abs()),
                    "{i},{k}: {fd} vs {}",
                    sens[i][k]
                );
            }
        }
    }
}
