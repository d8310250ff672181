//! The README runs as written: every `curl` command of its shell blocks, in order, against a
//! fresh server with the service's own defaults (no token on loopback), and its `sim` command
//! as the gateway in between. Each answer must have the status the README shows (`HTTP/1.1 409`
//! or `"status":422` in the comment under the command; a 2xx otherwise), carry the keys the
//! README shows (`"cell_id":1`), and every key a command uses (`/v1/cells/1`, `"task_id": 2`)
//! must be one an earlier answer created and nothing deleted since.
//!
//! Commands are parsed (method, URL, headers, body) and sent with the tests' HTTP client, so the
//! test needs no `curl` on the machine.

mod common;

use std::collections::BTreeSet;

use common::TestServer;
use reqwest::Method;
use serde_json::Value;

/// The address the README's commands talk to.
const README_BASE: &str = "http://127.0.0.1:8080";

/// Members whose value the README shows in an answer and the test compares.
const SHOWN_KEYS: [&str; 5] = ["cell_id", "task_id", "session_id", "cycle", "evaluation"];

/// One command of the README and the comment lines shown with it.
#[derive(Debug)]
struct Step {
    /// Line of the README where the command starts (1-based, as editors count).
    line: usize,
    /// The command's words, quotes removed.
    words: Vec<String>,
    /// Its trailing comment and the comment lines right under it.
    answer: String,
}

impl Step {
    fn is_curl(&self) -> bool {
        self.words.first().is_some_and(|word| word == "curl")
    }

    /// The arguments after `sim` of `cargo run --release -- sim …` or `cycletune sim …`.
    fn sim_args(&self) -> Option<Vec<String>> {
        let words = &self.words;
        let at = match words.first().map(String::as_str) {
            Some("cycletune") => 1,
            Some("cargo") => words.iter().position(|word| word == "--")? + 1,
            _ => return None,
        };
        (words.get(at).map(String::as_str) == Some("sim")).then(|| words[at + 1..].to_vec())
    }
}

/// Splits the shell blocks of `readme` into commands: words as a POSIX shell reads them
/// (single-quoted words may span lines), a `#` at the start of a word begins a comment.
fn steps(readme: &str) -> Vec<Step> {
    let mut steps: Vec<Step> = Vec::new();
    let mut in_shell = false;
    let lines: Vec<&str> = readme.lines().collect();
    let mut index = 0;
    while index < lines.len() {
        let line = lines[index];
        if let Some(fence) = line.trim_start().strip_prefix("```") {
            in_shell = !in_shell && matches!(fence.trim(), "sh" | "bash" | "shell");
            index += 1;
            continue;
        }
        if !in_shell {
            index += 1;
            continue;
        }
        let trimmed = line.trim_start();
        if trimmed.is_empty() {
            index += 1;
            continue;
        }
        if trimmed.starts_with('#') {
            // A comment line under a command shows its answer.
            if let Some(step) = steps.last_mut() {
                step.answer.push_str(trimmed);
                step.answer.push('\n');
            }
            index += 1;
            continue;
        }
        let (words, comment, used) = shell_words(&lines[index..]);
        steps.push(Step {
            line: index + 1,
            words,
            answer: comment.map(|c| format!("{c}\n")).unwrap_or_default(),
        });
        index += used;
    }
    steps
}

/// The words of the command starting at `lines[0]`, its trailing comment, and how many lines
/// it took.
fn shell_words(lines: &[&str]) -> (Vec<String>, Option<String>, usize) {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut used = 0;
    let mut comment = None;
    let mut quote: Option<char> = None;
    'lines: for line in lines {
        used += 1;
        let mut chars = line.chars().peekable();
        while let Some(c) = chars.next() {
            match quote {
                Some(q) if c == q => quote = None,
                Some(_) => word.get_or_insert_default().push(c),
                None => match c {
                    '\'' | '"' => {
                        quote = Some(c);
                        word.get_or_insert_default();
                    }
                    '#' if word.is_none() => {
                        comment = Some(format!("#{}", chars.collect::<String>()));
                        break;
                    }
                    '\\' if chars.peek().is_none() => continue 'lines,
                    ' ' | '\t' => words.extend(word.take()),
                    _ => word.get_or_insert_default().push(c),
                },
            }
        }
        match quote {
            // A quoted word goes on at the next line, newline included.
            Some(_) => word.get_or_insert_default().push('\n'),
            None => break,
        }
    }
    assert!(quote.is_none(), "unterminated quote in {:?}", lines[0]);
    words.extend(word);
    (words, comment, used)
}

/// A `curl` command as the test sends it.
#[derive(Debug)]
struct Request {
    method: Method,
    /// Path and query, the README's base removed.
    target: String,
    headers: Vec<(String, String)>,
    body: Option<String>,
    /// `-N`: an event stream, read up to its first event.
    stream: bool,
}

fn curl_request(step: &Step) -> Request {
    let mut method = None;
    let mut target = None;
    let mut headers = Vec::new();
    let mut body = None;
    let mut stream = false;
    let mut words = step.words[1..].iter();
    while let Some(word) = words.next() {
        let mut value = || {
            words
                .next()
                .unwrap_or_else(|| panic!("line {}: {word} without a value", step.line))
                .clone()
        };
        match word.as_str() {
            "-X" | "--request" => method = Some(value()),
            "-H" | "--header" => {
                let header = value();
                let (name, content) = header.split_once(':').expect("a header is name: value");
                headers.push((name.trim().to_owned(), content.trim().to_owned()));
            }
            "-d" | "--data" | "--data-raw" => body = Some(value()),
            url if url.starts_with("http") => {
                let rest = url
                    .strip_prefix(README_BASE)
                    .unwrap_or_else(|| panic!("line {}: {url} is not on {README_BASE}", step.line));
                target = Some(rest.to_owned());
            }
            // Short flags that change how curl prints, not what it sends (-s, -i), and -N.
            flags if flags.starts_with('-') && !flags.starts_with("--") => {
                for flag in flags[1..].chars() {
                    match flag {
                        's' | 'i' | 'S' => {}
                        'N' => stream = true,
                        other => panic!("line {}: curl option -{other} not understood", step.line),
                    }
                }
            }
            other => panic!("line {}: curl argument {other:?} not understood", step.line),
        }
    }
    let method = method.unwrap_or_else(|| if body.is_some() { "POST" } else { "GET" }.into());
    Request {
        method: Method::from_bytes(method.as_bytes()).expect("a method"),
        target: target.unwrap_or_else(|| panic!("line {}: no URL", step.line)),
        headers,
        body,
        stream,
    }
}

/// The status the README shows in a command's answer, if any.
fn shown_status(answer: &str) -> Option<u16> {
    let after = |marker: &str| {
        answer.find(marker).map(|at| {
            let digits: String = answer[at + marker.len()..]
                .trim_start()
                .chars()
                .take_while(char::is_ascii_digit)
                .collect();
            digits.parse::<u16>().expect("a status code")
        })
    };
    after("HTTP/1.1 ").or_else(|| after("\"status\":"))
}

/// The integer value of `"key":N` in a README answer, if shown.
fn shown_integer(answer: &str, key: &str) -> Option<i64> {
    let marker = format!("\"{key}\":");
    let at = answer.find(&marker)?;
    let digits: String = answer[at + marker.len()..]
        .trim_start()
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '-')
        .collect();
    digits.parse().ok()
}

/// The string value of `"field":"…"` in a README answer, if shown.
fn shown_field(answer: &str) -> Option<&str> {
    let marker = "\"field\":\"";
    let at = answer.find(marker)? + marker.len();
    answer[at..].split('"').next()
}

/// The keys a path uses: `cells/1`, `tasks/2`, `sessions/1`, and `?cell=1`.
fn used_keys(target: &str) -> Vec<(&'static str, i64)> {
    let (path, query) = target.split_once('?').unwrap_or((target, ""));
    let segments: Vec<&str> = path.split('/').collect();
    let mut keys = Vec::new();
    for pair in segments.windows(2) {
        let kind = match pair[0] {
            "cells" => "cell_id",
            "tasks" => "task_id",
            "sessions" => "session_id",
            _ => continue,
        };
        if let Ok(id) = pair[1].parse() {
            keys.push((kind, id));
        }
    }
    for parameter in query.split('&') {
        if let Some(id) = parameter.strip_prefix("cell=") {
            keys.push(("cell_id", id.parse().expect("a cell key")));
        }
    }
    keys
}

/// What exists on the server after the commands so far, by the answers they got.
#[derive(Default)]
struct Known {
    live: BTreeSet<(&'static str, i64)>,
}

impl Known {
    #[track_caller]
    fn assert_live(&self, key: (&'static str, i64), step: &Step) {
        assert!(
            self.live.contains(&key),
            "README line {}: {} {} is used, but no earlier command created it (or one \
             deleted it); the keys that exist are {:?}",
            step.line,
            key.0,
            key.1,
            self.live
        );
    }
}

async fn send(server: &TestServer, request: &Request) -> (u16, Value, String) {
    let mut builder = server.bare.request(
        request.method.clone(),
        format!("{}{}", server.base, request.target),
    );
    for (name, value) in &request.headers {
        builder = builder.header(name, value);
    }
    if let Some(body) = &request.body {
        builder = builder.body(body.clone());
    }
    let mut response = builder
        .send()
        .await
        .expect("the request reaches the server");
    let status = response.status().as_u16();
    if !request.stream {
        let text = response.text().await.expect("an answer body");
        let json = serde_json::from_str(&text).unwrap_or(Value::Null);
        return (status, json, text);
    }
    let content_type = response
        .headers()
        .get("content-type")
        .and_then(|value| value.to_str().ok())
        .unwrap_or_default()
        .to_owned();
    assert!(
        content_type.starts_with("text/event-stream"),
        "{} {}: {content_type}",
        request.method,
        request.target
    );
    // The stream never ends by itself: its first event is the answer.
    let mut text = String::new();
    while !text.contains("\n\n") {
        let chunk = tokio::time::timeout(std::time::Duration::from_secs(60), response.chunk())
            .await
            .expect("the first event arrives")
            .expect("the stream reads")
            .expect("the stream has a first event");
        text.push_str(&String::from_utf8_lossy(&chunk));
    }
    let data: String = text
        .lines()
        .filter_map(|line| line.strip_prefix("data:"))
        .map(str::trim_start)
        .collect();
    let json = serde_json::from_str(&data).unwrap_or(Value::Null);
    (status, json, text)
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_readme_commands_work_in_order_on_a_fresh_server() {
    let readme = include_str!("../README.md");
    let steps = steps(readme);
    let curl_lines = readme
        .lines()
        .filter(|line| line.trim_start().starts_with("curl "))
        .count();
    let curls = steps.iter().filter(|step| step.is_curl()).count();
    assert_eq!(
        curls, curl_lines,
        "every curl line of the README is a command"
    );
    assert!(curls >= 25, "the walkthrough has its commands: {curls}");
    assert_eq!(
        steps
            .iter()
            .filter(|step| step.sim_args().is_some())
            .count(),
        1,
        "the session walkthrough lets the simulated cell run cycles once"
    );

    // The service's own defaults: on loopback, the README needs no token.
    let server = TestServer::start_anonymous().await;
    let mut known = Known::default();
    let mut sessions_started = 0;
    for step in &steps {
        if let Some(args) = step.sim_args() {
            run_sim(&server, step, args, &known).await;
            continue;
        }
        if !step.is_curl() {
            continue;
        }
        let request = curl_request(step);
        for key in used_keys(&request.target) {
            known.assert_live(key, step);
        }
        let body: Option<Value> = request.body.as_deref().map(|text| {
            serde_json::from_str(text).unwrap_or_else(|err| {
                panic!("README line {}: the body is not JSON: {err}", step.line)
            })
        });
        if let Some(task_id) = body
            .as_ref()
            .and_then(|b| b.get("task_id"))
            .and_then(Value::as_i64)
        {
            known.assert_live(("task_id", task_id), step);
        }
        let (status, json, text) = send(&server, &request).await;
        let what = format!(
            "README line {}: {} {}",
            step.line, request.method, request.target
        );
        match shown_status(&step.answer) {
            Some(shown) => assert_eq!(status, shown, "{what}: {text}"),
            None => assert!((200..300).contains(&status), "{what}: {status} {text}"),
        }
        for key in SHOWN_KEYS {
            if let Some(shown) = shown_integer(&step.answer, key) {
                assert_eq!(json[key].as_i64(), Some(shown), "{what}: {key} in {text}");
            }
        }
        if let Some(field) = shown_field(&step.answer) {
            assert_eq!(json["field"], field, "{what}: {text}");
        }
        if !(200..300).contains(&status) {
            continue;
        }
        // What the answer created or deleted, for the commands after it.
        if request.method == Method::POST {
            for key in ["cell_id", "task_id", "session_id"] {
                let created = request.target.ends_with(match key {
                    "cell_id" => "/cells",
                    "task_id" => "/tasks",
                    _ => "/sessions",
                });
                if let (true, Some(id)) = (created, json[key].as_i64()) {
                    assert_eq!(status, 201, "{what}: {text}");
                    known.live.insert((key, id));
                    sessions_started += usize::from(key == "session_id");
                }
            }
        }
        if request.method == Method::DELETE
            && let Some(last) = used_keys(&request.target).last()
        {
            known.live.remove(last);
        }
    }
    assert!(
        sessions_started >= 2,
        "a minimal and a complete session start"
    );
    server.stop().await;
}

/// Runs the README's `sim` command against the test server: it must end well and print what
/// the README shows under it.
async fn run_sim(server: &TestServer, step: &Step, mut args: Vec<String>, known: &Known) {
    if let Some(at) = args.iter().position(|arg| arg == "--server") {
        args.drain(at..at + 2);
    }
    let session: i64 = args
        .iter()
        .position(|arg| arg == "--session")
        .and_then(|at| args.get(at + 1))
        .and_then(|id| id.parse().ok())
        .unwrap_or_else(|| panic!("README line {}: sim without --session", step.line));
    known.assert_live(("session_id", session), step);
    args.extend(["--server".to_owned(), server.base.clone()]);
    let output = tokio::task::spawn_blocking(move || {
        std::process::Command::new(env!("CARGO_BIN_EXE_cycletune"))
            .arg("sim")
            .args(&args)
            .env_remove("CYCLETUNE_TOKEN")
            .env_remove("CYCLETUNE_SERVER")
            .output()
            .expect("the binary runs")
    })
    .await
    .unwrap();
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "README line {}: sim failed: {}\n{stdout}",
        step.line,
        String::from_utf8_lossy(&output.stderr)
    );
    let last = stdout.lines().last().unwrap_or_default();
    for shown in step.answer.lines() {
        let shown = shown.trim_start_matches('#').trim();
        assert_eq!(
            last, shown,
            "README line {}: what sim prints last",
            step.line
        );
    }
}

#[test]
fn commands_are_read_as_a_shell_reads_them() {
    let block = "```sh\n\
        curl -s -X POST http://127.0.0.1:8080/v1/cells -H 'content-type: application/json' -d '{\n  \"name\": \"a # b\"\n}'\n\
        # HTTP/1.1 409 Conflict\n\
        curl -sN http://127.0.0.1:8080/v1/sessions/3/events   # the stream \"status\":200\n\
        cargo run --release -- sim --session 3 --max-cycles 40\n\
        # 40 cycles run\n\
        ```\n\
        curl -s http://127.0.0.1:8080/outside-a-block\n";
    let steps = steps(block);
    assert_eq!(steps.len(), 3, "{steps:?}");
    let post = curl_request(&steps[0]);
    assert_eq!(post.method, Method::POST);
    assert_eq!(post.target, "/v1/cells");
    assert_eq!(
        post.headers,
        [("content-type".into(), "application/json".into())]
    );
    assert_eq!(post.body.as_deref(), Some("{\n  \"name\": \"a # b\"\n}"));
    assert_eq!(shown_status(&steps[0].answer), Some(409));
    let events = curl_request(&steps[1]);
    assert_eq!(events.method, Method::GET);
    assert!(events.stream);
    assert_eq!(used_keys(&events.target), [("session_id", 3)]);
    assert_eq!(shown_status(&steps[1].answer), Some(200));
    assert_eq!(
        steps[2].sim_args().unwrap(),
        ["--session", "3", "--max-cycles", "40"]
    );
    assert_eq!(steps[2].answer, "# 40 cycles run\n");
    assert_eq!(
        used_keys("/v1/cells/1/tasks/2?x=1"),
        [("cell_id", 1), ("task_id", 2)]
    );
    assert_eq!(
        used_keys("/v1/sessions?cell=4&state=running"),
        [("cell_id", 4)]
    );
    assert_eq!(
        shown_integer("# {\"cell_id\":12,\"name\":\"x\"}", "cell_id"),
        Some(12)
    );
    assert_eq!(
        shown_field("# \"field\":\"motions[0].end[0]\"}"),
        Some("motions[0].end[0]")
    );
}
