//! Integration tests of shoal-sim: the bundled scenarios' acceptance, scenario errors,
//! determinism and the world generators.

mod determinism;
mod errors;
mod generators;
mod overrides;
mod scenarios;

use std::path::{Path, PathBuf};

use shoal_sim::{Metrics, Recording, Scenario, proposed_pilots, run};

pub(crate) fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"))
}

pub(crate) fn run_bundled(name: &str) -> (Scenario, Recording, Metrics) {
    let scenario = Scenario::load(&scenario_path(name)).unwrap_or_else(|e| panic!("{e}"));
    let recording = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    let metrics = Metrics::new(&scenario, "proposed", &recording, None);
    (scenario, recording, metrics)
}
