//! Virtual targets (paper §2.1) and the circle-intersection avoidance target (paper §2.4-2).

use std::f64::consts::PI;

use proptest::prelude::*;
use shoal_formation::{
    AvoidanceTarget, IntersectionRule, Slot, avoidance_target, avoidance_target_with,
    virtual_target,
};
use shoal_geom::{DVec2, Pose, heading_vector};

use crate::{assert_close, formations};

fn target(leader: (f64, f64), follower: (f64, f64), heading: f64, r: f64) -> AvoidanceTarget {
    avoidance_target(leader.into(), follower.into(), heading, r).unwrap()
}

fn whole_line(leader: (f64, f64), follower: (f64, f64), heading: f64, r: f64) -> AvoidanceTarget {
    avoidance_target_with(
        leader.into(),
        follower.into(),
        heading,
        r,
        IntersectionRule::WholeLine,
    )
    .unwrap()
}

#[track_caller]
fn assert_point(p: DVec2, x: f64, y: f64) {
    assert!((p - DVec2::new(x, y)).length() < 1e-9, "{p} != ({x}, {y})");
}

#[test]
fn line_crossing_the_circle_targets_the_nearer_intersection() {
    // Follower outside the circle, heading straight through it.
    let t = target((0.0, 0.0), (-20.0, 0.0), 0.0, 10.0);
    assert_point(t.point, -10.0, 0.0);
    assert_eq!((t.radius, t.on_circle), (10.0, true));
    assert_close(t.along, 10.0, 1e-12);
    assert_eq!(whole_line((0.0, 0.0), (-20.0, 0.0), 0.0, 10.0), t);
}

#[test]
fn follower_inside_the_circle_targets_the_exit_ahead() {
    // Intersections 15 m ahead and 5 m behind: the readings differ.
    let ahead = target((0.0, 0.0), (-5.0, 0.0), 0.0, 10.0);
    assert_point(ahead.point, 10.0, 0.0);
    assert_close(ahead.along, 15.0, 1e-12);
    let literal = whole_line((0.0, 0.0), (-5.0, 0.0), 0.0, 10.0);
    assert_point(literal.point, -10.0, 0.0);
    assert_close(literal.along, -5.0, 1e-12);
    assert!(literal.on_circle);
}

#[test]
fn line_missing_the_circle_targets_the_tangent_point_of_the_grown_circle() {
    let t = target((3.0, 4.0), (-20.0, 19.0), 0.0, 10.0);
    assert_point(t.point, 3.0, 19.0);
    assert_eq!((t.radius, t.on_circle), (15.0, false));
    assert_close(t.along, 23.0, 1e-12);
}

#[test]
fn tangent_line_touches_the_circle() {
    let t = target((0.0, 0.0), (-20.0, 10.0), 0.0, 10.0);
    assert_point(t.point, 0.0, 10.0);
    assert!(t.on_circle);
    assert_eq!(t.radius, 10.0);
}

#[test]
fn whole_line_breaks_a_tie_toward_the_intersection_ahead() {
    // The follower is halfway along the chord (b = 0): both intersections are sqrt(75) m away,
    // one ahead and one behind; the literal reading takes the one ahead, as `Ahead` does.
    let t = whole_line((0.0, 0.0), (0.0, 5.0), 0.0, 10.0);
    assert_point(t.point, 75f64.sqrt(), 5.0);
    assert!(t.on_circle);
    assert_close(t.along, 75f64.sqrt(), 1e-12);
    assert_eq!(t, target((0.0, 0.0), (0.0, 5.0), 0.0, 10.0));
    // A follower on the leader: the circle's point straight ahead.
    let t = whole_line((2.0, 3.0), (2.0, 3.0), 0.0, 10.0);
    assert_point(t.point, 12.0, 3.0);
    assert_eq!(t.along, 10.0);
}

#[test]
fn both_intersections_behind_fall_back_to_the_tangent_point() {
    // Heading away from the circle: intersections at x = ±8.66, both behind (x = 20).
    let t = target((0.0, 0.0), (20.0, 5.0), 0.0, 10.0);
    assert_point(t.point, 0.0, 5.0);
    assert_eq!((t.radius, t.on_circle), (5.0, false));
    assert_close(t.along, -20.0, 1e-12);
    let literal = whole_line((0.0, 0.0), (20.0, 5.0), 0.0, 10.0);
    assert_point(literal.point, 75f64.sqrt(), 5.0);
    assert!(literal.on_circle);
}

#[test]
fn zero_radius_is_the_leader_point_or_the_tangent() {
    let through = target((0.0, 0.0), (-5.0, 0.0), 0.0, 0.0);
    assert_point(through.point, 0.0, 0.0);
    assert!(through.on_circle);
    let past = target((0.0, 0.0), (-5.0, 1.0), 0.0, 0.0);
    assert_point(past.point, 0.0, 1.0);
    assert_eq!(past.radius, 1.0);
}

#[test]
fn heading_pi_points_west() {
    let slot = Slot::new(10.0, PI / 2.0);
    let leader = Pose::new(DVec2::new(1.0, 1.0), PI);
    // Leader heading west, slot to port = south.
    assert_point(virtual_target(&leader, &slot).position, 1.0, -9.0);
}

/// Independent oracle: the line's intersections with the circle from the plain quadratic.
fn intersections(leader: DVec2, follower: DVec2, heading: f64, r: f64) -> Option<(f64, f64)> {
    let u = heading_vector(heading);
    let w = follower - leader;
    let b = 2.0 * w.dot(u);
    let c = w.length_squared() - r * r;
    let disc = b * b - 4.0 * c;
    (disc >= 0.0).then(|| {
        let s = disc.sqrt();
        ((-b - s) / 2.0, (-b + s) / 2.0)
    })
}

fn point() -> impl Strategy<Value = DVec2> {
    (-500.0..500.0_f64, -500.0..500.0_f64).prop_map(|(x, y)| DVec2::new(x, y))
}

fn rule() -> impl Strategy<Value = IntersectionRule> {
    prop_oneof![
        Just(IntersectionRule::Ahead),
        Just(IntersectionRule::WholeLine)
    ]
}

proptest! {
    #[test]
    fn avoidance_target_is_on_the_line_and_on_its_circle(
        leader in point(),
        follower in point(),
        heading in -7.0..7.0_f64,
        radius in 0.0..300.0_f64,
        rule in rule(),
    ) {
        let t = avoidance_target_with(leader, follower, heading, radius, rule).unwrap();
        let u = heading_vector(heading);
        let w = follower - leader;
        let line_distance = w.perp_dot(u).abs();
        // Always on the decision line, `along` metres from the follower.
        prop_assert!((t.point - follower).perp_dot(u).abs() < 1e-9);
        prop_assert!(((t.point - follower).dot(u) - t.along).abs() < 1e-9);
        // Always on the circle of the radius it reports.
        prop_assert!(((t.point - leader).length() - t.radius).abs() < 1e-9);
        if t.on_circle {
            prop_assert_eq!(t.radius, radius);
            prop_assert!(line_distance <= radius);
        } else {
            // The perpendicular foot: the grown (or fallback) radius is the line's distance.
            prop_assert!(((t.point - leader).dot(u)).abs() < 1e-9);
            prop_assert!((t.radius - line_distance).abs() < 1e-9);
        }
        if line_distance > radius {
            prop_assert!(!t.on_circle);
            prop_assert!(t.radius >= radius);
        }
    }

    #[test]
    fn nearer_intersection_is_never_farther_than_the_other(
        leader in point(),
        follower in point(),
        heading in -7.0..7.0_f64,
        radius in 1.0..300.0_f64,
    ) {
        let Some((t1, t2)) = intersections(leader, follower, heading, radius) else {
            let t = avoidance_target(leader, follower, heading, radius).unwrap();
            prop_assert!(!t.on_circle);
            return Ok(());
        };
        prop_assume!((t2 - t1) > 1e-6); // not grazing: the two solvers may disagree on tangency
        let literal = avoidance_target_with(
            leader, follower, heading, radius, IntersectionRule::WholeLine,
        ).unwrap();
        prop_assert!(literal.on_circle);
        prop_assert!(literal.along.abs() <= t1.abs().min(t2.abs()) + 1e-9);

        let ahead = avoidance_target(leader, follower, heading, radius).unwrap();
        if t2 < 0.0 {
            prop_assert!(!ahead.on_circle, "both behind: tangent fallback");
        } else {
            prop_assert!(ahead.on_circle);
            prop_assert!(ahead.along >= -1e-9);
            let nearest_ahead = if t1 >= 0.0 { t1 } else { t2 };
            prop_assert!((ahead.along - nearest_ahead).abs() < 1e-6);
        }
    }

    #[test]
    fn virtual_targets_rotate_rigidly_with_the_leader_heading(
        formation in formations(),
        position in point(),
        heading in -PI..PI,
        theta in -7.0..7.0_f64,
    ) {
        let leader = Pose::new(position, heading);
        let turned = Pose::new(position, heading + theta);
        let rotation = DVec2::from_angle(theta);
        for slot in formation.slots() {
            let before = virtual_target(&leader, slot);
            let after = virtual_target(&turned, slot);
            let expected = position + rotation.rotate(before.position - position);
            prop_assert!((after.position - expected).length() < 1e-9);
            prop_assert_eq!(after.heading, turned.heading);
            prop_assert!((slot.distance - (before.position - position).length()).abs() < 1e-9);
        }
    }

    #[test]
    fn virtual_targets_translate_with_the_leader(
        formation in formations(),
        position in point(),
        shift in point(),
        heading in -PI..PI,
    ) {
        let a = formation.virtual_targets(&Pose::new(position, heading));
        let b = formation.virtual_targets(&Pose::new(position + shift, heading));
        for (a, b) in a.iter().zip(&b) {
            prop_assert!((b.position - a.position - shift).length() < 1e-9);
            prop_assert_eq!(a.heading, b.heading);
        }
    }
}
