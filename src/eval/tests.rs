//! One test per rule of DESIGN §3 and §4 (docs/model.md), on tiny trips with
//! an explicit travel matrix so that every number can be checked by hand.

use chrono::{NaiveDate, NaiveDateTime, TimeDelta};

use super::*;
use crate::charge::walk_secs;
use crate::instance::compile;
use crate::model::{
    Charger, Coord, Event, EventKind, Location, Place, Preferences, Site, Start, Station, Travel,
    TravelMatrix, Trip, Vehicle,
};
use crate::travel::haversine_km;

fn at(h: u32, m: u32) -> NaiveDateTime {
    day_at(14, h, m)
}

fn day_at(d: u32, h: u32, m: u32) -> NaiveDateTime {
    NaiveDate::from_ymd_opt(2026, 12, d)
        .and_then(|x| x.and_hms_opt(h, m, 0))
        .expect("valid time")
}

const A: Coord = Coord {
    lat: 49.0,
    lon: 12.1,
};
const B: Coord = Coord {
    lat: 49.0,
    lon: 12.2,
};
const HOME: Coord = Coord {
    lat: 49.0,
    lon: 12.0,
};
/// About 300 m north of A.
const NEAR_A: Coord = Coord {
    lat: 49.0027,
    lon: 12.1,
};

/// home, a, b with 10 km / 10 min between each pair.
fn trip(events: Vec<Event>) -> Trip {
    let ids = vec!["home".to_string(), "a".to_string(), "b".to_string()];
    let d = vec![
        vec![0.0, 10.0, 10.0],
        vec![10.0, 0.0, 10.0],
        vec![10.0, 10.0, 0.0],
    ];
    Trip {
        format: 1,
        name: "t".into(),
        vehicle: Vehicle {
            range_km: 100.0,
            max_range_km: 200.0,
            reserve_km: 20.0,
            consumption_kwh_per_100km: 20.0,
            max_dc_kw: 100.0,
            max_ac_kw: 11.0,
            plugs: vec!["CCS".into(), "Type2".into()],
            consumption_factor: 1.0,
            curves: Default::default(),
            preset: None,
        },
        preferences: Preferences::default(),
        places: vec![Place {
            id: "home".into(),
            name: "Home".into(),
            coord: HOME,
            charger: None,
        }],
        start: Start {
            place: "home".into(),
            at: at(8, 0),
        },
        end: None,
        events,
        stations: vec![Station {
            tariff: Default::default(),
            id: "st-a".into(),
            name: "A park".into(),
            coord: NEAR_A,
            power_kw: 150.0,
            plugs: vec!["CCS".into()],
            points: 2,
            source: None,
        }],
        travel: Some(Travel::Matrix(TravelMatrix {
            ids,
            distance_km: d.clone(),
            duration_min: d,
        })),
    }
}

fn site(id: &str) -> Location {
    match id {
        "a" => Location::Site(Site::Coord(A)),
        "b" => Location::Site(Site::Coord(B)),
        p => Location::Site(Site::Place(p.into())),
    }
}

fn fixed(id: &str, start: NaiveDateTime, end: NaiveDateTime) -> Event {
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Fixed {
            start,
            end,
            location: site(id),
        },
    }
}

fn flexible(
    id: &str,
    minutes: i64,
    earliest: Option<NaiveDateTime>,
    latest: Option<NaiveDateTime>,
) -> Event {
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Flexible {
            duration: TimeDelta::minutes(minutes),
            earliest,
            latest,
            location: site(id),
        },
    }
}

fn night(
    id: &str,
    latest_arrival: NaiveDateTime,
    earliest_departure: NaiveDateTime,
    hours: i64,
) -> Event {
    Event {
        id: id.into(),
        name: id.into(),
        kind: EventKind::Separator {
            latest_arrival,
            earliest_departure,
            min_duration: TimeDelta::hours(hours),
            location: site("home"),
        },
    }
}

/// The route visiting the trip's events in file order at their only location.
fn in_order(inst: &Instance) -> Vec<Stop> {
    (0..inst.n())
        .map(|i| Stop::new(i, inst.events[i].cands[0]))
        .collect()
}

fn secs(h: u32, m: u32) -> i64 {
    (at(h, m) - at(8, 0)).num_seconds()
}

fn visits(inst: &Instance, route: &[Stop]) -> (Cost, Vec<Visit>) {
    let mut v = Vec::new();
    let c = simulate(inst, route, &mut v);
    (c, v)
}

fn walk_a(trip: &Trip) -> i64 {
    walk_secs(&trip.preferences, haversine_km(A, NEAR_A) * 1000.0)
}

#[test]
fn fixed_event_holds_its_times_and_the_car_waits() {
    let t = trip(vec![fixed("a", at(9, 0), at(10, 0))]);
    let inst = compile(&t).expect("compiles");
    let (c, v) = visits(&inst, &in_order(&inst));
    assert!(c.feasible());
    assert_eq!(
        (v[0].arrive, v[0].begin, v[0].end, v[0].depart),
        (secs(8, 10), secs(9, 0), secs(10, 0), secs(10, 0))
    );
    assert_eq!(v[1].arrive, secs(10, 10), "back home 10 min later");
    // Shown: the car waits at home, leaving 08:50.
    let r = Report::new(&inst, &in_order(&inst));
    assert_eq!(r.start_depart, secs(8, 50));
    assert_eq!(r.stops[0].visit.arrive, secs(9, 0));
}

#[test]
fn arriving_after_a_fixed_start_is_late() {
    let mut t = trip(vec![fixed("a", at(9, 0), at(10, 0))]);
    t.start.at = at(8, 55);
    let inst = compile(&t).expect("compiles");
    let c = evaluate(&inst, &in_order(&inst));
    assert_eq!(c.late_s, 300);
    assert!(!c.feasible());
}

#[test]
fn flexible_waits_for_its_window_and_is_late_after_it() {
    let t = trip(vec![flexible("a", 30, Some(at(9, 30)), Some(at(11, 0)))]);
    let inst = compile(&t).expect("compiles");
    let (c, v) = visits(&inst, &in_order(&inst));
    assert!(c.feasible());
    assert_eq!(
        (v[0].begin, v[0].end, v[0].depart),
        (secs(9, 30), secs(10, 0), secs(10, 0))
    );

    let t = trip(vec![flexible("a", 30, Some(at(9, 30)), Some(at(9, 50)))]);
    let inst = compile(&t).expect("compiles");
    let c = evaluate(&inst, &in_order(&inst));
    assert_eq!(c.late_s, 600, "must begin by 09:20 to end by 09:50");

    let t = trip(vec![flexible("a", 30, None, None)]);
    let inst = compile(&t).expect("compiles");
    let (_, v) = visits(&inst, &in_order(&inst));
    assert_eq!(
        (v[0].begin, v[0].end),
        (secs(8, 10), secs(8, 40)),
        "no window: at once"
    );
}

#[test]
fn separator_latest_arrival_min_duration_and_departure() {
    let ok = trip(vec![
        fixed("a", at(17, 0), at(17, 50)),
        night("night", at(19, 0), day_at(15, 7, 0), 10),
        flexible("b", 60, None, None),
    ]);
    let inst = compile(&ok).expect("compiles");
    let (c, v) = visits(&inst, &in_order(&inst));
    assert!(c.feasible());
    assert_eq!(v[1].arrive, secs(18, 0));
    assert_eq!(
        v[1].depart,
        (day_at(15, 7, 0) - at(8, 0)).num_seconds(),
        "leaves at earliest departure"
    );
    assert_eq!((v[0].day, v[1].day, v[2].day, v[3].day), (1, 1, 2, 2));
    // T: day 1 closes at 18:00 (10 h after 08:00), day 2 at 08:20 (80 min after 07:00).
    assert_eq!(c.day_s, 10 * 3600 + 80 * 60);

    let late = trip(vec![
        fixed("a", at(17, 0), at(19, 20)),
        night("night", at(19, 0), day_at(15, 7, 0), 10),
    ]);
    let inst = compile(&late).expect("compiles");
    assert_eq!(
        evaluate(&inst, &in_order(&inst)).late_s,
        30 * 60,
        "arrives 19:30, latest 19:00"
    );

    let short = trip(vec![
        fixed("a", at(17, 0), at(17, 50)),
        night("night", at(19, 0), day_at(15, 7, 0), 14),
    ]);
    let inst = compile(&short).expect("compiles");
    assert_eq!(
        evaluate(&inst, &in_order(&inst)).late_s,
        3600,
        "14 h before 07:00 means by 17:00"
    );
}

#[test]
fn range_below_the_reserve_is_a_shortfall_everywhere_including_the_end() {
    let mut t = trip(vec![flexible("a", 10, None, None)]);
    t.vehicle.range_km = 35.0;
    let inst = compile(&t).expect("compiles");
    let (c, v) = visits(&inst, &in_order(&inst));
    assert_eq!(v[0].range_km, 25.0);
    assert!(
        (v[1].short_km - 5.0).abs() < 1e-9,
        "35 − 20 km = 15 < 20 at the end"
    );
    assert!(!c.feasible());
}

#[test]
fn charging_adds_the_walk_on_both_sides_and_counts_waiting_as_plugged() {
    let t = trip(vec![fixed("a", at(9, 0), at(10, 0))]);
    let inst = compile(&t).expect("compiles");
    let w = walk_a(&t);
    assert!(w > 0);
    assert_eq!(inst.walk_s[inst.events[0].cands[0]], w);
    let mut route = in_order(&inst);
    route[0].charge = true;
    let (c, v) = visits(&inst, &route);
    assert!(c.feasible());
    assert_eq!(v[0].arrive, secs(8, 10));
    assert_eq!((v[0].begin, v[0].end), (secs(9, 0), secs(10, 0)));
    assert_eq!(v[0].depart, secs(10, 0) + w);
    // 150 kW station, car takes 100 kW DC: 500 km/h at 20 kWh/100 km, capped by k_max.
    let plugged_h = (v[0].depart - v[0].arrive) as f64 / 3600.0;
    assert!(500.0 * plugged_h > 110.0);
    assert!(
        (v[0].gain_km - (200.0 - 90.0)).abs() < 1e-9,
        "capped at k_max: 90 + 110 = 200"
    );
    assert_eq!(c.charges, 1);
    assert_eq!(v[1].arrive, secs(10, 10) + w);
}

#[test]
fn the_walk_can_make_the_driver_late() {
    let mut t = trip(vec![fixed("a", at(9, 0), at(10, 0))]);
    t.start.at = at(8, 48);
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    assert!(evaluate(&inst, &route).feasible());
    route[0].charge = true;
    let c = evaluate(&inst, &route);
    assert_eq!(c.late_s, (walk_a(&t) - 120).max(0));
    assert!(c.late_s > 0);
}

#[test]
fn gain_is_power_times_plugged_time_when_below_capacity() {
    let mut t = trip(vec![flexible("a", 6, None, None)]);
    t.vehicle.max_dc_kw = 50.0;
    t.vehicle.max_range_km = 1000.0;
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    route[0].charge = true;
    let (_, v) = visits(&inst, &route);
    let plugged = (v[0].depart - v[0].arrive) as f64;
    assert_eq!(plugged as i64, 6 * 60 + 2 * walk_a(&t));
    // 50 kW (car's DC cap) at 20 kWh/100 km = 250 km/h.
    assert!((v[0].gain_km - 250.0 * plugged / 3600.0).abs() < 1e-9);
}

#[test]
fn ac_station_is_capped_by_the_car_ac_limit() {
    let mut t = trip(vec![flexible("a", 60, None, None)]);
    t.stations[0].power_kw = 22.0;
    t.stations[0].plugs = vec!["Type2".into()];
    t.vehicle.max_range_km = 1000.0;
    let inst = compile(&t).expect("compiles");
    let l = inst.events[0].cands[0];
    assert_eq!(inst.locs[l].charge.as_ref().map(|c| c.power_kw), Some(11.0));
    assert!(
        (inst.rate[l] * 3600.0 - 55.0).abs() < 1e-9,
        "11 kW at 20 kWh/100 km = 55 km/h"
    );
}

#[test]
fn no_charging_at_start_or_end_and_none_without_a_charger() {
    let mut t = trip(vec![flexible("b", 60, None, None)]);
    t.places[0].charger = Some(Charger {
        tariff: Default::default(),
        power_kw: 11.0,
        plug: "Type2".into(),
    });
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    let (c, v) = visits(&inst, &route);
    assert_eq!(
        v[0].range_km, 90.0,
        "nothing gained at the start despite the wallbox"
    );
    assert_eq!(c.end_range_km, 80.0, "nor at the end");
    route[0].charge = true; // b has no station within walking distance
    let c = evaluate(&inst, &route);
    assert_eq!(c.breaks, 1);
    assert_eq!(c.charges, 0);
}

#[test]
fn private_charger_at_a_separator_charges_overnight_without_walk() {
    let mut t = trip(vec![
        fixed("a", at(17, 0), at(17, 50)),
        night("night", at(19, 0), day_at(15, 7, 0), 10),
        flexible("b", 60, None, None),
    ]);
    t.places[0].charger = Some(Charger {
        tariff: Default::default(),
        power_kw: 11.0,
        plug: "Type2".into(),
    });
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    route[1].charge = true;
    let (c, v) = visits(&inst, &route);
    assert!(c.feasible());
    assert_eq!(v[1].walk_s, 0);
    assert_eq!(
        v[1].gain_km,
        200.0 - 80.0,
        "13 h at 11 kW fills the battery"
    );
}

#[test]
fn fixed_events_out_of_order_break_a_rule() {
    let t = trip(vec![
        fixed("a", at(9, 0), at(10, 0)),
        fixed("b", at(11, 0), at(12, 0)),
    ]);
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    route.swap(0, 1);
    let c = evaluate(&inst, &route);
    assert!(c.breaks >= 1);
    assert!(!c.feasible());
}

#[test]
fn objective_follows_the_formula() {
    let t = trip(vec![flexible("a", 60, None, None)]);
    let inst = compile(&t).expect("compiles");
    let c = evaluate(&inst, &in_order(&inst));
    let w = inst.weights;
    let expected = w.distance * 20.0 / inst.norm.distance_km
        + w.time * 80.0 / inst.norm.day_minutes
        + w.charge * (200.0 - 80.0) / (200.0 - 20.0);
    assert!((c.objective - expected).abs() < 1e-12);
    assert_eq!(c.day_s, 80 * 60);
}

#[test]
fn greedy_planner_charges_only_what_is_needed_when_charge_weight_is_zero() {
    let mut t = trip(vec![
        flexible("a", 60, None, None),
        flexible("b", 30, None, None),
    ]);
    t.vehicle.range_km = 45.0; // 30 km to drive, reserve 20
    t.preferences.charge = 0.0;
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    assert!(!evaluate(&inst, &route).feasible());
    let mut scratch = Vec::new();
    let c = plan_charging(&inst, &mut route, &mut scratch);
    assert!(c.feasible(), "{c:?}");
    assert_eq!(c.charges, 1);
    assert!(route[0].charge);
}

#[test]
fn greedy_planner_adds_a_worthwhile_stop_when_the_battery_matters() {
    let mut t = trip(vec![flexible("a", 60, None, None)]);
    t.preferences.charge = 0.6;
    t.preferences.distance = 0.2;
    t.preferences.time = 0.2;
    let inst = compile(&t).expect("compiles");
    let mut route = in_order(&inst);
    let before = evaluate(&inst, &route);
    assert!(before.feasible());
    let c = plan_charging(&inst, &mut route, &mut Vec::new());
    assert_eq!(
        c.charges, 1,
        "an hour at 100 kW adds far more than 10 % of 200 km"
    );
    assert!(c.objective < before.objective);
}
