//! `/v1/cells/{cell_id}/tasks` and `/v1/cells/{cell_id}/tasks/{task_id}`: the cyclic tasks of a
//! cell. A task is validated against its cell (axis count, position ranges) in the same
//! transaction that stores it.

use std::collections::HashMap;

use axum::extract::{Path, Query, State};
use axum::http::StatusCode;
use axum::response::IntoResponse;
use serde::de::IgnoredAny;
use serde::{Deserialize, Deserializer, Serialize};

use super::cells::{created, existing};
use super::{ApiError, AppState, Json, parse_id};
use crate::cell::{Motion, TaskSpec};
use crate::store::StoreError;
use crate::store::tasks::{self, TaskRecord};

/// A task as the API returns it: its keys, what the user sent, and timestamps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskBody {
    /// Key of the task.
    pub task_id: i64,
    /// Key of the cell the task runs on.
    pub cell_id: i64,
    /// Name and motions.
    #[serde(flatten)]
    pub spec: TaskSpec,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Time of the last replacement, UTC, RFC 3339.
    pub updated_at: String,
}

impl From<TaskRecord> for TaskBody {
    fn from(record: TaskRecord) -> Self {
        Self {
            task_id: record.task_id,
            cell_id: record.cell_id,
            spec: record.spec,
            created_at: record.created_at,
            updated_at: record.updated_at,
        }
    }
}

/// A task in a request body: [`TaskSpec`], also accepting (and ignoring) the read-only members
/// of a [`TaskBody`], so that a task read with GET can be edited and sent back with PUT.
#[derive(Debug)]
pub(super) struct TaskInput(TaskSpec);

impl<'de> Deserialize<'de> for TaskInput {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(deny_unknown_fields)]
        struct Members {
            name: String,
            motions: Vec<Motion>,
            #[serde(default, rename = "task_id")]
            _task_id: Option<IgnoredAny>,
            #[serde(default, rename = "cell_id")]
            _cell_id: Option<IgnoredAny>,
            #[serde(default, rename = "created_at")]
            _created_at: Option<IgnoredAny>,
            #[serde(default, rename = "updated_at")]
            _updated_at: Option<IgnoredAny>,
        }
        let Members { name, motions, .. } = Members::deserialize(deserializer)?;
        Ok(Self(TaskSpec { name, motions }))
    }
}

/// The tasks of a cell, oldest first.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TaskList {
    /// The tasks.
    pub tasks: Vec<TaskBody>,
}

pub(super) async fn list(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Json<TaskList>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let page = super::cells::page_of(&query)?;
    let mut conn = state.store.read().await?;
    existing(&mut conn, cell_id).await?;
    let tasks = tasks::page(&mut conn, cell_id, page.after, page.limit).await?;
    Ok(Json(TaskList {
        tasks: tasks.into_iter().map(TaskBody::from).collect(),
    }))
}

pub(super) async fn create(
    State(state): State<AppState>,
    Path(cell_id): Path<String>,
    Json(TaskInput(spec)): Json<TaskInput>,
) -> Result<impl IntoResponse, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let mut tx = state.store.write().await?;
    let cell = existing(&mut tx, cell_id).await?;
    spec.validate(&cell.spec)?;
    let record = tasks::insert(&mut tx, cell_id, &spec).await?;
    tx.commit().await.map_err(StoreError::from)?;
    let location = format!("/v1/cells/{cell_id}/tasks/{}", record.task_id);
    Ok(created(location, TaskBody::from(record)))
}

pub(super) async fn get(
    State(state): State<AppState>,
    Path((cell_id, task_id)): Path<(String, String)>,
) -> Result<Json<TaskBody>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let task_id = parse_id("task", &task_id)?;
    let mut conn = state.store.read().await?;
    existing(&mut conn, cell_id).await?;
    let record = tasks::get(&mut conn, cell_id, task_id)
        .await?
        .ok_or_else(|| not_found(cell_id, task_id))?;
    Ok(Json(record.into()))
}

pub(super) async fn replace(
    State(state): State<AppState>,
    Path((cell_id, task_id)): Path<(String, String)>,
    Json(TaskInput(spec)): Json<TaskInput>,
) -> Result<Json<TaskBody>, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let task_id = parse_id("task", &task_id)?;
    let mut tx = state.store.write().await?;
    let cell = existing(&mut tx, cell_id).await?;
    if tasks::get(&mut tx, cell_id, task_id).await?.is_none() {
        return Err(not_found(cell_id, task_id));
    }
    spec.validate(&cell.spec)?;
    let record = tasks::replace(&mut tx, cell_id, task_id, &spec)
        .await?
        .ok_or_else(|| not_found(cell_id, task_id))?;
    tx.commit().await.map_err(StoreError::from)?;
    Ok(Json(record.into()))
}

pub(super) async fn delete(
    State(state): State<AppState>,
    Path((cell_id, task_id)): Path<(String, String)>,
) -> Result<StatusCode, ApiError> {
    let cell_id = parse_id("cell", &cell_id)?;
    let task_id = parse_id("task", &task_id)?;
    let mut tx = state.store.write().await?;
    existing(&mut tx, cell_id).await?;
    // Sessions keep their task (foreign key, restrict): refuse with the sessions named.
    let sessions = crate::store::sessions::ids_of_task(&mut tx, cell_id, task_id).await?;
    if !sessions.is_empty() {
        let ids: Vec<String> = sessions.iter().map(i64::to_string).collect();
        return Err(ApiError::Conflict {
            detail: format!(
                "task {task_id} has {} optimization session(s) ({}); their measurements refer \
                 to it, so it is kept",
                sessions.len(),
                ids.join(", ")
            ),
            field: None,
        });
    }
    if !tasks::delete(&mut tx, cell_id, task_id).await? {
        return Err(not_found(cell_id, task_id));
    }
    tx.commit().await.map_err(StoreError::from)?;
    Ok(StatusCode::NO_CONTENT)
}

fn not_found(cell_id: i64, task_id: i64) -> ApiError {
    ApiError::NotFound {
        detail: format!("no task {task_id} in cell {cell_id}"),
    }
}
