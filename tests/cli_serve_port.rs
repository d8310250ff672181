//! `cycletune serve` on a port another process holds: it ends with an error, leaves no database
//! file behind (it binds the port before it opens the database), and its log, written to a pipe
//! rather than a terminal, carries no colour escapes.

use std::process::Command;

#[test]
fn serve_on_a_taken_port_fails_and_creates_no_database() {
    let taken = std::net::TcpListener::bind("127.0.0.1:0").expect("a free port");
    let address = taken.local_addr().unwrap().to_string();
    let dir = tempfile::tempdir().unwrap();
    let database = dir.path().join("fresh.db");
    let output = Command::new(env!("CARGO_BIN_EXE_cycletune"))
        .args(["serve", "--listen", &address, "--database"])
        .arg(&database)
        .env_remove("RUST_LOG")
        .env_remove("CYCLETUNE_LOG_FORMAT")
        .output()
        .expect("the binary runs");
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!output.status.success(), "{stdout}\n{stderr}");
    assert!(
        stderr.contains(&format!("cannot listen on {address}")),
        "{stderr}"
    );
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|entry| entry.unwrap().file_name())
        .collect();
    assert!(left.is_empty(), "files left behind: {left:?}");
    // The service logs to stdout: the error is there too, as plain text.
    assert!(stdout.contains("cannot listen on"), "{stdout}");
    assert!(!stdout.contains('\u{1b}'), "colour escapes in {stdout:?}");
    drop(taken);
}
