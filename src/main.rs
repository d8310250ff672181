//! The `cycletune` command line: parse, set up logging, open the database, serve.

use std::process::ExitCode;

use clap::Parser;
use cycletune::api::{self, AppState};
use cycletune::config::{
    Cli, Command, DEFAULT_LOG_FILTER, DemoArgs, QUIET_LOG_FILTER, ServeArgs, SimArgs, TokenArgs,
    TokenCommand, init_cli_tracing, init_tracing_with,
};
use cycletune::demo::{DemoOptions, format_report, run_demo};
use cycletune::gateway::{Progress, Server, run_simulated_gateway};
use cycletune::store::Store;

fn main() -> ExitCode {
    let runtime = match tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()
    {
        Ok(runtime) => runtime,
        Err(err) => {
            eprintln!("cycletune: cannot start the runtime: {err}");
            return ExitCode::FAILURE;
        }
    };
    let code = runtime.block_on(run());
    // A computation still running on a blocking thread once the grace period is over must not
    // keep the process alive: a stopped service ends when its orchestrator says so.
    runtime.shutdown_timeout(BLOCKING_WORK_GRACE);
    code
}

/// How long, after the server stopped, computations still running may take to end.
const BLOCKING_WORK_GRACE: std::time::Duration = std::time::Duration::from_millis(500);

async fn run() -> ExitCode {
    let cli = Cli::parse();
    let default_filter = match cli.command {
        Command::Serve(_) => DEFAULT_LOG_FILTER,
        Command::Sim(_)
        | Command::Demo(_)
        | Command::Token(_)
        | Command::Loadtest(_)
        | Command::Healthcheck(_) => QUIET_LOG_FILTER,
    };
    // The service logs to stdout, as containers expect; the other commands print their
    // results there (a token's secret, a report), so their log goes to stderr.
    match cli.command {
        Command::Serve(_) => init_tracing_with(cli.log_format, default_filter),
        _ => init_cli_tracing(cli.log_format, default_filter),
    }
    let outcome = match cli.command {
        Command::Serve(args) => serve(args).await,
        Command::Sim(args) => sim(args).await,
        Command::Demo(args) => demo(args).await,
        Command::Token(args) => token(args).await,
        Command::Loadtest(args) => match args.options() {
            Ok(options) => cycletune::loadtest::run_and_print(options).await,
            Err(message) => Err(message),
        },
        Command::Healthcheck(args) => {
            let timeout = std::time::Duration::from_secs(args.timeout.max(1));
            let outcome = api::health::check(&args.address, args.live, timeout).await;
            println!("{}", outcome.line);
            return if outcome.healthy {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            };
        }
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            tracing::error!("{message}");
            eprintln!("cycletune: {message}");
            ExitCode::FAILURE
        }
    }
}

async fn serve(args: ServeArgs) -> Result<(), String> {
    // The port first: a service that cannot listen leaves no database file behind.
    let listener = tokio::net::TcpListener::bind(&args.listen)
        .await
        .map_err(|err| format!("cannot listen on {}: {err}", args.listen))?;
    let address = listener.local_addr().map_err(|err| err.to_string())?;
    let store = Store::connect(&args.database)
        .await
        .map_err(|err| err.to_string())?;
    let loopback = address.ip().is_loopback();
    let settings = args.settings();
    api::auth::check_tokens_exist(&store, &settings.auth, loopback)
        .await
        .map_err(|err| format!("refusing to serve on {address}: {err}"))?;
    let state = AppState::new(store.clone(), settings).listening_on(loopback);
    let access = if state.anonymous_loopback() {
        "tokens optional on loopback"
    } else {
        "every request needs a token"
    };
    tracing::info!(%address, database = %args.database, access, "cycletune listening");
    api::serve(listener, state, api::shutdown_signal())
        .await
        .map_err(|err| format!("cannot serve on {address}: {err}"))?;
    // Connections still held by cut requests would make closing wait for them.
    if tokio::time::timeout(std::time::Duration::from_secs(2), store.close())
        .await
        .is_err()
    {
        tracing::warn!("the database did not close within 2 s; its last commit stands");
    }
    tracing::info!("stopped");
    Ok(())
}

async fn token(args: TokenArgs) -> Result<(), String> {
    use cycletune::store::tokens::{self, NewToken};
    let store = Store::connect(&args.database)
        .await
        .map_err(|err| err.to_string())?;
    let mut tx = store.write().await.map_err(|err| err.to_string())?;
    let outcome = match args.command {
        TokenCommand::Create {
            name,
            role,
            cell,
            expires_in,
        } => {
            let new = NewToken {
                name,
                role,
                cell_id: cell,
                expires_in_s: expires_in,
            };
            new.validate().map_err(|err| err.detail)?;
            if let Some(cell_id) = cell
                && cycletune::store::cells::get(&mut tx, cell_id)
                    .await
                    .map_err(|err| err.to_string())?
                    .is_none()
            {
                return Err(format!("there is no cell {cell_id} in {}", args.database));
            }
            let (token, secret) = tokens::create(&mut tx, &new, "cli")
                .await
                .map_err(|err| err.to_string())?
                .ok_or_else(|| format!("a valid token is already named {:?}", new.name))?;
            eprintln!(
                "created token {} {:?} ({}{}); its secret is shown this once:",
                token.token_id,
                token.name,
                token.role,
                token
                    .cell_id
                    .map(|cell| format!(", cell {cell}"))
                    .unwrap_or_default()
            );
            println!("{secret}");
            Ok(())
        }
        TokenCommand::List => {
            let all = tokens::list(&mut tx).await.map_err(|err| err.to_string())?;
            println!("{}", format_tokens(&all));
            Ok(())
        }
        TokenCommand::Revoke { token } => {
            let found = match token.parse::<i64>() {
                Ok(token_id) => tokens::get(&mut tx, token_id).await,
                Err(_) => tokens::find_unrevoked(&mut tx, &token).await,
            }
            .map_err(|err| err.to_string())?
            .ok_or_else(|| format!("no token {token:?}"))?;
            let revoked = tokens::revoke(&mut tx, found.token_id)
                .await
                .map_err(|err| err.to_string())?
                .ok_or_else(|| format!("no token {token:?}"))?;
            println!(
                "revoked token {} {:?} at {}",
                revoked.token_id,
                revoked.name,
                revoked.revoked_at.unwrap_or_default()
            );
            Ok(())
        }
    };
    tx.commit().await.map_err(|err| err.to_string())?;
    store.close().await;
    outcome
}

/// The tokens as a table: key, name, role, cell, created, expires, revoked.
fn format_tokens(all: &[cycletune::store::tokens::TokenRecord]) -> String {
    let mut text = format!(
        "{:>5}  {:<24} {:<8} {:>5}  {:<24} {:<24} {}",
        "id", "name", "role", "cell", "created", "expires", "revoked"
    );
    for token in all {
        text.push_str(&format!(
            "\n{:>5}  {:<24} {:<8} {:>5}  {:<24} {:<24} {}",
            token.token_id,
            token.name,
            token.role.as_str(),
            token
                .cell_id
                .map(|cell| cell.to_string())
                .unwrap_or_else(|| "-".into()),
            token.created_at,
            token.expires_at.as_deref().unwrap_or("never"),
            token.revoked_at.as_deref().unwrap_or("-"),
        ));
    }
    text
}

async fn demo(args: DemoArgs) -> Result<(), String> {
    let options = DemoOptions {
        quick: args.quick,
        out_dir: args.out,
        progress: Progress::for_stdout(25),
    };
    // The sessions are CPU-bound; keep them off the async threads.
    let report = tokio::task::spawn_blocking(move || run_demo(&options))
        .await
        .map_err(|err| format!("demo task failed: {err}"))?
        .map_err(|err| err.to_string())?;
    println!("{}", format_report(&report));
    Ok(())
}

async fn sim(args: SimArgs) -> Result<(), String> {
    let runtime = tokio::runtime::Handle::current();
    let run = tokio::task::spawn_blocking(move || {
        run_simulated_gateway(
            &Server::new(&args.server, args.token.clone()),
            args.session,
            args.perturbation(),
            args.seed,
            args.max_cycles,
            Progress::for_stdout(1),
            runtime,
        )
    })
    .await
    .map_err(|err| format!("gateway task failed: {err}"))?
    .map_err(|err| err.to_string())?;
    println!(
        "{} cycles run; {}",
        run.cycles,
        if run.session_ended {
            "the session has ended"
        } else {
            "stopped at --max-cycles"
        }
    );
    Ok(())
}
