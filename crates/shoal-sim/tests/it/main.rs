//! Integration tests of shoal-sim: the bundled scenarios' acceptance, scenario errors,
//! determinism, the world generators, the bundled scenarios in a current, scheduled faults, and
//! the scenario fuzzing harness.

mod currents;
mod determinism;
mod errors;
mod faults;
mod format_doc;
mod fuzz;
mod fuzz_check;
mod generators;
mod overrides;
mod recording;
mod robustness;
mod scenarios;
mod seams;

use std::path::{Path, PathBuf};

use shoal_sim::{Metrics, Override, Recording, Scenario, proposed_pilots, run};

pub(crate) fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"))
}

pub(crate) fn run_bundled(name: &str) -> (Scenario, Recording, Metrics) {
    run_bundled_with(name, &[])
}

/// [`run_bundled`] with `--set` overrides (`PATH=VALUE`).
pub(crate) fn run_bundled_with(name: &str, overrides: &[&str]) -> (Scenario, Recording, Metrics) {
    let overrides: Vec<Override> = overrides
        .iter()
        .map(|o| o.parse().unwrap_or_else(|e| panic!("{o}: {e}")))
        .collect();
    let scenario =
        Scenario::load_with(&scenario_path(name), &overrides).unwrap_or_else(|e| panic!("{e}"));
    let recording = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    let metrics = Metrics::new(&scenario, "proposed", &recording, None);
    (scenario, recording, metrics)
}
