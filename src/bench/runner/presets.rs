//! The named experiments: the solver lists of the paper's figures.

use super::spec::{SolverSpec, SpecError};

/// The named experiments (the paper's figures) and their solver lists.
pub const EXPERIMENTS: &[(&str, &str, &[&str])] = &[
    (
        "tenure",
        "TS tabu tenure N/6, N/4, N/2, N (paper Fig. 1)",
        &[
            "tabu:tenure=n/6",
            "tabu:tenure=n/4",
            "tabu:tenure=n/2",
            "tabu:tenure=n",
        ],
    ),
    (
        "dod",
        "ALNS degree of destruction, the paper's operators: fixed 0.5 / increasing 0 to 1 / random in \
         [0, 1]; beside them increasing 0.1 to 0.9 and random in [0.1, 0.9] (all average 0.5) \
         (paper Fig. 2)",
        &[
            "alns:preset=paper:dod=fixed",
            "alns:preset=paper:dod=increasing",
            "alns:preset=paper:dod=random",
            "alns:dod=increasing",
            "alns:dod=random",
        ],
    ),
    (
        "repair",
        "ALNS repair: the paper's random (random positions) / random-cheapest (random order, \
         cheapest slot) / constructive / exact (default limits: 200 nodes, 0.5 s per repair; and \
         50 nodes, 0.1 s) (paper Fig. 3)",
        &[
            "alns:preset=paper:repair=random",
            "alns:repair=random-cheapest",
            "alns:repair=constructive",
            "alns:repair=exact",
            "alns:repair=exact:exact_time=0.1:exact_nodes=50",
        ],
    ),
    (
        "colony",
        "ACO colony size 5, 10, 15, 20 ants at an equal budget of 2000 ant tours, the paper's ACO; \
         beside them the default ACO with 10 ants (paper Fig. 4)",
        &[
            "aco:preset=paper:ants=5:iterations=400",
            "aco:preset=paper:ants=10:iterations=200",
            "aco:preset=paper:ants=15:iterations=133",
            "aco:preset=paper:ants=20:iterations=100",
            "aco:ants=10:iterations=200",
        ],
    ),
    (
        "aco-grid",
        "ACO alpha x beta x rho grid {1,2,3} x {2,4,6} x {0.10,0.05,0.01}, the paper's ACO (paper Fig. 4)",
        &[
            "aco:preset=paper:alpha=1:beta=2:rho=0.10",
            "aco:preset=paper:alpha=1:beta=2:rho=0.05",
            "aco:preset=paper:alpha=1:beta=2:rho=0.01",
            "aco:preset=paper:alpha=1:beta=4:rho=0.10",
            "aco:preset=paper:alpha=1:beta=4:rho=0.05",
            "aco:preset=paper:alpha=1:beta=4:rho=0.01",
            "aco:preset=paper:alpha=1:beta=6:rho=0.10",
            "aco:preset=paper:alpha=1:beta=6:rho=0.05",
            "aco:preset=paper:alpha=1:beta=6:rho=0.01",
            "aco:preset=paper:alpha=2:beta=2:rho=0.10",
            "aco:preset=paper:alpha=2:beta=2:rho=0.05",
            "aco:preset=paper:alpha=2:beta=2:rho=0.01",
            "aco:preset=paper:alpha=2:beta=4:rho=0.10",
            "aco:preset=paper:alpha=2:beta=4:rho=0.05",
            "aco:preset=paper:alpha=2:beta=4:rho=0.01",
            "aco:preset=paper:alpha=2:beta=6:rho=0.10",
            "aco:preset=paper:alpha=2:beta=6:rho=0.05",
            "aco:preset=paper:alpha=2:beta=6:rho=0.01",
            "aco:preset=paper:alpha=3:beta=2:rho=0.10",
            "aco:preset=paper:alpha=3:beta=2:rho=0.05",
            "aco:preset=paper:alpha=3:beta=2:rho=0.01",
            "aco:preset=paper:alpha=3:beta=4:rho=0.10",
            "aco:preset=paper:alpha=3:beta=4:rho=0.05",
            "aco:preset=paper:alpha=3:beta=4:rho=0.01",
            "aco:preset=paper:alpha=3:beta=6:rho=0.10",
            "aco:preset=paper:alpha=3:beta=6:rho=0.05",
            "aco:preset=paper:alpha=3:beta=6:rho=0.01",
        ],
    ),
    (
        "final",
        "runtime and quality vs N of MIP (15 s, N <= 30), BFD, TS, ALNS and ACO (default and the paper's operators) and the hybrid, anytime and paper rule (paper Fig. 5)",
        &[
            "mip:time=15:max_n=30",
            "bfd",
            "tabu",
            "alns",
            "alns:preset=paper",
            "aco",
            "aco:preset=paper",
            "auto",
            "auto:policy=paper",
        ],
    ),
];

/// The solver list of a named experiment.
pub fn experiment(name: &str) -> Result<Vec<SolverSpec>, SpecError> {
    let (_, _, specs) = EXPERIMENTS
        .iter()
        .find(|e| e.0 == name)
        .ok_or_else(|| SpecError::UnknownExperiment(name.to_string()))?;
    specs.iter().map(|s| s.parse()).collect()
}
