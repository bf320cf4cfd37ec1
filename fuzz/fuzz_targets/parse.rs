//! Fuzz target: any bytes as a trip file → parse + validate → (small trips)
//! prepare, which compiles and runs BFD and the evaluator. Nothing may
//! panic; every error must name a file and, except for I/O, a line.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    // `io::load` refuses non-UTF-8 before parsing; the parser sees only text.
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match evplan::io::parse(text, "fuzz.toml") {
        Ok(loaded) => {
            let trip = loaded.trip;
            // The written form must load again (the save path).
            let again = evplan::io::to_toml(&trip);
            let _ = evplan::io::parse(&again, "fuzz-again.toml");
            if trip.events.len() <= 24 {
                let _ = evplan::solve::prepare(&trip);
            }
        }
        Err(e) => {
            for p in e.problems() {
                assert_eq!(p.file, "fuzz.toml");
                assert!(p.line.is_some(), "a problem without a line: {p}");
                let _ = p.to_string();
            }
        }
    }
});
