//! One trait for routing engines and the driver that fetches a whole
//! matrix through it: blocks within the engine's limit, re-chunked when the
//! engine names a smaller one, a failing block bisected down to the pair
//! that has no route (docs/data.md, "Routing engines").

use std::collections::VecDeque;

use thiserror::Error;

use crate::model::Coord;

/// One answer of a routing engine: road km and driving seconds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Road distance, km.
    pub km: f64,
    /// Driving time, seconds.
    pub secs: f64,
}

/// Why a matrix could not be fetched. Every message names the URL.
#[derive(Debug, Error)]
pub enum EngineError {
    /// No TCP connection (refused, unknown host, reset), after the retries.
    #[error(
        "cannot reach the routing engine at {url}: {reason} (is it running? tried {attempts} times)"
    )]
    Connect {
        /// The request URL.
        url: String,
        /// What the network layer said.
        reason: String,
        /// How many times it was tried.
        attempts: u32,
    },
    /// No complete answer within the timeout, after the retries.
    #[error("the routing engine at {url} did not answer within {secs} s (tried {attempts} times)")]
    Timeout {
        /// The request URL.
        url: String,
        /// The timeout of one request.
        secs: f64,
        /// How many times it was tried.
        attempts: u32,
    },
    /// An HTTP error status.
    #[error("the routing engine at {url} answered HTTP {status}: {message}")]
    Status {
        /// The request URL.
        url: String,
        /// The HTTP status code.
        status: u16,
        /// The engine's own message (or the start of the body).
        message: String,
    },
    /// An answer that is not the JSON the engine documents.
    #[error("the routing engine at {url} sent a malformed answer: {reason}")]
    Malformed {
        /// The request URL.
        url: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A pair of locations with no route between them.
    #[error("the routing engine at {url} finds no route from `{from}` to `{to}`: {message}")]
    NoRoute {
        /// The request URL.
        url: String,
        /// Location id the route starts at.
        from: String,
        /// Location id the route ends at.
        to: String,
        /// The engine's message.
        message: String,
    },
    /// The engine refuses even the smallest request for its size.
    #[error("the routing engine at {url} refuses even a 1×1 matrix as too large: {message}")]
    TooSmallLimit {
        /// The request URL.
        url: String,
        /// The engine's message.
        message: String,
    },
}

/// How one block request failed.
#[derive(Debug)]
pub enum BlockError {
    /// The request was too large; the engine's limit in pairs if it named one.
    TooBig {
        /// Pairs per request the engine allows, if its message said.
        limit: Option<usize>,
        /// The engine's message.
        message: String,
    },
    /// Some pair of the block has no route (the engine did not say which).
    Unroutable {
        /// The engine's message.
        message: String,
    },
    /// Anything else: the fetch stops.
    Fatal(EngineError),
}

/// A routing engine that answers asymmetric distance/duration tables.
pub trait Engine {
    /// The URL that messages name (the server's base address).
    fn url(&self) -> &str;
    /// A tag of the engine's data version for the cache key (`Ok("")` when
    /// the engine has none); an error when the server cannot be asked.
    fn data_version(&self) -> Result<String, EngineError>;
    /// The most source × target pairs one request may hold, as configured
    /// by default (a 400 answer can lower it).
    fn max_pairs(&self) -> usize;
    /// The table from each of `sources` to each of `targets` (indices into
    /// `points`): `rows[s][t]`, `None` where the engine finds no route.
    fn table(
        &self,
        points: &[Coord],
        sources: &[usize],
        targets: &[usize],
    ) -> Result<Vec<Vec<Option<Cell>>>, BlockError>;
}

/// One request's worth: sources × targets (indices into the points).
#[derive(Debug, Clone)]
struct Block {
    sources: Vec<usize>,
    targets: Vec<usize>,
}

impl Block {
    fn pairs(&self) -> usize {
        self.sources.len() * self.targets.len()
    }

    /// Two halves (by sources when there are several, else by targets).
    fn halves(mut self) -> (Block, Block) {
        if self.sources.len() > 1 {
            let tail = self.sources.split_off(self.sources.len() / 2);
            let b = Block {
                sources: tail,
                targets: self.targets.clone(),
            };
            (self, b)
        } else {
            let tail = self.targets.split_off(self.targets.len() / 2);
            let b = Block {
                sources: self.sources.clone(),
                targets: tail,
            };
            (self, b)
        }
    }

    /// Pieces of at most `limit` pairs: whole target lists where they fit.
    fn split(self, limit: usize) -> Vec<Block> {
        let limit = limit.max(1);
        if self.pairs() <= limit {
            return vec![self];
        }
        let tw = self.targets.len().min(limit);
        let sh = (limit / tw).max(1);
        let mut out = Vec::new();
        for s in self.sources.chunks(sh) {
            for t in self.targets.chunks(tw) {
                out.push(Block {
                    sources: s.to_vec(),
                    targets: t.to_vec(),
                });
            }
        }
        out
    }
}

/// What a fetch produced: every asked pair `(from, to, cell)`, and the
/// number of requests it took.
#[derive(Debug, Default)]
pub struct Fetched {
    /// Answers, one per asked pair (`from != to`).
    pub cells: Vec<(usize, usize, Cell)>,
    /// Requests sent (including re-chunked and bisected ones).
    pub requests: usize,
}

/// Fetches every pair of `groups` (each a sources × targets block) from
/// `engine`. `names[i]` names point i in errors. On error, `partial` keeps
/// the pairs answered before it (so they can be cached); the matrix itself
/// is never returned half-filled.
pub fn fetch(
    engine: &dyn Engine,
    points: &[Coord],
    names: &[String],
    groups: Vec<(Vec<usize>, Vec<usize>)>,
    partial: &mut Fetched,
) -> Result<(), EngineError> {
    let mut limit = engine.max_pairs().max(1);
    let mut queue: VecDeque<Block> = groups
        .into_iter()
        .filter(|(s, t)| !s.is_empty() && !t.is_empty())
        .map(|(sources, targets)| Block { sources, targets })
        .collect();
    while let Some(block) = queue.pop_front() {
        if block.pairs() > limit {
            for b in block.split(limit).into_iter().rev() {
                queue.push_front(b);
            }
            continue;
        }
        if block.pairs() == 1 && block.sources[0] == block.targets[0] {
            continue; // the diagonal is 0 by definition
        }
        partial.requests += 1;
        match engine.table(points, &block.sources, &block.targets) {
            Ok(rows) => {
                check_shape(engine.url(), &block, &rows)?;
                for (si, row) in block.sources.iter().zip(&rows) {
                    for (ti, cell) in block.targets.iter().zip(row) {
                        if si == ti {
                            continue;
                        }
                        match cell {
                            Some(c) => partial.cells.push((*si, *ti, *c)),
                            None => {
                                return Err(EngineError::NoRoute {
                                    url: engine.url().to_string(),
                                    from: names[*si].clone(),
                                    to: names[*ti].clone(),
                                    message: "the table has no entry for this pair".to_string(),
                                });
                            }
                        }
                    }
                }
            }
            Err(BlockError::TooBig {
                limit: named,
                message,
            }) => {
                let smaller = match named {
                    Some(n) if n < block.pairs() => n,
                    _ => block.pairs() / 2,
                };
                if smaller == 0 {
                    return Err(EngineError::TooSmallLimit {
                        url: engine.url().to_string(),
                        message,
                    });
                }
                limit = smaller;
                queue.push_front(block);
            }
            Err(BlockError::Unroutable { message }) => {
                if block.pairs() == 1 {
                    return Err(EngineError::NoRoute {
                        url: engine.url().to_string(),
                        from: names[block.sources[0]].clone(),
                        to: names[block.targets[0]].clone(),
                        message,
                    });
                }
                let (a, b) = block.halves();
                queue.push_front(b);
                queue.push_front(a);
            }
            Err(BlockError::Fatal(e)) => return Err(e),
        }
    }
    Ok(())
}

/// Rows and columns as asked, or a malformed-answer error.
fn check_shape(url: &str, block: &Block, rows: &[Vec<Option<Cell>>]) -> Result<(), EngineError> {
    let bad =
        rows.len() != block.sources.len() || rows.iter().any(|r| r.len() != block.targets.len());
    let invalid = rows
        .iter()
        .flatten()
        .flatten()
        .any(|c| !(c.km.is_finite() && c.km >= 0.0 && c.secs.is_finite() && c.secs >= 0.0));
    if bad {
        return Err(EngineError::Malformed {
            url: url.to_string(),
            reason: format!(
                "asked for {} × {} entries, the table has another shape",
                block.sources.len(),
                block.targets.len()
            ),
        });
    }
    if invalid {
        return Err(EngineError::Malformed {
            url: url.to_string(),
            reason: "a distance or time is negative or not a number".to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::Block;

    #[test]
    fn blocks_split_within_the_limit_and_cover_every_pair() {
        let b = Block {
            sources: (0..7).collect(),
            targets: (0..5).collect(),
        };
        for limit in [1, 3, 4, 5, 12, 35, 100] {
            let parts = b.clone().split(limit);
            let mut seen = Vec::new();
            for p in &parts {
                assert!(p.pairs() <= limit, "limit {limit}");
                for &s in &p.sources {
                    for &t in &p.targets {
                        seen.push((s, t));
                    }
                }
            }
            seen.sort();
            assert_eq!(seen.len(), 35, "limit {limit}");
            seen.dedup();
            assert_eq!(seen.len(), 35, "limit {limit}");
        }
    }
}
