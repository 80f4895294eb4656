//! The bundled scenarios with the proposed method: what each must show.

use shoal_sim::shoal_behavior::BehaviorKind;
use shoal_sim::shoal_behavior::formation::FormationKind;

use crate::run_bundled;

/// No collision, every vehicle at its goal, every vehicle at least D_min from every obstacle,
/// and, for groups, every pair at least d_min apart and a finite recovery time whenever an
/// avoidance episode happened.
fn assert_clean_run(name: &str) {
    let (scenario, recording, m) = run_bundled(name);
    assert_eq!(m.outcome, "reached", "{name}: {}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
    assert!(
        m.vehicles.iter().all(|v| v.reached_goal),
        "{name}: {:?}",
        m.vehicles
    );
    let safety = scenario.behavior.obstacle_safety;
    for v in &m.vehicles {
        assert!(
            v.min_obstacle_clearance_m >= safety,
            "{name}: vehicle {} came within {:.2} m of an obstacle (safety distance {safety} m)",
            v.id,
            v.min_obstacle_clearance_m
        );
    }
    if scenario.vehicles.len() > 1 {
        let d_min = scenario.behavior.vehicle_spacing;
        let closest = m.min_inter_vehicle_distance_m.expect("a group has pairs");
        assert!(
            closest >= d_min,
            "{name}: two vehicles came within {closest:.2} m of each other (d_min {d_min} m)"
        );
        let avoided = recording.tracks.iter().any(|t| t.behavior_time_s[1] > 0.0);
        if avoided {
            let r = m.formation_recovery_time_s;
            assert!(r.is_some_and(f64::is_finite), "{name}: recovery time {r:?}");
        }
        assert!(m.final_formation_deviation_m.unwrap() < scenario.recovery_threshold);
    }
}

#[test]
fn single_vehicle_discrete_obstacles() {
    assert_clean_run("single-discrete");
}

#[test]
fn single_vehicle_mixed_obstacles() {
    assert_clean_run("single-mixed");
}

#[test]
fn single_vehicle_complex_field() {
    assert_clean_run("single-complex");
}

#[test]
fn single_vehicle_seamount() {
    assert_clean_run("single-seamount");
}

#[test]
fn three_vehicles_discrete_obstacles() {
    assert_clean_run("formation-discrete");
}

#[test]
fn three_vehicles_simple_scene() {
    assert_clean_run("formation-simple");
}

#[test]
fn three_vehicles_complex_scene() {
    assert_clean_run("formation-complex");
}

#[test]
fn five_vehicles_simple_scene() {
    assert_clean_run("five-simple");
}

#[test]
fn five_vehicles_complex_scene() {
    assert_clean_run("five-complex");
}

/// The paper's narrow-waterway stages a-e (§3.2.1, Figs. 15-16).
#[test]
fn narrow_waterway_stages() {
    let (scenario, recording, m) = run_bundled("narrow-waterway");
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
    assert!(m.vehicles.iter().all(|v| v.reached_goal));
    // Sections along x: 60 m in [0, 150], 40 m in [150, 300], 28 m in [300, 420], 23 m in
    // [420, 540], 28 m in [540, 660].
    let leader_x = |f: &shoal_sim::Frame| f.vehicles[0].pose.position.x;
    // a) the triangle through the 60 m section.
    for f in recording
        .frames
        .iter()
        .filter(|f| (0.0..150.0).contains(&leader_x(f)))
    {
        assert_eq!(
            f.formation,
            Some(FormationKind::Triangle),
            "t = {}",
            f.time_s
        );
    }
    // b) compression in the 40 m section: the followers closer together than the triangle's
    // 30 m, then the switch to inline before the 28 m section.
    let triangle_spread = 2.0 * 25.0 * 143f64.to_radians().sin();
    let compressed = recording
        .frames
        .iter()
        .filter(|f| (150.0..300.0).contains(&leader_x(f)))
        .any(|f| {
            f.formation == Some(FormationKind::Triangle)
                && f.vehicles[1]
                    .pose
                    .position
                    .distance(f.vehicles[2].pose.position)
                    < triangle_spread - 5.0
        });
    assert!(
        compressed,
        "the triangle never compressed in the 40 m section"
    );
    let to_inline = m
        .formation_switches
        .iter()
        .find(|s| s.to == "inline")
        .expect("a switch to inline");
    let at_switch = recording
        .frames
        .iter()
        .find(|f| f.time_s >= to_inline.t)
        .unwrap();
    assert!(
        leader_x(at_switch) < 300.0,
        "inline only at x = {}",
        leader_x(at_switch)
    );
    // c) both followers in the follow behaviour through the 23 m section.
    for f in &recording.frames {
        for v in &f.vehicles[1..] {
            if (430.0..530.0).contains(&v.pose.position.x) {
                assert_eq!(
                    v.behavior,
                    BehaviorKind::Follow,
                    "vehicle {} at t = {}",
                    v.id,
                    f.time_s
                );
            }
        }
    }
    // d) back to the triangle after the exit (40 s after the view is clear).
    let back = m
        .formation_switches
        .iter()
        .find(|s| s.to == "triangle")
        .expect("a switch back to triangle");
    let at_back = recording
        .frames
        .iter()
        .find(|f| f.time_s >= back.t)
        .unwrap();
    assert!(
        leader_x(at_back) > 660.0,
        "triangle again at x = {}",
        leader_x(at_back)
    );
    assert!(back.t > to_inline.t + scenario.behavior.recover_after_s);
    // e) at the goal in the original formation.
    assert!(m.final_formation_deviation_m.unwrap() < 7.5);
    assert_eq!(
        recording.frames.last().unwrap().formation,
        Some(FormationKind::Triangle)
    );
}
