//! `export_ics`: the plan as a calendar — each event at its planned time,
//! the drives, the walks to and from the station and the charging sessions
//! as entries of their own, with stable UIDs (docs/interop.md, "Export").

use chrono::{DateTime, NaiveDateTime, TimeDelta, TimeZone, Utc};
use chrono_tz::Tz;
use icalendar::{Calendar, CalendarDateTime, Component, EventLike};

use super::locate::{Point, location, station, time};
use super::slug;
use super::tz::local_to_utc;
use crate::io::plan::{ChargeJson, PlanJson, StopJson};
use crate::model::{EventKind, Trip};

/// One calendar entry before it is written.
struct Entry {
    /// What it is (`event`, `drive`, `walk`, `charging`): its UID prefix and CATEGORIES.
    kind: &'static str,
    /// The rest of the UID key: the event id (and a direction for walks).
    key: String,
    summary: String,
    start: NaiveDateTime,
    end: NaiveDateTime,
    place: Option<Point>,
    description: String,
}

/// The plan as iCalendar text with floating local times (the trip's times
/// have no zone; a calendar app shows them in its own zone).
pub fn export_ics(trip: &Trip, plan: &PlanJson) -> String {
    export_ics_with(trip, plan, None)
}

/// The plan as iCalendar text; with `tz`, every time is converted from that
/// local zone and written in UTC, so the calendar is right in any zone.
pub fn export_ics_with(trip: &Trip, plan: &PlanJson, tz: Option<Tz>) -> String {
    let trip_key = match slug(&trip.name, 40) {
        s if s.is_empty() => "trip".to_string(),
        s => s,
    };
    let write_time = |t: NaiveDateTime| match tz {
        None => CalendarDateTime::Floating(t),
        Some(z) => CalendarDateTime::Utc(local_to_utc(t, z)),
    };
    // DTSTAMP: derived from the plan (its departure), so the output is deterministic.
    let stamp: DateTime<Utc> =
        time(&plan.start.depart).map_or(DateTime::UNIX_EPOCH, |t| match tz {
            None => Utc.from_utc_datetime(&t),
            Some(z) => local_to_utc(t, z),
        });
    let mut cal = Calendar::new();
    cal.name(&format!("evplan: {}", trip.name));
    for e in entries(trip, plan) {
        if e.end < e.start {
            continue;
        }
        let mut ev = icalendar::Event::new();
        ev.uid(&format!("{}-{}.{trip_key}@evplan", e.kind, e.key))
            .summary(&e.summary)
            .description(&e.description)
            .timestamp(stamp)
            .starts(write_time(e.start))
            .ends(write_time(e.end))
            .categories([e.kind.to_uppercase()]);
        if let Some(p) = &e.place {
            ev.location(&p.name)
                .add_property("GEO", format!("{:.6};{:.6}", p.coord.lat, p.coord.lon));
        }
        cal.push(ev.done());
    }
    cal.done().to_string()
}

/// Minutes as a time span, rounded to the second.
fn minutes(m: f64) -> TimeDelta {
    TimeDelta::seconds((m * 60.0).round() as i64)
}

/// Every entry of the plan, in time order per stop.
fn entries(trip: &Trip, plan: &PlanJson) -> Vec<Entry> {
    let mut out = Vec::new();
    let start_place = location(trip, &plan.start.place);
    let mut from = (
        time(&plan.start.depart),
        start_place
            .as_ref()
            .map_or(plan.start.place.clone(), |p| p.name.clone()),
    );
    for s in &plan.stops {
        let name = trip
            .event(&s.event)
            .map_or(s.event.clone(), |e| e.name.clone());
        let place = location(trip, &s.location);
        let at = |t: &str| time(t);
        let (Some(arrive), Some(begin), Some(end), Some(depart)) =
            (at(&s.arrive), at(&s.begin), at(&s.end), at(&s.depart))
        else {
            continue;
        };
        let st = s.charge.as_ref().and_then(|c| station(trip, &c.station));
        let car_at = st.clone().or(place.clone());
        if let Some(d0) = from.0
            && arrive > d0
        {
            let dest = car_at
                .as_ref()
                .map_or(s.location.clone(), |p| p.name.clone());
            out.push(Entry {
                kind: "drive",
                key: s.event.clone(),
                summary: format!("Drive to {dest}"),
                start: d0,
                end: arrive,
                place: car_at.clone(),
                description: format!(
                    "From {} to {dest}: {:.1} km, {:.0} min.\nRange on arrival: {:.0} km.",
                    from.1, s.leg_km, s.leg_min, s.range_on_arrival_km
                ),
            });
        }
        if let (Some(c), Some(st)) = (&s.charge, &st) {
            charging(
                &mut out,
                trip,
                s,
                c,
                st,
                &name,
                place.as_ref(),
                (arrive, end, depart),
            );
        }
        out.push(Entry {
            kind: "event",
            key: s.event.clone(),
            summary: name.clone(),
            start: begin,
            end,
            place: place.clone(),
            description: event_text(trip, s, st.as_ref()),
        });
        from = (Some(depart), place.map_or(s.location.clone(), |p| p.name));
    }
    if let (Some(d0), Some(a)) = (from.0, time(&plan.end.arrive))
        && a > d0
    {
        let dest = location(trip, &plan.end.place);
        let dest_name = dest
            .as_ref()
            .map_or(plan.end.place.clone(), |p| p.name.clone());
        out.push(Entry {
            kind: "drive",
            key: "end".to_string(),
            summary: format!("Drive to {dest_name}"),
            start: d0,
            end: a,
            place: dest,
            description: format!(
                "From {} to {dest_name} (the end): {:.1} km, {:.0} min.\nRange on arrival: {:.0} km.",
                from.1, plan.end.leg_km, plan.end.leg_min, plan.end.range_on_arrival_km
            ),
        });
    }
    out
}

/// The walks and the charging session of a stop that charges.
#[allow(clippy::too_many_arguments)]
fn charging(
    out: &mut Vec<Entry>,
    trip: &Trip,
    s: &StopJson,
    c: &ChargeJson,
    st: &Point,
    name: &str,
    place: Option<&Point>,
    (arrive, end, depart): (NaiveDateTime, NaiveDateTime, NaiveDateTime),
) {
    let walk = minutes(c.walk_min);
    if walk > TimeDelta::zero() {
        let text = format!(
            "{:.0} min on foot between {} and {name}.",
            c.walk_min, st.name
        );
        out.push(Entry {
            kind: "walk",
            key: format!("{}-there", s.event),
            summary: format!("Walk to {name}"),
            start: arrive,
            end: arrive + walk,
            place: place.cloned(),
            description: text.clone(),
        });
        out.push(Entry {
            kind: "walk",
            key: format!("{}-back", s.event),
            summary: format!("Walk back to {}", st.name),
            start: end,
            end: end + walk,
            place: Some(st.clone()),
            description: text,
        });
    }
    let backups: Vec<String> = c
        .backups
        .iter()
        .map(|b| station(trip, b).map_or(b.clone(), |p| format!("{} ({b})", p.name)))
        .collect();
    let mut description = format!(
        "Station: {} ({}), {:.0} kW, during \"{name}\".\nExpected range gain: {:.1} km ({:.0} km on arrival → {:.0} km).\nBackups: {}.",
        st.name,
        c.station,
        c.power_kw,
        c.gain_km,
        s.range_on_arrival_km,
        s.range_on_arrival_km + c.gain_km,
        if backups.is_empty() {
            "none".to_string()
        } else {
            backups.join(", ")
        }
    );
    description.push_str(&cost_line(c));
    out.push(Entry {
        kind: "charging",
        key: s.event.clone(),
        summary: format!("Charging at {}", st.name),
        start: arrive,
        end: depart,
        place: Some(st.clone()),
        description,
    });
}

/// "\nCost: 7.20." for a session that costs something, else nothing.
fn cost_line(c: &ChargeJson) -> String {
    if c.charging_cost > 0.0 {
        format!("\nCost: {:.2}.", c.charging_cost)
    } else {
        String::new()
    }
}

/// The description of an event's entry.
fn event_text(trip: &Trip, s: &StopJson, st: Option<&Point>) -> String {
    let kind = match trip.event(&s.event).map(|e| &e.kind) {
        Some(EventKind::Fixed { .. }) => "Fixed appointment",
        Some(EventKind::Flexible { .. }) => "Flexible errand",
        Some(EventKind::Separator { .. }) => "Night (separator)",
        None => "Event",
    };
    let mut text = format!(
        "{kind}, day {}.\nThe car arrives {} and leaves {}; range on arrival {:.0} km.",
        s.day,
        s.arrive.replace('T', " "),
        s.depart.replace('T', " "),
        s.range_on_arrival_km
    );
    if let (Some(c), Some(st)) = (&s.charge, st) {
        text.push_str(&format!(
            "\nCharging at {} ({}): +{:.1} km; backups: {}.",
            st.name,
            c.station,
            c.gain_km,
            if c.backups.is_empty() {
                "none".to_string()
            } else {
                c.backups.join(", ")
            }
        ));
        text.push_str(&cost_line(c));
    }
    text
}
