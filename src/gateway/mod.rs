//! The PLC gateway loop: ask a session which cycle to run, run it on a cell, post what was
//! measured, until the session ends (§3.3, Table 1: one function value = one real cycle).
//!
//! A [`SessionLink`] is the session side (`next` and `cycles` of the HTTP contract); a
//! [`LocalSession`] drives the deterministic engine in process. The cell side is the
//! simulated cell of [`crate::sim`]. [`run_gateway`] connects the two and reports progress
//! after every cycle as the dashboard shows it: cycles used, the last and the best feasible cycle
//! time t_c [s], the gain, and the share of each thermal point's headroom left.

mod http;

use std::io::{IsTerminal, Write};

use thiserror::Error;

use crate::session::{CycleRequest, Engine, Measurement, SessionError, SessionStatus};
use crate::sim::{SimError, SimulatedCell};

pub use http::{
    FIRST_BACKOFF_S, HttpSession, LONG_POLL_WAIT_S, MAX_ATTEMPTS, MAX_BACKOFF_S, Server,
};

/// Why the gateway loop stopped before its session ended.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum GatewayError {
    /// The session refused a measurement or its request.
    #[error("session: {0}")]
    Session(#[from] SessionError),
    /// The simulated cell could not run the requested cycle.
    #[error("simulated cell: {0}")]
    Sim(#[from] SimError),
    /// The server refused a request (4xx).
    #[error("{request} refused with status {status}: {detail}")]
    Refused {
        /// Method and path.
        request: String,
        /// HTTP status code.
        status: u16,
        /// The problem's detail.
        detail: String,
    },
    /// The server could not be reached after every retry.
    #[error("{request}: server unreachable after retries ({reason})")]
    Unreachable {
        /// Method and URL.
        request: String,
        /// Last error.
        reason: String,
    },
    /// The server answered something the gateway cannot read.
    #[error("unexpected answer: {0}")]
    Protocol(String),
}

/// The session side of a gateway: which cycle to run next, and where to post it.
pub trait SessionLink {
    /// The cycle to run next; `None` once the session has ended.
    fn next_cycle(&mut self) -> Result<Option<CycleRequest>, GatewayError>;
    /// Posts the measurement of the pending cycle.
    fn post_cycle(&mut self, measurement: &Measurement) -> Result<(), GatewayError>;
    /// The session's status, for the progress line.
    fn status(&mut self) -> Result<SessionStatus, GatewayError>;
}

/// A session driven in process through the deterministic engine.
pub struct LocalSession {
    /// The session's engine; read its history and result once the loop ends.
    pub engine: Engine,
}

impl SessionLink for LocalSession {
    fn next_cycle(&mut self) -> Result<Option<CycleRequest>, GatewayError> {
        Ok(self.engine.pending().cloned())
    }

    fn post_cycle(&mut self, measurement: &Measurement) -> Result<(), GatewayError> {
        self.engine.record(measurement)?;
        Ok(())
    }

    fn status(&mut self) -> Result<SessionStatus, GatewayError> {
        Ok(self.engine.status())
    }
}

/// How the gateway reports progress.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Nothing.
    Silent,
    /// One line redrawn in place with `\r` (stdout is a terminal).
    Redraw,
    /// One log line every `every` cycles.
    Lines {
        /// Cycles between two lines.
        every: u64,
    },
}

impl Progress {
    /// `Redraw` on a terminal, otherwise a line every `every` cycles.
    pub fn for_stdout(every: u64) -> Self {
        if std::io::stdout().is_terminal() {
            Self::Redraw
        } else {
            Self::Lines {
                every: every.max(1),
            }
        }
    }
}

/// What the gateway loop did.
#[derive(Debug, Clone, PartialEq)]
pub struct GatewayRun {
    /// Cycles the gateway ran and posted.
    pub cycles: u64,
    /// Whether the session ended (rather than the gateway's own cycle limit).
    pub session_ended: bool,
}

/// Share of a thermal point's headroom under which the progress line says it is near its
/// limit, as the dashboard marks it.
pub const NEAR_LIMIT: f64 = 0.05;

/// One progress line, with the dashboard's measures: cycles used, the last and the best
/// (confirmed) cycle time, a faster candidate still to confirm, the gain over nominal, and per thermal point (P1, P2, … counted from 1 as people
/// count) the share of its temperature headroom the last evaluation left unused.
pub fn progress_line(status: &SessionStatus) -> String {
    let seconds = |t: Option<f64>| t.map_or("-".to_string(), |t| format!("{t:.4} s"));
    let gain = status
        .gain
        .map_or("-".to_string(), |g| format!("{:.1} %", 100.0 * g));
    let headroom: Vec<String> = status
        .constraints
        .iter()
        .enumerate()
        .map(|(point, scaled)| {
            // The scaled constraint is (T_pred − T_max)/headroom: its opposite is what is left.
            let left = -scaled;
            let state = if left < 0.0 {
                " over the limit"
            } else if left < NEAR_LIMIT {
                " near the limit"
            } else {
                ""
            };
            format!("P{} {:.1} %{state}", point + 1, 100.0 * left)
        })
        .collect();
    let headroom = if headroom.is_empty() {
        "-".to_string()
    } else {
        headroom.join(", ")
    };
    // The best is the confirmed one; a faster cycle screened within the limits waits for its
    // confirmations, and without it the line would read as if the search had found nothing.
    let candidate = match status.candidate_cycle_time_s {
        Some(t) if status.best_cycle_time_s != Some(t) => format!(" (candidate {t:.4} s)"),
        _ => String::new(),
    };
    format!(
        "cycle {:>4}  last {}  best {}{candidate}  gain {gain}  headroom left {headroom}",
        status.cycles_used,
        seconds(status.current_cycle_time_s),
        seconds(status.best_cycle_time_s),
    )
}

/// Runs cycles of `link` on `cell` until the session ends or `max_cycles` cycles ran.
pub fn run_gateway(
    link: &mut dyn SessionLink,
    cell: &mut SimulatedCell,
    max_cycles: Option<u64>,
    progress: Progress,
) -> Result<GatewayRun, GatewayError> {
    let mut cycles = 0;
    let mut session_ended = false;
    loop {
        if max_cycles.is_some_and(|max| cycles >= max) {
            break;
        }
        let Some(request) = link.next_cycle()? else {
            session_ended = true;
            break;
        };
        let measurement = cell.run(&request)?;
        link.post_cycle(&measurement)?;
        cycles += 1;
        match progress {
            Progress::Silent => {}
            Progress::Redraw => {
                let line = progress_line(&link.status()?);
                let mut out = std::io::stdout().lock();
                // A failed write to the terminal must not stop the cell.
                let _ = write!(out, "\r{line}  ");
                let _ = out.flush();
            }
            Progress::Lines { every } => {
                if cycles % every == 0 {
                    println!("{}", progress_line(&link.status()?));
                }
            }
        }
    }
    if progress == Progress::Redraw {
        println!();
    }
    Ok(GatewayRun {
        cycles,
        session_ended,
    })
}

/// Runs a simulated cell as the PLC gateway of session `session_id` on `server`:
/// reads the session's cell, then runs cycles until the session ends or `max_cycles` ran.
/// Call from a blocking thread of the tokio runtime `runtime`.
pub fn run_simulated_gateway(
    server: &Server,
    session_id: i64,
    perturbation: crate::sim::Perturbation,
    seed: u64,
    max_cycles: Option<u64>,
    progress: Progress,
    runtime: tokio::runtime::Handle,
) -> Result<GatewayRun, GatewayError> {
    let mut link = HttpSession::new(server, session_id, runtime);
    let cell = link.cell()?;
    let sample_period_s = link.sample_period_s()?;
    let mut simulated = SimulatedCell::new(
        &cell,
        perturbation,
        crate::sim::SimOutput::MeanSquares { sample_period_s },
        seed,
    )?;
    run_gateway(&mut link, &mut simulated, max_cycles, progress)
}
