//! One scenario and one seed give bit-identical runs.

use shoal_sim::{Scenario, proposed_pilots, run};

use crate::scenario_path;

#[test]
fn same_seed_same_run_bit_for_bit() {
    // Noise, dropout, clutter, comms loss and a varying current: every random draw matters.
    let mut raw = Scenario::load(&scenario_path("formation-discrete"))
        .unwrap()
        .raw;
    raw.sonar.range_sigma = 0.3;
    raw.sonar.dropout_probability = 0.02;
    raw.sonar.clutter_probability = 0.01;
    raw.comms.loss_probability = 0.1;
    raw.duration_s = 120.0;
    let scenario = Scenario::validate(raw, "noisy").unwrap();
    let a = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    let b = run(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    assert_eq!(a.frames.len(), b.frames.len());
    for (fa, fb) in a.frames.iter().zip(&b.frames) {
        for (va, vb) in fa.vehicles.iter().zip(&fb.vehicles) {
            assert_eq!(va.pose.position.x.to_bits(), vb.pose.position.x.to_bits());
            assert_eq!(va.pose.position.y.to_bits(), vb.pose.position.y.to_bits());
            assert_eq!(va.pose.heading.to_bits(), vb.pose.heading.to_bits());
            assert_eq!(va.behavior, vb.behavior);
        }
        assert_eq!(fa.delta.map(f64::to_bits), fb.delta.map(f64::to_bits));
    }
    // A different seed draws differently.
    let mut other = scenario.clone();
    other.seed += 1;
    let c = run(&other, proposed_pilots(&other).unwrap()).unwrap();
    let differs = a
        .frames
        .iter()
        .zip(&c.frames)
        .any(|(x, y)| x.vehicles[1].pose != y.vehicles[1].pose);
    assert!(differs, "the seed has no effect");
}
