//! A routing engine in `[travel]`: a plain-http URL, a sane profile name and
//! timeout (docs/data.md, "Routing engines").

use super::{Found, num};
use crate::model::{Travel, Trip};

/// The longest timeout of one request accepted, seconds.
const MAX_TIMEOUT_S: f64 = 3600.0;

pub(super) fn check(trip: &Trip, found: &mut Found) {
    let Some(Travel::Engine(e)) = &trip.travel else {
        return;
    };
    if let Err(why) = url_problem(&e.url) {
        found.error(
            "travel.url",
            "E043",
            format!("url \"{}\" cannot be used: {why}", e.url),
            "write the server's address as http://HOST:PORT (an https server needs a local http proxy, see docs/data.md)",
        );
    }
    if let Some(p) = &e.profile
        && (p.is_empty()
            || !p
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-'))
    {
        found.error(
            "travel.profile",
            "E044",
            format!("profile \"{p}\" is not a profile name"),
            format!(
                "use letters, digits, '_' or '-' (e.g. \"{}\"), or leave profile out for the car default",
                e.kind.default_profile()
            ),
        );
    }
    if let Some(t) = e.timeout_s
        && !(t.is_finite() && t > 0.0 && t <= MAX_TIMEOUT_S)
    {
        found.error(
            "travel.timeout_s",
            "E011",
            format!(
                "timeout_s = {} is not a number of seconds in (0, {MAX_TIMEOUT_S}]",
                num(t)
            ),
            "give the timeout of one request in seconds, e.g. 30",
        );
    }
}

/// Why a URL cannot be used for a routing engine, if it cannot.
pub fn url_problem(url: &str) -> Result<(), String> {
    let rest = if let Some(rest) = url.strip_prefix("http://") {
        rest
    } else if url.starts_with("https://") {
        return Err("https is not supported (evplan speaks plain http)".to_string());
    } else {
        return Err("it does not start with http://".to_string());
    };
    if url.chars().any(|c| c.is_whitespace() || c.is_control()) {
        return Err("it contains spaces or control characters".to_string());
    }
    if rest.contains(['?', '#']) {
        return Err("it has a query or fragment (give only the server's base address)".to_string());
    }
    let authority = rest.split('/').next().unwrap_or("");
    if authority.contains('@') {
        return Err("user names and passwords in the URL are not supported".to_string());
    }
    let (host, port) = if let Some(v6) = authority.strip_prefix('[') {
        match v6.split_once(']') {
            Some((h, "")) => (h, None),
            Some((h, p)) => (h, Some(p.strip_prefix(':').unwrap_or(p))),
            None => return Err("an IPv6 address without its closing ']'".to_string()),
        }
    } else {
        match authority.split_once(':') {
            Some((h, p)) => (h, Some(p)),
            None => (authority, None),
        }
    };
    if host.is_empty() {
        return Err("it names no host".to_string());
    }
    if let Some(p) = port
        && !matches!(p.parse::<u16>(), Ok(n) if n > 0)
    {
        return Err(format!("port \"{p}\" is not a number from 1 to 65535"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::url_problem;

    #[test]
    fn urls() {
        assert!(url_problem("http://127.0.0.1:8002").is_ok());
        assert!(url_problem("http://localhost/valhalla/").is_ok());
        assert!(url_problem("http://[::1]:5000").is_ok());
        assert!(url_problem("http://[::1]").is_ok());
        for bad in [
            "https://router.project-osrm.org",
            "127.0.0.1:8002",
            "http://",
            "http://:80",
            "http://host:0",
            "http://host:99999",
            "http://host:x",
            "http://ho st",
            "http://host/?a=1",
            "http://u:p@host",
        ] {
            assert!(url_problem(bad).is_err(), "{bad}");
        }
    }
}
