//! The thermal model of §2.1, eq. (1): for each representative point j,
//! ΔT_j = Σ_k A_jk·I_k + B_jk·V_k + γ_j, with I_k the mean over the cycle of Γ_k² [N²·m²] and V_k
//! the mean of q̇_k² [rad²/s²]. The stabilized temperature is T_amb + ΔT_j and must stay under
//! T_max,j (constraint 3). Multiplied by the cycle time this is the constraint of eq. (7):
//! ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_c ≤ 0.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::error::{ModelError, finite, shape};

/// Thermal model of a robot: which representative points heat up, and how fast.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThermalModel {
    /// Thermal resistances to Joule losses A, points × axes [K/(N·m)²].
    torque_resistance: DMatrix<f64>,
    /// Thermal resistances to friction losses B, points × axes [K/(rad/s)²].
    velocity_resistance: DMatrix<f64>,
    /// Constant rise γ per point from the brake coils [K].
    constant_rise: DVector<f64>,
    /// Ambient temperature T_amb [°C].
    ambient_c: f64,
    /// Maximum authorized temperature T_max per point [°C].
    max_c: DVector<f64>,
}

impl ThermalModel {
    /// Builds a model for `axes` axes; rejects inconsistent shapes, non-finite values and an empty
    /// thermal budget (T_max ≤ T_amb + γ at some point).
    pub fn new(
        torque_resistance: DMatrix<f64>,
        velocity_resistance: DMatrix<f64>,
        constant_rise: DVector<f64>,
        ambient_c: f64,
        max_c: DVector<f64>,
        axes: usize,
    ) -> Result<Self, ModelError> {
        let points = constant_rise.len();
        if points == 0 {
            return Err(ModelError::Invalid {
                field: "gamma".into(),
                reason: "at least one representative point is needed".into(),
            });
        }
        shape("a", points, torque_resistance.nrows())?;
        shape("a[0]", axes, torque_resistance.ncols())?;
        shape("b", points, velocity_resistance.nrows())?;
        shape("b[0]", axes, velocity_resistance.ncols())?;
        shape("max_temperature_c", points, max_c.len())?;
        for ((j, k), v) in indexed(&torque_resistance) {
            finite(format!("a[{j}][{k}]"), v)?;
        }
        for ((j, k), v) in indexed(&velocity_resistance) {
            finite(format!("b[{j}][{k}]"), v)?;
        }
        finite("ambient_temperature_c", ambient_c)?;
        for j in 0..points {
            finite(format!("gamma[{j}]"), constant_rise[j])?;
            finite(format!("max_temperature_c[{j}]"), max_c[j])?;
            if max_c[j] <= ambient_c + constant_rise[j] {
                return Err(ModelError::Invalid {
                    field: format!("max_temperature_c[{j}]"),
                    reason: format!(
                        "empty thermal budget: T_max {} <= T_amb {} + gamma {}, the robot cannot move at all",
                        max_c[j], ambient_c, constant_rise[j]
                    ),
                });
            }
        }
        Ok(Self {
            torque_resistance,
            velocity_resistance,
            constant_rise,
            ambient_c,
            max_c,
        })
    }

    /// Number of representative points.
    pub fn points(&self) -> usize {
        self.constant_rise.len()
    }

    /// Number of axes the model is written for.
    pub fn axes(&self) -> usize {
        self.torque_resistance.ncols()
    }

    /// Matrix A of eq. (1), points × axes [K/(N·m)²].
    pub fn torque_resistance(&self) -> &DMatrix<f64> {
        &self.torque_resistance
    }

    /// Matrix B of eq. (1), points × axes [K/(rad/s)²].
    pub fn velocity_resistance(&self) -> &DMatrix<f64> {
        &self.velocity_resistance
    }

    /// Constant rise γ per point [K].
    pub fn constant_rise(&self) -> &DVector<f64> {
        &self.constant_rise
    }

    /// Ambient temperature [°C].
    pub fn ambient_c(&self) -> f64 {
        self.ambient_c
    }

    /// Maximum authorized temperature per point [°C].
    pub fn max_c(&self) -> &DVector<f64> {
        &self.max_c
    }

    /// Heating the cycle may add on average, T_max − γ − T_amb per point [K]; always > 0.
    pub fn headroom(&self) -> DVector<f64> {
        self.max_c.map(|t| t - self.ambient_c) - &self.constant_rise
    }

    /// Stabilized temperature per point [°C] from the mean squares I (torque) and V (velocity), eq. (1).
    pub fn stabilized_temperature(
        &self,
        mean_sq_torque: &DVector<f64>,
        mean_sq_velocity: &DVector<f64>,
    ) -> DVector<f64> {
        (&self.torque_resistance * mean_sq_torque
            + &self.velocity_resistance * mean_sq_velocity
            + &self.constant_rise)
            .add_scalar(self.ambient_c)
    }

    /// Constraint of eq. (7) per point [K·s] from the integrals ∫Γ² and ∫q̇² over a duration;
    /// ≤ 0 when the cycle, repeated, stays under T_max.
    pub fn constraint(
        &self,
        int_sq_torque: &DVector<f64>,
        int_sq_velocity: &DVector<f64>,
        duration: f64,
    ) -> DVector<f64> {
        &self.torque_resistance * int_sq_torque + &self.velocity_resistance * int_sq_velocity
            - self.headroom() * duration
    }
}

/// Serde-friendly form of a [`ThermalModel`], with plain nested arrays (rows are points);
/// unknown members are rejected. Cells carry it as [`crate::cell::ThermalSpec`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ThermalModelSpec {
    /// Thermal resistances to Joule losses A, one row per point, one column per axis [K/(N·m)²];
    /// a flat list is the per-axis shorthand: point j heated by axis j alone.
    #[serde(deserialize_with = "matrix_or_diagonal")]
    pub a: Vec<Vec<f64>>,
    /// Thermal resistances to friction losses B, one row per point, one column per axis
    /// [K/(rad/s)²]; a flat list is the per-axis shorthand, as for `a`.
    #[serde(deserialize_with = "matrix_or_diagonal")]
    pub b: Vec<Vec<f64>>,
    /// Constant rise γ per point [K].
    pub gamma: Vec<f64>,
    /// Ambient temperature T_amb [°C].
    pub ambient_temperature_c: f64,
    /// Maximum authorized temperature T_max per point [°C].
    pub max_temperature_c: Vec<f64>,
}

/// Reads a matrix given as rows, or as the flat list of its diagonal: a model with one point
/// per axis, each heated by its own axis only, is then written without its zeros.
fn matrix_or_diagonal<'de, D: serde::Deserializer<'de>>(
    deserializer: D,
) -> Result<Vec<Vec<f64>>, D::Error> {
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Form {
        Rows(Vec<Vec<f64>>),
        Diagonal(Vec<f64>),
    }
    let form = Form::deserialize(deserializer).map_err(|_| {
        serde::de::Error::custom(
            "expected rows of numbers, one row per point and one column per axis, or a flat \
             list of numbers, one point per axis heated by that axis alone",
        )
    })?;
    Ok(match form {
        Form::Rows(rows) => rows,
        Form::Diagonal(diagonal) => {
            let n = diagonal.len();
            diagonal
                .iter()
                .enumerate()
                .map(|(j, &d)| (0..n).map(|k| if k == j { d } else { 0.0 }).collect())
                .collect()
        }
    })
}

impl ThermalModelSpec {
    /// Builds the model for a robot of `axes` axes, naming the offending field (`a[1]`, `b[0][2]`).
    pub fn build(&self, axes: usize) -> Result<ThermalModel, ModelError> {
        let points = self.gamma.len();
        let matrix = |name: &str, rows: &Vec<Vec<f64>>| -> Result<DMatrix<f64>, ModelError> {
            shape(name, points, rows.len())?;
            for (j, row) in rows.iter().enumerate() {
                shape(format!("{name}[{j}]"), axes, row.len())?;
            }
            Ok(DMatrix::from_fn(points, axes, |j, k| rows[j][k]))
        };
        ThermalModel::new(
            matrix("a", &self.a)?,
            matrix("b", &self.b)?,
            DVector::from_column_slice(&self.gamma),
            self.ambient_temperature_c,
            DVector::from_column_slice(&self.max_temperature_c),
            axes,
        )
    }
}

impl From<&ThermalModel> for ThermalModelSpec {
    fn from(model: &ThermalModel) -> Self {
        let rows = |m: &DMatrix<f64>| {
            (0..m.nrows())
                .map(|j| m.row(j).iter().copied().collect())
                .collect()
        };
        Self {
            a: rows(model.torque_resistance()),
            b: rows(model.velocity_resistance()),
            gamma: model.constant_rise().iter().copied().collect(),
            ambient_temperature_c: model.ambient_c(),
            max_temperature_c: model.max_c().iter().copied().collect(),
        }
    }
}

fn indexed(m: &DMatrix<f64>) -> impl Iterator<Item = ((usize, usize), f64)> + '_ {
    (0..m.nrows()).flat_map(move |j| (0..m.ncols()).map(move |k| ((j, k), m[(j, k)])))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two_point_model() -> ThermalModel {
        ThermalModel::new(
            DMatrix::from_row_slice(2, 2, &[0.01, 0.002, 0.001, 0.02]),
            DMatrix::from_row_slice(2, 2, &[0.5, 0.1, 0.05, 0.4]),
            DVector::from_vec(vec![3.0, 2.0]),
            25.0,
            DVector::from_vec(vec![80.0, 90.0]),
            2,
        )
        .unwrap()
    }

    #[test]
    fn constraint_is_zero_exactly_at_the_temperature_limit() {
        let model = two_point_model();
        // One axis held at torque Γ for t seconds: ∫Γ² = Γ² t, and point 0 reaches T_max when
        // 25 + 0.01 Γ² + 3 = 80, i.e. Γ² = 5200.
        let torque_sq = DVector::from_vec(vec![5200.0, 0.0]);
        let zero = DVector::zeros(2);
        let temp = model.stabilized_temperature(&torque_sq, &zero);
        assert!((temp[0] - 80.0).abs() < 1e-9);
        let c = model.constraint(&(torque_sq * 4.0), &zero, 4.0);
        assert!(c[0].abs() < 1e-9, "{c}");
        assert!(c[1] < 0.0);
    }

    #[test]
    fn empty_budget_is_rejected_naming_the_point() {
        let err = ThermalModel::new(
            DMatrix::zeros(1, 1),
            DMatrix::zeros(1, 1),
            DVector::from_vec(vec![60.0]),
            25.0,
            DVector::from_vec(vec![80.0]),
            1,
        )
        .unwrap_err();
        assert_eq!(err.field(), "max_temperature_c[0]");
    }

    #[test]
    fn spec_round_trips_and_names_ragged_rows() {
        let model = two_point_model();
        let spec = ThermalModelSpec::from(&model);
        assert_eq!(spec.a, vec![vec![0.01, 0.002], vec![0.001, 0.02]]);
        assert_eq!(spec.build(2).unwrap(), model);
        let mut ragged = spec.clone();
        ragged.b[1].pop();
        assert_eq!(ragged.build(2).unwrap_err().field(), "b[1]");
        let mut nan = spec;
        nan.a[1][0] = f64::NAN;
        assert_eq!(nan.build(2).unwrap_err().field(), "a[1][0]");
    }

    #[test]
    fn per_axis_shorthand_is_the_diagonal_matrix() {
        let short: ThermalModelSpec = serde_json::from_str(
            r#"{"a": [0.01, 0.02, 0.03], "b": [[0.1, 0, 0], [0, 0.2, 0], [0, 0, 0.3]],
                "gamma": [1, 2, 3], "ambient_temperature_c": 25,
                "max_temperature_c": [80, 80, 80]}"#,
        )
        .unwrap();
        let full: ThermalModelSpec = serde_json::from_str(
            r#"{"a": [[0.01, 0, 0], [0, 0.02, 0], [0, 0, 0.03]], "b": [0.1, 0.2, 0.3],
                "gamma": [1, 2, 3], "ambient_temperature_c": 25,
                "max_temperature_c": [80, 80, 80]}"#,
        )
        .unwrap();
        assert_eq!(short, full);
        let model = short.build(3).unwrap();
        // Only axis 1's losses heat point 1: I = (1, 4, 9) → A·I = (0.01, 0.08, 0.27).
        let t = model
            .stabilized_temperature(&DVector::from_vec(vec![1.0, 4.0, 9.0]), &DVector::zeros(3));
        for (j, rise) in [0.01, 0.08, 0.27].iter().enumerate() {
            assert!((t[j] - (25.0 + rise + (j + 1) as f64)).abs() < 1e-12);
        }
        // Three points on a six-axis arm is a shape error naming the row.
        assert_eq!(short.build(6).unwrap_err().field(), "a[0]");
        let err = serde_json::from_str::<ThermalModelSpec>(
            r#"{"a": [1, [2]], "b": [1], "gamma": [1], "ambient_temperature_c": 25,
                "max_temperature_c": [80]}"#,
        )
        .unwrap_err();
        assert!(err.to_string().contains("flat list"), "{err}");
    }

    #[test]
    fn wrong_shapes_are_rejected() {
        let err = ThermalModel::new(
            DMatrix::zeros(2, 3),
            DMatrix::zeros(2, 2),
            DVector::zeros(2),
            25.0,
            DVector::from_element(2, 80.0),
            2,
        )
        .unwrap_err();
        assert_eq!(err.field(), "a[0]");
    }
}
