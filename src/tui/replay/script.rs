//! The replay script format (docs/tui.md): one step per line, `#` comments.
//!
//! ```text
//! # settings, before the first step
//! seed 1                 # solver seed (default 1)
//! iterations 200         # solver iteration limit (default 200; no time limit)
//! solver bfd             # the solver chosen at start (default: the app's default)
//! date 2026-12-14        # "today", the first day of a new trip (default 2026-12-14)
//! size 120x40            # the screen (default: the --size option)
//! tz Europe/Berlin       # the zone calendar imports convert to (default Europe/Berlin)
//! early-stop off         # run the whole budget (default on: stop when converged)
//! # steps
//! key a                  # one or more keys: a, K, enter, esc, tab, ctrl-s, shift-up, f1, space
//! keys j j enter         # the same
//! type Market Nord @ 49.031, 12.110   # types the rest of the line, character by character
//! resize 80x24
//! click 10 5             # left click at column 10, row 5 (from 0)
//! wait                   # wait for the solver to finish (at most 120 s)
//! wait-plan              # wait until the running solve shows its first plan (or finishes)
//! snapshot after-solve   # writes after-solve.txt
//! expect Charging        # fails the replay unless the screen shows this text
//! expect-not panicked    # fails it if the screen shows this text
//! terminate              # as on SIGTERM: unsaved edits to the recovery file, then quit
//! ```

use chrono::NaiveDate;

use crate::tui::keymap::Chord;

/// Settings of a script.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Solver seed.
    pub seed: u64,
    /// Solver iteration limit.
    pub iterations: u64,
    /// The solver chosen at start.
    pub solver: Option<String>,
    /// "Today".
    pub date: NaiveDate,
    /// The screen size, when the script sets it.
    pub size: Option<(u16, u16)>,
    /// The local zone of calendar imports.
    pub tz: chrono_tz::Tz,
    /// Stop the solver when converged.
    pub early_stop: bool,
}

impl Default for Settings {
    fn default() -> Settings {
        Settings {
            seed: 1,
            iterations: 200,
            solver: None,
            date: NaiveDate::from_ymd_opt(2026, 12, 14).unwrap_or_default(),
            size: None,
            tz: crate::interop::tz::DEFAULT_TZ,
            early_stop: true,
        }
    }
}

/// One step.
#[derive(Debug, Clone, PartialEq)]
pub enum Step {
    /// Press keys.
    Keys(Vec<Chord>),
    /// Type text.
    Type(String),
    /// Resize the screen.
    Resize(u16, u16),
    /// A left click.
    Click(u16, u16),
    /// Wait for the solver.
    Wait,
    /// Wait for the running solve's first plan on screen.
    WaitPlan,
    /// Write the screen to `<name>.txt`.
    Snapshot(String),
    /// The screen must show this text.
    Expect(String),
    /// The screen must not show this text.
    ExpectNot(String),
    /// What a SIGTERM does: the recovery file is written and the app quits.
    Terminate,
}

/// A parsed script: settings, then steps with their line numbers.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Script {
    /// The settings.
    pub settings: Settings,
    /// The steps and the line each came from.
    pub steps: Vec<(usize, Step)>,
}

/// `120x40` → (120, 40).
pub fn parse_size(text: &str) -> Result<(u16, u16), String> {
    let (w, h) = text
        .trim()
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("`{text}` is not a size like 120x40"))?;
    let w: u16 = w
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a size like 120x40"))?;
    let h: u16 = h
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a size like 120x40"))?;
    if w < 20 || h < 8 {
        return Err(format!("`{text}` is too small (at least 20x8)"));
    }
    Ok((w, h))
}

/// Parses a script; errors name the line.
pub fn parse(text: &str) -> Result<Script, String> {
    let mut script = Script::default();
    for (k, raw) in text.lines().enumerate() {
        let line_no = k + 1;
        let err = |msg: String| format!("line {line_no}: {msg}");
        let trimmed = raw.trim_start();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let (word, rest) = trimmed.split_once(' ').unwrap_or((trimmed, ""));
        // `type` keeps its text as written (inner and trailing spaces too); the others drop comments.
        let arg = if word == "type" || word == "text" {
            rest
        } else {
            rest.split(" #").next().unwrap_or("").trim()
        };
        let setting = matches!(
            word,
            "seed" | "iterations" | "solver" | "date" | "size" | "tz" | "early-stop"
        );
        if setting && !script.steps.is_empty() {
            return Err(err(format!("`{word}` must come before the first step")));
        }
        let s = &mut script.settings;
        let step = match word {
            "seed" => {
                s.seed = arg
                    .parse()
                    .map_err(|_| err(format!("`{arg}` is not a seed")))?;
                None
            }
            "iterations" => {
                s.iterations = arg
                    .parse()
                    .map_err(|_| err(format!("`{arg}` is not a number of iterations")))?;
                None
            }
            "solver" => {
                s.solver = Some(arg.to_string());
                None
            }
            "date" => {
                s.date = NaiveDate::parse_from_str(arg, "%Y-%m-%d")
                    .map_err(|_| err(format!("`{arg}` is not a date like 2026-12-14")))?;
                None
            }
            "size" => {
                s.size = Some(parse_size(arg).map_err(err)?);
                None
            }
            "early-stop" => {
                s.early_stop = match arg {
                    "on" => true,
                    "off" => false,
                    _ => return Err(err(format!("`{arg}` is not on or off"))),
                };
                None
            }
            "tz" => {
                s.tz = arg.parse().map_err(|_| {
                    err(format!(
                        "`{arg}` is not an IANA time zone name such as Europe/Berlin"
                    ))
                })?;
                None
            }
            "key" | "keys" => {
                let chords = arg
                    .split_whitespace()
                    .map(Chord::parse)
                    .collect::<Result<Vec<_>, _>>()
                    .map_err(err)?;
                if chords.is_empty() {
                    return Err(err("`key` needs at least one key".into()));
                }
                Some(Step::Keys(chords))
            }
            "type" | "text" => Some(Step::Type(arg.to_string())),
            "resize" => {
                let (w, h) = parse_size(arg).map_err(err)?;
                Some(Step::Resize(w, h))
            }
            "click" => {
                let nums: Vec<u16> = arg
                    .split_whitespace()
                    .filter_map(|n| n.parse().ok())
                    .collect();
                let [x, y] = nums.as_slice() else {
                    return Err(err("write `click COLUMN ROW`".into()));
                };
                Some(Step::Click(*x, *y))
            }
            "wait" | "wait-for-solver" => Some(Step::Wait),
            "wait-plan" => Some(Step::WaitPlan),
            "terminate" => Some(Step::Terminate),
            "snapshot" => {
                let ok = !arg.is_empty()
                    && arg
                        .chars()
                        .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
                if !ok {
                    return Err(err(
                        "a snapshot needs a name of letters, digits, - and _".into()
                    ));
                }
                Some(Step::Snapshot(arg.to_string()))
            }
            "expect" if !arg.is_empty() => Some(Step::Expect(arg.to_string())),
            "expect-not" if !arg.is_empty() => Some(Step::ExpectNot(arg.to_string())),
            other => return Err(err(format!("unknown step `{other}`"))),
        };
        if let Some(step) = step {
            script.steps.push((line_no, step));
        }
    }
    Ok(script)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_settings_and_steps() {
        let text = "# demo\nseed 3\niterations 10\nsolver bfd\nsize 80x24\nkeys a ctrl-s\ntype Dentist at 9 \nwait\nsnapshot one\nexpect f 0.\nclick 3 4\n";
        let s = parse(text).expect("parses");
        assert_eq!(s.settings.seed, 3);
        assert_eq!(s.settings.iterations, 10);
        assert_eq!(s.settings.size, Some((80, 24)));
        assert_eq!(s.steps.len(), 6);
        assert_eq!(s.steps[1], (7, Step::Type("Dentist at 9 ".into())));
        assert_eq!(s.steps[5].1, Step::Click(3, 4));
    }

    #[test]
    fn errors_name_the_line() {
        assert_eq!(
            parse("key a\nseed 2\n"),
            Err("line 2: `seed` must come before the first step".into())
        );
        assert!(parse("key hyper-q").is_err_and(|e| e.starts_with("line 1:")));
        assert!(parse("jump\n").is_err());
        assert!(parse("snapshot a/b\n").is_err());
        assert!(parse("resize 5x5\n").is_err());
    }
}
