//! Piecewise-constant path acceleration on a grid of abscissae (the law of the convex
//! generator, `convex.rs`): 0 = s_0 < s_1 < … < s_N = 1, path speeds v_i = λ̇ at s_i with
//! v_0 = v_N = 0, and on each interval the constant path acceleration
//!
//!   a_i = (v_{i+1}² − v_i²) / (2Δs_i),   Δs_i = s_{i+1} − s_i,
//!
//! so b = λ̇² is linear in λ on the interval (b′ = 2a, the variables of Verscheure et al. 2009
//! and TOPP-RA). In time the interval lasts Δt_i = 2Δs_i/(v_i + v_{i+1}) and, with τ = t − t_i,
//! λ = s_i + v_iτ + a_iτ²/2, λ̇ = v_i + a_iτ, λ̈ = a_i: q, q̇, q̈ are exact between the grid
//! points, and the breakpoints are the grid times t_i.

use serde::{Deserialize, Serialize};

use super::error::{ProfileError, positive};
use super::law::PathState;

/// A time law with constant path acceleration between grid abscissae.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PiecewiseAccelerationLaw {
    /// Grid abscissae s_i, from 0 to 1, increasing [-].
    pub abscissae: Vec<f64>,
    /// Path speeds v_i = λ̇ at the grid abscissae, 0 at both ends [1/s].
    pub speeds: Vec<f64>,
    /// Constant path acceleration a_i of each interval [1/s²].
    pub accelerations: Vec<f64>,
    /// Times t_i at which the grid abscissae are reached, from 0 [s].
    pub times: Vec<f64>,
}

impl PiecewiseAccelerationLaw {
    /// Law through `abscissae` (0 to 1, increasing) with path speeds `speeds` [1/s] there:
    /// 0 at both ends and > 0 inside.
    pub fn new(abscissae: Vec<f64>, speeds: Vec<f64>) -> Result<Self, ProfileError> {
        super::spline::validate_knots(&abscissae)?;
        let n = abscissae.len();
        if speeds.len() != n {
            return Err(ProfileError::Invalid {
                field: "speeds".into(),
                reason: format!(
                    "has {} entries, expected {n} (one per abscissa)",
                    speeds.len()
                ),
            });
        }
        if speeds[0] != 0.0 || speeds[n - 1] != 0.0 {
            return Err(ProfileError::Invalid {
                field: "speeds".into(),
                reason: "a rest-to-rest law starts and ends at speed 0".into(),
            });
        }
        for (i, &v) in speeds.iter().enumerate().take(n - 1).skip(1) {
            positive(format!("speeds[{i}]"), v)?;
        }
        let mut accelerations = Vec::with_capacity(n - 1);
        let mut times = Vec::with_capacity(n);
        times.push(0.0);
        for i in 0..n - 1 {
            let ds = abscissae[i + 1] - abscissae[i];
            let (v0, v1) = (speeds[i], speeds[i + 1]);
            // (v1 − v0)(v1 + v0)/(2Δs) keeps a_i accurate when v0 ≈ v1.
            accelerations.push((v1 - v0) * (v1 + v0) / (2.0 * ds));
            times.push(times[i] + 2.0 * ds / (v0 + v1));
        }
        let duration = times[n - 1];
        positive("duration", duration)?;
        Ok(Self {
            abscissae,
            speeds,
            accelerations,
            times,
        })
    }

    /// Duration t_f [s].
    pub fn duration(&self) -> f64 {
        *self.times.last().unwrap_or(&0.0)
    }

    /// Grid times [s]: the law is a quadratic in t between them.
    pub fn breakpoints(&self) -> Vec<f64> {
        self.times.clone()
    }

    /// λ, λ̇, λ̈ at `t` in [0, t_f].
    pub fn state(&self, t: f64) -> PathState {
        let last = self.accelerations.len() - 1;
        let piece = match self.times.binary_search_by(|x| x.total_cmp(&t)) {
            Ok(i) => i.min(last),
            Err(i) => i.saturating_sub(1).min(last),
        };
        self.piece_state(piece, t)
    }

    /// λ, λ̇, λ̈ at `t` by the quadratic of interval `piece`, its ends included.
    pub fn piece_state(&self, piece: usize, t: f64) -> PathState {
        let i = piece.min(self.accelerations.len() - 1);
        let length = self.times[i + 1] - self.times[i];
        let tau = (t - self.times[i]).clamp(0.0, length);
        let a = self.accelerations[i];
        // From the nearer end, so that λ is continuous at the grid times to rounding.
        let (position, speed) = if tau <= 0.5 * length {
            (
                self.abscissae[i] + self.speeds[i] * tau + 0.5 * a * tau * tau,
                self.speeds[i] + a * tau,
            )
        } else {
            let rest = length - tau;
            (
                self.abscissae[i + 1] - self.speeds[i + 1] * rest + 0.5 * a * rest * rest,
                self.speeds[i + 1] - a * rest,
            )
        };
        PathState {
            position,
            speed: speed.max(0.0),
            acceleration: a,
        }
    }

    /// The same law run `factor` times slower (speeds ÷ factor, times × factor) [-].
    pub fn stretched(&self, factor: f64) -> Result<Self, ProfileError> {
        positive("stretch factor", factor)?;
        Self::new(
            self.abscissae.clone(),
            self.speeds.iter().map(|v| v / factor).collect(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_trapezoid_exactly() {
        // Accelerate at 4.5 to speed 1.5 by λ = 0.25, cruise to 0.75, decelerate: t_f = 1.
        let s = vec![0.0, 0.25, 0.75, 1.0];
        let law = PiecewiseAccelerationLaw::new(s, vec![0.0, 1.5, 1.5, 0.0]).unwrap();
        assert!((law.duration() - 1.0).abs() < 1e-15);
        assert_eq!(law.accelerations, vec![4.5, 0.0, -4.5]);
        for t in [0.0, 0.1, 1.0 / 3.0, 0.5, 0.8, 1.0] {
            let expected = if t < 1.0 / 3.0 {
                2.25 * t * t
            } else if t < 2.0 / 3.0 {
                0.25 + 1.5 * (t - 1.0 / 3.0)
            } else {
                1.0 - 2.25 * (1.0 - t) * (1.0 - t)
            };
            let state = law.state(t);
            assert!((state.position - expected).abs() < 1e-14, "{t}");
        }
        assert_eq!(law.state(1.0).speed, 0.0);
        let slow = law.stretched(2.0).unwrap();
        assert!((slow.duration() - 2.0).abs() < 1e-15);
    }

    #[test]
    fn rejects_a_rest_inside() {
        let err = PiecewiseAccelerationLaw::new(vec![0.0, 0.5, 1.0], vec![0.0, 0.0, 0.0]);
        assert!(
            matches!(err, Err(ProfileError::OutOfRange { ref field, .. }) if field == "speeds[1]")
        );
    }
}
