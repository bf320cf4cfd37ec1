//! OpenStreetMap data: the index of charging stations and places built from
//! an `.osm.pbf` extract, enrichment of a trip from it, and place search.
//!
//! - `frame`: a bounded check of the extract's blob framing.
//! - [`tags`]: charging-station tags (power units, plug types, power classes).
//! - [`categories`]: the place categories (`assets/osm-categories.toml`).
//! - [`read`]: the extract → station and place records (parallel passes).
//! - [`index`]: the SQLite index file (R*Tree for positions).
//! - [`enrich`]: category events → candidates, nearby stations → `[[station]]`.
//! - [`search`]: place search by name and address.
//!
//! Network and file lookups happen here, before `instance::compile`.

pub mod categories;
pub mod enrich;
pub mod frame;
pub mod index;
pub mod read;
pub mod search;
pub mod tags;

use std::fmt;
use std::path::Path;

use crate::model::Coord;

pub use categories::{Categories, CategoryError};
pub use index::Index;

/// Reads `extract` and writes its index to `out`; returns what was read.
pub fn build_index(
    extract: &Path,
    categories: &Categories,
    out: &Path,
) -> Result<read::Extract, OsmError> {
    let open = || std::fs::File::open(extract).map(std::io::BufReader::new);
    let x = read::read(open, &categories.matcher())?;
    index::write(&x, categories, &extract.display().to_string(), out)?;
    Ok(x)
}

/// What can go wrong reading an extract or an index.
#[derive(Debug, thiserror::Error)]
pub enum OsmError {
    /// Reading a file failed.
    #[error("{0}")]
    Io(String),
    /// The extract's blob framing is broken or hostile.
    #[error("not a readable .osm.pbf file: {0}")]
    Frame(#[from] frame::FrameError),
    /// The PBF reader refused the data.
    #[error("not a readable .osm.pbf file: {0}")]
    Pbf(String),
    /// The index file is missing, not an evplan index, or damaged.
    #[error("{0}")]
    Index(String),
    /// The category table is bad.
    #[error(transparent)]
    Categories(#[from] CategoryError),
}

impl From<rusqlite::Error> for OsmError {
    fn from(e: rusqlite::Error) -> Self {
        OsmError::Index(e.to_string())
    }
}

/// A node or a way of OpenStreetMap.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct OsmRef {
    /// Node or way.
    pub kind: OsmKind,
    /// The OSM id.
    pub id: i64,
}

/// The OSM element types the index keeps.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum OsmKind {
    /// A node.
    Node,
    /// A way (placed at the mean of its nodes).
    Way,
}

impl OsmRef {
    /// A node.
    pub fn node(id: i64) -> OsmRef {
        OsmRef {
            kind: OsmKind::Node,
            id,
        }
    }

    /// A way.
    pub fn way(id: i64) -> OsmRef {
        OsmRef {
            kind: OsmKind::Way,
            id,
        }
    }

    /// Parses `node/123` or `way/45`.
    pub fn parse(text: &str) -> Option<OsmRef> {
        let (kind, id) = text.split_once('/')?;
        let id = id.parse().ok()?;
        match kind {
            "node" => Some(OsmRef::node(id)),
            "way" => Some(OsmRef::way(id)),
            _ => None,
        }
    }

    /// The provenance written into a trip: `osm:node/123`.
    pub fn source(&self) -> String {
        format!("osm:{self}")
    }
}

impl fmt::Display for OsmRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.kind {
            OsmKind::Node => write!(f, "node/{}", self.id),
            OsmKind::Way => write!(f, "way/{}", self.id),
        }
    }
}

/// One power class of a charging site.
#[derive(Debug, Clone, PartialEq)]
pub struct StationRec {
    /// The site.
    pub osm: OsmRef,
    /// Which class of a site with several (0 = the most powerful); `None` for one.
    pub class: Option<u32>,
    /// `name`.
    pub name: Option<String>,
    /// `operator`.
    pub operator: Option<String>,
    /// Position.
    pub coord: Coord,
    /// Power per point, kW.
    pub power_kw: f64,
    /// evplan plug names.
    pub plugs: Vec<String>,
    /// Number of points.
    pub points: u32,
    /// `access`, as tagged.
    pub access: Option<String>,
}

/// One place of a category.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaceRec {
    /// The node or way.
    pub osm: OsmRef,
    /// Category name.
    pub category: String,
    /// `name`.
    pub name: Option<String>,
    /// One-line address from `addr:*` (may be empty).
    pub address: String,
    /// Position.
    pub coord: Coord,
}
