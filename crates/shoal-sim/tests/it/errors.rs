//! Bad scenario files: each gives its own clear error naming the file, the place and the reason.

use shoal_sim::{Scenario, ScenarioError};

const GOOD: &str = r#"(
    name: "t",
    duration_s: 10.0,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single,
    narrow_formation: Single,
    goal: (100.0, 0.0),
    world: (obstacles: [Circle(center: (50.0, 20.0), radius: 5.0)]),
)"#;

fn error(text: &str) -> ScenarioError {
    Scenario::from_ron(text, "bad.ron").expect_err("must be refused")
}

#[test]
fn the_good_one_is_accepted() {
    let s = Scenario::from_ron(GOOD, "good.ron").unwrap();
    assert_eq!(s.vehicles.len(), 1);
}

#[test]
fn malformed_ron_gives_line_and_column() {
    let e = error("(\n    name: \"t\",\n    duration_s: 10.0,,\n)");
    let ScenarioError::Parse { line, column, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(*line, 3);
    assert!(*column > 1);
    assert!(e.to_string().starts_with("bad.ron:3:"), "{e}");
}

#[test]
fn unknown_field_is_named() {
    let e = error(&GOOD.replace("duration_s: 10.0,", "duration_s: 10.0,\n    speeed: 2.0,"));
    assert!(matches!(e, ScenarioError::Parse { line: 4, .. }), "{e}");
    assert!(e.to_string().contains("speeed"), "{e}");
}

#[test]
fn negative_speed_is_refused_with_the_field() {
    let e = error(&GOOD.replace(
        "goal: (100.0, 0.0),",
        "goal: (100.0, 0.0),\n    behavior: (leader_speed: -1.5),",
    ));
    let ScenarioError::Invalid { field, value, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(field, "behavior.leader_speed");
    assert_eq!(value, "-1.5");
    assert!(e.to_string().contains("bad.ron"), "{e}");
}

#[test]
fn a_start_inside_an_obstacle_is_refused() {
    let e = error(&GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((50.0, 18.0, 0.0))",
    ));
    let ScenarioError::Invalid { field, reason, .. } = &e else {
        panic!("{e}")
    };
    assert_eq!(field, "vehicles[0].start");
    assert!(reason.contains("obstacle 0"), "{e}");
}

#[test]
fn other_inconsistencies_are_named() {
    let cases = [
        (
            GOOD.replace("duration_s: 10.0", "duration_s: 0.0"),
            "duration_s",
        ),
        (
            GOOD.replace(
                "formation: Single,",
                "formation: Triangle(distance: 20.0, angle_deg: 150.0),",
            ),
            "formation",
        ),
        (
            GOOD.replace("radius: 5.0", "radius: -5.0"),
            "world.obstacles[0]",
        ),
        (
            GOOD.replace("goal: (100.0, 0.0)", "goal: (50.0, 20.0)"),
            "goal",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    rates: (decision_hz: 3.0),",
            ),
            "rates.decision_hz",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    sonar: (sectors: 0),",
            ),
            "sonar",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    comms: (loss_probability: 2.0),",
            ),
            "comms.loss_probability",
        ),
        (
            GOOD.replace("(role: Leader,", "(role: Follower,"),
            "vehicles",
        ),
    ];
    for (text, expected) in cases {
        match Scenario::from_ron(&text, "bad.ron") {
            Err(ScenarioError::Invalid { field, .. }) => assert_eq!(field, expected),
            other => panic!("{expected}: {other:?}"),
        }
    }
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = Scenario::load(std::path::Path::new("/no/such/file.ron")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }));
    assert!(e.to_string().starts_with("/no/such/file.ron"), "{e}");
}
