//! A trip compiled into dense arrays for the solvers: locations, the travel
//! matrix, per-event windows in seconds since `start.at`, chargers per
//! location, weights and normalisers.
//!
//! Compile only a trip that `model::validate` accepted; [`compile`] still
//! refuses with a [`CompileError`] what it cannot index, rather than panic.

mod bounds;

use chrono::NaiveDateTime;
use thiserror::Error;

use crate::charge::{self, ChargeSite, Profile};
use crate::model::{Coord, EventKind, Location, Site, Travel, Trip};
use crate::travel::{DEFAULT_DETOUR, Matrix};

pub use bounds::LowerBounds;

/// Seconds since the epoch (`start.at`) of the compiled trip.
pub type Secs = i64;

/// "No earliest time": far enough in the past for any trip.
pub const NEVER_BEFORE: Secs = i64::MIN / 4;
/// "No latest time": far enough in the future for any trip.
pub const NEVER_AFTER: Secs = i64::MAX / 4;

/// Why a trip could not be compiled.
#[derive(Debug, Error, PartialEq)]
pub enum CompileError {
    /// A place id that does not exist.
    #[error("unknown place `{0}`")]
    UnknownPlace(String),
    /// A location that the explicit travel matrix lacks.
    #[error("the travel matrix has no row for location `{0}`")]
    MissingMatrixRow(String),
    /// A trip without events.
    #[error("the trip has no events")]
    NoEvents,
    /// A trip whose routing engine was not asked yet (`travel::resolve` first).
    #[error("the trip's routing engine ({0}) was not asked for the travel matrix before planning")]
    UnresolvedEngine(String),
    /// A category event whose candidates are not found yet.
    #[error(
        "event `{0}` has a category but no candidates yet: run `evplan enrich TRIP --osm INDEX`"
    )]
    Unresolved(String),
}

/// The kind of an event, as the evaluator needs it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Fixed start and end.
    Fixed,
    /// A duration within a window.
    Flexible,
    /// A night: splits days.
    Separator,
}

/// One event's times, packed for the evaluator's inner loop.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    /// The kind.
    pub kind: Kind,
    /// Earliest begin of the stay (fixed: start; separator: [`NEVER_BEFORE`]).
    pub open: Secs,
    /// Latest begin of the stay (fixed: start; flexible: latest − duration;
    /// separator: min(latest_arrival, earliest_departure − min_duration), before walking).
    pub close: Secs,
    /// Length of the stay (fixed: end − start; separator: min_duration).
    pub dur: Secs,
    /// Separator: the car leaves at this time. Others: unused (0).
    pub depart: Secs,
    /// Position among the fixed events by start time, or −1.
    pub fixed_rank: i32,
    /// Position among the separators in file order, or −1.
    pub sep_rank: i32,
}

/// One event with its names and possible locations.
#[derive(Debug, Clone, PartialEq)]
pub struct Ev {
    /// Event id.
    pub id: String,
    /// Name for people.
    pub name: String,
    /// Location indices it can take place at (one unless typed).
    pub cands: Vec<usize>,
}

/// One location the car can go to.
#[derive(Debug, Clone, PartialEq)]
pub struct Loc {
    /// Location id: a place id, an event id, or `event#k`.
    pub id: String,
    /// Name for people.
    pub name: String,
    /// Where it is.
    pub coord: Coord,
    /// The charger chosen here, if any.
    pub charge: Option<ChargeSite>,
}

/// The weights of f, normalised to sum 1 (DESIGN §5).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weights {
    /// w_d.
    pub distance: f64,
    /// w_t.
    pub time: f64,
    /// w_c.
    pub charge: f64,
    /// ε.
    pub epsilon: f64,
    /// w_m: what charging costs (not part of the sum to 1).
    pub cost: f64,
}

/// N_D and N_T of DESIGN §5 (km and minutes), with the lower bounds used.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Normalisers {
    /// N_D, km (≥ 1).
    pub distance_km: f64,
    /// N_T, minutes (≥ 1).
    pub day_minutes: f64,
    /// N_M, currency units (> 0): docs/normalisers.md.
    pub money: f64,
}

/// A compiled trip.
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    /// The trip's name.
    pub name: String,
    /// Second 0: `start.at`.
    pub epoch: NaiveDateTime,
    /// All locations; see docs/model.md.
    pub locs: Vec<Loc>,
    /// Walk seconds per location (0 where there is no charger).
    pub walk_s: Vec<Secs>,
    /// Charging rate per location, km per second (0 where there is no charger);
    /// with a curve, the charger's power before the curve (an upper bound).
    pub rate: Vec<f64>,
    /// Price per km of range gained, per location (price per kWh × kWh per km; 0: free).
    pub price_km: Vec<f64>,
    /// Fee per charging session, per location (0: none).
    pub fee: Vec<f64>,
    /// Some charger costs money (set by [`compile`] with `price_km`, `fee`).
    pub has_prices: bool,
    /// The charging curve per location; `None`: flat at `rate`.
    pub profile: Vec<Option<Profile>>,
    /// Some location has a profile (set by [`compile`] with `profile`).
    pub has_curves: bool,
    /// Road km and driving seconds between locations.
    pub matrix: Matrix,
    /// Events in the file's order.
    pub events: Vec<Ev>,
    /// Their windows, same order.
    pub windows: Vec<Window>,
    /// The start place's location.
    pub start_loc: usize,
    /// The start place id.
    pub start_place: String,
    /// The end place's location.
    pub end_loc: usize,
    /// The end place id.
    pub end_place: String,
    /// Deadline for arriving at the end.
    pub end_latest: Secs,
    /// k at the start, km.
    pub k0: f64,
    /// k_max, km.
    pub kmax: f64,
    /// k_min (the reserve), km.
    pub kmin: f64,
    /// Range used per driven km.
    pub factor: f64,
    /// Energy per km of range, kWh (consumption / 100): prices charging.
    pub kwh_per_km: f64,
    /// Objective weights.
    pub weights: Weights,
    /// N_D, N_T (set by `solve::prepare` from the BFD plan).
    pub norm: Normalisers,
    /// Lower bounds on D and T.
    pub bounds: LowerBounds,
    /// Number of days (separators + 1).
    pub days: usize,
    /// Time-fixed events (fixed and separators) in their forced order.
    pub skeleton: Vec<usize>,
}

impl Instance {
    /// Number of events.
    pub fn n(&self) -> usize {
        self.events.len()
    }

    /// The instant of a compiled time.
    pub fn at(&self, s: Secs) -> NaiveDateTime {
        self.epoch + chrono::TimeDelta::seconds(s)
    }

    /// True when location `l` has a charger.
    pub fn can_charge(&self, l: usize) -> bool {
        self.rate[l] > 0.0
    }

    /// Range gained at location `l` from range `k` over `secs` plugged
    /// seconds, up to a full battery (docs/model.md, "Charging").
    #[inline(always)]
    pub fn gain(&self, l: usize, k: f64, secs: Secs) -> f64 {
        match &self.profile[l] {
            None => (self.kmax - k).min(self.rate[l] * secs as f64).max(0.0),
            Some(p) => p.gain(k, secs as f64).min(self.kmax - k).max(0.0),
        }
    }

    /// What `eval::Summary` takes as a stop's gain: rate × plugged time
    /// (the cap at a full battery is the summary's) when charging is flat,
    /// the curve's gain from `k` otherwise (then the summary is an estimate).
    #[inline]
    pub fn potential_gain(&self, l: usize, k: f64, secs: Secs) -> f64 {
        match &self.profile[l] {
            None => self.rate[l] * secs as f64,
            Some(p) => p.gain(k.max(self.kmin), secs as f64),
        }
    }

    /// What one session that gains `gain_km` costs at location `l`.
    #[inline(always)]
    pub fn session_cost(&self, l: usize, gain_km: f64) -> f64 {
        self.fee[l] + self.price_km[l] * gain_km
    }

    /// True when some charger costs money and the objective weighs it.
    #[inline]
    pub fn prices_matter(&self) -> bool {
        self.weights.cost > 0.0 && self.has_prices
    }

    /// What the usable battery (k_max − k_min) costs at the trip's dearest
    /// charger, fee included; 1 when charging is free everywhere. The scale
    /// of N_M (docs/normalisers.md).
    pub fn money_scale(&self) -> f64 {
        let span = (self.kmax - self.kmin).max(0.0);
        let dearest = (0..self.locs.len())
            .filter(|&l| self.can_charge(l))
            .map(|l| self.session_cost(l, span))
            .fold(0.0, f64::max);
        if dearest > 0.0 { dearest } else { 1.0 }
    }

    /// True when some charger charges along a curve (not at a flat rate).
    #[inline]
    pub fn curved(&self) -> bool {
        self.has_curves
    }
}

/// Seconds of a date-time since the epoch.
fn secs(epoch: NaiveDateTime, t: NaiveDateTime) -> Secs {
    (t - epoch).num_seconds()
}

/// Compiles a validated trip. The normalisers are provisional (the lower
/// bounds, at least 1) until `solve::prepare` sets them from the BFD plan.
pub(crate) fn compile(trip: &Trip) -> Result<Instance, CompileError> {
    if trip.events.is_empty() {
        return Err(CompileError::NoEvents);
    }
    let epoch = trip.start.at;
    let mut locs: Vec<Loc> = Vec::new();
    let mut place_of: Vec<Option<usize>> = Vec::new();
    for (pi, p) in trip.places.iter().enumerate() {
        locs.push(Loc {
            id: p.id.clone(),
            name: p.name.clone(),
            coord: p.coord,
            charge: None,
        });
        place_of.push(Some(pi));
    }
    let place_loc = |id: &str| -> Result<usize, CompileError> {
        trip.places
            .iter()
            .position(|p| p.id == id)
            .ok_or_else(|| CompileError::UnknownPlace(id.to_string()))
    };
    let mut events = Vec::with_capacity(trip.events.len());
    let mut windows = Vec::with_capacity(trip.events.len());
    let mut sep_count = 0;
    for e in &trip.events {
        let mut site_loc = |site: &Site, id: String, name: &str| -> Result<usize, CompileError> {
            match site {
                Site::Place(p) => place_loc(p),
                Site::Coord(c) => {
                    locs.push(Loc {
                        id,
                        name: name.to_string(),
                        coord: *c,
                        charge: None,
                    });
                    place_of.push(None);
                    Ok(locs.len() - 1)
                }
            }
        };
        let cands = match e.location() {
            Location::Site(s) => vec![site_loc(s, e.id.clone(), &e.name)?],
            Location::Candidates(cs) => cs
                .iter()
                .enumerate()
                .map(|(k, c)| site_loc(&c.site, format!("{}#{k}", e.id), &c.name))
                .collect::<Result<_, _>>()?,
            Location::Category(_) => return Err(CompileError::Unresolved(e.id.clone())),
        };
        let w = match &e.kind {
            EventKind::Fixed { start, end, .. } => Window {
                kind: Kind::Fixed,
                open: secs(epoch, *start),
                close: secs(epoch, *start),
                dur: secs(*start, *end),
                depart: 0,
                fixed_rank: -1,
                sep_rank: -1,
            },
            EventKind::Flexible {
                duration,
                earliest,
                latest,
                ..
            } => {
                let dur = duration.num_seconds();
                Window {
                    kind: Kind::Flexible,
                    open: earliest.map_or(NEVER_BEFORE, |t| secs(epoch, t)),
                    close: latest.map_or(NEVER_AFTER, |t| secs(epoch, t) - dur),
                    dur,
                    depart: 0,
                    fixed_rank: -1,
                    sep_rank: -1,
                }
            }
            EventKind::Separator {
                latest_arrival,
                earliest_departure,
                min_duration,
                ..
            } => {
                let depart = secs(epoch, *earliest_departure);
                let min_dur = min_duration.num_seconds();
                sep_count += 1;
                Window {
                    kind: Kind::Separator,
                    open: NEVER_BEFORE,
                    close: secs(epoch, *latest_arrival).min(depart - min_dur),
                    dur: min_dur,
                    depart,
                    fixed_rank: -1,
                    sep_rank: sep_count - 1,
                }
            }
        };
        events.push(Ev {
            id: e.id.clone(),
            name: e.name.clone(),
            cands,
        });
        windows.push(w);
    }
    let start_loc = place_loc(&trip.start.place)?;
    let end_loc = place_loc(trip.end_place())?;

    let mut fixed: Vec<usize> = (0..windows.len())
        .filter(|&i| windows[i].kind == Kind::Fixed)
        .collect();
    fixed.sort_by_key(|&i| (windows[i].open, i));
    for (r, &i) in fixed.iter().enumerate() {
        windows[i].fixed_rank = r as i32;
    }
    let mut skeleton: Vec<usize> = (0..windows.len())
        .filter(|&i| windows[i].kind != Kind::Flexible)
        .collect();
    skeleton.sort_by_key(|&i| {
        let w = &windows[i];
        let key = if w.kind == Kind::Fixed {
            w.open
        } else {
            w.close
        };
        (key, w.kind == Kind::Fixed, i)
    });

    let matrix = match &trip.travel {
        None => Matrix::geographic(
            &locs.iter().map(|l| l.coord).collect::<Vec<_>>(),
            DEFAULT_DETOUR,
        ),
        Some(Travel::Geographic { detour }) => {
            Matrix::geographic(&locs.iter().map(|l| l.coord).collect::<Vec<_>>(), *detour)
        }
        Some(Travel::Matrix(m)) => {
            let rows = locs
                .iter()
                .map(|l| {
                    m.ids
                        .iter()
                        .position(|id| *id == l.id)
                        .ok_or_else(|| CompileError::MissingMatrixRow(l.id.clone()))
                })
                .collect::<Result<Vec<_>, _>>()?;
            Matrix::explicit(&rows, &m.distance_km, &m.duration_min)
        }
        Some(Travel::Engine(e)) => return Err(CompileError::UnresolvedEngine(e.url.clone())),
    };
    for (l, p) in locs.iter_mut().zip(&place_of) {
        let place = p.map(|pi| &trip.places[pi]);
        l.charge = charge::select(
            l.coord,
            place,
            &trip.stations,
            &trip.vehicle,
            &trip.preferences,
        );
    }
    // The start and end never charge (DESIGN §3); other stops at their locations may.
    let walk_s = locs
        .iter()
        .map(|l| l.charge.as_ref().map_or(0, |c| c.walk_s))
        .collect();
    let rate = locs
        .iter()
        .map(|l| l.charge.as_ref().map_or(0.0, |c| c.rate_km_per_s))
        .collect();
    let profile: Vec<Option<Profile>> = locs
        .iter()
        .map(|l| l.charge.as_ref().and_then(|c| c.profile.clone()))
        .collect();
    let has_curves = profile.iter().any(Option::is_some);
    let kwh_per_km = trip.vehicle.consumption_kwh_per_100km / 100.0;
    let tariffs: Vec<_> = locs
        .iter()
        .map(|l| l.charge.as_ref().map(|c| c.tariff).unwrap_or_default())
        .collect();
    let price_km = tariffs
        .iter()
        .map(|t| t.price_per_kwh.unwrap_or(0.0) * kwh_per_km)
        .collect();
    let fee: Vec<f64> = tariffs
        .iter()
        .map(|t| t.session_fee.unwrap_or(0.0))
        .collect();
    let has_prices = locs.iter().zip(&tariffs).any(|(l, t)| {
        l.charge.is_some()
            && (t.price_per_kwh.unwrap_or(0.0) > 0.0 || t.session_fee.unwrap_or(0.0) > 0.0)
    });

    let (wd, wt, wc) = trip.preferences.normalised_weights();
    let v = &trip.vehicle;
    let mut inst = Instance {
        name: trip.name.clone(),
        epoch,
        locs,
        walk_s,
        rate,
        price_km,
        fee,
        has_prices,
        profile,
        has_curves,
        matrix,
        events,
        windows,
        start_loc,
        start_place: trip.start.place.clone(),
        end_loc,
        end_place: trip.end_place().to_string(),
        end_latest: trip.end_latest().map_or(NEVER_AFTER, |t| secs(epoch, t)),
        k0: v.range_km,
        kmax: v.max_range_km,
        kmin: v.reserve_km,
        factor: v.consumption_factor,
        kwh_per_km,
        weights: Weights {
            distance: wd,
            time: wt,
            charge: wc,
            epsilon: trip.preferences.epsilon,
            cost: trip.preferences.cost,
        },
        norm: Normalisers {
            distance_km: 1.0,
            day_minutes: 1.0,
            money: 1.0,
        },
        bounds: LowerBounds::default(),
        days: sep_count as usize + 1,
        skeleton,
    };
    inst.bounds = bounds::lower_bounds(&inst);
    inst.norm = Normalisers {
        distance_km: inst.bounds.distance_km.max(1.0),
        day_minutes: inst.bounds.day_minutes.max(1.0),
        money: inst.money_scale(),
    };
    Ok(inst)
}
