//! The index file: SQLite with R*Tree tables for positions.
//!
//! Tables: `meta(key, value)` (`format`, `source`, `categories` as TOML,
//! counts), `station` (one row per power class: `osm`, `class`, `name`,
//! `operator`, `lat`, `lon`, `power_kw`, `plugs` comma-separated, `points`,
//! `access`), `place` (`osm`, `category`, `name`, `address`, `lat`, `lon`,
//! `search` = lower-cased name and address), and the R*Trees `station_box`
//! and `place_box` over (lat, lon). It is written to a temporary file in the
//! target folder and renamed into place, so a failed build leaves any
//! previous index untouched.

use std::path::{Path, PathBuf};

use rusqlite::{Connection, OpenFlags, params};

use super::read::Extract;
use super::{Categories, OsmError, OsmRef, PlaceRec, StationRec};
use crate::model::Coord;
use crate::travel::haversine_km;

/// The `format` value in `meta` that this build reads and writes.
pub const FORMAT: &str = "evplan-osm-index 1";

/// The default file name in the data folder.
pub const FILE_NAME: &str = "osm-index.sqlite";

const SCHEMA: &str = "
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE station(id INTEGER PRIMARY KEY, osm TEXT NOT NULL, class INTEGER,
  name TEXT, operator TEXT, lat REAL NOT NULL, lon REAL NOT NULL, power_kw REAL NOT NULL,
  plugs TEXT NOT NULL, points INTEGER NOT NULL, access TEXT);
CREATE VIRTUAL TABLE station_box USING rtree(id, min_lat, max_lat, min_lon, max_lon);
CREATE TABLE place(id INTEGER PRIMARY KEY, osm TEXT NOT NULL, category TEXT NOT NULL,
  name TEXT, address TEXT NOT NULL, lat REAL NOT NULL, lon REAL NOT NULL, search TEXT NOT NULL);
CREATE VIRTUAL TABLE place_box USING rtree(id, min_lat, max_lat, min_lon, max_lon);
CREATE INDEX place_category ON place(category);
";

/// Writes the index of `extract` to `out` (atomically: temporary file, then rename).
pub fn write(
    extract: &Extract,
    categories: &Categories,
    source: &str,
    out: &Path,
) -> Result<(), OsmError> {
    let dir = out.parent().filter(|d| !d.as_os_str().is_empty());
    if let Some(dir) = dir {
        std::fs::create_dir_all(dir)
            .map_err(|e| OsmError::Io(format!("{}: {e}", dir.display())))?;
    }
    let tmp = temp_path(out);
    let _ = std::fs::remove_file(&tmp);
    let result = fill(&tmp, extract, categories, source);
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, out).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        OsmError::Io(format!("{}: {e}", out.display()))
    })
}

fn temp_path(out: &Path) -> PathBuf {
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned());
    let name = format!(".{}.tmp-{}", name.unwrap_or_default(), std::process::id());
    out.with_file_name(name)
}

fn fill(tmp: &Path, x: &Extract, categories: &Categories, source: &str) -> Result<(), OsmError> {
    let mut db = Connection::open(tmp)?;
    db.execute_batch(SCHEMA)?;
    let t = db.transaction()?;
    {
        let mut meta = t.prepare("INSERT INTO meta VALUES (?1, ?2)")?;
        meta.execute(params!["format", FORMAT])?;
        meta.execute(params!["source", source])?;
        meta.execute(params!["categories", categories.to_toml()])?;
        meta.execute(params!["stations", x.stations.len().to_string()])?;
        meta.execute(params!["places", x.places.len().to_string()])?;
        let mut st =
            t.prepare("INSERT INTO station VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")?;
        let mut st_box = t.prepare("INSERT INTO station_box VALUES (?1, ?2, ?2, ?3, ?3)")?;
        for (i, s) in x.stations.iter().enumerate() {
            let id = i as i64 + 1;
            st.execute(params![
                id,
                s.osm.to_string(),
                s.class,
                s.name,
                s.operator,
                s.coord.lat,
                s.coord.lon,
                s.power_kw,
                s.plugs.join(","),
                s.points,
                s.access
            ])?;
            st_box.execute(params![id, s.coord.lat, s.coord.lon])?;
        }
        let mut pl = t.prepare("INSERT INTO place VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")?;
        let mut pl_box = t.prepare("INSERT INTO place_box VALUES (?1, ?2, ?2, ?3, ?3)")?;
        for (i, p) in x.places.iter().enumerate() {
            let id = i as i64 + 1;
            let search = search_text(p.name.as_deref(), &p.address);
            pl.execute(params![
                id,
                p.osm.to_string(),
                p.category,
                p.name,
                p.address,
                p.coord.lat,
                p.coord.lon,
                search
            ])?;
            pl_box.execute(params![id, p.coord.lat, p.coord.lon])?;
        }
    }
    t.commit()?;
    db.execute_batch("VACUUM")?;
    Ok(())
}

/// The lower-cased text that place search matches against.
pub fn search_text(name: Option<&str>, address: &str) -> String {
    format!("{} {}", name.unwrap_or(""), address).to_lowercase()
}

/// An open index, read only.
pub struct Index {
    db: Connection,
    path: PathBuf,
    categories: Categories,
}

impl Index {
    /// Opens the index at `path`; a missing file or one that is not an
    /// evplan index is an error naming the path.
    pub fn open(path: &Path) -> Result<Index, OsmError> {
        let name = path.display();
        if !path.is_file() {
            return Err(OsmError::Index(format!(
                "{name}: no such index (build one with `evplan osm index EXTRACT.osm.pbf`)"
            )));
        }
        let bad = |e: &dyn std::fmt::Display| {
            OsmError::Index(format!("{name}: not an evplan OSM index ({e})"))
        };
        let db = Connection::open_with_flags(path, OpenFlags::SQLITE_OPEN_READ_ONLY)
            .map_err(|e| bad(&e))?;
        let meta = |key: &str| -> Result<String, OsmError> {
            db.query_row("SELECT value FROM meta WHERE key = ?1", [key], |r| r.get(0))
                .map_err(|e| bad(&e))
        };
        let format = meta("format")?;
        if format != FORMAT {
            return Err(bad(&format!(
                "format \"{format}\", this evplan reads \"{FORMAT}\""
            )));
        }
        let categories = Categories::parse(&meta("categories")?, &name.to_string())?;
        Ok(Index {
            db,
            path: path.to_path_buf(),
            categories,
        })
    }

    /// Where the index is.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The categories the index was built with.
    pub fn categories(&self) -> &Categories {
        &self.categories
    }

    /// Stations within `radius_m` of `at`, nearest first (ties by OSM id, class).
    pub fn stations_near(
        &self,
        at: Coord,
        radius_m: f64,
    ) -> Result<Vec<(StationRec, f64)>, OsmError> {
        let [a, b, c, d] = bbox(at, radius_m);
        let mut q = self.db.prepare(
            "SELECT s.osm, s.class, s.name, s.operator, s.lat, s.lon, s.power_kw, s.plugs,
                    s.points, s.access
             FROM station_box b JOIN station s ON s.id = b.id
             WHERE b.max_lat >= ?1 AND b.min_lat <= ?2 AND b.max_lon >= ?3 AND b.min_lon <= ?4",
        )?;
        let rows = q.query_map(params![a, b, c, d], |r| {
            Ok((
                r.get::<_, String>(0)?,
                StationRec {
                    osm: OsmRef::node(0),
                    class: r.get(1)?,
                    name: r.get(2)?,
                    operator: r.get(3)?,
                    coord: Coord {
                        lat: r.get(4)?,
                        lon: r.get(5)?,
                    },
                    power_kw: r.get(6)?,
                    plugs: split_plugs(&r.get::<_, String>(7)?),
                    points: r.get(8)?,
                    access: r.get(9)?,
                },
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (osm, mut s) = row?;
            s.osm = self.osm_ref(&osm)?;
            let m = haversine_km(at, s.coord) * 1000.0;
            if m <= radius_m {
                out.push((s, m));
            }
        }
        out.sort_by(|x, y| {
            x.1.total_cmp(&y.1)
                .then(x.0.osm.cmp(&y.0.osm))
                .then(x.0.class.cmp(&y.0.class))
        });
        Ok(out)
    }

    /// Places of `category` within `radius_m` of `at`, nearest first (ties by OSM id).
    pub fn places_near(
        &self,
        category: &str,
        at: Coord,
        radius_m: f64,
    ) -> Result<Vec<(PlaceRec, f64)>, OsmError> {
        let [a, b, c, d] = bbox(at, radius_m);
        let sql = "SELECT p.osm, p.category, p.name, p.address, p.lat, p.lon
             FROM place_box b JOIN place p ON p.id = b.id
             WHERE b.max_lat >= ?1 AND b.min_lat <= ?2 AND b.max_lon >= ?3 AND b.min_lon <= ?4
               AND p.category = ?5";
        let mut out = Vec::new();
        for p in self.places(sql, params![a, b, c, d, category])? {
            let m = haversine_km(at, p.coord) * 1000.0;
            if m <= radius_m {
                out.push((p, m));
            }
        }
        out.sort_by(|x, y| x.1.total_cmp(&y.1).then(x.0.osm.cmp(&y.0.osm)));
        Ok(out)
    }

    /// Named places whose name or address contains `needle` (lower case).
    pub fn places_containing(&self, needle: &str) -> Result<Vec<PlaceRec>, OsmError> {
        let sql = "SELECT osm, category, name, address, lat, lon FROM place
             WHERE name IS NOT NULL AND instr(search, ?1) > 0";
        self.places(sql, params![needle])
    }

    fn places(&self, sql: &str, args: impl rusqlite::Params) -> Result<Vec<PlaceRec>, OsmError> {
        let mut q = self.db.prepare(sql)?;
        let rows = q.query_map(args, |r| {
            Ok((
                r.get::<_, String>(0)?,
                PlaceRec {
                    osm: OsmRef::node(0),
                    category: r.get(1)?,
                    name: r.get(2)?,
                    address: r.get(3)?,
                    coord: Coord {
                        lat: r.get(4)?,
                        lon: r.get(5)?,
                    },
                },
            ))
        })?;
        let mut out = Vec::new();
        for row in rows {
            let (osm, mut p) = row?;
            p.osm = self.osm_ref(&osm)?;
            out.push(p);
        }
        Ok(out)
    }

    fn osm_ref(&self, text: &str) -> Result<OsmRef, OsmError> {
        OsmRef::parse(text).ok_or_else(|| {
            OsmError::Index(format!(
                "{}: damaged (osm id \"{text}\")",
                self.path.display()
            ))
        })
    }
}

fn split_plugs(text: &str) -> Vec<String> {
    text.split(',')
        .filter(|s| !s.is_empty())
        .map(str::to_string)
        .collect()
}

/// [min_lat, max_lat, min_lon, max_lon] of a circle, a little generous.
fn bbox(at: Coord, radius_m: f64) -> [f64; 4] {
    let dlat = radius_m / 111_000.0 + 1e-4;
    let cos = at.lat.to_radians().cos().max(0.01);
    let dlon = (dlat / cos).min(360.0);
    [at.lat - dlat, at.lat + dlat, at.lon - dlon, at.lon + dlon]
}
