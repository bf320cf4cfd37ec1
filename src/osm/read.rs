//! Reading an `.osm.pbf` extract into charging stations and places.
//!
//! Two passes over the file, each reading blobs in parallel (`osmpbf` with
//! rayon): the first keeps the tagged nodes and ways of interest, the second
//! the coordinates of those ways' nodes (a way's position is the mean of its
//! nodes, the closing node of a ring counted once). Before either, the blob
//! framing is checked with bounded reads (see `frame`). Positions are
//! rounded to OSM's 1e-7 degrees.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::io::Read;

use osmpbf::{Element, ElementReader};

use super::categories::Matcher;
use super::frame::{self, Framing};
use super::tags::{self, Skip};
use super::{OsmError, OsmRef, PlaceRec, StationRec};
use crate::model::Coord;

/// What an extract holds, in a deterministic order (by OSM id).
#[derive(Debug, Clone, Default)]
pub struct Extract {
    /// One record per power class of each charging site.
    pub stations: Vec<StationRec>,
    /// One record per category of each matching place.
    pub places: Vec<PlaceRec>,
    /// Charging sites left out, by reason.
    pub skipped: BTreeMap<Skip, u64>,
    /// Ways whose nodes are missing from the extract (left out).
    pub ways_without_nodes: u64,
    /// Elements with a position outside ±90° / ±180° (left out).
    pub bad_positions: u64,
    /// The file's framing.
    pub framing: Framing,
}

/// A node or way of interest, before ways have coordinates.
#[derive(Debug, Clone)]
struct Feature {
    osm: OsmRef,
    coord: Option<Coord>,
    refs: Vec<i64>,
    tags: Vec<(String, String)>,
    station: bool,
    categories: Vec<String>,
}

/// Reads the extract that `open` opens (it is opened three times: framing, pass 1, pass 2).
pub fn read<R, F>(open: F, matcher: &Matcher) -> Result<Extract, OsmError>
where
    R: Read + Send,
    F: Fn() -> std::io::Result<R>,
{
    let io = |e: std::io::Error| OsmError::Io(e.to_string());
    let framing = frame::check(&mut open().map_err(io)?)?;
    let pbf = |e: osmpbf::Error| OsmError::Pbf(e.to_string());
    let mut features = ElementReader::new(open().map_err(io)?)
        .par_map_reduce(|el| feature(el, matcher), Vec::new, concat)
        .map_err(pbf)?;
    features.sort_by_key(|f| f.osm);
    let needed: HashSet<i64> = features
        .iter()
        .flat_map(|f| f.refs.iter().copied())
        .collect();
    let nodes: HashMap<i64, Coord> = if needed.is_empty() {
        HashMap::new()
    } else {
        let found = ElementReader::new(open().map_err(io)?)
            .par_map_reduce(|el| node_of(el, &needed), Vec::new, concat)
            .map_err(pbf)?;
        found.into_iter().collect()
    };
    let mut out = Extract {
        framing,
        ..Extract::default()
    };
    for f in features {
        let coord = match f.coord {
            Some(c) => c,
            None => match centroid(&f.refs, &nodes) {
                Some(c) => c,
                None => {
                    out.ways_without_nodes += 1;
                    continue;
                }
            },
        };
        if !((-90.0..=90.0).contains(&coord.lat) && (-180.0..=180.0).contains(&coord.lon)) {
            out.bad_positions += 1;
            continue;
        }
        add(&mut out, f, coord);
    }
    Ok(out)
}

fn concat<T>(mut a: Vec<T>, mut b: Vec<T>) -> Vec<T> {
    if a.len() < b.len() {
        std::mem::swap(&mut a, &mut b);
    }
    a.append(&mut b);
    a
}

/// Turns one feature into its station and place records.
fn add(out: &mut Extract, f: Feature, coord: Coord) {
    let pairs = || f.tags.iter().map(|(k, v)| (k.as_str(), v.as_str()));
    let get = |key: &str| pairs().find(|(k, _)| *k == key).map(|(_, v)| v.to_string());
    if f.station {
        match tags::classes(pairs()) {
            Ok(classes) => {
                let n = classes.len();
                for (i, c) in classes.into_iter().enumerate() {
                    out.stations.push(StationRec {
                        osm: f.osm,
                        class: if n > 1 { Some(i as u32) } else { None },
                        name: get("name"),
                        operator: get("operator"),
                        coord,
                        power_kw: c.power_kw,
                        plugs: c.plugs,
                        points: c.points,
                        access: get("access"),
                    });
                }
            }
            Err(why) => *out.skipped.entry(why).or_default() += 1,
        }
    }
    for category in &f.categories {
        out.places.push(PlaceRec {
            osm: f.osm,
            category: category.clone(),
            name: get("name"),
            address: tags::address(pairs()),
            coord,
        });
    }
}

/// The feature of an element, if it is a charging station or a category place.
fn feature(el: Element<'_>, matcher: &Matcher) -> Vec<Feature> {
    match el {
        Element::Node(n) => pick(OsmRef::node(n.id()), n.tags(), matcher, || {
            (Some(coord(n.lat(), n.lon())), Vec::new())
        }),
        Element::DenseNode(n) => pick(OsmRef::node(n.id()), n.tags(), matcher, || {
            (Some(coord(n.lat(), n.lon())), Vec::new())
        }),
        Element::Way(w) => pick(OsmRef::way(w.id()), w.tags(), matcher, || {
            (None, w.refs().collect())
        }),
        Element::Relation(_) => Vec::new(),
    }
}

fn pick<'a>(
    osm: OsmRef,
    tags: impl Iterator<Item = (&'a str, &'a str)> + Clone,
    matcher: &Matcher,
    place: impl FnOnce() -> (Option<Coord>, Vec<i64>),
) -> Vec<Feature> {
    let station = tags.clone().any(|t| t == ("amenity", "charging_station"));
    let categories = matcher.categories(tags.clone());
    if !station && categories.is_empty() {
        return Vec::new();
    }
    let (coord, refs) = place();
    let tags = tags.map(|(k, v)| (k.to_string(), v.to_string())).collect();
    vec![Feature {
        osm,
        coord,
        refs,
        tags,
        station,
        categories,
    }]
}

fn node_of(el: Element<'_>, needed: &HashSet<i64>) -> Vec<(i64, Coord)> {
    let (id, lat, lon) = match el {
        Element::Node(n) => (n.id(), n.lat(), n.lon()),
        Element::DenseNode(n) => (n.id(), n.lat(), n.lon()),
        _ => return Vec::new(),
    };
    if needed.contains(&id) {
        vec![(id, coord(lat, lon))]
    } else {
        Vec::new()
    }
}

/// A position rounded to OSM's precision (1e-7 degrees), so that it reads as written.
fn coord(lat: f64, lon: f64) -> Coord {
    let round = |x: f64| (x * 1e7).round() / 1e7;
    Coord {
        lat: round(lat),
        lon: round(lon),
    }
}

/// The mean of a way's node coordinates (a closed ring's last node once);
/// `None` if a node is missing or a coordinate is out of range.
fn centroid(refs: &[i64], nodes: &HashMap<i64, Coord>) -> Option<Coord> {
    let ring = refs.len() > 1 && refs.first() == refs.last();
    let refs = if ring { &refs[..refs.len() - 1] } else { refs };
    if refs.is_empty() {
        return None;
    }
    let (mut lat, mut lon) = (0.0, 0.0);
    for r in refs {
        let c = nodes.get(r)?;
        lat += c.lat;
        lon += c.lon;
    }
    let n = refs.len() as f64;
    Some(coord(lat / n, lon / n))
}
