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

/// 64-bit fingerprint of a measurement's values, stable across runs: FNV-1a over 64-bit words
/// (the variant, the cycle, the bits of every number, the lengths of every list and the bytes of
/// the reason), with a final avalanche. Two measurements with the same values, however their
/// JSON was spelled, have the same fingerprint; nothing is serialized.
pub(crate) fn fingerprint(measurement: &Measurement) -> u64 {
    let mut hash = WordHash::new();
    let temperatures = |hash: &mut WordHash, readings: &Option<Vec<f64>>| match readings {
        Some(values) => {
            hash.word(1);
            hash.floats(values);
        }
        None => hash.word(0),
    };
    match measurement {
        Measurement::Completed {
            cycle,
            cycle_time_s,
            duty,
            motor_temperature_c,
        } => {
            hash.word(1);
            hash.word(*cycle);
            hash.word(cycle_time_s.to_bits());
            match duty {
                MeasuredDuty::Traces(trace) => {
                    hash.word(1);
                    hash.floats(&trace.timestamps);
                    for signal in [&trace.torque, &trace.velocity] {
                        hash.word(signal.len() as u64);
                        for axis in signal {
                            hash.floats(axis);
                        }
                    }
                }
                MeasuredDuty::MeanSquares {
                    mean_sq_torque,
                    mean_sq_velocity,
                } => {
                    hash.word(2);
                    hash.floats(mean_sq_torque);
                    hash.floats(mean_sq_velocity);
                }
            }
            temperatures(&mut hash, motor_temperature_c);
        }
        Measurement::Aborted {
            cycle,
            reason,
            motor_temperature_c,
        } => {
            hash.word(2);
            hash.word(*cycle);
            hash.word(reason.len() as u64);
            for chunk in reason.as_bytes().chunks(8) {
                let mut word = [0u8; 8];
                word[..chunk.len()].copy_from_slice(chunk);
                hash.word(u64::from_le_bytes(word));
            }
            temperatures(&mut hash, motor_temperature_c);
        }
    }
    hash.finish()
}

/// FNV-1a over 64-bit words.
struct WordHash(u64);

impl WordHash {
    const OFFSET: u64 = 0xcbf2_9ce4_8422_2325;
    const PRIME: u64 = 0x0000_0100_0000_01b3;

    fn new() -> Self {
        Self(Self::OFFSET)
    }

    fn word(&mut self, word: u64) {
        self.0 = (self.0 ^ word).wrapping_mul(Self::PRIME);
    }

    /// The length, then the bits of each value.
    fn floats(&mut self, values: &[f64]) {
        self.word(values.len() as u64);
        for value in values {
            self.word(value.to_bits());
        }
    }

    /// The state, avalanched (the finalizer of SplitMix64) so that every input bit reaches
    /// every output bit.
    fn finish(self) -> u64 {
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
}

/// Why a measurement body could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct WireError {
    /// Path of the offending value (`duty.torque[1][17]`), empty for the body as a whole.
    pub field: String,
    /// What is wrong, starting with the path.
    pub detail: String,
    /// The body is not JSON at all (a syntax error, cut short): a 400 rather than a 422.
    pub malformed: bool,
}

/// The members a measurement may have, all optional, so that the tags `status` and `duty.kind`
/// may come in any order and every error keeps its path; repeated and unknown members are
/// refused by the derived reader.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WireMeasurement {
    status: Option<String>,
    #[serde(default, deserialize_with = "cycle_number")]
    cycle: Option<u64>,
    cycle_time_s: Option<f64>,
    duty: Option<WireDuty>,
    motor_temperature_c: Option<Vec<f64>>,
    reason: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct WireDuty {
    kind: Option<String>,
    timestamps: Option<Vec<f64>>,
    torque: Option<Vec<Vec<f64>>>,
    velocity: Option<Vec<Vec<f64>>>,
    mean_sq_torque: Option<Vec<f64>>,
    mean_sq_velocity: Option<Vec<f64>>,
}

/// A cycle number: a whole number, also written with a zero fraction (`864.0`), as JSON
/// Schema's `integer` allows.
fn cycle_number<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Option<u64>, D::Error> {
    struct Visitor;
    impl serde::de::Visitor<'_> for Visitor {
        type Value = Option<u64>;
        fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
            f.write_str("a cycle number (an integer >= 0)")
        }
        fn visit_u64<E: serde::de::Error>(self, value: u64) -> Result<Self::Value, E> {
            Ok(Some(value))
        }
        fn visit_i64<E: serde::de::Error>(self, value: i64) -> Result<Self::Value, E> {
            u64::try_from(value)
                .map(Some)
                .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(value), &self))
        }
        fn visit_f64<E: serde::de::Error>(self, value: f64) -> Result<Self::Value, E> {
            // 2^64, exactly representable.
            const U64_END: f64 = 18_446_744_073_709_551_616.0;
            if value.fract() == 0.0 && (0.0..U64_END).contains(&value) {
                Ok(Some(value as u64))
            } else {
                Err(E::invalid_type(serde::de::Unexpected::Float(value), &self))
            }
        }
        fn visit_unit<E: serde::de::Error>(self) -> Result<Self::Value, E> {
            Ok(None)
        }
    }
    deserializer.deserialize_any(Visitor)
}

impl Measurement {
    /// Reads a measurement from its JSON body in one pass, naming the path of any error: the
    /// tags `status` and `duty.kind` in any order, a repeated or unknown member refused, the
    /// cycle number also as `864.0`. The reading of posted and of stored bodies alike.
    pub fn from_json(body: &[u8]) -> Result<Self, WireError> {
        if body.iter().find(|byte| !byte.is_ascii_whitespace()) != Some(&b'{') {
            // Not an object: either not JSON at all or JSON of another kind.
            let malformed = serde_json::from_slice::<serde::de::IgnoredAny>(body).is_err();
            return Err(WireError {
                field: String::new(),
                detail: if malformed {
                    "the request body is not valid JSON".to_owned()
                } else {
                    "the request body must be a JSON object".to_owned()
                },
                malformed,
            });
        }
        // Tracking the path of every value costs a quarter of the reading of a trace: it is
        // done only to name what is wrong in a body already refused.
        let mut deserializer = serde_json::Deserializer::from_slice(body);
        let wire = match WireMeasurement::deserialize(&mut deserializer) {
            Ok(wire) => wire,
            Err(_) => {
                let mut again = serde_json::Deserializer::from_slice(body);
                return Err(
                    match serde_path_to_error::deserialize::<_, WireMeasurement>(&mut again) {
                        Err(err) => wire_error(err),
                        // Not expected: the same reader refused it just before.
                        Ok(_) => WireError {
                            field: String::new(),
                            detail: "the measurement cannot be read".to_owned(),
                            malformed: false,
                        },
                    },
                );
            }
        };
        // Nothing but white space after the object.
        deserializer.end().map_err(|err| WireError {
            field: String::new(),
            detail: format!("the request body is not valid JSON: {err}"),
            malformed: true,
        })?;
        wire.into_measurement()
    }
}

/// A reading error as a [`WireError`]: syntax and a cut-short body are malformed; a number out
/// of range of f64 and a value that does not fit are not, and name their path.
fn wire_error(err: serde_path_to_error::Error<serde_json::Error>) -> WireError {
    use serde_json::error::Category;
    let path = err.path().to_string();
    let path = if path == "." { String::new() } else { path };
    let inner = err.into_inner();
    let message = inner.to_string();
    let out_of_range = message.starts_with("number out of range");
    let malformed = match inner.classify() {
        Category::Syntax => !out_of_range,
        Category::Eof | Category::Io => true,
        Category::Data => false,
    };
    if malformed {
        return WireError {
            field: String::new(),
            detail: format!("the request body is not valid JSON: {message}"),
            malformed,
        };
    }
    // A missing or repeated member's path ends at the object that holds it.
    let missing = ["missing field `", "duplicate field `"]
        .iter()
        .find_map(|prefix| message.strip_prefix(prefix))
        .and_then(|rest| rest.split('`').next());
    let field = match (missing, path.is_empty()) {
        (Some(name), true) => name.to_owned(),
        (Some(name), false) => format!("{path}.{name}"),
        (None, _) => path,
    };
    WireError {
        detail: if field.is_empty() {
            message
        } else {
            format!("{field}: {message}")
        },
        field,
        malformed: false,
    }
}

fn invalid(field: &str, reason: impl std::fmt::Display) -> WireError {
    WireError {
        field: field.to_owned(),
        detail: format!("{field}: {reason}"),
        malformed: false,
    }
}

fn required<T>(value: Option<T>, field: &str) -> Result<T, WireError> {
    value.ok_or_else(|| invalid(field, "missing"))
}

/// Refuses a member present that the variant does not have.
fn absent<T>(value: &Option<T>, field: &str, variant: &str) -> Result<(), WireError> {
    match value {
        Some(_) => Err(invalid(
            field,
            format!("unknown field for a {variant} measurement"),
        )),
        None => Ok(()),
    }
}

impl WireMeasurement {
    fn into_measurement(self) -> Result<Measurement, WireError> {
        let status = required(self.status, "status")?;
        let cycle = |cycle: Option<u64>| required(cycle, "cycle");
        match status.as_str() {
            "aborted" => {
                absent(&self.cycle_time_s, "cycle_time_s", "aborted")?;
                absent(&self.duty, "duty", "aborted")?;
                Ok(Measurement::Aborted {
                    cycle: cycle(self.cycle)?,
                    reason: required(self.reason, "reason")?,
                    motor_temperature_c: self.motor_temperature_c,
                })
            }
            "completed" => {
                absent(&self.reason, "reason", "completed")?;
                let cycle = cycle(self.cycle)?;
                let cycle_time_s = required(self.cycle_time_s, "cycle_time_s")?;
                let duty = required(self.duty, "duty")?.into_duty()?;
                Ok(Measurement::Completed {
                    cycle,
                    cycle_time_s,
                    duty,
                    motor_temperature_c: self.motor_temperature_c,
                })
            }
            other => Err(invalid(
                "status",
                format!("{other:?} is not one of completed, aborted"),
            )),
        }
    }
}

impl WireDuty {
    fn into_duty(self) -> Result<MeasuredDuty, WireError> {
        let kind = required(self.kind, "duty.kind")?;
        match kind.as_str() {
            "traces" => {
                absent(&self.mean_sq_torque, "duty.mean_sq_torque", "traces")?;
                absent(&self.mean_sq_velocity, "duty.mean_sq_velocity", "traces")?;
                Ok(MeasuredDuty::Traces(SampledTrace {
                    timestamps: required(self.timestamps, "duty.timestamps")?,
                    torque: required(self.torque, "duty.torque")?,
                    velocity: required(self.velocity, "duty.velocity")?,
                }))
            }
            "mean_squares" => {
                absent(&self.timestamps, "duty.timestamps", "mean_squares")?;
                absent(&self.torque, "duty.torque", "mean_squares")?;
                absent(&self.velocity, "duty.velocity", "mean_squares")?;
                Ok(MeasuredDuty::MeanSquares {
                    mean_sq_torque: required(self.mean_sq_torque, "duty.mean_sq_torque")?,
                    mean_sq_velocity: required(self.mean_sq_velocity, "duty.mean_sq_velocity")?,
                })
            }
            other => Err(invalid(
                "duty.kind",
                format!("{other:?} is not one of traces, mean_squares"),
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read(body: &str) -> Result<Measurement, WireError> {
        Measurement::from_json(body.as_bytes())
    }

    #[test]
    fn tags_come_in_any_order_and_agree_with_the_derived_reading() {
        let body = r#"{"duty": {"mean_sq_velocity": [3.1], "kind": "mean_squares",
            "mean_sq_torque": [420.0]}, "cycle_time_s": 3.1, "cycle": 2.0,
            "status": "completed"}"#;
        let read = read(body).unwrap();
        let derived: Measurement = serde_json::from_str(&body.replace("2.0", "2")).unwrap();
        assert_eq!(read, derived);
        assert_eq!(fingerprint(&read), fingerprint(&derived));
    }

    #[test]
    fn errors_name_their_path() {
        let cases = [
            (r#"{"cycle": 1}"#, "status"),
            (r#"{"status": "done", "cycle": 1}"#, "status"),
            (r#"{"status": "completed", "cycle": 1.5}"#, "cycle"),
            (r#"{"status": "completed", "cycle": -1}"#, "cycle"),
            (
                r#"{"status": "completed", "cycle": 1, "cycle_time_s": 1e999}"#,
                "cycle_time_s",
            ),
            (
                r#"{"status": "completed", "cycle": 1, "cycle": 2}"#,
                "cycle",
            ),
            (
                r#"{"status": "aborted", "cycle": 1, "reason": "x", "duty": {}}"#,
                "duty",
            ),
            (
                r#"{"status": "completed", "cycle": 1, "cycle_time_s": 1,
                "duty": {"kind": "traces", "timestamps": [0, "x"]}}"#,
                "duty.timestamps[1]",
            ),
            (
                r#"{"status": "completed", "cycle": 1, "cycle_time_s": 1,
                "duty": {"kind": "mean_squares", "mean_sq_torque": [1]}}"#,
                "duty.mean_sq_velocity",
            ),
            (r#"{"status": "completed", "operator": "x"}"#, "operator"),
        ];
        for (body, field) in cases {
            let err = read(body).unwrap_err();
            assert_eq!(
                (err.field.as_str(), err.malformed),
                (field, false),
                "{body}"
            );
        }
        for body in [r#"{"cycle": 1,"#, r#"{"cycle": 1}}"#, "[1", "nope"] {
            assert!(read(body).unwrap_err().malformed, "{body}");
        }
        assert!(!read("[1]").unwrap_err().malformed);
    }

    #[test]
    fn the_fingerprint_follows_every_value() {
        let base = Measurement::Aborted {
            cycle: 3,
            reason: "safety stop".to_owned(),
            motor_temperature_c: None,
        };
        let other_reason = Measurement::Aborted {
            cycle: 3,
            reason: "safety stop!".to_owned(),
            motor_temperature_c: None,
        };
        let with_readings = Measurement::Aborted {
            cycle: 3,
            reason: "safety stop".to_owned(),
            motor_temperature_c: Some(vec![40.0]),
        };
        assert_ne!(fingerprint(&base), fingerprint(&other_reason));
        assert_ne!(fingerprint(&base), fingerprint(&with_readings));
        assert_eq!(fingerprint(&base), fingerprint(&base.clone()));
    }
}
