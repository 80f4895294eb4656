//! The formation potential field.

use shoal_baselines::{ApfFormationPilot, ApfParams};
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, FollowerSetup, LeaderSetup, MemberState, Message, MessageBody, Pilot, PilotStatus,
};
use shoal_formation::{Formation, virtual_target};
use shoal_geom::{DVec2, Obstacle, Pose, angle_diff, heading_of};

use crate::{Drive, observe};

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

fn follower() -> ApfFormationPilot {
    ApfFormationPilot::follower(FOLLOWER, ApfParams::default()).expect("default params")
}

/// The slot of follower 1 and the point 10 m ahead of it it is attracted to.
fn slot_and_aim(leader: &ScriptedLeader, t: f64) -> (DVec2, DVec2) {
    let slot = Formation::paper_triangle().slots()[0];
    let target = virtual_target(&leader.pose_at(t), &slot).position;
    (target, target + p(10.0, 0.0))
}

#[test]
fn a_follower_in_open_water_heads_for_its_slot() {
    let leader = leader();
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(-40.0, 30.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let inbox = [leader.broadcast(0.0)];
    let mut pilot = follower();
    let mut outbox = Vec::new();
    let d = pilot.decide(&observe(0.0, pose, 1.5, &ping, &hulls, &inbox), &mut outbox);
    let (target, aim) = slot_and_aim(&leader, 0.0);
    assert!(angle_diff(d.command.heading, heading_of(aim - pose.position)).abs() < 1e-9);
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(d.status, PilotStatus::Underway);
    // Far behind its slot: as fast as allowed (1.5 + 0.05 x 22.7 m, clamped to 2.5).
    assert!(target.x - pose.position.x > 20.0);
    assert_eq!(d.command.speed, 2.5);
    assert!(matches!(
        outbox.as_slice(),
        [Message {
            from: 1,
            body: MessageBody::Member(_),
            ..
        }]
    ));
}

#[test]
fn a_follower_waits_for_its_leader() {
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(-40.0, 30.0), 0.7);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let d = follower().decide(
        &observe(0.0, pose, 0.0, &ping, &hulls, &[]),
        &mut Vec::new(),
    );
    assert_eq!(d.status, PilotStatus::Waiting);
    assert_eq!(d.command.heading, 0.7);
}

#[test]
fn a_follower_turns_away_from_an_obstacle_ahead() {
    let leader = leader();
    // Slightly to port of the line to the slot: the follower must turn to starboard.
    let obstacle = Obstacle::circle(p(-26.0, 11.5), 3.0).expect("circle");
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let pose = Pose::new(p(-40.0, 10.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let inbox = [leader.broadcast(0.0)];
    let mut pilot = follower();
    let d = pilot.decide(
        &observe(0.0, pose, 1.5, &ping, &hulls, &inbox),
        &mut Vec::new(),
    );
    let (_, aim) = slot_and_aim(&leader, 0.0);
    let to_aim = heading_of(aim - pose.position);
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert!(
        angle_diff(d.command.heading, to_aim) < -0.05,
        "heading {} vs {}",
        d.command.heading,
        to_aim
    );
    assert!(pilot.forces().obstacle.length() > 0.0);
}

#[test]
fn a_follower_is_pushed_away_from_a_close_vehicle() {
    let leader = leader();
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(-40.0, 10.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let neighbour = Message {
        from: 2,
        sent_at_s: 0.0,
        body: MessageBody::Member(MemberState {
            pose: Pose::new(p(-40.0, 2.0), 0.0),
            speed: 0.0,
        }),
    };
    let inbox = [leader.broadcast(0.0), neighbour];
    let mut pilot = follower();
    let d = pilot.decide(
        &observe(0.0, pose, 1.5, &ping, &hulls, &inbox),
        &mut Vec::new(),
    );
    let (_, aim) = slot_and_aim(&leader, 0.0);
    assert!(angle_diff(d.command.heading, heading_of(aim - pose.position)) > 0.05);
    assert!(pilot.forces().vehicle.y > 0.0);
    assert_eq!(pilot.forces().vehicle.x, 0.0);
}

#[test]
fn a_follower_settles_into_its_slot_behind_a_straight_leader() {
    let leader = leader();
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let mut drive = Drive::new(Pose::new(p(-30.0, -25.0), 1.0));
    let mut pilot = follower();
    for _ in 0..600 {
        let inbox = [leader.broadcast(drive.time_s)];
        let d = drive.step(&mut pilot, &mut scan, &inbox);
        assert_eq!(d.status, PilotStatus::Underway);
    }
    let (target, _) = slot_and_aim(&leader, drive.time_s);
    let error = drive.pose.position.distance(target);
    assert!(error < 2.0, "{error} m from the slot");
}

#[test]
fn the_leader_broadcasts_the_formation_and_stops_at_the_goal() {
    let setup = LeaderSetup {
        id: 0,
        goal: p(100.0, 50.0),
        original: Formation::paper_triangle(),
        narrow: Formation::paper_inline(),
    };
    let mut pilot = ApfFormationPilot::leader(setup, ApfParams::default()).expect("ok");
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let (ping, hulls) = scan.ping(0.0, &pose, &[]);
    let mut outbox = Vec::new();
    let d = pilot.decide(&observe(0.0, pose, 1.4, &ping, &hulls, &[]), &mut outbox);
    assert!(angle_diff(d.command.heading, heading_of(p(100.0, 50.0))).abs() < 1e-9);
    assert_eq!(d.command.speed, 1.5);
    assert_eq!(d.formation, Some(shoal_formation::FormationKind::Triangle));
    let [
        Message {
            from: 0,
            body: MessageBody::Leader(b),
            ..
        },
    ] = outbox.as_slice()
    else {
        panic!("expected one leader broadcast, got {outbox:?}");
    };
    assert_eq!(*b.formation, Formation::paper_triangle());
    assert_eq!((b.formation_seq, b.arrived, b.speed), (0, false, 1.4));

    let at_goal = Pose::new(p(98.0, 49.0), 0.3);
    let (ping, hulls) = scan.ping(1.0, &at_goal, &[]);
    outbox.clear();
    let d = pilot.decide(&observe(1.0, at_goal, 0.2, &ping, &hulls, &[]), &mut outbox);
    assert_eq!(
        (d.behavior, d.status),
        (BehaviorKind::Hold, PilotStatus::Arrived)
    );
    assert_eq!(d.command.speed, 0.0);
    assert!(matches!(&outbox[0].body, MessageBody::Leader(b) if b.arrived && b.speed == 0.0));
}
