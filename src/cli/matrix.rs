//! `evplan matrix TRIP [-o OUT] [--engine E] [--url U] [--profile P]`: the
//! trip with its `[travel]` matrix filled from a routing engine, so that a
//! plan can be reproduced from the file alone.

use std::path::{Path, PathBuf};

use super::commands::load;
use super::interop::write_atomic;
use super::{EXIT_BAD_INPUT, EXIT_OK};
use crate::io;
use crate::model::validate::url_problem;
use crate::model::{EngineKind, EngineSpec, Travel, Trip};
use crate::travel;

/// Options of `evplan matrix`.
#[derive(Debug, clap::Args)]
pub struct MatrixArgs {
    /// The trip file (TOML).
    pub trip: PathBuf,
    /// Write the trip here instead of standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// The routing engine: valhalla or osrm (default: the trip's).
    #[arg(long)]
    pub engine: Option<String>,
    /// The engine's server, e.g. http://127.0.0.1:8002 (default: the trip's).
    #[arg(long)]
    pub url: Option<String>,
    /// Valhalla costing or OSRM profile (default: the trip's, else the car's).
    #[arg(long)]
    pub profile: Option<String>,
}

/// The engine to ask: the trip's, with the command line's overrides.
fn spec(trip: &Trip, args: &MatrixArgs) -> Result<EngineSpec, String> {
    let from_trip = match &trip.travel {
        Some(Travel::Engine(e)) => Some(e.clone()),
        _ => None,
    };
    let kind = match (&args.engine, &from_trip) {
        (Some(name), _) => EngineKind::parse(name).ok_or_else(|| {
            let names: Vec<&str> = EngineKind::ALL.iter().map(|k| k.as_str()).collect();
            format!(
                "unknown routing engine {name:?}; choose one of {}",
                names.join(", ")
            )
        })?,
        (None, Some(e)) => e.kind,
        (None, None) => {
            return Err(
                "the trip names no routing engine: give --engine and --url (or [travel] engine and url in the file)"
                    .to_string(),
            );
        }
    };
    let url = match (&args.url, &from_trip) {
        (Some(u), _) => u.clone(),
        (None, Some(e)) => e.url.clone(),
        (None, None) => return Err("no engine URL: give --url http://HOST:PORT".to_string()),
    };
    url_problem(&url).map_err(|why| format!("--url {url:?} cannot be used: {why}"))?;
    let same_engine = from_trip.as_ref().is_some_and(|e| e.kind == kind);
    let profile = args.profile.clone().or_else(|| {
        from_trip
            .as_ref()
            .filter(|_| same_engine)
            .and_then(|e| e.profile.clone())
    });
    Ok(EngineSpec {
        kind,
        url,
        profile,
        timeout_s: from_trip.and_then(|e| e.timeout_s),
    })
}

/// `evplan matrix TRIP ...`.
pub fn matrix(args: &MatrixArgs) -> i32 {
    let mut trip = match load(&args.trip) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let spec = match spec(&trip, args) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    trip.travel = Some(Travel::Engine(spec.clone()));
    let resolved = match travel::resolve(&trip) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("error: {}: {e}", args.trip.display());
            return EXIT_BAD_INPUT;
        }
    };
    for n in &resolved.notes {
        eprintln!("note: {n}");
    }
    eprintln!(
        "{} locations: {} routes fetched in {} requests, {} from the cache",
        travel::locations(&trip).len(),
        resolved.fetched_pairs,
        resolved.requests,
        resolved.cached_pairs
    );
    let text = format!(
        "{}{}{}",
        header(&spec, &args.trip),
        leading_comments(&args.trip),
        io::to_toml(&resolved.trip)
    );
    match &args.output {
        Some(out) => write_out(out, &text),
        None => {
            print!("{text}");
            EXIT_OK
        }
    }
}

/// The comment at the top of the written file: where the matrix came from.
fn header(spec: &EngineSpec, source: &Path) -> String {
    format!(
        "# Written by `evplan matrix` from {}: the travel matrix was fetched from\n\
         # {} at {} (profile \"{}\"); ids are places, events and candidates \"event#k\".\n\
         # If the engine's roads come from OpenStreetMap: Data © OpenStreetMap contributors, ODbL 1.0.\n\n",
        source.display(),
        spec.kind.as_str(),
        spec.url,
        spec.profile()
    )
}

/// The comment block at the top of the source file (its description and
/// any data attribution), to keep in the written copy.
fn leading_comments(source: &Path) -> String {
    let text = std::fs::read_to_string(source).unwrap_or_default();
    let block: Vec<&str> = text
        .lines()
        .take_while(|l| l.trim_start().starts_with('#') || l.trim().is_empty())
        .filter(|l| !l.trim().is_empty())
        .collect();
    if block.is_empty() {
        String::new()
    } else {
        format!("# The source file's notes:\n{}\n\n", block.join("\n"))
    }
}

fn write_out(out: &Path, text: &str) -> i32 {
    match write_atomic(out, text) {
        Ok(()) => {
            eprintln!("wrote {}", out.display());
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: cannot write {}: {e}", out.display());
            EXIT_BAD_INPUT
        }
    }
}
