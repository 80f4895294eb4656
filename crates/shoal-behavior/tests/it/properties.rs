//! Properties over random scenes: the pilots never panic and always command something the
//! autopilot can fly; with nothing in sight the leader heads exactly at its goal.

use std::f64::consts::PI;

use proptest::prelude::*;
use proptest::test_runner::RngSeed;

use shoal_behavior::formation::Formation;
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{BehaviorKind, Pilot};
use shoal_geom::{DVec2, Obstacle, Pose, heading_of};

use crate::{
    DT, SECTORS, SONAR_RANGE, assert_sane, follower_in_slot, leader_to, member, params, step, tick,
    triangle,
};

/// An obstacle described relative to a vehicle: circle or rotated rectangle.
#[derive(Debug, Clone)]
struct Shape {
    rect: bool,
    dx: f64,
    dy: f64,
    a: f64,
    b: f64,
    rotation: f64,
}

impl Shape {
    fn place(&self, around: DVec2) -> Obstacle {
        let center = around + p(self.dx, self.dy);
        if self.rect {
            Obstacle::rect(center, p(self.a, self.b), self.rotation).expect("rect")
        } else {
            Obstacle::circle(center, self.a).expect("circle")
        }
    }
}

fn shape() -> impl Strategy<Value = Shape> {
    (
        any::<bool>(),
        -80.0..80.0f64,
        -80.0..80.0f64,
        0.5..15.0f64,
        0.5..15.0f64,
        -PI..PI,
    )
        .prop_map(|(rect, dx, dy, a, b, rotation)| Shape {
            rect,
            dx,
            dy,
            a,
            b,
            rotation,
        })
}

fn pose() -> impl Strategy<Value = Pose> {
    (-500.0..500.0f64, -500.0..500.0f64, -PI..=PI).prop_map(|(x, y, h)| Pose::new(p(x, y), h))
}

/// How far a vehicle can travel before the last ping of a four-tick run, m.
const RUN_TRAVEL: f64 = 3.0 * DT * 2.5 + 0.5;

fn clear_of(obstacles: &[Obstacle], point: DVec2, margin: f64) -> bool {
    obstacles
        .iter()
        .all(|o| o.distance_to_point(point) > margin)
}

fn formation(choice: u8) -> Formation {
    match choice % 3 {
        0 => triangle(),
        1 => Formation::paper_inline(),
        _ => Formation::paper_triangle(),
    }
}

proptest! {
    // Small and seeded: the same 64 cases on every run (failures found are kept in
    // proptest-regressions and replayed first).
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: RngSeed::Fixed(0x5_40A1),
        ..ProptestConfig::default()
    })]

    #[test]
    fn the_leader_always_commands_a_flyable_finite_command(
        start in pose(),
        goal in (-400.0..400.0f64, -400.0..400.0f64),
        speed in 0.0..3.0f64,
        shapes in prop::collection::vec(shape(), 0..6),
    ) {
        let params = params();
        let goal = start.position + p(goal.0, goal.1);
        let obstacles: Vec<Obstacle> = shapes.iter().map(|s| s.place(start.position)).collect();
        // A ping from inside an obstacle panics in perception (see
        // `a_ping_from_inside_an_obstacle_does_not_panic`): start clear of every obstacle by more
        // than the vehicle can travel in the run.
        prop_assume!(clear_of(&obstacles, start.position, RUN_TRAVEL));
        let mut sonar = ScriptedScan::new(obstacles, SONAR_RANGE, SECTORS);
        let mut pilot = leader_to(goal);
        let mut pose = start;
        for k in 0..4 {
            let t = k as f64 * DT;
            let out = tick(&mut pilot, &mut sonar, t, pose, speed, &[], &[]);
            assert_sane(&out.decision.command, &params);
            prop_assert!(out.decision.formation.is_some());
            prop_assert_eq!(out.outbox.len(), 1);
            pose = step(&pose, &out.decision.command, DT);
        }
    }

    #[test]
    fn a_follower_always_commands_a_flyable_finite_command(
        leader_start in pose(),
        offset in (-80.0..80.0f64, -80.0..80.0f64),
        heading in -PI..=PI,
        speed in 0.0..3.0f64,
        leader_speed in 0.0..2.5f64,
        shapes in prop::collection::vec(shape(), 0..6),
        others in prop::collection::vec((-30.0..30.0f64, -30.0..30.0f64, -PI..PI), 0..3),
        formations in (any::<u8>(), any::<u8>()),
        slot in 0usize..2,
        change in any::<bool>(),
    ) {
        let params = params();
        let start = Pose::new(leader_start.position + p(offset.0, offset.1), heading);
        let obstacles: Vec<Obstacle> = shapes.iter().map(|s| s.place(start.position)).collect();
        prop_assume!(clear_of(&obstacles, start.position, RUN_TRAVEL));
        let mut sonar = ScriptedScan::new(obstacles, SONAR_RANGE, SECTORS);
        let mut leader = ScriptedLeader::new(leader_start, leader_speed, formation(formations.0));
        let mut pilot = follower_in_slot(slot + 1, slot);
        let others: Vec<Pose> = others
            .iter()
            .map(|(x, y, h)| Pose::new(start.position + p(*x, *y), *h))
            .collect();
        // Likewise clear of the other vehicles' hulls (the leader moves too).
        prop_assume!(leader_start.position.distance(start.position) > 2.0 * RUN_TRAVEL + 2.0);
        prop_assume!(others.iter().all(|o| o.position.distance(start.position) > RUN_TRAVEL + 1.0));
        let mut pose = start;
        for k in 0..4 {
            let t = k as f64 * DT;
            if change && k == 2 {
                leader.command(formation(formations.1));
            }
            let mut inbox = vec![leader.broadcast(t)];
            inbox.extend(
                others
                    .iter()
                    .enumerate()
                    .map(|(i, o)| member(i + 3, t, *o, 1.0)),
            );
            let mut vehicles = vec![leader.pose_at(t)];
            vehicles.extend(others.iter().copied());
            let out = tick(&mut pilot, &mut sonar, t, pose, speed, &vehicles, &inbox);
            assert_sane(&out.decision.command, &params);
            prop_assert!(out.decision.formation.is_some());
            pose = step(&pose, &out.decision.command, DT);
        }
    }

    #[test]
    fn in_open_water_the_leader_heads_exactly_at_the_goal(
        start in pose(),
        goal in (-400.0..400.0f64, -400.0..400.0f64),
        speed in 0.0..3.0f64,
    ) {
        let params = params();
        let goal = start.position + p(goal.0, goal.1);
        prop_assume!(goal.distance(start.position) > params.arrival_radius);
        let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
        let mut pilot = leader_to(goal);
        let d = tick(&mut pilot, &mut sonar, 0.0, start, speed, &[], &[]).decision;
        prop_assert_eq!(d.behavior, BehaviorKind::MoveToGoal);
        prop_assert_eq!(d.command.heading, heading_of(goal - start.position));
        prop_assert!(pilot.sector_terms().iter().all(|s| s.score == 0.0));
    }
}

#[test]
fn a_ping_from_inside_an_obstacle_does_not_panic() {
    // A vehicle that has collided (the simulator counts collisions and runs on) must still get a
    // scan and a decision.
    let params = params();
    let mut sonar = ScriptedScan::new(
        vec![Obstacle::circle(p(0.0, 0.0), 0.5).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    );
    let mut pilot = leader_to(p(100.0, 0.0));
    let out = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(0.0, 0.0), 0.0),
        1.5,
        &[],
        &[],
    );
    assert_sane(&out.decision.command, &params);
}

#[test]
fn a_follower_on_top_of_its_leader_does_not_panic() {
    let params = params();
    let leader = ScriptedLeader::new(Pose::new(p(0.0, 0.0), 0.0), 1.5, triangle());
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let mut pilot = follower_in_slot(1, 0);
    let out = tick(
        &mut pilot,
        &mut sonar,
        0.0,
        Pose::new(p(0.0, 0.0), 0.0),
        1.5,
        &[leader.pose_at(0.0)],
        &[leader.broadcast(0.0)],
    );
    assert_sane(&out.decision.command, &params);
}

#[test]
fn coincident_returns_make_a_point_hull() {
    let hull = shoal_geom::Hull::from_points(&[p(1.0, 2.0); 3]).expect("finite points");
    assert_eq!(hull.vertices(), &[p(1.0, 2.0)]);
}

/// A neighbour relative to the vehicle: offset, heading, speed, and whether it keeps its course.
fn neighbour_strategy() -> impl Strategy<Value = shoal_behavior::Neighbour> {
    (
        -60.0..60.0f64,
        -60.0..60.0f64,
        -PI..PI,
        0.0..2.5f64,
        any::<bool>(),
    )
        .prop_map(|(dx, dy, heading, speed, keeps_course)| {
            let pose = Pose::new(p(dx, dy), heading);
            if keeps_course {
                shoal_behavior::Neighbour::keeping_course(&pose, speed)
            } else {
                shoal_behavior::Neighbour::moving(&pose, speed)
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, rng_seed: RngSeed::Fixed(7), ..ProptestConfig::default() })]

    /// Keeping apart always returns something the autopilot can fly, leaves a command that keeps
    /// d_min alone, and never makes the predicted violation worse than the desired command's
    /// (when nobody is inside d_min already, where getting out may first cost depth).
    #[test]
    fn keeping_apart_is_sane_and_never_worse(
        neighbours in proptest::collection::vec(neighbour_strategy(), 0..5),
        heading in -PI..PI,
        desired_heading in -PI..PI,
        desired_speed in 0.5..2.5f64,
        speed in 0.0..2.5f64,
        wall in proptest::option::of((-40.0..40.0f64, -40.0..40.0f64)),
    ) {
        let params = params();
        let limits = params.separation_limits(params.min_speed);
        let pose = Pose::new(p(0.0, 0.0), heading);
        let desired = shoal_behavior::Command { speed: desired_speed, heading: desired_heading };
        let obstacles: Vec<DVec2> = wall
            .map(|(x, y)| (0..20).map(|i| p(x + i as f64, y)).collect())
            .unwrap_or_default();
        let out = shoal_behavior::keep_apart(&pose, speed, desired, None, &neighbours, &obstacles, &limits);
        assert_sane(&out, &params);
        let before = shoal_behavior::predicted_violation(&pose, speed, desired, &neighbours, &limits);
        let after = shoal_behavior::predicted_violation(&pose, speed, out, &neighbours, &limits);
        if before == 0.0 {
            prop_assert_eq!(out, desired);
        }
        let inside = neighbours.iter().any(|n| n.position.length() < limits.spacing);
        if !inside {
            prop_assert!(after <= before, "{after} > {before}: {out:?}");
        }
        if neighbours.is_empty() {
            prop_assert_eq!(out, desired);
        }
    }
}
