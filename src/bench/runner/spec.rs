//! Solver specifications of a benchmark: a solver name with parameters,
//! written `name` or `name:key=value:key=value` (e.g. `tabu:tenure=n/6`), and
//! the named experiment presets of the paper's figures.

use std::fmt;
use std::str::FromStr;
use std::time::Duration;

use super::presets::EXPERIMENTS;
use crate::solve::registry::{self, Built, ParamError};
use crate::solve::{Patience, StopRule};

/// Parameters every solver takes, applied by the runner: `time` (seconds;
/// replaces the run's budget), `iterations` (replaces it too), `early`
/// (`on` or `off`: stop when converged) and `max_n` (skip trips with more
/// events).
pub const RUN_PARAMS: &[&str] = &["time", "iterations", "early", "max_n"];

/// A solver with parameters, as given on the command line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SolverSpec {
    /// The text it was parsed from; the column label in the results.
    pub label: String,
    /// The solver name (one of [`registry::SOLVERS`]).
    pub name: String,
    /// `key=value` parameters, in the order given.
    pub params: Vec<(String, String)>,
}

/// A specification that cannot be parsed or built.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SpecError {
    /// An empty specification.
    #[error("an empty solver specification")]
    Empty,
    /// A parameter without `=`.
    #[error("{spec}: parameter {param:?} is not key=value")]
    NotKeyValue {
        /// The specification.
        spec: String,
        /// The parameter.
        param: String,
    },
    /// A solver name this build does not have.
    #[error("unknown solver {0:?}; choose one of {names}", names = registry::names().join(", "))]
    UnknownSolver(String),
    /// A parameter the solver does not take.
    #[error("{spec}: solver {solver} has no parameter {key:?}{known}")]
    UnknownParam {
        /// The specification.
        spec: String,
        /// The solver.
        solver: String,
        /// The parameter name.
        key: String,
        /// The parameters it does take, as text.
        known: String,
    },
    /// A parameter value that cannot be used.
    #[error("{spec}: bad value {value:?} for {key}: {why}")]
    BadValue {
        /// The specification.
        spec: String,
        /// The parameter name.
        key: String,
        /// The value.
        value: String,
        /// What is expected.
        why: String,
    },
    /// An experiment name that is not a preset.
    #[error("unknown experiment {0:?}; choose one of {names}", names = EXPERIMENTS.iter().map(|e| e.0).collect::<Vec<_>>().join(", "))]
    UnknownExperiment(String),
}

impl FromStr for SolverSpec {
    type Err = SpecError;

    fn from_str(s: &str) -> Result<SolverSpec, SpecError> {
        let label = s.trim().to_string();
        let mut parts = label.split(':');
        let name = parts.next().unwrap_or_default().trim().to_string();
        if name.is_empty() {
            return Err(SpecError::Empty);
        }
        let params = parts
            .map(|p| match p.split_once('=') {
                Some((k, v)) => Ok((k.trim().to_string(), v.trim().to_string())),
                None => Err(SpecError::NotKeyValue {
                    spec: label.clone(),
                    param: p.to_string(),
                }),
            })
            .collect::<Result<_, _>>()?;
        Ok(SolverSpec {
            label,
            name,
            params,
        })
    }
}

impl fmt::Display for SolverSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.label)
    }
}

impl SolverSpec {
    /// The solver with these parameters (the defaults for the rest); the
    /// run parameters of [`RUN_PARAMS`] are not passed to the solver.
    pub fn build(&self) -> Result<Built, SpecError> {
        let entry = registry::find(&self.name)
            .ok_or_else(|| SpecError::UnknownSolver(self.name.clone()))?;
        self.stop(StopRule::default())?;
        self.max_n()?;
        entry.build(&self.solver_params()).map_err(|e| match e {
            ParamError::Unknown { key, known } => self.unknown(&key, known),
            ParamError::Bad { key, value, why } => self.bad(&key, &value, &why),
            ParamError::UnknownSolver(name) => SpecError::UnknownSolver(name),
            ParamError::NotKeyValue(param) => SpecError::NotKeyValue {
                spec: self.label.clone(),
                param,
            },
        })
    }

    /// The parameters meant for the solver itself.
    fn solver_params(&self) -> Vec<(String, String)> {
        self.params
            .iter()
            .filter(|(k, _)| !RUN_PARAMS.contains(&k.as_str()))
            .cloned()
            .collect()
    }

    /// The run's stop rule with this solver's `time` and `iterations` applied.
    pub fn stop(&self, run: StopRule) -> Result<StopRule, SpecError> {
        let mut stop = run;
        for (key, value) in &self.params {
            match key.as_str() {
                "time" => {
                    let s: f64 = self.number(key, value, "seconds > 0")?;
                    if !(s.is_finite() && s > 0.0) {
                        return Err(self.bad(key, value, "seconds > 0"));
                    }
                    stop.time_limit = Some(Duration::from_secs_f64(s));
                    stop.max_iterations = None;
                }
                "iterations" => {
                    stop.max_iterations = Some(self.number(key, value, "a whole number ≥ 1")?);
                    stop.time_limit = None;
                }
                "early" => {
                    stop.early = match value.as_str() {
                        "on" => Some(Patience::default()),
                        "off" => None,
                        _ => return Err(self.bad(key, value, "on or off")),
                    }
                }
                _ => {}
            }
        }
        Ok(stop)
    }

    /// The largest trip size this solver runs on (`max_n`), if limited.
    pub fn max_n(&self) -> Result<Option<usize>, SpecError> {
        match self.params.iter().rev().find(|(k, _)| k == "max_n") {
            Some((key, value)) => Ok(Some(self.number(key, value, "a whole number of events")?)),
            None => Ok(None),
        }
    }

    /// A run parameter's value parsed as `T`.
    fn number<T: std::str::FromStr>(
        &self,
        key: &str,
        value: &str,
        what: &str,
    ) -> Result<T, SpecError> {
        value.parse::<T>().map_err(|_| self.bad(key, value, what))
    }

    fn unknown(&self, key: &str, known: &[&str]) -> SpecError {
        SpecError::UnknownParam {
            spec: self.label.clone(),
            solver: self.name.clone(),
            key: key.to_string(),
            known: registry::known_text(known),
        }
    }

    fn bad(&self, key: &str, value: &str, why: &str) -> SpecError {
        SpecError::BadValue {
            spec: self.label.clone(),
            key: key.to_string(),
            value: value.to_string(),
            why: why.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::bench::runner::presets::experiment;

    #[test]
    fn parses_name_and_params() {
        let s: SolverSpec = "tabu:tenure=n/6:confirm=3".parse().expect("parses");
        assert_eq!(s.name, "tabu");
        assert_eq!(
            s.params,
            vec![
                ("tenure".into(), "n/6".into()),
                ("confirm".into(), "3".into())
            ]
        );
        assert_eq!(s.label, "tabu:tenure=n/6:confirm=3");
        assert!(matches!(
            "tabu:tenure".parse::<SolverSpec>(),
            Err(SpecError::NotKeyValue { .. })
        ));
        assert!(matches!("".parse::<SolverSpec>(), Err(SpecError::Empty)));
    }

    #[test]
    fn builds_known_solvers_and_rejects_bad_params() {
        let bfd: SolverSpec = "bfd".parse().expect("parses");
        assert_eq!(bfd.build().expect("builds").name(), "bfd");
        let bad: SolverSpec = "bfd:x=1".parse().expect("parses");
        assert!(matches!(bad.build(), Err(SpecError::UnknownParam { .. })));
        let none: SolverSpec = "nosuch".parse().expect("parses");
        assert!(matches!(none.build(), Err(SpecError::UnknownSolver(_))));
        let tenure: SolverSpec = "tabu:tenure=n/3".parse().expect("parses");
        assert!(matches!(tenure.build(), Err(SpecError::BadValue { .. })));
        let run: SolverSpec = "bfd:time=2.5:max_n=30".parse().expect("parses");
        assert!(run.build().is_ok());
        assert_eq!(run.max_n(), Ok(Some(30)));
        let stop = run.stop(StopRule::iterations(10)).expect("stop");
        assert_eq!(stop.time_limit, Some(Duration::from_millis(2500)));
        assert_eq!(stop.max_iterations, None);
        let bad: SolverSpec = "bfd:time=-1".parse().expect("parses");
        assert!(bad.build().is_err());
    }

    #[test]
    fn presets_parse_and_build() {
        for (name, _, _) in EXPERIMENTS {
            for spec in experiment(name).expect("parses") {
                assert!(spec.build().is_ok(), "{spec}");
            }
        }
        assert!(experiment("nosuch").is_err());
        let auto: SolverSpec = "auto:policy=paper:mip_max=12".parse().expect("parses");
        assert_eq!(auto.build().expect("builds").name(), "auto");
        let aco: SolverSpec = "aco:ants=0".parse().expect("parses");
        assert!(aco.build().is_err());
        let alns: SolverSpec = "alns:dod=1.5".parse().expect("parses");
        assert!(alns.build().is_err());
    }
}
