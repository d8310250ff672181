//! `/v1/cells` and `/v1/cells/{cell_id}`: create, list, read, replace and delete robot cells.
//!
//! A cell is replaced as a whole (PUT); the replacement must still fit every task of the cell
//! (same axis count, positions inside the new ranges), else 409 naming the task. A cell that
//! still has tasks cannot be deleted (409): delete its tasks first.
//!
//! The task handlers share two pieces from here: the look-up of a cell that answers 404 when
//! there is none ([`existing`]), and the 201 Created answer with its Location ([`created`]).

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::IntoResponse;
use serde::de::IgnoredAny;
use serde::{Deserialize, Deserializer, Serialize};

use super::{ApiError, AppState, Json, Page, parse_id};
use crate::cell::{CellSpec, RobotSpec, ThermalSpec};
use crate::store::cells::{self, CellRecord};
use crate::store::tasks;

/// A cell as the API returns it: its key, what the user sent, and timestamps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellBody {
    /// Key of the cell.
    pub cell_id: i64,
    /// Name, robot and thermal model.
    #[serde(flatten)]
    pub spec: CellSpec,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last replacement, UTC, RFC 3339.
    pub updated_at: String,
}

impl From<CellRecord> for CellBody {
    fn from(record: CellRecord) -> Self {
        Self {
            cell_id: record.cell_id,
            spec: record.spec,
            created_at: record.created_at,
            updated_at: record.updated_at,
        }
    }
}

/// A cell in a request body: [`CellSpec`], also accepting (and ignoring) the read-only members
/// of a [`CellBody`], so that a cell read with GET can be edited and sent back with PUT.
#[derive(Debug)]
pub(super) struct CellInput(CellSpec);

impl<'de> Deserialize<'de> for CellInput {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Members {
            name: String,
            robot: RobotSpec,
            thermal: ThermalSpec,
            #[serde(default, rename = "cell_id")]
            _cell_id: Option<IgnoredAny>,
            #[serde(default, rename = "created_at")]
            _created_at: Option<IgnoredAny>,
            #[serde(default, rename = "updated_at")]
            _updated_at: Option<IgnoredAny>,
        }
        let Members {
            name,
            robot,
            thermal,
            ..
        } = Members::deserialize(deserializer)?;
        Ok(Self(CellSpec {
            name,
            robot,
            thermal,
        }))
    }
}

/// Every cell, oldest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CellList {
    /// The cells.
    pub cells: Vec<CellBody>,
}

/// The page asked for by a list's query: only `after` and `limit` are known.
pub(super) fn page_of(query: &HashMap<String, String>) -> Result<Page, ApiError> {
    let mut page = Page::default();
    for (name, value) in query {
        if !page.take(name, value)? {
            return Err(super::sessions::unknown_parameter(name, "after, limit"));
        }
    }
    Ok(page)
}

/// The cell `cell_id`, or 404 if there is none.
pub(super) async fn existing(
    conn: &mut impl crate::store::Conn,
    cell_id: i64,
) -> Result<CellRecord, ApiError> {
    cells::get(conn, cell_id)
        .await?
        .ok_or_else(|| ApiError::not_found("cell", cell_id))
}

/// 201 Created with `location` and `body`: the answer to a POST that stored a resource.
pub(super) fn created(location: String, body: impl Serialize) -> impl IntoResponse {
    (
        StatusCode::CREATED,
        [(header::LOCATION, location)],
        Json(body),
    )
}

pub(super) async fn list(
    State(state): State<AppState>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Json<CellList>, ApiError> {
    let page = page_of(&query)?;
    let mut conn = state.store.read().await?;
    let cells = cells::page(&mut conn, page.after, page.limit).await?;
    Ok(Json(CellList {
        cells: cells.into_iter().map(CellBody::from).collect(),
    }))
}

pub(super) async fn create(
    State(state): State<AppState>,
    Json(CellInput(spec)): Json<CellInput>,
) -> Result<impl IntoResponse, ApiError> {
    spec.validate()?;
    let mut tx = state.store.write().await?;
    let record = cells::insert(&mut tx, &spec).await?;
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    let location = format!("/v1/cells/{}", record.cell_id);
    Ok(created(location, CellBody::from(record)))
}

pub(super) async fn get(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
) -> Result<Json<CellBody>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let mut conn = state.store.read().await?;
    Ok(Json(existing(&mut conn, cell_id).await?.into()))
}

pub(super) async fn replace(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    Json(CellInput(spec)): Json<CellInput>,
) -> Result<Json<CellBody>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let mut tx = state.store.write().await?;
    existing(&mut tx, cell_id).await?;
    spec.validate()?;
    for task in tasks::list(&mut tx, cell_id).await? {
        let axes = task
            .spec
            .motions
            .first()
            .map_or(0, |motion| motion.start.len());
        if axes != spec.axis_count() {
            return Err(ApiError::Conflict {
                detail: format!(
                    "cell {cell_id} has tasks written for {axes} axes (task {} {:?} among them); \
                     the new robot has {} axes: delete or replace those tasks first",
                    task.task_id,
                    task.spec.name,
                    spec.axis_count()
                ),
                field: Some("robot.axes".to_owned()),
            });
        }
        if let Err(err) = task.spec.validate(&spec) {
            return Err(ApiError::Conflict {
                detail: format!(
                    "task {} {:?} of cell {cell_id} would no longer fit the cell: {err}; \
                     replace the task first",
                    task.task_id, task.spec.name
                ),
                field: None,
            });
        }
    }
    let record = cells::replace(&mut tx, cell_id, &spec)
        .await?
        .ok_or_else(|| ApiError::not_found("cell", cell_id))?;
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    Ok(Json(record.into()))
}

pub(super) async fn delete(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
) -> Result<StatusCode, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let mut tx = state.store.write().await?;
    existing(&mut tx, cell_id).await?;
    let remaining = tasks::list(&mut tx, cell_id).await?;
    if !remaining.is_empty() {
        let ids: Vec<String> = remaining.iter().map(|t| t.task_id.to_string()).collect();
        return Err(ApiError::Conflict {
            detail: format!(
                "cell {cell_id} still has {} task(s) ({}); delete them first",
                remaining.len(),
                ids.join(", ")
            ),
            field: None,
        });
    }
    cells::delete(&mut tx, cell_id).await?;
    tx.commit().await.map_err(crate::store::StoreError::from)?;
    Ok(StatusCode::NO_CONTENT)
}
