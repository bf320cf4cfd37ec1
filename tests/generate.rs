//! The random trip generator: reproducibility, shape, stations, and that the
//! reference schedule it hands back is feasible by docs/model.md.

#[path = "generate/sim.rs"]
mod sim;

use std::collections::HashSet;

use chrono::{NaiveTime, Timelike};
use evplan::bench::generate::{City, GenParams, Generated, generate, generate_detailed};
use evplan::model::{EventKind, Location, Site, Trip};

/// A spread of sizes: (events, days); 0 days = random.
const SIZES: &[(usize, usize)] = &[
    (1, 1),
    (5, 1),
    (8, 2),
    (12, 0),
    (20, 3),
    (30, 5),
    (45, 0),
    (60, 5),
    (90, 7),
    (120, 0),
];

/// The generated trips of many seeds and sizes.
fn ensemble() -> Vec<(GenParams, Generated)> {
    let mut out = Vec::new();
    for (k, &(events, days)) in SIZES.iter().enumerate() {
        for seed in 0..6u64 {
            let p = GenParams::new(events, days, 1000 * k as u64 + seed);
            let g = generate_detailed(&p);
            out.push((p, g));
        }
    }
    out
}

fn separators(t: &Trip) -> usize {
    t.events
        .iter()
        .filter(|e| matches!(e.kind, EventKind::Separator { .. }))
        .count()
}

#[test]
fn same_seed_gives_the_same_trip() {
    for &(events, days) in SIZES {
        let p = GenParams::new(events, days, 42);
        assert_eq!(generate(&p), generate(&p), "{events} events, {days} days");
        assert_eq!(generate_detailed(&p), generate_detailed(&p));
    }
}

#[test]
fn different_seeds_give_different_trips() {
    for &(events, days) in SIZES {
        let a = generate(&GenParams::new(events, days, 1));
        let b = generate(&GenParams::new(events, days, 2));
        assert_ne!(a, b, "{events} events, {days} days");
    }
}

#[test]
fn event_counts_and_days_are_as_asked() {
    for (p, g) in ensemble() {
        let t = &g.trip;
        assert_eq!(t.events.len(), p.events, "{}", t.name);
        let days = separators(t) + 1;
        if p.days > 0 {
            assert_eq!(days, p.days, "{}", t.name);
        } else {
            assert!((1..=8).contains(&days), "{}: {days} days", t.name);
        }
        // Every day has at least one event besides its separator.
        assert!(t.events.len() >= 2 * days - 1);
    }
    // Too many days for the events are clamped.
    let t = generate(&GenParams::new(3, 9, 5));
    assert_eq!(t.events.len(), 3);
    assert_eq!(separators(&t), 1);
    // No events still gives one.
    assert_eq!(generate(&GenParams::new(0, 0, 5)).events.len(), 1);
}

#[test]
fn ids_follow_the_file_order() {
    for (_, g) in ensemble() {
        let t = &g.trip;
        let (mut e, mut n) = (0, 0);
        for ev in &t.events {
            if matches!(ev.kind, EventKind::Separator { .. }) {
                n += 1;
                assert_eq!(ev.id, format!("night-{n}"));
            } else {
                e += 1;
                assert_eq!(ev.id, format!("e{e}"));
            }
        }
        for (k, s) in t.stations.iter().enumerate() {
            assert_eq!(s.id, format!("st-{}", k + 1));
        }
        assert_eq!(t.format, 1);
        assert!(
            t.travel.is_none(),
            "generated trips use the geographic model"
        );
    }
}

#[test]
fn fixed_events_are_in_order_without_overlap_in_working_hours() {
    let open = NaiveTime::from_hms_opt(8, 0, 0).unwrap();
    let close = NaiveTime::from_hms_opt(19, 0, 0).unwrap();
    for (p, g) in ensemble() {
        let t = &g.trip;
        let days = separators(t) + 1;
        // Busy days may run late; up to 16 events a day stay in 08:00–19:00.
        let in_hours = p.events <= 16 * days;
        let mut last_end = t.start.at;
        for ev in &t.events {
            match &ev.kind {
                EventKind::Fixed { start, end, .. } => {
                    assert!(start < end, "{}", ev.id);
                    assert!(
                        *start >= last_end,
                        "{}: {} overlaps or is out of order",
                        t.name,
                        ev.id
                    );
                    assert_eq!(start.minute() % 5, 0);
                    if in_hours {
                        assert!(
                            start.time() >= open && end.time() <= close,
                            "{}: {}",
                            t.name,
                            ev.id
                        );
                        assert_eq!(start.date(), end.date());
                    }
                    last_end = *end;
                }
                EventKind::Separator {
                    latest_arrival,
                    earliest_departure,
                    min_duration,
                    ..
                } => {
                    assert!(
                        *latest_arrival >= last_end,
                        "{}: {} before a fixed event",
                        t.name,
                        ev.id
                    );
                    assert!(*earliest_departure - *latest_arrival >= *min_duration);
                    assert!(*min_duration >= chrono::TimeDelta::hours(6));
                    last_end = *earliest_departure;
                }
                EventKind::Flexible {
                    duration,
                    earliest,
                    latest,
                    location,
                } => {
                    assert!(*duration >= chrono::TimeDelta::minutes(5));
                    if let (Some(a), Some(b)) = (earliest, latest) {
                        assert!(*b - *a >= *duration, "{}: {}", t.name, ev.id);
                    }
                    if let Location::Candidates(c) = location {
                        assert!((2..=4).contains(&c.len()), "{}: {}", t.name, ev.id);
                    }
                }
            }
        }
    }
}

#[test]
fn the_mix_has_fixed_flexible_and_typed_events() {
    let (mut fixed, mut flexible, mut typed) = (0, 0, 0);
    for (_, g) in ensemble() {
        for ev in &g.trip.events {
            match &ev.kind {
                EventKind::Fixed { .. } => fixed += 1,
                EventKind::Flexible {
                    location: Location::Candidates(_),
                    ..
                } => typed += 1,
                EventKind::Flexible { .. } => flexible += 1,
                EventKind::Separator { .. } => {}
            }
        }
    }
    let all = f64::from(fixed + flexible + typed);
    let share = |n: i32| f64::from(n) / all;
    assert!(
        (0.28..0.42).contains(&share(fixed)),
        "fixed {}",
        share(fixed)
    );
    assert!(
        (0.14..0.26).contains(&share(typed)),
        "typed {}",
        share(typed)
    );
    assert!(share(flexible) > 0.35, "flexible {}", share(flexible));
}

#[test]
fn stations_have_realistic_powers_plugs_and_points() {
    for (_, g) in ensemble() {
        let t = &g.trip;
        let m = t.events.len() - separators(t);
        let n = t.stations.len();
        // 0.5–1.5 per event, more only for the ones the reference needs.
        let required = separators(t) + 2;
        assert!(
            n >= 1 && n as f64 <= (1.5 * m as f64).round().max(required as f64),
            "{}: {n} for {m}",
            t.name
        );
        assert!(
            n as f64 >= (0.5 * m as f64).round(),
            "{}: {n} for {m}",
            t.name
        );
        for s in &t.stations {
            assert!(
                [11.0, 22.0, 50.0, 150.0].contains(&s.power_kw),
                "{}",
                s.power_kw
            );
            assert!((1..=8).contains(&s.points));
            assert!(!s.plugs.is_empty());
            let set: HashSet<&str> = s.plugs.iter().map(String::as_str).collect();
            assert_eq!(set.len(), s.plugs.len(), "no duplicate plugs");
            assert!(set.iter().all(|p| ["CCS", "Type2", "CHAdeMO"].contains(p)));
            if s.power_kw <= 22.0 {
                assert_eq!(s.plugs, ["Type2"], "AC stations have Type2");
            } else {
                assert!(
                    set.contains("CCS") || set.contains("CHAdeMO"),
                    "DC needs a DC plug"
                );
            }
        }
    }
}

#[test]
fn every_station_is_within_its_intended_walk() {
    let (mut anchored, mut all) = (0, 0);
    for (_, g) in ensemble() {
        let t = &g.trip;
        assert_eq!(g.station_origins.len(), t.stations.len());
        let locations = sim::location_ids(t);
        for (s, o) in t.stations.iter().zip(&g.station_origins) {
            assert_eq!(s.id, o.station);
            all += 1;
            let Some(a) = &o.near else { continue };
            anchored += 1;
            assert!(
                locations.contains(&a.location),
                "{}: unknown {}",
                t.name,
                a.location
            );
            let coord = sim::location_coord(t, &a.location);
            assert_eq!(coord, Some(a.coord), "{}", a.location);
            let d = sim::haversine_km(s.coord, a.coord) * 1000.0;
            assert!(
                (d - a.walk_m).abs() < 3.0,
                "{}: {d} m vs {} m",
                s.id,
                a.walk_m
            );
            assert!((50.0..=500.0).contains(&a.walk_m), "{}", a.walk_m);
            assert!(d <= t.preferences.max_walk_m);
        }
    }
    assert!(
        anchored as f64 >= 0.8 * all as f64,
        "{anchored} of {all} anchored"
    );
}

#[test]
fn everything_lies_around_the_chosen_city() {
    for city in City::ALL {
        let mut p = GenParams::new(30, 3, 9);
        p.city = Some(city);
        let t = generate(&p);
        assert!(t.name.starts_with(&city.data().name));
        for c in sim::all_coords(&t) {
            let d = sim::haversine_km(city.data().centre, c);
            assert!(d < 20.0, "{city}: {d} km from the centre");
        }
    }
    // A random city: the seed picks several over an ensemble.
    let names: HashSet<String> = (0..40)
        .map(|s| {
            generate(&GenParams::new(6, 1, s))
                .name
                .split(':')
                .next()
                .unwrap_or("")
                .to_string()
        })
        .collect();
    assert!(names.len() >= 4, "{names:?}");
}

#[test]
fn the_reference_schedule_is_feasible() {
    for (_, g) in ensemble() {
        if let Err(e) = sim::check_reference(&g) {
            panic!("{}: {e}", g.trip.name);
        }
    }
}

#[test]
fn some_trips_need_charging_and_most_use_a_wallbox() {
    let mut need = 0;
    let mut wallbox = 0;
    let mut hotel = 0;
    for seed in 0..100 {
        let g = generate_detailed(&GenParams::new(20, 0, seed));
        let t = &g.trip;
        let usable = t.vehicle.range_km - t.vehicle.reserve_km;
        if sim::reference_km(&g) > usable {
            need += 1;
        }
        if t.places[0].charger.is_some() {
            wallbox += 1;
        }
        if t.places[0].id == "hotel" {
            hotel += 1;
            let places: Vec<_> = t
                .events
                .iter()
                .filter_map(|e| match (&e.kind, e.location()) {
                    (EventKind::Separator { .. }, Location::Site(Site::Place(p))) => {
                        Some(p.clone())
                    }
                    _ => None,
                })
                .collect();
            assert!(places.iter().all(|p| p == "hotel"));
        }
    }
    assert!(need >= 3, "only {need} of 100 trips need charging");
    assert!(need <= 80, "{need} of 100 trips need charging");
    assert!(wallbox >= 50, "{wallbox} of 100 homes have a wallbox");
    assert!(hotel >= 3, "{hotel} of 100 trips use a hotel");
}

#[test]
fn generated_trips_validate_without_errors() {
    for (_, g) in ensemble() {
        let errors: Vec<_> = evplan::model::validate::validate(&g.trip)
            .into_iter()
            .filter(|i| i.is_error())
            .collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", g.trip.name);
    }
}

/// The largest trips the validator accepts (2,000 events) stay under its
/// location limit too: the extra stations give way, the required ones stay.
#[test]
fn the_largest_trips_validate_within_the_location_limit() {
    use evplan::model::validate::{MAX_EVENTS, MAX_LOCATIONS, validate};
    for seed in 1..=3 {
        let g = generate_detailed(&GenParams::new(MAX_EVENTS, 0, seed));
        let t = &g.trip;
        let errors: Vec<_> = validate(t).into_iter().filter(|i| i.is_error()).collect();
        assert!(errors.is_empty(), "{}: {errors:#?}", t.name);
        let sites: usize = t
            .events
            .iter()
            .map(|e| match e.location() {
                Location::Candidates(cs) => cs.len(),
                Location::Site(_) => 1,
                Location::Category(_) => unreachable!("the generator makes no category events"),
            })
            .sum();
        let count = t.places.len() + sites + t.stations.len();
        assert!(count <= MAX_LOCATIONS, "{}: {count} locations", t.name);
        // The stations the reference charges at are all still there.
        if let Err(e) = sim::check_reference(&g) {
            panic!("{}: {e}", t.name);
        }
    }
}

#[test]
fn generated_trips_survive_a_toml_round_trip() {
    for (_, g) in ensemble().into_iter().step_by(3) {
        let text = evplan::io::to_toml(&g.trip);
        let loaded = match evplan::io::parse(&text, "generated.toml") {
            Ok(l) => l,
            Err(e) => panic!("{}: {e:?}\n{text}", g.trip.name),
        };
        assert_eq!(loaded.trip, g.trip, "{}", g.trip.name);
    }
}

#[test]
fn the_reference_schedule_is_feasible_for_the_evaluator() {
    use evplan::eval::{Stop, evaluate};
    for (_, g) in ensemble() {
        let inst = match evplan::solve::prepare(&g.trip) {
            Ok(i) => i,
            Err(e) => panic!("{}: {e}", g.trip.name),
        };
        let route: Vec<Stop> = g
            .reference
            .iter()
            .map(|r| {
                let ev = inst
                    .events
                    .iter()
                    .position(|e| e.id == r.event)
                    .expect("event");
                let loc = inst.events[ev].cands[r.candidate.unwrap_or(0)];
                if let Some(k) = r.candidate {
                    assert_eq!(inst.locs[loc].id, format!("{}#{k}", r.event));
                }
                Stop {
                    ev: ev as u32,
                    loc: loc as u32,
                    charge: r.charge,
                }
            })
            .collect();
        let cost = evaluate(&inst, &route);
        assert!(cost.feasible(), "{}: {cost:?}", g.trip.name);
    }
}

/// The bundled sample trips.
const SAMPLES: &[&str] = &["city-errands", "work-week", "intercity"];

fn load_sample(name: &str) -> Trip {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sample-trips")
        .join(format!("{name}.toml"));
    match evplan::io::load(&path) {
        Ok(l) => {
            assert!(l.warnings.is_empty(), "{name}: {:?}", l.warnings);
            l.trip
        }
        Err(e) => panic!("{name}: {e:?}"),
    }
}

#[test]
fn sample_trips_load_and_bfd_finds_a_feasible_plan() {
    for name in SAMPLES {
        let trip = load_sample(name);
        let inst = evplan::solve::prepare(&trip).expect("compiles");
        let route = evplan::solve::bfd::bfd_route(&inst);
        let cost = evplan::eval::evaluate(&inst, &route);
        assert!(cost.feasible(), "{name}: {cost:?}");
    }
}

#[test]
fn the_intercity_sample_cannot_be_done_without_charging() {
    let trip = load_sample("intercity");
    // Fixed events and separators in time order: any plan drives at least
    // this far (flexible stops only add to a leg, by the triangle inequality).
    let mut skeleton: Vec<(chrono::NaiveDateTime, evplan::model::Coord)> = Vec::new();
    for e in &trip.events {
        let at = match &e.kind {
            EventKind::Fixed { start, .. } => *start,
            EventKind::Separator { latest_arrival, .. } => *latest_arrival,
            EventKind::Flexible { .. } => continue,
        };
        skeleton.push((at, sim::location_coord(&trip, &e.id).expect("site")));
    }
    skeleton.sort_by_key(|(at, _)| *at);
    let home = trip.place("home").expect("home").coord;
    let mut km = 0.0;
    let mut here = home;
    for (_, c) in skeleton
        .iter()
        .chain(std::iter::once(&(trip.start.at, home)))
    {
        km += sim::haversine_km(here, *c) * 1.3;
        here = *c;
    }
    let v = &trip.vehicle;
    assert!(km > 2.5 * v.max_range_km, "{km} km");
    assert!(km > v.range_km - v.reserve_km);
    // ... and the solver's plan without its charging stops runs short.
    let inst = evplan::solve::prepare(&trip).expect("compiles");
    let mut route = evplan::solve::bfd::bfd_route(&inst);
    assert!(route.iter().any(|s| s.charge));
    for s in &mut route {
        s.charge = false;
    }
    assert!(evplan::eval::evaluate(&inst, &route).short_km > 0.0);
}
