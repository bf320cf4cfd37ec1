//! Tiny random trips and exhaustive enumeration, shared by tests/mip.rs and
//! tests/exact.rs (`#[path]` module).
#![allow(dead_code, clippy::manual_is_multiple_of, clippy::type_complexity)]

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use evplan::eval::{Stop, evaluate};
use evplan::instance::Instance;
use evplan::model::*;

/// 2026-12-14 00:00 + d days, h hours, m minutes.
pub fn day(d: i64, h: i64, m: i64) -> NaiveDateTime {
    let base = NaiveDate::from_ymd_opt(2026, 12, 14)
        .and_then(|d| d.and_hms_opt(0, 0, 0))
        .expect("date");
    base + TimeDelta::days(d) + TimeDelta::hours(h) + TimeDelta::minutes(m)
}

fn coord(rng: &mut ChaCha8Rng, scale: f64) -> Coord {
    Coord {
        lat: 49.0 + rng.random_range(-scale..scale),
        lon: 12.1 + rng.random_range(-scale..scale),
    }
}

/// A tiny random trip (3–6 events): separators, fixed and flexible events,
/// typed events, stations near some locations, often a tight battery, a
/// non-metric explicit matrix for every fourth seed. Many are infeasible.
pub fn tiny(seed: u64) -> Trip {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(3..=6usize);
    let seps = rng.random_range(0..=2usize).min(n - 2);
    let days = seps as i64 + 1;
    let scale = if seed % 3 == 0 { 0.35 } else { 0.05 };
    let home_charger = rng.random_bool(0.5).then(|| Charger {
        tariff: Default::default(),
        power_kw: 11.0,
        plug: "Type2".into(),
    });
    let places = vec![
        Place {
            id: "home".into(),
            name: "Home".into(),
            coord: Coord {
                lat: 49.0,
                lon: 12.1,
            },
            charger: home_charger,
        },
        Place {
            id: "hotel".into(),
            name: "Hotel".into(),
            coord: coord(&mut rng, scale),
            charger: None,
        },
    ];
    let mut sites: Vec<(String, Coord)> = places.iter().map(|p| (p.id.clone(), p.coord)).collect();
    let mut events = Vec::new();
    for s in 0..seps as i64 {
        let place = if rng.random_bool(0.5) {
            "home"
        } else {
            "hotel"
        };
        events.push(Event {
            id: format!("night{s}"),
            name: format!("Night {s}"),
            kind: EventKind::Separator {
                latest_arrival: day(s, 17, rng.random_range(0..300)),
                earliest_departure: day(s + 1, 7, rng.random_range(0..90)),
                min_duration: TimeDelta::hours(rng.random_range(8..=11)),
                location: Location::Site(Site::Place(place.into())),
            },
        });
    }
    for k in 0..n - seps {
        let (id, d) = (format!("e{k}"), rng.random_range(0..days));
        let kind = if rng.random_bool(0.3) {
            let start = day(d, 8, 15 * rng.random_range(0..40));
            let end = start + TimeDelta::minutes(rng.random_range(30..=90));
            sites.push((id.clone(), coord(&mut rng, scale)));
            EventKind::Fixed {
                start,
                end,
                location: Location::Site(Site::Coord(sites.last().expect("site").1)),
            }
        } else {
            let duration = TimeDelta::minutes(rng.random_range(15..=120));
            let earliest = rng
                .random_bool(0.5)
                .then(|| day(d, 8, rng.random_range(0..360)));
            let latest = rng.random_bool(0.5).then(|| {
                earliest.unwrap_or(day(d, 8, 0))
                    + duration
                    + TimeDelta::minutes(rng.random_range(30..600))
            });
            let location = if rng.random_bool(0.35) {
                let cands = (0..2)
                    .map(|c| {
                        sites.push((format!("{id}#{c}"), coord(&mut rng, scale)));
                        Candidate {
                            name: format!("{id} cand {c}"),
                            site: Site::Coord(sites.last().expect("site").1),
                            source: None,
                        }
                    })
                    .collect();
                Location::Candidates(cands)
            } else {
                sites.push((id.clone(), coord(&mut rng, scale)));
                Location::Site(Site::Coord(sites.last().expect("site").1))
            };
            EventKind::Flexible {
                duration,
                earliest,
                latest,
                location,
            }
        };
        let at = rng.random_range(0..=events.len());
        events.insert(
            at,
            Event {
                id,
                name: format!("Event {k}"),
                kind,
            },
        );
    }
    let mut stations = Vec::new();
    for (i, (_, c)) in sites.iter().enumerate().skip(1) {
        if rng.random_bool(0.45) {
            let power_kw = [11.0, 22.0, 50.0, 150.0][rng.random_range(0..4)];
            let at = Coord {
                lat: c.lat + rng.random_range(0.0005..0.003),
                lon: c.lon,
            };
            let plugs = vec![if power_kw > 22.0 { "CCS" } else { "Type2" }.to_string()];
            stations.push(Station {
                tariff: Default::default(),
                id: format!("st{i}"),
                name: format!("St {i}"),
                coord: at,
                power_kw,
                plugs,
                points: 2,
                source: None,
            });
        }
    }
    let max = rng.random_range(150.0..400.0);
    let reserve = rng.random_range(10.0..30.0);
    let range = if rng.random_bool(0.5) {
        reserve + rng.random_range(5.0..60.0)
    } else {
        rng.random_range(reserve..max)
    };
    let (wd, wt, wc): (f64, f64, f64) = (rng.random(), rng.random(), rng.random());
    let travel = (seed % 4 == 1).then(|| {
        let ids: Vec<String> = sites.iter().map(|s| s.0.clone()).collect();
        let m = ids.len();
        let km: Vec<Vec<f64>> = (0..m)
            .map(|a| {
                (0..m)
                    .map(|b| {
                        if a == b {
                            0.0
                        } else {
                            rng.random_range(1.0..40.0)
                        }
                    })
                    .collect()
            })
            .collect();
        let min = km
            .iter()
            .map(|r| r.iter().map(|&d| d * rng.random_range(0.8..2.5)).collect())
            .collect();
        Travel::Matrix(TravelMatrix {
            ids,
            distance_km: km,
            duration_min: min,
        })
    });
    Trip {
        format: FORMAT,
        name: format!("tiny {seed}"),
        vehicle: Vehicle {
            range_km: range,
            max_range_km: max,
            reserve_km: reserve,
            consumption_kwh_per_100km: 18.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: if seed % 5 == 0 { 1.2 } else { 1.0 },
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences {
            distance: wd,
            time: wt,
            charge: wc + 0.01,
            ..Preferences::default()
        },
        places,
        start: Start {
            place: "home".into(),
            at: day(0, 7, 0),
        },
        end: rng.random_bool(0.3).then(|| End {
            place: None,
            latest: Some(day(days - 1, 19, rng.random_range(0..240))),
        }),
        events,
        stations,
        travel,
    }
}

/// Exhaustive search: every visit order × candidate choice × charging set,
/// scored by the evaluator. Returns the feasible optimum and a sample of
/// feasible plans. (A plan that is late or breaks the order without
/// charging stays so with any charging, which only adds walks: pruned.)
pub fn enumerate(
    inst: &Instance,
    keep: impl Fn(&[Stop]) -> bool,
) -> (Option<(f64, Vec<Stop>)>, Vec<Vec<Stop>>) {
    let n = inst.n();
    let mut perms = vec![Vec::new()];
    for _ in 0..n {
        let mut next = Vec::new();
        for p in perms {
            for e in (0..n).filter(|e| !p.contains(e)) {
                next.push([p.clone(), vec![e]].concat());
            }
        }
        perms = next;
    }
    let mut best: Option<(f64, Vec<Stop>)> = None;
    let mut sample = Vec::new();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for perm in perms {
        let choices: usize = perm.iter().map(|&e| inst.events[e].cands.len()).product();
        for mut c in 0..choices {
            let mut route: Vec<Stop> = perm
                .iter()
                .map(|&e| {
                    let cands = &inst.events[e].cands;
                    let loc = cands[c % cands.len()];
                    c /= cands.len();
                    Stop::new(e, loc)
                })
                .collect();
            let plain = evaluate(inst, &route);
            if plain.late_s > 0 || plain.breaks > 0 || !keep(&route) {
                continue;
            }
            let chargers: Vec<usize> = (0..n)
                .filter(|&k| inst.can_charge(route[k].loc as usize))
                .collect();
            for mask in 0..(1u32 << chargers.len()) {
                for (b, &k) in chargers.iter().enumerate() {
                    route[k].charge = mask >> b & 1 == 1;
                }
                let cost = evaluate(inst, &route);
                if !cost.feasible() {
                    continue;
                }
                if sample.len() < 25 || rng.random_bool(0.02) {
                    sample.push(route.clone());
                }
                if best.as_ref().is_none_or(|b| cost.objective < b.0) {
                    best = Some((cost.objective, route.clone()));
                }
            }
        }
    }
    sample.shuffle(&mut rng);
    sample.truncate(25);
    (best, sample)
}
