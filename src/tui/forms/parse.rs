//! Reading and writing form values: date-times (`2026-12-14 09:00`, or
//! `09:00` on the trip's first day), durations (`45m`, `1h 30m`, `90` =
//! minutes), numbers, sites (`home` or `49.02, 12.09`), where-lines
//! (`Market Nord @ 49.03, 12.11`), plug lists, places and stations.

use chrono::{NaiveDate, NaiveDateTime, NaiveTime, TimeDelta};

use crate::model::{Candidate, Charger, Coord, Place, Site, Station, Trip};

/// A date-time as the forms show it: `2026-12-14 09:00` (seconds when not 0).
pub fn fmt_datetime(t: NaiveDateTime) -> String {
    if t.format("%S").to_string() == "00" {
        t.format("%Y-%m-%d %H:%M").to_string()
    } else {
        t.format("%Y-%m-%d %H:%M:%S").to_string()
    }
}

/// Parses `2026-12-14 09:00[:ss]`, `2026-12-14T09:00`, or `09:00` on `day`.
pub fn datetime(text: &str, day: NaiveDate) -> Result<NaiveDateTime, String> {
    let t = text.trim();
    for f in [
        "%Y-%m-%d %H:%M:%S",
        "%Y-%m-%d %H:%M",
        "%Y-%m-%dT%H:%M:%S",
        "%Y-%m-%dT%H:%M",
    ] {
        if let Ok(dt) = NaiveDateTime::parse_from_str(t, f) {
            return Ok(dt);
        }
    }
    for f in ["%H:%M:%S", "%H:%M"] {
        if let Ok(time) = NaiveTime::parse_from_str(t, f) {
            return Ok(day.and_time(time));
        }
    }
    Err(format!(
        "`{t}` is not a date-time: write 2026-12-14 09:00, or 09:00 for {day}"
    ))
}

/// An optional date-time: empty is `None`.
pub fn opt_datetime(text: &str, day: NaiveDate) -> Result<Option<NaiveDateTime>, String> {
    if text.trim().is_empty() {
        Ok(None)
    } else {
        datetime(text, day).map(Some)
    }
}

/// A duration as the forms show it: `45m`, `1h 30m`.
pub fn fmt_duration(d: TimeDelta) -> String {
    match d.to_std() {
        Ok(std) if !std.is_zero() => humantime::format_duration(std).to_string(),
        _ => "0s".to_string(),
    }
}

/// Parses `45m`, `1h30m`, `1h 30m`, `2h`, or a bare number of minutes.
pub fn duration(text: &str) -> Result<TimeDelta, String> {
    let t = text.trim();
    if let Ok(min) = t.parse::<f64>()
        && min.is_finite()
        && min >= 0.0
    {
        return Ok(TimeDelta::seconds((min * 60.0).round() as i64));
    }
    let std = humantime::parse_duration(t)
        .map_err(|_| format!("`{t}` is not a duration: write 45m, 1h 30m or 2h"))?;
    TimeDelta::from_std(std).map_err(|_| format!("`{t}` is too long"))
}

/// A number, with what the field is for in the message.
pub fn number(text: &str) -> Result<f64, String> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("`{t}` is not a number")),
    }
}

/// A whole number ≥ 0.
pub fn count(text: &str) -> Result<u32, String> {
    let t = text.trim();
    t.parse::<u32>()
        .map_err(|_| format!("`{t}` is not a whole number ≥ 0"))
}

/// A list of words: `CCS, Type2` or `CCS Type2`.
pub fn words(text: &str) -> Vec<String> {
    text.split(|c: char| c == ',' || c.is_whitespace())
        .filter(|w| !w.is_empty())
        .map(str::to_string)
        .collect()
}

/// A coordinate `49.02, 12.09` (or `49.02 12.09`).
pub fn coord(text: &str) -> Result<Coord, String> {
    let parts: Vec<&str> = text.split([',', ' ']).filter(|p| !p.is_empty()).collect();
    let bad = || format!("`{}` is not `lat, lon`", text.trim());
    let [lat, lon] = parts.as_slice() else {
        return Err(bad());
    };
    let lat: f64 = lat.parse().map_err(|_| bad())?;
    let lon: f64 = lon.parse().map_err(|_| bad())?;
    if !(-90.0..=90.0).contains(&lat) || !(-180.0..=180.0).contains(&lon) {
        return Err(format!(
            "`{}` is off the map (lat −90…90, lon −180…180)",
            text.trim()
        ));
    }
    Ok(Coord { lat, lon })
}

/// A coordinate as the forms show it.
pub fn fmt_coord(c: Coord) -> String {
    format!("{}, {}", c.lat, c.lon)
}

/// A site: a place id of `trip`, or `lat, lon`.
pub fn site(text: &str, trip: &Trip) -> Result<Site, String> {
    let t = text.trim();
    if t.chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+')
    {
        return coord(t).map(Site::Coord);
    }
    if trip.place(t).is_some() {
        return Ok(Site::Place(t.to_string()));
    }
    let known: Vec<&str> = trip.places.iter().map(|p| p.id.as_str()).collect();
    Err(if known.is_empty() {
        format!("no place `{t}`: write `lat, lon`, or add places with p")
    } else {
        format!(
            "no place `{t}` (places: {}); or write `lat, lon`",
            known.join(", ")
        )
    })
}

/// A site as the forms show it.
pub fn fmt_site(s: &Site) -> String {
    match s {
        Site::Place(id) => id.clone(),
        Site::Coord(c) => fmt_coord(*c),
    }
}

/// One where-line: `Name @ site` (a candidate) or `site`.
pub fn where_line(text: &str, trip: &Trip) -> Result<(Option<String>, Site), String> {
    match text.split_once('@') {
        Some((name, s)) => Ok((Some(name.trim().to_string()), site(s, trip)?)),
        None => Ok((None, site(text, trip)?)),
    }
}

/// A candidate as a where-line.
pub fn fmt_candidate(c: &Candidate) -> String {
    format!("{} @ {}", c.name, fmt_site(&c.site))
}

/// Splits `id = rest` (the id may not be empty).
fn id_and_rest(text: &str) -> Result<(String, &str), String> {
    let (id, rest) = text
        .split_once('=')
        .ok_or_else(|| format!("`{}`: start with `id = `", text.trim()))?;
    let id = id.trim();
    if id.is_empty() || id.contains(char::is_whitespace) {
        return Err(format!(
            "`{id}` is not an id: one word, like home or st-dom"
        ));
    }
    Ok((id.to_string(), rest))
}

/// `Name @ lat, lon` (name optional: the id) → name and coordinate.
fn named_coord(text: &str, id: &str) -> Result<(String, Coord), String> {
    match text.split_once('@') {
        Some((name, c)) => {
            let name = name.trim();
            Ok((
                if name.is_empty() {
                    id.to_string()
                } else {
                    name.to_string()
                },
                coord(c)?,
            ))
        }
        None => Ok((id.to_string(), coord(text)?)),
    }
}

/// `home = Home @ 49.01, 12.10 | 11 kW Type2` (the charger is optional).
pub fn place(text: &str) -> Result<Place, String> {
    let (id, rest) = id_and_rest(text)?;
    let mut parts = rest.split('|');
    let (name, coord) = named_coord(parts.next().unwrap_or(""), &id)?;
    let charger = match parts.next() {
        Some(c) => Some(charger(c)?),
        None => None,
    };
    Ok(Place {
        id,
        name,
        coord,
        charger,
    })
}

/// `11 kW Type2` → a private charger.
fn charger(text: &str) -> Result<Charger, String> {
    let w = words(&text.replace("kW", " ").replace("kw", " "));
    let bad = || format!("`{}`: write the charger as `11 kW Type2`", text.trim());
    let [power, plug] = w.as_slice() else {
        return Err(bad());
    };
    Ok(Charger {
        tariff: Default::default(),
        power_kw: number(power).map_err(|_| bad())?,
        plug: plug.clone(),
    })
}

/// A place as a line of the places form.
pub fn fmt_place(p: &Place) -> String {
    let mut out = format!("{} = {} @ {}", p.id, p.name, fmt_coord(p.coord));
    if let Some(c) = &p.charger {
        out.push_str(&format!(" | {} kW {}", c.power_kw, c.plug));
    }
    out
}

/// `st-dom = Dom car park @ 49.02, 12.10 | 50 kW | CCS Type2 | 4` (points optional, 1).
pub fn station(text: &str) -> Result<Station, String> {
    let (id, rest) = id_and_rest(text)?;
    let parts: Vec<&str> = rest.split('|').collect();
    if parts.len() < 3 {
        return Err("write `id = Name @ lat, lon | 50 kW | CCS Type2 | 4`".to_string());
    }
    let (name, coord) = named_coord(parts[0], &id)?;
    let power_kw = number(&parts[1].replace("kW", "").replace("kw", ""))?;
    let plugs = words(parts[2]);
    let points = match parts.get(3) {
        Some(p) => count(p)?,
        None => 1,
    };
    Ok(Station {
        tariff: Default::default(),
        id,
        name,
        coord,
        power_kw,
        plugs,
        points,
        source: None,
    })
}

/// A station as a line of the stations form.
pub fn fmt_station(s: &Station) -> String {
    format!(
        "{} = {} @ {} | {} kW | {} | {}",
        s.id,
        s.name,
        fmt_coord(s.coord),
        s.power_kw,
        s.plugs.join(" "),
        s.points
    )
}

/// An id from a name: `Market Nord` → `market-nord` (`event` when empty).
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(c.to_ascii_lowercase());
        } else if !out.is_empty() && !out.ends_with('-') {
            out.push('-');
        }
    }
    let out = out.trim_end_matches('-');
    if out.is_empty() {
        "event".to_string()
    } else {
        out.to_string()
    }
}

/// `base`, or `base-2`, `base-3`, ... : the first that `taken` does not hold.
pub fn unique_id(base: &str, taken: impl Fn(&str) -> bool) -> String {
    if !taken(base) {
        return base.to_string();
    }
    (2..)
        .map(|n| format!("{base}-{n}"))
        .find(|id| !taken(id))
        .unwrap_or_else(|| base.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn day() -> NaiveDate {
        NaiveDate::from_ymd_opt(2026, 12, 14).expect("date")
    }

    #[test]
    fn datetimes_and_durations() {
        let t = datetime("2026-12-15 09:30", day()).expect("dt");
        assert_eq!(fmt_datetime(t), "2026-12-15 09:30");
        assert_eq!(
            datetime("08:15", day()).map(fmt_datetime),
            Ok("2026-12-14 08:15".into())
        );
        assert!(datetime("tomorrow", day()).is_err());
        assert_eq!(opt_datetime(" ", day()), Ok(None));
        assert_eq!(duration("1h 30m"), Ok(TimeDelta::minutes(90)));
        assert_eq!(duration("45"), Ok(TimeDelta::minutes(45)));
        assert_eq!(fmt_duration(TimeDelta::minutes(90)), "1h 30m");
        assert!(duration("soon").is_err());
    }

    #[test]
    fn places_and_stations_round_trip() {
        let p = place("home = Home @ 49.0134, 12.1016 | 11 kW Type2").expect("place");
        assert_eq!(p.charger.as_ref().map(|c| c.power_kw), Some(11.0));
        assert_eq!(place(&fmt_place(&p)), Ok(p));
        let s = station("st-dom = Dom car park @ 49.0195, 12.0972 | 50 kW | CCS, Type2 | 4")
            .expect("station");
        assert_eq!(s.plugs, vec!["CCS".to_string(), "Type2".to_string()]);
        assert_eq!(station(&fmt_station(&s)), Ok(s));
        assert!(place("= nowhere @ 1, 2").is_err());
        assert!(station("x = X @ 1, 2 | 50 kW").is_err());
        assert!(coord("91, 0").is_err());
    }

    #[test]
    fn ids_from_names() {
        assert_eq!(slug("Market Nord!"), "market-nord");
        assert_eq!(slug("Ärzte"), "rzte");
        assert_eq!(unique_id("gym", |id| id == "gym" || id == "gym-2"), "gym-3");
    }
}
