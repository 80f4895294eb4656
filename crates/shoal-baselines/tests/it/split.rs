//! Formation-split.

use shoal_baselines::SplitPilot;
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, BehaviorParams, FollowerPilot, FollowerSetup, LeaderSetup, MemberState, Message,
    MessageBody, ObstacleView, Pilot, PilotStatus,
};
use shoal_formation::{Formation, virtual_target};
use shoal_geom::{Obstacle, Pose, angle_diff, heading_of, heading_vector};
use shoal_planner::{LocalPlanner, PlanRequest, SectorPlanner};

use crate::observe;

const FOLLOWER: FollowerSetup = FollowerSetup {
    id: 1,
    leader: 0,
    slot: 0,
};

fn leader() -> ScriptedLeader {
    ScriptedLeader::new(
        Pose::new(p(0.0, 0.0), 0.0),
        1.5,
        Formation::paper_triangle(),
    )
}

#[test]
fn a_follower_in_open_water_regroups_at_its_slot() {
    let leader = leader();
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(-40.0, 30.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let inbox = [leader.broadcast(0.0)];
    let mut pilot = SplitPilot::follower(FOLLOWER, BehaviorParams::default()).expect("ok");
    let d = pilot.decide(
        &observe(0.0, pose, 1.5, &ping, &hulls, &inbox),
        &mut Vec::new(),
    );
    let slot = Formation::paper_triangle().slots()[0];
    let target = virtual_target(&leader.pose_at(0.0), &slot).position;
    let aim = target + p(10.0, 0.0);
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert!(angle_diff(d.command.heading, heading_of(aim - pose.position)).abs() < 1e-9);
    assert_eq!(d.command.speed, 2.5);
}

#[test]
fn a_follower_avoids_on_its_own_ignoring_the_leader_circle() {
    let leader = leader();
    let obstacle = Obstacle::circle(p(-21.0, 11.5), 3.0).expect("circle");
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let pose = Pose::new(p(-40.0, 10.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let inbox = [leader.broadcast(0.0)];
    let params = BehaviorParams::default();
    let observation = observe(0.0, pose, 1.5, &ping, &hulls, &inbox);
    let mut pilot = SplitPilot::follower(FOLLOWER, params).expect("ok");
    let d = pilot.decide(&observation, &mut Vec::new());
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);

    // The heading is the sector planner's own choice toward the slot (look-ahead) heading...
    let slot = Formation::paper_triangle().slots()[0];
    let leader_pose = leader.pose_at(0.0);
    let aim = virtual_target(&leader_pose, &slot).position + heading_vector(0.0) * 10.0;
    let mut view = ObstacleView::default();
    view.update(&ping, &hulls, &[leader_pose.position], 71.0);
    let mut planner = SectorPlanner::new(params.planner).expect("planner");
    let layout = planner.layout();
    let ranges = view.sector_ranges(&layout, &pose, params.corridor_half_width(), 60.0);
    let choice = planner
        .plan(&PlanRequest {
            heading: pose.heading,
            goal_heading: heading_of(aim - pose.position),
            sector_ranges: ranges,
            safety_distance: params.obstacle_safety,
        })
        .expect("admissible");
    assert!(angle_diff(d.command.heading, choice.heading).abs() < 1e-12);
    assert!(angle_diff(choice.heading, heading_of(aim - pose.position)).abs() > 0.01);
    // ...at the cruise speed, with no circle-intersection target to set it: the proposed
    // follower, in the same situation, speeds up toward its target on the leader's circle.
    assert_eq!(d.command.speed, params.leader_speed);
    let mut proposed = FollowerPilot::new(FOLLOWER, params).expect("ok");
    let c = proposed.decide(&observation, &mut Vec::new());
    assert_eq!(c.behavior, BehaviorKind::AvoidObstacle);
    assert!((c.command.speed - d.command.speed).abs() > 0.1);
}

#[test]
fn a_follower_does_not_close_on_a_vehicle_inside_d_min() {
    let leader = leader();
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(-40.0, 10.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let neighbour = Message {
        from: 2,
        sent_at_s: 0.0,
        body: MessageBody::Member(MemberState {
            pose: Pose::new(p(-33.0, 10.0), 0.0),
            speed: 0.0,
        }),
    };
    let inbox = [leader.broadcast(0.0), neighbour];
    let mut pilot = SplitPilot::follower(FOLLOWER, BehaviorParams::default()).expect("ok");
    let d = pilot.decide(
        &observe(0.0, pose, 1.5, &ping, &hulls, &inbox),
        &mut Vec::new(),
    );
    // 7 m behind it, inside d_min = 10 m: the command does not close on it.
    assert!(
        (heading_vector(d.command.heading) * d.command.speed).x <= 0.0,
        "{:?}",
        d.command
    );
}

#[test]
fn the_leader_goes_straight_in_open_water_and_avoids_near_obstacles() {
    let setup = LeaderSetup {
        id: 0,
        goal: p(300.0, 0.0),
        original: Formation::paper_triangle(),
        narrow: Formation::paper_inline(),
    };
    let params = BehaviorParams::default();
    let mut pilot = SplitPilot::leader(setup, params).expect("ok");
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(0.0, 0.0), 0.2);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let mut outbox = Vec::new();
    let d = pilot.decide(&observe(0.0, pose, 1.5, &ping, &hulls, &[]), &mut outbox);
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(d.command.heading, 0.0);
    assert_eq!(d.command.speed, params.leader_speed);
    assert!(matches!(&outbox[0].body, MessageBody::Leader(b) if b.formation_seq == 0));

    let obstacle = Obstacle::circle(p(25.0, 1.0), 5.0).expect("circle");
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let d = pilot.decide(
        &observe(0.5, pose, 1.5, &ping, &hulls, &[]),
        &mut Vec::new(),
    );
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(d.status, PilotStatus::Underway);
    assert!(d.command.heading.abs() > 0.05);
    assert!(!pilot.sector_terms().is_empty());
}
