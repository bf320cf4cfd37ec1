//! `evplan import-ics`, `export-ics` and `export-geojson` (issue 8; the
//! rules are in docs/interop.md). Errors are printed here.

use std::fs;
use std::path::{Path, PathBuf};

use chrono::{NaiveDate, NaiveDateTime, NaiveTime};
use chrono_tz::Tz;

use super::commands::{load, load_resolved};
use super::{EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK};
use crate::interop::{self, ImportOptions, Imported, tz};
use crate::io::{self, plan::PlanJson};
use crate::model::{Coord, Trip};

/// The options of `evplan import-ics`.
#[derive(Debug, Clone)]
pub struct ImportIcs {
    /// The calendar file.
    pub calendar: PathBuf,
    /// The base trip (vehicle, places, home, stations, start).
    pub trip: Option<PathBuf>,
    /// Where to write the trip (standard output without).
    pub output: Option<PathBuf>,
    /// The local time zone (IANA name).
    pub tz: Option<String>,
    /// Start of the planning window.
    pub from: Option<String>,
    /// End of the planning window.
    pub until: Option<String>,
    /// Home as `LAT,LON` when there is no base trip.
    pub home: Option<String>,
    /// No separators for nights.
    pub no_nights: bool,
}

/// The local zone: `--tz`, else `TZ` if it is an IANA name, else Europe/Berlin.
fn local_zone(arg: Option<&str>) -> Result<Tz, String> {
    if let Some(name) = arg {
        return name.parse().map_err(|_| {
            format!("--tz {name:?} is not an IANA time zone name such as Europe/Berlin")
        });
    }
    match std::env::var("TZ") {
        Ok(v) if !v.trim().is_empty() => match tz::from_env_value(&v) {
            Some(z) => Ok(z),
            None => {
                eprintln!(
                    "warning: TZ={v:?} is not an IANA zone name; using {}",
                    tz::DEFAULT_TZ
                );
                Ok(tz::DEFAULT_TZ)
            }
        },
        _ => Ok(tz::DEFAULT_TZ),
    }
}

/// `2026-12-14` (midnight) or `2026-12-14T07:00[:00]`.
fn when(flag: &str, text: &str) -> Result<NaiveDateTime, String> {
    let t = text.trim();
    NaiveDateTime::parse_from_str(t, "%Y-%m-%dT%H:%M:%S")
        .or_else(|_| NaiveDateTime::parse_from_str(t, "%Y-%m-%dT%H:%M"))
        .or_else(|_| {
            NaiveDate::parse_from_str(t, "%Y-%m-%d").map(|d| NaiveDateTime::new(d, NaiveTime::MIN))
        })
        .map_err(|_| {
            format!("{flag} {text:?} is not a date (2026-12-14) or date-time (2026-12-14T07:00)")
        })
}

/// `LAT,LON` in degrees.
fn coord(text: &str) -> Result<Coord, String> {
    let bad = || format!("--home {text:?} is not LAT,LON in degrees, e.g. 49.0134,12.1016");
    let (lat, lon) = text.split_once(',').ok_or_else(bad)?;
    let (lat, lon): (f64, f64) = (
        lat.trim().parse().map_err(|_| bad())?,
        lon.trim().parse().map_err(|_| bad())?,
    );
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(bad());
    }
    Ok(Coord { lat, lon })
}

/// The import options from the command line.
fn options(args: &ImportIcs) -> Result<ImportOptions, String> {
    Ok(ImportOptions {
        tz: local_zone(args.tz.as_deref())?,
        from: args
            .from
            .as_deref()
            .map(|t| when("--from", t))
            .transpose()?,
        until: args
            .until
            .as_deref()
            .map(|t| when("--until", t))
            .transpose()?,
        home: args.home.as_deref().map(coord).transpose()?,
        nights: !args.no_nights,
        ..ImportOptions::default()
    })
}

/// `evplan import-ics CALENDAR.ics [--trip BASE.toml] -o TRIP.toml`.
pub fn import_ics(args: &ImportIcs) -> i32 {
    let opts = match options(args) {
        Ok(o) => o,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let base = match args.trip.as_deref().map(load).transpose() {
        Ok(b) => b,
        Err(code) => return code,
    };
    let text = match fs::read_to_string(&args.calendar) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {}: {e}", args.calendar.display());
            return EXIT_BAD_INPUT;
        }
    };
    let imp = match interop::import_ics(&text, base.as_ref(), &opts) {
        Ok(i) => i,
        Err(e) => {
            eprintln!("error: {}: {e}", args.calendar.display());
            return EXIT_BAD_INPUT;
        }
    };
    let out_name = args
        .output
        .as_ref()
        .map_or("the output".to_string(), |p| p.display().to_string());
    let toml = format!(
        "{}{}",
        header(&imp, &args.calendar, &opts),
        io::to_toml(&imp.trip)
    );
    let written = match &args.output {
        Some(path) => {
            write_atomic(path, &toml).map_err(|e| format!("cannot write {}: {e}", path.display()))
        }
        None => {
            print!("{toml}");
            Ok(())
        }
    };
    if let Err(e) = written {
        eprintln!("error: {e}");
        return EXIT_BAD_INPUT;
    }
    report(&imp, &out_name)
}

/// The comment block at the top of an imported trip: source and TODOs.
fn header(imp: &Imported, calendar: &Path, opts: &ImportOptions) -> String {
    let mut h = format!(
        "# Imported by `evplan import-ics` from {} (time zone {}, window {} – {}).\n",
        calendar.display(),
        opts.tz,
        imp.window.0,
        imp.window.1
    );
    if imp.placeholder_vehicle {
        h.push_str("# TODO: [vehicle] is a PLACEHOLDER, not your car: enter its range, battery, consumption and plugs.\n");
    }
    for u in &imp.unplaced {
        let loc = u
            .location
            .as_deref()
            .map_or(String::new(), |l| format!(" (LOCATION {l:?})"));
        h.push_str(&format!(
            "# TODO: event {} {:?}{loc} has no place; it is at the home place for now.\n",
            u.id, u.name
        ));
    }
    h.push('\n');
    h
}

/// Tells the user what was imported and what needs attention; the exit code.
fn report(imp: &Imported, out: &str) -> i32 {
    eprintln!(
        "imported {} event(s) ({} replaced in the base trip) and {} night(s) into {out}; window {} – {}",
        imp.added.len(),
        imp.replaced.len(),
        imp.nights.len(),
        imp.window.0,
        imp.window.1
    );
    if imp.placeholder_vehicle {
        eprintln!(
            "warning: no --trip given: the [vehicle] in {out} is a PLACEHOLDER; edit it before planning"
        );
    }
    if !imp.unplaced.is_empty() {
        eprintln!(
            "warning: {} event(s) have no GEO and no LOCATION naming a place; they are at the home place \"{}\" — give them their place:",
            imp.unplaced.len(),
            imp.trip.start.place
        );
        for u in &imp.unplaced {
            let loc = u
                .location
                .as_deref()
                .map_or(String::new(), |l| format!(" (LOCATION {l:?})"));
            eprintln!("  {} {:?}{loc}", u.id, u.name);
        }
    }
    if !imp.skipped.is_empty() {
        eprintln!("not imported ({}):", imp.skipped.len());
        for s in &imp.skipped {
            eprintln!("  {}: {}", s.what, s.reason);
        }
    }
    for n in &imp.notes {
        eprintln!("note: {n}");
    }
    let mut failed = false;
    for i in &imp.issues {
        let level = if i.is_error() { "error" } else { "warning" };
        failed |= i.is_error();
        eprintln!(
            "{level}: {} {}: {} ({})",
            i.code, i.field, i.message, i.hint
        );
    }
    if failed {
        eprintln!("the trip was written but cannot be planned until the errors above are fixed");
        EXIT_FAILED
    } else {
        EXIT_OK
    }
}

/// Writes `text` to `path` through a temporary file in the same folder,
/// keeping an existing file as `<name>.bak`.
pub(super) fn write_atomic(path: &Path, text: &str) -> std::io::Result<()> {
    let mut tmp = path.as_os_str().to_os_string();
    tmp.push(format!(".{}.tmp", std::process::id()));
    let tmp = PathBuf::from(tmp);
    fs::write(&tmp, text)?;
    let result = (|| {
        if path.exists() {
            fs::copy(path, io::backup_path(path))?;
        }
        fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// The trip and the plan of an export, checked against each other.
fn trip_and_plan(trip_path: &Path, plan_path: &Path) -> Result<(Trip, PlanJson), i32> {
    let trip = load_resolved(trip_path)?;
    let text = fs::read_to_string(plan_path).map_err(|e| {
        eprintln!("error: cannot read {}: {e}", plan_path.display());
        EXIT_BAD_INPUT
    })?;
    let plan: PlanJson = serde_json::from_str(&text).map_err(|e| {
        eprintln!("error: {}: not a plan JSON: {e}", plan_path.display());
        EXIT_BAD_INPUT
    })?;
    interop::check_plan(&trip, &plan).map_err(|e| {
        eprintln!("error: {}: {e}", plan_path.display());
        EXIT_BAD_INPUT
    })?;
    Ok((trip, plan))
}

/// Writes an export to `out`, or standard output.
fn emit(out: Option<&Path>, text: &str) -> i32 {
    match out {
        Some(path) => match write_atomic(path, text) {
            Ok(()) => {
                eprintln!("wrote {}", path.display());
                EXIT_OK
            }
            Err(e) => {
                eprintln!("error: cannot write {}: {e}", path.display());
                EXIT_BAD_INPUT
            }
        },
        None => {
            print!("{text}");
            EXIT_OK
        }
    }
}

/// `evplan export-ics TRIP PLAN.json [-o PLAN.ics] [--tz ZONE]`.
pub fn export_ics(trip: &Path, plan: &Path, out: Option<&Path>, tz: Option<&str>) -> i32 {
    let zone = match tz.map(|t| t.parse::<Tz>()).transpose() {
        Ok(z) => z,
        Err(_) => {
            eprintln!(
                "error: --tz {:?} is not an IANA time zone name such as Europe/Berlin",
                tz.unwrap_or("")
            );
            return EXIT_BAD_INPUT;
        }
    };
    match trip_and_plan(trip, plan) {
        Ok((t, p)) => emit(out, &interop::export_ics_with(&t, &p, zone)),
        Err(code) => code,
    }
}

/// `evplan export-geojson TRIP PLAN.json [-o ROUTE.geojson]`.
pub fn export_geojson(trip: &Path, plan: &Path, out: Option<&Path>) -> i32 {
    match trip_and_plan(trip, plan) {
        Ok((t, p)) => match serde_json::to_string_pretty(&interop::export_geojson(&t, &p)) {
            Ok(text) => emit(out, &format!("{text}\n")),
            Err(e) => {
                eprintln!("error: cannot write the GeoJSON: {e}");
                EXIT_FAILED
            }
        },
        Err(code) => code,
    }
}
