//! Robot cells and their cyclic tasks as users describe them, and the checks that make them
//! usable by the rest of cycletune.
//!
//! A cell is a robot with n axes and a thermal model with m representative points:
//! the robot is one of the kinds of [`crate::model::RobotSpec`], tagged by `kind`
//! (`independent_axes` with the dynamics of eq. 8 per axis, `serial_arm` from DH parameters,
//! `urdf`, `builtin` with an optional payload; see [`RobotSpec`]); the thermal model is
//! eq. (1) of §2.1, ΔT_j = Σ_k A_jk·I_k + B_jk·V_k + γ_j, with A and B of shape m × n,
//! γ of length m [K], the ambient temperature [°C] and the maximum temperature per point [°C].
//!
//! A task (see [`task`]) is a closed chain of point-to-point motions of that cell.
//!
//! Validation reuses the physical checks of [`crate::model`] and re-roots their field paths at
//! the cell (`robot.axes[1].inertia`, `thermal.max_temperature_c[0]`), so that an HTTP client is
//! told exactly which value to fix. On top of those checks every number must stay within
//! [`MAX_MAGNITUDE`], so that squares and products of the thermal model stay finite.
//!
//! The robot kinds are those of [`crate::model::RobotSpec`], the one source of truth; this module
//! reads them strictly (unknown members rejected at any depth, see [`Strict`]) and roots their
//! errors at the cell.

mod robot;
mod strict;
pub mod task;

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::{ModelError, ThermalModel};

pub use robot::RobotSpec;
pub use strict::Strict;
pub(crate) use strict::strict;
pub use task::{CONTINUITY_TOLERANCE_RAD, MAX_TASK_MOTIONS, Motion, NominalSettings, TaskSpec};

/// Largest magnitude accepted for any number of a cell or a task [SI units]. No robot cell has
/// an inertia, a limit or a thermal coefficient beyond 1e9 in SI units, and below it squares
/// (1e18) and the sums of eq. (1) stay far from overflow.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Longest accepted name of a cell or a task [characters].
pub const MAX_NAME_CHARS: usize = 200;

/// Why a cell or a task was rejected; the field path is relative to the cell or task object.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SpecError {
    /// A physical model rejected by [`crate::model`], with its field path re-rooted.
    #[error("{}", rooted_message(.field, .source))]
    Model {
        /// Full path of the offending field (`robot.axes[1].inertia`).
        field: String,
        /// The error of the model, with its path relative to the model.
        source: ModelError,
    },
    /// A value that does not fit the cell or the task.
    #[error("{field}: {reason}")]
    Invalid {
        /// Full path of the offending field (`motions[2].start[1]`).
        field: String,
        /// What is wrong, with the value.
        reason: String,
    },
}

impl SpecError {
    /// Path of the offending field, relative to the cell or task object.
    pub fn field(&self) -> &str {
        match self {
            Self::Model { field, .. } | Self::Invalid { field, .. } => field,
        }
    }

    /// Re-roots the error under `prefix` (`robot`), keeping the message coherent.
    pub(crate) fn model(prefix: &str, source: ModelError) -> Self {
        Self::Model {
            field: join(prefix, source.field()),
            source,
        }
    }

    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid {
            field: field.into(),
            reason: reason.into(),
        }
    }
}

fn join(prefix: &str, field: &str) -> String {
    if field.is_empty() {
        prefix.to_owned()
    } else if prefix.is_empty() {
        field.to_owned()
    } else {
        format!("{prefix}.{field}")
    }
}

/// The message of a model error with the full field path in place of the relative one.
fn rooted_message(field: &str, source: &ModelError) -> String {
    match source {
        ModelError::OutOfRange {
            value, requirement, ..
        } => format!("{field} {value} {requirement}"),
        ModelError::Shape {
            expected, actual, ..
        } => format!("{field} has {actual} entries, expected {expected}"),
        ModelError::Invalid { reason, .. } => format!("{field}: {reason}"),
        // Kinds of model errors added later read well enough with their own message.
        #[allow(unreachable_patterns)]
        other => format!("{field}: {other}"),
    }
}

/// A robot cell: its robot and its thermal model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CellSpec {
    /// Name of the cell as the plant knows it (`rx90-cell-3`).
    pub name: String,
    /// The robot's dynamics and joint limits.
    pub robot: RobotSpec,
    /// The thermal model of the robot's motors.
    pub thermal: ThermalSpec,
}

impl CellSpec {
    /// Checks every field; on success the robot and the thermal model can be built.
    pub fn validate(&self) -> Result<(), SpecError> {
        validate_name("name", &self.name)?;
        let robot = self.robot.build()?;
        self.thermal
            .model(crate::model::RobotDynamics::axes(&robot))?;
        check_magnitudes(self)
    }

    /// Number of axes of the robot.
    pub fn axis_count(&self) -> usize {
        self.robot.axis_count()
    }
}

/// Thermal model of eq. (1) as users write it: matrices are lists of rows, one row per
/// representative point and one column per axis. It is the model's own serde form, so that a
/// cell's thermal member and the model's JSON are one format.
pub use crate::model::ThermalModelSpec as ThermalSpec;

impl ThermalSpec {
    /// The validated thermal model for a robot of `axes` axes; errors name fields under
    /// `thermal`, as a cell's validation reports them (where [`ThermalSpec::build`] names them
    /// from the spec's root).
    pub fn model(&self, axes: usize) -> Result<ThermalModel, SpecError> {
        let a = matrix("a", &self.a, axes)?;
        let b = matrix("b", &self.b, axes)?;
        ThermalModel::new(
            a,
            b,
            DVector::from_vec(self.gamma.clone()),
            self.ambient_temperature_c,
            DVector::from_vec(self.max_temperature_c.clone()),
            axes,
        )
        .map_err(|err| SpecError::model("thermal", err))
    }
}

/// Rows → matrix, rejecting ragged rows before nalgebra sees them.
fn matrix(name: &str, rows: &[Vec<f64>], axes: usize) -> Result<DMatrix<f64>, SpecError> {
    for (j, row) in rows.iter().enumerate() {
        if row.len() != axes {
            return Err(SpecError::invalid(
                format!("thermal.{name}[{j}]"),
                format!(
                    "has {} entries, expected one per axis ({axes}): the matrix is points × axes",
                    row.len()
                ),
            ));
        }
    }
    Ok(DMatrix::from_fn(rows.len(), axes, |j, k| rows[j][k]))
}

/// Checks a user-given name: not blank, not too long, no control characters.
pub(crate) fn validate_name(field: &str, name: &str) -> Result<(), SpecError> {
    if name.trim().is_empty() {
        return Err(SpecError::invalid(field, "must not be empty"));
    }
    let chars = name.chars().count();
    if chars > MAX_NAME_CHARS {
        return Err(SpecError::invalid(
            field,
            format!("has {chars} characters, at most {MAX_NAME_CHARS} are allowed"),
        ));
    }
    if name.chars().any(char::is_control) {
        return Err(SpecError::invalid(
            field,
            "must not contain control characters",
        ));
    }
    Ok(())
}

/// Walks every number of `value` and rejects the first one beyond [`MAX_MAGNITUDE`].
pub(crate) fn check_magnitudes(value: &impl Serialize) -> Result<(), SpecError> {
    // Serializing the validated spec back to JSON gives every number with its path, for this
    // kind and for any kind added later, without a hand-written walk per type.
    let json = serde_json::to_value(value)
        .map_err(|err| SpecError::invalid("", format!("cannot be represented as JSON: {err}")))?;
    walk(&json, &mut String::new())
}

fn walk(value: &serde_json::Value, path: &mut String) -> Result<(), SpecError> {
    match value {
        serde_json::Value::Number(number) => match number.as_f64() {
            Some(x) if x.abs() <= MAX_MAGNITUDE => Ok(()),
            other => Err(SpecError::invalid(
                path.clone(),
                format!(
                    "{} is beyond the largest accepted magnitude {MAX_MAGNITUDE:e}",
                    other.map_or_else(|| number.to_string(), |x| x.to_string())
                ),
            )),
        },
        serde_json::Value::Array(items) => {
            for (index, item) in items.iter().enumerate() {
                let len = path.len();
                path.push_str(&format!("[{index}]"));
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        serde_json::Value::Object(fields) => {
            for (key, item) in fields {
                let len = path.len();
                if !path.is_empty() {
                    path.push('.');
                }
                path.push_str(key);
                walk(item, path)?;
                path.truncate(len);
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::model::{AxisModel, JointLimits};

    /// A horizontal Rx90-like axis 1 and a lighter second axis; plausible values.
    pub(crate) fn two_axis_cell() -> CellSpec {
        let axis = |inertia: f64, viscous: f64, coulomb: f64, torque: f64| AxisModel {
            inertia,
            viscous,
            coulomb,
            limits: JointLimits {
                position_min: -2.8,
                position_max: 2.8,
                velocity: 4.0,
                acceleration: 20.0,
                deceleration: None,
                torque,
            },
        };
        CellSpec {
            name: "rx90-cell-3".into(),
            robot: RobotSpec(crate::model::RobotSpec::IndependentAxes {
                axes: vec![axis(6.0, 2.5, 8.0, 250.0), axis(3.5, 1.5, 5.0, 160.0)],
            }),
            thermal: ThermalSpec {
                a: vec![vec![1.2e-3, 1.0e-4]],
                b: vec![vec![0.4, 0.05]],
                gamma: vec![4.0],
                ambient_temperature_c: 25.0,
                max_temperature_c: vec![90.0],
            },
        }
    }

    #[allow(irrefutable_let_patterns)]
    fn axes_mut(cell: &mut CellSpec) -> &mut Vec<AxisModel> {
        let RobotSpec(crate::model::RobotSpec::IndependentAxes { axes }) = &mut cell.robot else {
            panic!("the test cell has independent axes");
        };
        axes
    }

    #[test]
    fn plausible_cell_is_accepted() {
        two_axis_cell().validate().unwrap();
    }

    #[test]
    fn model_errors_are_rooted_at_the_cell() {
        let mut cell = two_axis_cell();
        axes_mut(&mut cell)[1].inertia = -1.0;
        let err = cell.validate().unwrap_err();
        assert_eq!(err.field(), "robot.axes[1].inertia");
        assert!(
            err.to_string().starts_with("robot.axes[1].inertia -1 "),
            "{err}"
        );
    }

    #[test]
    fn ragged_thermal_row_names_the_row() {
        let mut cell = two_axis_cell();
        cell.thermal.b = vec![vec![0.4]];
        assert_eq!(cell.validate().unwrap_err().field(), "thermal.b[0]");
    }

    #[test]
    fn empty_thermal_budget_names_the_point() {
        let mut cell = two_axis_cell();
        cell.thermal.max_temperature_c = vec![29.0];
        let err = cell.validate().unwrap_err();
        assert_eq!(err.field(), "thermal.max_temperature_c[0]");
        assert!(err.to_string().contains("empty thermal budget"), "{err}");
    }

    #[test]
    fn thermal_member_keeps_its_wire_format() {
        // The members and their order in a cell's JSON (openapi.yaml); unknown members refused.
        let json = serde_json::to_string(&two_axis_cell().thermal).unwrap();
        assert_eq!(
            json,
            r#"{"a":[[0.0012,0.0001]],"b":[[0.4,0.05]],"gamma":[4.0],"ambient_temperature_c":25.0,"max_temperature_c":[90.0]}"#
        );
        let back: ThermalSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(back, two_axis_cell().thermal);
        let extra = json.replacen('{', r#"{"c":[[1.0]],"#, 1);
        let err = serde_json::from_str::<ThermalSpec>(&extra).unwrap_err();
        assert!(err.to_string().contains("unknown field `c`"), "{err}");
    }

    #[test]
    fn huge_values_name_their_path() {
        let mut cell = two_axis_cell();
        cell.thermal.a[0][1] = 1e300;
        assert_eq!(cell.validate().unwrap_err().field(), "thermal.a[0][1]");
        let mut cell = two_axis_cell();
        axes_mut(&mut cell)[0].limits.torque = 5e12;
        assert_eq!(
            cell.validate().unwrap_err().field(),
            "robot.axes[0].limits.torque"
        );
    }

    #[test]
    fn robots_read_the_same_whatever_the_order_of_members() {
        let axis = r#"{"inertia": 6.2, "viscous": 2.4, "coulomb": 8.5, "limits": {
            "position_min": -2.79, "position_max": 2.79, "velocity": 4.1,
            "acceleration": 18.0, "torque": 260.0}}"#;
        let kind_first: RobotSpec = serde_json::from_str(&format!(
            r#"{{"kind": "independent_axes", "axes": [{axis}]}}"#
        ))
        .unwrap();
        let kind_last: RobotSpec = serde_json::from_str(&format!(
            r#"{{"axes": [{axis}], "kind": "independent_axes"}}"#
        ))
        .unwrap();
        assert_eq!(kind_first, kind_last);
        assert_eq!(kind_first.axis_count(), 1);
        let back: RobotSpec =
            serde_json::from_value(serde_json::to_value(&kind_first).unwrap()).unwrap();
        assert_eq!(back, kind_first);
        for bad in [
            r#"{"axes": []}"#,
            r#"{"kind": "delta", "axes": []}"#,
            r#"{"kind": "independent_axes", "axes": [], "links": []}"#,
            r#"{"links": [], "kind": "independent_axes", "axes": []}"#,
            r#"{"kind": "independent_axes"}"#,
        ] {
            assert!(serde_json::from_str::<RobotSpec>(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn blank_names_are_rejected() {
        let mut cell = two_axis_cell();
        cell.name = "  ".into();
        assert_eq!(cell.validate().unwrap_err().field(), "name");
    }
}
