//! Formation deviation delta (paper §3.2.1).

use std::f64::consts::PI;

use proptest::prelude::*;
use shoal_formation::{Formation, deviation, deviation_among};
use shoal_geom::{DVec2, Pose};

use crate::{assert_close, formations};

/// The vehicles' positions when every follower sits on its virtual target.
fn in_formation(formation: &Formation, leader: &Pose) -> Vec<DVec2> {
    std::iter::once(leader.position)
        .chain(formation.virtual_targets(leader).iter().map(|t| t.position))
        .collect()
}

#[test]
fn deviation_averages_over_the_three_pairs_of_a_triangle() {
    let f = Formation::paper_triangle();
    let leader = Pose::new(DVec2::new(50.0, 0.0), 0.0);
    let mut positions = in_formation(&f, &leader);
    assert_close(deviation(&positions, &f).unwrap(), 0.0, 1e-12);
    // Move the starboard follower 6 m further starboard: pair (0,2) and (1,2) stretch.
    positions[2].y -= 6.0;
    let d02 = (positions[0] - positions[2]).length();
    let d12 = (positions[1] - positions[2]).length();
    let expected = ((d02 - 20.0).abs() + (d12 - 20.0).abs()) / 3.0;
    assert_close(deviation(&positions, &f).unwrap(), expected, 1e-12);
    assert_close(d12, 26.0, 1e-12);
}

#[test]
fn deviation_of_a_single_vehicle_is_zero() {
    let f = Formation::inline(15.0, 0).unwrap();
    assert_eq!(deviation(&[DVec2::new(3.0, 4.0)], &f).unwrap(), 0.0);
}

#[test]
fn deviation_uses_all_pairs_of_five_vehicles() {
    let f = Formation::five_vehicle();
    let leader = Pose::new(DVec2::ZERO, PI / 3.0);
    let mut positions = in_formation(&f, &leader);
    // Pull the leader 1 m forward: every pair with the leader changes, the other six do not.
    positions[0] += leader_forward(&leader);
    let changed: f64 = (1..5)
        .map(|k| ((positions[0] - positions[k]).length() - f.slots()[k - 1].distance).abs())
        .sum();
    assert_close(deviation(&positions, &f).unwrap(), changed / 10.0, 1e-12);
}

#[test]
fn deviation_among_the_vehicles_left_ignores_the_lost_ones() {
    let f = Formation::paper_triangle();
    let leader = Pose::new(DVec2::new(50.0, 0.0), 0.0);
    let mut positions = in_formation(&f, &leader);
    // The leader runs 40 m ahead: only the pair of followers is left, and it is as it should be.
    positions[0].x += 40.0;
    assert!(deviation(&positions, &f).unwrap() > 10.0);
    assert_close(
        deviation_among(&positions, &f, |i| i != 0).unwrap(),
        0.0,
        1e-12,
    );
    // Every vehicle present: the same figure as deviation, to the bit; one vehicle left: 0.
    assert_eq!(
        deviation_among(&positions, &f, |_| true).unwrap(),
        deviation(&positions, &f).unwrap()
    );
    assert_eq!(deviation_among(&positions, &f, |i| i == 2).unwrap(), 0.0);
}

fn leader_forward(leader: &Pose) -> DVec2 {
    leader.world_from_body(DVec2::X) - leader.position
}

fn point() -> impl Strategy<Value = DVec2> {
    (-1000.0..1000.0_f64, -1000.0..1000.0_f64).prop_map(|(x, y)| DVec2::new(x, y))
}

proptest! {
    #[test]
    fn desired_shape_has_zero_deviation_at_any_pose(
        formation in formations(),
        position in point(),
        heading in -PI..PI,
    ) {
        let positions = in_formation(&formation, &Pose::new(position, heading));
        prop_assert!(deviation(&positions, &formation).unwrap() < 1e-9);
    }

    #[test]
    fn deviation_is_nonnegative_and_invariant_to_moving_the_group(
        formation in formations(),
        jitter in prop::collection::vec(point(), 6),
        shift in point(),
        theta in -7.0..7.0_f64,
    ) {
        let positions: Vec<DVec2> = formation
            .shape_in_body()
            .iter()
            .zip(&jitter)
            .map(|(p, j)| *p + *j * 0.05)
            .collect();
        let delta = deviation(&positions, &formation).unwrap();
        prop_assert!(delta >= 0.0);
        let rotation = DVec2::from_angle(theta);
        let moved: Vec<DVec2> = positions.iter().map(|p| rotation.rotate(*p) + shift).collect();
        let moved_delta = deviation(&moved, &formation).unwrap();
        prop_assert!((moved_delta - delta).abs() < 1e-9, "{} vs {}", moved_delta, delta);
    }
}
