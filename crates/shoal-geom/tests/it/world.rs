use proptest::prelude::*;
use shoal_geom::{DVec2, Obstacle, World, heading_vector};

proptest! {
    /// The broad phase is exact: the BVH cast finds what testing every obstacle finds.
    #[test]
    fn bvh_ray_equals_brute_force(
        obstacles in prop::collection::vec(crate::obstacle(60.0), 0..40),
        ox in -70.0..70.0f64, oy in -70.0..70.0f64, heading in -3.2..3.2f64, max in 1.0..120.0f64,
    ) {
        let world = World::new(obstacles);
        let origin = DVec2::new(ox, oy);
        let dir = heading_vector(heading);
        let fast = world.cast_ray(origin, dir, max).map(|(_, r)| r);
        let slow = world.cast_ray_brute_force(origin, dir, max).map(|(_, r)| r);
        match (fast, slow) {
            (None, None) => {}
            (Some(a), Some(b)) => prop_assert!((a - b).abs() < 1e-9, "{a} vs {b}"),
            other => prop_assert!(false, "disagree: {other:?}"),
        }
    }

    #[test]
    fn nearest_equals_brute_force(
        obstacles in prop::collection::vec(crate::obstacle(60.0), 1..30),
        x in -70.0..70.0f64, y in -70.0..70.0f64, max in 1.0..50.0f64,
    ) {
        let world = World::new(obstacles);
        let p = DVec2::new(x, y);
        let brute = world.obstacles().iter().map(|o| o.distance_to_point(p)).fold(f64::INFINITY, f64::min);
        match world.nearest(p, max) {
            Some((_, d)) => prop_assert!((d - brute).abs() < 1e-9),
            None => prop_assert!(brute > max),
        }
        prop_assert_eq!(world.obstacle_at(p).is_some(), brute == 0.0);
    }
}

proptest! {
    /// On a tie (an obstacle listed twice, a point inside two), `nearest` keeps the first of the
    /// nearest in the broad phase's order, as the simulator's cached near-obstacle queries
    /// assume: the same id whichever of the equals would do.
    #[test]
    fn nearest_keeps_the_first_of_equals_in_broad_phase_order(
        obstacles in prop::collection::vec(crate::obstacle(30.0), 1..12),
        x in -40.0..40.0f64, y in -40.0..40.0f64, max in 1.0..50.0f64,
    ) {
        let doubled: Vec<Obstacle> = obstacles.iter().chain(&obstacles).cloned().collect();
        let world = World::new(doubled);
        let p = DVec2::new(x, y);
        let mut visited = Vec::new();
        world.for_each_near(p, max, |id, o| visited.push((id, o.distance_to_point(p))));
        let first_nearest = visited
            .iter()
            .filter(|(_, d)| *d <= max)
            .fold(None, |best: Option<(usize, f64)>, &(id, d)| match best {
                Some((_, b)) if b <= d => best,
                _ => Some((id, d)),
            });
        prop_assert_eq!(world.nearest(p, max), first_nearest);
    }
}

#[test]
fn brute_force_cast_names_the_first_of_equally_near_obstacles() {
    // A cylinder and a box whose near faces are both 8 m ahead, and the cylinder again: the
    // lowest id of the equally near wins.
    let circle = Obstacle::circle(DVec2::new(10.0, 0.0), 2.0).unwrap();
    let square = Obstacle::rect(DVec2::new(9.0, 0.0), DVec2::new(1.0, 1.0), 0.0).unwrap();
    let far = Obstacle::circle(DVec2::new(30.0, 0.0), 2.0).unwrap();
    let cases = [
        (vec![far.clone(), circle.clone(), circle.clone()], 1),
        (vec![square.clone(), circle.clone(), circle.clone()], 0),
        (vec![far, circle.clone(), square, circle], 1),
    ];
    for (obstacles, first) in cases {
        let world = World::new(obstacles);
        assert_eq!(
            world.cast_ray_brute_force(DVec2::ZERO, DVec2::X, 50.0),
            Some((first, 8.0))
        );
    }
}

#[test]
fn empty_world_answers_nothing() {
    let world = World::default();
    assert_eq!(world.cast_ray(DVec2::ZERO, DVec2::X, 10.0), None);
    assert_eq!(world.nearest(DVec2::ZERO, 10.0), None);
    assert_eq!(world.obstacle_at(DVec2::ZERO), None);
    let world = World::new(vec![Obstacle::circle(DVec2::new(5.0, 0.0), 1.0).unwrap()]);
    assert_eq!(
        world
            .cast_ray(DVec2::ZERO, DVec2::X, 10.0)
            .map(|(id, _)| id),
        Some(0)
    );
}
