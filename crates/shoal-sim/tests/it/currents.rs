//! The narrow waterway (paper §3.2.1) with a 0.3 m/s current across it, either way: with the
//! pilots' directions steered as courses over ground, the group's passage is the still-water one.

use shoal_sim::{Frame, Metrics, Recording};

use crate::run_bundled_with;

/// The current directions across the waterway (toward +y and toward -y), degrees.
const ACROSS_DEG: [f64; 2] = [90.0, -90.0];

/// The least ground-truth clearance to the walls any vehicle may come to, m.
const MIN_CLEARANCE_M: f64 = 9.0;

fn across(direction_deg: f64) -> (Recording, Metrics) {
    let current = format!("current=Constant(speed: 0.3, direction_deg: {direction_deg:?})");
    let (_, recording, metrics) = run_bundled_with("narrow-waterway", &[&current]);
    (recording, metrics)
}

fn leader_x(frame: &Frame) -> f64 {
    frame.vehicles[0].pose.position.x
}

/// The leader's x when the first switch to `to` was commanded after `after_s`.
fn switch_x(recording: &Recording, m: &Metrics, to: &str, after_s: f64) -> (f64, f64) {
    let switch = m
        .formation_switches
        .iter()
        .find(|s| s.to == to && s.t >= after_s)
        .unwrap_or_else(|| panic!("no switch to {to} after {after_s} s"));
    let frame = recording
        .frames
        .iter()
        .find(|f| f.time_s >= switch.t)
        .expect("a frame after the switch");
    (switch.t, leader_x(frame))
}

#[test]
fn narrow_waterway_in_a_cross_current_is_passed_as_in_still_water() {
    for direction in ACROSS_DEG {
        let (recording, m) = across(direction);
        let name = format!("current toward {direction} deg");
        assert_eq!(m.collisions, 0, "{name}: {}", m.outcome_detail);
        assert!(
            !matches!(
                m.outcome.as_str(),
                "collision" | "no_admissible_heading" | "stuck"
            ),
            "{name}: {}",
            m.outcome_detail
        );
        assert!(
            m.vehicles[0].reached_goal,
            "{name}: the leader did not arrive"
        );
        // Sections along x: 60 m in [0, 150], 40 m in [150, 300], 28 m in [300, 420], 23 m in
        // [420, 540], 28 m in [540, 660]. Inline is commanded in the 40 m section, before the
        // 28 m one (in still water at x = 243 m).
        let (to_inline_s, x) = switch_x(&recording, &m, "inline", 0.0);
        assert!(
            (150.0..300.0).contains(&x),
            "{name}: inline commanded at x = {x:.1} m"
        );
        // The triangle again after the exit (in still water at x = 714 m).
        let (_, x) = switch_x(&recording, &m, "triangle", to_inline_s);
        assert!(x > 660.0, "{name}: triangle again at x = {x:.1} m");
        for v in &m.vehicles {
            assert!(
                v.min_obstacle_clearance_m >= MIN_CLEARANCE_M,
                "{name}: vehicle {} came within {:.2} m of a wall",
                v.id,
                v.min_obstacle_clearance_m
            );
        }
    }
}

/// After the transit the group comes to rest in formation at the goal. The leader, once
/// arrived, stops and drifts with the current; the slots stay where it arrived (a follower
/// chasing slots that drift with the leader at 0.27 m/s, at its own 0.5 m/s floor over ground,
/// took 250-800 s to come within the arrival radius).
#[test]
fn narrow_waterway_in_a_cross_current_ends_in_formation_at_the_goal() {
    for direction in ACROSS_DEG {
        let (_, m) = across(direction);
        assert_eq!(
            m.outcome, "reached",
            "current toward {direction} deg: {}",
            m.outcome_detail
        );
    }
}
