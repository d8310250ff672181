use thiserror::Error;

use crate::session::SessionError;
use crate::store::StoreError;

/// Why a session job could not do what was asked; nothing is stored when one is returned.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum JobError {
    /// No session has this key.
    #[error("no session {0}")]
    SessionNotFound(i64),
    /// No cell has this key.
    #[error("no cell {0}")]
    CellNotFound(i64),
    /// A value of the request is invalid; `field` is its path in the request.
    #[error("{detail}")]
    Invalid {
        /// Path of the offending value (`stop.max_cycles`, `duty.torque[1]`).
        field: String,
        /// What is wrong, naming the value.
        detail: String,
    },
    /// The request contradicts the session's state (another cycle is pending, it has ended...).
    #[error("{detail}")]
    Conflict {
        /// What conflicts and how to resolve it.
        detail: String,
        /// The request field at the root of the conflict, if one is.
        field: Option<String>,
        /// The cycle the session waits for, when the conflict is about a cycle number.
        pending_cycle: Option<u64>,
    },
    /// The session has no result yet: no cycle was measured within the temperature limits.
    #[error(
        "session {0} has no result: no cycle has been measured within the temperature limits yet"
    )]
    NoResult(i64),
    /// The database failed.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// Something failed inside cycletune (a replay that disagrees with its log, a panic in the
    /// engine); the message is for the log only.
    #[error("{0}")]
    Internal(String),
}

impl JobError {
    /// The error of a measurement the engine refused.
    pub(crate) fn from_measurement(err: SessionError) -> Self {
        let pending_cycle = match &err {
            SessionError::WrongCycle { pending, .. } => Some(*pending),
            // 0 once the session has ended: no cycle is pending.
            SessionError::ConflictingRepost { pending, .. } => Some(*pending).filter(|p| *p > 0),
            _ => None,
        };
        match err {
            SessionError::WrongCycle { .. }
            | SessionError::ConflictingRepost { .. }
            | SessionError::Ended { .. } => Self::Conflict {
                detail: err.to_string(),
                field: Some("cycle".to_owned()),
                pending_cycle,
            },
            other => Self::Invalid {
                field: other.field().to_owned(),
                detail: other.to_string(),
            },
        }
    }

    /// The error of a session the engine refused to start for task `task_id`.
    pub(crate) fn from_start(err: SessionError, task_id: i64) -> Self {
        match err {
            SessionError::InvalidTask { field, reason } => Self::Invalid {
                field: "task_id".to_owned(),
                detail: format!("task {task_id} cannot be optimized: {field}: {reason}"),
            },
            other => Self::Invalid {
                field: other.field().to_owned(),
                detail: other.to_string(),
            },
        }
    }
}
