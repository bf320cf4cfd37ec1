//! Fuzz target: any bytes as an `.osm.pbf` extract → the framing check and
//! both reading passes. Nothing may panic, and no input may make the reader
//! allocate what a blob claims beyond the format's limits (run with
//! `-rss_limit_mb`). Seeds: tests/data/osm/*.osm.pbf and tests/data/osm/hostile/.
#![no_main]

use std::io::Cursor;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let matcher = evplan::osm::Categories::builtin().matcher();
    let open = || Ok(Cursor::new(data));
    match evplan::osm::read::read(open, &matcher) {
        Ok(x) => {
            for s in &x.stations {
                assert!(s.power_kw > 0.0 && s.points > 0 && !s.plugs.is_empty());
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
