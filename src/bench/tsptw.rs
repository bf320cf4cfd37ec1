//! The public TSPTW benchmarks (`../shared/benchmarks/tsptw`, LKH-3's
//! `.tsptw` format) read as evplan trips.
//!
//! A TSPTW instance becomes a trip with one day: the depot is the start and
//! end place, every customer a flexible event of duration 0 whose window is
//! the customer's window, an explicit travel matrix with time = distance
//! (the matrix entry, read as km and as minutes), an unlimited range, no
//! stations and the weights distance = 1, time = charge = ε = 0. Time 0 of
//! the instance is [`EPOCH`]; the depot's latest time is the end's deadline.
//! evplan's driven distance on such a trip is the closed tour's length, the
//! benchmark's objective (waiting is free, arrival by the latest time).

pub mod peer;

use std::path::{Path, PathBuf};

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};

use crate::model::{
    Coord, End, Event, EventKind, FORMAT, Location, Place, Preferences, Site, Start, Travel,
    TravelMatrix, Trip, Vehicle,
};

/// Time 0 of every instance: 2026-01-05 00:00 (a Monday).
pub const EPOCH: NaiveDateTime = match NaiveDate::from_ymd_opt(2026, 1, 5) {
    Some(d) => match d.and_hms_opt(0, 0, 0) {
        Some(t) => t,
        None => NaiveDateTime::MIN,
    },
    None => NaiveDateTime::MIN,
};

/// The id of the depot place in the trip.
pub const DEPOT_ID: &str = "depot";

/// Range of the benchmark's car, km: the most the trip validation allows, far above any tour
/// length of the four sets (the longest best-known tour is 20,104).
const UNLIMITED_KM: f64 = 100_000.0;

/// Why an instance or the best-known table could not be read.
#[derive(Debug, thiserror::Error)]
pub enum TsptwError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The text is not a valid instance.
    #[error("{file}: {message}")]
    Format {
        /// The file (or instance) name.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// One TSPTW instance: a full travel matrix and a window per node.
#[derive(Debug, Clone, PartialEq)]
pub struct Tsptw {
    /// The instance name (`NAME :`), e.g. `n20w20.001`.
    pub name: String,
    /// `matrix[i][j]`: travel time = distance from node i to node j (node 0 is the depot).
    pub matrix: Vec<Vec<f64>>,
    /// `(earliest, latest)` per node; the depot's latest is the return deadline.
    pub windows: Vec<(f64, f64)>,
}

/// One row of `best_known.csv`.
#[derive(Debug, Clone, PartialEq)]
pub struct BestKnown {
    /// The set: `dumas`, `gendreau`, `ohlmann_thomas`, `dasilva_urrutia`.
    pub set: String,
    /// The instance name.
    pub instance: String,
    /// Nodes including the depot.
    pub nodes: usize,
    /// The best known tour length.
    pub best_known: f64,
    /// Whether it is proven optimal (`yes` in the table).
    pub proven: bool,
}

/// The event id of customer node `i` (0-based node index, `i ≥ 1`): `c<i+1>`,
/// the node's number in the file.
pub fn customer_id(i: usize) -> String {
    format!("c{}", i + 1)
}

/// The node index of an event id made by [`customer_id`].
pub fn node_of(id: &str) -> Option<usize> {
    id.strip_prefix('c')?
        .parse::<usize>()
        .ok()
        .filter(|&k| k >= 2)
        .map(|k| k - 1)
}

impl Tsptw {
    /// Number of nodes, the depot included.
    pub fn nodes(&self) -> usize {
        self.windows.len()
    }

    /// Reads an instance file.
    pub fn read(path: &Path) -> Result<Tsptw, TsptwError> {
        let text = std::fs::read_to_string(path).map_err(|source| TsptwError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Tsptw::parse(&text, &path.display().to_string())
    }

    /// Parses the text of an instance; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Tsptw, TsptwError> {
        let bad = |message: String| TsptwError::Format {
            file: file.to_string(),
            message,
        };
        let mut name = String::new();
        let mut dim = None;
        let mut lines = text.lines();
        // Header lines up to the matrix.
        for line in lines.by_ref() {
            let line = line.trim();
            if line.starts_with("EDGE_WEIGHT_SECTION") {
                break;
            }
            if let Some((key, value)) = line.split_once(':') {
                match key.trim() {
                    "NAME" => name = value.trim().to_string(),
                    "DIMENSION" => {
                        dim = Some(
                            value
                                .trim()
                                .parse::<usize>()
                                .map_err(|_| bad(format!("bad DIMENSION {value:?}")))?,
                        )
                    }
                    "EDGE_WEIGHT_FORMAT" if value.trim() != "FULL_MATRIX" => {
                        return Err(bad(format!(
                            "EDGE_WEIGHT_FORMAT {} is not FULL_MATRIX",
                            value.trim()
                        )));
                    }
                    _ => {}
                }
            }
        }
        let n = dim
            .filter(|&n| n >= 2)
            .ok_or_else(|| bad("no DIMENSION ≥ 2 before EDGE_WEIGHT_SECTION".into()))?;
        let rest: Vec<&str> = lines.collect();
        let tw_at = rest
            .iter()
            .position(|l| l.trim().starts_with("TIME_WINDOW_SECTION"))
            .ok_or_else(|| bad("no TIME_WINDOW_SECTION".into()))?;
        let numbers = |ls: &[&str]| -> Result<Vec<f64>, TsptwError> {
            ls.iter()
                .flat_map(|l| l.split_whitespace())
                .map(|t| {
                    t.parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                        .ok_or_else(|| bad(format!("not a number: {t:?}")))
                })
                .collect()
        };
        let entries = numbers(&rest[..tw_at])?;
        if entries.len() != n * n {
            return Err(bad(format!(
                "{} matrix entries for DIMENSION {n} (want {})",
                entries.len(),
                n * n
            )));
        }
        if let Some(v) = entries.iter().find(|&&v| v < 0.0) {
            return Err(bad(format!("negative travel time {v}")));
        }
        let matrix: Vec<Vec<f64>> = entries.chunks(n).map(<[f64]>::to_vec).collect();
        let tw_end = rest[tw_at + 1..]
            .iter()
            .position(|l| {
                let l = l.trim();
                l.starts_with("DEPOT_SECTION") || l.starts_with("EOF")
            })
            .map_or(rest.len(), |k| tw_at + 1 + k);
        let tw = numbers(&rest[tw_at + 1..tw_end])?;
        if tw.len() != 3 * n {
            return Err(bad(format!(
                "{} time-window numbers for {n} nodes (want {})",
                tw.len(),
                3 * n
            )));
        }
        let mut windows = vec![(0.0, 0.0); n];
        let mut seen = vec![false; n];
        for row in tw.chunks(3) {
            let node = row[0] as usize;
            if row[0].fract() != 0.0 || node < 1 || node > n || seen[node - 1] {
                return Err(bad(format!(
                    "bad or repeated node id {} in TIME_WINDOW_SECTION",
                    row[0]
                )));
            }
            if row[1] > row[2] || row[1] < 0.0 {
                return Err(bad(format!(
                    "node {node}: window [{}, {}] is empty or negative",
                    row[1], row[2]
                )));
            }
            seen[node - 1] = true;
            windows[node - 1] = (row[1], row[2]);
        }
        if name.is_empty() {
            name = file.to_string();
        }
        Ok(Tsptw {
            name,
            matrix,
            windows,
        })
    }

    /// The closed tour's length for a visit order of customer node indices
    /// (the depot, node 0, is added at both ends).
    pub fn tour_length(&self, customers: &[usize]) -> f64 {
        let mut at = 0;
        let mut sum = 0.0;
        for &c in customers.iter().chain(std::iter::once(&0)) {
            sum += self.matrix[at][c];
            at = c;
        }
        sum
    }

    /// The instance as an evplan trip (see the module docs).
    pub fn to_trip(&self) -> Trip {
        let minute = |m: f64| EPOCH + TimeDelta::milliseconds((m * 60_000.0).round() as i64);
        let origin = Coord { lat: 0.0, lon: 0.0 };
        let events = (1..self.nodes())
            .map(|i| {
                let (a, b) = self.windows[i];
                Event {
                    id: customer_id(i),
                    name: format!("customer {}", i + 1),
                    kind: EventKind::Flexible {
                        duration: TimeDelta::zero(),
                        earliest: Some(minute(a)),
                        latest: Some(minute(b)),
                        location: Location::Site(Site::Coord(origin)),
                    },
                }
            })
            .collect();
        let ids = std::iter::once(DEPOT_ID.to_string())
            .chain((1..self.nodes()).map(customer_id))
            .collect();
        Trip {
            format: FORMAT,
            name: self.name.clone(),
            vehicle: Vehicle {
                range_km: UNLIMITED_KM,
                max_range_km: UNLIMITED_KM,
                reserve_km: 0.0,
                consumption_kwh_per_100km: 15.0,
                max_dc_kw: 50.0,
                max_ac_kw: 11.0,
                plugs: vec!["CCS".to_string()],
                consumption_factor: 1.0,
                curves: Default::default(),
                preset: None,
            },
            preferences: Preferences {
                distance: 1.0,
                time: 0.0,
                charge: 0.0,
                epsilon: 0.0,
                ..Preferences::default()
            },
            places: vec![Place {
                id: DEPOT_ID.to_string(),
                name: "Depot".to_string(),
                coord: origin,
                charger: None,
            }],
            start: Start {
                place: DEPOT_ID.to_string(),
                at: minute(self.windows[0].0),
            },
            end: Some(End {
                place: None,
                latest: Some(minute(self.windows[0].1)),
            }),
            events,
            stations: Vec::new(),
            travel: Some(Travel::Matrix(TravelMatrix {
                ids,
                distance_km: self.matrix.clone(),
                duration_min: self.matrix.clone(),
            })),
        }
    }
}

/// Reads `best_known.csv` (columns `set, instance, nodes_incl_depot,
/// best_known, best_known_source, proven_optimal, ...`).
pub fn read_best_known(path: &Path) -> Result<Vec<BestKnown>, TsptwError> {
    let text = std::fs::read_to_string(path).map_err(|source| TsptwError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let file = path.display().to_string();
    let mut out = Vec::new();
    for (k, line) in text.lines().enumerate().skip(1) {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split(',').collect();
        let bad = |what: &str| TsptwError::Format {
            file: file.clone(),
            message: format!("line {}: {what}", k + 1),
        };
        if f.len() < 6 {
            return Err(bad("fewer than 6 columns"));
        }
        out.push(BestKnown {
            set: f[0].to_string(),
            instance: f[1].to_string(),
            nodes: f[2]
                .parse()
                .map_err(|_| bad("nodes_incl_depot is not a number"))?,
            best_known: f[3]
                .parse()
                .map_err(|_| bad("best_known is not a number"))?,
            proven: f[5].trim() == "yes",
        });
    }
    Ok(out)
}

/// The instance files of one set folder (`DIR/<set>/*.tsptw`), sorted by name.
pub fn instance_files(dir: &Path, set: &str) -> Result<Vec<PathBuf>, TsptwError> {
    let folder = dir.join(set);
    let read = std::fs::read_dir(&folder).map_err(|source| TsptwError::Io {
        path: folder.clone(),
        source,
    })?;
    let mut files: Vec<PathBuf> = read
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "tsptw"))
        .collect();
    files.sort();
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TINY: &str = "NAME : tiny\nTYPE : TSPTW\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EXPLICIT\n\
        EDGE_WEIGHT_FORMAT : FULL_MATRIX\nEDGE_WEIGHT_SECTION\n0 2 5\n2 0 4\n5 4 0\n\
        TIME_WINDOW_SECTION\n1 0 100\n2 0 10\n3 3 20\nDEPOT_SECTION\n1\n-1\nEOF\n";

    #[test]
    fn parses_a_tiny_instance() {
        let t = Tsptw::parse(TINY, "tiny").expect("parses");
        assert_eq!(t.name, "tiny");
        assert_eq!(t.nodes(), 3);
        assert_eq!(t.matrix[1][2], 4.0);
        assert_eq!(t.windows[2], (3.0, 20.0));
        assert_eq!(t.tour_length(&[1, 2]), 11.0);
        assert_eq!(node_of(&customer_id(2)), Some(2));
        assert_eq!(node_of("depot"), None);
    }

    #[test]
    fn rejects_a_short_matrix() {
        let text = TINY.replace("5 4 0\n", "5 4\n");
        assert!(Tsptw::parse(&text, "tiny").is_err());
    }

    #[test]
    fn the_trip_is_valid() {
        let trip = Tsptw::parse(TINY, "tiny").expect("parses").to_trip();
        let errors: Vec<_> = crate::model::validate::validate(&trip)
            .into_iter()
            .filter(|i| i.is_error())
            .collect();
        assert!(errors.is_empty(), "{errors:?}");
        assert_eq!(trip.events.len(), 2);
    }
}
