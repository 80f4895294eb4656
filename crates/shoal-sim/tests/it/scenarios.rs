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

#[test]
fn dbg_all() {
    for name in [
        "single-mixed",
        "single-complex",
        "single-seamount",
        "formation-discrete",
        "formation-simple",
        "formation-complex",
        "five-simple",
        "five-complex",
    ] {
        let (_, m) = run_bundled(name);
        eprintln!(
            "{name}: {} | {} | clear {:.2} | delta mean {:?} final {:?} | rec {:?} | switches {:?} | inter {:?}..{:?}",
            m.outcome,
            m.outcome_detail,
            m.min_obstacle_clearance_m,
            m.mean_formation_deviation_m,
            m.final_formation_deviation_m,
            m.formation_recovery_time_s,
            m.formation_switches
                .iter()
                .map(|s| (s.t, s.to.clone()))
                .collect::<Vec<_>>(),
            m.min_inter_vehicle_distance_m,
            m.max_inter_vehicle_distance_m
        );
    }
}

#[test]
fn dbg_one() {
    let name = std::env::var("DBG_SCENARIO").unwrap_or("formation-simple".into());
    let scenario = Scenario::load(&scenario_path(&name)).unwrap();
    let rec = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    for f in rec.frames.iter().step_by(6) {
        let s: Vec<String> = f
            .vehicles
            .iter()
            .map(|v| {
                format!(
                    "[{:.0},{:.0} {:.0}° u{:.1} {} c{:.1} sp{:.1}/{:.0}]",
                    v.pose.position.x,
                    v.pose.position.y,
                    v.pose.heading.to_degrees(),
                    v.nu.u,
                    &v.behavior.name()[..4],
                    v.clearance_m,
                    v.setpoint.speed,
                    v.setpoint.heading.to_degrees()
                )
            })
            .collect();
        eprintln!("t={:.0} d={:.1?} {}", f.time_s, f.delta, s.join(" "));
    }
}
