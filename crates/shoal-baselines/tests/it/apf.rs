//! The single-vehicle potential field.

use proptest::prelude::*;
use shoal_baselines::{
    ApfParams, ApfPilot, SingleSetup, attractive_force, khatib_repulsion, obstacle_repulsion,
};
use shoal_behavior::testing::{ScriptedScan, p};
use shoal_behavior::{BehaviorKind, Message, MessageBody, Pilot, PilotStatus};
use shoal_geom::{DVec2, Obstacle, Pose, heading_of, heading_vector};

use crate::{Drive, observe};

fn pilot(goal: DVec2) -> ApfPilot {
    ApfPilot::new(SingleSetup { id: 0, goal }, ApfParams::default()).expect("default params")
}

proptest! {
    /// In open water the force, hence the heading, points straight at the goal.
    #[test]
    fn free_space_heads_at_the_goal(
        x in -500.0..500.0f64, y in -500.0..500.0f64, heading in -3.1..3.1f64,
        gx in -500.0..500.0f64, gy in -500.0..500.0f64,
    ) {
        let (pos, goal) = (p(x, y), p(gx, gy));
        prop_assume!(pos.distance(goal) > 6.0);
        let mut scan = ScriptedScan::open_water(60.0, 64);
        let pose = Pose::new(pos, heading);
        let (ping, hulls) = scan.ping(0.0, &pose, &[]);
        let mut pilot = pilot(goal);
        let mut outbox = Vec::new();
        let d = pilot.decide(&observe(0.0, pose, 1.5, &ping, &hulls, &[]), &mut outbox);
        let bearing = heading_of(goal - pos);
        prop_assert!(shoal_geom::angle_diff(d.command.heading, bearing).abs() < 1e-9);
        prop_assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
        prop_assert_eq!(d.status, PilotStatus::Underway);
        let f = attractive_force(pos, goal, &ApfParams::default());
        prop_assert!(shoal_geom::angle_diff(heading_of(f), bearing).abs() < 1e-9);
        // It reports its state, like every vehicle.
        let reports = matches!(outbox.as_slice(), [Message { body: MessageBody::Member(_), .. }]);
        prop_assert!(reports);
    }

    /// A point within rho0 pushes straight away from itself; beyond rho0 it does not push.
    #[test]
    fn repulsion_points_away_and_vanishes_outside(
        x in -100.0..100.0f64, y in -100.0..100.0f64,
        bearing in -3.2..3.2f64, inside in 0.05..49.99f64, outside in 50.0..500.0f64,
    ) {
        let params = ApfParams::default();
        prop_assert_eq!(params.influence, 50.0);
        let pos = p(x, y);
        let near = pos + heading_vector(bearing) * inside;
        for f in [
            khatib_repulsion(pos, near, params.k_rep, params.influence),
            obstacle_repulsion(pos, &[near], &params),
        ] {
            prop_assert!(f.dot(pos - near) > 0.0);
            prop_assert!(f.perp_dot(pos - near).abs() <= 1e-9 * f.length() * inside);
        }
        let far = pos + heading_vector(bearing) * outside;
        prop_assert_eq!(khatib_repulsion(pos, far, params.k_rep, params.influence), DVec2::ZERO);
        prop_assert_eq!(obstacle_repulsion(pos, &[far], &params), DVec2::ZERO);
    }
}

#[test]
fn repulsion_does_not_depend_on_point_density() {
    // One obstacle point, or fifty within a fraction of a degree of it, push the same.
    let params = ApfParams::default();
    let one = obstacle_repulsion(DVec2::ZERO, &[p(10.0, 0.0)], &params);
    let many: Vec<_> = (0..50)
        .map(|k| p(10.0 + 0.01 * k as f64, 0.0005 * k as f64))
        .collect();
    let dense = obstacle_repulsion(DVec2::ZERO, &many, &params);
    assert!((one - dense).length() < 1e-12);
}

#[test]
fn an_obstacle_to_port_pushes_the_heading_to_starboard() {
    let obstacle = Obstacle::circle(p(25.0, 6.0), 4.0).expect("circle");
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let pose = Pose::new(p(10.0, 0.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let mut pilot = pilot(p(200.0, 0.0));
    let d = pilot.decide(
        &observe(0.0, pose, 1.5, &ping, &hulls, &[]),
        &mut Vec::new(),
    );
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert!(d.command.heading < -1e-3, "heading {}", d.command.heading);
    assert_eq!(d.command.speed, 1.5);
    assert!(pilot.forces().obstacle.length() > 0.0);
}

#[test]
fn arrives_and_holds() {
    let goal = p(100.0, 0.0);
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let mut drive = Drive::new(Pose::new(p(0.0, 3.0), 1.0));
    let mut pilot = pilot(goal);
    let mut arrived_at = None;
    for k in 0..400 {
        let d = drive.step(&mut pilot, &mut scan, &[]);
        if d.status == PilotStatus::Arrived {
            assert_eq!(d.behavior, BehaviorKind::Hold);
            assert_eq!(d.command.speed, 0.0);
            arrived_at = Some(k);
            break;
        }
        assert_eq!(d.status, PilotStatus::Underway);
    }
    assert!(arrived_at.is_some());
    assert!(drive.pose.position.distance(goal) <= ApfParams::default().arrival_radius);
}

#[test]
fn passes_a_small_obstacle() {
    let goal = p(200.0, 0.0);
    let obstacle = Obstacle::circle(p(80.0, 3.0), 6.0).expect("circle");
    let truth = obstacle.clone();
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let mut drive = Drive::new(Pose::new(p(0.0, 0.0), 0.0));
    let mut pilot = pilot(goal);
    let mut min_distance = f64::INFINITY;
    for _ in 0..1000 {
        let d = drive.step(&mut pilot, &mut scan, &[]);
        min_distance = min_distance.min(truth.distance_to_point(drive.pose.position));
        if d.status == PilotStatus::Arrived {
            break;
        }
        assert_eq!(d.status, PilotStatus::Underway);
    }
    assert!(drive.pose.position.distance(goal) <= 5.0);
    assert!(min_distance > 5.0, "came within {min_distance} m");
}

#[test]
fn a_wide_wall_before_the_goal_is_a_named_local_minimum() {
    // The goal is straight behind a wall much wider than the sonar sees: attraction and
    // repulsion balance in front of it.
    let wall = Obstacle::rect(p(60.0, 0.0), p(2.0, 80.0), 0.0).expect("wall");
    let truth = wall.clone();
    let mut scan = ScriptedScan::new(vec![wall], 60.0, 64);
    let mut drive = Drive::new(Pose::new(p(0.0, 0.0), 0.0));
    let mut pilot = pilot(p(120.0, 0.0));
    let mut stuck_at = None;
    for k in 0..2000 {
        let d = drive.step(&mut pilot, &mut scan, &[]);
        assert!(
            truth.distance_to_point(drive.pose.position) > 0.0,
            "hit the wall"
        );
        if let PilotStatus::Stuck(name) = d.status {
            assert_eq!(name, "apf_local_minimum");
            assert_eq!(d.command.speed, 0.0);
            stuck_at = Some(k);
            break;
        }
    }
    let k = stuck_at.expect("the local minimum is detected");
    // Detected within the progress window (60 s) after the approach, not at once.
    assert!((100..=400).contains(&k), "stuck after {k} decisions");
    // Latched: the next decision says the same and keeps the vehicle stopped.
    let d = drive.step(&mut pilot, &mut scan, &[]);
    assert_eq!(d.status, PilotStatus::Stuck("apf_local_minimum"));
    assert_eq!(d.command.speed, 0.0);
}
