//! `/v1/cells/{cell_id}/thermal-identification` and `/v1/cells/{cell_id}/thermal-prediction`:
//! the thermal model of eq. (1), ΔT_j = Σ_k A_jk·I_k + B_jk·V_k + γ_j, fitted to calibration
//! runs (§2.2) and used as a duty monitor.
//!
//! Identification: runs r = 1..R, each with I_r and V_r (mean squares of torque [N²·m²] and
//! velocity [rad²/s²] per axis), the ambient temperature and the stabilized temperature of each
//! point [°C], give least-squares A, B, γ with Student-t intervals at the requested confidence,
//! the mean relative prediction error and a warning for every interval containing zero. With
//! `apply=true` the fitted A, B, γ replace the cell's (its ambient and maximum temperatures are
//! kept) in the same transaction that read the cell.
//!
//! Prediction: a cycle's sampled traces (non-uniform timestamps allowed) or its mean squares
//! give the stabilized temperature, the remaining margin T_max,j − T_j of each point and the
//! constraint of eq. (7), −margin·t_c, when the cycle time is known.

use axum::Extension;
use axum::extract::rejection::QueryRejection;
use axum::extract::{Path, Query, State};
use axum::response::{IntoResponse, Response};
use serde::{Deserialize, Serialize};

use super::auth::NothingStored;
use super::cells::existing;
use super::{ApiError, AppState, Json, parse_id};
use crate::cell::{CellSpec, SpecError, Strict, ThermalSpec};
use crate::model::{
    CalibrationRun, CycleDuty, IdentificationOptions, ModelError, Quadrature, SampledTrace,
    ThermalFit, ThermalPrediction, identify_thermal_model,
};
use crate::store::cells;

/// Most calibration runs one identification takes; the fit costs O(runs · (2·axes + 1)²).
pub const MAX_CALIBRATION_RUNS: usize = 10_000;

/// Most samples per axis of a trace sent for prediction.
pub const MAX_TRACE_SAMPLES: usize = 200_000;

/// A request to identify the thermal model of a cell.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentificationRequest {
    /// The calibration runs, each a cycle repeated until its temperatures stabilized.
    pub runs: Vec<CalibrationRun>,
    /// Confidence level of the intervals, in (0, 1); 0.95 by default.
    #[serde(default = "default_confidence")]
    pub confidence: f64,
    /// Fit A ≥ 0 and B ≥ 0 (constrained least squares).
    #[serde(default)]
    pub non_negative_resistances: bool,
}

fn default_confidence() -> f64 {
    IdentificationOptions::default().confidence
}

/// Query of the identification: `apply=true` stores the fitted model on the cell.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IdentificationQuery {
    /// Store the fitted model on the cell.
    #[serde(default)]
    pub apply: bool,
}

/// The fit, and the thermal model it gives the cell.
#[derive(Debug, Clone, Serialize)]
pub struct IdentificationBody {
    /// The cell the runs were measured on.
    pub cell_id: i64,
    /// True when the fitted model was stored on the cell.
    pub applied: bool,
    /// Estimates with intervals, residuals, prediction errors and warnings.
    #[serde(flatten)]
    pub fit: ThermalFit,
    /// The fitted A, B, γ with the cell's ambient and maximum temperatures: what `apply=true`
    /// stores; absent when they leave no thermal budget at some point.
    pub thermal: Option<ThermalSpec>,
    /// Why `thermal` is absent.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub thermal_error: Option<String>,
}

/// A cycle to predict the stabilized temperatures of: its traces or its mean squares.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PredictionRequest {
    /// Sampled traces of one cycle, as a PLC records them.
    #[serde(default)]
    pub trace: Option<SampledTrace>,
    /// Quadrature of the traces; the exact rule of the linear-between-samples model by default.
    #[serde(default)]
    pub quadrature: Option<Quadrature>,
    /// Mean squares of one cycle instead of traces.
    #[serde(default)]
    pub mean_squares: Option<MeanSquares>,
}

/// Mean squares of a cycle per axis, and its cycle time if known.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeanSquares {
    /// I_k per axis [N²·m²].
    pub mean_sq_torque: Vec<f64>,
    /// V_k per axis [rad²/s²].
    pub mean_sq_velocity: Vec<f64>,
    /// Cycle time t_c [s]; needed for the constraint of eq. (7).
    #[serde(default)]
    pub duration: Option<f64>,
}

/// Predicted stabilized temperatures of a cycle repeated forever.
#[derive(Debug, Clone, Serialize)]
pub struct PredictionBody {
    /// The cell.
    pub cell_id: i64,
    /// Mean squares, temperatures, margins, constraint of eq. (7), limiting point.
    #[serde(flatten)]
    pub prediction: ThermalPrediction,
    /// Maximum authorized temperature per point, from the cell [°C].
    pub max_temperature_c: Vec<f64>,
}

fn validation(prefix: &str, err: ModelError) -> ApiError {
    SpecError::model(prefix, err).into()
}

fn invalid(field: impl Into<String>, detail: impl Into<String>) -> ApiError {
    let field = field.into();
    ApiError::Validation {
        detail: format!("{field}: {}", detail.into()),
        field,
    }
}

/// Checks that the runs are written for the cell: one value per axis, one temperature per point.
fn check_runs(runs: &[CalibrationRun], axes: usize, points: usize) -> Result<(), ApiError> {
    if runs.len() > MAX_CALIBRATION_RUNS {
        return Err(invalid(
            "runs",
            format!(
                "{} runs given, at most {MAX_CALIBRATION_RUNS} are accepted",
                runs.len()
            ),
        ));
    }
    for (r, run) in runs.iter().enumerate() {
        for (name, len, expected, what) in [
            ("mean_sq_torque", run.mean_sq_torque.len(), axes, "axes"),
            ("mean_sq_velocity", run.mean_sq_velocity.len(), axes, "axes"),
            (
                "stabilized_temperature_c",
                run.stabilized_temperature_c.len(),
                points,
                "thermal points",
            ),
        ] {
            if len != expected {
                return Err(invalid(
                    format!("runs[{r}].{name}"),
                    format!("has {len} entries, the cell has {expected} {what}"),
                ));
            }
        }
    }
    Ok(())
}

fn apply_query(
    query: Result<Query<IdentificationQuery>, QueryRejection>,
) -> Result<bool, ApiError> {
    match query {
        Ok(Query(query)) => Ok(query.apply),
        Err(rejection) => Err(ApiError::Validation {
            field: "apply".to_owned(),
            detail: format!(
                "query: {}; use ?apply=true or ?apply=false",
                rejection.body_text()
            ),
        }),
    }
}

/// The fit of `request` for `cell`, and the model it gives the cell.
fn fit_for(
    cell: &CellSpec,
    request: &IdentificationRequest,
) -> Result<(ThermalFit, Result<ThermalSpec, String>), ApiError> {
    check_runs(&request.runs, cell.axis_count(), cell.thermal.gamma.len())?;
    // The model refuses a confidence outside CONFIDENCE_RANGE, where the quantile stays finite.
    let options = IdentificationOptions {
        non_negative_resistances: request.non_negative_resistances,
        confidence: request.confidence,
    };
    let fit = identify_thermal_model(&request.runs, &options).map_err(|err| validation("", err))?;
    let model = fit
        .thermal_model(
            cell.thermal.ambient_temperature_c,
            &cell.thermal.max_temperature_c,
        )
        .map(|model| ThermalSpec::from(&model))
        .map_err(|err| format!("the fitted model is not usable on this cell: {err}"));
    Ok((fit, model))
}

pub(super) async fn identify(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    query: Result<Query<IdentificationQuery>, QueryRejection>,
    Json(Strict(request)): Json<Strict<IdentificationRequest>>,
) -> Result<Response, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let apply = apply_query(query)?;
    if !apply {
        let mut conn = state.store.read().await?;
        let cell = existing(&mut conn, cell_id).await?;
        drop(conn);
        let (fit, model) = fit_for(&cell.spec, &request)?;
        let body = Json(IdentificationBody {
            cell_id,
            applied: false,
            fit,
            thermal_error: model.as_ref().err().cloned(),
            thermal: model.ok(),
        });
        // A fit that is not applied changes nothing: no audit event either.
        return Ok((Extension(NothingStored), body).into_response());
    }
    let mut tx = state.store.write().await?;
    let cell = existing(&mut tx, cell_id).await?;
    let (fit, model) = fit_for(&cell.spec, &request)?;
    let thermal = model.map_err(|detail| invalid("runs", format!("{detail}; nothing stored")))?;
    let spec = CellSpec {
        thermal: thermal.clone(),
        ..cell.spec
    };
    spec.validate()
        .map_err(|err| invalid("runs", format!("the fitted model is not usable: {err}")))?;
    cells::replace(&mut tx, cell_id, &spec)
        .await?
        .ok_or_else(|| ApiError::not_found("cell", cell_id))?;
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    Ok(Json(IdentificationBody {
        cell_id,
        applied: true,
        fit,
        thermal: Some(thermal),
        thermal_error: None,
    })
    .into_response())
}

pub(super) async fn predict(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    Json(Strict(request)): Json<Strict<PredictionRequest>>,
) -> Result<Json<PredictionBody>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let mut conn = state.store.read().await?;
    let cell = existing(&mut conn, cell_id).await?;
    drop(conn);
    let axes = cell.spec.axis_count();
    let thermal = cell.spec.thermal.model(axes)?;
    let (duty, prefix) = match (request.trace, request.mean_squares) {
        (Some(trace), None) => {
            for (name, signal) in [("torque", &trace.torque), ("velocity", &trace.velocity)] {
                if signal.len() != axes {
                    return Err(invalid(
                        format!("trace.{name}"),
                        format!("has {} axes, the cell has {axes}", signal.len()),
                    ));
                }
            }
            if trace.timestamps.len() > MAX_TRACE_SAMPLES {
                return Err(invalid(
                    "trace.timestamps",
                    format!(
                        "has {} samples, at most {MAX_TRACE_SAMPLES} are accepted",
                        trace.timestamps.len()
                    ),
                ));
            }
            let duty = CycleDuty::Trace {
                trace,
                quadrature: request.quadrature.unwrap_or_default(),
            };
            (duty, "")
        }
        (None, Some(squares)) => {
            if request.quadrature.is_some() {
                return Err(invalid(
                    "quadrature",
                    "applies to a trace only, not to mean squares",
                ));
            }
            let duty = CycleDuty::MeanSquares {
                mean_sq_torque: squares.mean_sq_torque,
                mean_sq_velocity: squares.mean_sq_velocity,
                duration: squares.duration,
            };
            (duty, "mean_squares")
        }
        (Some(_), Some(_)) => {
            return Err(invalid(
                "mean_squares",
                "give either trace or mean_squares, not both",
            ));
        }
        (None, None) => {
            return Err(invalid(
                "trace",
                "give the cycle's trace or its mean_squares",
            ));
        }
    };
    let prediction = thermal
        .predict(&duty)
        .map_err(|err| validation(prefix, err))?;
    Ok(Json(PredictionBody {
        cell_id,
        prediction,
        max_temperature_c: cell.spec.thermal.max_temperature_c,
    }))
}
