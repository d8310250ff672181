//! Noise of the thermal measurement and confident feasibility.
//!
//! One measured cycle predicts the stabilized temperature T_j of eq. (1) with an error: the
//! torque sensor's calibration, a load that varies from cycle to cycle, sensor noise. The best
//! of many single measurements is then biased cool (the winner's curse): it is the one that
//! happened to read low. cycletune therefore
//! - knows the noise σ_j of one cycle's prediction at each point: told by the user in kelvin, or
//!   learnt from repeated measurements of the same cycle as a fraction ρ_j of the duty part of
//!   the rise, T_j − T_amb − γ_j (torque and speed errors scale with the duty), pooled over all
//!   repeated cycles with Σ(n_g − 1) degrees of freedom;
//! - screens every evaluation with an upper bound mean + z·σ/√n (z the normal quantile of the
//!   session's confidence), which the optimizer also aims under;
//! - confirms a cycle before it becomes the result by fresh repeated measurements, never the
//!   ones it was selected on, with a one-sided Student t bound on their mean when σ is learnt
//!   (t with the pooled degrees of freedom), the normal one when σ is told.

use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, Normal, StudentsT};

/// Confidence level of the upper bounds by default [-].
pub const DEFAULT_CONFIDENCE: f64 = 0.99;
/// Fresh cycles measured to confirm a result, and cycles of the nominal settings, by default.
pub const DEFAULT_CONFIRMATIONS: u32 = 3;
/// Fewest and most confirmation cycles.
pub const CONFIRMATIONS_RANGE: (u32, u32) = (2, 20);
/// Lowest and highest confidence level accepted [-].
pub const CONFIDENCE_RANGE: (f64, f64) = (0.5, 0.999_999);
/// Largest noise of one cycle's temperature prediction a user may tell [K].
pub const MAX_TOLD_NOISE_K: f64 = 100.0;
/// Plausible range of a motor temperature reading and of a guard [°C].
pub const MOTOR_TEMPERATURE_RANGE_C: (f64, f64) = (-60.0, 400.0);

/// How a session guards the motors under measurement noise.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetySpec {
    /// Confidence level of the upper bounds of the stabilized temperature, in [0.5, 0.999999].
    #[serde(default = "default_confidence")]
    pub confidence: f64,
    /// Fresh cycles measured at a cycle before it becomes the result, and cycles of the
    /// nominal settings at the start, in [2, 20].
    #[serde(default = "default_confirmations")]
    pub confirmations: u32,
    /// Standard deviation of one cycle's predicted stabilized temperature per point [K], when
    /// known (e.g. from a calibration); absent: learnt from repeated cycles.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub temperature_noise_k: Option<Vec<f64>>,
    /// Live guard per point [°C]: a motor temperature reading above it makes the session hand
    /// out its safest known cycle until the readings are back under it; absent: T_max.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard_c: Option<Vec<f64>>,
}

fn default_confidence() -> f64 {
    DEFAULT_CONFIDENCE
}
fn default_confirmations() -> u32 {
    DEFAULT_CONFIRMATIONS
}

impl Default for SafetySpec {
    fn default() -> Self {
        Self {
            confidence: DEFAULT_CONFIDENCE,
            confirmations: DEFAULT_CONFIRMATIONS,
            temperature_noise_k: None,
            guard_c: None,
        }
    }
}

impl SafetySpec {
    /// Checks the settings against a cell with `points` thermal points; errors name the field.
    pub(crate) fn validate(&self, points: usize) -> Result<(), (String, String)> {
        let (low, high) = CONFIDENCE_RANGE;
        if !(self.confidence.is_finite() && (low..=high).contains(&self.confidence)) {
            return Err((
                "safety.confidence".into(),
                format!("{} must be in [{low}, {high}]", self.confidence),
            ));
        }
        let (low, high) = CONFIRMATIONS_RANGE;
        if !(low..=high).contains(&self.confirmations) {
            return Err((
                "safety.confirmations".into(),
                format!("{} must be in [{low}, {high}]", self.confirmations),
            ));
        }
        let per_point = |name: &str, values: &[f64], range: (f64, f64)| {
            if values.len() != points {
                return Err((
                    format!("safety.{name}"),
                    format!(
                        "has {} entries, the cell has {points} thermal points",
                        values.len()
                    ),
                ));
            }
            match values
                .iter()
                .position(|v| !(v.is_finite() && (range.0..=range.1).contains(v)))
            {
                Some(j) => Err((
                    format!("safety.{name}[{j}]"),
                    format!("{} must be in [{}, {}]", values[j], range.0, range.1),
                )),
                None => Ok(()),
            }
        };
        if let Some(told) = &self.temperature_noise_k {
            per_point("temperature_noise_k", told, (0.0, MAX_TOLD_NOISE_K))?;
        }
        if let Some(guard) = &self.guard_c {
            per_point("guard_c", guard, MOTOR_TEMPERATURE_RANGE_C)?;
        }
        Ok(())
    }

    /// Normal quantile z of the confidence level, for screening and for the optimizer's aim.
    pub fn screening_quantile(&self) -> f64 {
        normal_quantile(self.confidence)
    }
}

/// Standard normal quantile Φ⁻¹(p).
fn normal_quantile(p: f64) -> f64 {
    Normal::standard().inverse_cdf(p)
}

/// Where a session's noise figure comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoiseSource {
    /// Told in the session's `safety.temperature_noise_k`.
    Told,
    /// Learnt from repeated measurements of the same cycles.
    Learnt,
    /// No repeated measurement yet.
    Unknown,
}

/// The noise of one cycle's predicted stabilized temperature, as a session knows it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThermalNoise {
    /// Told, learnt or not yet known.
    pub source: NoiseSource,
    /// Degrees of freedom of the learnt figure, Σ(n_g − 1) over groups of repeated cycles.
    pub degrees_of_freedom: usize,
    /// Learnt σ_j as a fraction of the duty part of the rise, T_j − T_amb − γ_j [-]; empty
    /// when told.
    pub relative: Vec<f64>,
    /// Told σ_j [K]; empty when learnt.
    pub told_k: Vec<f64>,
}

impl ThermalNoise {
    /// The noise told by the user, if any, else nothing known yet.
    pub(crate) fn new(told: Option<&[f64]>) -> Self {
        match told {
            Some(k) => Self {
                source: NoiseSource::Told,
                degrees_of_freedom: 0,
                relative: Vec::new(),
                told_k: k.to_vec(),
            },
            None => Self {
                source: NoiseSource::Unknown,
                degrees_of_freedom: 0,
                relative: Vec::new(),
                told_k: Vec::new(),
            },
        }
    }

    /// Learns ρ_j from `groups` of repeated cycles, each its samples of the duty part of the
    /// rise per point, d_j = T_j − T_amb − γ_j [K], one sample after another (`points` values
    /// each): ρ_j² = Σ_g Σ_i (d_gij − d̄_gj)²/d̄_gj² / Σ_g (n_g − 1). A told figure stays as it
    /// is.
    pub(crate) fn learn<'a>(&mut self, points: usize, groups: impl Iterator<Item = &'a [f64]>) {
        if self.source == NoiseSource::Told || points == 0 {
            return;
        }
        let mut squares = vec![0.0; points];
        let mut dof = 0usize;
        for group in groups {
            let samples = group.len() / points;
            if samples < 2 {
                continue;
            }
            let n = samples as f64;
            let mut usable = false;
            for (j, square) in squares.iter_mut().enumerate() {
                let mean = group.chunks_exact(points).map(|s| s[j]).sum::<f64>() / n;
                // A point the cycle does not heat tells nothing relative about the noise.
                if mean > 1e-9 {
                    *square += group
                        .chunks_exact(points)
                        .map(|s| ((s[j] - mean) / mean).powi(2))
                        .sum::<f64>();
                    usable = true;
                }
            }
            if usable {
                dof += samples - 1;
            }
        }
        if dof == 0 {
            return;
        }
        self.source = NoiseSource::Learnt;
        self.degrees_of_freedom = dof;
        self.relative = squares.iter().map(|s| (s / dof as f64).sqrt()).collect();
    }

    /// σ_j of one cycle at point `j` whose duty part of the rise is `duty_k` [K]; 0 while
    /// nothing is known.
    pub fn std_k(&self, j: usize, duty_k: f64) -> f64 {
        match self.source {
            NoiseSource::Told => self.told_k[j],
            NoiseSource::Learnt => self.relative[j] * duty_k.max(0.0),
            NoiseSource::Unknown => 0.0,
        }
    }

    /// One-sided quantile for a bound confirmed at `confidence` on fresh cycles: normal when σ
    /// is told, Student t with the learnt degrees of freedom, `None` while σ is unknown.
    pub fn confirmation_quantile(&self, confidence: f64) -> Option<f64> {
        match self.source {
            NoiseSource::Told => Some(normal_quantile(confidence)),
            NoiseSource::Learnt => StudentsT::new(0.0, 1.0, self.degrees_of_freedom as f64)
                .ok()
                .map(|t| t.inverse_cdf(confidence)),
            NoiseSource::Unknown => None,
        }
    }
}

/// Upper bound of the mean stabilized temperature per point over `n` cycles with means
/// `mean_c` [°C], duty parts `duty_k` [K], quantile `q` [-]: mean + q·σ_j/√n.
pub(crate) fn upper_bounds(
    noise: &ThermalNoise,
    mean_c: &[f64],
    duty_k: &[f64],
    n: usize,
    q: f64,
) -> Vec<f64> {
    let root = (n.max(1) as f64).sqrt();
    mean_c
        .iter()
        .zip(duty_k)
        .enumerate()
        .map(|(j, (t, d))| t + q * noise.std_k(j, *d) / root)
        .collect()
}
