//! The on-disk cache of routing-engine answers, one file per source row.
//!
//! Layout under the cache folder (`$EVPLAN_CACHE_DIR`, else the user cache
//! folder's `evplan/routes`): one folder per engine + URL + profile, inside
//! it one folder per data version (Valhalla's `tileset_last_modified`; ""
//! for OSRM), inside that one file per source location. A row file is one
//! line of JSON (`{"from": "lat,lon", "to": {"lat,lon": [km, secs], ..}}`)
//! and a line `fnv1a64 <hex>` of its checksum; a file that does not parse
//! or whose checksum differs is discarded with a note, never trusted.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::engine::Cell;
use crate::model::Coord;

/// The environment variable that overrides the cache folder.
pub const CACHE_ENV: &str = "EVPLAN_CACHE_DIR";

/// The file in a context folder naming the last data version seen.
const VERSION_FILE: &str = "version";

/// The on-disk cache.
#[derive(Debug, Clone)]
pub struct Cache {
    root: PathBuf,
}

/// The cached rows of one engine, URL, profile and data version.
#[derive(Debug, Clone)]
pub struct Shelf {
    dir: PathBuf,
}

#[derive(Serialize, Deserialize)]
struct Row {
    from: String,
    to: BTreeMap<String, (f64, f64)>,
}

/// The key of a coordinate in the cache: 7 decimals (about 1 cm).
pub fn coord_key(c: Coord) -> String {
    format!("{:.7},{:.7}", c.lat, c.lon)
}

/// 64-bit FNV-1a: a hash that is the same on every build (file names, checksums).
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

impl Cache {
    /// The cache in this folder.
    pub fn at(root: impl Into<PathBuf>) -> Cache {
        Cache { root: root.into() }
    }

    /// The cache folder: `$EVPLAN_CACHE_DIR`, else the user cache folder
    /// (`~/.cache/evplan/routes` on Linux); `None` when there is neither.
    pub fn from_env() -> Option<Cache> {
        if let Some(dir) = std::env::var_os(CACHE_ENV).filter(|d| !d.is_empty()) {
            return Some(Cache::at(dir));
        }
        let dirs = directories::ProjectDirs::from("org", "evplan", "evplan")?;
        Some(Cache::at(dirs.cache_dir().join("routes")))
    }

    /// The folder.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// The shelf of this engine, URL and profile for data `version`; with
    /// `None` (the engine could not be asked) the last version seen.
    pub fn shelf(&self, engine: &str, url: &str, profile: &str, version: Option<&str>) -> Shelf {
        let context = format!("{engine}\n{url}\n{profile}");
        let ctx = self
            .root
            .join(format!("{:016x}", fnv1a64(context.as_bytes())));
        let version = match version {
            Some(v) => {
                remember_version(&ctx, v);
                v.to_string()
            }
            None => std::fs::read_to_string(ctx.join(VERSION_FILE)).unwrap_or_default(),
        };
        let tag = if version.is_empty() {
            "none".to_string()
        } else {
            format!("v{:016x}", fnv1a64(version.as_bytes()))
        };
        Shelf { dir: ctx.join(tag) }
    }
}

/// Records the data version last seen; a new one drops the older rows.
fn remember_version(ctx: &Path, version: &str) {
    let file = ctx.join(VERSION_FILE);
    if std::fs::read_to_string(&file).is_ok_and(|old| old == version) {
        return;
    }
    if let Ok(entries) = std::fs::read_dir(ctx) {
        for e in entries.flatten() {
            if e.path().is_dir() {
                let _ = std::fs::remove_dir_all(e.path());
            }
        }
    }
    let _ = std::fs::create_dir_all(ctx);
    let _ = write_atomic(&file, version.as_bytes());
}

impl Shelf {
    /// The folder of this shelf.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, from: &str) -> PathBuf {
        self.dir
            .join(format!("{:016x}.row", fnv1a64(from.as_bytes())))
    }

    /// The cached answers from `from` (a [`coord_key`]), by target key.
    /// A damaged file is deleted and reported in `notes`.
    pub fn row(&self, from: &str, notes: &mut Vec<String>) -> BTreeMap<String, Cell> {
        let path = self.path(from);
        let Ok(text) = std::fs::read_to_string(&path) else {
            return BTreeMap::new();
        };
        match parse_row(&text, from) {
            Ok(to) => to,
            Err(why) => {
                notes.push(format!(
                    "discarded a damaged cache file {} ({why}); its routes are fetched again",
                    path.display()
                ));
                let _ = std::fs::remove_file(&path);
                BTreeMap::new()
            }
        }
    }

    /// Stores the answers from `from` (merged by the caller with the row read).
    pub fn store(&self, from: &str, to: &BTreeMap<String, Cell>) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        let row = Row {
            from: from.to_string(),
            to: to
                .iter()
                .map(|(k, c)| (k.clone(), (c.km, c.secs)))
                .collect(),
        };
        let line = serde_json::to_string(&row).map_err(std::io::Error::other)?;
        let text = format!("{line}\nfnv1a64 {:016x}\n", fnv1a64(line.as_bytes()));
        write_atomic(&self.path(from), text.as_bytes())
    }
}

/// A row file's answers, or why it cannot be trusted.
fn parse_row(text: &str, from: &str) -> Result<BTreeMap<String, Cell>, String> {
    let mut lines = text.lines();
    let (Some(line), Some(sum)) = (lines.next(), lines.next()) else {
        return Err("it is cut short".to_string());
    };
    if sum != format!("fnv1a64 {:016x}", fnv1a64(line.as_bytes())) {
        return Err("its checksum does not match".to_string());
    }
    let row: Row = serde_json::from_str(line).map_err(|e| format!("it is not a row: {e}"))?;
    if row.from != from {
        return Err(format!("it holds the row of {}", row.from));
    }
    let mut out = BTreeMap::new();
    for (k, (km, secs)) in row.to {
        if !(km.is_finite() && km >= 0.0 && secs.is_finite() && secs >= 0.0) {
            return Err(format!("a negative or non-finite entry for {k}"));
        }
        out.insert(k, Cell { km, secs });
    }
    Ok(out)
}

/// Writes a file through a temporary file and a rename.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = path.with_extension(format!("tmp{}", std::process::id()));
    std::fs::write(&tmp, bytes)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_round_trip_and_damage_is_discarded() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let cache = Cache::at(dir.path());
        let shelf = cache.shelf("valhalla", "http://x", "auto", Some("17"));
        let mut to = BTreeMap::new();
        to.insert(
            "1.0000000,2.0000000".to_string(),
            Cell {
                km: 1.5,
                secs: 90.0,
            },
        );
        shelf
            .store("0.0000000,0.0000000", &to)
            .unwrap_or_else(|e| panic!("{e}"));
        let mut notes = Vec::new();
        assert_eq!(shelf.row("0.0000000,0.0000000", &mut notes), to);
        assert!(notes.is_empty());
        // The engine unreachable: the last version's shelf is the same.
        let again = cache.shelf("valhalla", "http://x", "auto", None);
        assert_eq!(again.row("0.0000000,0.0000000", &mut notes), to);
        // One changed digit: the checksum fails, the file is dropped.
        let path = shelf.path("0.0000000,0.0000000");
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        std::fs::write(&path, text.replace("1.5", "2.5")).unwrap_or_else(|e| panic!("{e}"));
        assert!(shelf.row("0.0000000,0.0000000", &mut notes).is_empty());
        assert_eq!(notes.len(), 1, "{notes:?}");
        assert!(!path.exists());
        // A new data version starts empty.
        shelf
            .store("0.0000000,0.0000000", &to)
            .unwrap_or_else(|e| panic!("{e}"));
        let newer = cache.shelf("valhalla", "http://x", "auto", Some("18"));
        assert!(newer.row("0.0000000,0.0000000", &mut notes).is_empty());
    }
}
