//! Files: trip TOML (load, validate, save atomically) and the plan JSON.
//!
//! - [`parse`] / [`load`]: a trip file (DESIGN §1) to a
//!   [`Trip`](crate::model::Trip), with every problem of the file at once
//!   ([`Problem`]: file, 1-based line, field, cause, what to do, code).
//! - [`to_toml`] / [`save`]: a trip to readable TOML in the same layout, so
//!   that `load(save(t)) == t`. Saving is atomic and keeps `<name>.bak`.
//! - [`plan`]: the plan JSON.
//!
//! Decisions about the trip file beyond DESIGN §1:
//!
//! - Date-times are TOML local date-times or the same text quoted;
//!   `HH:MM` without seconds is accepted; an offset (`Z`, `+01:00`) is an
//!   error. Durations are strings for `humantime` (`"45m"`, `"1h30m"`,
//!   `"1h 30m"`, `"0s"`); negative or other values are errors.
//! - `name` of the trip defaults to the file's stem; `name` of a place,
//!   event or station to its id; of a candidate at a place to that place's
//!   name (a candidate with coordinates must be named). Station `points`
//!   defaults to 1, `vehicle.consumption_factor` to 1, `[preferences]`
//!   fields to [`Preferences::default`](crate::model::Preferences), an empty
//!   `[travel]` to the geographic model with detour 1.3.
//! - Weights are kept as written; when they do not sum to 1 the load gives
//!   warning W001 and users of the trip scale them with
//!   `Preferences::normalised_weights`.
//! - Field paths count items from 0 in file order (`event[3]` is the fourth
//!   `[[event]]`); a problem's `field` adds the item's id:
//!   `event[3] (dentist).end`.
//! - Syntax errors stop at the first (TOML cannot be read past it); all
//!   other problems — unknown fields, wrong types, missing fields, bad
//!   values and every semantic rule of [`crate::model::validate`] — are
//!   collected and reported together, sorted by line, as
//!   [`LoadError::Invalid`].

mod convert;
mod load;
mod problem;
mod raw;
mod save;
mod spans;
mod write;

pub mod plan;

pub mod presets;

pub use load::{Loaded, load, load_allowing, parse, parse_allowing, parse_unchecked};
pub use problem::{LoadError, Problem, SaveError};
pub use save::{backup_path, save};
pub use write::to_toml;
