//! A session's server-sent events, read one by one.

use std::time::Duration;

use serde_json::Value;

use super::TestServer;

/// Longest wait for one event before the test fails instead of hanging; events follow posts
/// within milliseconds.
pub const EVENT_WAIT: Duration = Duration::from_secs(30);

/// An open event stream and the text received but not yet read as events.
pub struct Events {
    response: reqwest::Response,
    buffer: String,
}

impl Events {
    /// The event stream of the session `session_id` on `server`.
    pub async fn open(server: &TestServer, session_id: i64) -> Self {
        Self::open_at(
            &server.client,
            &format!("{}/v1/sessions/{session_id}/events", server.base),
        )
        .await
    }

    /// The event stream at `url`, asked for with `client`.
    pub async fn open_at(client: &reqwest::Client, url: &str) -> Self {
        let response = client
            .get(url)
            .header("accept", "text/event-stream")
            .send()
            .await
            .expect("the server answers");
        assert_eq!(response.status(), 200);
        let media = response.headers()["content-type"].to_str().unwrap();
        assert!(media.starts_with("text/event-stream"), "{media}");
        Self {
            response,
            buffer: String::new(),
        }
    }

    /// The next event as (name, id, data as JSON); `None` once the stream has ended.
    pub async fn next(&mut self) -> Option<(String, String, Value)> {
        loop {
            if let Some(end) = self.buffer.find("\n\n") {
                let block: String = self.buffer.drain(..end + 2).collect();
                let (mut name, mut id, mut data) = (String::new(), String::new(), String::new());
                for line in block.lines() {
                    if let Some(value) = line.strip_prefix("event:") {
                        name = value.trim().to_owned();
                    } else if let Some(value) = line.strip_prefix("id:") {
                        id = value.trim().to_owned();
                    } else if let Some(value) = line.strip_prefix("data:") {
                        data.push_str(value.trim_start());
                    }
                }
                // Keep-alive comments carry no data.
                if data.is_empty() {
                    continue;
                }
                return Some((name, id, serde_json::from_str(&data).expect("JSON data")));
            }
            let chunk = tokio::time::timeout(EVENT_WAIT, self.response.chunk())
                .await
                .expect("an event or the end of the stream in time")
                .expect("the stream reads");
            match chunk {
                Some(bytes) => self.buffer.push_str(std::str::from_utf8(&bytes).unwrap()),
                None => return None,
            }
        }
    }
}
