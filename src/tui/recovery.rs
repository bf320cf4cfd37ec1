//! Recovery files: the planner's unsaved edits, kept on disk so that a crash,
//! a kill or a closed terminal loses nothing (issue 7, docs/tui.md).
//!
//! One file per trip path in `<data>/recovery/`: `<stem>-<hash>.toml` for a
//! trip file (`<hash>` of its absolute path), `untitled.toml` for a new trip
//! that was never saved. The file is a trip TOML with a two-line header
//! naming the trip file it belongs to, written atomically (temporary file,
//! flush, rename) after each edit, and removed on save or on a quit that
//! discards. "Keep for later" moves it aside to `<key>.kept-<n>.toml`; a
//! file that cannot be read is moved to `<key>.corrupt-<n>.toml` and the
//! user is told — it is never used nor deleted behind the user's back.

use std::fs;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::io;
use crate::model::Trip;

/// The first line of every recovery file.
pub const MAGIC: &str = "# evplan recovery file: unsaved edits of a trip (see docs/tui.md)";
/// The last line of every recovery file (a file cut short lacks it).
pub const END: &str = "# end of evplan recovery file";
/// The key of a trip that has no file yet.
pub const UNTITLED: &str = "untitled";

/// The recovery folder of the planner.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Store {
    /// The folder, `<data>/recovery`.
    pub dir: PathBuf,
    /// The lock files, `<data>/recovery-locks`: `<file name>.lock` is locked
    /// (exclusively, by the OS: released when the planner ends, however it
    /// ends) by the planner that writes that recovery file.
    pub locks: PathBuf,
}

/// A recovery file that was read.
#[derive(Debug, Clone, PartialEq)]
pub struct Found {
    /// The recovery file.
    pub file: PathBuf,
    /// The trip it holds.
    pub trip: Trip,
    /// When it was written.
    pub written: Option<SystemTime>,
    /// True for a file kept for later (`.kept-<n>`), false for the live one.
    pub kept: bool,
}

/// One recovery file of a trip: readable, or not.
#[derive(Debug, Clone, PartialEq)]
pub enum Candidate {
    /// It reads as a trip of this path.
    Found(Box<Found>),
    /// It cannot be read; `reason` says why (with the line when there is one).
    Corrupt {
        /// The file.
        file: PathBuf,
        /// True for the live file.
        live: bool,
        /// Why it cannot be used.
        reason: String,
    },
}

impl Candidate {
    /// The recovery file.
    pub fn file(&self) -> &Path {
        match self {
            Candidate::Found(f) => &f.file,
            Candidate::Corrupt { file, .. } => file,
        }
    }
}

/// The absolute form of a trip path (as the recovery header names it).
pub fn absolute(path: &Path) -> PathBuf {
    std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf())
}

/// The key of a trip path: `untitled`, or `<stem>-<16 hex digits of its absolute path>`.
pub fn key(trip: Option<&Path>) -> String {
    let Some(path) = trip else {
        return UNTITLED.to_string();
    };
    let abs = absolute(path);
    let stem: String = abs
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
        .chars()
        .map(|c| {
            if c.is_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .take(40)
        .collect();
    let stem = if stem.is_empty() { "trip".into() } else { stem };
    format!("{stem}-{:016x}", fnv64(abs.as_os_str().as_encoded_bytes()))
}

/// FNV-1a, 64 bits: the same on every build and platform.
fn fnv64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// What the header says a recovery file belongs to: `""` for a new trip.
fn header_value(trip: Option<&Path>) -> String {
    let name = trip.map_or(String::new(), |p| absolute(p).display().to_string());
    toml::Value::String(name).to_string()
}

/// The text of a recovery file.
pub fn render(trip_path: Option<&Path>, trip: &Trip) -> String {
    format!(
        "{MAGIC}\n# trip-file = {}\n{}\n{END}\n",
        header_value(trip_path),
        io::to_toml(trip)
    )
}

/// Reads a recovery file's text; the trip, or why it cannot be used.
pub fn parse(text: &str, file: &Path, trip_path: Option<&Path>) -> Result<Trip, String> {
    let mut lines = text.lines();
    if lines.next() != Some(MAGIC) {
        return Err(
            "line 1: not an evplan recovery file (its first line is not the header)".into(),
        );
    }
    let want = header_value(trip_path);
    match lines.next().and_then(|l| l.strip_prefix("# trip-file = ")) {
        Some(v) if v == want => {}
        Some(v) => return Err(format!("line 2: it belongs to trip-file = {v}, not {want}")),
        None => return Err("line 2: the `# trip-file = ...` header is missing".into()),
    }
    if text.lines().rev().find(|l| !l.trim().is_empty()) != Some(END) {
        return Err(format!(
            "line {}: the file is cut short (its last line is not `{END}`)",
            text.lines().count()
        ));
    }
    let name = file.display().to_string();
    // Unchecked: unsaved edits may still have problems the user is fixing.
    match io::parse_unchecked(text, &name) {
        Ok(trip) => Ok(trip),
        Err(e) => {
            let problems: Vec<String> = e.problems().iter().map(ToString::to_string).collect();
            Err(if problems.is_empty() {
                e.to_string()
            } else {
                problems.join("; ")
            })
        }
    }
}

/// Writes `text` to `path` atomically: a temporary file in the same folder,
/// flushed to disk, then renamed over `path`. With `backup`, an existing
/// file is first copied to `<name>.bak` (`io::backup_path`).
pub fn write_atomic(path: &Path, text: &str, backup: bool) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    fs::create_dir_all(dir)?;
    let mut tmp = path.as_os_str().to_os_string();
    tmp.push(format!(".{}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    let result = (|| {
        let mut f = fs::File::create(&tmp)?;
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        drop(f);
        if backup && path.exists() {
            fs::copy(path, io::backup_path(path))?;
        }
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

impl Store {
    /// The store in a data folder.
    pub fn in_data_dir(data: &Path) -> Store {
        Store {
            dir: data.join("recovery"),
            locks: data.join("recovery-locks"),
        }
    }

    /// Claims a recovery file for this planner: an exclusive lock on its
    /// lock file, held while the returned handle lives. `Ok(None)`: another
    /// planner holds it.
    pub fn claim(&self, file: &Path) -> std::io::Result<Option<fs::File>> {
        fs::create_dir_all(&self.locks)?;
        let name = file.file_name().unwrap_or_default().to_string_lossy();
        let lock = fs::File::options()
            .create(true)
            .truncate(false)
            .write(true)
            .open(self.locks.join(format!("{name}.lock")))?;
        match lock.try_lock() {
            Ok(()) => Ok(Some(lock)),
            Err(fs::TryLockError::WouldBlock) => Ok(None),
            Err(fs::TryLockError::Error(e)) => Err(e),
        }
    }

    /// True when another planner holds `file` (it is writing its edits
    /// there now): such a file is neither offered nor touched.
    pub fn in_use(&self, file: &Path) -> bool {
        matches!(self.claim(file), Ok(None))
    }

    /// A recovery file of its own for a planner whose trip is open in
    /// another planner too: `<key>.kept-<n>.toml`, the first free `n` (kept
    /// files are offered when the trip is opened), with its lock: a
    /// planner looking for a free name at the same moment skips it.
    pub fn spare(&self, trip: Option<&Path>) -> std::io::Result<(PathBuf, fs::File)> {
        fs::create_dir_all(&self.dir)?;
        let key = key(trip);
        for n in 1..10_000 {
            let file = self.dir.join(format!("{key}.kept-{n}.toml"));
            if file.exists() {
                continue;
            }
            if let Some(lock) = self.claim(&file)? {
                return Ok((file, lock));
            }
        }
        Err(std::io::Error::other("too many recovery files"))
    }

    /// The live recovery file of a trip path.
    pub fn file(&self, trip: Option<&Path>) -> PathBuf {
        self.dir.join(format!("{}.toml", key(trip)))
    }

    /// Writes the live recovery file of `trip_path`; the file written.
    pub fn write(&self, trip_path: Option<&Path>, trip: &Trip) -> std::io::Result<PathBuf> {
        let file = self.file(trip_path);
        self.write_to(&file, trip_path, trip)?;
        Ok(file)
    }

    /// Writes the recovery file `file` (live or spare) of `trip_path`.
    pub fn write_to(
        &self,
        file: &Path,
        trip_path: Option<&Path>,
        trip: &Trip,
    ) -> std::io::Result<()> {
        write_atomic(file, &render(trip_path, trip), false)
    }

    /// The recovery files of a trip (the live one and those kept for later),
    /// newest first.
    pub fn candidates(&self, trip_path: Option<&Path>) -> Vec<Candidate> {
        let key = key(trip_path);
        let live = format!("{key}.toml");
        let kept_prefix = format!("{key}.kept-");
        let Ok(entries) = fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut files: Vec<(PathBuf, bool)> = entries
            .filter_map(Result::ok)
            .filter_map(|e| {
                let name = e.file_name().to_string_lossy().into_owned();
                let kept = name.starts_with(&kept_prefix) && name.ends_with(".toml");
                (name == live || kept).then(|| (e.path(), kept))
            })
            .collect();
        files.sort();
        let mut out: Vec<(Option<SystemTime>, Candidate)> = files
            .into_iter()
            .map(|(file, kept)| {
                let written = fs::metadata(&file).and_then(|m| m.modified()).ok();
                let read = fs::read(&file)
                    .map_err(|e| format!("cannot read it: {e}"))
                    .and_then(|bytes| {
                        String::from_utf8(bytes).map_err(|e| {
                            format!(
                                "it is not UTF-8 text (bad byte at offset {})",
                                e.utf8_error().valid_up_to()
                            )
                        })
                    })
                    .and_then(|text| parse(&text, &file, trip_path));
                let c = match read {
                    Ok(trip) => Candidate::Found(Box::new(Found {
                        file,
                        trip,
                        written,
                        kept,
                    })),
                    Err(reason) => Candidate::Corrupt {
                        file,
                        live: !kept,
                        reason,
                    },
                };
                (written, c)
            })
            .collect();
        out.sort_by_key(|c| std::cmp::Reverse(c.0));
        out.into_iter().map(|(_, c)| c).collect()
    }

    /// Moves a recovery file aside to `<key>.<tag>-<n>.toml` (the first free
    /// `n`), keeping its time; the new path.
    pub fn move_aside(
        &self,
        file: &Path,
        trip_path: Option<&Path>,
        tag: &str,
    ) -> std::io::Result<PathBuf> {
        let key = key(trip_path);
        let target = (1..10_000)
            .map(|n| self.dir.join(format!("{key}.{tag}-{n}.toml")))
            .find(|p| !p.exists())
            .ok_or_else(|| std::io::Error::other("too many recovery files"))?;
        fs::rename(file, &target)?;
        Ok(target)
    }
}

/// What differs between a recovered trip and the trip on disk, in words.
pub fn differences(disk: &Trip, recovered: &Trip) -> Vec<String> {
    let mut out = Vec::new();
    let ids = |t: &Trip| t.events.iter().map(|e| e.id.clone()).collect::<Vec<_>>();
    let (old, new) = (ids(disk), ids(recovered));
    let added: Vec<&str> = new
        .iter()
        .filter(|i| !old.contains(i))
        .map(String::as_str)
        .collect();
    let removed: Vec<&str> = old
        .iter()
        .filter(|i| !new.contains(i))
        .map(String::as_str)
        .collect();
    let changed: Vec<&str> = recovered
        .events
        .iter()
        .filter(|e| disk.events.iter().any(|d| d.id == e.id && d != *e))
        .map(|e| e.id.as_str())
        .collect();
    let list = |what: &str, v: &[&str]| format!("{what} {}: {}", v.len(), v.join(", "));
    if !added.is_empty() {
        out.push(list("added", &added));
    }
    if !removed.is_empty() {
        out.push(list("removed", &removed));
    }
    if !changed.is_empty() {
        out.push(list("changed", &changed));
    }
    let common: Vec<&String> = new.iter().filter(|i| old.contains(i)).collect();
    let order_old: Vec<&String> = old.iter().filter(|i| new.contains(i)).collect();
    if common != order_old {
        out.push("events reordered".into());
    }
    let mut other = Vec::new();
    if disk.name != recovered.name {
        other.push("name");
    }
    if disk.vehicle != recovered.vehicle {
        other.push("vehicle");
    }
    if disk.preferences != recovered.preferences {
        other.push("weights");
    }
    if disk.places != recovered.places {
        other.push("places");
    }
    if disk.stations != recovered.stations {
        other.push("stations");
    }
    if disk.travel != recovered.travel {
        other.push("travel matrix");
    }
    if disk.start != recovered.start || disk.end != recovered.end {
        other.push("start/end");
    }
    if !other.is_empty() {
        out.push(format!("also changed: {}", other.join(", ")));
    }
    out
}

mod writer;

pub use writer::{Outcome, Writer};

#[cfg(test)]
mod tests;
