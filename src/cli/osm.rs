//! `evplan osm index`, `evplan enrich` and `evplan places search`
//! (docs/data.md). Errors are printed here.

use std::path::{Path, PathBuf};
use std::time::Instant;

use super::{EXIT_BAD_INPUT, EXIT_OK};
use crate::io;
use crate::model::Coord;
use crate::osm::{self, Categories, Index, enrich, search};
use crate::tui::dirs::Dirs;

/// `evplan osm ...`.
#[derive(Debug, clap::Subcommand)]
pub enum OsmCommand {
    /// Build the index of charging stations and places from an .osm.pbf extract.
    Index {
        /// The extract (.osm.pbf, e.g. from Geofabrik).
        extract: PathBuf,
        /// Write the index here (default: osm-index.sqlite in the data folder).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// A category table to add (default: osm-categories.toml in the config folder, if present).
        #[arg(long)]
        categories: Option<PathBuf>,
    },
}

/// `evplan places ...`.
#[derive(Debug, clap::Subcommand)]
pub enum PlacesCommand {
    /// List named places matching QUERY: category, address and coordinates.
    Search {
        /// Words of the name or address (case does not matter).
        query: String,
        /// The index (default: osm-index.sqlite in the data folder).
        #[arg(long)]
        osm: Option<PathBuf>,
        /// Rank equal matches by distance to LAT,LON.
        #[arg(long)]
        near: Option<String>,
        /// At most this many results.
        #[arg(long, default_value_t = 10)]
        limit: usize,
    },
}

/// Options of `evplan enrich`.
#[derive(Debug, clap::Args)]
pub struct EnrichArgs {
    /// The trip file (TOML).
    pub trip: PathBuf,
    /// The index (default: osm-index.sqlite in the data folder).
    #[arg(long)]
    pub osm: Option<PathBuf>,
    /// Write the enriched trip here (default: back into TRIP, the previous version kept as TRIP.bak).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Also add stations tagged access=private, no or customers.
    #[arg(long)]
    pub include_restricted: bool,
}

/// The default index file: `osm-index.sqlite` in the data folder.
pub fn default_index() -> Option<PathBuf> {
    Dirs::resolve(None).map(|d| d.data.join(osm::index::FILE_NAME))
}

fn index_path(arg: Option<&Path>) -> Result<PathBuf, i32> {
    match arg.map(Path::to_path_buf).or_else(default_index) {
        Some(p) => Ok(p),
        None => {
            eprintln!("error: no data folder found; give the index with --osm INDEX");
            Err(EXIT_BAD_INPUT)
        }
    }
}

/// Runs `evplan osm ...`.
pub fn osm(cmd: &OsmCommand) -> i32 {
    let OsmCommand::Index {
        extract,
        output,
        categories,
    } = cmd;
    let Ok(out) = index_path(output.as_deref()) else {
        return EXIT_BAD_INPUT;
    };
    let user = categories.clone().or_else(|| {
        Dirs::resolve(None)
            .map(|d| d.config.join(osm::categories::USER_FILE))
            .filter(|p| p.is_file())
    });
    let table = match user {
        Some(file) => Categories::builtin().with_file(&file),
        None => Ok(Categories::builtin()),
    };
    let table = match table {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let started = Instant::now();
    let built = osm::build_index(extract, &table, &out);
    match built {
        Ok(x) => {
            let size = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
            println!(
                "{}: {} station rows, {} place rows, {} blobs read in {:.1} s; {} bytes",
                out.display(),
                x.stations.len(),
                x.places.len(),
                x.framing.blobs,
                started.elapsed().as_secs_f64(),
                size
            );
            for (why, n) in &x.skipped {
                println!("skipped {n} charging site(s): {}", skip_text(*why));
            }
            if x.bad_positions > 0 {
                println!(
                    "skipped {} element(s) with a position out of range",
                    x.bad_positions
                );
            }
            if x.ways_without_nodes > 0 {
                println!(
                    "skipped {} way(s) whose nodes are not in the extract",
                    x.ways_without_nodes
                );
            }
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {}: {e}", extract.display());
            EXIT_BAD_INPUT
        }
    }
}

fn skip_text(why: osm::tags::Skip) -> &'static str {
    match why {
        osm::tags::Skip::NoSockets => "no socket:<type> tag, so the plugs are unknown",
        osm::tags::Skip::NoPower => {
            "no readable power (socket:<type>:output, charging_station:output, maxpower)"
        }
        osm::tags::Skip::NotForCars => "motorcar=no",
    }
}

fn open_index(arg: Option<&Path>) -> Result<Index, i32> {
    let path = index_path(arg)?;
    Index::open(&path).map_err(|e| {
        eprintln!("error: {e}");
        EXIT_BAD_INPUT
    })
}

/// Runs `evplan enrich`.
pub fn enrich(args: &EnrichArgs) -> i32 {
    let trip = match io::load_allowing(&args.trip, &["E045"]) {
        Ok(loaded) => loaded.trip,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let Ok(index) = open_index(args.osm.as_deref()) else {
        return EXIT_BAD_INPUT;
    };
    let opts = enrich::Options {
        include_restricted: args.include_restricted,
    };
    let (enriched, summary) = match enrich::enrich(&trip, &index, opts) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("error: {}: {e}", args.trip.display());
            return EXIT_BAD_INPUT;
        }
    };
    let out = args.output.as_deref().unwrap_or(&args.trip);
    if let Err(e) = io::save(&enriched, out) {
        eprintln!("error: {e}");
        return EXIT_BAD_INPUT;
    }
    for (event, n) in &summary.resolved {
        println!("{event}: {n} candidate(s)");
    }
    println!(
        "{}: {} station(s) added, {} already in the trip",
        out.display(),
        summary.stations_added.len(),
        summary.stations_known
    );
    EXIT_OK
}

/// Runs `evplan places ...`.
pub fn places(cmd: &PlacesCommand) -> i32 {
    let PlacesCommand::Search {
        query,
        osm,
        near,
        limit,
    } = cmd;
    let near = match near.as_deref().map(parse_coord).transpose() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return EXIT_BAD_INPUT;
        }
    };
    let Ok(index) = open_index(osm.as_deref()) else {
        return EXIT_BAD_INPUT;
    };
    match search::search(&index, query, near, *limit) {
        Ok(hits) if hits.is_empty() => {
            println!("no named place matches \"{query}\"");
            EXIT_OK
        }
        Ok(hits) => {
            for h in hits {
                let dist = h
                    .distance_m
                    .map(|m| format!("  {:.0} m", m))
                    .unwrap_or_default();
                let address = if h.address.is_empty() {
                    "-"
                } else {
                    &h.address
                };
                println!(
                    "{}  [{}]  {}  {:.6},{:.6}{dist}  osm:{}",
                    h.name,
                    h.categories.join(", "),
                    address,
                    h.coord.lat,
                    h.coord.lon,
                    h.osm
                );
            }
            EXIT_OK
        }
        Err(e) => {
            eprintln!("error: {e}");
            EXIT_BAD_INPUT
        }
    }
}

/// `LAT,LON` in degrees.
pub fn parse_coord(text: &str) -> Result<Coord, String> {
    let bad = || format!("--near {text:?} is not LAT,LON in degrees, e.g. 43.7384,7.4246");
    let (lat, lon) = text.split_once(',').ok_or_else(bad)?;
    let lat: f64 = lat.trim().parse().map_err(|_| bad())?;
    let lon: f64 = lon.trim().parse().map_err(|_| bad())?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(bad());
    }
    Ok(Coord { lat, lon })
}
