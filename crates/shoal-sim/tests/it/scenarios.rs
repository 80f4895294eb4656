use std::path::{Path, PathBuf};

use shoal_sim::{Metrics, Scenario, proposed_pilots, run};

fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"))
}

pub(crate) fn run_bundled(name: &str) -> (Scenario, Metrics) {
    let scenario = Scenario::load(&scenario_path(name)).unwrap_or_else(|e| panic!("{e}"));
    let recording = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    let metrics = Metrics::new(&scenario, "proposed", &recording, 0.0);
    (scenario, metrics)
}

#[test]
fn single_discrete() {
    let (_, m) = run_bundled("single-discrete");
    eprintln!("{m:#?}");
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
}

#[test]
fn narrow_waterway() {
    let (_, m) = run_bundled("narrow-waterway");
    eprintln!("{m:#?}");
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
}
