//! Sweep files and their plans: ids, seeds, order, and every mistake named.

use std::path::Path;

use shoal_sweep::{Plan, RawSweep, SweepError};

use crate::{TwoAlgorithms, scenario_path};

pub(crate) fn sweep_text(body: &str) -> String {
    format!(
        "(scenarios: [{:?}], {body})",
        scenario_path("single-discrete").display().to_string()
    )
}

pub(crate) fn plan(body: &str) -> Result<Plan, SweepError> {
    let raw = RawSweep::parse(&sweep_text(body), "test.ron")?;
    let sweep = raw.validate("test.ron", Path::new("."))?;
    Plan::new(sweep, &TwoAlgorithms)
}

fn error(body: &str) -> String {
    plan(body).expect_err("must be refused").to_string()
}

#[test]
fn the_grid_is_the_product_with_repetitions_outermost() {
    let p = plan(
        r#"name: "t", algorithms: ["proposed", "cautious"], repetitions: 2, seed: 10,
           axes: [(path: "behavior.alpha", values: [0.5, 1.0]), (path: "sonar.sectors", range: (from: 32, to: 64, step: 32))]"#,
    )
    .unwrap();
    assert_eq!(p.cells.len(), 4);
    assert_eq!(p.runs.len(), 2 * 4 * 2);
    assert_eq!(
        p.runs[0].id,
        "single-discrete/proposed/behavior.alpha=0.5,sonar.sectors=32/seed=10"
    );
    assert_eq!(
        p.runs[1].id,
        "single-discrete/cautious/behavior.alpha=0.5,sonar.sectors=32/seed=10"
    );
    assert_eq!(
        p.runs[2].id,
        "single-discrete/proposed/behavior.alpha=0.5,sonar.sectors=64/seed=10"
    );
    // The first repetition covers every cell before the second starts.
    assert!(p.runs[..8].iter().all(|r| r.rep == 0 && r.seed == 10));
    assert!(p.runs[8..].iter().all(|r| r.rep == 1 && r.seed == 11));
    let mut ids: Vec<&str> = p.runs.iter().map(|r| r.id.as_str()).collect();
    ids.sort();
    ids.dedup();
    assert_eq!(ids.len(), p.runs.len(), "ids are unique");
    // The overrides of a run: set, cell, seed.
    let s = p.scenario_of(&p.runs[2]).unwrap();
    assert_eq!(s.behavior.planner.alpha, 0.5);
    assert_eq!(s.sonar.sectors, 64);
    assert_eq!(s.seed, 10);
}

#[test]
fn ids_survive_more_repetitions_and_values() {
    let small = plan(r#"repetitions: 2, axes: [(path: "behavior.alpha", values: [0.5])]"#).unwrap();
    let large =
        plan(r#"repetitions: 3, axes: [(path: "behavior.alpha", values: [0.5, 2.0])]"#).unwrap();
    for r in &small.runs {
        assert!(
            large.runs.iter().any(|l| l.id == r.id && l.seed == r.seed),
            "{}",
            r.id
        );
    }
}

#[test]
fn a_seed_axis_sets_each_runs_seed() {
    let p = plan(r#"axes: [(path: "seed", range: (from: 5, to: 7))]"#).unwrap();
    let seeds: Vec<u64> = p.runs.iter().map(|r| r.seed).collect();
    assert_eq!(seeds, [5, 6, 7]);
    assert_eq!(p.scenario_of(&p.runs[2]).unwrap().seed, 7);
    assert!(
        error(r#"repetitions: 2, axes: [(path: "seed", values: [1, 2])]"#).contains("repetitions")
    );
}

#[test]
fn each_mistake_is_named() {
    let cases: &[(&str, &[&str])] = &[
        (r#"algorithms: []"#, &["algorithms", "at least one"]),
        (
            r#"algorithms: ["proposed", "proposed"]"#,
            &["algorithms[1]", "twice"],
        ),
        (r#"repetitions: 0"#, &["repetitions"]),
        (r#"set: ["seed=3"]"#, &["set[0]", "seed"]),
        (r#"set: ["behavior.alpha"]"#, &["set[0]", "PATH=VALUE"]),
        (
            r#"axes: [(path: "behavior.alpha")]"#,
            &["axes[0]", "values"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", values: [1.0], range: (from: 1, to: 2))]"#,
            &["axes[0]", "either"],
        ),
        (
            r#"axes: [(path: "a..b", values: [1])]"#,
            &["axes[0].path", "empty step"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", values: [])]"#,
            &["at least one value"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", values: [1.0, 1.0])]"#,
            &["values[1]", "twice"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", values: [1.0]), (path: "behavior.alpha", values: [2.0])]"#,
            &["axes[1].path", "same path"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", range: (from: 2, to: 1))]"#,
            &["axes[0].range", "to must be"],
        ),
        (
            r#"repetitions: 1000, axes: [(path: "seed", range: (from: 0, to: 99999)), (path: "behavior.alpha", range: (from: 0, to: 99))]"#,
            &["repetitions"],
        ),
        (
            r#"axes: [(path: "world.field.seed", range: (from: 0, to: 99999)), (path: "behavior.alpha", range: (from: 0, to: 99))]"#,
            &["axes", "at most 1000000 runs"],
        ),
        (
            r#"axes: [(path: "behavior.alpha", values: [-1.0])]"#,
            &["behavior.alpha", "-1"],
        ),
        (
            r#"axes: [(path: "behavior.alhpa", values: [1.0])]"#,
            &["no field `alhpa`"],
        ),
        (
            r#"algorithms: ["nope"]"#,
            &["single-discrete/nope", "unknown algorithm"],
        ),
        (r#"scenarios: []"#, &["duplicate field"]),
        (r#"speed: 3"#, &["speed"]),
    ];
    for (body, needles) in cases {
        let e = error(body);
        for needle in *needles {
            assert!(e.contains(needle), "{body}: `{e}` lacks `{needle}`");
        }
    }
    let e = RawSweep::parse("(algorithms: [])", "s.ron")
        .unwrap_err()
        .to_string();
    assert!(e.contains("s.ron:1:") && e.contains("scenarios"), "{e}");
}

#[test]
fn two_scenarios_of_one_name_are_refused() {
    let path = scenario_path("single-discrete").display().to_string();
    let raw = RawSweep::parse(&format!("(scenarios: [{path:?}, {path:?}])"), "t").unwrap();
    let e = Plan::new(raw.validate("t", Path::new(".")).unwrap(), &TwoAlgorithms)
        .unwrap_err()
        .to_string();
    assert!(e.contains("same name"), "{e}");
}
