//! evplan plans an electric-vehicle driver's week: fixed appointments,
//! flexible errands (some at a choice of places), overnight stays that split
//! the days, a battery that must stay above a reserve, and charging done
//! while the driver is at an appointment, at a station within walking
//! distance.
//!
//! Module map (dependencies point one way, top to bottom):
//!
//! - [`model`]: the trip as the user wrote it, and `validate()`.
//! - [`io`]: TOML load/save (format version, atomic save) and the plan JSON.
//! - [`osm`]: the OpenStreetMap index, enrichment and place search.
//! - [`travel`]: the distance/time matrix (geographic default or explicit).
//! - [`charge`]: station preselection, walking times, charging rates.
//! - [`instance`]: a trip compiled into dense arrays for the solvers.
//! - [`eval`]: schedule evaluation of a visit order, the greedy charging
//!   planner, the [`eval::Report`].
//! - [`verify`]: an independent plan checker that never uses `eval`.
//! - [`solve`]: the solvers (BFD, …) behind one interface.
//! - [`bench`]: the random trip generator, experiments, public benchmarks.
//! - [`interop`]: calendar (iCalendar) import and export, GeoJSON export.
//! - [`tui`]: the terminal planner and its headless replay.
//! - [`cli`]: the command line.
#![deny(unsafe_code)]

pub mod bench;
pub mod charge;
pub mod cli;
pub mod eval;
pub mod instance;
pub mod interop;
pub mod io;
pub mod model;
pub mod osm;
pub mod solve;
pub mod travel;
pub mod tui;
pub mod verify;
