//! Reading a charging station's OSM tags: power values, plug types, the
//! number of points, and the split of a site into power classes.
//!
//! Power values are read as OSM writes them: a number with an optional unit
//! `W`, `kW`, `kVA` (taken as kW) or `MW`, any spacing and case, a decimal
//! point or comma (`"22 kW"`, `"50kW"`, `"11000 W"`, `"3,7 kW"`). A bare
//! number is kW below 1000 and W from 1000 on (`"22"` is 22 kW, `"11000"` is
//! 11 kW). A list (`"3.7 kW;11 kW"`) gives its highest value. Anything else
//! is unreadable and the socket (or site) counts as having no power.

/// One charging class of a site: sockets of the same power.
#[derive(Debug, Clone, PartialEq)]
pub struct Class {
    /// Power per point, kW.
    pub power_kw: f64,
    /// Plug types, in the order of [`PLUGS`] (unknown types after, by name).
    pub plugs: Vec<String>,
    /// Number of charging points.
    pub points: u32,
}

/// Why a station site gives no class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Skip {
    /// No `socket:<type>` tag: the plugs are unknown.
    NoSockets,
    /// No readable power for any socket.
    NoPower,
    /// `motorcar=no`: not for cars.
    NotForCars,
}

/// OSM socket types and the plug names evplan uses for them (vehicle
/// `plugs` are compared case-insensitively). Other types keep their OSM name.
pub const PLUGS: &[(&str, &str)] = &[
    ("type2_combo", "CCS"),
    ("type2", "Type2"),
    ("type2_cable", "Type2"),
    ("chademo", "CHAdeMO"),
    ("type1_combo", "CCS1"),
    ("type1", "Type1"),
    ("tesla_supercharger", "Tesla"),
    ("tesla_supercharger_ccs", "CCS"),
    ("nacs", "NACS"),
    ("tesla_standard", "NACS"),
    ("gb_dc", "GB/T-DC"),
    ("gb_ac", "GB/T-AC"),
    ("schuko", "Schuko"),
    ("typee", "TypeE"),
    ("cee_blue", "CEE-blue"),
    ("cee_red_16a", "CEE-red"),
    ("cee_red_32a", "CEE-red"),
    ("cee_red_63a", "CEE-red"),
    ("cee_red_125a", "CEE-red"),
    ("type3a", "Type3A"),
    ("type3c", "Type3C"),
];

/// The evplan plug name of an OSM socket type.
pub fn plug_name(socket: &str) -> String {
    PLUGS
        .iter()
        .find(|(osm, _)| *osm == socket)
        .map(|(_, name)| name.to_string())
        .unwrap_or_else(|| socket.to_string())
}

/// A power value in kW (see the module docs for the forms read).
pub fn power_kw(text: &str) -> Option<f64> {
    text.split(';')
        .filter_map(|one| one_power_kw(one.trim()))
        .fold(None, |best: Option<f64>, p| {
            Some(best.map_or(p, |b| b.max(p)))
        })
}

fn one_power_kw(text: &str) -> Option<f64> {
    let split = text
        .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == ','))
        .unwrap_or(text.len());
    let (number, unit) = text.split_at(split);
    let value: f64 = number.replace(',', ".").parse().ok()?;
    let kw = match unit.trim().to_ascii_lowercase().as_str() {
        "" if value < 1000.0 => value,
        "" | "w" => value / 1000.0,
        "kw" | "kva" => value,
        "mw" => value * 1000.0,
        _ => return None,
    };
    (kw.is_finite() && kw > 0.0).then_some(kw)
}

/// A socket count: a positive whole number, or `yes` (one); `no`/`0` is none.
fn count(text: &str) -> Option<u32> {
    match text.trim() {
        "yes" => Some(1),
        t => t.parse::<u32>().ok().filter(|&n| n > 0),
    }
}

/// The power classes of a `amenity=charging_station` with these tags.
///
/// Each `socket:<type>=<count>` is one plug type with that many points; its
/// power is `socket:<type>:output`, else the site's `charging_station:output`,
/// else `maxpower`. Sockets of the same power (to 0.1 kW) form one class. A
/// site of one class has `capacity` points if given, else the socket counts'
/// sum; several classes each have their own socket counts. Sockets without a
/// readable power (or under 0.05 kW) are dropped when other sockets have one.
pub fn classes<'a>(
    tags: impl Iterator<Item = (&'a str, &'a str)> + Clone,
) -> Result<Vec<Class>, Skip> {
    let get = |key: &str| tags.clone().find(|(k, _)| *k == key).map(|(_, v)| v);
    if get("motorcar") == Some("no") {
        return Err(Skip::NotForCars);
    }
    let site = get("charging_station:output")
        .and_then(power_kw)
        .or_else(|| get("maxpower").and_then(power_kw));
    let mut sockets: Vec<(String, u32, Option<f64>)> = Vec::new();
    for (key, value) in tags.clone() {
        let Some(kind) = key.strip_prefix("socket:") else {
            continue;
        };
        if kind.contains(':') || kind.is_empty() {
            continue;
        }
        let Some(n) = count(value) else {
            continue;
        };
        let own = get(&format!("socket:{kind}:output")).and_then(power_kw);
        sockets.push((kind.to_string(), n, own.or(site)));
    }
    if sockets.is_empty() {
        return Err(Skip::NoSockets);
    }
    let mut out: Vec<Class> = Vec::new();
    let mut ordered: Vec<&(String, u32, Option<f64>)> = sockets.iter().collect();
    ordered.sort_by_key(|(kind, _, _)| plug_rank(kind));
    for (kind, n, power) in ordered {
        let Some(power) = power else { continue };
        let power = (power * 10.0).round() / 10.0;
        if power <= 0.0 {
            continue; // below 0.05 kW: no charging power for a car
        }
        let plug = plug_name(kind);
        match out.iter_mut().find(|c| c.power_kw == power) {
            Some(c) => {
                c.points += n;
                if !c.plugs.contains(&plug) {
                    c.plugs.push(plug);
                }
            }
            None => out.push(Class {
                power_kw: power,
                plugs: vec![plug],
                points: *n,
            }),
        }
    }
    if out.is_empty() {
        return Err(Skip::NoPower);
    }
    if let [one] = out.as_mut_slice()
        && let Some(cap) = get("capacity").and_then(count)
    {
        one.points = cap;
    }
    out.sort_by(|a, b| b.power_kw.total_cmp(&a.power_kw));
    Ok(out)
}

/// Known types first in table order, then the others by name.
fn plug_rank(kind: &str) -> (usize, String) {
    let i = PLUGS.iter().position(|(osm, _)| *osm == kind);
    (i.unwrap_or(PLUGS.len()), kind.to_string())
}

/// Whether `access` keeps a station out of enrichment by default.
pub fn is_restricted(access: Option<&str>) -> bool {
    matches!(access, Some("private" | "no" | "customers"))
}

/// A one-line address from `addr:*` tags: street and number, postcode and city.
pub fn address<'a>(tags: impl Iterator<Item = (&'a str, &'a str)> + Clone) -> String {
    let get = |key: &str| tags.clone().find(|(k, _)| *k == key).map(|(_, v)| v.trim());
    if let Some(full) = get("addr:full") {
        return full.to_string();
    }
    let street = [
        get("addr:street").or(get("addr:place")),
        get("addr:housenumber"),
    ];
    let town = [get("addr:postcode"), get("addr:city")];
    let join = |parts: [Option<&str>; 2]| parts.into_iter().flatten().collect::<Vec<_>>().join(" ");
    [join(street), join(town)]
        .into_iter()
        .filter(|s| !s.is_empty())
        .collect::<Vec<_>>()
        .join(", ")
}

#[cfg(test)]
mod tests;
