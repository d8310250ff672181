//! Thermal duty of a measured cycle: the mean squares I_k = (1/t_c)∫Γ_k² dt [N²·m²] and
//! V_k = (1/t_c)∫q̇_k² dt [rad²/s²] of eq. (1) from traces sampled as a PLC records them
//! (timestamps t_0 < t_1 < … < t_{n−1} [s], not evenly spaced, torque Γ_k(t_i) [N·m] and velocity
//! q̇_k(t_i) [rad/s] per axis k), then the stabilized temperature of each point, its margin to
//! T_max and the constraint of eq. (7): ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_c.
//!
//! Signal model: each trace holds samples of a signal that is linear between samples (a PLC's
//! sample-and-ramp record); its exact ∫x(t)² dt is what the default rule computes.
//!
//! Quadrature rules for ∫x(t)² dt on the samples, h_i = t_{i+1} − t_i:
//! - [`Quadrature::LinearInterpolant`] (default): Σ h_i (x_i² + x_i x_{i+1} + x_{i+1}²)/3, the
//!   exact integral of the square of the piecewise-linear interpolant; never negative (each term
//!   is h_i·((x_i + x_{i+1})² + x_i² + x_{i+1}²)/6), exact for the signal model above, error
//!   O(h²) for a smooth signal.
//! - [`Quadrature::Trapezoid`]: Σ h_i (x_i² + x_{i+1}²)/2, the paper's eq. (36); error O(h²),
//!   exact only when x² is piecewise linear.
//! - [`Quadrature::Simpson`]: composite Simpson on x² for evenly spaced timestamps only (every
//!   step within [`EVEN_STEP_TOLERANCE`] of the mean step; the last interval of an odd count by
//!   the parabola through the last three samples). Its weights are then all positive, so it is
//!   never negative; error O(h⁴) for smooth signals. On uneven spacing the parabola weights
//!   (2 − h_{i+1}/h_i) turn negative and the sum can be (−69.84 for a 10 N·m spike sampled at
//!   1 ms before two 10 ms steps), so an uneven trace is refused on `quadrature`.
//!
//! Plausible magnitudes, refused outside so that nothing overflows downstream: cycle times and
//! trace spans up to [`MAX_DURATION`], torque and velocity samples up to [`MAX_SAMPLE_MAGNITUDE`]
//! in absolute value, mean squares up to [`MAX_MEAN_SQUARE`].

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::error::{ModelError, finite, positive, shape};

/// Longest cycle time or trace span accepted [s] (about 11.6 days).
pub const MAX_DURATION: f64 = 1e6;
/// Largest |torque| [N·m] or |velocity| [rad/s] sample accepted in a trace.
pub const MAX_SAMPLE_MAGNITUDE: f64 = 1e6;
/// Largest mean square accepted, torque [N²·m²] or velocity [rad²/s²]: [`MAX_SAMPLE_MAGNITUDE`]².
pub const MAX_MEAN_SQUARE: f64 = 1e12;
/// Simpson's rule applies when every step is within this fraction of the mean step [-]; far
/// below the ratio at which a parabola weight turns negative (2), far above the rounding of
/// timestamps written as multiples of a period.
pub const EVEN_STEP_TOLERANCE: f64 = 1e-6;
use super::thermal::ThermalModel;

/// Rule used to integrate a squared signal over sampled timestamps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Quadrature {
    /// Trapezoid on the squared samples (paper eq. 36), second order.
    Trapezoid,
    /// Exact integral of the squared piecewise-linear interpolant (the documented signal model),
    /// second order for other signals.
    #[default]
    LinearInterpolant,
    /// Composite Simpson on the squared samples, fourth order; evenly spaced timestamps only.
    Simpson,
}

impl Quadrature {
    /// Checks that the rule applies to `timestamps` (strictly increasing, at least two):
    /// Simpson needs evenly spaced samples, refused on `quadrature` otherwise.
    pub fn check(self, timestamps: &[f64]) -> Result<(), ModelError> {
        if self != Self::Simpson || timestamps.len() < 2 {
            return Ok(());
        }
        let n = timestamps.len();
        let mean = (timestamps[n - 1] - timestamps[0]) / (n - 1) as f64;
        for (i, w) in timestamps.windows(2).enumerate() {
            let step = w[1] - w[0];
            if (step - mean).abs() > EVEN_STEP_TOLERANCE * mean {
                return Err(ModelError::Invalid {
                    field: "quadrature".into(),
                    reason: format!(
                        "simpson needs evenly spaced timestamps, but step {i} is {step} s and \
                         the mean step {mean} s; use linear_interpolant (the default) for \
                         uneven traces"
                    ),
                });
            }
        }
        Ok(())
    }
}

/// One measured cycle as a PLC records it: shared timestamps, torque and velocity per axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampledTrace {
    /// Sample times, strictly increasing [s].
    pub timestamps: Vec<f64>,
    /// Joint torque per axis and sample, `torque[axis][sample]` [N·m].
    pub torque: Vec<Vec<f64>>,
    /// Joint velocity per axis and sample, `velocity[axis][sample]` [rad/s].
    pub velocity: Vec<Vec<f64>>,
}

/// Integrals of squared torque and velocity over one cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleIntegrals {
    /// Cycle time t_c [s].
    pub duration: f64,
    /// ∫Γ_k² dt per axis [N²·m²·s].
    pub int_sq_torque: Vec<f64>,
    /// ∫q̇_k² dt per axis [rad²/s].
    pub int_sq_velocity: Vec<f64>,
}

impl CycleIntegrals {
    /// Mean square torque I_k per axis [N²·m²].
    pub fn mean_sq_torque(&self) -> Vec<f64> {
        self.int_sq_torque
            .iter()
            .map(|v| v / self.duration)
            .collect()
    }

    /// Mean square velocity V_k per axis [rad²/s²].
    pub fn mean_sq_velocity(&self) -> Vec<f64> {
        self.int_sq_velocity
            .iter()
            .map(|v| v / self.duration)
            .collect()
    }

    fn validate(&self, axes: usize) -> Result<(), ModelError> {
        check_duration("duration", self.duration)?;
        let largest = MAX_MEAN_SQUARE * self.duration;
        check_values("int_sq_torque", &self.int_sq_torque, axes, largest)?;
        check_values("int_sq_velocity", &self.int_sq_velocity, axes, largest)
    }
}

/// Checks that a cycle time is in (0, [`MAX_DURATION`]].
fn check_duration(field: &str, value: f64) -> Result<(), ModelError> {
    positive(field, value)?;
    at_most(field, value, MAX_DURATION)
}

fn check_values(field: &str, values: &[f64], axes: usize, largest: f64) -> Result<(), ModelError> {
    shape(field, axes, values.len())?;
    for (k, v) in values.iter().enumerate() {
        let name = format!("{field}[{k}]");
        super::error::non_negative(name.clone(), *v)?;
        at_most(name, *v, largest)?;
    }
    Ok(())
}

/// Refuses `value` above `largest`, naming the field and the bound.
fn at_most(field: impl Into<String>, value: f64, largest: f64) -> Result<(), ModelError> {
    if value <= largest {
        Ok(())
    } else {
        Err(ModelError::Invalid {
            field: field.into(),
            reason: format!("{value} is above the plausible maximum {largest:e}"),
        })
    }
}

/// ∫x(t)² dt over the samples by `rule`; `timestamps` strictly increasing, same length as `x`.
fn integrate_squared(timestamps: &[f64], x: &[f64], rule: Quadrature) -> f64 {
    let n = timestamps.len();
    let h = |i: usize| timestamps[i + 1] - timestamps[i];
    let sq = |i: usize| x[i] * x[i];
    match rule {
        Quadrature::Trapezoid => (0..n - 1).map(|i| 0.5 * h(i) * (sq(i) + sq(i + 1))).sum(),
        Quadrature::LinearInterpolant => (0..n - 1)
            .map(|i| h(i) * (sq(i) + x[i] * x[i + 1] + sq(i + 1)) / 3.0)
            .sum(),
        Quadrature::Simpson => {
            let intervals = n - 1;
            if intervals == 1 {
                return 0.5 * h(0) * (sq(0) + sq(1));
            }
            let mut total = 0.0;
            let mut i = 0;
            while i + 2 <= intervals {
                let (h0, h1) = (h(i), h(i + 1));
                total += (h0 + h1) / 6.0
                    * ((2.0 - h1 / h0) * sq(i)
                        + (h0 + h1) * (h0 + h1) / (h0 * h1) * sq(i + 1)
                        + (2.0 - h0 / h1) * sq(i + 2));
                i += 2;
            }
            if intervals % 2 == 1 {
                // Last interval alone: the parabola through the last three samples, integrated
                // over its final interval only.
                let (h0, h1) = (h(intervals - 2), h(intervals - 1));
                let (f0, f1, f2) = (sq(n - 3), sq(n - 2), sq(n - 1));
                total += f2 * (2.0 * h1 * h1 + 3.0 * h0 * h1) / (6.0 * (h0 + h1))
                    + f1 * (h1 * h1 + 3.0 * h1 * h0) / (6.0 * h0)
                    - f0 * h1 * h1 * h1 / (6.0 * h0 * (h0 + h1));
            }
            total
        }
    }
}

impl SampledTrace {
    /// Number of axes recorded.
    pub fn axes(&self) -> usize {
        self.torque.len()
    }

    /// Checks shapes, finiteness and strictly increasing timestamps, naming the offending field
    /// (`timestamps[7]`, `torque[2][15]`).
    pub fn validate(&self) -> Result<(), ModelError> {
        let n = self.timestamps.len();
        if n < 2 {
            return Err(ModelError::Invalid {
                field: "timestamps".into(),
                reason: format!("at least 2 samples are needed, got {n}"),
            });
        }
        // The field names are built only for the sample at fault: a valid trace of 50 000
        // samples costs one comparison per sample, no allocation.
        for (i, t) in self.timestamps.iter().enumerate() {
            if !t.is_finite() {
                finite(format!("timestamps[{i}]"), *t)?;
            }
            if i > 0 && *t <= self.timestamps[i - 1] {
                return Err(ModelError::Invalid {
                    field: format!("timestamps[{i}]"),
                    reason: format!(
                        "timestamps must increase strictly: {t} follows {}",
                        self.timestamps[i - 1]
                    ),
                });
            }
        }
        let span = self.timestamps[n - 1] - self.timestamps[0];
        if span > MAX_DURATION {
            return Err(ModelError::Invalid {
                field: format!("timestamps[{}]", n - 1),
                reason: format!(
                    "the trace spans {span} s, more than the plausible maximum {MAX_DURATION:e} s"
                ),
            });
        }
        if self.torque.is_empty() {
            return Err(ModelError::Invalid {
                field: "torque".into(),
                reason: "at least one axis is needed".into(),
            });
        }
        shape("velocity", self.torque.len(), self.velocity.len())?;
        for (name, signal) in [("torque", &self.torque), ("velocity", &self.velocity)] {
            for (k, samples) in signal.iter().enumerate() {
                shape(format!("{name}[{k}]"), n, samples.len())?;
                // NaN is neither finite nor within the bound.
                if let Some(i) = samples
                    .iter()
                    .position(|v| !(v.is_finite() && v.abs() <= MAX_SAMPLE_MAGNITUDE))
                {
                    let field = format!("{name}[{k}][{i}]");
                    finite(field.clone(), samples[i])?;
                    at_most(field, samples[i].abs(), MAX_SAMPLE_MAGNITUDE)?;
                }
            }
        }
        Ok(())
    }

    /// Integrals of squared torque and velocity over the trace by `rule`, after validation (the
    /// trace, then the rule on its timestamps). Sessions and the thermal prediction both take
    /// their mean squares from here, with [`Quadrature::default`] unless the caller chose.
    pub fn integrals(&self, rule: Quadrature) -> Result<CycleIntegrals, ModelError> {
        self.validate()?;
        rule.check(&self.timestamps)?;
        Ok(self.integrals_unchecked(rule))
    }

    /// [`Self::integrals`] of a trace already validated and checked against `rule`.
    fn integrals_unchecked(&self, rule: Quadrature) -> CycleIntegrals {
        let t = &self.timestamps;
        CycleIntegrals {
            duration: t[t.len() - 1] - t[0],
            int_sq_torque: self
                .torque
                .iter()
                .map(|x| integrate_squared(t, x, rule))
                .collect(),
            int_sq_velocity: self
                .velocity
                .iter()
                .map(|x| integrate_squared(t, x, rule))
                .collect(),
        }
    }
}

/// What is known of a cycle's thermal duty; the input of a thermal prediction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CycleDuty {
    /// Sampled traces of the whole cycle.
    Trace {
        /// The traces.
        trace: SampledTrace,
        /// Quadrature rule; the linear interpolant by default.
        #[serde(default)]
        quadrature: Quadrature,
    },
    /// Integrals over the cycle and its duration.
    Integrals(CycleIntegrals),
    /// Mean squares only; the constraint of eq. (7) then needs `duration`.
    MeanSquares {
        /// I_k per axis [N²·m²].
        mean_sq_torque: Vec<f64>,
        /// V_k per axis [rad²/s²].
        mean_sq_velocity: Vec<f64>,
        /// Cycle time t_c, if known [s].
        #[serde(default)]
        duration: Option<f64>,
    },
}

/// Predicted stabilized temperatures of a cycle repeated forever (eq. 1 and 7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThermalPrediction {
    /// Mean square torque I_k per axis [N²·m²].
    pub mean_sq_torque: Vec<f64>,
    /// Mean square velocity V_k per axis [rad²/s²].
    pub mean_sq_velocity: Vec<f64>,
    /// Cycle time t_c, when known [s].
    pub duration: Option<f64>,
    /// Stabilized temperature per point, T_amb + ΔT_j [°C].
    pub stabilized_temperature_c: Vec<f64>,
    /// Remaining margin per point, T_max,j − stabilized temperature [K]; negative means overheating.
    pub margin_k: Vec<f64>,
    /// Constraint of eq. (7) per point, −margin·t_c [K·s]; ≤ 0 is admissible.
    pub constraint: Option<Vec<f64>>,
    /// Index of the point with the smallest margin.
    pub limiting_point: usize,
    /// True when every point stays at or under its maximum temperature.
    pub within_limits: bool,
}

impl ThermalModel {
    /// Predicts the stabilized temperatures of a cycle repeated forever; rejects inputs whose
    /// shape does not match the model, naming the field.
    pub fn predict(&self, duty: &CycleDuty) -> Result<ThermalPrediction, ModelError> {
        let axes = self.axes();
        let (mean_sq_torque, mean_sq_velocity, duration) = match duty {
            CycleDuty::Trace { trace, quadrature } => {
                shape("trace.torque", axes, trace.torque.len())?;
                trace.validate().map_err(|e| prefixed("trace", e))?;
                quadrature.check(&trace.timestamps)?;
                let integrals = trace.integrals_unchecked(*quadrature);
                (
                    integrals.mean_sq_torque(),
                    integrals.mean_sq_velocity(),
                    Some(integrals.duration),
                )
            }
            CycleDuty::Integrals(integrals) => {
                integrals.validate(axes)?;
                (
                    integrals.mean_sq_torque(),
                    integrals.mean_sq_velocity(),
                    Some(integrals.duration),
                )
            }
            CycleDuty::MeanSquares {
                mean_sq_torque,
                mean_sq_velocity,
                duration,
            } => {
                check_values("mean_sq_torque", mean_sq_torque, axes, MAX_MEAN_SQUARE)?;
                check_values("mean_sq_velocity", mean_sq_velocity, axes, MAX_MEAN_SQUARE)?;
                if let Some(d) = duration {
                    check_duration("duration", *d)?;
                }
                (mean_sq_torque.clone(), mean_sq_velocity.clone(), *duration)
            }
        };
        let temperature = self.stabilized_temperature(
            &DVector::from_column_slice(&mean_sq_torque),
            &DVector::from_column_slice(&mean_sq_velocity),
        );
        let margin = self.max_c() - &temperature;
        let constraint: Option<Vec<f64>> =
            duration.map(|d| margin.iter().map(|m| -m * d).collect());
        // Bounded inputs keep this finite unless the cell's own coefficients are extreme; an
        // answer with a non-finite number is refused rather than sent as `null`.
        let finite_answer = margin.iter().all(|m| m.is_finite())
            && constraint.iter().flatten().all(|c| c.is_finite());
        if !finite_answer {
            return Err(ModelError::Invalid {
                field: match duty {
                    CycleDuty::Trace { .. } => "trace",
                    CycleDuty::Integrals(_) => "int_sq_torque",
                    CycleDuty::MeanSquares { .. } => "mean_sq_torque",
                }
                .into(),
                reason: "the cell's thermal model gives a non-finite temperature for this duty"
                    .into(),
            });
        }
        let limiting_point = margin.argmin().0;
        Ok(ThermalPrediction {
            within_limits: margin.iter().all(|m| *m >= 0.0),
            constraint,
            mean_sq_torque,
            mean_sq_velocity,
            duration,
            stabilized_temperature_c: temperature.iter().copied().collect(),
            margin_k: margin.iter().copied().collect(),
            limiting_point,
        })
    }
}

/// Puts `prefix.` in front of the field an error names.
pub(crate) fn prefixed(prefix: &str, error: ModelError) -> ModelError {
    match error {
        ModelError::OutOfRange {
            field,
            value,
            requirement,
        } => ModelError::OutOfRange {
            field: format!("{prefix}.{field}"),
            value,
            requirement,
        },
        ModelError::Shape {
            field,
            expected,
            actual,
        } => ModelError::Shape {
            field: format!("{prefix}.{field}"),
            expected,
            actual,
        },
        ModelError::Invalid { field, reason } => ModelError::Invalid {
            field: format!("{prefix}.{field}"),
            reason,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Timestamps on [0, 1] with ±30 % jitter on a step of 1/n, deterministic.
    fn jittered(n: usize) -> Vec<f64> {
        let step = 1.0 / n as f64;
        (0..=n)
            .map(|i| {
                if i == 0 || i == n {
                    i as f64 * step
                } else {
                    (i as f64 + 0.3 * ((i * 7919 % 13) as f64 / 6.0 - 1.0)) * step
                }
            })
            .collect()
    }

    /// Evenly spaced timestamps on [0, 1], n intervals.
    fn even(n: usize) -> Vec<f64> {
        (0..=n).map(|i| i as f64 / n as f64).collect()
    }

    #[test]
    fn linear_signals_are_exact_on_uneven_grids_and_simpson_on_even_ones() {
        // x = 2 − 3t ⇒ ∫₀¹ x² dt = [−(2 − 3t)³/9]₀¹ = (8 + 1)/9 = 1.
        for n in [2, 3, 7, 10] {
            let t = jittered(n);
            let x: Vec<f64> = t.iter().map(|t| 2.0 - 3.0 * t).collect();
            let exact = integrate_squared(&t, &x, Quadrature::LinearInterpolant);
            assert!((exact - 1.0).abs() < 1e-13, "n={n}: {exact}");
            let t = even(n);
            let x: Vec<f64> = t.iter().map(|t| 2.0 - 3.0 * t).collect();
            assert!(Quadrature::Simpson.check(&t).is_ok());
            let got = integrate_squared(&t, &x, Quadrature::Simpson);
            assert!((got - 1.0).abs() < 1e-13, "n={n}: {got}");
        }
    }

    #[test]
    fn linear_interpolant_is_exact_for_piecewise_linear_signals() {
        // Triangle wave through (0,0), (0.3,3), (1,−4): ∫x² = 0.3·9/3 + 0.7·(9 − 12 + 16)/3.
        let t = [0.0, 0.3, 1.0];
        let x = [0.0, 3.0, -4.0];
        let got = integrate_squared(&t, &x, Quadrature::LinearInterpolant);
        assert!((got - (0.9 + 0.7 * 13.0 / 3.0)).abs() < 1e-13);
    }

    #[test]
    fn orders_of_convergence_on_a_smooth_trace() {
        // x = sin(3t) + 0.5 ⇒ ∫₀¹ x² = ∫ sin²(3t) + sin(3t) + 0.25
        //   = 1/2 − sin(6)/12 + (1 − cos 3)/3 + 1/4.
        let exact = 0.5 - 6f64.sin() / 12.0 + (1.0 - 3f64.cos()) / 3.0 + 0.25;
        let error = |n: usize, rule| {
            // Simpson applies to even grids only; the others are run on jittered ones.
            let t = if rule == Quadrature::Simpson {
                even(n)
            } else {
                jittered(n)
            };
            let x: Vec<f64> = t.iter().map(|t| (3.0 * t).sin() + 0.5).collect();
            (integrate_squared(&t, &x, rule) - exact).abs()
        };
        for (rule, order) in [
            (Quadrature::Trapezoid, 2.0),
            (Quadrature::LinearInterpolant, 2.0),
            (Quadrature::Simpson, 4.0),
        ] {
            let observed = (error(40, rule) / error(320, rule)).log2() / 3.0;
            assert!(observed > order - 0.3, "{rule:?}: order {observed}");
        }
        assert!(error(320, Quadrature::Simpson) < 1e-8);
    }

    #[test]
    fn simpson_refuses_uneven_timestamps_by_name() {
        let err = Quadrature::Simpson
            .check(&[0.0, 0.001, 0.011, 0.021])
            .unwrap_err();
        assert_eq!(err.field(), "quadrature");
        assert!(Quadrature::Simpson.check(&[0.0, 1e-300, 1.0]).is_err());
        // Multiples of a 4 ms period far from the origin stay even within rounding.
        let t: Vec<f64> = (0..1000).map(|i| 3600.0 + 0.004 * i as f64).collect();
        assert!(Quadrature::Simpson.check(&t).is_ok());
        for rule in [Quadrature::Trapezoid, Quadrature::LinearInterpolant] {
            assert!(rule.check(&[0.0, 1e-300, 1.0]).is_ok());
        }
    }

    #[test]
    fn bad_traces_name_the_field() {
        let good = SampledTrace {
            timestamps: vec![0.0, 0.1, 0.2],
            torque: vec![vec![1.0, 2.0, 3.0], vec![0.0, 0.0, 0.0]],
            velocity: vec![vec![1.0, 1.0, 1.0], vec![0.0, 0.0, 0.0]],
        };
        assert!(good.validate().is_ok());
        let mut t = good.clone();
        t.timestamps[2] = 0.1;
        assert_eq!(t.validate().unwrap_err().field(), "timestamps[2]");
        let mut t = good.clone();
        t.torque[1].pop();
        assert_eq!(t.validate().unwrap_err().field(), "torque[1]");
        let mut t = good.clone();
        t.velocity[0][1] = f64::NAN;
        assert_eq!(t.validate().unwrap_err().field(), "velocity[0][1]");
        let mut t = good;
        t.velocity.pop();
        assert_eq!(t.validate().unwrap_err().field(), "velocity");
    }
}
