//! The command line: `evplan [TRIP]` opens the planner; subcommands check,
//! solve, verify and generate trips (DESIGN §7, §8).
//!
//! Exit codes: 0 ok, 1 infeasible or verify failed, 2 bad input.

mod bench;
mod commands;
mod interop;
mod matrix;
pub mod osm;
mod progress;
mod text;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

/// Exit code: all is well.
pub const EXIT_OK: i32 = 0;
/// Exit code: the trip is infeasible, or a plan failed verification.
pub const EXIT_FAILED: i32 = 1;
/// Exit code: bad input (a file that cannot be read or is invalid, bad arguments).
pub const EXIT_BAD_INPUT: i32 = 2;

/// Plans an electric-vehicle driver's week: appointments, errands, nights and
/// charging while the driver is at an appointment.
#[derive(Debug, Parser)]
#[command(name = "evplan", version, about)]
pub struct Cli {
    /// The command; without one, the planner opens (on TRIP if given).
    #[command(subcommand)]
    pub command: Option<Command>,
    /// A trip file to open in the planner.
    pub trip: Option<PathBuf>,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Check a trip file and list every problem.
    Check {
        /// The trip file (TOML).
        trip: PathBuf,
    },
    /// Plan a trip and print the plan.
    Solve(SolveArgs),
    /// Write the trip with its travel matrix fetched from a routing engine.
    Matrix(matrix::MatrixArgs),
    /// Check a plan JSON against its trip, independently of the solvers.
    Verify {
        /// The trip file (TOML).
        trip: PathBuf,
        /// The plan (JSON, as `evplan solve --json` writes it).
        plan: PathBuf,
    },
    /// Run solvers over generated ensembles or the TSPTW benchmarks; CSV and charts.
    Bench(Box<bench::BenchArgs>),
    /// Drive the planner headless from a script and write the screens as text.
    Replay {
        /// The script (docs/tui.md, "Replay scripts").
        script: PathBuf,
        /// Start from this trip file.
        #[arg(long)]
        trip: Option<PathBuf>,
        /// Screen size, columns x rows.
        #[arg(long, default_value = "120x40")]
        size: String,
        /// Folder for the screens.
        #[arg(long, default_value = "replay-out")]
        out: PathBuf,
    },
    /// Make a random trip like the paper's ensembles.
    Generate {
        /// Number of events (separators included).
        #[arg(long, default_value_t = 20)]
        events: usize,
        /// Number of days (0: random).
        #[arg(long, default_value_t = 0)]
        days: usize,
        /// Seed: the same seed gives the same trip.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// City: regensburg, munich, berlin, hamburg, paris (default: picked by the seed).
        #[arg(long)]
        city: Option<String>,
        /// Write the trip here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
    /// Import a calendar (.ics) as fixed events and nights of a trip (docs/interop.md).
    ImportIcs {
        /// The calendar file (iCalendar).
        calendar: PathBuf,
        /// A base trip: its vehicle, places, home, stations, start and events are kept.
        #[arg(long)]
        trip: Option<PathBuf>,
        /// Write the trip here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Local time zone for UTC and TZID times (default: TZ if it is an IANA name, else Europe/Berlin).
        #[arg(long)]
        tz: Option<String>,
        /// Start of the planning window, e.g. 2026-12-14 (default: the base trip's start).
        #[arg(long)]
        from: Option<String>,
        /// End of the planning window (default: the base trip's end deadline, else 7 days).
        #[arg(long)]
        until: Option<String>,
        /// Home as LAT,LON when there is no base trip.
        #[arg(long)]
        home: Option<String>,
        /// Do not make separators for the nights between event days.
        #[arg(long)]
        no_nights: bool,
    },
    /// Export a plan as a calendar (.ics): events, drives, walks and charging.
    ExportIcs {
        /// The trip file (TOML).
        trip: PathBuf,
        /// The plan (JSON, as `evplan solve -o` writes it).
        plan: PathBuf,
        /// Write the calendar here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// Write times in UTC, converted from this local zone (default: floating local times).
        #[arg(long)]
        tz: Option<String>,
    },
    /// OpenStreetMap data: build the index of stations and places (docs/data.md).
    #[command(subcommand)]
    Osm(osm::OsmCommand),
    /// Fill a trip's category events with candidates and add nearby stations from the OSM index.
    Enrich(osm::EnrichArgs),
    /// Search the OSM index for named places.
    #[command(subcommand)]
    Places(osm::PlacesCommand),
    /// Export a plan as GeoJSON: stops, stations and legs per day.
    ExportGeojson {
        /// The trip file (TOML).
        trip: PathBuf,
        /// The plan (JSON, as `evplan solve -o` writes it).
        plan: PathBuf,
        /// Write the GeoJSON here instead of standard output.
        #[arg(short, long)]
        output: Option<PathBuf>,
    },
}

/// Options of `evplan solve`.
#[derive(Debug, clap::Args)]
pub struct SolveArgs {
    /// The trip file (TOML).
    pub trip: PathBuf,
    /// Which solver: auto (the hybrid, 15 s unless limited), mip, tabu, alns, aco, bfd;
    /// `name:key=value:...` sets parameters (docs/heuristics.md).
    #[arg(long, default_value = "auto")]
    pub solver: String,
    /// Print the plan as JSON (DESIGN §7).
    #[arg(long)]
    pub json: bool,
    /// Write the plan JSON to this file (the readable plan still goes to standard output).
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Seed of the solver's random numbers.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Stop after this many iterations (deterministic).
    #[arg(long)]
    pub iterations: Option<u64>,
    /// Stop after this many seconds (the hard cap; `auto` defaults to 15).
    #[arg(long)]
    pub time_limit: Option<f64>,
    /// Run the whole budget instead of stopping when the search has converged.
    #[arg(long)]
    pub no_early_stop: bool,
    /// Also print the solver's statistics (phases, operator weights, ...).
    #[arg(short, long)]
    pub verbose: bool,
    /// No progress on standard error.
    #[arg(short, long)]
    pub quiet: bool,
}

/// Runs the command line and returns the exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let code = if e.use_stderr() {
                EXIT_BAD_INPUT
            } else {
                EXIT_OK
            };
            let _ = e.print();
            return code;
        }
    };
    match cli.command {
        Some(Command::Check { trip }) => commands::check(&trip),
        Some(Command::Bench(args)) => bench::bench(&args),
        Some(Command::Solve(args)) => commands::solve(&args),
        Some(Command::Matrix(args)) => matrix::matrix(&args),
        Some(Command::Verify { trip, plan }) => commands::verify(&trip, &plan),
        Some(Command::Generate {
            events,
            days,
            seed,
            city,
            output,
        }) => commands::generate(events, days, seed, city.as_deref(), output.as_deref()),
        Some(Command::ImportIcs {
            calendar,
            trip,
            output,
            tz,
            from,
            until,
            home,
            no_nights,
        }) => interop::import_ics(&interop::ImportIcs {
            calendar,
            trip,
            output,
            tz,
            from,
            until,
            home,
            no_nights,
        }),
        Some(Command::ExportIcs {
            trip,
            plan,
            output,
            tz,
        }) => interop::export_ics(&trip, &plan, output.as_deref(), tz.as_deref()),
        Some(Command::ExportGeojson { trip, plan, output }) => {
            interop::export_geojson(&trip, &plan, output.as_deref())
        }
        Some(Command::Osm(cmd)) => osm::osm(&cmd),
        Some(Command::Enrich(args)) => osm::enrich(&args),
        Some(Command::Places(cmd)) => osm::places(&cmd),
        Some(Command::Replay {
            script,
            trip,
            size,
            out,
        }) => commands::replay(&script, trip.as_deref(), &size, &out),
        None => commands::planner(cli.trip),
    }
}
