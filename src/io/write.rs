//! A [`Trip`] as readable TOML in the layout of DESIGN §1.
//!
//! Numbers are written so that they read back bit for bit (whole numbers
//! without a fraction, others in Rust's shortest round-trip form),
//! date-times as native TOML local date-times, durations like `"1h 30m"`.
//! Defaults are written out (`[preferences]` in full) except where leaving
//! them out reads better: an item's `name` equal to its id, a station's
//! `points = 1`, a `consumption_factor` of 1.

use std::fmt::Write as _;

use chrono::{Datelike, NaiveDateTime, TimeDelta, Timelike};

use crate::model::{Candidate, Event, EventKind, Location, Site, Travel, Trip};

/// The trip as TOML text; [`crate::io::parse`] reads it back to the same trip.
pub fn to_toml(trip: &Trip) -> String {
    let mut w = Writer::default();
    w.kv("format", trip.format.to_string());
    w.kv("name", string(&trip.name));

    let v = &trip.vehicle;
    w.header("[vehicle]");
    if let Some(p) = &v.preset {
        w.kv("preset", string(p));
    }
    w.kv("range_km", num(v.range_km));
    w.kv("max_range_km", num(v.max_range_km));
    w.kv("reserve_km", num(v.reserve_km));
    w.kv(
        "consumption_kwh_per_100km",
        num(v.consumption_kwh_per_100km),
    );
    w.kv("max_dc_kw", num(v.max_dc_kw));
    w.kv("max_ac_kw", num(v.max_ac_kw));
    w.kv("plugs", strings(&v.plugs));
    if v.consumption_factor.to_bits() != 1.0f64.to_bits() {
        w.kv("consumption_factor", num(v.consumption_factor));
    }
    if let Some(c) = &v.curves.dc {
        w.kv("dc_curve", curve(c));
    }
    if let Some(c) = &v.curves.ac {
        w.kv("ac_curve", curve(c));
    }

    let p = &trip.preferences;
    w.header("[preferences]");
    w.kv("distance", num(p.distance));
    w.kv("time", num(p.time));
    w.kv("charge", num(p.charge));
    w.kv("epsilon", num(p.epsilon));
    if p.cost != 0.0 {
        w.kv("cost", num(p.cost));
    }
    w.kv("walk_speed_kmh", num(p.walk_speed_kmh));
    w.kv("max_walk_m", num(p.max_walk_m));
    w.kv("backup_buffer_m", num(p.backup_buffer_m));

    for place in &trip.places {
        w.header("[[place]]");
        w.id_name(&place.id, &place.name);
        w.kv("lat", num(place.coord.lat));
        w.kv("lon", num(place.coord.lon));
        if let Some(c) = &place.charger {
            let value = format!(
                "{{ power_kw = {}, plug = {}{} }}",
                num(c.power_kw),
                string(&c.plug),
                tariff_inline(&c.tariff)
            );
            w.kv("charger", value);
        }
    }

    w.header("[start]");
    w.kv("place", string(&trip.start.place));
    w.kv("at", datetime(trip.start.at));
    if let Some(end) = &trip.end {
        w.header("[end]");
        if let Some(place) = &end.place {
            w.kv("place", string(place));
        }
        if let Some(latest) = end.latest {
            w.kv("latest", datetime(latest));
        }
    }

    for event in &trip.events {
        w.event(event);
    }

    for s in &trip.stations {
        w.header("[[station]]");
        w.id_name(&s.id, &s.name);
        w.kv("lat", num(s.coord.lat));
        w.kv("lon", num(s.coord.lon));
        w.kv("power_kw", num(s.power_kw));
        w.kv("plugs", strings(&s.plugs));
        if s.points != 1 {
            w.kv("points", s.points.to_string());
        }
        if let Some(source) = &s.source {
            w.kv("source", string(source));
        }
        if let Some(p) = s.tariff.price_per_kwh {
            w.kv("price_per_kwh", num(p));
        }
        if let Some(f) = s.tariff.session_fee {
            w.kv("session_fee", num(f));
        }
    }

    match &trip.travel {
        None => {}
        Some(Travel::Geographic { detour }) => {
            w.header("[travel]");
            w.kv("detour", num(*detour));
        }
        Some(Travel::Matrix(m)) => {
            w.header("[travel]");
            w.kv("ids", strings(&m.ids));
            w.kv("distance_km", matrix(&m.distance_km));
            w.kv("duration_min", matrix(&m.duration_min));
        }
        Some(Travel::Engine(e)) => {
            w.header("[travel]");
            w.kv("engine", string(e.kind.as_str()));
            w.kv("url", string(&e.url));
            if let Some(p) = &e.profile {
                w.kv("profile", string(p));
            }
            if let Some(t) = e.timeout_s {
                w.kv("timeout_s", num(t));
            }
        }
    }
    w.out
}

/// A charging curve as `[[soc_pct, kw], ...]`.
fn curve(points: &[crate::model::CurvePoint]) -> String {
    let items: Vec<String> = points
        .iter()
        .map(|p| format!("[{}, {}]", num(p.soc_pct), num(p.kw)))
        .collect();
    format!("[{}]", items.join(", "))
}

/// A private charger's tariff as extra inline-table fields (`, price_per_kwh = ..`).
fn tariff_inline(t: &crate::model::Tariff) -> String {
    let mut out = String::new();
    if let Some(p) = t.price_per_kwh {
        out.push_str(&format!(", price_per_kwh = {}", num(p)));
    }
    if let Some(f) = t.session_fee {
        out.push_str(&format!(", session_fee = {}", num(f)));
    }
    out
}

/// Builds the text line by line.
#[derive(Default)]
struct Writer {
    out: String,
}

impl Writer {
    fn kv(&mut self, key: &str, value: String) {
        let _ = writeln!(self.out, "{key} = {value}");
    }

    fn header(&mut self, header: &str) {
        let _ = writeln!(self.out, "\n{header}");
    }

    fn id_name(&mut self, id: &str, name: &str) {
        self.kv("id", string(id));
        if name != id {
            self.kv("name", string(name));
        }
    }

    fn event(&mut self, event: &Event) {
        self.header("[[event]]");
        self.kv("kind", string(event.kind_name()));
        self.id_name(&event.id, &event.name);
        match &event.kind {
            EventKind::Fixed { start, end, .. } => {
                self.kv("start", datetime(*start));
                self.kv("end", datetime(*end));
            }
            EventKind::Flexible {
                duration: d,
                earliest,
                latest,
                ..
            } => {
                self.kv("duration", duration(*d));
                if let Some(t) = earliest {
                    self.kv("earliest", datetime(*t));
                }
                if let Some(t) = latest {
                    self.kv("latest", datetime(*t));
                }
            }
            EventKind::Separator {
                latest_arrival,
                earliest_departure,
                min_duration,
                ..
            } => {
                self.kv("latest_arrival", datetime(*latest_arrival));
                self.kv("earliest_departure", datetime(*earliest_departure));
                self.kv("min_duration", duration(*min_duration));
            }
        }
        match event.location() {
            Location::Site(Site::Place(p)) => self.kv("place", string(p)),
            Location::Site(Site::Coord(c)) => {
                self.kv("lat", num(c.lat));
                self.kv("lon", num(c.lon));
            }
            Location::Candidates(cs) if cs.is_empty() => self.kv("candidates", "[]".to_string()),
            Location::Candidates(cs) => {
                let mut value = String::from("[\n");
                for c in cs {
                    let _ = writeln!(value, "  {},", candidate(c));
                }
                value.push(']');
                self.kv("candidates", value);
            }
            Location::Category(q) => {
                self.kv("category", string(&q.category));
                self.kv("near", string(&q.near));
                self.kv("radius_m", num(q.radius_m));
                self.kv("max_candidates", q.max_candidates.to_string());
            }
        }
    }
}

fn candidate(c: &Candidate) -> String {
    let source = match &c.source {
        Some(s) => format!(", source = {}", string(s)),
        None => String::new(),
    };
    match &c.site {
        Site::Coord(p) => format!(
            "{{ name = {}, lat = {}, lon = {}{source} }}",
            string(&c.name),
            num(p.lat),
            num(p.lon)
        ),
        Site::Place(id) => format!(
            "{{ name = {}, place = {}{source} }}",
            string(&c.name),
            string(id)
        ),
    }
}

/// A TOML string (quoted and escaped).
fn string(s: &str) -> String {
    toml::Value::String(s.to_string()).to_string()
}

/// An inline array of strings.
fn strings(items: &[String]) -> String {
    let inner: Vec<String> = items.iter().map(|s| string(s)).collect();
    format!("[{}]", inner.join(", "))
}

/// A matrix, one row per line.
fn matrix(rows: &[Vec<f64>]) -> String {
    if rows.is_empty() {
        return "[]".to_string();
    }
    let mut out = String::from("[\n");
    for row in rows {
        let cells: Vec<String> = row.iter().map(|&v| num(v)).collect();
        let _ = writeln!(out, "  [{}],", cells.join(", "));
    }
    out.push(']');
    out
}

/// A number that reads back to exactly the same `f64`.
pub(super) fn num(v: f64) -> String {
    if v.is_nan() {
        "nan".to_string()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.to_string()
    } else if v.fract() == 0.0 && v.abs() < 1e15 && !(v == 0.0 && v.is_sign_negative()) {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// A native TOML local date-time (years 0–9999; others as a quoted string,
/// which does not load).
fn datetime(t: NaiveDateTime) -> String {
    let Ok(year) = u16::try_from(t.year()).map(|y| y.min(9999)) else {
        return string(&t.to_string());
    };
    if i32::from(year) != t.year() {
        return string(&t.to_string());
    }
    let nanos = t.nanosecond();
    let dt = toml::value::Datetime {
        date: Some(toml::value::Date {
            year,
            month: t.month() as u8,
            day: t.day() as u8,
        }),
        time: Some(toml::value::Time {
            hour: t.hour() as u8,
            minute: t.minute() as u8,
            second: Some(t.second() as u8),
            nanosecond: (nanos != 0).then_some(nanos),
        }),
        offset: None,
    };
    dt.to_string()
}

/// A duration like `"1h 30m"` (a negative one gets a `-`, which does not load).
pub(super) fn duration(d: TimeDelta) -> String {
    let text = match d.abs().to_std() {
        Ok(std) => humantime::format_duration(std).to_string(),
        Err(_) => format!("{}s", d.num_seconds().unsigned_abs()),
    };
    if d < TimeDelta::zero() {
        string(&format!("-{text}"))
    } else {
        string(&text)
    }
}
