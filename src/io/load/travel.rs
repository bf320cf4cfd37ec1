//! Reading `[travel]`: the geographic detour, an explicit matrix, or a
//! routing engine (never two of them).

use super::items::DEFAULT_DETOUR;
use crate::io::convert::Sink;
use crate::io::raw::RawTravel;
use crate::model::{EngineKind, EngineSpec, Travel, TravelMatrix};

pub(super) fn travel(t: RawTravel, sink: &mut Sink<'_>) -> Option<Travel> {
    let has_matrix = t.ids.is_some() || t.distance_km.is_some() || t.duration_min.is_some();
    let has_engine =
        t.engine.is_some() || t.url.is_some() || t.profile.is_some() || t.timeout_s.is_some();
    if has_engine {
        return engine(t, has_matrix, sink);
    }
    if t.detour.is_some() && has_matrix {
        sink.push(
            "travel.detour",
            "E008",
            "both a detour and an explicit matrix are given",
            "keep either detour or ids + distance_km + duration_min",
        );
        return None;
    }
    if !has_matrix {
        return Some(Travel::Geographic {
            detour: t.detour.unwrap_or(DEFAULT_DETOUR),
        });
    }
    let mut missing = |name: &str| {
        sink.push(
            &format!("travel.{name}"),
            "E004",
            format!("missing field `{name}`"),
            "an explicit matrix needs ids, distance_km and duration_min",
        );
    };
    if t.ids.is_none() {
        missing("ids");
    }
    if t.distance_km.is_none() {
        missing("distance_km");
    }
    if t.duration_min.is_none() {
        missing("duration_min");
    }
    Some(Travel::Matrix(TravelMatrix {
        ids: t.ids?,
        distance_km: t.distance_km?,
        duration_min: t.duration_min?,
    }))
}

/// `[travel] engine = .., url = ..`: alone, never with a detour or a matrix.
fn engine(t: RawTravel, has_matrix: bool, sink: &mut Sink<'_>) -> Option<Travel> {
    let mut ok = true;
    let others = [
        ("detour", t.detour.is_some()),
        ("ids", t.ids.is_some()),
        ("distance_km", t.distance_km.is_some()),
        ("duration_min", t.duration_min.is_some()),
    ];
    for (name, _) in others.iter().filter(|(_, given)| *given) {
        ok = false;
        sink.push(
            &format!("travel.{name}"),
            "E042",
            format!("a routing engine and `{name}` are both given"),
            if has_matrix {
                "keep either the engine (evplan fetches the matrix) or the explicit matrix (`evplan matrix` writes one from the engine)"
            } else {
                "remove detour: it belongs to the geographic model, not to a routing engine"
            },
        );
    }
    let names: Vec<&str> = EngineKind::ALL.iter().map(|k| k.as_str()).collect();
    let kind = match t.engine.as_deref() {
        None => {
            sink.push(
                "travel",
                "E004",
                "missing field `engine`",
                format!(
                    "url, profile and timeout_s belong to a routing engine: add engine = one of {}",
                    names.join(", ")
                ),
            );
            None
        }
        Some(name) => {
            let kind = EngineKind::parse(name);
            if kind.is_none() {
                sink.push(
                    "travel.engine",
                    "E041",
                    format!("unknown routing engine \"{name}\""),
                    format!("write engine = one of {}", names.join(", ")),
                );
            }
            kind
        }
    };
    if t.url.is_none() {
        sink.push(
            "travel",
            "E004",
            "missing field `url`",
            "add url = \"http://127.0.0.1:8002\" (the engine's server)",
        );
    }
    if !ok {
        return None;
    }
    Some(Travel::Engine(EngineSpec {
        kind: kind?,
        url: t.url?,
        profile: t.profile,
        timeout_s: t.timeout_s,
    }))
}
