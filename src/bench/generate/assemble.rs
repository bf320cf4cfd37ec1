//! Putting a generated trip together: places, events in file order with
//! their ids, stations, and the car's range checked against the reference.

use chrono::TimeDelta;
use rand::Rng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

use super::layout::{self, Base, Night};
use super::spec::{self, Spec, SpecKind, SpecSite};
use super::stations::{self, Loc, Required};
use super::vehicle::{self, EnergyStop};
use super::{City, GenParams, Generated, ReferenceStop};
use crate::model::validate::MAX_LOCATIONS;
use crate::model::{
    Candidate, Charger, End, Event, EventKind, Location, Place, Preferences, Site, Start, Trip,
};

/// The file format version generated trips carry (DESIGN §1).
const FORMAT: u32 = 1;

/// One entry of the chronological reference: an event spec or a night.
#[derive(Debug, Clone, Copy)]
enum Item {
    /// Index into the specs.
    Spec(usize),
    /// Index into the nights.
    Night(usize),
}

/// Builds the whole trip (`days` already clamped, `events` ≥ 1).
pub(super) fn build(
    rng: &mut ChaCha8Rng,
    p: &GenParams,
    city: City,
    events: usize,
    days: usize,
) -> Generated {
    let data = city.data();
    let nights_count = days - 1;
    let m = events - nights_count;

    // The night's place: home (usually with a wallbox) or a hotel.
    let hotel = days > 1 && rng.random_bool(0.15);
    let (base_area, base_coord) = spec::random_point(rng, data);
    let wallbox = !hotel && rng.random_bool(0.85);
    let street_charger = !hotel && !wallbox && rng.random_bool(0.7);
    let base_id = if hotel { "hotel" } else { "home" };
    let base = Place {
        id: base_id.to_string(),
        name: if hotel {
            format!("Hotel {base_area}")
        } else {
            "Home".to_string()
        },
        coord: base_coord,
        charger: wallbox.then(|| Charger {
            tariff: Default::default(),
            power_kw: 11.0,
            plug: "Type2".to_string(),
        }),
    };
    let office = rng.random_bool(0.35).then(|| {
        let (area, coord) = spec::random_point(rng, data);
        let place = Place {
            id: "office".to_string(),
            name: format!("Office ({area})"),
            coord,
            charger: None,
        };
        (place, area)
    });

    let mut vehicle = vehicle::draw(rng);
    let preferences = Preferences::default();
    let walk_m = preferences.max_walk_m + preferences.backup_buffer_m;
    let walk_max =
        TimeDelta::seconds((walk_m / 1000.0 / preferences.walk_speed_kmh * 3600.0).ceil() as i64);
    let start_at = layout::at(p.start_date, 7 * 60 + 15 * rng.random_range(0..=4));

    let office_site = office
        .as_ref()
        .map(|(o, area)| (o.id.as_str(), area.as_str(), o.coord));
    let shares = (p.fixed_share, p.typed_share);
    let mut specs = spec::draw_specs(rng, data, m, days, shares, office_site, start_at);
    let night_walk = if hotel || street_charger {
        walk_max
    } else {
        TimeDelta::zero()
    };
    let base_view = Base {
        coord: base_coord,
        night_walk,
    };
    let lay = layout::lay_out(rng, &mut specs, days, start_at, base_view, walk_max);
    let end_latest = layout::end_deadline(rng, lay.end_arrival);
    let last_date = lay.end_arrival.date().max(start_at.date());
    layout::draw_windows(rng, &mut specs, last_date);

    // File order: chronological, with the flexible events shuffled among
    // their own slots (fixed events and separators stay in time order).
    let mut chrono_items = Vec::with_capacity(events);
    for (d, order) in lay.days.iter().enumerate() {
        chrono_items.extend(order.iter().map(|&i| Item::Spec(i)));
        if d < lay.nights.len() {
            chrono_items.push(Item::Night(d));
        }
    }
    let mut file_items = chrono_items.clone();
    let slots: Vec<usize> = (0..file_items.len())
        .filter(|&k| matches!(file_items[k], Item::Spec(i) if specs[i].kind != SpecKind::Fixed))
        .collect();
    let mut flexible: Vec<Item> = slots.iter().map(|&k| file_items[k]).collect();
    flexible.shuffle(rng);
    for (&k, item) in slots.iter().zip(flexible) {
        file_items[k] = item;
    }
    let mut ids = vec![String::new(); specs.len()];
    let mut next = 1;
    for item in &file_items {
        if let Item::Spec(i) = *item {
            ids[i] = format!("e{next}");
            next += 1;
        }
    }
    let night_id = |d: usize| format!("night-{}", d + 1);

    let trip_events: Vec<Event> = file_items
        .iter()
        .map(|item| match *item {
            Item::Spec(i) => spec_event(&specs[i], &ids[i]),
            Item::Night(d) => night_event(&lay.nights[d], &night_id(d), base_id),
        })
        .collect();

    // Stations: the ones the reference needs, then extras near locations.
    let base_loc = Loc {
        id: base_id.to_string(),
        coord: base_coord,
        area: base_area,
    };
    let mut required = Vec::new();
    for i in chrono_items.iter().filter_map(|it| match it {
        Item::Spec(i) if specs[*i].charge => Some(*i),
        _ => None,
    }) {
        required.push(Required {
            loc: location_of(&specs[i], &ids[i], specs[i].chosen),
            walk_m: (100.0, 400.0),
            powers: &[22.0, 50.0, 50.0, 150.0],
            label: "Car park",
        });
    }
    if hotel {
        required.push(Required {
            loc: base_loc.clone(),
            walk_m: (50.0, 250.0),
            powers: &[22.0, 50.0],
            label: "Hotel car park",
        });
    } else if street_charger {
        required.push(Required {
            loc: base_loc.clone(),
            walk_m: (100.0, 300.0),
            powers: &[11.0, 22.0],
            label: "Street charger",
        });
    }
    let mut locs = vec![base_loc];
    for (i, s) in specs.iter().enumerate() {
        for k in 0..s.sites.len() {
            let loc = location_of(s, &ids[i], k);
            if !locs.iter().any(|l| l.id == loc.id) {
                locs.push(loc);
            }
        }
    }
    let target = ((m as f64) * rng.random_range(0.5..=1.5)).round() as usize;
    // Never more locations than the validator accepts (MAX_LOCATIONS): on
    // the largest trips the extra stations give way. The draw above is kept,
    // so every smaller trip is unchanged.
    let used = 1
        + usize::from(office.is_some())
        + nights_count
        + specs.iter().map(|s| s.sites.len()).sum::<usize>();
    let target = target
        .min(MAX_LOCATIONS.saturating_sub(used))
        .max(required.len())
        .max(1);
    let (trip_stations, station_origins) =
        stations::place(rng, data, &locs, &required, target, &vehicle.plugs);

    // The car's range: raised where the reference would fall short.
    let energy: Vec<EnergyStop> = chrono_items
        .iter()
        .map(|item| match *item {
            Item::Spec(i) => EnergyStop {
                coord: specs[i].chosen_coord(),
                charge: specs[i].charge.then_some((None, specs[i].duration)),
            },
            Item::Night(d) => {
                let n = &lay.nights[d];
                let plugged = n.earliest_departure - n.latest_arrival;
                let private = base.charger.as_ref().map(|c| c.power_kw);
                EnergyStop {
                    coord: base_coord,
                    charge: (private.is_some() || night_walk > TimeDelta::zero())
                        .then_some((private, plugged)),
                }
            }
        })
        .chain(std::iter::once(EnergyStop {
            coord: base_coord,
            charge: None,
        }))
        .collect();
    vehicle::ensure_range(
        &mut vehicle,
        base_coord,
        &energy,
        &trip_stations,
        preferences.max_walk_m,
    );

    let reference = chrono_items
        .iter()
        .map(|item| match *item {
            Item::Spec(i) => ReferenceStop {
                event: ids[i].clone(),
                candidate: (specs[i].kind == SpecKind::Typed).then_some(specs[i].chosen),
                begin: specs[i].begin,
                end: specs[i].end,
                charge: specs[i].charge,
            },
            Item::Night(d) => ReferenceStop {
                event: night_id(d),
                candidate: None,
                begin: lay.nights[d].latest_arrival,
                end: lay.nights[d].earliest_departure,
                charge: energy_charges_at_night(&base, night_walk),
            },
        })
        .collect();

    let mut places = vec![base];
    places.extend(office.map(|(o, _)| o));
    let trip = Trip {
        format: FORMAT,
        name: format!(
            "{}: {events} events, {days} day{} (seed {})",
            data.name,
            if days == 1 { "" } else { "s" },
            p.seed
        ),
        vehicle,
        preferences,
        places,
        start: Start {
            place: base_id.to_string(),
            at: start_at,
        },
        end: end_latest.map(|latest| End {
            place: Some(base_id.to_string()),
            latest: Some(latest),
        }),
        events: trip_events,
        stations: trip_stations,
        travel: None,
    };
    Generated {
        trip,
        reference,
        station_origins,
    }
}

/// Whether the reference charges overnight at the base.
fn energy_charges_at_night(base: &Place, night_walk: TimeDelta) -> bool {
    base.charger.is_some() || night_walk > TimeDelta::zero()
}

/// The location of site `k` of a spec, as an anchor for stations.
fn location_of(spec: &Spec, id: &str, k: usize) -> Loc {
    let site = &spec.sites[k];
    let id = match (&site.place, spec.kind) {
        (Some(place), _) => place.clone(),
        (None, SpecKind::Typed) => format!("{id}#{k}"),
        (None, _) => id.to_string(),
    };
    Loc {
        id,
        coord: site.coord,
        area: site.area.clone(),
    }
}

/// A site as a model location.
fn site_of(site: &SpecSite) -> Site {
    match &site.place {
        Some(place) => Site::Place(place.clone()),
        None => Site::Coord(site.coord),
    }
}

/// The model event of a spec.
fn spec_event(spec: &Spec, id: &str) -> Event {
    let kind = match spec.kind {
        SpecKind::Fixed => EventKind::Fixed {
            start: spec.begin,
            end: spec.end,
            location: Location::Site(site_of(&spec.sites[0])),
        },
        SpecKind::Flexible | SpecKind::Typed => {
            let location = if spec.kind == SpecKind::Typed {
                Location::Candidates(
                    spec.sites
                        .iter()
                        .map(|s| Candidate {
                            name: s.name.clone(),
                            site: site_of(s),
                            source: None,
                        })
                        .collect(),
                )
            } else {
                Location::Site(site_of(&spec.sites[0]))
            };
            EventKind::Flexible {
                duration: spec.duration,
                earliest: spec.window.0,
                latest: spec.window.1,
                location,
            }
        }
    };
    Event {
        id: id.to_string(),
        name: spec.name.clone(),
        kind,
    }
}

/// The separator event of a night at `place`.
fn night_event(night: &Night, id: &str, place: &str) -> Event {
    Event {
        id: id.to_string(),
        name: if place == "hotel" {
            "Night at the hotel".to_string()
        } else {
            "Night at home".to_string()
        },
        kind: EventKind::Separator {
            latest_arrival: night.latest_arrival,
            earliest_departure: night.earliest_departure,
            min_duration: night.min_duration,
            location: Location::Site(Site::Place(place.to_string())),
        },
    }
}
