//! The independent verifier on hand-made plans: a correct plan verifies, and
//! each way of breaking it gives its violation code.
//!
//! The trips are built in code; the plans are hand-computed JSON files in
//! `tests/data/verify/` (`matrix-plan.json`: explicit matrix, numbers by
//! hand; `geo-plan.json`: geographic model, numbers from `geo_plan.py`).

#[path = "data/verify/trips.rs"]
mod trips;

use chrono::TimeDelta;
use evplan::io::plan::{ChargeJson, PlanJson};
use evplan::model::{End, EventKind, Travel, Trip};
use evplan::verify::{VerifyReport, code, verify, verify_json};
use trips::{at, geo_trip, matrix_trip};

fn load(name: &str) -> PlanJson {
    let path = format!("{}/tests/data/verify/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).expect("test plan readable");
    serde_json::from_str(&text).expect("test plan is a plan JSON")
}

fn codes(r: &VerifyReport) -> Vec<&'static str> {
    r.violations.iter().map(|v| v.code).collect()
}

/// Verifies the matrix plan after `edit` changes the trip and the plan.
fn broken(edit: impl FnOnce(&mut Trip, &mut PlanJson)) -> VerifyReport {
    let (mut trip, mut plan) = (matrix_trip(), load("matrix-plan.json"));
    edit(&mut trip, &mut plan);
    verify(&trip, &plan)
}

/// Asserts that the report has exactly these codes (in any order, repeats
/// counted).
fn assert_codes(r: &VerifyReport, expected: &[&str]) {
    let mut got = codes(r);
    let mut want = expected.to_vec();
    got.sort_unstable();
    want.sort_unstable();
    assert_eq!(got, want, "violations:\n{r}");
}

fn assert_has(r: &VerifyReport, code: &str) {
    assert!(r.has(code), "expected {code}, got:\n{r}");
}

fn charge_mut(plan: &mut PlanJson, stop: usize) -> &mut ChargeJson {
    plan.stops[stop].charge.as_mut().expect("stop charges")
}

#[test]
fn the_matrix_plan_verifies() {
    let r = broken(|_, _| {});
    assert_codes(&r, &[]);
    assert!(r.is_ok());
    assert_eq!(r.recomputed.distance_km, 31.0);
    assert_eq!(r.recomputed.day_minutes, 284.0);
    assert_eq!(r.recomputed.end_range_km, 388.0);
    assert_eq!(r.recomputed.charging_stops, 2);
    assert!((r.recomputed.objective - 1.7643157894736845).abs() < 1e-12);
    assert!(r.to_string().starts_with("plan verified"));
}

#[test]
fn the_geographic_plan_verifies() {
    let trip = geo_trip();
    let text = std::fs::read_to_string(format!(
        "{}/tests/data/verify/geo-plan.json",
        env!("CARGO_MANIFEST_DIR")
    ))
    .expect("geo plan readable");
    let r = verify_json(&trip, &text).expect("a plan JSON");
    assert_codes(&r, &[]);
    assert!((r.recomputed.distance_km - 89.09173321535735).abs() < 1e-9);
    assert!((r.recomputed.day_minutes - 465.2).abs() < 1e-9);
    assert!((r.recomputed.objective - 6.847188026612243).abs() < 1e-9);
}

#[test]
fn geographic_legs_are_recomputed() {
    // The office is 10.88 km from the bakery (the 45 km/h band): 17.7 min.
    let mut plan = load("geo-plan.json");
    plan.stops[1].leg_min = 15.0;
    plan.end.leg_km = 40.0;
    let r = verify(&geo_trip(), &plan);
    assert_codes(&r, &[code::LEG, code::LEG]);
    // The walk to st-office is (111 m + 150 m) at 4.5 km/h = 209 s.
    let mut plan = load("geo-plan.json");
    plan.stops[1]
        .charge
        .as_mut()
        .expect("office charges")
        .walk_min = 2.5;
    assert_codes(&verify(&geo_trip(), &plan), &[code::WALK]);
}

#[test]
fn a_missed_event() {
    let r = broken(|_, p| {
        p.stops.remove(3);
    });
    assert_has(&r, code::MISSING);
    assert_eq!(r.violations[0].stop.as_deref(), Some("sport"));
}

#[test]
fn a_duplicate_visit() {
    let r = broken(|_, p| p.stops.insert(2, p.stops[1].clone()));
    assert_has(&r, code::DUPLICATE);
}

#[test]
fn an_unknown_event() {
    let r = broken(|_, p| p.stops[1].event = "bakery".into());
    assert_has(&r, code::UNKNOWN_EVENT);
    assert_has(&r, code::MISSING);
}

#[test]
fn a_wrong_location() {
    for bad in ["shop#2", "shop", "gym", "shop#x"] {
        let r = broken(|_, p| p.stops[1].location = bad.into());
        assert_has(&r, code::LOCATION);
    }
    // The mall is a valid candidate, but then the legs are wrong.
    let r = broken(|_, p| p.stops[1].location = "shop#1".into());
    assert!(!r.has(code::LOCATION) && r.has(code::LEG), "{r}");
    // An event at a place may name the place or itself.
    let r = broken(|_, p| p.stops[2].location = "night".into());
    assert_codes(&r, &[]);
}

#[test]
fn late_at_a_fixed_event() {
    // Leaving at 08:50 reaches the dentist's station at 09:06, 09:08 on foot.
    let r = broken(|_, p| {
        p.start.depart = "2026-12-14T08:50:00".into();
        p.stops[0].arrive = "2026-12-14T09:06:00".into();
    });
    assert_has(&r, code::LATE);
    let late = r
        .violations
        .iter()
        .find(|v| v.code == code::LATE)
        .expect("late");
    assert_eq!(
        late.to_string(),
        "late: arrives 8 min late at Dentist (Mon 09:00)"
    );
    assert_eq!(late.stop.as_deref(), Some("dentist"));
    // The charging time got shorter, so the 130 km gain is now too much.
    assert_has(&r, code::GAIN);
}

#[test]
fn a_flexible_event_begins_early() {
    let r = broken(|t, _| {
        if let EventKind::Flexible { earliest, .. } = &mut t.events[1].kind {
            *earliest = Some(at(0, 10, 30));
        }
    });
    assert_codes(&r, &[code::EARLY]);
}

#[test]
fn a_flexible_event_begins_before_the_driver_is_there() {
    let r = broken(|_, p| {
        p.stops[1].begin = "2026-12-14T10:05:00".into();
        p.stops[1].end = "2026-12-14T10:50:00".into();
    });
    assert_codes(&r, &[code::LATE]);
}

#[test]
fn a_broken_window() {
    let r = broken(|t, _| {
        if let EventKind::Flexible { latest, .. } = &mut t.events[1].kind {
            *latest = Some(at(0, 10, 50));
        }
    });
    assert_codes(&r, &[code::WINDOW]);
    let r = broken(|t, _| {
        if let EventKind::Separator { latest_arrival, .. } = &mut t.events[2].kind {
            *latest_arrival = at(0, 11, 0);
        }
    });
    assert_codes(&r, &[code::WINDOW]);
}

#[test]
fn a_wrong_duration() {
    let r = broken(|_, p| p.stops[1].end = "2026-12-14T10:43:00".into());
    assert_codes(&r, &[code::DURATION]);
}

#[test]
fn a_short_separator() {
    let r = broken(|t, _| {
        if let EventKind::Separator { min_duration, .. } = &mut t.events[2].kind {
            *min_duration = TimeDelta::hours(20);
        }
    });
    assert_codes(&r, &[code::MIN_DURATION]);
}

#[test]
fn a_separator_left_late_or_early() {
    let r = broken(|_, p| p.stops[2].depart = "2026-12-15T07:30:00".into());
    assert_has(&r, code::DEPART);
    assert_has(&r, code::ARRIVE);
}

#[test]
fn a_fixed_event_at_other_times() {
    let r = broken(|_, p| p.stops[3].begin = "2026-12-15T08:10:00".into());
    assert_codes(&r, &[code::FIXED_TIME]);
}

#[test]
fn leaving_before_the_walk_back() {
    let r = broken(|_, p| {
        p.stops[0].depart = "2026-12-14T10:01:00".into();
        p.stops[1].arrive = "2026-12-14T10:07:00".into();
        p.stops[1].begin = "2026-12-14T10:07:00".into();
        p.stops[1].end = "2026-12-14T10:52:00".into();
    });
    assert_has(&r, code::DEPART);
}

#[test]
fn fixed_events_out_of_order() {
    let r = broken(|_, p| p.stops.swap(0, 3));
    assert_has(&r, code::ORDER);
}

#[test]
fn separators_out_of_file_order() {
    let r = broken(|t, p| {
        let mut second = t.events[2].clone();
        second.id = "night-0".into();
        t.events.insert(0, second);
        let mut stop = p.stops[2].clone();
        stop.event = "night-0".into();
        p.stops.insert(3, stop);
    });
    assert_has(&r, code::ORDER);
}

#[test]
fn an_arrival_below_the_reserve() {
    let r = broken(|t, p| {
        t.vehicle.range_km = 25.0;
        p.start.range_km = 25.0;
        p.stops[0].range_on_arrival_km = 15.0;
        p.stops[1].range_on_arrival_km = 141.0;
        p.stops[2].range_on_arrival_km = 136.0;
        charge_mut(p, 2).gain_km = 264.0;
    });
    assert_codes(&r, &[code::RESERVE]);
}

#[test]
fn a_wrong_range() {
    let r = broken(|_, p| p.stops[1].range_on_arrival_km = 215.0);
    assert_has(&r, code::RANGE);
    let r = broken(|_, p| p.start.range_km = 110.0);
    assert_has(&r, code::START);
}

#[test]
fn a_gain_over_the_power_cap() {
    // 78 min plugged in at 20 kW and 20 kWh/100 km gives 130 km.
    let r = broken(|_, p| {
        charge_mut(p, 0).gain_km = 131.0;
        p.stops[1].range_on_arrival_km = 217.0;
        p.stops[2].range_on_arrival_km = 212.0;
        charge_mut(p, 2).gain_km = 188.0;
    });
    assert_codes(&r, &[code::GAIN]);
    let r = broken(|_, p| charge_mut(p, 0).gain_km = -1.0);
    assert_has(&r, code::GAIN);
}

#[test]
fn a_gain_over_the_battery() {
    let r = broken(|_, p| {
        charge_mut(p, 2).gain_km = 190.0;
        p.stops[3].range_on_arrival_km = 395.0;
        p.end.range_on_arrival_km = 389.0;
        p.components.end_range_km = 389.0;
        p.objective = 1.7643157894736845 - 0.2 / 380.0;
    });
    assert_codes(&r, &[code::CAPACITY]);
}

#[test]
fn charging_where_there_is_no_charger() {
    let r = broken(|_, p| {
        p.stops[1].charge = Some(ChargeJson {
            station: "st-d".into(),
            walk_min: 0.0,
            gain_km: 0.0,
            power_kw: 150.0,
            backups: vec![],
            charging_cost: 0.0,
        });
        p.components.charging_stops = 3;
        p.objective += 0.001;
    });
    assert_codes(&r, &[code::NO_CHARGER]);
}

#[test]
fn a_wrong_station_backups_power_or_walk() {
    let r = broken(|_, p| charge_mut(p, 0).station = "st-e".into());
    assert_codes(&r, &[code::STATION]);
    let r = broken(|_, p| charge_mut(p, 0).backups.reverse());
    assert_codes(&r, &[code::BACKUPS]);
    let r = broken(|_, p| charge_mut(p, 0).power_kw = 50.0);
    assert_codes(&r, &[code::POWER]);
    let r = broken(|_, p| charge_mut(p, 2).walk_min = 2.0);
    assert_codes(&r, &[code::WALK]);
}

#[test]
fn a_wrong_leg() {
    let r = broken(|_, p| p.stops[1].leg_km = 5.0);
    assert_codes(&r, &[code::LEG]);
    let r = broken(|_, p| p.end.leg_min = 10.0);
    assert_codes(&r, &[code::LEG]);
    // One second of slack on times.
    let r = broken(|_, p| p.end.leg_min = 9.0 + 1.0 / 60.0);
    assert_codes(&r, &[]);
}

#[test]
fn a_wrong_arrival() {
    let r = broken(|_, p| p.end.arrive = "2026-12-15T09:11:00".into());
    assert_has(&r, code::ARRIVE);
    let r = broken(|_, p| p.end.arrive = "2026-12-15T09:09:01".into());
    assert_codes(&r, &[]);
}

#[test]
fn a_wrong_component() {
    let r = broken(|_, p| p.components.distance_km = 32.0);
    assert_has(&r, code::COMPONENT);
    let r = broken(|_, p| {
        p.components.day_minutes = 290.0;
        p.objective += 0.4 * 6.0 / 100.0;
    });
    assert_codes(&r, &[code::COMPONENT]);
}

#[test]
fn a_wrong_objective() {
    let r = broken(|_, p| p.objective += 1e-4);
    assert_codes(&r, &[code::OBJECTIVE]);
    let r = broken(|_, p| p.objective *= 1.0 + 1e-8);
    assert_codes(&r, &[]);
}

#[test]
fn wrong_weights_normalisers_or_bound() {
    let r = broken(|_, p| p.weights.distance = 0.5);
    assert_codes(&r, &[code::WEIGHTS]);
    let r = broken(|_, p| p.normalisers.day_minutes = 0.0);
    assert_has(&r, code::NORMALISER);
    let r = broken(|_, p| p.bound = Some(2.0));
    assert_codes(&r, &[code::BOUND]);
}

#[test]
fn a_wrong_day_number() {
    let r = broken(|_, p| p.stops[3].day = 1);
    assert_codes(&r, &[code::DAY]);
    let r = broken(|_, p| p.end.day = 3);
    assert_codes(&r, &[code::DAY]);
}

#[test]
fn the_end_deadline() {
    let r = broken(|t, _| {
        t.end = Some(End {
            place: None,
            latest: Some(at(1, 9, 0)),
        })
    });
    assert_codes(&r, &[code::DEADLINE]);
}

#[test]
fn the_start_and_end_places_and_times() {
    let r = broken(|_, p| p.start.depart = "2026-12-14T08:20:00".into());
    assert_has(&r, code::START);
    let r = broken(|t, _| {
        t.end = Some(End {
            place: Some("gym".into()),
            latest: None,
        })
    });
    assert_has(&r, code::END);
}

#[test]
fn an_unreadable_time() {
    let r = broken(|_, p| p.stops[1].begin = "Monday 10:08".into());
    assert_codes(&r, &[code::TIME_FORMAT]);
}

#[test]
fn a_gap_in_the_matrix() {
    let r = broken(|t, _| {
        if let Some(Travel::Matrix(m)) = &mut t.travel {
            m.ids[0] = "gymnasium".into();
        }
    });
    // Both legs touching the gym cannot be recomputed; reported once.
    assert_codes(&r, &[code::TRAVEL]);
}

#[test]
fn an_infeasible_plan_is_not_verifiable() {
    let r = broken(|_, p| {
        p.status = "infeasible".into();
        p.diagnostics = vec!["Dentist: unreachable in time".into()];
        p.objective = 99.0;
    });
    assert_codes(&r, &[code::STATUS]);
    let r = broken(|_, p| p.status = "infeasible".into());
    assert_codes(&r, &[code::STATUS, code::DIAGNOSTICS]);
    let r = broken(|_, p| p.status = "good".into());
    assert_codes(&r, &[code::STATUS]);
}

#[test]
fn every_violation_is_collected() {
    let r = broken(|_, p| {
        p.stops[1].leg_km = 5.0;
        p.stops[3].day = 1;
        p.objective += 1.0;
        p.trip = "Other".into();
    });
    assert_codes(&r, &[code::TRIP, code::LEG, code::DAY, code::OBJECTIVE]);
}

#[test]
fn bad_json_is_an_error() {
    assert!(verify_json(&matrix_trip(), "{\"trip\": 1}").is_err());
}

#[test]
fn the_toml_trips_are_the_built_trips() {
    let cases = [
        ("matrix-trip.toml", matrix_trip(), "matrix-plan.json"),
        ("geo-trip.toml", geo_trip(), "geo-plan.json"),
    ];
    for (file, built, plan) in cases {
        let path = format!("{}/tests/data/verify/{file}", env!("CARGO_MANIFEST_DIR"));
        let loaded = evplan::io::load(std::path::Path::new(&path)).expect("the trip file loads");
        assert_eq!(loaded.trip, built, "{file}");
        assert_codes(&verify(&loaded.trip, &load(plan)), &[]);
    }
}
