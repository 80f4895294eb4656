//! The proposed method beyond the paper's scenes: narrow passages decided by the safety
//! distances, local minima left or named, traps that end without contact, and followers that
//! lose their leader. Each scene is written out here (not bundled), so nothing is tuned to it.

use shoal_sim::{Metrics, Recording, Scenario, proposed_pilots, run};

fn run_text(text: &str, overrides: &[&str]) -> (Scenario, Recording, Metrics) {
    let overrides: Vec<shoal_sim::Override> = overrides
        .iter()
        .map(|o| o.parse().unwrap_or_else(|e| panic!("{o}: {e}")))
        .collect();
    let scenario =
        Scenario::from_ron_with(text, "robustness", &overrides).unwrap_or_else(|e| panic!("{e}"));
    let (recording, metrics) = run_scenario(&scenario);
    (scenario, recording, metrics)
}

/// The proposed method's run of `scenario`, and its metrics.
fn run_scenario(scenario: &Scenario) -> (Recording, Metrics) {
    let recording = run(scenario, proposed_pilots(scenario).unwrap()).unwrap();
    let metrics = Metrics::new(scenario, "proposed", &recording, None);
    (recording, metrics)
}

/// A straight channel `width` m wide from x = 150 to 400 m, land beyond its banks and coasts at
/// its mouth reaching 3 km to either side, so there is no way round; three AUVs in the
/// triangle from (0, 0) to a goal past the exit.
fn channel(width: f64) -> String {
    let h = width / 2.0;
    format!(
        "(
    name: \"channel\",
    duration_s: 900.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0))), (role: Follower), (role: Follower)],
    goal: (560.0, 0.0),
    world: (obstacles: [
        Rect(center: (275.0, {bank}), size: (250.0, 2000.0)),
        Rect(center: (275.0, -{bank}), size: (250.0, 2000.0)),
        Rect(center: (140.0, {coast}), size: (20.0, 3000.0)),
        Rect(center: (140.0, -{coast}), size: (20.0, 3000.0)),
    ]),
)",
        bank = h + 1000.0,
        coast = h + 1500.0
    )
}

fn leader_x(recording: &Recording) -> impl Iterator<Item = f64> + '_ {
    recording
        .frames
        .iter()
        .map(|f| f.vehicles[0].pose.position.x)
}

#[test]
fn a_straight_channel_of_the_narrowest_passable_width_is_passed_in_column() {
    // With the default inline safety (10 m) and tight margin (0.2 m) the narrowest passage is
    // 20.4 m: a 21 m channel passes.
    let (s, recording, m) = run_text(&channel(21.0), &[]);
    assert_eq!(s.behavior.narrowest_passage(s.behavior.inline_safety), 20.4);
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    assert!(m.formation_switches.iter().any(|w| w.to == "inline"));
    let leader = &m.vehicles[0];
    assert!(
        leader.min_obstacle_clearance_m >= s.behavior.obstacle_safety - 1.0,
        "the leader came within {:.2} m",
        leader.min_obstacle_clearance_m
    );
    assert!(leader_x(&recording).any(|x| x > 400.0));
}

#[test]
fn a_channel_narrower_than_that_is_refused_before_its_mouth() {
    let (_, recording, m) = run_text(&channel(19.0), &[]);
    assert_eq!(m.outcome, "passage_too_narrow", "{}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
    assert!(
        m.outcome_detail.contains("19.0 m wide"),
        "{}",
        m.outcome_detail
    );
    // Decided outside: the leader never entered the channel (its mouth is at x = 130 m).
    let deepest = leader_x(&recording).fold(f64::NEG_INFINITY, f64::max);
    assert!(deepest < 130.0, "the leader got to x = {deepest:.1} m");
    assert!(m.sim_time_s < 600.0, "decided at {} s", m.sim_time_s);
}

/// A fence of posts 1 m in radius, 12 m apart, 600 m long across the way to the goal: the gaps
/// between posts are far narrower than a vehicle can take, but the fence has ends.
fn post_fence() -> String {
    let posts: Vec<String> = (-25..=25)
        .map(|k| format!("Circle(center: (200.0, {}.0), radius: 1.0)", 12 * k))
        .collect();
    format!(
        "(
    name: \"post-fence\",
    duration_s: 1500.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    world: (obstacles: [{}]),
)",
        posts.join(", ")
    )
}

#[test]
fn a_gap_between_small_obstacles_is_no_passage_to_give_up_on() {
    // Small obstacles leave a way round near by: a stall at the fence is a local minimum, and
    // the escape along it finds its end (before, the run ended as passage_too_narrow at 240 s).
    // Leaving the boundary needs the vehicle nearer the goal than it came before the stall;
    // nearer than where the escape began was not enough: it swung back and forth along the
    // fence until the duration ran out.
    let (s, _, m) = run_text(&post_fence(), &[]);
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    assert!(m.min_obstacle_clearance_m >= s.behavior.obstacle_safety - 1.0);
}

#[test]
fn a_single_vehicle_takes_a_gap_of_twice_its_safety_distance_and_a_bit() {
    let text = "(
    name: \"gap\",
    duration_s: 900.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    world: (obstacles: [
        Rect(center: (200.0, 261.0), size: (10.0, 500.0)),
        Rect(center: (200.0, -261.0), size: (10.0, 500.0)),
    ]),
)";
    let (s, recording, m) = run_text(text, &[]);
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    // Through the gap, not round the 500 m walls.
    assert!(
        recording
            .frames
            .iter()
            .all(|f| f.vehicles[0].pose.position.y.abs() < 100.0)
    );
    assert!(m.min_obstacle_clearance_m >= s.behavior.obstacle_safety - 1.0);
}

#[test]
fn a_trap_ends_in_a_named_outcome_without_contact() {
    // A U open toward the start, 60 m wide: too narrow to turn round in. Even when being
    // trapped is allowed to last ten minutes, the vehicle stops short of the walls.
    let text = "(
    name: \"trap\",
    duration_s: 2000.0,
    trapped_after_s: 600.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    world: (obstacles: [
        Rect(center: (200.0, 0.0), size: (10.0, 70.0)),
        Rect(center: (160.0, 35.0), size: (90.0, 10.0)),
        Rect(center: (160.0, -35.0), size: (90.0, 10.0)),
    ]),
)";
    let (_, _, m) = run_text(text, &[]);
    assert_eq!(m.collisions, 0, "{}", m.outcome_detail);
    // Which named outcome depends on what the sonar made of the corners: the perceived end wall
    // and side wall may leave a gap between their hulls, narrower than the group can take.
    assert!(
        matches!(
            m.outcome.as_str(),
            "no_progress" | "no_admissible_heading" | "passage_too_narrow"
        ),
        "{}",
        m.outcome_detail
    );
    assert!(m.sim_time_s < 1000.0, "ended at {} s", m.sim_time_s);
}

#[test]
fn a_barrier_with_its_opening_at_an_angle_is_left_along_its_boundary() {
    let text = "(
    name: \"barrier\",
    duration_s: 2000.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    world: (obstacles: [
        Rect(center: (200.0, -400.0), size: (10.0, 1100.0)),
        Polygon(vertices: [(195.0, 150.0), (205.0, 150.0), (245.0, 190.0), (235.0, 190.0)]),
        Rect(center: (200.0, 750.0), size: (10.0, 1100.0)),
        Polygon(vertices: [(195.0, 200.0), (205.0, 200.0), (205.0, 230.0), (195.0, 230.0)]),
    ]),
)";
    let (_, _, m) = run_text(text, &[]);
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
}

#[test]
fn a_zig_zag_harbour_entrance_is_found() {
    let text = "(
    name: \"harbour\",
    duration_s: 3000.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    world: (obstacles: [
        Rect(center: (150.0, -375.0), size: (10.0, 1250.0)),
        Rect(center: (150.0, 800.0), size: (10.0, 1000.0)),
        Rect(center: (250.0, 400.0), size: (10.0, 1300.0)),
        Rect(center: (250.0, -850.0), size: (10.0, 1100.0)),
    ]),
)";
    let (_, _, m) = run_text(text, &[]);
    assert_eq!(m.outcome, "reached", "{}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
}

#[test]
fn followers_that_never_hear_the_leader_still_avoid_and_make_for_the_goal() {
    for scene in ["formation-simple", "formation-discrete"] {
        let (_, _, m) = crate::run_bundled_with(scene, &["comms.loss_probability=1.0", "seed=3"]);
        assert_eq!(m.collisions, 0, "{scene}: {}", m.outcome_detail);
        assert_eq!(m.outcome, "reached", "{scene}: {}", m.outcome_detail);
    }
}

/// A state that stops being a number, or grows beyond what any vehicle does, ends the run with
/// its own outcome naming the vehicle, the quantity and when, and the run is not a success. A
/// current is bounded by validation (5 m/s); one set past it through the API makes the hull
/// model's integration diverge within a step.
#[test]
fn a_diverging_state_ends_the_run_as_a_numerical_failure() {
    let text = "(
    name: \"diverge\",
    duration_s: 60.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
)";
    for speed in [20.0, 1e308] {
        let mut scenario = Scenario::from_ron(text, "diverge").unwrap();
        scenario.current = shoal_vehicle::Current::constant(speed, 1.5).unwrap();
        let (_, m) = run_scenario(&scenario);
        assert_eq!(m.outcome, "numerical_failure", "{}", m.outcome_detail);
        assert!(
            m.outcome_detail.contains("vehicle 0"),
            "{}",
            m.outcome_detail
        );
        assert!(m.sim_time_s < 1.0, "{}", m.sim_time_s);
    }
}

/// The recording ends with the state at the outcome, on the recording rate or not: a
/// collision between two recorded ticks is the last frame.
#[test]
fn the_last_frame_is_the_state_at_the_outcome() {
    let text = "(
    name: \"wall\",
    duration_s: 120.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    rates: (record_hz: 0.5),
    trapped_after_s: 600.0,
    sonar: (range: 5.0),
    world: (obstacles: [Rect(center: (30.0, 0.0), size: (1.0, 200.0))]),
)";
    let (_, recording, m) = run_text(text, &[]);
    let last = recording.frames.last().expect("frames");
    assert_eq!(last.time_s, m.sim_time_s, "{}", m.outcome_detail);
    assert_ne!(m.outcome, "reached", "{}", m.outcome_detail);
}

/// A wall 5 cm thin is never passed through, at any allowed dynamics rate, when a 5 m/s
/// current carries the vehicle onto it at up to 0.5 m a step (the step across a wall between
/// two checks is tested in `sim.rs`). Rates outside the allowed range, where the integration is
/// too coarse (2 Hz used to let a vehicle through a 5 cm wall), are refused.
#[test]
fn a_thin_wall_stops_a_vehicle_at_every_allowed_rate() {
    for hz in [10.0, 20.0, 50.0, 100.0, 1000.0] {
        let text = format!(
            "(
    name: \"thin\",
    duration_s: 30.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single, narrow_formation: Single,
    goal: (400.0, 0.0),
    rates: (dynamics_hz: {hz}),
    current: Constant(speed: 5.0, direction_deg: 90.0),
    world: (obstacles: [Rect(center: (0.0, 30.0), size: (400.0, 0.05))]),
)"
        );
        let (_, recording, m) = run_text(&text, &[]);
        assert_eq!(m.outcome, "collision", "{hz} Hz: {}", m.outcome_detail);
        assert!(
            m.outcome_detail.contains("obstacle 0"),
            "{}",
            m.outcome_detail
        );
        let y = recording.frames.last().unwrap().vehicles[0].pose.position.y;
        assert!(
            y < 30.0,
            "{hz} Hz: the vehicle is at y = {y:.3} m, past the wall"
        );
    }
    for hz in [2.0, 5.0, 2000.0] {
        let text = format!(
            "(name: \"rate\", duration_s: 10.0, vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))], \
             formation: Single, narrow_formation: Single, goal: (100.0, 0.0), rates: (dynamics_hz: {hz}))"
        );
        match Scenario::from_ron(&text, "rate") {
            Err(shoal_sim::ScenarioError::Invalid { field, .. }) => {
                assert_eq!(field, "rates.dynamics_hz")
            }
            other => panic!("{hz} Hz: {other:?}"),
        }
    }
}

#[test]
fn a_thousand_vehicles_run() {
    // The most a scenario may hold: a leader and 999 followers in a wedge, 20 m between ranks,
    // in a field of cylinders. Before, a delivery of messages looked through every message in
    // flight (cubic in the group) and 1000 vehicles did not finish; the group's cost per
    // vehicle is in the tick bench.
    let slots: Vec<String> = (1..1000usize)
        .map(|k| {
            let rank = k.div_ceil(2) as f64;
            format!(
                "({:.1}, {:.1})",
                rank * 20.0,
                if k % 2 == 1 { 150.0 } else { -150.0 }
            )
        })
        .collect();
    let followers = vec!["(role: Follower)"; 999].join(", ");
    let text = format!(
        "(
    name: \"thousand\",
    duration_s: 2.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0))), {followers}],
    formation: Slots([{}]),
    narrow_formation: Inline(spacing: 15.0, followers: 999),
    goal: (3000.0, 0.0),
    world: (field: Some((count: 135, min: (-480.0, -300.0), max: (420.0, 300.0), radius: (4.0, 9.0), keep_clear: 40.0, min_gap: 30.0, seed: 3))),
)",
        slots.join(", ")
    );
    let (_, recording, m) = run_text(&text, &[]);
    assert_eq!(m.outcome, "timeout", "{}", m.outcome_detail);
    assert_eq!(m.collisions, 0);
    assert_eq!(m.vehicles.len(), 1000);
    let last = recording.frames.last().expect("frames");
    assert_eq!(last.vehicles.len(), 1000);
    assert!(last.time_s >= 2.0);
}
