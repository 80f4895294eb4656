//! The leader (paper §2.3): behaviour selection a)–b), the enlarged safety distance, formation
//! selection from the gap ahead, the T_recover rule, arrival and the failure outcome.

use shoal_behavior::formation::{Formation, FormationKind};
use shoal_behavior::testing::{ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, LeaderBroadcast, LeaderPilot, LeaderSetup, MessageBody, Pilot, PilotStatus,
};
use shoal_geom::{DVec2, Obstacle, Pose, SonarNoise, heading_of};

use crate::{
    DT, SECTORS, SONAR_RANGE, Tick, assert_sane, leader_to, params, ray_hits_disc, step, tick,
    triangle,
};

/// The single message a leader sent at a tick: its broadcast.
fn broadcast(tick: &Tick) -> &LeaderBroadcast {
    assert_eq!(tick.outbox.len(), 1, "one broadcast per tick");
    assert_eq!(tick.outbox[0].from, 0);
    match &tick.outbox[0].body {
        MessageBody::Leader(b) => b,
        other => panic!("expected a leader broadcast, got {other:?}"),
    }
}

/// Two long rectangles, 30 m long and 10 m thick, from x = 25 to x = 55, leaving a gap of `gap`
/// metres centred on the x axis.
fn gap_world(gap: f64) -> Vec<Obstacle> {
    let offset = gap / 2.0 + 5.0;
    vec![
        Obstacle::rect(p(40.0, offset), p(15.0, 5.0), 0.0).expect("rect"),
        Obstacle::rect(p(40.0, -offset), p(15.0, 5.0), 0.0).expect("rect"),
    ]
}

#[test]
fn open_water_moves_to_goal_at_leader_speed_and_broadcasts_the_formation() {
    let params = params();
    let goal = p(500.0, 200.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.3);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.4, &[], &[]);
    let d = t.decision;
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(d.status, PilotStatus::Underway);
    assert_eq!(d.command.heading, heading_of(goal - pose.position));
    assert_eq!(d.command.speed, params.leader_speed);
    assert_eq!(d.formation, Some(FormationKind::Triangle));
    let b = broadcast(&t);
    assert_eq!(*b.formation, triangle());
    assert_eq!(b.formation_seq, 0);
    assert_eq!(b.pose, pose);
    assert_eq!(b.speed, 1.4, "the broadcast reports the measured speed");
    assert!(!b.arrived);
}

#[test]
fn goal_behind_is_still_move_to_goal_toward_the_bearing() {
    // Rule a): nothing in the fan, so move-to-goal even if the goal is astern.
    let goal = p(-300.0, -10.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let d = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]).decision;
    assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(d.command.heading, heading_of(goal));
}

#[test]
fn obstacle_dead_ahead_within_avoid_range_is_avoided_on_a_sector_heading_at_constant_speed() {
    let params = params();
    let goal = p(300.0, 0.0);
    // Within the avoid range, and far enough that the turn onto the planner's choice keeps
    // the corridor (nearer, the turn check of docs/algorithm.md takes a wider heading).
    let center = p(40.0, 0.0);
    let radius = 5.0;
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(center, radius).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    assert!(t.scan.sees_anything());
    let d = t.decision;
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(d.status, PilotStatus::Underway);
    // Constant speed while avoiding (§2.3).
    assert_eq!(d.command.speed, params.leader_speed);

    let terms = pilot.sector_terms();
    assert_eq!(terms.len(), SECTORS);
    let chosen = terms
        .iter()
        .find(|s| s.heading == d.command.heading)
        .expect("the command is one of the planner's sector headings");
    // The planner used the enlarged safety distance, and the choice is admissible.
    let safety = pilot.safety_distance();
    assert_eq!(
        safety,
        params.obstacle_safety + 2.0 * params.vehicle_spacing
    );
    for s in terms {
        assert_eq!(s.admissible, s.range >= safety, "{s:?}");
    }
    assert!(chosen.admissible);
    // The best admissible score (§1: argmax of alpha Goal_norm - beta Dist_norm).
    let best = terms
        .iter()
        .filter(|s| s.admissible)
        .map(|s| s.score)
        .fold(f64::NEG_INFINITY, f64::max);
    assert_eq!(chosen.score, best);
    // Not toward the obstacle: the ray along the heading misses it with room to spare.
    assert!(!ray_hits_disc(
        pose.position,
        d.command.heading,
        center,
        radius + params.obstacle_safety / 2.0
    ));
}

#[test]
fn obstacle_in_the_fan_but_off_the_goal_heading_keeps_move_to_goal() {
    // Rule b): the fan sees an obstacle 40 deg to port, but the range along the goal heading is
    // the full sonar range, above leader_avoid_range.
    let goal = p(300.0, 0.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(p(30.0, 25.0), 4.0).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    assert!(t.scan.sees_anything(), "the obstacle is in the fan");
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(t.decision.command.heading, 0.0);
    assert_eq!(t.decision.command.speed, params().leader_speed);
}

#[test]
fn obstacle_on_the_goal_heading_beyond_the_threshold_keeps_move_to_goal() {
    // Rule b): on the goal heading, but 55 m away (threshold 45 m).
    let params = params();
    let goal = p(300.0, 0.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(p(72.0, 0.0), 4.0).expect("circle")],
        SONAR_RANGE + 40.0,
        SECTORS,
    );
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    assert!(t.scan.sees_anything());
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(t.decision.command.heading, 0.0);
    // Closer, it is inside the threshold and avoided.
    let pose = Pose::new(p(20.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, DT, pose, 1.5, &[], &[]);
    assert_eq!(t.decision.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(t.decision.command.speed, params.leader_speed);
}

#[test]
fn min_compressible_width_of_the_narrow_water_triangle_is_30_m() {
    let pilot = leader_to(p(300.0, 0.0));
    // d_min = 10, D_min = 10: compressed until the followers are d_min apart, plus D_min a side.
    assert!((pilot.min_compressible_width() - 30.0).abs() < 1e-9);
}

#[test]
fn safety_distance_is_enlarged_in_triangle_and_inline_safety_in_inline() {
    let params = params();
    let mut pilot = leader_to(p(400.0, 0.0));
    assert_eq!(pilot.formation().kind(), FormationKind::Triangle);
    assert_eq!(pilot.safety_distance(), 30.0);
    assert_eq!(
        pilot.safety_distance(),
        params.obstacle_safety + 2.0 * params.vehicle_spacing
    );
    // A 25 m gap ahead makes it switch to inline.
    let mut sonar = ScriptedScan::new(gap_world(25.0), SONAR_RANGE, SECTORS);
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(0.0, 0.0), 0.0),
        1.5,
        &[],
        &[],
    );
    assert_eq!(t.decision.formation, Some(FormationKind::Inline));
    assert_eq!(pilot.safety_distance(), params.inline_safety);
    assert_eq!(pilot.safety_distance(), 10.0);
}

/// The enlarged safety distance is there so the followers beside the leader fit: a leader with
/// none (a lone vehicle, the paper's single-AUV experiments) keeps D_min, and a leader with
/// followers the enlarged one.
#[test]
fn a_leader_without_followers_keeps_the_follower_safety_distance() {
    let params = params();
    let lone = Formation::new(FormationKind::Custom, Vec::new()).expect("no followers");
    let pilot = LeaderPilot::new(
        LeaderSetup {
            id: 0,
            goal: p(400.0, 0.0),
            original: lone.clone(),
            narrow: lone,
        },
        params,
    )
    .expect("valid leader");
    assert_eq!(pilot.safety_distance(), params.obstacle_safety);
    assert_eq!(
        leader_to(p(400.0, 0.0)).safety_distance(),
        params.leader_safety()
    );
}

/// What happened at one tick of a run through a gap.
struct GapTick {
    t: f64,
    sees: bool,
    formation: Option<FormationKind>,
    seq: u32,
    behavior: BehaviorKind,
    pose: Pose,
}

/// Drives a leader from the origin toward (400, 0) through the gap for `duration` seconds.
fn run_through_gap(gap: f64, duration: f64) -> Vec<GapTick> {
    let mut pilot = leader_to(p(400.0, 0.0));
    let mut sonar = ScriptedScan::new(gap_world(gap), SONAR_RANGE, SECTORS);
    let mut pose = Pose::new(p(0.0, 0.0), 0.0);
    let mut speed = 1.5;
    let mut ticks = Vec::new();
    let steps = (duration / DT).round() as usize;
    for k in 0..=steps {
        let t = k as f64 * DT;
        let out = tick(&mut pilot, &mut sonar, t, pose, speed, &[], &[]);
        let seq = broadcast(&out).formation_seq;
        ticks.push(GapTick {
            t,
            sees: out.scan.sees_anything(),
            formation: out.decision.formation,
            seq,
            behavior: out.decision.behavior,
            pose,
        });
        assert_sane(&out.decision.command, &params());
        pose = step(&pose, &out.decision.command, DT);
        speed = out.decision.command.speed;
    }
    ticks
}

#[test]
fn gap_narrower_than_min_compressible_width_commands_inline_then_triangle_after_40_s_clear() {
    let params = params();
    let ticks = run_through_gap(25.0, 120.0);
    // The leader heads through the 25 m gap (< 30 m) and commands inline at once.
    assert!(ticks[0].sees);
    assert_eq!(ticks[0].formation, Some(FormationKind::Inline));
    assert_eq!(ticks[0].seq, 1, "the formation-change counter increments");
    // It really went through the gap: between the rectangles at x = 40, clear of both walls.
    let mid = ticks
        .iter()
        .find(|k| k.pose.position.x >= 40.0)
        .expect("reaches the gap");
    assert!(
        mid.pose.position.y.abs() < 12.5 - 1.0,
        "in the gap: {:?}",
        mid.pose
    );
    // The last tick at which the fan saw the walls.
    let last_seen = ticks
        .iter()
        .rev()
        .find(|k| k.sees)
        .expect("saw the walls")
        .t;
    assert!(last_seen > 20.0, "saw the walls while passing: {last_seen}");
    for k in &ticks {
        let clear_for = k.t - last_seen;
        if clear_for < params.recover_after_s {
            assert_eq!(k.formation, Some(FormationKind::Inline), "t = {}", k.t);
            assert_eq!(k.seq, 1, "t = {}", k.t);
        } else {
            assert_eq!(k.formation, Some(FormationKind::Triangle), "t = {}", k.t);
            assert_eq!(k.seq, 2, "t = {}", k.t);
        }
    }
    let at = |dt: f64| {
        ticks
            .iter()
            .find(|k| (k.t - (last_seen + dt)).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no tick at t_clear + {dt}"))
    };
    assert_eq!(at(39.0).formation, Some(FormationKind::Inline));
    assert_eq!(at(39.5).formation, Some(FormationKind::Inline));
    assert_eq!(at(40.0).formation, Some(FormationKind::Triangle));
}

#[test]
fn gap_wider_than_min_compressible_width_keeps_the_triangle() {
    let ticks = run_through_gap(40.0, 60.0);
    assert!(ticks.iter().any(|k| k.sees));
    let mid = ticks
        .iter()
        .find(|k| k.pose.position.x >= 40.0)
        .expect("reaches the gap");
    assert!(
        mid.pose.position.y.abs() < 20.0 - 1.0,
        "in the gap: {:?}",
        mid.pose
    );
    for k in &ticks {
        assert_eq!(k.formation, Some(FormationKind::Triangle), "t = {}", k.t);
        assert_eq!(k.seq, 0, "t = {}", k.t);
    }
    // The walls are 20 m off the track, outside the 11 m corridor: no avoidance needed.
    assert!(ticks.iter().all(|k| k.behavior == BehaviorKind::MoveToGoal));
}

#[test]
fn arrival_within_the_radius_holds_and_says_so() {
    let params = params();
    let goal = p(100.0, 50.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    // 10 m out: still underway, slowing for the goal.
    let pose = Pose::new(goal - p(10.0, 0.0), 0.2);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    assert_eq!(t.decision.status, PilotStatus::Underway);
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert!(t.decision.command.speed > 0.0 && t.decision.command.speed < params.leader_speed);
    // 3 m out (< arrival_radius 5 m): stop and say so.
    let pose = Pose::new(goal - p(3.0, 0.0), 0.2);
    let t = tick(&mut pilot, &mut sonar, DT, pose, 0.8, &[], &[]);
    assert_eq!(t.decision.behavior, BehaviorKind::Hold);
    assert_eq!(t.decision.status, PilotStatus::Arrived);
    assert_eq!(t.decision.command.speed, 0.0);
    assert_eq!(t.decision.command.heading, pose.heading);
    let b = broadcast(&t);
    assert!(b.arrived);
    assert_eq!(b.speed, 0.0);
}

/// A box of walls 15 m from the origin on every side.
fn boxed_in() -> Vec<Obstacle> {
    vec![
        Obstacle::rect(p(16.0, 0.0), p(1.0, 17.0), 0.0).expect("rect"),
        Obstacle::rect(p(-16.0, 0.0), p(1.0, 17.0), 0.0).expect("rect"),
        Obstacle::rect(p(0.0, 16.0), p(17.0, 1.0), 0.0).expect("rect"),
        Obstacle::rect(p(0.0, -16.0), p(17.0, 1.0), 0.0).expect("rect"),
    ]
}

#[test]
fn boxed_in_reports_no_admissible_heading_without_panicking() {
    let params = params();
    let mut pilot = leader_to(p(300.0, 0.0));
    let mut sonar = ScriptedScan::new(boxed_in(), SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    let d = t.decision;
    assert_eq!(d.status, PilotStatus::NoAdmissibleHeading);
    assert_sane(&d.command, &params);
    let terms = pilot.sector_terms();
    // The box (30 m across) is narrower than any turning circle the vehicle has: 25 m in
    // radius at speed, wider as it slows (`steerage_speed`), so every hard turn would run into
    // a wall. Without brakes it loses speed only to drag, but coasting from 1.5 m/s it stops
    // within about 12 m (`coast_drag`), short of the wall 15 m ahead: it cuts the thrust.
    assert_eq!(d.command.speed, 0.0);
    let most_open = shoal_behavior::most_open(terms, pose.heading);
    let hard = std::f64::consts::FRAC_PI_2;
    assert!(
        [most_open, -hard, hard]
            .iter()
            .any(|&h| (h - d.command.heading).abs() < 1e-12),
        "{}",
        d.command.heading
    );
}

#[test]
fn a_long_wall_close_ahead_is_turned_away_from_with_way_on() {
    // A wall across the whole fan 20 m ahead: less than a turning circle away, but turning
    // hard to one side at speed keeps off it. The vehicle turns well away, and keeps enough
    // speed to turn (slowing would widen its circle; coasting would carry it on to the wall).
    let params = params();
    let mut pilot = leader_to(p(300.0, 0.0));
    let walls = vec![Obstacle::rect(p(21.0, 0.0), p(1.0, 300.0), 0.0).expect("rect")];
    let mut sonar = ScriptedScan::new(walls, SONAR_RANGE, SECTORS);
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(0.0, 0.0), 0.0),
        1.0,
        &[],
        &[],
    );
    let d = t.decision;
    assert_eq!(d.status, PilotStatus::Underway, "{d:?}");
    assert_eq!(d.behavior, BehaviorKind::AvoidObstacle, "{d:?}");
    assert_sane(&d.command, &params);
    assert!(d.command.speed >= params.avoid_min_speed, "{d:?}");
    assert!(d.command.heading.abs() >= 45f64.to_radians(), "{d:?}");
}

#[test]
fn a_follower_report_is_not_an_obstacle_to_the_leader() {
    // A follower reporting its state 20 m ahead of the leader on the goal heading is a vehicle,
    // not an obstacle: move-to-goal, and the fan counts as clear.
    let goal = p(300.0, 0.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let other = Pose::new(
        p(20.0, 20.0 * crate::first_port_sector_bearing().tan()),
        0.0,
    );
    let inbox = [crate::member(1, 0.0, other, 1.5)];
    let t = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(DVec2::ZERO, 0.0),
        1.5,
        &[other],
        &inbox,
    );
    assert!(t.scan.sees_anything(), "the sonar sees the vehicle");
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal);
    assert_eq!(t.decision.command.heading, 0.0);
    assert_eq!(pilot.known_vehicles(), &[other.position]);
}

#[test]
fn narrow_formation_with_another_follower_count_is_refused() {
    let setup = shoal_behavior::LeaderSetup {
        id: 0,
        goal: p(100.0, 0.0),
        original: triangle(),
        narrow: Formation::inline(15.0, 3).expect("inline"),
    };
    assert!(shoal_behavior::LeaderPilot::new(setup, params()).is_err());
}

#[test]
fn open_water_with_a_short_sonar_is_move_to_goal() {
    let params = params();
    let short = 40.0;
    assert!(short < params.leader_avoid_range);
    let goal = p(300.0, 35.0);
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::open_water(short, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let t = tick(&mut pilot, &mut sonar, 0.0, pose, 1.5, &[], &[]);
    assert!(!t.scan.sees_anything());
    assert_eq!(t.decision.behavior, BehaviorKind::MoveToGoal, "rule a)");
    assert_eq!(t.decision.command.heading, heading_of(goal));
}

/// A fence across the route: posts 6 m wide with 4 m between them, first seen 58 m ahead,
/// beyond the avoidance range. The heading to the goal passes between two posts, through a gap
/// no formation can take: that calls for a way round, not for the column. (A wall seen through a noisy sonar breaks into such pieces, and the
/// leader used to switch to inline on the first ping of it.)
#[test]
fn a_gap_too_narrow_for_any_formation_does_not_call_for_the_column() {
    let posts = (-6..=6)
        .map(|k| Obstacle::rect(p(59.0, 5.0 + 10.0 * k as f64), p(1.0, 3.0), 0.0).expect("rect"))
        .collect();
    let mut pilot = leader_to(p(400.0, 0.0));
    let mut sonar = ScriptedScan::new(posts, SONAR_RANGE, SECTORS);
    let mut pose = Pose::new(p(0.0, 0.0), 0.0);
    for k in 0..20 {
        let out = tick(&mut pilot, &mut sonar, k as f64 * DT, pose, 1.5, &[], &[]);
        assert_eq!(
            out.decision.formation,
            Some(FormationKind::Triangle),
            "at t = {}",
            k as f64 * DT
        );
        pose = step(&pose, &out.decision.command, DT);
    }
}

/// Through the 25 m gap with a sonar that reports a false return in one beam of fifty: the
/// false returns in open water beyond are no obstacle in the fan, and the leader goes back to
/// the triangle once the walls are 40 s behind it (it used to stay in the column to the end).
#[test]
fn false_returns_in_open_water_do_not_hold_the_column() {
    let noise = SonarNoise {
        clutter_probability: 0.02,
        ..SonarNoise::default()
    };
    let mut pilot = leader_to(p(600.0, 0.0));
    let mut sonar = ScriptedScan::noisy(gap_world(25.0), SONAR_RANGE, SECTORS, noise, 5);
    let mut pose = Pose::new(p(0.0, 0.0), 0.0);
    let mut speed = 1.5;
    let mut switched = false;
    let mut back_at = None;
    for k in 0..=300 {
        let t = k as f64 * DT;
        let out = tick(&mut pilot, &mut sonar, t, pose, speed, &[], &[]);
        match out.decision.formation {
            Some(FormationKind::Inline) => switched = true,
            Some(FormationKind::Triangle) if switched && back_at.is_none() => back_at = Some(t),
            _ => {}
        }
        pose = step(&pose, &out.decision.command, DT);
        speed = out.decision.command.speed;
    }
    assert!(switched, "the 25 m gap calls for the column");
    // The walls end at x = 55 and leave the 60 m fan about 30 s later: back by t = 120 s.
    let back_at = back_at.expect("back in the triangle");
    assert!(
        back_at <= 120.0,
        "back in the triangle only at t = {back_at}"
    );
}

/// Drives a leader through the 25 m gap toward `goal` with its two followers reporting from
/// their column places (when `column`) or not at all, and returns the formation it commanded at
/// each tick and whether it arrived.
fn column_to_goal(goal: DVec2, column: bool) -> (Vec<Option<FormationKind>>, bool) {
    let mut pilot = leader_to(goal);
    let mut sonar = ScriptedScan::new(gap_world(25.0), SONAR_RANGE, SECTORS);
    let mut pose = Pose::new(p(0.0, 0.0), 0.0);
    let mut speed = 1.5;
    let mut formations = Vec::new();
    let mut arrived = false;
    for k in 0..=400 {
        let t = k as f64 * DT;
        let inbox: Vec<_> = if column {
            Formation::paper_inline()
                .slots()
                .iter()
                .enumerate()
                .map(|(i, slot)| {
                    let place = shoal_behavior::formation::virtual_target(&pose, slot);
                    crate::member(i + 1, t, place, speed)
                })
                .collect()
        } else {
            Vec::new()
        };
        let out = tick(&mut pilot, &mut sonar, t, pose, speed, &[], &inbox);
        formations.push(out.decision.formation);
        arrived |= out.decision.status == PilotStatus::Arrived;
        pose = step(&pose, &out.decision.command, DT);
        speed = out.decision.command.speed;
    }
    (formations, arrived)
}

/// A formed column near the goal arrives as a column: the T_recover rule would switch back to
/// the triangle about 40 s past the gap, within the leader's reform way of a goal at x = 180
/// (a reform begun a few metres before the goal left followers stopped where the leader
/// stopped, pointed at it, with no way forward that keeps d_min). With the goal far off, or
/// with a column that is not formed (no follower in its place), the rule switches back.
#[test]
fn a_formed_column_near_the_goal_arrives_as_a_column() {
    let pilot = leader_to(p(180.0, 0.0));
    assert!((pilot.reform_way() - (25.0 + 2.0 * params().turning_radius)).abs() < 1e-9);
    let (near, arrived) = column_to_goal(p(180.0, 0.0), true);
    assert!(arrived, "the leader reaches the goal");
    assert!(near.contains(&Some(FormationKind::Inline)));
    let first_inline = near
        .iter()
        .position(|f| *f == Some(FormationKind::Inline))
        .expect("inline");
    assert!(
        near[first_inline..]
            .iter()
            .all(|f| *f == Some(FormationKind::Inline)),
        "a formed column near the goal stays a column"
    );
    let (unformed, _) = column_to_goal(p(180.0, 0.0), false);
    assert!(
        unformed.contains(&Some(FormationKind::Inline))
            && unformed.last() == Some(&Some(FormationKind::Triangle)),
        "a column that is not formed recovers the triangle"
    );
    let (far, _) = column_to_goal(p(600.0, 0.0), true);
    assert!(
        far.contains(&Some(FormationKind::Inline))
            && far.last() == Some(&Some(FormationKind::Triangle)),
        "far from the goal the column recovers the triangle"
    );
}
