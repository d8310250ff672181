use std::sync::Arc;

use serde::{Deserialize, Serialize};

use crate::session::{
    CycleRequest, CycleTrace, Engine, HistoryRow, SessionResult, SessionState, SessionStatus,
};
use crate::store::sessions::{SessionLifecycle, SessionProgress, SessionRecord};

/// What the engine says of a session: status, history and result. Stored as JSON when the
/// session ends, so that an ended session is read without replaying it.
///
/// The view of an active session is published on every measurement; it holds no history:
/// copying a growing history into each new view would cost a session time and memory quadratic
/// in its cycles. Its engine keeps only the numbers it decides on, and builds the history rows
/// from them when a client reads them ([`super::Sessions::history`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Progress {
    /// Status for dashboards.
    pub status: SessionStatus,
    /// One row per evaluation once the session has ended; empty while it is active.
    pub history: Vec<HistoryRow>,
    /// The best feasible cycle so far, `None` before any.
    pub result: Option<SessionResult>,
}

impl Progress {
    /// The engine's view of its session in the state `state`, with its history once it has
    /// ended. A cancelled session has no pending cycle, and its best cycle so far is final.
    pub(crate) fn of(engine: &Engine, state: SessionLifecycle) -> Self {
        let mut status = engine.status();
        let mut result = engine.result();
        if state == SessionLifecycle::Cancelled {
            status.pending_cycle = None;
            if let Some(result) = &mut result {
                result.is_final = true;
            }
        }
        Self {
            status,
            history: if state.is_active() {
                Vec::new()
            } else {
                engine.history()
            },
            result,
        }
    }

    /// The row values that follow from this progress, for a session in `state`.
    pub(crate) fn row(&self, state: SessionLifecycle) -> Result<SessionProgress, String> {
        let final_view = if state.is_active() {
            None
        } else {
            Some(serde_json::to_string(self).map_err(|err| err.to_string())?)
        };
        Ok(SessionProgress {
            state,
            stop_reason: self.status.stop_reason,
            cycles_used: self.status.cycles_used,
            nominal_cycle_time_s: self.status.nominal_cycle_time_s,
            best_cycle_time_s: self.status.best_cycle_time_s,
            final_view,
        })
    }
}

/// Everything known of a session at one moment: its row, the engine's progress and the cycle
/// the cell must run next.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionView {
    /// The stored session.
    pub record: SessionRecord,
    /// Status, history and result.
    pub progress: Arc<Progress>,
    /// The cycle to run next; `None` once the session has ended.
    pub pending: Option<Arc<CycleRequest>>,
}

/// The state of a session whose engine is in `engine_state`, `operator` being the state the
/// operator left it in (running or paused) while the engine runs.
pub(crate) fn lifecycle(
    engine_state: SessionState,
    operator: SessionLifecycle,
) -> SessionLifecycle {
    match engine_state {
        SessionState::Running => operator,
        SessionState::Converged => SessionLifecycle::Converged,
        SessionState::Stopped => SessionLifecycle::Stopped,
        SessionState::Failed => SessionLifecycle::Failed,
    }
}

/// Joint velocity and torque profiles of a session's pending cycle and of its best cycle, for
/// plots, with the joint limits to draw beside them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionProfiles {
    /// Key of the session.
    pub session_id: i64,
    /// Uniform samples per motion (breakpoints of the laws come on top).
    pub samples: usize,
    /// Joint speed limit per axis [rad/s].
    pub velocity_limit: Vec<f64>,
    /// Joint torque limit per axis [N·m].
    pub torque_limit: Vec<f64>,
    /// The cycle the cell runs now; `None` once the session has ended.
    pub current: Option<CycleTrace>,
    /// The best cycle measured within the temperature limits; `None` before any.
    pub best: Option<CycleTrace>,
}
