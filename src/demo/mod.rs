//! The applications of §6.1 (Tables 6–8) on simulated cells, driven by the gateway loop.
//!
//! Each scenario is a cyclic task, a cell model the service knows, and a "true" simulated cell
//! with what the model does not know (pauses, payload, sensor noise, cycle-time jitter). Per
//! scenario the demo runs, like Table 8:
//! - *nominal*: the constructor's BANG-zero-BANG settings (the first cycle of every session);
//! - *optimized BANG-zero-BANG*: a `bang_zero_bang` session on the true cell (3 parameters per
//!   motion, §6.3);
//! - *optimal spline*: the model-based optimum — a `spline` session on a noise-free cell that
//!   is exactly the model, with the pause told to the model as a dwell;
//! - *complete algorithm*: a `spline` session on the true cell (Fig. 3), pause unknown;
//! - with a payload the service is not told about: the BANG-zero-BANG session again.
//!
//! Every session runs through the real HTTP API: an in-process server (`api::serve` on
//! 127.0.0.1:0, temporary SQLite file), the cell (the Rx90 axis, or the built-in Puma 560 with
//! the demo's thermal model), task and session registered with POST, the gateway long-polling
//! `next` and posting `cycles`. [`LocalSession`] (the engine in process) remains for callers
//! without a server.
//!
//! The minimized quantity is the measured cycle time t_c [s] under the thermal constraint of
//! eq. (7); the report gives, per session, t_c, the cycles used and the predicted stabilized
//! temperature of the hottest point against its limit [°C]. Convergence histories are written
//! as CSV (one row per evaluation) and one SVG plot per scenario.

mod plot;
mod scenarios;
mod server;

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use thiserror::Error;

use crate::cell::TaskSpec;
use crate::gateway::{GatewayError, LocalSession, Progress, run_gateway};
use crate::session::{
    Binding, CellModel, Engine, HistoryRow, JointQuantity, MotionBinding, ScaleBound, SessionError,
    SessionSpec, StopReason,
};
use crate::sim::{Perturbation, SimError, SimOutput, SimulatedCell};

pub use plot::write_svg;
pub use scenarios::{
    PAYLOAD_KG, PUMA_DEMO_MAX_TEMPERATURE_C, SIMPLE_TASK_PAUSE_S, load_unload, pick_and_place,
    puma560_cell, puma560_cell_spec, puma560_cell_with_payload, puma560_demo_thermal, rx90_cell,
    rx90_cell_spec, simple_task,
};

/// Standard deviation of the simulated cycle-time jitter [s], also the sessions' noise level.
pub const CYCLE_TIME_JITTER_S: f64 = 2e-3;
/// Standard deviation of the simulated torque sensor noise [N·m].
pub const TORQUE_NOISE_STD: f64 = 0.3;
/// Standard deviation of the simulated velocity sensor noise [rad/s].
pub const VELOCITY_NOISE_STD: f64 = 3e-3;
/// Sample period of the simulated gateway [s].
pub const SAMPLE_PERIOD_S: f64 = 0.004;

/// Why the demo could not run.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum DemoError {
    /// A session could not be built.
    #[error("session: {0}")]
    Session(#[from] SessionError),
    /// The simulated cell could not be built.
    #[error("simulated cell: {0}")]
    Sim(#[from] SimError),
    /// The gateway loop stopped.
    #[error("gateway: {0}")]
    Gateway(#[from] GatewayError),
    /// A session ended without a feasible result.
    #[error("{scenario} / {role}: the session ended without a result within the limits ({status})")]
    NoResult {
        /// The session's last status message and stop reason.
        status: String,
        /// Scenario name.
        scenario: String,
        /// Session role.
        role: String,
    },
    /// The in-process server failed or answered unexpectedly.
    #[error("demo server: {0}")]
    Server(String),
    /// An output file could not be written.
    #[error("cannot write {path}: {source}")]
    Io {
        /// File path.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
}

/// Options of one demo run.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Shortened run: the simple task and the pick-and-place only, fewer cycles.
    pub quick: bool,
    /// Directory for the CSV and SVG files.
    pub out_dir: PathBuf,
    /// Progress reporting of the gateway loops.
    pub progress: Progress,
}

/// What a session stands for in the report (a column of Table 8).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// BANG-zero-BANG session on the true cell.
    OptimizedBangZeroBang,
    /// Spline session on a cell that is exactly the model, pauses told (model-based optimum).
    OptimalSpline,
    /// Spline session on the true cell (the complete algorithm of Fig. 3).
    CompleteAlgorithm,
    /// The complete algorithm on the true cell with each motion from the convex generator
    /// instead of the §4.2 spline.
    ConvexAlgorithm,
    /// BANG-zero-BANG session on the true cell carrying the undeclared payload.
    PayloadBangZeroBang,
}

impl Role {
    /// Short name used in file names and the report.
    pub fn name(self) -> &'static str {
        match self {
            Self::OptimizedBangZeroBang => "optimized-bang-zero-bang",
            Self::OptimalSpline => "optimal-spline",
            Self::CompleteAlgorithm => "complete-algorithm",
            Self::ConvexAlgorithm => "complete-algorithm-convex",
            Self::PayloadBangZeroBang => "payload-bang-zero-bang",
        }
    }
}

/// The outcome of one session.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionOutcome {
    /// What the session stands for.
    pub role: Role,
    /// Measured nominal cycle time (first cycle) [s].
    pub nominal_cycle_time_s: f64,
    /// Best measured cycle time within the limits [s].
    pub cycle_time_s: f64,
    /// Measured cycles used.
    pub cycles: u64,
    /// Why the session stopped.
    pub stop_reason: Option<StopReason>,
    /// Predicted stabilized temperature of each point at the result [°C].
    pub predicted_temperature_c: Vec<f64>,
    /// Limit of each point [°C].
    pub max_temperature_c: Vec<f64>,
    /// One row per evaluation.
    pub history: Vec<HistoryRow>,
    /// Per motion, the constraint that binds at the result.
    pub limited_by: Vec<MotionBinding>,
    /// CSV file of the history.
    pub csv: PathBuf,
}

impl SessionOutcome {
    /// Hottest predicted temperature minus its limit, over the points [K]; ≤ 0 within limits.
    pub fn temperature_excess_k(&self) -> f64 {
        self.predicted_temperature_c
            .iter()
            .zip(&self.max_temperature_c)
            .map(|(t, max)| t - max)
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The sessions of one application.
#[derive(Debug, Clone, PartialEq)]
pub struct ScenarioReport {
    /// Name of the application (`simple-task`).
    pub name: String,
    /// Motions of the task.
    pub motions: usize,
    /// Its sessions, in the order of Table 8.
    pub sessions: Vec<SessionOutcome>,
    /// SVG plot of the convergence histories.
    pub svg: PathBuf,
}

impl ScenarioReport {
    /// The session of `role`, if it ran.
    pub fn session(&self, role: Role) -> Option<&SessionOutcome> {
        self.sessions.iter().find(|s| s.role == role)
    }
}

/// Everything the demo found.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoReport {
    /// One report per application.
    pub scenarios: Vec<ScenarioReport>,
}

struct SessionPlan {
    role: Role,
    /// Task as the service knows it.
    task: TaskSpec,
    /// Cell as the service knows it.
    model: CellModel,
    /// The true cell the simulator runs.
    truth: CellModel,
    perturbation: Perturbation,
    spec: SessionSpec,
}

fn noisy(plc_wait_s: f64) -> Perturbation {
    Perturbation {
        plc_wait_s,
        cycle_time_jitter_s: CYCLE_TIME_JITTER_S,
        torque_noise_std: TORQUE_NOISE_STD,
        velocity_noise_std: VELOCITY_NOISE_STD,
        ..Perturbation::default()
    }
}

/// How a demo session generates its motions.
#[derive(Clone, Copy)]
enum Motions {
    BangZeroBang,
    Spline,
    Convex,
}

fn session_spec(motions: Motions, max_cycles: u64, noise: bool) -> SessionSpec {
    let mut spec = match motions {
        Motions::BangZeroBang => SessionSpec::bang_zero_bang(),
        Motions::Spline => SessionSpec::spline(),
        Motions::Convex => SessionSpec::convex(),
    };
    spec.stop.max_cycles = max_cycles;
    spec.stop.cycle_time_noise_s = if noise { CYCLE_TIME_JITTER_S } else { 0.0 };
    spec.sample_period_s = SAMPLE_PERIOD_S;
    spec
}

/// Runs the demo: every scenario, its sessions, the CSV and SVG files.
pub fn run_demo(options: &DemoOptions) -> Result<DemoReport, DemoError> {
    std::fs::create_dir_all(&options.out_dir).map_err(|source| DemoError::Io {
        path: options.out_dir.clone(),
        source,
    })?;
    let bzb_cycles = if options.quick { 150 } else { 400 };
    let spline_cycles = if options.quick { 60 } else { 150 };
    let mut scenarios = Vec::new();

    // (1) The simple task; the 0.5 s pause is a PLC wait of the true cell, a dwell for the model.
    let rx90 = rx90_cell();
    let simple_plans = vec![
        SessionPlan {
            role: Role::OptimizedBangZeroBang,
            task: simple_task(0.0),
            model: rx90.clone(),
            truth: rx90.clone(),
            perturbation: noisy(SIMPLE_TASK_PAUSE_S),
            spec: session_spec(Motions::BangZeroBang, bzb_cycles, true),
        },
        SessionPlan {
            role: Role::OptimalSpline,
            task: simple_task(SIMPLE_TASK_PAUSE_S),
            model: rx90.clone(),
            truth: rx90.clone(),
            perturbation: Perturbation::default(),
            spec: session_spec(Motions::Spline, spline_cycles, false),
        },
        SessionPlan {
            role: Role::CompleteAlgorithm,
            task: simple_task(0.0),
            model: rx90.clone(),
            truth: rx90.clone(),
            perturbation: noisy(SIMPLE_TASK_PAUSE_S),
            spec: session_spec(Motions::Spline, spline_cycles, true),
        },
        SessionPlan {
            role: Role::ConvexAlgorithm,
            task: simple_task(0.0),
            model: rx90.clone(),
            truth: rx90,
            perturbation: noisy(SIMPLE_TASK_PAUSE_S),
            spec: session_spec(Motions::Convex, spline_cycles, true),
        },
    ];
    // Through the real HTTP API: an in-process server and the HTTP gateway link.
    let server = server::DemoServer::start()?;
    scenarios.push(run_scenario(
        "simple-task",
        simple_plans,
        options,
        Some((&server, &rx90_cell_spec())),
    )?);

    // (2) The pick-and-place on the Puma 560, then with the undeclared payload.
    let puma = puma560_cell();
    let loaded = puma560_cell_with_payload(PAYLOAD_KG);
    let mut pick_plans = vec![SessionPlan {
        role: Role::OptimizedBangZeroBang,
        task: pick_and_place(),
        model: puma.clone(),
        truth: puma.clone(),
        perturbation: noisy(0.0),
        spec: session_spec(Motions::BangZeroBang, bzb_cycles, true),
    }];
    if !options.quick {
        pick_plans.push(SessionPlan {
            role: Role::OptimalSpline,
            task: pick_and_place(),
            model: puma.clone(),
            truth: puma.clone(),
            perturbation: Perturbation::default(),
            spec: session_spec(Motions::Spline, spline_cycles, false),
        });
        pick_plans.push(SessionPlan {
            role: Role::CompleteAlgorithm,
            task: pick_and_place(),
            model: puma.clone(),
            truth: puma.clone(),
            perturbation: noisy(0.0),
            spec: session_spec(Motions::Spline, spline_cycles, true),
        });
        pick_plans.push(SessionPlan {
            role: Role::ConvexAlgorithm,
            task: pick_and_place(),
            model: puma.clone(),
            truth: puma.clone(),
            perturbation: noisy(0.0),
            spec: session_spec(Motions::Convex, spline_cycles, true),
        });
    }
    pick_plans.push(SessionPlan {
        role: Role::PayloadBangZeroBang,
        task: pick_and_place(),
        model: puma.clone(),
        truth: loaded,
        perturbation: noisy(0.0),
        spec: session_spec(Motions::BangZeroBang, bzb_cycles, true),
    });
    scenarios.push(run_scenario(
        "pick-and-place",
        pick_plans,
        options,
        Some((&server, &puma560_cell_spec())),
    )?);

    // (3) The load/unload: 18 motions, 54 parameters.
    if !options.quick {
        let plans = vec![
            SessionPlan {
                role: Role::OptimizedBangZeroBang,
                task: load_unload(),
                model: puma.clone(),
                truth: puma.clone(),
                perturbation: noisy(0.0),
                spec: session_spec(Motions::BangZeroBang, 2 * bzb_cycles, true),
            },
            SessionPlan {
                role: Role::CompleteAlgorithm,
                task: load_unload(),
                model: puma.clone(),
                truth: puma,
                perturbation: noisy(0.0),
                spec: session_spec(Motions::Spline, spline_cycles, true),
            },
        ];
        scenarios.push(run_scenario(
            "load-unload",
            plans,
            options,
            Some((&server, &puma560_cell_spec())),
        )?);
    }
    Ok(DemoReport { scenarios })
}

fn run_scenario(
    name: &str,
    plans: Vec<SessionPlan>,
    options: &DemoOptions,
    http: Option<(&server::DemoServer, &crate::cell::CellSpec)>,
) -> Result<ScenarioReport, DemoError> {
    let motions = plans.first().map_or(0, |p| p.task.motions.len());
    let mut sessions = Vec::new();
    for (index, plan) in plans.into_iter().enumerate() {
        if options.progress != Progress::Silent {
            println!("{name} / {}:", plan.role.name());
        }
        let mut cell = SimulatedCell::new(
            &plan.truth,
            plan.perturbation,
            SimOutput::MeanSquares {
                sample_period_s: SAMPLE_PERIOD_S,
            },
            1000 + index as u64,
        )?;
        let (history, result, status) = match http {
            Some((server, cell_spec)) => {
                let session_id = server.start_session(cell_spec, &plan.task, &plan.spec)?;
                let mut link = server.link(session_id);
                run_gateway(&mut link, &mut cell, None, options.progress)?;
                server.outcome(session_id)?
            }
            None => {
                let engine = Engine::new(plan.model, &plan.task, plan.spec)?;
                let mut link = LocalSession { engine };
                run_gateway(&mut link, &mut cell, None, options.progress)?;
                let engine = link.engine;
                (engine.history(), engine.result(), engine.status())
            }
        };
        if options.progress != Progress::Silent {
            let message = status
                .message
                .as_deref()
                .map(|message| format!(": {message}"))
                .unwrap_or_default();
            println!(
                "  stopped ({}) after {} cycles{message}",
                stop_words(status.stop_reason),
                status.cycles_used,
            );
        }
        let result = result.ok_or_else(|| DemoError::NoResult {
            status: format!(
                "{}: {}",
                stop_words(status.stop_reason),
                status.message.clone().unwrap_or_default()
            ),
            scenario: name.into(),
            role: plan.role.name().into(),
        })?;
        let csv = options
            .out_dir
            .join(format!("{name}-{}.csv", plan.role.name()));
        write_file(&csv, &history_csv(&history, &result.max_temperature_c))?;
        sessions.push(SessionOutcome {
            role: plan.role,
            nominal_cycle_time_s: result.nominal_cycle_time_s,
            cycle_time_s: result.cycle_time_s,
            cycles: status.cycles_used,
            stop_reason: status.stop_reason,
            predicted_temperature_c: result.predicted_temperature_c.clone(),
            max_temperature_c: result.max_temperature_c.clone(),
            history,
            limited_by: result.limited_by.clone(),
            csv,
        });
    }
    let svg = options.out_dir.join(format!("{name}.svg"));
    write_file(&svg, &write_svg(name, &sessions))?;
    Ok(ScenarioReport {
        name: name.into(),
        motions,
        sessions,
        svg,
    })
}

/// Why a session stopped, in the API's words with spaces: `no improvement`, not Rust's debug
/// text.
pub fn stop_words(reason: Option<StopReason>) -> String {
    reason
        .and_then(|reason| serde_json::to_value(reason).ok())
        .and_then(|name| name.as_str().map(|name| name.replace('_', " ")))
        .unwrap_or_else(|| "still running".to_owned())
}

/// What keeps a motion from running faster, for people: joints, thermal points and motions
/// counted from 1 (J1, P1), as the dashboard shows them; the API's members count from 0.
pub fn binding_words(binding: &Binding) -> String {
    match binding {
        Binding::ThermalLimit { point } => format!("thermal limit P{}", point + 1),
        Binding::JointLimit { quantity, joint } => {
            let name = match quantity {
                JointQuantity::Velocity => "velocity",
                JointQuantity::Acceleration => "acceleration",
                JointQuantity::Deceleration => "deceleration",
                JointQuantity::Torque => "torque",
            };
            format!("J{} {name} limit", joint + 1)
        }
        Binding::UserBound { bound, scale } => {
            let name = match bound {
                ScaleBound::MinScale => "min_scale",
                ScaleBound::MaxScale => "max_scale",
            };
            format!("{name} {scale}")
        }
        Binding::None => "nothing (could go faster)".into(),
    }
}

fn write_file(path: &Path, text: &str) -> Result<(), DemoError> {
    std::fs::write(path, text).map_err(|source| DemoError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// Hottest predicted temperature of a row [°C], `None` when the evaluation failed.
pub(crate) fn hottest(row: &HistoryRow) -> Option<f64> {
    row.predicted_temperature_c
        .iter()
        .copied()
        .fold(None, |acc: Option<f64>, t| {
            Some(acc.map_or(t, |a| a.max(t)))
        })
}

/// The CSV of a history: one row per evaluation.
pub fn history_csv(history: &[HistoryRow], max_temperature_c: &[f64]) -> String {
    let limit = max_temperature_c
        .iter()
        .copied()
        .fold(f64::INFINITY, f64::min);
    let mut csv = String::from(
        "evaluation,last_cycle,purpose,cycle_time_s,max_predicted_temperature_c,limit_c,feasible\n",
    );
    for row in history {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{}",
            row.evaluation,
            row.cycles.last().map_or(String::new(), u64::to_string),
            // The purpose as the API's history names it (`nominal`, `confirm`).
            serde_json::to_value(row.purpose)
                .ok()
                .and_then(|name| name.as_str().map(str::to_owned))
                .unwrap_or_default(),
            row.cycle_time_s.map_or(String::new(), |t| t.to_string()),
            hottest(row).map_or(String::new(), |t| t.to_string()),
            limit,
            row.feasible
        );
    }
    csv
}

/// The report in the spirit of Tables 6–8.
pub fn format_report(report: &DemoReport) -> String {
    let mut text = String::new();
    for scenario in &report.scenarios {
        let _ = writeln!(
            text,
            "\n{} ({} motions, {} BANG-zero-BANG parameters)",
            scenario.name,
            scenario.motions,
            3 * scenario.motions
        );
        let nominal = scenario
            .sessions
            .first()
            .map_or(f64::NAN, |s| s.nominal_cycle_time_s);
        let _ = writeln!(
            text,
            "  {:<26} {:>10} {:>8} {:>7} {:>22}",
            "", "cycle [s]", "gain", "cycles", "hottest / limit [°C]"
        );
        let _ = writeln!(text, "  {:<26} {:>10.4}", "nominal", nominal);
        for s in &scenario.sessions {
            let hottest = s
                .predicted_temperature_c
                .iter()
                .zip(&s.max_temperature_c)
                .max_by(|a, b| (a.0 - a.1).total_cmp(&(b.0 - b.1)))
                .map_or("-".into(), |(t, m)| format!("{t:.2} / {m:.2}"));
            let _ = writeln!(
                text,
                "  {:<26} {:>10.4} {:>7.1}% {:>7} {:>22}",
                s.role.name(),
                s.cycle_time_s,
                100.0 * (1.0 - s.cycle_time_s / s.nominal_cycle_time_s),
                s.cycles,
                hottest
            );
            if !s.limited_by.is_empty() {
                let motions: Vec<String> = s
                    .limited_by
                    .iter()
                    .map(|m| format!("M{}: {}", m.motion + 1, binding_words(&m.binding)))
                    .collect();
                let _ = writeln!(text, "    limited by {}", motions.join(", "));
            }
        }
        if let (Some(model), Some(complete)) = (
            scenario.session(Role::OptimalSpline),
            scenario.session(Role::CompleteAlgorithm),
        ) {
            let _ = writeln!(
                text,
                "  complete algorithm vs model-based optimum: {:+.2} %",
                100.0 * (complete.cycle_time_s / model.cycle_time_s - 1.0)
            );
        }
        if let (Some(spline), Some(convex)) = (
            scenario.session(Role::CompleteAlgorithm),
            scenario.session(Role::ConvexAlgorithm),
        ) {
            let _ = writeln!(
                text,
                "  convex vs spline motions: {:+.2} % in {} cycles instead of {}",
                100.0 * (convex.cycle_time_s / spline.cycle_time_s - 1.0),
                convex.cycles,
                spline.cycles
            );
        }
        let _ = writeln!(text, "  plot: {}", scenario.svg.display());
    }
    text
}
