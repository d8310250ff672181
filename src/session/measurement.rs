use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::error::SessionError;
use crate::model::{MAX_DURATION, MAX_MEAN_SQUARE, Quadrature, SampledTrace, ThermalModel};

/// Largest relative gap between the span of the traces and the measured cycle time [-]: the
/// traces must cover the cycle, up to a sample period or two at the ends.
pub const TRACE_COVERAGE_TOLERANCE: f64 = 0.02;

/// Longest abort reason kept, in characters: an operator's sentence, not a log dump.
pub const MAX_REASON_CHARS: usize = 1000;

/// What a cell's gateway posts after running a cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case", deny_unknown_fields)]
pub enum Measurement {
    /// The cycle ran to its end.
    Completed {
        /// Cycle number k of the request that was run.
        cycle: u64,
        /// Measured cycle time t_c, from the start of the first motion to the start of the next
        /// cycle, waits included [s].
        cycle_time_s: f64,
        /// Torques and velocities measured during the cycle.
        duty: MeasuredDuty,
        /// Motor temperatures read at the end of the cycle, per thermal point [°C], when the
        /// cell has sensors there; above the session's guard the session slows down.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor_temperature_c: Option<Vec<f64>>,
    },
    /// The cycle was aborted (safety stop, operator); it counts as a failed evaluation.
    Aborted {
        /// Cycle number k of the request that was run.
        cycle: u64,
        /// Why, in the operator's words.
        reason: String,
        /// Motor temperatures read when the cycle stopped, per thermal point [°C].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        motor_temperature_c: Option<Vec<f64>>,
    },
}

impl Measurement {
    /// Cycle number k the measurement is for.
    pub fn cycle(&self) -> u64 {
        match self {
            Self::Completed { cycle, .. } | Self::Aborted { cycle, .. } => *cycle,
        }
    }

    /// Motor temperatures read with the cycle, per thermal point [°C], if any.
    pub fn motor_temperatures(&self) -> Option<&[f64]> {
        match self {
            Self::Completed {
                motor_temperature_c,
                ..
            }
            | Self::Aborted {
                motor_temperature_c,
                ..
            } => motor_temperature_c.as_deref(),
        }
    }
}

/// Torques and velocities of a cycle: raw traces, or their mean squares.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MeasuredDuty {
    /// Raw traces over the whole cycle: timestamps [s], `torque[axis][sample]` [N·m],
    /// `velocity[axis][sample]` [rad/s].
    Traces(SampledTrace),
    /// Mean squares over the cycle, per axis.
    MeanSquares {
        /// I_k = (1/t_c)∫Γ_k² dt [N²·m²].
        mean_sq_torque: Vec<f64>,
        /// V_k = (1/t_c)∫q̇_k² dt [rad²/s²].
        mean_sq_velocity: Vec<f64>,
    },
}

/// What one measured cycle says about the thermal constraint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleEvaluation {
    /// Measured cycle time t_c [s].
    pub cycle_time_s: f64,
    /// Mean square torque I_k per axis [N²·m²].
    pub mean_sq_torque: Vec<f64>,
    /// Mean square velocity V_k per axis [rad²/s²].
    pub mean_sq_velocity: Vec<f64>,
    /// Predicted stabilized temperature per point, eq. (1) [°C].
    pub predicted_temperature_c: Vec<f64>,
    /// Constraint of eq. (7) per point, ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_c [K·s].
    pub constraint_k_s: Vec<f64>,
    /// Scaled constraint per point, (T_pred − T_max)/(T_max − γ − T_amb) = eq. (7)/(headroom·t_c)
    /// [-]: same sign as eq. (7), ≤ 0 when feasible, −1 for a robot at rest.
    pub constraints: Vec<f64>,
}

/// Checks a completed measurement and evaluates it through the thermal model (eq. 1 and 7).
pub(crate) fn evaluate(
    thermal: &ThermalModel,
    cycle_time_s: f64,
    duty: &MeasuredDuty,
) -> Result<CycleEvaluation, SessionError> {
    // A bound far above any robot cycle keeps every product of the evaluation finite.
    if !(cycle_time_s.is_finite() && cycle_time_s > 0.0 && cycle_time_s <= MAX_DURATION) {
        return Err(SessionError::measurement(
            "cycle_time_s",
            format!("{cycle_time_s} s must be finite, > 0 and <= {MAX_DURATION:e}"),
        ));
    }
    let axes = thermal.axes();
    let (mean_sq_torque, mean_sq_velocity) = match duty {
        MeasuredDuty::Traces(trace) => {
            for (name, signal) in [("torque", &trace.torque), ("velocity", &trace.velocity)] {
                if signal.len() != axes {
                    return Err(SessionError::measurement(
                        format!("duty.{name}"),
                        format!("has {} axes, the cell has {axes}", signal.len()),
                    ));
                }
            }
            let integrals = trace.integrals(Quadrature::default()).map_err(|e| {
                SessionError::measurement(format!("duty.{}", e.field()), e.to_string())
            })?;
            let span = integrals.duration;
            if (span - cycle_time_s).abs() > TRACE_COVERAGE_TOLERANCE * cycle_time_s {
                return Err(SessionError::measurement(
                    "duty.timestamps",
                    format!(
                        "span {span} s of the traces does not cover the cycle time {cycle_time_s} s \
                         (tolerance {} %)",
                        100.0 * TRACE_COVERAGE_TOLERANCE
                    ),
                ));
            }
            (integrals.mean_sq_torque(), integrals.mean_sq_velocity())
        }
        MeasuredDuty::MeanSquares {
            mean_sq_torque,
            mean_sq_velocity,
        } => {
            for (name, values) in [
                ("mean_sq_torque", mean_sq_torque),
                ("mean_sq_velocity", mean_sq_velocity),
            ] {
                if values.len() != axes {
                    return Err(SessionError::measurement(
                        format!("duty.{name}"),
                        format!("has {} entries, the cell has {axes} axes", values.len()),
                    ));
                }
                if let Some(k) = values
                    .iter()
                    .position(|v| !(v.is_finite() && (0.0..=MAX_MEAN_SQUARE).contains(v)))
                {
                    return Err(SessionError::measurement(
                        format!("duty.{name}[{k}]"),
                        format!("{} must be in [0, {MAX_MEAN_SQUARE:e}]", values[k]),
                    ));
                }
            }
            (mean_sq_torque.clone(), mean_sq_velocity.clone())
        }
    };
    let temperature = thermal.stabilized_temperature(
        &DVector::from_column_slice(&mean_sq_torque),
        &DVector::from_column_slice(&mean_sq_velocity),
    );
    let headroom = thermal.headroom();
    let max_c = thermal.max_c();
    let constraints: Vec<f64> = (0..thermal.points())
        .map(|j| (temperature[j] - max_c[j]) / headroom[j])
        .collect();
    // Eq. (7) with ∫x² dt = t_c · mean square: (T_pred − T_max)·t_c.
    let constraint_k_s = (0..thermal.points())
        .map(|j| (temperature[j] - max_c[j]) * cycle_time_s)
        .collect();
    if let Some(j) = constraints.iter().position(|c| !c.is_finite()) {
        return Err(SessionError::measurement(
            "duty",
            format!("gives a non-finite predicted temperature at point {j}"),
        ));
    }
    Ok(CycleEvaluation {
        cycle_time_s,
        mean_sq_torque,
        mean_sq_velocity,
        predicted_temperature_c: temperature.iter().copied().collect(),
        constraint_k_s,
        constraints,
    })
}

/// Checks what an aborted measurement says: a reason of bounded length.
pub(crate) fn check_reason(reason: &str) -> Result<(), SessionError> {
    let chars = reason.chars().count();
    if chars > MAX_REASON_CHARS {
        return Err(SessionError::measurement(
            "reason",
            format!("has {chars} characters, at most {MAX_REASON_CHARS} are kept"),
        ));
    }
    Ok(())
}

/// FNV-1a 64-bit fingerprint of a measurement's JSON body, stable across runs.
pub(crate) fn fingerprint(measurement: &Measurement) -> u64 {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;
    let bytes = serde_json::to_vec(measurement).unwrap_or_default();
    bytes
        .iter()
        .fold(OFFSET, |h, b| (h ^ u64::from(*b)).wrapping_mul(PRIME))
}
