//! The `cycletune` binary as a child process, for the tests that kill it (SIGKILL) and start it
//! again on the same database.

use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};
use std::time::Duration;

use serde_json::Value;

/// How long a child server may take to say where it listens before the test gives up.
const START_WAIT: Duration = Duration::from_secs(120);

/// `cycletune serve` on `127.0.0.1` at a port of its choice, without write rate limits; killed
/// when dropped.
pub struct ServerProcess {
    child: Child,
    /// `http://127.0.0.1:PORT`.
    pub base: String,
}

impl ServerProcess {
    /// Starts the binary on `database` (a path or a URL), and waits until it listens.
    pub fn start(database: &str) -> Self {
        let mut child = Command::new(env!("CARGO_BIN_EXE_cycletune"))
            .args(["serve", "--listen", "127.0.0.1:0", "--log-format", "json"])
            .args(["--write-rate", "0"])
            .arg("--database")
            .arg(database)
            .env("RUST_LOG", "cycletune=info")
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("the cycletune binary starts");
        let stdout = child.stdout.take().expect("piped stdout");
        let (address_tx, address_rx) = std::sync::mpsc::channel();
        // Reads the log to its end, so that the server never blocks on a full pipe.
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines() {
                let Ok(line) = line else { break };
                let Ok(entry) = serde_json::from_str::<Value>(&line) else {
                    continue;
                };
                if entry["fields"]["message"] == "cycletune listening" {
                    let address = entry["fields"]["address"].as_str().unwrap_or_default();
                    let _ = address_tx.send(address.to_owned());
                }
            }
        });
        let address = address_rx
            .recv_timeout(START_WAIT)
            .expect("the server logs its address");
        Self {
            child,
            base: format!("http://{address}"),
        }
    }

    /// The process id.
    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// SIGKILL: no graceful shutdown, no WAL checkpoint.
    pub fn kill(mut self) {
        self.child.kill().expect("SIGKILL");
        self.child.wait().expect("the killed server is reaped");
    }
}

impl Drop for ServerProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}
