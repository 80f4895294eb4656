//! Other vehicles' hulls: capsules of the vehicle's length and radius.

use proptest::prelude::*;
use shoal_geom::{DVec2, Pose, VehicleHull, heading_vector};

/// The capsule's distance from a point, from its definition: the distance to the centre-line
/// segment of half-length `length / 2 - radius` about `pose`, less the radius, at least 0.
fn reference_distance(pose: &Pose, length: f64, radius: f64, p: DVec2) -> f64 {
    let half = (0.5 * length - radius).max(0.0);
    let local = pose.body_from_world(p);
    let on_axis = DVec2::new(local.x.clamp(-half, half), 0.0);
    ((local - on_axis).length() - radius).max(0.0)
}

#[test]
fn a_hull_spans_the_vehicle_length_along_its_heading() {
    let pose = Pose::new(DVec2::new(10.0, -4.0), 0.7);
    let hull = VehicleHull::at(&pose, 1.6, 0.1);
    let ahead = heading_vector(0.7);
    // Centre line from 0.7 m astern to 0.7 m ahead: with the radius, the hull is 1.6 m long.
    assert!((hull.bow - (pose.position + 0.7 * ahead)).length() < 1e-12);
    assert!((hull.stern - (pose.position - 0.7 * ahead)).length() < 1e-12);
    assert_eq!(hull.radius, 0.1);
    // A ray from 10 m ahead, looking back along the axis, meets the bow 9.2 m away.
    let range = hull.cast_ray(pose.position + 10.0 * ahead, -ahead, 50.0);
    assert!((range.unwrap() - 9.2).abs() < 1e-9, "{range:?}");
    assert_eq!(
        hull.cast_ray(pose.position + 10.0 * ahead, ahead, 50.0),
        None
    );
}

#[test]
fn a_hull_shorter_than_its_diameter_is_a_circle() {
    let hull = VehicleHull::at(&Pose::new(DVec2::new(1.0, 2.0), 0.3), 0.1, 0.5);
    assert_eq!(hull.stern, hull.bow);
    assert_eq!(hull.bounding_circle(), (DVec2::new(1.0, 2.0), 0.5));
    assert!((hull.distance_to_point(DVec2::new(4.0, 6.0)) - 4.5).abs() < 1e-12);
}

#[test]
fn distance_to_a_hull_is_measured_from_its_surface() {
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let hull = VehicleHull::at(&pose, 2.0, 0.25);
    // Beside the middle, ahead of the bow, astern of the stern, inside.
    assert!((hull.distance_to_point(DVec2::new(0.3, 3.0)) - 2.75).abs() < 1e-12);
    assert!((hull.distance_to_point(DVec2::new(5.0, 0.0)) - 4.0).abs() < 1e-12);
    assert!((hull.distance_to_point(DVec2::new(-4.75, -3.0)) - 4.75).abs() < 1e-12);
    assert_eq!(hull.distance_to_point(DVec2::new(0.5, 0.1)), 0.0);
}

fn pose() -> impl Strategy<Value = Pose> {
    (-100.0..100.0f64, -100.0..100.0f64, -3.2..3.2f64)
        .prop_map(|(x, y, h)| Pose::new(DVec2::new(x, y), h))
}

proptest! {
    #[test]
    fn distance_is_the_capsules_distance(
        pose in pose(),
        length in 0.0..5.0f64,
        radius in 0.05..1.0f64,
        px in -120.0..120.0f64,
        py in -120.0..120.0f64,
    ) {
        let hull = VehicleHull::at(&pose, length, radius);
        let p = DVec2::new(px, py);
        let d = hull.distance_to_point(p);
        prop_assert!((d - reference_distance(&pose, length, radius, p)).abs() < 1e-9);
        // A ray aimed at the nearest axis point from outside meets the surface at that distance.
        if d > 1e-6 {
            let half = (0.5 * length - radius).max(0.0);
            let local = pose.body_from_world(p);
            let target = pose.world_from_body(DVec2::new(local.x.clamp(-half, half), 0.0));
            let dir = (target - p).normalize();
            let range = hull.cast_ray(p, dir, 1e3).unwrap();
            prop_assert!((range - d).abs() < 1e-6, "{} vs {}", range, d);
        }
    }

    #[test]
    fn bounding_circle_is_tight_and_holds_the_hull(
        pose in pose(),
        length in 0.0..5.0f64,
        radius in 0.05..1.0f64,
        bearing in -3.2..3.2f64,
    ) {
        let hull = VehicleHull::at(&pose, length, radius);
        let (center, r) = hull.bounding_circle();
        prop_assert!((center - pose.position).length() < 1e-9);
        // The bow and stern caps reach the circle: half the length, or the radius if longer.
        prop_assert!((r - (0.5 * length).max(radius)).abs() < 1e-9);
        // The hull lies inside the circle: from 2 r out, a ray toward the centre travels at least
        // r before it meets the surface.
        let far = center + 2.0 * r * heading_vector(bearing);
        let range = hull.cast_ray(far, (center - far).normalize(), 4.0 * r).unwrap();
        prop_assert!(range >= r - 1e-9, "{} < {}", range, r);
    }
}
