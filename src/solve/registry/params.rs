//! The parameters of each solver, `key=value`, turned into the solver's
//! own parameter struct.

use std::str::FromStr;

use super::{Built, ParamError};
use crate::solve::exact::Hot;

/// A parameter value parsed as `T`.
fn number<T: FromStr>(key: &str, value: &str, what: &str) -> Result<T, ParamError> {
    value.parse::<T>().map_err(|_| bad(key, value, what))
}

/// A value that cannot be used.
fn bad(key: &str, value: &str, why: &str) -> ParamError {
    ParamError::Bad {
        key: key.to_string(),
        value: value.to_string(),
        why: why.to_string(),
    }
}

/// A parameter the solver does not take.
fn unknown(key: &str, known: &'static [&'static str]) -> ParamError {
    ParamError::Unknown {
        key: key.to_string(),
        known,
    }
}

/// BFD, the MIP: no parameters.
pub(super) fn build_plain(own: &[(String, String)], solver: Built) -> Result<Built, ParamError> {
    match own.first() {
        Some((key, _)) => Err(unknown(key, &[])),
        None => Ok(solver),
    }
}

/// The parameters the exact solver takes.
pub(super) const EXACT_KEYS: &[&str] = &[
    "share",
    "nodes",
    "labels",
    "heuristic_labels",
    "elementary",
    "dssr",
    "strong",
    "probe",
    "root",
    "threads",
    "hot",
    "list",
    "cuts",
    "part_cuts",
];

/// The exact solver: `share` of the time for the route master (0.95; root and
/// branch-and-price tree; the root alone has at most 0.6) before the MIP;
/// `nodes`, the tree's node limit (0: the root only); `labels`, the labels
/// of one exact pricing call at most; `heuristic_labels`, of a heuristic
/// one; `elementary`, the most events priced with elementary routes;
/// `dssr`: elementary pricing with the whole memory and by decremental
/// state-space relaxation where that takes too many labels (`on`, the
/// default), always decrementally (`always`) or with the whole memory (`off`);
/// `strong`, the
/// candidates strong branching tries (0: none); `probe`, the best of them
/// scored again after heuristic pricing of their parts (0, the default:
/// none); `list`, the routes a tree part lists at most to decide its
/// gap by an integer master (0: no listing below the root); `root`, the share of the
/// time the root alone may use (its listing and integer master included);
/// `threads`, the tree nodes solved side by side (0, the default: one per core);
/// `cuts` and `part_cuts`, the rounds of subset-row cut separation at the
/// root and in each tree part (0, the default: none);
/// `hot`, the column generation's master LPs re-solved from the last
/// basis: `off`, in the tree only (`tree`, the default) or everywhere (`all`).
pub(super) fn build_exact(own: &[(String, String)]) -> Result<Built, ParamError> {
    let mut e = crate::solve::exact::Exact::default();
    for (key, value) in own {
        match key.as_str() {
            "share" => {
                e.tree_share = number(key, value, "a share between 0 and 1")?;
                if !(0.0..=1.0).contains(&e.tree_share) {
                    return Err(bad(key, value, "a share between 0 and 1"));
                }
            }
            "nodes" => e.cg.max_nodes = number(key, value, "a whole number of nodes")?,
            "labels" => e.cg.max_labels = number(key, value, "a whole number of labels")?,
            "heuristic_labels" => {
                e.cg.heuristic_labels = number(key, value, "a whole number of labels")?
            }
            "elementary" => {
                e.elementary_max_events = number(key, value, "a whole number of events")?
            }
            "root" => {
                e.cg_share = number(key, value, "a share between 0 and 1")?;
                if !(0.0..=1.0).contains(&e.cg_share) {
                    return Err(bad(key, value, "a share between 0 and 1"));
                }
            }
            "strong" => e.cg.strong = number(key, value, "a whole number of candidates")?,
            "probe" => e.cg.probe = number(key, value, "a whole number of candidates")?,
            "list" => e.cg.part_list = number(key, value, "a whole number of routes")?,
            "threads" => e.cg.threads = number(key, value, "a whole number of threads")?,
            "cuts" => e.cg.cut_rounds = number(key, value, "a whole number of rounds")?,
            "part_cuts" => e.cg.part_cuts = number(key, value, "a whole number of rounds")?,
            "hot" => {
                e.cg.hot = match value.to_ascii_lowercase().as_str() {
                    "off" => Hot::Off,
                    "tree" => Hot::Tree,
                    "all" => Hot::All,
                    _ => return Err(bad(key, value, "off, tree or all")),
                }
            }
            "dssr" => {
                (e.cg.dssr, e.cg.full_first) = match value.to_ascii_lowercase().as_str() {
                    "on" => (true, true),
                    "always" => (true, false),
                    "off" => (false, false),
                    _ => return Err(bad(key, value, "on, always or off")),
                }
            }
            _ => return Err(unknown(key, EXACT_KEYS)),
        }
    }
    Ok(Box::new(e))
}

/// Tabu search: `tenure` = `n/6`, `n/4`, `n/2`, `n`; `confirm`; `replan`.
pub(super) fn build_tabu(own: &[(String, String)]) -> Result<Built, ParamError> {
    use crate::solve::tabu::{Tabu, TabuParams, Tenure};
    let mut p = TabuParams::default();
    for (key, value) in own {
        match key.as_str() {
            "tenure" => {
                p.tenure = match value.to_ascii_lowercase().replace(' ', "").as_str() {
                    "n/6" => Tenure::Sixth,
                    "n/4" => Tenure::Quarter,
                    "n/2" => Tenure::Half,
                    "n" => Tenure::Full,
                    _ => return Err(bad(key, value, "one of n/6, n/4, n/2, n")),
                }
            }
            "confirm" => p.confirm = number(key, value, "a whole number ≥ 1")?,
            "replan" => p.replan_every = number(key, value, "a whole number of iterations")?,
            _ => return Err(unknown(key, &["tenure", "confirm", "replan"])),
        }
    }
    Ok(Box::new(Tabu { params: p }))
}

/// The parameters ALNS takes.
pub(super) const ALNS_KEYS: &[&str] = &[
    "preset",
    "dod",
    "lo",
    "hi",
    "repair",
    "destroy",
    "exact_max",
    "exact_nodes",
    "exact_time",
];

/// `preset` = `paper` or `default`, wherever it is written in `own`
/// (it sets the defaults the other parameters change).
fn preset<'a>(own: &'a [(String, String)], known: &[&str]) -> Result<&'a str, ParamError> {
    match own.iter().rev().find(|(k, _)| k == "preset") {
        None => Ok("default"),
        Some((_, v)) if known.contains(&v.as_str()) => Ok(v.as_str()),
        Some((k, v)) => Err(bad(k, v, &known.join(" or "))),
    }
}

/// ALNS: `preset` = `default` or `paper` (the paper's random repair, and
/// increasing and random DoD over the whole range 0 to 1); `dod` = a share
/// (`0.5`), `fixed`, `increasing` or `random` (with `lo`, `hi`; default 0.1
/// and 0.9, with `preset=paper` 0 and 1: all average the fixed 0.5);
/// `repair` and `destroy` = one operator (`random`, `random-cheapest`,
/// `constructive`, `exact`; `random`, `worst`, `related`) or `all`; the
/// exact repair's limits `exact_max` (events), `exact_nodes`, `exact_time`
/// (seconds per repair).
pub(super) fn build_alns(own: &[(String, String)]) -> Result<Built, ParamError> {
    let params = alns_params(own)?;
    Ok(Box::new(crate::solve::alns::Alns { params }))
}

/// The ALNS parameters of `own` (see [`build_alns`]).
pub(super) fn alns_params(
    own: &[(String, String)],
) -> Result<crate::solve::alns::AlnsParams, ParamError> {
    use crate::solve::alns::{AlnsParams, Destroy, Dod, Repair};
    let paper = preset(own, &["default", "paper"])? == "paper";
    let base = if paper {
        AlnsParams::paper()
    } else {
        AlnsParams::default()
    };
    let mut p = base.clone();
    let (mut kind, mut share) = ("fixed".to_string(), 0.5);
    let (mut lo, mut hi) = if paper { (0.0, 1.0) } else { (0.1, 0.9) };
    let unit = |key: &str, value: &str| -> Result<f64, ParamError> {
        let v: f64 = number(key, value, "a share between 0 and 1")?;
        if (0.0..=1.0).contains(&v) {
            Ok(v)
        } else {
            Err(bad(key, value, "a share between 0 and 1"))
        }
    };
    for (key, value) in own {
        match key.as_str() {
            "preset" => {}
            "dod" => match value.as_str() {
                "fixed" | "increasing" | "random" => kind = value.clone(),
                _ => {
                    kind = "fixed".into();
                    share = unit(key, value)?;
                }
            },
            "lo" => lo = unit(key, value)?,
            "hi" => hi = unit(key, value)?,
            "repair" => {
                p.repair = match value.as_str() {
                    "random" => vec![(Repair::Random, 1.0)],
                    "random-cheapest" => vec![(Repair::RandomCheapest, 1.0)],
                    "constructive" => vec![(Repair::Constructive, 1.0)],
                    "exact" => vec![(Repair::Exact, 1.0)],
                    "all" => base.repair.clone(),
                    _ => {
                        return Err(bad(
                            key,
                            value,
                            "random, random-cheapest, constructive, exact or all",
                        ));
                    }
                }
            }
            "destroy" => {
                p.destroy = match value.as_str() {
                    "random" => vec![(Destroy::Random, 1.0)],
                    "worst" => vec![(Destroy::Worst, 1.0)],
                    "related" => vec![(Destroy::Related, 1.0)],
                    "all" => base.destroy.clone(),
                    _ => return Err(bad(key, value, "random, worst, related or all")),
                }
            }
            "exact_max" => p.exact.max = number(key, value, "a whole number of events")?,
            "exact_nodes" => p.exact.nodes = number(key, value, "a whole number of nodes")?,
            "exact_time" => p.exact.time_s = number(key, value, "seconds")?,
            _ => return Err(unknown(key, ALNS_KEYS)),
        }
    }
    p.dod = match kind.as_str() {
        "increasing" => Dod::Increasing { from: lo, to: hi },
        "random" => Dod::Random { lo, hi },
        _ => Dod::Fixed(share),
    };
    Ok(p)
}

/// The parameters ACO takes.
pub(super) const ACO_KEYS: &[&str] = &[
    "preset", "alpha", "beta", "rho", "ants", "ls", "deposit", "net", "k",
];

/// ACO: `preset` = `default` or `paper` (Ant System with elitist
/// reinforcement); `alpha`, `beta`, `rho`, `ants`, `ls` (descent steps on
/// each iteration's best ant), `deposit` = `elitist`, `best` or `mmas`,
/// `net` = `on` or `off` (g = 1/(f − o) or 1/f), `k` (candidate list, 0: all).
pub(super) fn build_aco(own: &[(String, String)]) -> Result<Built, ParamError> {
    let params = aco_params(own)?;
    Ok(Box::new(crate::solve::aco::Aco { params }))
}

/// The ACO parameters of `own` (see [`build_aco`]).
pub(super) fn aco_params(
    own: &[(String, String)],
) -> Result<crate::solve::aco::AcoParams, ParamError> {
    use crate::solve::aco::{AcoParams, Deposit};
    let mut p = match preset(own, &["default", "paper"])? {
        "paper" => AcoParams::paper(),
        _ => AcoParams::default(),
    };
    let real = |key: &str, value: &str| -> Result<f64, ParamError> {
        let v: f64 = number(key, value, "a number ≥ 0")?;
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(bad(key, value, "a number ≥ 0"))
        }
    };
    for (key, value) in own {
        match key.as_str() {
            "preset" => {}
            "alpha" => p.alpha = real(key, value)?,
            "beta" => p.beta = real(key, value)?,
            "rho" => {
                p.rho = real(key, value)?;
                if p.rho > 1.0 {
                    return Err(bad(key, value, "a rate between 0 and 1"));
                }
            }
            "ants" => {
                p.ants = number(key, value, "a whole number ≥ 1")?;
                if p.ants == 0 {
                    return Err(bad(key, value, "a whole number ≥ 1"));
                }
            }
            "ls" => p.local_search = number(key, value, "a whole number of steps")?,
            "deposit" => {
                p.deposit = match value.as_str() {
                    "elitist" => Deposit::Elitist,
                    "best" => Deposit::Best,
                    "mmas" => Deposit::MaxMin,
                    _ => return Err(bad(key, value, "elitist, best or mmas")),
                }
            }
            "net" => {
                p.net = match value.as_str() {
                    "on" => true,
                    "off" => false,
                    _ => return Err(bad(key, value, "on or off")),
                }
            }
            "k" => p.candidates = number(key, value, "a whole number of steps (0: all)")?,
            _ => return Err(unknown(key, ACO_KEYS)),
        }
    }
    Ok(p)
}

/// The hybrid `auto`: `policy` = `paper` or `anytime`; `alns_share`, `polish`,
/// `mip_max` (events), `mip_share`, `aco_s` (seconds per event),
/// `aco_min` (iterations).
pub(super) fn build_auto(own: &[(String, String)]) -> Result<Built, ParamError> {
    use crate::solve::hybrid::{Hybrid, HybridParams, Policy, Polish};
    let mut p = HybridParams::default();
    for (key, value) in own {
        match key.as_str() {
            "policy" => {
                p.policy = match value.as_str() {
                    "paper" => Policy::Paper,
                    "anytime" => Policy::Anytime,
                    _ => return Err(bad(key, value, "paper or anytime")),
                }
            }
            "alns_share" => p.alns_share = number(key, value, "a share between 0 and 1")?,
            "polish" => {
                p.polish = Polish::parse(value)
                    .ok_or_else(|| bad(key, value, "tabu, ils, ils+tabu or ils-only"))?
            }
            "mip_max" => p.mip_max_events = number(key, value, "a whole number of events")?,
            "mip_share" => p.mip_share = number(key, value, "a share between 0 and 1")?,
            "aco_s" => p.aco_s_per_event = number(key, value, "seconds per event")?,
            "aco_min" => p.aco_min_iterations = number(key, value, "a whole number of iterations")?,
            _ => {
                return Err(unknown(
                    key,
                    &[
                        "policy",
                        "alns_share",
                        "polish",
                        "mip_max",
                        "mip_share",
                        "aco_s",
                        "aco_min",
                    ],
                ));
            }
        }
    }
    for (key, v) in [("alns_share", p.alns_share), ("mip_share", p.mip_share)] {
        if !(0.0..=1.0).contains(&v) {
            return Err(bad(key, &v.to_string(), "a share between 0 and 1"));
        }
    }
    Ok(Box::new(Hybrid { params: p }))
}

/// Iterated local search: `k` neighbours, `perturb` most stops removed,
/// `history` late-acceptance length, `target` share on time, `restart` iterations.
pub(super) fn build_ils(own: &[(String, String)]) -> Result<Built, ParamError> {
    use crate::solve::ils::{Ils, IlsParams};
    const KNOWN: &[&str] = &["k", "perturb", "history", "target", "restart"];
    let mut p = IlsParams::default();
    for (key, value) in own {
        let count = || {
            number::<usize>(key, value, "a whole number ≥ 1").and_then(|v| {
                if v >= 1 {
                    Ok(v)
                } else {
                    Err(bad(key, value, "a whole number ≥ 1"))
                }
            })
        };
        match key.as_str() {
            "k" => p.neighbours = count()?,
            "perturb" => p.max_perturb = count()?,
            "history" => p.history = count()?,
            "restart" => p.restart_after = count()? as u64,
            "target" => {
                p.target_feasible = number(key, value, "a share between 0 and 1")?;
                if !(0.0..=1.0).contains(&p.target_feasible) {
                    return Err(bad(key, value, "a share between 0 and 1"));
                }
            }
            _ => return Err(unknown(key, KNOWN)),
        }
    }
    Ok(Box::new(Ils { params: p }))
}
