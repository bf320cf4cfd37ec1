//! OSRM's `/table/v1/{profile}/{lon,lat;..}?sources=..&destinations=..&annotations=distance,duration`.
//! OSRM has no data version to ask for, so its cache key has none.

use serde::Deserialize;

use super::engine::{BlockError, Cell, Engine, EngineError};
use super::http::{self, Client};
use crate::model::Coord;

/// OSRM's default `--max-table-size` is 100: at most 100 × 100 pairs.
pub const DEFAULT_MAX_PAIRS: usize = 100 * 100;

/// An OSRM server.
pub struct Osrm {
    base: String,
    profile: String,
    client: Client,
    max_pairs: usize,
}

impl Osrm {
    /// A client for the server at `base` with this profile (e.g. `"driving"`).
    pub fn new(base: &str, profile: &str, timeout_s: f64) -> Osrm {
        Osrm {
            base: base.trim_end_matches('/').to_string(),
            profile: profile.to_string(),
            client: Client::new(timeout_s),
            max_pairs: DEFAULT_MAX_PAIRS,
        }
    }

    /// The same client with another starting limit of pairs per request.
    pub fn with_max_pairs(mut self, max_pairs: usize) -> Osrm {
        self.max_pairs = max_pairs.max(1);
        self
    }
}

#[derive(Deserialize)]
struct Table {
    code: String,
    message: Option<String>,
    durations: Option<Vec<Vec<Option<f64>>>>,
    distances: Option<Vec<Vec<Option<f64>>>>,
}

impl Engine for Osrm {
    fn url(&self) -> &str {
        &self.base
    }

    fn data_version(&self) -> Result<String, EngineError> {
        Ok(String::new())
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
        // Only the coordinates this block needs, sources first.
        let mut used: Vec<usize> = sources.to_vec();
        for t in targets {
            if !used.contains(t) {
                used.push(*t);
            }
        }
        let pos = |i: &usize| used.iter().position(|u| u == i).unwrap_or(0).to_string();
        let coords: Vec<String> = used
            .iter()
            .map(|&i| format!("{},{}", points[i].lon, points[i].lat))
            .collect();
        let list = |ix: &[usize]| ix.iter().map(pos).collect::<Vec<_>>().join(";");
        let url = format!(
            "{}/table/v1/{}/{}?sources={}&destinations={}&annotations=distance,duration",
            self.base,
            self.profile,
            coords.join(";"),
            list(sources),
            list(targets)
        );
        let a = self.client.get(&url).map_err(BlockError::Fatal)?;
        let t: Option<Table> = serde_json::from_str(&a.body).ok();
        if a.status != 200 {
            return Err(refusal(&self.base, a.status, &a.body, t));
        }
        let malformed = |reason: String| {
            BlockError::Fatal(EngineError::Malformed {
                url: self.base.clone(),
                reason,
            })
        };
        let t = t.ok_or_else(|| {
            malformed(format!(
                "not an OSRM table answer: {}",
                http::message_of(&a.body)
            ))
        })?;
        if t.code != "Ok" {
            return Err(refusal(&self.base, a.status, &a.body, Some(t)));
        }
        let (Some(dur), Some(dist)) = (t.durations, t.distances) else {
            return Err(malformed(
                "the table lacks durations or distances".to_string(),
            ));
        };
        if dur.len() != dist.len() || dur.iter().zip(&dist).any(|(a, b)| a.len() != b.len()) {
            return Err(malformed(
                "durations and distances have different shapes".to_string(),
            ));
        }
        Ok(dur
            .iter()
            .zip(&dist)
            .map(|(dr, kr)| {
                dr.iter()
                    .zip(kr)
                    .map(|(d, k)| match (d, k) {
                        (Some(secs), Some(m)) => Some(Cell {
                            km: m / 1000.0,
                            secs: *secs,
                        }),
                        _ => None,
                    })
                    .collect()
            })
            .collect())
    }
}

/// An OSRM error answer (`{"code": "TooBig", "message": ..}`) as a block error.
fn refusal(base: &str, status: u16, body: &str, t: Option<Table>) -> BlockError {
    let (code, message) = match t {
        Some(t) => {
            let m = t.message.unwrap_or_else(|| t.code.clone());
            (t.code, m)
        }
        None => (String::new(), http::message_of(body)),
    };
    match code.as_str() {
        "TooBig" => BlockError::TooBig {
            limit: None,
            message,
        },
        "NoSegment" | "NoRoute" | "NoTable" => BlockError::Unroutable { message },
        "" => BlockError::Fatal(EngineError::Status {
            url: base.to_string(),
            status,
            message,
        }),
        _ => BlockError::Fatal(EngineError::Status {
            url: base.to_string(),
            status,
            message: format!("{message} (OSRM code {code})"),
        }),
    }
}
