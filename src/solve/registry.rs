//! The one list of solvers: name, label, parameters and builder of each.
//! The CLI, the planner, the bench runner and the hybrid's phases all find
//! their solvers here.
//!
//! A solver is written `name` or `name:key=value:key=value` (e.g.
//! `tabu:tenure=n/6`); [`build`] parses the parameters of [`Entry::params`].

mod params;

use super::{Solver, bfd, mip};

/// A solver ready to run on any thread.
pub type Built = Box<dyn Solver + Send + Sync>;

/// A solver's builder: its `key=value` parameters to the solver.
pub type Builder = fn(&[(String, String)]) -> Result<Built, ParamError>;

/// One solver of the registry.
#[derive(Debug, Clone, Copy)]
pub struct Entry {
    /// The name on the command line and in plans (`"tabu"`).
    pub name: &'static str,
    /// How the planner shows it (`"TS"`).
    pub label: &'static str,
    /// What it is, in a few words.
    pub about: &'static str,
    /// The parameters it takes (`key=value`).
    pub params: &'static [&'static str],
    build: Builder,
}

impl Entry {
    /// The solver with these parameters (the defaults for the rest).
    pub fn build(&self, params: &[(String, String)]) -> Result<Built, ParamError> {
        (self.build)(params)
    }
}

/// Why parameters cannot build a solver.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParamError {
    /// No solver of this name.
    #[error("unknown solver {0:?}; choose one of {names}", names = names().join(", "))]
    UnknownSolver(String),
    /// A parameter the solver does not take.
    #[error("no parameter {key:?}{}", known_text(known))]
    Unknown {
        /// The parameter name.
        key: String,
        /// The parameters the solver does take.
        known: &'static [&'static str],
    },
    /// A value that cannot be used.
    #[error("bad value {value:?} for {key}: {why}")]
    Bad {
        /// The parameter name.
        key: String,
        /// The value.
        value: String,
        /// What is expected.
        why: String,
    },
    /// A parameter without `=`.
    #[error("parameter {0:?} is not key=value")]
    NotKeyValue(String),
}

/// " (it takes a, b)" or " (it takes none)".
pub fn known_text(known: &[&str]) -> String {
    if known.is_empty() {
        " (it takes none)".to_string()
    } else {
        format!(" (it takes {})", known.join(", "))
    }
}

/// Every solver, in the order the planner cycles through them.
pub const SOLVERS: &[Entry] = &[
    Entry {
        name: "bfd",
        label: "BFD",
        about: "Best-Fit-Decreasing insertion, the start of every other solver",
        params: &[],
        build: |p| params::build_plain(p, Box::new(bfd::Bfd)),
    },
    Entry {
        name: "mip",
        label: "MIP",
        about: "the paper's MIP, solved by HiGHS from a warm start",
        params: &[],
        build: |p| params::build_plain(p, Box::new(mip::Mip)),
    },
    Entry {
        name: "exact",
        label: "exact",
        about: "branch-and-price over day routes for the bound, then the MIP",
        params: params::EXACT_KEYS,
        build: params::build_exact,
    },
    Entry {
        name: "tabu",
        label: "TS",
        about: "tabu search with swap and insert moves",
        params: &["tenure", "confirm", "replan"],
        build: params::build_tabu,
    },
    Entry {
        name: "ils",
        label: "ILS",
        about: "iterated local search: granular moves, penalised time warp, late acceptance",
        params: &["k", "perturb", "history", "target", "restart"],
        build: params::build_ils,
    },
    Entry {
        name: "alns",
        label: "ALNS",
        about: "adaptive large neighbourhood search",
        params: params::ALNS_KEYS,
        build: params::build_alns,
    },
    Entry {
        name: "aco",
        label: "ACO",
        about: "ant colony optimisation",
        params: params::ACO_KEYS,
        build: params::build_aco,
    },
    Entry {
        name: "auto",
        label: "auto",
        about: "the hybrid: BFD, ALNS, TS, and the MIP on small trips",
        params: &[
            "policy",
            "alns_share",
            "polish",
            "mip_max",
            "mip_share",
            "aco_s",
            "aco_min",
        ],
        build: params::build_auto,
    },
];

/// The solver names, in registry order.
pub fn names() -> Vec<&'static str> {
    SOLVERS.iter().map(|e| e.name).collect()
}

/// The entry of this name.
pub fn find(name: &str) -> Option<&'static Entry> {
    SOLVERS.iter().find(|e| e.name == name)
}

/// The position of this name in [`SOLVERS`].
pub fn position(name: &str) -> Option<usize> {
    SOLVERS.iter().position(|e| e.name == name)
}

/// How the planner shows a solver name: its label, or the name itself
/// (e.g. `"auto/tabu"`).
pub fn label(name: &str) -> String {
    find(name).map_or_else(|| name.to_string(), |e| e.label.to_string())
}

/// The solver with this name and its default parameters.
pub fn by_name(name: &str) -> Option<Built> {
    find(name).and_then(|e| e.build(&[]).ok())
}

/// A solver from its written form, `name` or `name:key=value:...`.
pub fn build(spec: &str) -> Result<Built, ParamError> {
    let (name, params) = split(spec)?;
    let entry = find(&name).ok_or(ParamError::UnknownSolver(name))?;
    entry.build(&params)
}

/// Splits `name:key=value:...` into the name and its parameters.
pub fn split(spec: &str) -> Result<(String, Vec<(String, String)>), ParamError> {
    let mut parts = spec.trim().split(':');
    let name = parts.next().unwrap_or_default().trim().to_string();
    let params = parts
        .map(|p| match p.split_once('=') {
            Some((k, v)) => Ok((k.trim().to_string(), v.trim().to_string())),
            None => Err(ParamError::NotKeyValue(p.to_string())),
        })
        .collect::<Result<_, _>>()?;
    Ok((name, params))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_entry_builds_with_defaults_under_its_name() {
        for e in SOLVERS {
            let s = e.build(&[]).expect("default parameters build");
            assert_eq!(s.name(), e.name);
            assert_eq!(label(e.name), e.label);
        }
        assert_eq!(label("auto/tabu"), "auto/tabu");
        assert!(by_name("nosuch").is_none());
    }

    #[test]
    fn written_forms_parse_and_bad_ones_say_why() {
        assert_eq!(build("tabu:tenure=n/6").expect("builds").name(), "tabu");
        assert!(matches!(build("nosuch"), Err(ParamError::UnknownSolver(_))));
        assert!(matches!(
            build("bfd:x=1"),
            Err(ParamError::Unknown { known: &[], .. })
        ));
        assert!(matches!(
            build("tabu:tenure"),
            Err(ParamError::NotKeyValue(_))
        ));
        assert!(matches!(
            build("tabu:tenure=n/3"),
            Err(ParamError::Bad { .. })
        ));
        for spec in [
            "exact:threads=2",
            "exact:threads=0:hot=tree",
            "exact:hot=all",
        ] {
            assert_eq!(build(spec).expect("builds").name(), "exact", "{spec}");
        }
        for spec in ["exact:threads=two", "exact:hot=yes"] {
            assert!(matches!(build(spec), Err(ParamError::Bad { .. })), "{spec}");
        }
    }

    #[test]
    fn presets_build_in_any_order_and_bad_ones_say_why() {
        for spec in [
            "alns:preset=paper",
            "alns:dod=increasing:preset=paper",
            "alns:preset=default:repair=random-cheapest",
            "alns:repair=random",
            "aco:preset=paper",
            "aco:ants=5:preset=paper",
            "aco:deposit=mmas:net=on:k=8:ls=3",
        ] {
            assert!(build(spec).is_ok(), "{spec}");
        }
        for spec in [
            "alns:preset=pape",
            "aco:preset=fast",
            "aco:deposit=all",
            "aco:net=yes",
            "alns:repair=shuffle",
        ] {
            assert!(matches!(build(spec), Err(ParamError::Bad { .. })), "{spec}");
        }
        use crate::solve::aco::{AcoParams, Deposit};
        use crate::solve::alns::{AlnsParams, Dod, Repair};
        let own = |spec: &str| split(spec).expect("splits").1;
        let paper = params::alns_params(&own("alns:dod=increasing:preset=paper")).expect("ok");
        assert_eq!(paper.dod, Dod::Increasing { from: 0.0, to: 1.0 });
        assert_eq!(paper.repair, AlnsParams::paper().repair);
        assert!(paper.repair.iter().any(|r| r.0 == Repair::Random));
        let ours = params::alns_params(&own("alns:dod=random")).expect("ok");
        assert_eq!(ours.dod, Dod::Random { lo: 0.1, hi: 0.9 });
        assert!(ours.repair.iter().any(|r| r.0 == Repair::RandomCheapest));
        let aco = params::aco_params(&own("aco:ants=5:preset=paper")).expect("ok");
        assert_eq!(
            aco,
            AcoParams {
                ants: 5,
                ..AcoParams::paper()
            }
        );
        assert_eq!(aco.deposit, Deposit::Elitist);
    }
}
