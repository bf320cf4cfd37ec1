//! Valhalla's `/sources_to_targets` (costing, `units = "kilometers"`) and
//! `/status` (`tileset_last_modified` for the cache key).

use serde::Deserialize;
use serde_json::json;

use super::engine::{BlockError, Cell, Engine, EngineError};
use super::http::{self, Client};
use crate::model::Coord;

/// Valhalla's default `service_limits.<costing>.max_matrix_location_pairs`.
pub const DEFAULT_MAX_PAIRS: usize = 2500;

/// Valhalla error codes that mean "some location cannot be routed": no
/// suitable edges near a location (171), unconnected regions (170), no path
/// found (442, 443).
const UNROUTABLE: [i64; 4] = [170, 171, 442, 443];

/// A Valhalla server.
pub struct Valhalla {
    base: String,
    costing: String,
    client: Client,
    max_pairs: usize,
}

impl Valhalla {
    /// A client for the server at `base` with this costing (e.g. `"auto"`).
    pub fn new(base: &str, costing: &str, timeout_s: f64) -> Valhalla {
        Valhalla {
            base: base.trim_end_matches('/').to_string(),
            costing: costing.to_string(),
            client: Client::new(timeout_s),
            max_pairs: DEFAULT_MAX_PAIRS,
        }
    }

    /// The same client with another starting limit of pairs per request.
    pub fn with_max_pairs(mut self, max_pairs: usize) -> Valhalla {
        self.max_pairs = max_pairs.max(1);
        self
    }

    fn endpoint(&self, path: &str) -> String {
        format!("{}/{path}", self.base)
    }
}

#[derive(Deserialize)]
struct Status {
    tileset_last_modified: Option<i64>,
}

#[derive(Deserialize)]
struct Table {
    sources_to_targets: Vec<Vec<Entry>>,
}

#[derive(Deserialize)]
struct Entry {
    from_index: Option<usize>,
    to_index: Option<usize>,
    distance: Option<f64>,
    time: Option<f64>,
}

#[derive(Deserialize)]
struct ErrorBody {
    error_code: Option<i64>,
    error: Option<String>,
}

impl Engine for Valhalla {
    fn url(&self) -> &str {
        &self.base
    }

    fn data_version(&self) -> Result<String, EngineError> {
        let url = self.endpoint("status");
        let a = self.client.get(&url)?;
        if a.status != 200 {
            return Err(EngineError::Status {
                url,
                status: a.status,
                message: http::message_of(&a.body),
            });
        }
        let s: Status = serde_json::from_str(&a.body).map_err(|e| EngineError::Malformed {
            url: url.clone(),
            reason: format!("/status is not Valhalla's JSON: {e}"),
        })?;
        Ok(s.tileset_last_modified
            .map(|t| t.to_string())
            .unwrap_or_default())
    }

    fn max_pairs(&self) -> usize {
        self.max_pairs
    }

    fn table(
        &self,
        points: &[Coord],
        sources: &[usize],
        targets: &[usize],
    ) -> Result<Vec<Vec<Option<Cell>>>, BlockError> {
        let url = self.endpoint("sources_to_targets");
        let loc = |&i: &usize| json!({"lat": points[i].lat, "lon": points[i].lon});
        let body = json!({
            "sources": sources.iter().map(loc).collect::<Vec<_>>(),
            "targets": targets.iter().map(loc).collect::<Vec<_>>(),
            "costing": self.costing,
            "units": "kilometers",
        });
        let a = self
            .client
            .post_json(&url, &body.to_string())
            .map_err(BlockError::Fatal)?;
        if a.status != 200 {
            return Err(refusal(&url, a.status, &a.body));
        }
        let malformed = |reason: String| {
            BlockError::Fatal(EngineError::Malformed {
                url: url.clone(),
                reason,
            })
        };
        let t: Table = serde_json::from_str(&a.body)
            .map_err(|e| malformed(format!("not a sources_to_targets table: {e}")))?;
        let mut rows = Vec::with_capacity(t.sources_to_targets.len());
        for (i, row) in t.sources_to_targets.iter().enumerate() {
            let mut out = Vec::with_capacity(row.len());
            for (j, e) in row.iter().enumerate() {
                if e.from_index.is_some_and(|f| f != i) || e.to_index.is_some_and(|t| t != j) {
                    return Err(malformed(format!(
                        "entry [{i}][{j}] is for the pair ({:?}, {:?})",
                        e.from_index, e.to_index
                    )));
                }
                out.push(match (e.distance, e.time) {
                    (Some(km), Some(secs)) => Some(Cell { km, secs }),
                    _ => None,
                });
            }
            rows.push(out);
        }
        Ok(rows)
    }
}

/// A non-200 answer as a block error: a limit to re-chunk by, an
/// unroutable location to bisect for, or a fatal status.
fn refusal(url: &str, status: u16, body: &str) -> BlockError {
    let parsed: Option<ErrorBody> = serde_json::from_str(body).ok();
    let code = parsed.as_ref().and_then(|b| b.error_code);
    let message = parsed
        .and_then(|b| b.error)
        .unwrap_or_else(|| http::message_of(body));
    if status == 400 {
        // 150 "Exceeded max locations: 2500.000000" (the pairs limit).
        if code == Some(150) || message.starts_with("Exceeded max locations") {
            return BlockError::TooBig {
                limit: limit_in(&message),
                message,
            };
        }
        if code.is_some_and(|c| UNROUTABLE.contains(&c)) {
            return BlockError::Unroutable { message };
        }
    }
    let message = match code {
        Some(c) => format!("{message} (Valhalla error {c})"),
        None => message,
    };
    BlockError::Fatal(EngineError::Status {
        url: url.to_string(),
        status,
        message,
    })
}

/// The number after the last ':' of a limit message, as a count.
fn limit_in(message: &str) -> Option<usize> {
    let tail = message.rsplit(':').next()?.trim();
    let n: f64 = tail.parse().ok()?;
    (n.is_finite() && n >= 1.0).then_some(n as usize)
}

#[cfg(test)]
mod tests {
    use super::limit_in;

    #[test]
    fn limits_are_read_from_valhalla_messages() {
        assert_eq!(limit_in("Exceeded max locations: 2500.000000"), Some(2500));
        assert_eq!(limit_in("Exceeded max locations: 4"), Some(4));
        assert_eq!(limit_in("Exceeded max locations"), None);
        assert_eq!(limit_in("Exceeded max locations: 0"), None);
    }
}
