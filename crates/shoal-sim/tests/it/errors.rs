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

/// Inside an obstacle, a formation or a current, an unknown field (a misspelt
/// `rotation_deg` left the rectangle unrotated) is an error naming it and its line.
#[test]
fn unknown_fields_inside_variants_are_named() {
    let cases = [
        GOOD.replace(
            "Circle(center: (50.0, 20.0), radius: 5.0)",
            "Rect(center: (50.0, 20.0),\n size: (4.0, 4.0), rotation: 45.0)",
        ),
        GOOD.replace(
            "Circle(center: (50.0, 20.0), radius: 5.0)",
            "Circle(center: (50.0, 20.0),\n radius: 5.0, height: 3.0)",
        ),
        GOOD.replace(
            "narrow_formation: Single,",
            "narrow_formation: Single,\n    current: Constant(speed: 1.0, gust: 2.0),",
        ),
        GOOD.replace(
            "narrow_formation: Single,",
            "narrow_formation: Inline(spacing: 10.0,\n followers: 0, gap: 3.0),",
        ),
    ];
    for (text, field) in cases.iter().zip(["rotation", "height", "gust", "gap"]) {
        match error(text) {
            ScenarioError::Parse { line, message, .. } => {
                assert!(message.contains(field), "{message}");
                assert!(line >= 6, "{field} on line {line}");
            }
            other => panic!("{field}: {other}"),
        }
    }
}

/// A count given as a fraction or a negative number says that a whole number is expected,
/// where (it used to be a parser's "expected comma").
#[test]
fn a_count_that_is_not_a_whole_number_says_so() {
    for (value, expected) in [
        ("64.5", "whole number, got 64.5"),
        ("-3", "whole number >= 0"),
    ] {
        let text = GOOD.replace(
            "goal: (100.0, 0.0),",
            &format!("goal: (100.0, 0.0),\n    sonar: (sectors: {value}),"),
        );
        match error(&text) {
            ScenarioError::Parse { line, message, .. } => {
                assert_eq!(line, 8, "{message}");
                assert!(message.contains(expected), "{message}");
            }
            other => panic!("{value}: {other}"),
        }
    }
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
            "sonar.sectors",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    comms: (loss_probability: 2.0),",
            ),
            "comms.loss_probability",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    comms: (loss_probability: 0.9, burst_length: Some(2.0)),",
            ),
            "comms.burst_length",
        ),
        (
            GOOD.replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    comms: (jitter_s: -1.0),",
            ),
            "comms.jitter_s",
        ),
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0)))",
                "start: Some((0.0, 0.0, 0.0)), comms: Some((loss_probability: Some(1.5))))",
            ),
            "vehicles[0].comms.loss_probability",
        ),
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0)))",
                "start: Some((0.0, 0.0, 0.0)), comms: Some((rate_hz: Some(0.0))))",
            ),
            "vehicles[0].comms.rate_hz",
        ),
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0)))",
                "start: Some((0.0, 0.0, 0.0)), comms: Some((range_m: Some(-3.0))))",
            ),
            "vehicles[0].comms.range_m",
        ),
        // The burst length must suit the lossiest modem, not only the scenario's.
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0)))",
                "start: Some((0.0, 0.0, 0.0)), comms: Some((loss_probability: Some(0.9))))",
            )
            .replace(
                "goal: (100.0, 0.0),",
                "goal: (100.0, 0.0),\n    comms: (loss_probability: 0.1, burst_length: Some(2.0)),",
            ),
            "comms.burst_length",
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

/// A fault names a vehicle that exists, a time that is one, a window that ends after it starts
/// and a rudder angle a rudder has.
#[test]
fn faults_that_cannot_happen_are_refused_with_the_field() {
    let with = |fault: &str| {
        GOOD.replace(
            "goal: (100.0, 0.0),",
            &format!(
                "goal: (100.0, 0.0),\n    faults: [ThrustLost(vehicle: 0, at_s: 1.0), {fault}],"
            ),
        )
    };
    let cases = [
        (
            "VehicleLost(vehicle: 1, at_s: 5.0)",
            "faults[1].vehicle",
            "1",
        ),
        (
            "VehicleLost(vehicle: 0, at_s: -5.0)",
            "faults[1].at_s",
            "-5",
        ),
        (
            "RudderStuck(vehicle: 0, at_s: 5.0, angle_deg: 120.0)",
            "faults[1].angle_deg",
            "120",
        ),
        (
            "SonarBlackout(from_s: 5.0, to_s: 5.0)",
            "faults[1].to_s",
            "5",
        ),
        (
            "CommsBlackout(vehicle: Some(3), from_s: 5.0, to_s: 9.0)",
            "faults[1].vehicle",
            "3",
        ),
        (
            "CommsBlackout(from_s: 1e400, to_s: 9.0)",
            "faults[1].from_s",
            "inf",
        ),
        // After the run's end (duration_s 10): it would never happen.
        (
            "VehicleLost(vehicle: 0, at_s: 10.0)",
            "faults[1].at_s",
            "10",
        ),
        (
            "SonarBlackout(from_s: 12.0, to_s: 20.0)",
            "faults[1].from_s",
            "12",
        ),
        // A vehicle is lost once.
        (
            "VehicleLost(vehicle: 0, at_s: 2.0), VehicleLost(vehicle: 0, at_s: 3.0)",
            "faults[2].vehicle",
            "0",
        ),
    ];
    for (fault, expected, shown) in cases {
        match Scenario::from_ron(&with(fault), "bad.ron") {
            Err(ScenarioError::Invalid { field, value, .. }) => {
                assert_eq!(field, expected, "{fault}");
                assert_eq!(value, shown, "{fault}");
            }
            other => panic!("{fault}: {other:?}"),
        }
    }
    let s = Scenario::from_ron(&with("SonarBlackout(from_s: 5.0, to_s: 9.0)"), "good.ron").unwrap();
    assert_eq!(s.faults.len(), 2);
    // A window may outlast the run.
    let s =
        Scenario::from_ron(&with("SonarBlackout(from_s: 5.0, to_s: 90.0)"), "good.ron").unwrap();
    assert_eq!(s.faults.len(), 2);
}

/// A parser's message names the format's types as its reference does, not as the code does.
#[test]
fn a_misspelt_variant_is_named_in_the_file_s_words() {
    let text = GOOD.replace(
        "goal: (100.0, 0.0),",
        "goal: (100.0, 0.0),\n    faults: [VehicleLost(vehicle: 0, at_s: 5.0, how: Vanishes)],",
    );
    let e = error(&text).to_string();
    assert!(e.contains("`Vanishes`") && e.contains("`Loss`"), "{e}");
    assert!(!e.contains("Raw"), "{e}");
}

/// A navigation error is a spread or a drift (not negative, not infinite) and a compass error
/// within a half turn; a vehicle's own section is named by its place in the file.
#[test]
fn navigation_errors_that_cannot_be_are_refused_with_the_field() {
    let cases = [
        (
            "navigation: (position_sigma_m: -1.0),",
            "navigation.position_sigma_m",
        ),
        (
            "navigation: (drift_m_per_sqrt_s: 1e9),",
            "navigation.drift_m_per_sqrt_s",
        ),
        (
            "navigation: (heading_sigma_deg: 200.0),",
            "navigation.heading_sigma_deg",
        ),
        (
            "navigation: (heading_bias_deg: -181.0),",
            "navigation.heading_bias_deg",
        ),
    ];
    for (section, expected) in cases {
        let text = GOOD.replace(
            "goal: (100.0, 0.0),",
            &format!("goal: (100.0, 0.0),\n    {section}"),
        );
        match Scenario::from_ron(&text, "bad.ron") {
            Err(ScenarioError::Invalid { field, .. }) => assert_eq!(field, expected),
            other => panic!("{section}: {other:?}"),
        }
    }
    let own = GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((0.0, 0.0, 0.0)), navigation: Some((position_sigma_m: f64::NAN))",
    );
    let own = own.replace("f64::NAN", "NaN");
    match Scenario::from_ron(&own, "bad.ron") {
        Err(ScenarioError::Invalid { field, .. }) => {
            assert_eq!(field, "vehicles[0].navigation.position_sigma_m")
        }
        other => panic!("{other:?}"),
    }
    let own_sonar = GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((0.0, 0.0, 0.0)), sonar: Some((sectors: 0))",
    );
    match Scenario::from_ron(&own_sonar, "bad.ron") {
        Err(ScenarioError::Invalid { field, .. }) => assert_eq!(field, "vehicles[0].sonar.sectors"),
        other => panic!("{other:?}"),
    }
    let fine = GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((0.0, 0.0, 0.0)), navigation: Some((heading_bias_deg: 3.0))",
    );
    let s = Scenario::from_ron(&fine, "good.ron").unwrap();
    assert!((s.vehicles[0].navigation.heading_bias - 3f64.to_radians()).abs() < 1e-15);
}

#[test]
fn a_missing_file_is_an_io_error() {
    let e = Scenario::load(std::path::Path::new("/no/such/file.ron")).unwrap_err();
    assert!(matches!(e, ScenarioError::Io { .. }));
    assert!(e.to_string().starts_with("/no/such/file.ron"), "{e}");
}

/// Hostile values of well-typed fields: each is refused by validation, naming the field as the
/// file has it, before anything is sized by it (they used to panic, abort on an allocation of
/// gigabytes, run out of memory, or run on with an exploding state).
/// `n` points round a circle of 40 m about (50, 20), as RON tuples.
fn many_vertices(n: usize) -> String {
    (0..n)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / n as f64;
            format!(
                "({:.4}, {:.4})",
                50.0 + 40.0 * a.cos(),
                20.0 + 40.0 * a.sin()
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

#[test]
fn counts_sizes_and_physical_inputs_beyond_their_limits_are_refused() {
    let with = |extra: &str| {
        GOOD.replace(
            "goal: (100.0, 0.0),",
            &format!("goal: (100.0, 0.0),\n    {extra}"),
        )
    };
    let cases = [
        (with("sonar: (sectors: 9223372036854775808),"), "sonar.sectors", "1 to 1024"),
        (with("sonar: (sectors: 1000000000),"), "sonar.sectors", "1 to 1024"),
        (with("sonar: (beams_per_sector: 1000000000),"), "sonar.beams_per_sector", "1 to 64"),
        // Each count within its limit, but 65 536 beams: 1.6 s a ping on one cylinder.
        (
            with("sonar: (sectors: 1024, beams_per_sector: 64),"),
            "sonar.beams_per_sector",
            "at most 4096 beams",
        ),
        (with("sonar: (range: 1e9),"), "sonar.range", "at most 100000 m"),
        (with("sonar: (opening_deg: 400.0),"), "sonar.opening_deg", "(0, 360]"),
        (
            GOOD.replace(
                "narrow_formation: Single,",
                "narrow_formation: Inline(spacing: 10.0, followers: 18446744073709551615),",
            ),
            "narrow_formation.followers",
            "at most 1000",
        ),
        (
            GOOD.replace(
                "narrow_formation: Single,",
                "narrow_formation: Inline(spacing: 10.0, followers: 4294967296),",
            ),
            "narrow_formation.followers",
            "at most 1000",
        ),
        (
            with("behavior: (separation_horizon_s: 1e308),"),
            "behavior.separation_horizon_s",
            "at most 1e6",
        ),
        (
            with("behavior: (separation_horizon_s: 1000.0),"),
            "behavior.separation_horizon_s",
            "at most 300 s",
        ),
        (with("current: Constant(speed: 1e308, direction_deg: 90.0),"), "current.speed", "5 m/s"),
        (with("current: Constant(speed: 20.0, direction_deg: 90.0),"), "current.speed", "5 m/s"),
        (GOOD.replace("duration_s: 10.0", "duration_s: 1e308"), "duration_s", "steps; at most 1e8"),
        (GOOD.replace("duration_s: 10.0", "duration_s: 1e7"), "duration_s", "steps; at most 1e8"),
        (
            // 101 vehicles for 1e6 s at 2 Hz: 2e7 steps, 2.02e8 rows of trajectory.csv.
            GOOD.replace("duration_s: 10.0", "duration_s: 1e6").replace(
                "vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],\n    formation: Single,\n    \
                 narrow_formation: Single,",
                &format!(
                    "vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0))), {}],\n    \
                     formation: Inline(spacing: 15.0, followers: 100),\n    narrow_formation: Inline(spacing: 15.0, followers: 100),",
                    "(role: Follower), ".repeat(100)
                ),
            ),
            "duration_s",
            "states; at most 1e8 (about 9 GB of trajectory.csv)",
        ),
        (with("rates: (dynamics_hz: 0.001),"), "rates.dynamics_hz", "from 10 to 1000 Hz"),
        (with("rates: (dynamics_hz: 1e9),"), "rates.dynamics_hz", "from 10 to 1000 Hz"),
        (GOOD.replace("goal: (100.0, 0.0)", "goal: (1e308, 0.0)"), "goal", "±1e7 m"),
        (
            GOOD.replace("start: Some((0.0, 0.0, 0.0))", "start: Some((-1e308, -1e308, 0.0))"),
            "vehicles[0].start",
            "±1e7 m",
        ),
        (
            GOOD.replace("start: Some((0.0, 0.0, 0.0))", "start: Some((0.0, 0.0, 1e300))"),
            "vehicles[0].start",
            "3600 degrees",
        ),
        (
            GOOD.replace(
                "Circle(center: (50.0, 20.0), radius: 5.0)",
                "Circle(center: (50.0, 1.4e154), radius: 1.4e154)",
            ),
            "world.obstacles[0]",
            "working range",
        ),
        (
            GOOD.replace(
                "Circle(center: (50.0, 20.0), radius: 5.0)",
                "Rect(center: (50.0, 20.0), size: (1e308, 1.0))",
            ),
            "world.obstacles[0]",
            "working range",
        ),
        (
            with("world: (field: Some((count: 10, min: (-1e308, -1e308), max: (1e308, 1e308), radius: (1.0, 2.0)))),")
                .replace("    world: (obstacles: [Circle(center: (50.0, 20.0), radius: 5.0)]),\n", ""),
            "world.field.min",
            "±1e7 m",
        ),
        (
            // Far more cylinders than the box can hold: refused at once by the packing bound,
            // not after 1e8 placements (38 s).
            with("world: (field: Some((count: 100000, min: (20.0, -50.0), max: (80.0, 50.0), radius: (1.0, 2.0)))),")
                .replace("    world: (obstacles: [Circle(center: (50.0, 20.0), radius: 5.0)]),\n", ""),
            "world.field.count",
            "cannot fit a box of 60 m × 100 m",
        ),
        (
            // A fine outline of 5 000 vertices: refused before the pairwise test of its edges.
            GOOD.replace(
                "Circle(center: (50.0, 20.0), radius: 5.0)",
                &format!("Polygon(vertices: [{}])", many_vertices(5000)),
            ),
            "world.obstacles[0]",
            "at most 4096",
        ),
    ];
    for (text, field, reason) in cases {
        match Scenario::from_ron(&text, "bad.ron") {
            Err(ScenarioError::Invalid {
                field: f,
                reason: r,
                value,
                ..
            }) => {
                assert_eq!(f, field, "{text}");
                assert!(r.contains(reason), "{field}: {r}");
                let longest_number = value
                    .split(|c: char| !c.is_ascii_digit())
                    .map(str::len)
                    .max()
                    .unwrap_or(0);
                assert!(
                    longest_number <= 20 && value.len() <= 200,
                    "{field}: the value is shown compactly: {value}"
                );
            }
            other => panic!("{field}: {other:?}\n{text}"),
        }
    }
}

#[test]
fn values_are_shown_in_the_file_s_words() {
    // A formation of ten slots, one of them at a negative distance: the value is the list's
    // size, not a dump of every slot; a current as the file writes it, not a struct.
    let slots: Vec<String> = (0..10)
        .map(|k| format!("({}.0, 90.0)", if k == 3 { -5 } else { 10 + 10 * k }))
        .collect();
    let bad_slots = GOOD.replace(
        "formation: Single,",
        &format!("formation: Slots([{}]),", slots.join(", ")),
    );
    let bad_current = GOOD.replace(
        "goal: (100.0, 0.0),",
        "goal: (100.0, 0.0),\n    current: GaussMarkov(speed: 0.2, direction_deg: 0.0, speed_min: 0.3, speed_max: 0.1, time_constant_s: 100.0, speed_sigma: 0.01, direction_sigma_deg: 0.5, direction_max_deviation_deg: 30.0),",
    );
    for (text, field, shown) in [
        (bad_slots, "formation", "Slots of 10 slots"),
        (
            bad_current,
            "current",
            "GaussMarkov(speed: 0.2, direction_deg: 0,",
        ),
    ] {
        match error(&text) {
            ScenarioError::Invalid {
                field: f, value, ..
            } => {
                assert_eq!(f, field);
                assert!(value.starts_with(shown), "{field}: {value}");
                assert!(!value.contains('{') && !value.contains("DVec2"), "{value}");
            }
            other => panic!("{field}: {other:?}"),
        }
    }
}

/// A start and a slot read the same with their fields named as with their numbers alone; a
/// misspelt field, a missing one or a number too many is an error that says what was expected.
#[test]
fn starts_and_slots_read_named_or_as_numbers() {
    let named = GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((x: 3.0, y: -2.0, heading_deg: 90.0))",
    );
    let numbers = GOOD.replace(
        "start: Some((0.0, 0.0, 0.0))",
        "start: Some((3.0, -2.0, 90.0))",
    );
    let (a, b) = (
        Scenario::from_ron(&named, "a.ron").unwrap(),
        Scenario::from_ron(&numbers, "b.ron").unwrap(),
    );
    assert_eq!(a.vehicles[0].start, b.vehicles[0].start);
    assert_eq!(a.vehicles[0].start.position.x, 3.0);
    assert!((a.vehicles[0].start.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);

    let group = |slots: &str| {
        GOOD.replace(
            "vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],\n    formation: Single,\n    \
             narrow_formation: Single,",
            &format!(
                "vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0))), (role: Follower)],\n    \
                 formation: Slots([{slots}]),\n    narrow_formation: Inline(spacing: 15.0, followers: 1),"
            ),
        )
    };
    let a = Scenario::from_ron(&group("(distance: 20.0, angle_deg: 150.0)"), "a.ron").unwrap();
    let b = Scenario::from_ron(&group("(20.0, 150.0)"), "b.ron").unwrap();
    assert_eq!(a.formation, b.formation);
    assert_eq!(a.vehicles[1].start, b.vehicles[1].start);

    for (bad, says) in [
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0))",
                "start: Some((x: 0.0, y: 0.0, heading: 0.0))",
            ),
            "heading",
        ),
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0))",
                "start: Some((x: 0.0, y: 0.0))",
            ),
            "heading_deg",
        ),
        (
            GOOD.replace(
                "start: Some((0.0, 0.0, 0.0))",
                "start: Some((0.0, 0.0, 0.0, 1.0))",
            ),
            "(x: .., y: .., heading_deg: ..) or its 3 numbers",
        ),
        (group("(distance: 20.0)"), "angle_deg"),
        (
            group("(20.0)"),
            "(distance: .., angle_deg: ..) or its 2 numbers",
        ),
    ] {
        let e = error(&bad);
        assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
}
