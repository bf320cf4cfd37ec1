//! A lenient reader of iCalendar's structure (RFC 5545 §3.1): content lines
//! and the `BEGIN`/`END` tree of components. It accepts what real clients
//! write that a strict parser refuses: a byte-order mark, CRLF, LF or CR
//! line ends, lines folded with a space or a tab, lowercase names, several
//! `VCALENDAR`s in one file, and a missing or misplaced `END`. What it cannot
//! read is told in [`Parsed::notes`], never dropped silently.

/// Components nested deeper than this are ignored (a calendar has 3 levels:
/// VCALENDAR, VEVENT, VALARM).
const MAX_DEPTH: usize = 12;

/// One content line: `NAME;PARAM=VALUE:value`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Line {
    /// The property name, uppercase.
    pub name: String,
    /// Its parameters: uppercase name, value without quotes.
    pub params: Vec<(String, String)>,
    /// The value as written (still escaped).
    pub value: String,
    /// The line number (1-based) where the content line starts.
    pub line: usize,
}

impl Line {
    /// The value of parameter `name` (uppercase), if any.
    pub fn param(&self, name: &str) -> Option<&str> {
        self.params
            .iter()
            .find(|(k, _)| k == name)
            .map(|(_, v)| v.as_str())
    }
}

/// A component: `BEGIN:NAME` … `END:NAME`.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Block {
    /// The component name, uppercase (`VEVENT`).
    pub name: String,
    /// Its properties in file order.
    pub props: Vec<Line>,
    /// Its sub-components.
    pub children: Vec<Block>,
    /// The line of its `BEGIN`.
    pub line: usize,
}

impl Block {
    /// The first property called `name` (uppercase).
    pub fn get(&self, name: &str) -> Option<&Line> {
        self.props.iter().find(|p| p.name == name)
    }

    /// Every property called `name`.
    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Line> + 'a {
        self.props.iter().filter(move |p| p.name == name)
    }

    /// The children called `name`.
    pub fn blocks<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Block> + 'a {
        self.children.iter().filter(move |b| b.name == name)
    }
}

/// The calendars of a file and what was ignored while reading them.
#[derive(Debug, Clone, Default)]
pub struct Parsed {
    /// Every `VCALENDAR` in the file.
    pub calendars: Vec<Block>,
    /// Lines that were ignored, and why.
    pub notes: Vec<String>,
}

/// Reads the structure of `text`. Fails only when there is no
/// `BEGIN:VCALENDAR` at all.
pub fn parse(text: &str) -> Result<Parsed, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Parsed::default();
    // The open components; the bottom one is a root that collects calendars.
    let mut stack: Vec<Block> = vec![Block::default()];
    let mut ignored_deep = 0usize;
    for (line, content) in unfold(text) {
        if content.trim().is_empty() {
            continue;
        }
        let Some(l) = content_line(&content, line) else {
            out.notes.push(format!(
                "line {line} ignored: not NAME:VALUE ({})",
                shorten(&content)
            ));
            continue;
        };
        match l.name.as_str() {
            "BEGIN" => {
                let name = l.value.trim().to_ascii_uppercase();
                if ignored_deep > 0 || stack.len() > MAX_DEPTH {
                    ignored_deep += 1;
                    continue;
                }
                if stack.len() == 1 && name != "VCALENDAR" {
                    out.notes.push(format!(
                        "line {line} ignored: BEGIN:{} outside a VCALENDAR",
                        shorten(&name)
                    ));
                }
                stack.push(Block {
                    name,
                    line,
                    ..Block::default()
                });
            }
            "END" => {
                if ignored_deep > 0 {
                    ignored_deep -= 1;
                    continue;
                }
                let name = l.value.trim().to_ascii_uppercase();
                match stack.iter().rposition(|b| b.name == name) {
                    Some(pos) if pos > 0 => {
                        while stack.len() > pos {
                            close(&mut stack, &mut out);
                        }
                    }
                    _ => out.notes.push(format!(
                        "line {line} ignored: END:{} without its BEGIN",
                        shorten(&name)
                    )),
                }
            }
            _ => {
                if ignored_deep > 0 {
                    continue;
                }
                let depth = stack.len();
                match stack.last_mut() {
                    Some(top) if depth > 1 => top.props.push(l),
                    _ => out.notes.push(format!(
                        "line {line} ignored: {} outside a VCALENDAR",
                        l.name
                    )),
                }
            }
        }
    }
    if ignored_deep > 0 {
        out.notes.push(format!(
            "components nested deeper than {MAX_DEPTH} levels were ignored"
        ));
    }
    while stack.len() > 1 {
        if let Some(b) = stack.last() {
            out.notes.push(format!(
                "BEGIN:{} on line {} has no END (closed at the end of the file)",
                b.name, b.line
            ));
        }
        close(&mut stack, &mut out);
    }
    if out.calendars.is_empty() {
        return Err("there is no BEGIN:VCALENDAR".to_string());
    }
    Ok(out)
}

/// Closes the top component: into its parent, or into the calendars.
fn close(stack: &mut Vec<Block>, out: &mut Parsed) {
    let Some(block) = stack.pop() else {
        return;
    };
    if stack.len() == 1 {
        if block.name == "VCALENDAR" {
            out.calendars.push(block);
        }
    } else if let Some(parent) = stack.last_mut() {
        parent.children.push(block);
    }
}

/// The logical lines of `text` with the number of their first physical line:
/// CRLF, LF and lone CR end a line; a line starting with a space or a tab
/// continues the previous one (the one whitespace character is dropped).
fn unfold(text: &str) -> Vec<(usize, String)> {
    let mut out: Vec<(usize, String)> = Vec::new();
    let physical = text.split('\n').flat_map(|l| {
        let l = l.strip_suffix('\r').unwrap_or(l);
        l.split('\r')
    });
    for (i, raw) in physical.enumerate() {
        match (raw.strip_prefix([' ', '\t']), out.last_mut()) {
            (Some(rest), Some(last)) => last.1.push_str(rest),
            _ => out.push((i + 1, raw.to_string())),
        }
    }
    out
}

/// Splits `NAME;P=V;Q="a:b":value`; `None` when there is no name or no colon.
fn content_line(text: &str, line: usize) -> Option<Line> {
    let end = text.find([';', ':'])?;
    let name = text[..end].trim().to_ascii_uppercase();
    if name.is_empty() {
        return None;
    }
    let mut params = Vec::new();
    let mut rest = &text[end..];
    while let Some(after) = rest.strip_prefix(';') {
        let eq = after.find(['=', ':', ';']).unwrap_or(after.len());
        let key = after[..eq].trim().to_ascii_uppercase();
        let mut tail = &after[eq..];
        let mut value = String::new();
        if let Some(v) = tail.strip_prefix('=') {
            // A value: quoted strings may hold ';' and ':'.
            tail = v;
            loop {
                if let Some(q) = tail.strip_prefix('"') {
                    let close = q.find('"').unwrap_or(q.len());
                    value.push_str(&q[..close]);
                    tail = q.get(close + 1..).unwrap_or("");
                } else {
                    let stop = tail.find([';', ':', '"']).unwrap_or(tail.len());
                    value.push_str(&tail[..stop]);
                    tail = &tail[stop..];
                    if !tail.starts_with('"') {
                        break;
                    }
                }
            }
        }
        params.push((key, value));
        rest = tail;
    }
    let value = rest.strip_prefix(':')?;
    Some(Line {
        name,
        params,
        value: value.to_string(),
        line,
    })
}

/// At most 40 characters of `text`, for messages.
pub fn shorten(text: &str) -> String {
    clip(text, 40)
}

/// At most `max` characters of `text` with control characters shown as
/// `?`, so that no message echoes megabytes or terminal escapes.
pub fn clip(text: &str, max: usize) -> String {
    let mut s: String = text
        .chars()
        .take(max)
        .map(|c| if c.is_control() { '?' } else { c })
        .collect();
    if text.chars().nth(max).is_some() {
        s.push('…');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lenient_structure() {
        let text = "\u{feff}BEGIN:VCALENDAR\r\nX-WR-CALNAME:A\r\nBEGIN:VEVENT\r\nSUMMARY:long\r\n\ttext\r\n folded\nDTSTART;TZID=\"Europe/Berlin\";X-A=b:20261214T090000\rEND:VEVENT\nEND:VCALENDAR\nBEGIN:VCALENDAR\nbegin:vevent\nsummary:two\nEND:VCALENDAR\n";
        let p = parse(text).expect("reads");
        assert_eq!(p.calendars.len(), 2);
        let ev = &p.calendars[0].children[0];
        assert_eq!(ev.name, "VEVENT");
        assert_eq!(
            ev.get("SUMMARY").map(|l| l.value.as_str()),
            Some("longtextfolded")
        );
        let start = ev.get("DTSTART").expect("there");
        assert_eq!(start.param("TZID"), Some("Europe/Berlin"));
        assert_eq!(start.value, "20261214T090000");
        assert_eq!(start.line, 7);
        // The second calendar's VEVENT was not closed: closed by END:VCALENDAR.
        assert_eq!(
            p.calendars[1].children[0].get("SUMMARY").map(|l| l.line),
            Some(12)
        );
        assert!(parse("hello\nworld").is_err());
        assert!(parse("").is_err());
    }

    #[test]
    fn quoted_parameters_and_odd_lines() {
        let l =
            content_line("ATTENDEE;CN=\"Doe; Jane:x\";ROLE=REQ:mailto:j@x.org", 3).expect("a line");
        assert_eq!(l.param("CN"), Some("Doe; Jane:x"));
        assert_eq!(l.param("ROLE"), Some("REQ"));
        assert_eq!(l.value, "mailto:j@x.org");
        assert_eq!(content_line("no colon here", 1), None);
        assert_eq!(content_line(":value", 1), None);
        assert!(content_line("A;\"", 1).is_none());
    }
}
