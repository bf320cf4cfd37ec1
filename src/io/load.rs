//! Loading a trip file: TOML → raw tables → model, then [`validate`].
//!
//! The document is parsed once with spans ([`DeTable::parse`]); every
//! section and every `[[place]]`, `[[event]]` and `[[station]]` item is
//! deserialized on its own, so one bad item does not hide the next. Items
//! that could not be read are left out of the semantic check (and their
//! indices mapped back), so that every problem of the file is reported at
//! once without follow-on noise.

use std::path::Path;

use serde::de::DeserializeOwned;
use toml::Spanned;
use toml::de::{DeTable, DeValue, ValueDeserializer};

use super::convert::Sink;
use super::problem::{LoadError, Problem};
use super::spans::SpanIndex;
use crate::model::Trip;
use crate::model::validate::{Severity, validate};

mod event;
mod items;

/// A trip read from a file, with the warnings found.
#[derive(Debug, Clone, PartialEq)]
pub struct Loaded {
    /// The trip.
    pub trip: Trip,
    /// Problems that do not stop planning (codes `W…`).
    pub warnings: Vec<Problem>,
}

/// Reads and checks the trip file at `path`.
pub fn load(path: &Path) -> Result<Loaded, LoadError> {
    load_allowing(path, &[])
}

/// Reads and checks the trip file at `path`, with the semantic errors of the
/// `allowed` codes let through (`evplan enrich` reads trips with unresolved
/// categories, E045, this way).
pub fn load_allowing(path: &Path, allowed: &[&str]) -> Result<Loaded, LoadError> {
    let bytes = std::fs::read(path).map_err(|source| LoadError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let file = path.display().to_string();
    match String::from_utf8(bytes) {
        Ok(text) => parse_allowing(&text, &file, allowed),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            Err(LoadError::Syntax(Box::new(not_utf8(
                e.as_bytes(),
                at,
                &file,
            ))))
        }
    }
}

/// The first byte that is not UTF-8, as a problem on its line.
fn not_utf8(bytes: &[u8], at: usize, file: &str) -> Problem {
    let before = &bytes[..at];
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    // The part of the line before the bad byte is valid UTF-8.
    let line_text = String::from_utf8_lossy(&bytes[line_start..at]);
    let byte = bytes.get(at).copied().unwrap_or(0);
    Problem {
        file: file.to_string(),
        line: Some(line),
        field: key_of_line(&line_text),
        code: "E001",
        message: format!(
            "the file is not UTF-8 text: byte 0x{byte:02X} at column {} cannot be read",
            at - line_start + 1
        ),
        hint: "save the file as UTF-8 (in most editors: Save with encoding → UTF-8)".to_string(),
    }
    .tidy()
}

/// The key or table header a line of TOML starts with ("" for a comment).
fn key_of_line(line_text: &str) -> String {
    let line_text = line_text.trim();
    if line_text.starts_with('#') {
        String::new()
    } else if line_text.starts_with('[') {
        line_text
            .split(']')
            .next()
            .unwrap_or("")
            .trim_matches('[')
            .trim()
            .to_string()
    } else {
        line_text.split('=').next().unwrap_or("").trim().to_string()
    }
}

/// Parses and checks a trip file's text; `file` names it in problems.
pub fn parse(text: &str, file: &str) -> Result<Loaded, LoadError> {
    parse_allowing(text, file, &[])
}

/// [`parse`], with the semantic errors of the `allowed` codes let through.
pub fn parse_allowing(text: &str, file: &str, allowed: &[&str]) -> Result<Loaded, LoadError> {
    let doc = DeTable::parse(text)
        .map_err(|e| LoadError::Syntax(Box::new(syntax_problem(text, file, &e))))?;
    let index = SpanIndex::new(text, &doc);
    let mut sink = Sink::new(file, &index);
    let read = items::read(doc.get_ref(), file, &mut sink);
    let mut warnings = Vec::new();
    if let Some(read) = read {
        let clean = sink.problems.is_empty();
        for issue in validate(&read.trip) {
            if issue.is_error() && allowed.contains(&issue.code) {
                continue;
            }
            let Some(path) = read.file_path(&issue.field) else {
                continue;
            };
            if !clean && read.refers_to_dropped(&issue) {
                continue;
            }
            let p = sink
                .problem(&path, issue.code, issue.message, issue.hint)
                .tidy();
            match issue.severity {
                Severity::Error => sink.problems.push(p),
                Severity::Warning => warnings.push(p),
            }
        }
        if sink.problems.is_empty() {
            return Ok(Loaded {
                trip: read.trip,
                warnings,
            });
        }
    }
    let mut problems: Vec<Problem> = sink.problems.into_iter().map(Problem::tidy).collect();
    problems.sort_by_key(|p| p.line);
    Err(LoadError::Invalid(problems))
}

/// Parses a trip file's text without the semantic checks (`validate`), for
/// files the planner wrote itself, such as its recovery files, which may
/// hold a trip the user is still fixing. Syntax and type errors still fail.
pub fn parse_unchecked(text: &str, file: &str) -> Result<Trip, LoadError> {
    let doc = DeTable::parse(text)
        .map_err(|e| LoadError::Syntax(Box::new(syntax_problem(text, file, &e))))?;
    let index = SpanIndex::new(text, &doc);
    let mut sink = Sink::new(file, &index);
    match items::read(doc.get_ref(), file, &mut sink) {
        Some(read) if sink.problems.is_empty() => Ok(read.trip),
        _ => Err(LoadError::Invalid(
            sink.problems.into_iter().map(Problem::tidy).collect(),
        )),
    }
}

/// A TOML grammar error as a problem on its line.
fn syntax_problem(text: &str, file: &str, e: &toml::de::Error) -> Problem {
    let index = SpanIndex::lines_only(text);
    let offset = e
        .span()
        .map_or(0, |s| s.start.min(text.len().saturating_sub(1)));
    let line = index.line_of(offset);
    let line_text = text.lines().nth(line - 1).unwrap_or("");
    let field = key_of_line(line_text);
    Problem {
        file: file.to_string(),
        line: Some(line),
        field,
        code: "E001",
        message: format!("TOML syntax error: {}", e.message()),
        hint: "fix the TOML syntax on this line (strings in \"quotes\", arrays in [ ], one key per line)"
            .to_string(),
    }
    .tidy()
}

/// Deserializes one value; a failure becomes a problem (`None`).
fn read_value<T: DeserializeOwned>(
    value: &Spanned<DeValue<'_>>,
    path: &str,
    sink: &mut Sink<'_>,
) -> Option<T> {
    match T::deserialize(ValueDeserializer::from(value.clone())) {
        Ok(v) => Some(v),
        Err(e) => {
            // An error about the whole value belongs to its path, not to a part.
            let whole = e.span().is_some_and(|s| s.start == value.span().start);
            serde_problem(&e, path, whole, sink);
            None
        }
    }
}

/// Deserializes a table (serde would also take an array for a struct).
fn read_table<T: DeserializeOwned>(
    value: &Spanned<DeValue<'_>>,
    path: &str,
    header: &str,
    sink: &mut Sink<'_>,
) -> Option<T> {
    if value.get_ref().is_table() {
        return read_value(value, path, sink);
    }
    let hint = if header.starts_with("[[") {
        format!("write each item under its own {header} header")
    } else {
        format!("write it once, as a {header} table (single brackets)")
    };
    let found = value.get_ref().type_str();
    sink.push(
        path,
        "E003",
        format!("expected a {header} table, found {found}"),
        hint,
    );
    None
}

/// A serde error (unknown field, wrong type, missing field) as a problem.
fn serde_problem(e: &toml::de::Error, item: &str, whole: bool, sink: &mut Sink<'_>) {
    let at = e
        .span()
        .filter(|_| !whole)
        .and_then(|s| sink.index().path_at(s.start))
        .filter(|p| {
            *p == item || p.starts_with(&format!("{item}.")) || p.starts_with(&format!("{item}["))
        })
        .unwrap_or(item)
        .to_string();
    let msg = e.message();
    if let Some(name) = backticked(msg, "missing field `") {
        sink.push(
            &format!("{at}.{name}"),
            "E004",
            format!("missing field `{name}`"),
            format!("add `{name} = ...`"),
        );
    } else if let Some(name) = backticked(msg, "unknown field `") {
        let path = if sink.index().has(&at) {
            at
        } else {
            format!("{at}.{name}")
        };
        let allowed = msg
            .split_once("expected ")
            .map(|(_, rest)| rest.replace('`', ""))
            .unwrap_or_default();
        sink.push(
            &path,
            "E002",
            format!("unknown field `{name}`"),
            format!("remove it or fix the spelling; expected {allowed}"),
        );
    } else {
        sink.push(
            &at,
            "E003",
            friendly_type_message(msg),
            "write a value of the expected type".to_string(),
        );
    }
}

/// The text between `prefix` and the next backtick.
fn backticked<'m>(msg: &'m str, prefix: &str) -> Option<&'m str> {
    let rest = msg.strip_prefix(prefix)?;
    rest.split('`').next()
}

/// serde's type words in a user's words.
fn friendly_type_message(msg: &str) -> String {
    msg.replace("expected f64", "expected a number")
        .replace("expected u32", "expected a whole number ≥ 0")
        .replace("expected a sequence", "expected an array")
        .replace("invalid type: sequence", "invalid type: array")
        .replace("invalid type: map", "invalid type: table")
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRIP: &str = r#"format = 1
[vehicle]
range_km = 100
max_range_km = 300
reserve_km = 20
consumption_kwh_per_100km = 17
max_dc_kw = 100
max_ac_kw = 11
plugs = ["CCS"]
[[place]]
id = "home"
lat = 49.0
lon = 12.1
charger = { power_kw = 11, plug = "Type2" }
[start]
place = "home"
at = START
"#;

    fn with(start: &str, extra: &str) -> Result<Loaded, LoadError> {
        parse(
            &format!("{}{extra}", TRIP.replace("START", start)),
            "dir/t.toml",
        )
    }

    fn first(r: Result<Loaded, LoadError>) -> Problem {
        match r {
            Ok(l) => panic!("loaded: {:?}", l.trip),
            Err(e) => e.problems()[0].clone(),
        }
    }

    #[test]
    fn date_times_native_quoted_and_without_seconds() {
        let a = with("2026-12-14T07:00:00", "").expect("native");
        let b = with("\"2026-12-14T07:00:00\"", "").expect("quoted");
        let c = with("2026-12-14T07:00", "").expect("no seconds");
        let d = with("\"2026-12-14 07:00:00\"", "").expect("space instead of T");
        assert_eq!(a.trip.start, b.trip.start);
        assert_eq!(a.trip.start, c.trip.start);
        assert_eq!(a.trip.start, d.trip.start);
        assert_eq!(a.trip.name, "t", "the name defaults to the file stem");
        let p = first(with("2026-12-14", ""));
        assert_eq!(
            (p.line, p.field.as_str(), p.code),
            (Some(17), "start.at", "E005")
        );
        let p = first(with("2026-12-14T07:00:00Z", ""));
        assert!(p.message.contains("offset"), "{p}");
    }

    #[test]
    fn problems_inside_inline_tables_point_at_the_key() {
        let text = TRIP
            .replace("START", "2026-12-14T07:00:00")
            .replace("power_kw = 11", "power_kw = \"11\"");
        let p = first(parse(&text, "t.toml"));
        assert_eq!(
            (p.line, p.field.as_str(), p.code),
            (Some(14), "place[0] (home).charger.power_kw", "E003")
        );
        let extra = "[[event]]\nkind = \"flexible\"\nid = \"e\"\nduration = \"1h\"\ncandidates = [\n  { name = \"a\", lat = 1, lon = 2 },\n  { name = \"b\", lat = 1, lon = 2, foo = 3 },\n]\n";
        let p = first(with("2026-12-14T07:00:00", extra));
        assert_eq!(
            (p.line, p.field.as_str(), p.code),
            (Some(24), "event[0] (e).candidates[1].foo", "E002")
        );
    }

    #[test]
    fn sections_of_the_wrong_shape() {
        let p = first(parse(
            &TRIP
                .replace("[vehicle]", "[[vehicle]]")
                .replace("START", "2026-12-14T07:00:00"),
            "t.toml",
        ));
        assert_eq!(
            (p.line, p.field.as_str(), p.code),
            (Some(2), "vehicle", "E003")
        );
        assert!(p.message.contains("array"), "{p}");
        let p = first(with("2026-12-14T07:00:00", "[travel]\nids = [\"home\"]\n"));
        assert_eq!((p.field.as_str(), p.code), ("travel.distance_km", "E004"));
    }

    #[test]
    fn a_syntax_error_names_its_line_and_key() {
        let Err(LoadError::Syntax(p)) = with("2026-12-14T07:00:00", "[end]\nlatest = 2026-12-1\n")
        else {
            panic!("syntax error expected");
        };
        assert_eq!(
            (p.line, p.field.as_str(), p.code),
            (Some(19), "latest", "E001")
        );
        assert!(
            p.to_string()
                .starts_with("dir/t.toml:19: latest: TOML syntax error"),
            "{p}"
        );
    }
}
