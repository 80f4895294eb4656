//! Followers (paper §2.4): the four behaviours, the selection steps a)–d), the formation-change
//! mode, keeping apart from the other vehicles and telling the leader from an obstacle.

use std::f64::consts::{FRAC_PI_2, PI};
use std::sync::Arc;

use shoal_behavior::formation::{Formation, FormationKind, Slot, avoidance_target, virtual_target};
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, Command, LeaderBroadcast, Message, MessageBody, Pilot, PilotStatus,
};
use shoal_geom::{DVec2, Obstacle, Pose, angle_diff, heading_of, heading_vector};

use crate::{
    DT, SECTORS, SONAR_RANGE, assert_sane, follower, follower_in_slot, member, params,
    ray_hits_disc, step, tick, triangle,
};

/// The leader of the single-tick scenarios: at (100, 0), heading east at 1.5 m/s.
fn leader_east(formation: Formation) -> ScriptedLeader {
    ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 1.5, formation)
}

/// Follower 1's virtual target (slot 0) for the scripted leader at time `t`.
fn slot_target(leader: &ScriptedLeader, t: f64) -> DVec2 {
    virtual_target(&leader.pose_at(t), &leader.formation.slots()[0]).position
}

fn velocity(command: &Command) -> DVec2 {
    heading_vector(command.heading) * command.speed
}

#[test]
fn behind_its_slot_in_open_water_it_moves_to_goal_faster_than_the_leader() {
    let params = params();
    let leader = leader_east(triangle());
    let target = slot_target(&leader, 0.0);
    let pose = Pose::new(p(65.0, 12.0), 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    let d = t.decision;
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(d.status, PilotStatus::Underway);
    assert_eq!(d.formation, Some(FormationKind::Triangle));
    // Toward the slot: the aim point one look-ahead past the slot along the leader's heading, so
    // the heading lies between the bearing to the slot and the leader's heading.
    let aim = target + heading_vector(0.0) * params.lookahead;
    assert!((d.command.heading - heading_of(aim - pose.position)).abs() < 1e-12);
    let to_slot = heading_of(target - pose.position);
    assert!(to_slot > 0.0);
    assert!(
        d.command.heading > 0.0 && d.command.heading < to_slot,
        "{} not in (0, {to_slot})",
        d.command.heading
    );
    // Catching up: faster than the leader, never above max speed.
    assert!(d.command.speed > params.leader_speed, "{:?}", d.command);
    assert!(d.command.speed <= params.max_speed);
    let along = (target - pose.position).x;
    assert!((d.command.speed - (1.5 + params.speed_gain * along)).abs() < 1e-12);
    // It reports its own state to the others.
    assert_eq!(t.outbox.len(), 1);
    assert!(matches!(t.outbox[0].body, MessageBody::Member(s) if s.pose == pose));
}

#[test]
fn far_behind_its_slot_the_speed_is_capped_at_max_speed() {
    let params = params();
    let leader = leader_east(triangle());
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(-100.0, 10.0), 0.0),
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(t.decision.command.speed, params.max_speed);
}

#[test]
fn target_jumping_behind_after_a_sharp_leader_turn_keeps_heading_and_slows() {
    let params = params();
    // The follower sat at its slot while the leader headed east; the leader has turned 60 deg to
    // port, so the port follower (inside the turn) finds its slot behind it.
    let old_slot = slot_target(&leader_east(triangle()), 0.0);
    let leader = ScriptedLeader::new(
        Pose::new(p(100.0, 0.0), 60f64.to_radians()),
        1.5,
        triangle(),
    );
    let pose = Pose::new(old_slot, 0.0);
    let target = slot_target(&leader, 0.0);
    assert!((target - pose.position).dot(heading_vector(leader.start.heading)) < 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    )
    .decision;
    assert_eq!(d.behavior, BehaviorKind::Keep);
    assert_eq!(d.command.heading, pose.heading, "keeping holds the heading");
    // cos(psi_vg - psi) rho_vg < 0 here: clamped to the floor, never reverse.
    assert_eq!(d.command.speed, params.min_speed);
    assert!(d.command.speed >= 0.0);
}

#[test]
fn ahead_of_its_slot_it_keeps_with_the_projected_speed() {
    let params = params();
    let leader = leader_east(triangle());
    let target = slot_target(&leader, 0.0);
    // Slot 1 m behind and 2 m to port; the follower heads 60 deg off the leader's heading.
    let heading = 60f64.to_radians();
    let pose = Pose::new(target + p(1.0, -2.0), heading);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    )
    .decision;
    assert_eq!(d.behavior, BehaviorKind::Keep);
    assert_eq!(d.command.heading, heading);
    // V_keep speed: cos(psi_vg - psi) rho_vg (paper §2.4-3), here inside [min, max].
    let to_target = target - pose.position;
    let expected = (heading_of(to_target) - heading).cos() * to_target.length();
    assert!(expected > params.min_speed && expected < params.max_speed);
    assert!(
        (d.command.speed - expected).abs() < 1e-12,
        "{:?}",
        d.command
    );
}

#[test]
fn slot_behind_and_obstacle_on_the_current_heading_avoids_toward_the_current_heading() {
    // Rule d): the slot is behind, but an obstacle lies 17 m ahead on the current heading: avoid,
    // with the current heading as the planner's goal heading.
    let params = params();
    let leader = leader_east(triangle());
    let pose = Pose::new(p(90.0, 15.0), 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(p(110.0, 15.0), 3.0).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    let d = t.decision;
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(d.status, PilotStatus::Underway);
    assert!(d.command.speed >= params.avoid_min_speed);
    let terms = pilot.sector_terms();
    assert!(terms.iter().any(|s| s.heading == d.command.heading));
    // The goal term peaks around the current heading (0), not toward the slot astern.
    let width = 130f64.to_radians() / SECTORS as f64;
    for s in terms {
        if s.heading.abs() < width {
            assert!(s.goal > 180.0 - width.to_degrees(), "{s:?}");
        }
    }
    assert!(!ray_hits_disc(
        pose.position,
        d.command.heading,
        p(110.0, 15.0),
        3.0
    ));
}

#[test]
fn avoiding_on_the_way_to_the_slot_aims_at_the_leader_circle() {
    let params = params();
    let leader = leader_east(triangle());
    let l = leader.formation.slots()[0].distance;
    let obstacle = p(75.0, 17.0);
    let pose = Pose::new(p(50.0, 15.0), 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(obstacle, 3.0).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    let d = t.decision;
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(d.status, PilotStatus::Underway);
    // The commanded heading is the planner's chosen sector: admissible with the follower's D_min,
    // the best admissible score.
    let terms = pilot.sector_terms();
    let chosen = terms
        .iter()
        .find(|s| s.heading == d.command.heading)
        .expect("a sector heading");
    assert!(chosen.admissible && chosen.range >= params.obstacle_safety);
    let best = terms
        .iter()
        .filter(|s| s.admissible)
        .map(|s| s.score)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(chosen.score, best);
    assert!(!ray_hits_disc(
        pose.position,
        d.command.heading,
        obstacle,
        3.0
    ));
    // The target along that heading is on the circle of radius l_i about the leader: the
    // follower changes only its angle about the leader, not its distance (§2.4-2, Fig. 5).
    let leader_at = leader.pose_at(0.0).position;
    let target =
        avoidance_target(leader_at, pose.position, d.command.heading, l).expect("finite inputs");
    assert!(target.on_circle, "{target:?}");
    assert!(target.along > 0.0, "ahead of the follower: {target:?}");
    assert!(((target.point - leader_at).length() - l).abs() < 1e-9);
    // Steering needs way on.
    assert!(d.command.speed >= params.avoid_min_speed && d.command.speed <= params.max_speed);
}

/// A leader broadcast at `t` from `pose`, written by hand (for paths the scripted leader cannot
/// fly).
fn broadcast_at(
    t: f64,
    pose: Pose,
    formation: &Arc<Formation>,
    seq: u32,
    arrived: bool,
) -> Message {
    Message {
        from: 0,
        sent_at_s: t,
        body: MessageBody::Leader(LeaderBroadcast {
            pose,
            speed: if arrived { 0.0 } else { 1.5 },
            course: pose.heading,
            formation: formation.clone(),
            formation_seq: seq,
            arrived,
        }),
    }
}

#[test]
fn established_in_inline_it_follows_the_leaders_trajectory_points() {
    // The leader flew north for 20 s, then turned east; the column's follower, 15 m behind, is
    // still on the northbound leg and established at its slot.
    let inline = Arc::new(Formation::paper_inline());
    let path = |t: f64| {
        if t <= 20.0 {
            Pose::new(p(0.0, -30.0 + 1.5 * t), FRAC_PI_2)
        } else {
            Pose::new(p(1.5 * (t - 20.0), 0.0), 0.0)
        }
    };
    let inbox: Vec<Message> = (0..=30)
        .map(|k| broadcast_at(k as f64, path(k as f64), &inline, 0, false))
        .collect();
    let now = 30.0;
    let leader = path(now);
    let slot = virtual_target(&leader, &inline.slots()[0]).position;
    let pose = Pose::new(p(0.0, -3.0), FRAC_PI_2);
    assert!(slot.distance(pose.position) < params().established_tolerance);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let t = tick(&mut pilot, &mut sonar, now, pose, 1.5, &[leader], &inbox);
    let d = t.decision;
    assert!(pilot.established());
    assert_eq!(d.behavior, BehaviorKind::Follow);
    assert_eq!(d.formation, Some(FormationKind::Inline));
    assert_sane(&d.command, &params());
    // The heading points at one of the leader's trajectory points, one that is ahead of the
    // follower along the path (past the corner, not back down the leg it came from).
    let points: Vec<DVec2> = (0..=30).map(|k| path(k as f64).position).collect();
    let aim = points
        .iter()
        .find(|q| (heading_of(**q - pose.position) - d.command.heading).abs() < 1e-12)
        .unwrap_or_else(|| {
            panic!(
                "heading {} points at no trajectory point",
                d.command.heading
            )
        });
    assert!(
        aim.y >= 0.0 && aim.x > 0.0,
        "aim {aim:?} is past the corner"
    );
    assert!(aim.distance(pose.position) >= params().lookahead - 1.5);
}

#[test]
fn after_a_formation_change_it_reforms_until_established_then_follows() {
    let params = params();
    let mut leader = leader_east(triangle());
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let mut pose = Pose::new(slot_target(&leader, 0.0), 0.0);
    let mut speed = 1.5;
    let mut behaviors = Vec::new();
    let change_at = 5.0;
    let mut established_at = None;
    for k in 0..=240 {
        let t = k as f64 * DT;
        if t == change_at {
            leader.command(Formation::paper_inline());
        }
        let out = tick(
            &mut pilot,
            &mut sonar,
            t,
            pose,
            speed,
            &[leader.pose_at(t)],
            &[leader.broadcast(t)],
        );
        let d = out.decision;
        assert_sane(&d.command, &params);
        let rho = slot_target(&leader, t).distance(pose.position);
        if t < change_at {
            assert_ne!(d.behavior, BehaviorKind::Reform, "t = {t}");
            assert_eq!(d.formation, Some(FormationKind::Triangle));
        } else if established_at.is_none() {
            assert_eq!(d.formation, Some(FormationKind::Inline));
            if rho <= params.established_tolerance {
                established_at = Some(t);
                assert_eq!(d.behavior, BehaviorKind::Follow, "t = {t}: established");
                assert!(pilot.established());
            } else {
                assert_eq!(d.behavior, BehaviorKind::Reform, "t = {t}, rho = {rho}");
                assert!(!pilot.established());
            }
        } else {
            assert_eq!(d.behavior, BehaviorKind::Follow, "t = {t}");
        }
        behaviors.push(d.behavior);
        pose = step(&pose, &d.command, DT);
        speed = d.command.speed;
    }
    let established_at = established_at.expect("the inline formation is established");
    assert!(established_at > change_at && established_at < change_at + 60.0);
}

#[test]
fn after_a_formation_change_with_an_obstacle_in_the_way_it_does_not_reform_blindly() {
    // §2.4: move-to-goal straight to the new slot only "if no obstacles exist between the
    // current position and the target point".
    let mut leader = leader_east(triangle());
    let start = slot_target(&leader, 0.0);
    leader.command(Formation::paper_inline());
    let new_slot = slot_target(&leader, 0.0);
    let mid = (start + new_slot) / 2.0;
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(mid, 1.5).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let mut pilot = follower();
    let pose = Pose::new(start, -0.6);
    let mut first = leader.clone();
    first.formation = Arc::new(triangle());
    first.formation_seq = 0;
    let _ = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[first.pose_at(0.0)],
        &[first.broadcast(0.0)],
    );
    let t = tick(
        &mut pilot,
        &mut sonar,
        DT,
        pose,
        1.5,
        &[leader.pose_at(DT)],
        &[leader.broadcast(DT)],
    );
    assert!(t.scan.sees_anything(), "the obstacle is in the fan");
    assert_eq!(t.decision.formation, Some(FormationKind::Inline));
    assert_eq!(t.decision.behavior, BehaviorKind::AvoidObstacle);
}

#[test]
fn without_a_leader_message_it_waits() {
    let params = params();
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(10.0, 5.0), 1.0);
    let other = Pose::new(p(30.0, 5.0), 0.0);
    // Nothing at all, a member report only, a "leader" broadcast from a vehicle that is not our
    // leader: still waiting.
    let stranger = ScriptedLeader {
        id: 7,
        ..leader_east(triangle())
    };
    for inbox in [
        vec![],
        vec![member(2, 0.0, other, 1.0)],
        vec![stranger.broadcast(0.0)],
    ] {
        let d = tick(&mut pilot, &mut sonar, 0.0, pose, 0.0, &[other], &inbox).decision;
        assert_eq!(d.status, PilotStatus::Waiting);
        assert_eq!(d.formation, None);
        assert_sane(&d.command, &params);
        assert_eq!(d.command.heading, pose.heading);
    }
}

#[test]
fn a_slot_the_formation_does_not_have_waits() {
    let leader = leader_east(triangle());
    let mut pilot = follower_in_slot(3, 2);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(60.0, 0.0), 0.0),
        1.0,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    )
    .decision;
    assert_eq!(d.status, PilotStatus::Waiting);
    assert_sane(&d.command, &params());
}

#[test]
fn at_its_slot_with_the_leader_arrived_it_holds() {
    let formation = Arc::new(triangle());
    let leader = Pose::new(p(100.0, 0.0), 0.0);
    let slot = virtual_target(&leader, &formation.slots()[0]).position;
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(slot + p(2.0, 1.0), 0.1);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        0.5,
        &[leader],
        &[broadcast_at(0.0, leader, &formation, 0, true)],
    )
    .decision;
    assert_eq!(d.behavior, BehaviorKind::Hold);
    assert_eq!(d.status, PilotStatus::Arrived);
    assert_eq!(d.command.speed, 0.0);
}

#[test]
fn another_vehicle_inside_d_min_ahead_is_not_closed_on() {
    let params = params();
    let leader = leader_east(triangle());
    let pose = Pose::new(p(50.0, 15.0), 0.0);
    // 7 m ahead, on the way to the slot: inside d_min = 10 m.
    let other = Pose::new(p(57.0, 15.0), 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0), other],
        &[leader.broadcast(0.0), member(2, 0.0, other, 0.0)],
    )
    .decision;
    assert_sane(&d.command, &params);
    let toward = other.position - pose.position;
    assert!(
        velocity(&d.command).dot(toward) <= 0.0,
        "closes on the vehicle: {:?}",
        d.command
    );
    // The known vehicle's sonar return is not an obstacle.
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
}

#[test]
fn a_slower_vehicle_ahead_is_not_closed_on_within_d_min() {
    let params = params();
    let leader = leader_east(triangle());
    // The follower is far behind its slot, so it wants to go fast; another vehicle crawls east
    // 15 m ahead of it, right on its track.
    let mut pose = Pose::new(p(30.0, 10.0), 0.0);
    let mut speed = 1.5;
    let mut other = Pose::new(p(45.0, 10.0), 0.0);
    let other_speed = 0.8;
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let mut closest = f64::INFINITY;
    let mut first = None;
    for k in 0..120 {
        let t = k as f64 * DT;
        closest = closest.min(pose.position.distance(other.position));
        let d = tick(
            &mut pilot,
            &mut sonar,
            t,
            pose,
            speed,
            &[leader.pose_at(t), other],
            &[leader.broadcast(t), member(2, t, other, other_speed)],
        )
        .decision;
        assert_sane(&d.command, &params);
        first.get_or_insert(d.command);
        pose = step(&pose, &d.command, DT);
        speed = d.command.speed;
        other.position.x += other_speed * DT;
    }
    assert!(
        closest >= params.vehicle_spacing,
        "came within {closest} m of the vehicle ahead (d_min {} m)",
        params.vehicle_spacing
    );
    // Without the other vehicle it would have gone faster than the first command did.
    let mut alone = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let start = Pose::new(p(30.0, 10.0), 0.0);
    let free = tick(
        &mut alone,
        &mut sonar,
        0.0,
        start,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    )
    .decision;
    let first = first.expect("ticked");
    assert!(
        velocity(&free.command).x > velocity(&first).x,
        "free {free:?} vs {first:?}"
    );
}

/// Runs two followers from `starts` for 80 s; their slots are on the far side of each other, so
/// their tracks cross. With `pilots` false they fly straight at their aim points instead (the
/// control). Returns the smallest distance between them and each one's final distance to its
/// slot.
fn crossing_run(pilots: bool, starts: [DVec2; 2]) -> (f64, [f64; 2]) {
    let params = params();
    let leader = leader_east(triangle());
    let mut poses = starts.map(|s| Pose::new(s, 0.0));
    let mut speeds = [1.5, 1.5];
    let mut pilots_ = [follower_in_slot(1, 0), follower_in_slot(2, 1)];
    let mut sonars = [
        ScriptedScan::open_water(SONAR_RANGE, SECTORS),
        ScriptedScan::open_water(SONAR_RANGE, SECTORS),
    ];
    let slot = |i: usize, t: f64| {
        virtual_target(&leader.pose_at(t), &leader.formation.slots()[i]).position
    };
    let mut min_distance = f64::INFINITY;
    let steps = 160;
    for k in 0..steps {
        let t = k as f64 * DT;
        min_distance = min_distance.min(poses[0].position.distance(poses[1].position));
        let mut commands = [Command {
            speed: 0.0,
            heading: 0.0,
        }; 2];
        for (i, command) in commands.iter_mut().enumerate() {
            let j = 1 - i;
            *command = if pilots {
                let out = tick(
                    &mut pilots_[i],
                    &mut sonars[i],
                    t,
                    poses[i],
                    speeds[i],
                    &[leader.pose_at(t), poses[j]],
                    &[leader.broadcast(t), member(j + 1, t, poses[j], speeds[j])],
                );
                assert_sane(&out.decision.command, &params);
                out.decision.command
            } else {
                let dir = heading_vector(leader.pose_at(t).heading);
                let aim = slot(i, t) + dir * params.lookahead;
                let along = (slot(i, t) - poses[i].position).dot(dir);
                Command {
                    speed: (1.5 + params.speed_gain * along)
                        .clamp(params.min_speed, params.max_speed),
                    heading: heading_of(aim - poses[i].position),
                }
            };
        }
        for i in 0..2 {
            poses[i] = step(&poses[i], &commands[i], DT);
            speeds[i] = commands[i].speed;
        }
    }
    let end = steps as f64 * DT;
    min_distance = min_distance.min(poses[0].position.distance(poses[1].position));
    (
        min_distance,
        [0, 1].map(|i| slot(i, end).distance(poses[i].position)),
    )
}

#[test]
fn converging_followers_keep_d_min_apart() {
    let params = params();
    let d_min = params.vehicle_spacing;
    // Follower 1 (slot 0, port) starts 12 m to starboard, follower 2 (slot 1, starboard) 12 m to
    // port: their tracks to the slots cross.
    for starts in [
        [p(52.0, -12.0), p(48.0, 12.0)],
        [p(50.0, -12.0), p(50.0, 12.0)],
    ] {
        // The control flies straight at the aim points and nearly collides.
        let (control, _) = crossing_run(false, starts);
        assert!(
            control < 0.4 * d_min,
            "{starts:?}: no real conflict ({control} m)"
        );
        let (closest, _) = crossing_run(true, starts);
        assert!(
            closest >= d_min,
            "{starts:?}: followers came within {closest} m (d_min {d_min} m)"
        );
    }
    // And they get past each other to their slots.
    let (_, remaining) = crossing_run(true, [p(52.0, -12.0), p(48.0, 12.0)]);
    for r in remaining {
        assert!(
            r < params.established_tolerance,
            "{r} m from the slot after 80 s"
        );
    }
}

#[test]
fn mirror_symmetric_crossing_followers_do_not_deadlock() {
    let params = params();
    let (_, remaining) = crossing_run(true, [p(50.0, -12.0), p(50.0, 12.0)]);
    for r in remaining {
        assert!(
            r < params.established_tolerance,
            "{r} m from the slot after 80 s"
        );
    }
}

/// A formation whose single slot is 30 m straight behind the leader (a custom shape, so the
/// follower never switches to following, and far enough astern that closing up to it never
/// comes near d_min).
fn close_astern() -> Formation {
    Formation::new(FormationKind::Custom, vec![Slot::new(30.0, PI)]).expect("valid")
}

#[test]
fn the_leaders_own_sonar_return_ahead_does_not_trigger_avoidance() {
    let params = params();
    // 38 m astern of the leader, the slot 8 m ahead: the leader is in the fan, on the beam along
    // the first sector heading to port of dead ahead (a 0.2 m wide hull seen end-on must lie on a
    // beam to be seen).
    let pose = Pose::new(p(62.0, 0.0), 0.0);
    let lateral = 38.0 * crate::first_port_sector_bearing().tan();
    let leader = ScriptedLeader::new(Pose::new(p(100.0, lateral), 0.0), 1.5, close_astern());
    let slot = slot_target(&leader, 0.0);
    let aim = slot + p(params.lookahead, 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    assert!(t.scan.sees_anything(), "the sonar sees the leader");
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert!((t.decision.command.heading - heading_of(aim - pose.position)).abs() < 1e-12);
    assert_eq!(pilot.known_vehicles()[0], leader.pose_at(0.0).position);

    // Control: an obstacle (not a vehicle) 15 m ahead on the same line is avoided.
    let mut pilot = follower();
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(p(77.0, lateral * 15.0 / 38.0), 0.8).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    assert_eq!(t.decision.behavior, BehaviorKind::AvoidObstacle);
}

#[test]
fn boxed_in_follower_reports_no_admissible_heading() {
    let params = params();
    let leader = ScriptedLeader::new(Pose::new(p(200.0, 0.0), 0.0), 1.5, triangle());
    let walls = vec![
        Obstacle::rect(p(16.0, 0.0), p(1.0, 17.0), 0.0).expect("rect"),
        Obstacle::rect(p(0.0, 16.0), p(17.0, 1.0), 0.0).expect("rect"),
        Obstacle::rect(p(0.0, -16.0), p(17.0, 1.0), 0.0).expect("rect"),
    ];
    let mut pilot = follower();
    let mut sonar = ScriptedScan::new(walls, SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let d = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    )
    .decision;
    assert_eq!(d.status, PilotStatus::NoAdmissibleHeading);
    assert_sane(&d.command, &params);
    assert!(
        pilot
            .sector_terms()
            .iter()
            .any(|s| s.heading == d.command.heading)
    );
    assert!(angle_diff(d.command.heading, pose.heading).abs() <= 65f64.to_radians());
}

/// A leader that has arrived coasts on (no brakes): its slots stay where it arrived, but the
/// vehicle is where it now is. Known at its arrival pose, a leader 6 m on was no known vehicle:
/// its sonar return entered the follower's obstacle picture and the follower, just astern,
/// held at rest "avoiding" it to the end of the run (five vehicles parking at a goal).
#[test]
fn an_arrived_leader_that_coasts_on_is_known_where_it_is() {
    let leader = ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 0.0, close_astern());
    let arrived = |t: f64, x: f64| {
        let mut m = leader.broadcast(t);
        if let MessageBody::Leader(b) = &mut m.body {
            b.pose = Pose::new(p(x, 0.0), 0.0);
            b.arrived = true;
        }
        m
    };
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(60.0, 0.0), 0.0);
    tick(
        &mut pilot,
        &mut sonar,
        0.0,
        pose,
        0.0,
        &[],
        &[arrived(0.0, 100.0)],
    );
    tick(
        &mut pilot,
        &mut sonar,
        10.0,
        pose,
        0.0,
        &[],
        &[arrived(10.0, 106.0)],
    );
    let known = pilot.known_vehicles()[0];
    assert!(
        known.distance(p(106.0, 0.0)) < 0.5,
        "the leader is known at {known:?}"
    );
}

/// A column arrives in the order its members are in when the leader arrives: follower 1 was
/// behind follower 2 when the column was commanded (so it took the second place), but follower 2
/// has fallen far behind since; at the leader's arrival follower 1, at the first place, holds
/// there (before, it kept the second place and would have had to pass follower 2, stopped, to
/// reach it).
#[test]
fn a_column_arrives_in_the_order_it_is_in_when_the_leader_arrives() {
    let inline = Arc::new(Formation::paper_inline());
    let leader = Pose::new(p(100.0, 0.0), 0.0);
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let behind = Pose::new(p(70.0, 0.0), 0.0);
    let ahead = Pose::new(p(85.0, 0.0), 0.0);
    let triangle = Arc::new(triangle());
    tick(
        &mut pilot,
        &mut sonar,
        0.0,
        behind,
        1.5,
        &[leader, ahead],
        &[broadcast_at(0.0, leader, &triangle, 0, false)],
    );
    // The column is commanded with follower 2 ahead.
    tick(
        &mut pilot,
        &mut sonar,
        0.5,
        behind,
        1.5,
        &[leader, ahead],
        &[
            member(2, 0.5, ahead, 1.5),
            broadcast_at(0.5, leader, &inline, 1, false),
        ],
    );
    let first_place = virtual_target(&leader, &inline.slots()[0]).position;
    let at_first = Pose::new(first_place + p(0.5, 0.0), 0.0);
    let fallen_back = Pose::new(p(40.0, 0.0), 0.0);
    let d = tick(
        &mut pilot,
        &mut sonar,
        1.0,
        at_first,
        0.5,
        &[leader, fallen_back],
        &[
            broadcast_at(1.0, leader, &inline, 1, true),
            member(2, 1.0, fallen_back, 1.5),
        ],
    )
    .decision;
    assert_eq!(d.status, PilotStatus::Arrived, "{d:?}");
    assert_eq!(d.command.speed, 0.0);
}

/// A column follower that has passed its place when the leader arrives (it was catching up)
/// does not follow the track on toward the stopped leader: it comes back to its place like any
/// slot at rest.
#[test]
fn a_column_follower_past_its_place_at_the_leaders_arrival_does_not_press_on() {
    let inline = Arc::new(Formation::paper_inline());
    let mut pilot = follower();
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    // Established in the column behind a leader sailing east.
    let mut inbox = Vec::new();
    for k in 0..=20 {
        let t = f64::from(k);
        let leader = Pose::new(p(70.0 + 1.5 * t, 0.0), 0.0);
        inbox.push(broadcast_at(t, leader, &inline, 0, false));
        let place = virtual_target(&leader, &inline.slots()[0]).position;
        let d = tick(
            &mut pilot,
            &mut sonar,
            t,
            Pose::new(place, 0.0),
            1.5,
            &[leader],
            &inbox,
        )
        .decision;
        if k == 20 {
            assert_eq!(d.behavior, BehaviorKind::Follow);
        }
    }
    assert!(pilot.established());
    // The leader stops at x = 100; the follower is 6.5 m past its place (85, 0), beyond the
    // arrival radius, 8.5 m astern of the leader, at 1 m/s.
    let leader = Pose::new(p(100.0, 0.0), 0.0);
    inbox.push(broadcast_at(21.0, leader, &inline, 0, true));
    let pose = Pose::new(p(91.5, 0.0), 0.0);
    let d = tick(&mut pilot, &mut sonar, 21.0, pose, 1.0, &[leader], &inbox).decision;
    assert_ne!(d.behavior, BehaviorKind::Follow, "{d:?}");
    assert_ne!(d.status, PilotStatus::Arrived);
    assert!(
        d.command.speed == 0.0 || d.command.heading.cos() < 0.0,
        "never on toward the stopped leader: {d:?}"
    );
}
