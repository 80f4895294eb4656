//! Every configuration error names its field.

use shoal_baselines::{
    ApfFormationPilot, ApfParams, ApfPilot, BaselineError, Role, RrtConfig, RrtParams, RrtPilot,
    SingleSetup, SplitPilot,
};
use shoal_behavior::testing::p;
use shoal_behavior::{BehaviorError, BehaviorParams, LeaderSetup};
use shoal_formation::Formation;

fn field_of(error: &BaselineError) -> &'static str {
    match error {
        BaselineError::Parameter { field, .. } => field,
        BaselineError::Behavior(BehaviorError::Parameter { field, .. }) => field,
        other => panic!("unexpected {other:?}"),
    }
}

fn check(error: BaselineError, field: &str) {
    assert_eq!(field_of(&error), field);
    let message = error.to_string();
    assert!(message.contains(field), "{message:?} does not name {field}");
}

const SINGLE: SingleSetup = SingleSetup {
    id: 0,
    goal: shoal_geom::DVec2::new(100.0, 0.0),
};

#[test]
fn defaults_are_valid() {
    assert!(ApfParams::default().validate().is_ok());
    assert!(RrtParams::default().validate().is_ok());
    assert!(ApfPilot::new(SINGLE, ApfParams::default()).is_ok());
    assert!(RrtPilot::new(SINGLE, RrtParams::default()).is_ok());
}

#[test]
fn apf_fields() {
    type Edit = fn(&mut ApfParams);
    let cases: &[(&str, Edit)] = &[
        ("cruise_speed", |c| c.cruise_speed = 0.0),
        ("cruise_speed", |c| c.cruise_speed = 3.0),
        ("k_att", |c| c.k_att = f64::NAN),
        ("attract_distance", |c| c.attract_distance = -1.0),
        ("k_rep", |c| c.k_rep = -1.0),
        ("influence", |c| c.influence = 0.0),
        ("repulsion_bins", |c| c.repulsion_bins = 0),
        ("k_rep_vehicle", |c| c.k_rep_vehicle = f64::INFINITY),
        ("vehicle_influence", |c| c.vehicle_influence = 0.0),
        ("arrival_radius", |c| c.arrival_radius = 0.0),
        ("approach_radius", |c| c.approach_radius = f64::NAN),
        ("min_speed", |c| c.min_speed = -0.1),
        ("min_speed", |c| c.min_speed = 2.6),
        ("max_speed", |c| c.max_speed = 0.0),
        ("speed_gain", |c| c.speed_gain = -1.0),
        ("lookahead", |c| c.lookahead = f64::NAN),
        ("progress_window_s", |c| c.progress_window_s = 0.0),
        ("min_progress", |c| c.min_progress = -1.0),
        ("stall_force", |c| c.stall_force = -1.0),
        ("stall_s", |c| c.stall_s = f64::NAN),
        ("stuck_speed", |c| c.stuck_speed = -0.5),
        ("stuck_speed", |c| c.stuck_speed = 3.0),
    ];
    for (field, edit) in cases {
        let mut params = ApfParams::default();
        edit(&mut params);
        check(params.validate().expect_err(field), field);
        check(ApfPilot::new(SINGLE, params).expect_err(field), field);
    }
}

#[test]
fn rrt_fields() {
    type Edit = fn(&mut RrtParams);
    let cases: &[(&str, Edit)] = &[
        ("step", |c| c.planner.step = 0.0),
        ("goal_bias", |c| c.planner.goal_bias = 1.5),
        ("goal_bias", |c| c.planner.goal_bias = f64::NAN),
        ("max_iterations", |c| c.planner.max_iterations = 0),
        ("margin", |c| c.planner.margin = -1.0),
        ("clearance", |c| c.clearance = -1.0),
        ("cruise_speed", |c| c.cruise_speed = 0.0),
        ("approach_radius", |c| c.approach_radius = 0.0),
        ("min_speed", |c| c.min_speed = -1.0),
        ("min_speed", |c| c.min_speed = 2.0),
        ("waypoint_radius", |c| c.waypoint_radius = f64::NAN),
        ("arrival_radius", |c| c.arrival_radius = 0.0),
        ("retry_s", |c| c.retry_s = -1.0),
        ("avoid_range", |c| c.avoid_range = f64::INFINITY),
    ];
    for (field, edit) in cases {
        let mut params = RrtParams::default();
        edit(&mut params);
        check(params.validate().expect_err(field), field);
        check(RrtPilot::new(SINGLE, params).expect_err(field), field);
    }
    check(
        RrtConfig {
            step: f64::NAN,
            ..RrtConfig::default()
        }
        .validate()
        .expect_err("step"),
        "step",
    );
}

#[test]
fn goals_must_be_finite() {
    let bad = SingleSetup {
        id: 0,
        goal: p(f64::NAN, 0.0),
    };
    check(
        ApfPilot::new(bad, ApfParams::default()).expect_err("goal"),
        "goal",
    );
    check(
        RrtPilot::new(bad, RrtParams::default()).expect_err("goal"),
        "goal",
    );
    let leader = LeaderSetup {
        id: 0,
        goal: p(0.0, f64::INFINITY),
        original: Formation::paper_triangle(),
        narrow: Formation::paper_inline(),
    };
    check(
        ApfFormationPilot::new(Role::Leader(leader.clone()), ApfParams::default())
            .expect_err("goal"),
        "goal",
    );
    check(
        SplitPilot::new(Role::Leader(leader), BehaviorParams::default()).expect_err("goal"),
        "goal",
    );
}

#[test]
fn split_uses_the_behaviour_parameters() {
    let params = BehaviorParams {
        vehicle_spacing: -1.0,
        ..BehaviorParams::default()
    };
    let follower = shoal_behavior::FollowerSetup {
        id: 1,
        leader: 0,
        slot: 0,
    };
    check(
        SplitPilot::follower(follower, params).expect_err("vehicle_spacing"),
        "vehicle_spacing",
    );
}
