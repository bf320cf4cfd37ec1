//! Place search: named places of the index by name and address.
//!
//! The query is split into words; a place matches when its lower-cased name
//! and address contain every word. Matches rank by how well the name matches
//! (equal to the query, starts with it, contains it, contains every word,
//! words found only with the address), then by distance to `near` if given,
//! then by name and OSM id. A place in several categories is listed once.

use super::{Index, OsmError, OsmRef};
use crate::model::Coord;
use crate::travel::haversine_km;

/// One search result.
#[derive(Debug, Clone, PartialEq)]
pub struct Hit {
    /// The node or way.
    pub osm: OsmRef,
    /// Its name.
    pub name: String,
    /// Its categories, sorted.
    pub categories: Vec<String>,
    /// One-line address (may be empty).
    pub address: String,
    /// Position.
    pub coord: Coord,
    /// Distance to `near`, metres, if given.
    pub distance_m: Option<f64>,
    /// Match rank: 0 (name equals the query) to 4 (words found with the address).
    pub rank: u8,
}

/// The best `limit` places matching `query` (see the module docs).
pub fn search(
    index: &Index,
    query: &str,
    near: Option<Coord>,
    limit: usize,
) -> Result<Vec<Hit>, OsmError> {
    let query = query.trim().to_lowercase();
    let words: Vec<&str> = query.split_whitespace().collect();
    let Some(longest) = words.iter().max_by_key(|w| w.len()) else {
        return Ok(Vec::new());
    };
    let mut hits: Vec<Hit> = Vec::new();
    for p in index.places_containing(longest)? {
        let Some(name) = p.name.clone() else { continue };
        let lower_name = name.to_lowercase();
        let all = super::index::search_text(Some(&name), &p.address);
        if !words.iter().all(|w| all.contains(w)) {
            continue;
        }
        if let Some(h) = hits.iter_mut().find(|h| h.osm == p.osm) {
            h.categories.push(p.category);
            continue;
        }
        hits.push(Hit {
            osm: p.osm,
            rank: rank(&lower_name, &query, &words),
            name,
            categories: vec![p.category],
            address: p.address,
            distance_m: near.map(|n| haversine_km(n, p.coord) * 1000.0),
            coord: p.coord,
        });
    }
    for h in &mut hits {
        h.categories.sort();
        h.categories.dedup();
    }
    hits.sort_by(|a, b| {
        a.rank
            .cmp(&b.rank)
            .then(
                a.distance_m
                    .unwrap_or(0.0)
                    .total_cmp(&b.distance_m.unwrap_or(0.0)),
            )
            .then_with(|| a.name.cmp(&b.name))
            .then(a.osm.cmp(&b.osm))
    });
    hits.truncate(limit);
    Ok(hits)
}

fn rank(name: &str, query: &str, words: &[&str]) -> u8 {
    if name == query {
        0
    } else if name.starts_with(query) {
        1
    } else if name.contains(query) {
        2
    } else if words.iter().all(|w| name.contains(w)) {
        3
    } else {
        4
    }
}
