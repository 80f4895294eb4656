//! The paper's formation presets and the shape accessors.

use std::f64::consts::PI;

use shoal_formation::{
    Formation, FormationKind, INLINE_SPACING, PairDistance, Slot, TRIANGLE_ANGLE, TRIANGLE_DISTANCE,
};
use shoal_geom::{DVec2, Pose, deg};

use crate::assert_close;

#[test]
fn paper_triangle_puts_followers_behind_beside_20_m_apart_laterally() {
    let f = Formation::paper_triangle();
    assert_eq!(f.kind(), FormationKind::Triangle);
    assert_eq!(f.vehicle_count(), 3);
    assert_eq!(f.follower_count(), 2);
    assert_eq!(TRIANGLE_DISTANCE, 20.0);
    assert_close(TRIANGLE_ANGLE, deg(150.0), 1e-15);
    let shape = f.shape_in_body();
    assert_eq!(shape[0], DVec2::ZERO);
    let (port, starboard) = (shape[1], shape[2]);
    assert_close(port.x, -20.0 * 3f64.sqrt() / 2.0, 1e-12);
    assert_close(starboard.x, port.x, 1e-12);
    assert_close(port.y, 10.0, 1e-12);
    assert_close(starboard.y, -10.0, 1e-12);
    assert_close(port.y - starboard.y, 20.0, 1e-12);
}

#[test]
fn paper_triangle_equals_the_general_triangle_constructor() {
    assert_eq!(
        Formation::triangle(20.0, deg(150.0)).unwrap(),
        Formation::paper_triangle()
    );
    assert_eq!(Formation::default(), Formation::paper_triangle());
}

#[test]
fn paper_triangle_is_equilateral_with_20_m_sides() {
    let pairs = Formation::paper_triangle().desired_distances();
    let ids: Vec<_> = pairs.iter().map(|p| (p.first, p.second)).collect();
    assert_eq!(ids, [(0, 1), (0, 2), (1, 2)]);
    for p in pairs {
        assert_close(p.distance, 20.0, 1e-12);
    }
}

#[test]
fn inline_is_a_column_behind_the_leader() {
    let f = Formation::inline(15.0, 3).unwrap();
    assert_eq!(f.kind(), FormationKind::Inline);
    assert_eq!(f.vehicle_count(), 4);
    for (k, slot) in f.slots().iter().enumerate() {
        assert_eq!(*slot, Slot::new(15.0 * (k + 1) as f64, PI));
    }
    let shape = f.shape_in_body();
    for (k, p) in shape.iter().enumerate() {
        assert_close(p.x, -15.0 * k as f64, 1e-12);
        assert_close(p.y, 0.0, 1e-12);
    }
    assert_eq!(
        Formation::paper_inline(),
        Formation::inline(INLINE_SPACING, 2).unwrap()
    );
}

#[test]
fn inline_desired_distances_are_multiples_of_the_spacing() {
    let got: Vec<_> = Formation::paper_inline()
        .desired_distances()
        .into_iter()
        .map(
            |PairDistance {
                 first,
                 second,
                 distance,
             }| (first, second, distance.round()),
        )
        .collect();
    assert_eq!(got, [(0, 1, 15.0), (0, 2, 30.0), (1, 2, 15.0)]);
}

#[test]
fn inline_with_no_followers_is_a_single_vehicle() {
    let f = Formation::inline(15.0, 0).unwrap();
    assert_eq!(f.vehicle_count(), 1);
    assert!(f.desired_distances().is_empty());
    let empty = Formation::new(FormationKind::Custom, vec![]).unwrap();
    assert_eq!(empty.vehicle_count(), 1);
    assert_eq!(empty.lateral_extent(), 0.0);
}

#[test]
fn five_vehicle_is_a_symmetric_wedge() {
    let f = Formation::five_vehicle();
    assert_eq!(f.kind(), FormationKind::Wedge);
    assert_eq!(f.vehicle_count(), 5);
    let shape = f.shape_in_body();
    assert_close(shape[1].y, -shape[2].y, 1e-12);
    assert_close(shape[3].y, -shape[4].y, 1e-12);
    assert_close(shape[3].y, 2.0 * shape[1].y, 1e-12);
    assert_close(f.lateral_extent(), 40.0, 1e-12);
    assert_eq!(f.desired_distances().len(), 10);
}

#[test]
fn formations_compare_by_kind_and_shape() {
    let triangle = Formation::paper_triangle();
    let inline = Formation::paper_inline();
    assert_ne!(triangle, inline);
    assert_eq!(inline.kind(), FormationKind::Inline);
    // Angles are wrapped on the way in, so the same shape written differently is equal.
    let a = Formation::new(FormationKind::Custom, vec![Slot::new(10.0, 3.0 * PI)]).unwrap();
    let b = Formation::new(FormationKind::Custom, vec![Slot::new(10.0, -PI)]).unwrap();
    assert_eq!(a, b);
    assert_eq!(a.slots()[0].angle, PI);
}

#[test]
fn virtual_targets_follow_the_papers_formula() {
    let leader = Pose::new(DVec2::new(100.0, -40.0), deg(90.0));
    let f = Formation::paper_triangle();
    let targets = f.virtual_targets(&leader);
    // Heading north: behind is south, port is west.
    assert_close(targets[0].position.x, 100.0 - 10.0, 1e-9);
    assert_close(targets[0].position.y, -40.0 - 17.320508075688775, 1e-9);
    assert_close(targets[1].position.x, 100.0 + 10.0, 1e-9);
    for (target, body) in targets.iter().zip(&f.shape_in_body()[1..]) {
        assert_eq!(target.heading, leader.heading);
        assert_close(
            (target.position - leader.world_from_body(*body)).length(),
            0.0,
            1e-9,
        );
    }
}
