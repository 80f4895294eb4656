//! BehaviorParams validation: every field, typed errors naming the field.

use shoal_behavior::formation::Formation;
use shoal_behavior::planner::PlannerError;
use shoal_behavior::testing::p;
use shoal_behavior::{
    BehaviorError, BehaviorParams, FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup,
};

use crate::triangle;

/// Asserts `params` is refused with a parameter error naming `field`.
fn refused(params: BehaviorParams, field: &str) {
    match params.validate() {
        Err(BehaviorError::Parameter { field: named, .. }) => {
            assert_eq!(named, field);
            let message = params.validate().unwrap_err().to_string();
            assert!(message.contains(field), "{message}");
        }
        other => panic!("{field}: expected a parameter error, got {other:?}"),
    }
}

type Setter = fn(&mut BehaviorParams, f64);

fn fields_positive() -> Vec<(&'static str, Setter)> {
    vec![
        ("leader_speed", |p, v| p.leader_speed = v),
        ("max_speed", |p, v| p.max_speed = v),
        ("avoid_min_speed", |p, v| p.avoid_min_speed = v),
        ("leader_avoid_range", |p, v| p.leader_avoid_range = v),
        ("follower_avoid_range", |p, v| p.follower_avoid_range = v),
        ("obstacle_safety", |p, v| p.obstacle_safety = v),
        ("vehicle_spacing", |p, v| p.vehicle_spacing = v),
        ("inline_safety", |p, v| p.inline_safety = v),
        ("established_tolerance", |p, v| p.established_tolerance = v),
        ("arrival_radius", |p, v| p.arrival_radius = v),
        ("waypoint_radius", |p, v| p.waypoint_radius = v),
        ("turning_radius", |p, v| p.turning_radius = v),
        ("speed_rate", |p, v| p.speed_rate = v),
        ("separation_horizon_s", |p, v| p.separation_horizon_s = v),
        ("progress_window_s", |p, v| p.progress_window_s = v),
        ("column_speed", |p, v| p.column_speed = v),
        ("escape_budget_m", |p, v| p.escape_budget_m = v),
        ("lost_link_s", |p, v| p.lost_link_s = v),
        ("tight_speed", |p, v| p.tight_speed = v),
    ]
}

fn fields_non_negative() -> Vec<(&'static str, Setter)> {
    vec![
        ("min_speed", |p, v| p.min_speed = v),
        ("steerage_speed", |p, v| p.steerage_speed = v),
        ("coast_drag", |p, v| p.coast_drag = v),
        ("speed_gain", |p, v| p.speed_gain = v),
        ("recover_after_s", |p, v| p.recover_after_s = v),
        ("lookahead", |p, v| p.lookahead = v),
        ("clearance_margin", |p, v| p.clearance_margin = v),
        ("tight_margin", |p, v| p.tight_margin = v),
        ("tight_detour_deg", |p, v| p.tight_detour_deg = v),
        ("tight_stop_m", |p, v| p.tight_stop_m = v),
        ("min_progress", |p, v| p.min_progress = v),
        ("column_wait_s", |p, v| p.column_wait_s = v),
    ]
}

#[test]
fn defaults_are_valid() {
    let params = BehaviorParams::default();
    assert_eq!(params.validate(), Ok(params));
    assert_eq!(params.leader_safety(), 30.0);
    assert_eq!(params.corridor_half_width(), 11.0);
}

#[test]
fn positive_fields_refuse_nan_infinity_zero_and_negatives() {
    for (field, set) in fields_positive() {
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -1.0] {
            let mut params = BehaviorParams::default();
            set(&mut params, bad);
            refused(params, field);
        }
    }
}

#[test]
fn non_negative_fields_refuse_nan_infinity_and_negatives_but_take_zero() {
    for (field, set) in fields_non_negative() {
        for bad in [f64::NAN, f64::INFINITY, -1e-9, -1.0] {
            let mut params = BehaviorParams::default();
            set(&mut params, bad);
            refused(params, field);
        }
        let mut params = BehaviorParams::default();
        set(&mut params, 0.0);
        assert!(params.validate().is_ok(), "{field} = 0 is valid");
    }
}

#[test]
fn speeds_above_max_speed_are_refused() {
    let mut params = BehaviorParams::default();
    params.min_speed = params.max_speed + 0.1;
    refused(params, "min_speed");

    let mut params = BehaviorParams::default();
    params.avoid_min_speed = params.max_speed + 0.1;
    refused(params, "avoid_min_speed");

    let mut params = BehaviorParams::default();
    params.leader_speed = params.max_speed + 0.1;
    refused(params, "leader_speed");

    // Equal to max_speed is fine.
    let mut params = BehaviorParams::default();
    params.min_speed = params.max_speed;
    params.avoid_min_speed = params.max_speed;
    params.leader_speed = params.max_speed;
    assert!(params.validate().is_ok());
}

#[test]
fn a_bad_planner_config_is_a_planner_error() {
    let mut params = BehaviorParams::default();
    params.planner.sectors = 0;
    assert!(matches!(
        params.validate(),
        Err(BehaviorError::Planner(PlannerError::Layout(_)))
    ));

    let mut params = BehaviorParams::default();
    params.planner.opening = f64::NAN;
    assert!(matches!(
        params.validate(),
        Err(BehaviorError::Planner(PlannerError::Layout(_)))
    ));

    for (field, value) in [("alpha", -1.0), ("beta", f64::NAN)] {
        let mut params = BehaviorParams::default();
        if field == "alpha" {
            params.planner.alpha = value;
        } else {
            params.planner.beta = value;
        }
        match params.validate() {
            Err(BehaviorError::Planner(PlannerError::Weight { field: named, .. })) => {
                assert_eq!(named, field)
            }
            other => panic!("{field}: {other:?}"),
        }
    }

    for value in [0.0, -5.0, f64::INFINITY] {
        let mut params = BehaviorParams::default();
        params.planner.risk_distance = value;
        match params.validate() {
            Err(BehaviorError::Planner(PlannerError::Distance { field, .. })) => {
                assert_eq!(field, "risk_distance")
            }
            other => panic!("risk_distance = {value}: {other:?}"),
        }
    }
}

#[test]
fn pilots_refuse_invalid_params_and_goals() {
    let bad = BehaviorParams {
        max_speed: f64::NAN,
        ..BehaviorParams::default()
    };
    let setup = LeaderSetup {
        id: 0,
        goal: p(100.0, 0.0),
        original: triangle(),
        narrow: Formation::paper_inline(),
    };
    assert!(matches!(
        LeaderPilot::new(setup.clone(), bad),
        Err(BehaviorError::Parameter {
            field: "max_speed",
            ..
        })
    ));
    assert!(matches!(
        FollowerPilot::new(
            FollowerSetup {
                id: 1,
                leader: 0,
                slot: 0
            },
            bad
        ),
        Err(BehaviorError::Parameter {
            field: "max_speed",
            ..
        })
    ));
    for goal in [p(f64::NAN, 0.0), p(0.0, f64::INFINITY)] {
        let setup = LeaderSetup {
            goal,
            ..setup.clone()
        };
        assert!(matches!(
            LeaderPilot::new(setup, BehaviorParams::default()),
            Err(BehaviorError::Parameter { field: "goal", .. })
        ));
    }
}
