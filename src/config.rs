//! Command line and environment of the `cycletune` binary, and log set-up.
//!
//! Every option has an environment variable (`CYCLETUNE_*`), so that a container is configured
//! without a command line; `RUST_LOG` filters the log (`cycletune=debug,tower_http=debug`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Duration;

use clap::{Args, Parser, Subcommand, ValueEnum};

use crate::api::auth::{DEFAULT_WRITE_BURST, DEFAULT_WRITE_RATE_PER_S};
use crate::api::{
    AuthMode, AuthSettings, ConnectionSettings, DEFAULT_BODY_LIMIT_BYTES, DEFAULT_BODY_TIMEOUT,
    DEFAULT_HEADER_TIMEOUT, DEFAULT_MAX_CONNECTIONS, DEFAULT_REQUEST_TIMEOUT,
    DEFAULT_SHUTDOWN_GRACE, Settings,
};
use crate::sim::Perturbation;
use crate::store::Location;
use crate::store::tokens::Role;

/// Log filter used when `RUST_LOG` is not set.
pub const DEFAULT_LOG_FILTER: &str = "cycletune=info,tower_http=info";

/// cycletune: faster robot cycles that keep the motors under their temperature limit.
#[derive(Debug, Parser)]
#[command(name = "cycletune", version, about)]
pub struct Cli {
    /// Log lines as human-readable text or as one JSON object per line.
    #[arg(
        long,
        env = "CYCLETUNE_LOG_FORMAT",
        value_enum,
        default_value_t = LogFormat::Text,
        global = true
    )]
    pub log_format: LogFormat,
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// Subcommands of `cycletune`.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run the HTTP service.
    Serve(ServeArgs),
    /// Run a simulated cell as the PLC gateway of a session on a cycletune server.
    Sim(SimArgs),
    /// Run the applications of §6.1 on simulated cells and write a report, CSV and SVG.
    Demo(DemoArgs),
    /// Create, list and revoke access tokens in the database (works while the service is
    /// stopped, to create the first admin token).
    Token(TokenArgs),
    /// Drive many sessions of a cycletune server on this machine from simulated gateways and
    /// report posts per second, latency percentiles, memory and database growth.
    Loadtest(LoadtestArgs),
    /// Ask a running server whether it is ready (`/readyz`) or alive (`/healthz`), for container
    /// health checks: prints one line, exits 0 if so and 1 otherwise.
    Healthcheck(HealthcheckArgs),
}

/// Options of `cycletune healthcheck`.
#[derive(Debug, Args)]
pub struct HealthcheckArgs {
    /// Where the server listens (`host:port`, an unspecified address such as `0.0.0.0:8080`
    /// being asked on loopback), or its base URL.
    #[arg(long, env = "CYCLETUNE_LISTEN", default_value = "127.0.0.1:8080")]
    pub address: String,
    /// Ask whether it is alive (`/healthz`) rather than ready (`/readyz`).
    #[arg(long)]
    pub live: bool,
    /// Longest wait for the answer [s].
    #[arg(long, default_value_t = 5)]
    pub timeout: u64,
}

/// Options of `cycletune loadtest`.
#[derive(Debug, Args)]
pub struct LoadtestArgs {
    /// Base URL of the server, on a loopback address; several separated by commas (replicas of
    /// one PostgreSQL database), which the requests take in turn.
    #[arg(long, default_value = "http://127.0.0.1:8080")]
    pub server: String,
    /// Token to send as `Authorization: Bearer` (an engineer token; none needed on loopback).
    #[arg(long, env = "CYCLETUNE_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// Active sessions, one per cell.
    #[arg(long, default_value_t = 100)]
    pub sessions: usize,
    /// Concurrent gateways, each with one request in flight.
    #[arg(long, default_value_t = 4)]
    pub gateways: usize,
    /// How long the gateways post [s].
    #[arg(long, default_value_t = 20.0)]
    pub duration: f64,
    /// What the gateways post: `mean-squares` or `traces`.
    #[arg(long, value_enum, default_value_t = LoadForm::MeanSquares)]
    pub form: LoadForm,
    /// Trace samples per axis (`--form traces`).
    #[arg(long, default_value_t = 4000)]
    pub samples: usize,
    /// Process id of the server, for its resident memory and CPU.
    #[arg(long)]
    pub server_pid: Option<u32>,
    /// The server's database file, opened read-only for its growth per post.
    #[arg(long)]
    pub database: Option<PathBuf>,
    /// `GET /v1/fleet` requests after the run (and as many with `If-None-Match`).
    #[arg(long, default_value_t = 20)]
    pub fleet_requests: usize,
    /// Query string of those requests (`limit=1000`).
    #[arg(long)]
    pub fleet_query: Option<String>,
}

/// What the gateways of a load test post.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LoadForm {
    /// Mean squares per axis.
    MeanSquares,
    /// Raw traces of every axis.
    Traces,
}

impl LoadtestArgs {
    /// The load test these options describe.
    pub fn options(&self) -> Result<crate::loadtest::LoadOptions, String> {
        if !(self.duration.is_finite() && self.duration > 0.0) {
            return Err(format!("--duration {} must be > 0", self.duration));
        }
        Ok(crate::loadtest::LoadOptions {
            server: self.server.clone(),
            token: self.token.clone(),
            sessions: self.sessions,
            gateways: self.gateways,
            duration: Duration::from_secs_f64(self.duration.min(1e6)),
            form: match self.form {
                LoadForm::MeanSquares => crate::loadtest::DutyForm::MeanSquares,
                LoadForm::Traces => crate::loadtest::DutyForm::Traces,
            },
            samples: self.samples,
            server_pid: self.server_pid,
            database: self.database.clone(),
            fleet_requests: self.fleet_requests,
            fleet_query: self.fleet_query.clone(),
        })
    }
}

/// Options of `cycletune token`.
#[derive(Debug, Args)]
pub struct TokenArgs {
    /// The database: a SQLite file (a path or a `sqlite:` URL), created if missing, or a
    /// PostgreSQL database (`postgres://user@host/db`).
    #[arg(
        long,
        env = "CYCLETUNE_DATABASE",
        default_value = "cycletune.db",
        global = true
    )]
    pub database: Location,
    /// What to do with tokens.
    #[command(subcommand)]
    pub command: TokenCommand,
}

/// Subcommands of `cycletune token`.
#[derive(Debug, Subcommand)]
pub enum TokenCommand {
    /// Create a token and print its secret, which is shown this once.
    Create {
        /// Who holds it (`plc-line-2`), as the audit trail names them.
        #[arg(long)]
        name: String,
        /// What it may do.
        #[arg(long, value_parser = parse_role)]
        role: Role,
        /// The cell a gateway token drives.
        #[arg(long)]
        cell: Option<i64>,
        /// Lifetime: seconds, or a number with s, m, h or d (`90d`); never expires if absent.
        #[arg(long, value_parser = parse_lifetime)]
        expires_in: Option<u64>,
    },
    /// List every token (never their secrets).
    List,
    /// Revoke a token, by key or by name; it stops working at the next request.
    Revoke {
        /// Key (`3`) or name (`plc-line-2`) of the token.
        token: String,
    },
}

fn parse_role(text: &str) -> Result<Role, String> {
    Role::parse(text).ok_or_else(|| {
        let names: Vec<&str> = Role::ALL.iter().map(|role| role.as_str()).collect();
        format!("{text:?} is not one of {}", names.join(", "))
    })
}

/// Seconds of a lifetime given as `3600`, `90s`, `30m`, `12h` or `90d`.
pub fn parse_lifetime(text: &str) -> Result<u64, String> {
    let (number, unit) = match text.char_indices().last() {
        Some((at, unit)) if unit.is_ascii_alphabetic() => (&text[..at], unit),
        _ => (text, 's'),
    };
    let factor = match unit {
        's' => 1,
        'm' => 60,
        'h' => 3600,
        'd' => 86_400,
        _ => return Err(format!("{text:?}: the unit must be s, m, h or d")),
    };
    number
        .parse::<u64>()
        .ok()
        .and_then(|count| count.checked_mul(factor))
        .filter(|seconds| *seconds > 0)
        .ok_or_else(|| format!("{text:?} is not a positive lifetime (3600, 90s, 30m, 12h, 90d)"))
}

/// Options of `cycletune sim`.
#[derive(Debug, Args)]
pub struct SimArgs {
    /// Base URL of the cycletune server.
    #[arg(
        long,
        env = "CYCLETUNE_SERVER",
        default_value = "http://127.0.0.1:8080"
    )]
    pub server: String,
    /// Key of the session to run.
    #[arg(long)]
    pub session: i64,
    /// Token to send as `Authorization: Bearer` (a gateway token of the session's cell).
    #[arg(long, env = "CYCLETUNE_TOKEN", hide_env_values = true)]
    pub token: Option<String>,
    /// Seed of the simulated cell's randomness.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Factor on the rigid-body torques, an undeclared payload [-].
    #[arg(long, default_value_t = 1.0)]
    pub load_factor: f64,
    /// Factor on the friction torques [-].
    #[arg(long, default_value_t = 1.0)]
    pub friction_factor: f64,
    /// PLC wait at the end of every cycle, unknown to the service [s].
    #[arg(long, default_value_t = 0.0)]
    pub plc_wait: f64,
    /// Standard deviation of the cycle-time jitter [s].
    #[arg(long, default_value_t = 0.0)]
    pub jitter: f64,
    /// Standard deviation of the torque sensor noise [N·m].
    #[arg(long, default_value_t = 0.0)]
    pub torque_noise: f64,
    /// Torque sensor noise per sample as a fraction of the axis's RMS torque, added to
    /// `--torque-noise` by variances [-].
    #[arg(long, default_value_t = 0.0)]
    pub torque_noise_relative: f64,
    /// Standard deviation of a relative torque gain error drawn once per cycle [-].
    #[arg(long, default_value_t = 0.0)]
    pub torque_gain_error: f64,
    /// Standard deviation of the velocity sensor noise [rad/s].
    #[arg(long, default_value_t = 0.0)]
    pub velocity_noise: f64,
    /// Thermal time constant of the motors [s]: with it, every measurement carries motor
    /// temperature readings (the session's live guard acts on them); 0 for none.
    #[arg(long, default_value_t = 0.0)]
    pub motor_time_constant: f64,
    /// Motor temperatures before the first cycle, one per thermal point, comma-separated
    /// [°C]; absent for ambient.
    #[arg(long, value_delimiter = ',')]
    pub motor_initial: Vec<f64>,
    /// Stop after this many cycles even if the session goes on.
    #[arg(long)]
    pub max_cycles: Option<u64>,
}

impl SimArgs {
    /// The perturbation of the simulated cell these options describe.
    pub fn perturbation(&self) -> Perturbation {
        Perturbation {
            load_factor: self.load_factor,
            friction_factor: self.friction_factor,
            plc_wait_s: self.plc_wait,
            cycle_time_jitter_s: self.jitter,
            torque_noise_std: self.torque_noise,
            torque_noise_relative: self.torque_noise_relative,
            torque_gain_error: self.torque_gain_error,
            velocity_noise_std: self.velocity_noise,
            motor_time_constant_s: self.motor_time_constant,
            motor_initial_c: self.motor_initial.clone(),
            ..Perturbation::default()
        }
    }
}

/// Options of `cycletune demo`.
#[derive(Debug, Args)]
pub struct DemoArgs {
    /// Shortened run: the simple task and the pick-and-place, fewer cycles.
    #[arg(long)]
    pub quick: bool,
    /// Directory for the convergence histories (CSV) and plots (SVG).
    #[arg(long, default_value = "demo-out")]
    pub out: PathBuf,
}

/// Options of `cycletune serve`.
#[derive(Debug, Args)]
pub struct ServeArgs {
    /// Address and port to listen on.
    #[arg(long, env = "CYCLETUNE_LISTEN", default_value = "127.0.0.1:8080")]
    pub listen: String,
    /// The database: a SQLite file (a path or a `sqlite:` URL), created if missing, or a
    /// PostgreSQL database (`postgres://user@host/db`).
    #[arg(long, env = "CYCLETUNE_DATABASE", default_value = "cycletune.db")]
    pub database: Location,
    /// Largest accepted request body [bytes].
    #[arg(long, env = "CYCLETUNE_BODY_LIMIT", default_value_t = DEFAULT_BODY_LIMIT_BYTES)]
    pub body_limit: usize,
    /// Longest time a request may take before it is answered 503 [s].
    #[arg(
        long,
        env = "CYCLETUNE_REQUEST_TIMEOUT",
        default_value_t = DEFAULT_REQUEST_TIMEOUT.as_secs()
    )]
    pub request_timeout: u64,
    /// When a token is needed: `auto` (everywhere but on a loopback address) or `required`.
    #[arg(long, env = "CYCLETUNE_AUTH", value_enum, default_value_t = AuthMode::Auto)]
    pub auth: AuthMode,
    /// Origins whose pages may call the API (CORS), comma-separated; none by default.
    #[arg(long, env = "CYCLETUNE_CORS_ORIGINS", value_delimiter = ',')]
    pub cors_origin: Vec<String>,
    /// Writes per second and token before a 429; 0 for no limit.
    #[arg(long, env = "CYCLETUNE_WRITE_RATE", default_value_t = DEFAULT_WRITE_RATE_PER_S)]
    pub write_rate: u32,
    /// Writes a token may make at once.
    #[arg(long, env = "CYCLETUNE_WRITE_BURST", default_value_t = DEFAULT_WRITE_BURST)]
    pub write_burst: u32,
    /// Most connections served at once; more wait until one closes.
    #[arg(long, env = "CYCLETUNE_MAX_CONNECTIONS", default_value_t = DEFAULT_MAX_CONNECTIONS)]
    pub max_connections: usize,
    /// Longest wait for a request's headers before the connection is closed [s].
    #[arg(
        long,
        env = "CYCLETUNE_HEADER_TIMEOUT",
        default_value_t = DEFAULT_HEADER_TIMEOUT.as_secs()
    )]
    pub header_timeout: u64,
    /// Longest wait for a request's whole body before it is answered 408 [s].
    #[arg(
        long,
        env = "CYCLETUNE_BODY_TIMEOUT",
        default_value_t = DEFAULT_BODY_TIMEOUT.as_secs()
    )]
    pub body_timeout: u64,
    /// Longest wait for the requests in flight after SIGTERM before they are cut [s].
    #[arg(
        long,
        env = "CYCLETUNE_SHUTDOWN_GRACE",
        default_value_t = DEFAULT_SHUTDOWN_GRACE.as_secs()
    )]
    pub shutdown_grace: u64,
}

impl ServeArgs {
    /// The request limits and access settings these options describe.
    pub fn settings(&self) -> Settings {
        Settings {
            body_limit_bytes: self.body_limit,
            request_timeout: Duration::from_secs(self.request_timeout),
            auth: AuthSettings {
                mode: self.auth,
                cors_origins: self
                    .cors_origin
                    .iter()
                    .map(|origin| origin.trim().trim_end_matches('/').to_owned())
                    .filter(|origin| !origin.is_empty())
                    .collect(),
                write_rate_per_s: self.write_rate,
                write_burst: self.write_burst,
            },
            connections: ConnectionSettings {
                max_connections: self.max_connections,
                header_timeout: Duration::from_secs(self.header_timeout),
                body_timeout: Duration::from_secs(self.body_timeout),
                shutdown_grace: Duration::from_secs(self.shutdown_grace),
            },
        }
    }
}

/// Format of log lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// Human-readable lines.
    Text,
    /// One JSON object per line, for log collectors.
    Json,
}

/// Installs the global tracing subscriber, filtered by `RUST_LOG` (default
/// [`DEFAULT_LOG_FILTER`]).
pub fn init_tracing(format: LogFormat) {
    init_tracing_with(format, DEFAULT_LOG_FILTER);
}

/// Log filter of `cycletune demo` and `cycletune sim` when `RUST_LOG` is not set: warnings
/// only, so that the request log of the in-process server does not drown the report.
pub const QUIET_LOG_FILTER: &str = "warn";

/// Installs the global tracing subscriber, filtered by `RUST_LOG` (default `default_filter`).
pub fn init_tracing_with(format: LogFormat, default_filter: &str) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(default_filter));
    // Colour only for a person at a terminal; redirected to a file or a collector, plain text.
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(std::io::stdout().is_terminal());
    match format {
        LogFormat::Text => builder.init(),
        LogFormat::Json => builder.json().init(),
    }
}

/// Installs the global tracing subscriber of the commands other than `serve`, writing to
/// stderr, filtered by `RUST_LOG` (default `default_filter`).
pub fn init_cli_tracing(format: LogFormat, default_filter: &str) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new(default_filter));
    let builder = tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_ansi(std::io::stderr().is_terminal())
        .with_writer(std::io::stderr);
    match format {
        LogFormat::Text => builder.init(),
        LogFormat::Json => builder.json().init(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lifetimes_read_with_their_units() {
        assert_eq!(parse_lifetime("3600"), Ok(3600));
        assert_eq!(parse_lifetime("90s"), Ok(90));
        assert_eq!(parse_lifetime("30m"), Ok(1800));
        assert_eq!(parse_lifetime("12h"), Ok(43_200));
        assert_eq!(parse_lifetime("90d"), Ok(7_776_000));
        for bad in ["", "0", "d", "-5m", "3w", "1.5h", "99999999999999999999d"] {
            assert!(parse_lifetime(bad).is_err(), "{bad:?}");
        }
    }

    #[test]
    fn serve_defaults_match_the_readme() {
        let cli = Cli::try_parse_from(["cycletune", "serve"]).unwrap();
        let Command::Serve(args) = cli.command else {
            panic!("serve parses as serve");
        };
        // The environment of the test run may set these; only check when it does not.
        if std::env::var_os("CYCLETUNE_LISTEN").is_none() {
            assert_eq!(args.listen, "127.0.0.1:8080");
        }
        if std::env::var_os("CYCLETUNE_DATABASE").is_none() {
            assert_eq!(
                args.database,
                Location::Sqlite(PathBuf::from("cycletune.db"))
            );
        }
        if std::env::var_os("CYCLETUNE_AUTH").is_none() {
            assert_eq!(args.auth, AuthMode::Auto);
        }
        assert_eq!(
            Cli::try_parse_from(["cycletune", "serve", "--log-format", "json"])
                .unwrap()
                .log_format,
            LogFormat::Json
        );
    }

    #[test]
    fn sim_flags_reach_the_perturbation() {
        let cli = Cli::try_parse_from([
            "cycletune",
            "sim",
            "--session",
            "3",
            "--torque-gain-error",
            "0.02",
            "--torque-noise-relative",
            "0.05",
            "--torque-noise",
            "0.5",
            "--motor-time-constant",
            "900",
            "--motor-initial",
            "50,45.5",
        ])
        .unwrap();
        let Command::Sim(args) = cli.command else {
            panic!("sim parses as sim");
        };
        let perturbation = args.perturbation();
        assert_eq!(perturbation.torque_gain_error, 0.02);
        assert_eq!(perturbation.torque_noise_relative, 0.05);
        assert_eq!(perturbation.torque_noise_std, 0.5);
        assert_eq!(perturbation.motor_time_constant_s, 900.0);
        assert_eq!(perturbation.motor_initial_c, vec![50.0, 45.5]);
    }
}
