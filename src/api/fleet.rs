//! `GET /v1/fleet`: every cell with its latest session, in one answer, so that a fleet dashboard
//! asks once per refresh instead of twice per cell.

use std::collections::HashMap;

use axum::extract::{Query, State};
use serde::Serialize;

use super::sessions::{SessionBody, unknown_parameter};
use super::{ApiError, AppState, Json};
use crate::jobs::JobError;
use crate::store::{cells, sessions};

/// One cell of the fleet.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetCell {
    /// Key of the cell.
    pub cell_id: i64,
    /// Its name.
    pub name: String,
    /// Its latest session (the active one if it has one), `None` before any.
    pub session: Option<SessionBody>,
}

/// Every cell, in key order.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FleetBody {
    /// The cells.
    pub cells: Vec<FleetCell>,
}

pub(super) async fn fleet(
    State(state): State<AppState>,
    Query(query): Query<HashMap<String, String>>,
) -> Result<Json<FleetBody>, ApiError> {
    if let Some(name) = query.keys().next() {
        return Err(unknown_parameter(name, "no query parameter"));
    }
    let (cells, latest) = {
        let mut conn = state.store.read().await?;
        (
            cells::list(&mut conn).await?,
            sessions::latest_per_cell(&mut conn).await?,
        )
    };
    let latest: HashMap<i64, i64> = latest
        .iter()
        .map(|record| (record.cell_id, record.session_id))
        .collect();
    let mut out = Vec::with_capacity(cells.len());
    for cell in cells {
        let session = match latest.get(&cell.cell_id) {
            Some(&session_id) => match state.sessions.view(session_id).await {
                Ok(view) => Some(SessionBody::from(&*view)),
                // Deleted since the list was read.
                Err(JobError::SessionNotFound(_)) => None,
                Err(err) => return Err(err.into()),
            },
            None => None,
        };
        out.push(FleetCell {
            cell_id: cell.cell_id,
            name: cell.spec.name,
            session,
        });
    }
    Ok(Json(FleetBody { cells: out }))
}
