//! Plain-http requests to a routing engine: a timeout per request, retries
//! with back-off on connection errors, timeouts and 5xx answers.

use std::time::Duration;

use super::engine::EngineError;

/// Attempts per request (the first try and the retries).
pub const ATTEMPTS: u32 = 3;
/// Wait before the first retry; doubled before each further one.
const BACKOFF: Duration = Duration::from_millis(250);
/// The largest answer read, bytes (a 2,500-pair Valhalla table is ~0.7 MB).
const MAX_BODY: u64 = 64 << 20;

/// An HTTP answer: status and body text.
#[derive(Debug)]
pub struct Answer {
    /// HTTP status code.
    pub status: u16,
    /// The body as text.
    pub body: String,
}

/// A client for one engine: the agent and its timeout.
pub struct Client {
    agent: ureq::Agent,
    timeout_s: f64,
}

impl Client {
    /// A client whose requests time out after `timeout_s` seconds.
    pub fn new(timeout_s: f64) -> Client {
        let config = ureq::Agent::config_builder()
            .timeout_global(Some(Duration::from_secs_f64(timeout_s)))
            .http_status_as_error(false)
            .max_redirects(0)
            .user_agent(concat!("evplan/", env!("CARGO_PKG_VERSION")))
            .build();
        Client {
            agent: config.into(),
            timeout_s,
        }
    }

    /// GET `url`, retried as above.
    pub fn get(&self, url: &str) -> Result<Answer, EngineError> {
        self.with_retries(url, || self.agent.get(url).call())
    }

    /// POST a JSON `body` to `url`, retried as above.
    pub fn post_json(&self, url: &str, body: &str) -> Result<Answer, EngineError> {
        self.with_retries(url, || {
            self.agent
                .post(url)
                .content_type("application/json")
                .send(body)
        })
    }

    fn with_retries(
        &self,
        url: &str,
        call: impl Fn() -> Result<ureq::http::Response<ureq::Body>, ureq::Error>,
    ) -> Result<Answer, EngineError> {
        let mut wait = BACKOFF;
        let mut attempt = 1;
        loop {
            let result = call().and_then(|mut r| {
                let status = r.status().as_u16();
                let body = r
                    .body_mut()
                    .with_config()
                    .limit(MAX_BODY)
                    .read_to_string()?;
                Ok(Answer { status, body })
            });
            let retry = match &result {
                Ok(a) => a.status >= 500,
                Err(e) => transient(e),
            };
            if !retry || attempt >= ATTEMPTS {
                return self.finish(url, result, attempt);
            }
            std::thread::sleep(wait);
            wait *= 2;
            attempt += 1;
        }
    }

    fn finish(
        &self,
        url: &str,
        result: Result<Answer, ureq::Error>,
        attempts: u32,
    ) -> Result<Answer, EngineError> {
        let e = match result {
            Ok(a) => return Ok(a),
            Err(e) => e,
        };
        Err(match e {
            ureq::Error::Timeout(_) => EngineError::Timeout {
                url: url.to_string(),
                secs: self.timeout_s,
                attempts,
            },
            ureq::Error::Io(io) if io.kind() == std::io::ErrorKind::TimedOut => {
                EngineError::Timeout {
                    url: url.to_string(),
                    secs: self.timeout_s,
                    attempts,
                }
            }
            ureq::Error::Io(io) if io.kind() == std::io::ErrorKind::UnexpectedEof => {
                EngineError::Malformed {
                    url: url.to_string(),
                    reason: format!("the answer ended early ({io})"),
                }
            }
            ureq::Error::BodyExceedsLimit(n) => EngineError::Malformed {
                url: url.to_string(),
                reason: format!("the answer is larger than {n} bytes"),
            },
            e if transient(&e) => EngineError::Connect {
                url: url.to_string(),
                reason: e.to_string(),
                attempts,
            },
            e => EngineError::Malformed {
                url: url.to_string(),
                reason: e.to_string(),
            },
        })
    }
}

/// Whether an error may pass on a retry (network trouble, not a bad answer).
fn transient(e: &ureq::Error) -> bool {
    matches!(
        e,
        ureq::Error::Io(_)
            | ureq::Error::Timeout(_)
            | ureq::Error::HostNotFound
            | ureq::Error::ConnectionFailed
    )
}

/// The engine's message in an error body: its `error`/`message` field, or
/// the start of the text.
pub fn message_of(body: &str) -> String {
    if let Ok(v) = serde_json::from_str::<serde_json::Value>(body) {
        for key in ["error", "message"] {
            if let Some(m) = v.get(key).and_then(|m| m.as_str()) {
                return m.to_string();
            }
        }
    }
    let text: String = body.chars().take(200).collect();
    if text.trim().is_empty() {
        "(empty body)".to_string()
    } else {
        text.trim().to_string()
    }
}
