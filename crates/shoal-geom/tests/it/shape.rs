use proptest::prelude::*;
use shoal_geom::{DVec2, Obstacle, ObstacleShape, ShapeError};

#[test]
fn bad_shapes_are_refused_with_the_field() {
    assert_eq!(
        Obstacle::circle(DVec2::ZERO, -1.0).unwrap_err(),
        ShapeError::NonPositive {
            field: "radius",
            value: -1.0
        }
    );
    assert!(matches!(
        Obstacle::circle(DVec2::new(f64::NAN, 0.0), 1.0),
        Err(ShapeError::NonFinite {
            field: "center.x",
            ..
        })
    ));
    assert!(matches!(
        Obstacle::rect(DVec2::ZERO, DVec2::new(1.0, 0.0), 0.0),
        Err(ShapeError::NonPositive {
            field: "half_extents.y",
            ..
        })
    ));
    assert_eq!(
        Obstacle::polygon(&[DVec2::ZERO, DVec2::X]).unwrap_err(),
        ShapeError::TooFewVertices { count: 2 }
    );
    assert_eq!(
        Obstacle::polygon(&[DVec2::ZERO, DVec2::X, DVec2::new(2.0, 0.0)]).unwrap_err(),
        ShapeError::ZeroArea
    );
    // A bow tie crosses itself.
    let bow_tie = [
        DVec2::ZERO,
        DVec2::new(4.0, 2.0),
        DVec2::new(4.0, 0.0),
        DVec2::new(0.0, 3.0),
    ];
    assert!(matches!(
        Obstacle::polygon(&bow_tie),
        Err(ShapeError::SelfIntersecting { .. })
    ));
    // A symmetric one encloses no net area, but what is wrong with it is the crossing (it was
    // reported as having collinear vertices).
    let symmetric = [
        DVec2::ZERO,
        DVec2::new(10.0, 10.0),
        DVec2::new(10.0, 0.0),
        DVec2::new(0.0, 10.0),
    ];
    assert_eq!(
        Obstacle::polygon(&symmetric).unwrap_err(),
        ShapeError::SelfIntersecting {
            first: 0,
            second: 2
        }
    );
    // Four points on a line are still collinear.
    let line = [0.0, 1.0, 2.0, 3.0].map(|x| DVec2::new(x, 0.0));
    assert_eq!(Obstacle::polygon(&line).unwrap_err(), ShapeError::ZeroArea);
}

#[test]
fn outlines_that_touch_themselves_are_refused() {
    // A vertex lying on a non-adjacent edge (the outline pinched to a point on it), in the four
    // orientations of the axes: the touching is found whichever coordinates it shows in.
    let pinched = [(0.0, 0.0), (6.0, 0.0), (6.0, 4.0), (3.0, 0.0), (0.0, 4.0)];
    for (swap, sx, sy) in [
        (false, 1.0, 1.0),
        (true, 1.0, 1.0),
        (false, -1.0, 1.0),
        (true, 1.0, -1.0),
    ] {
        let outline: Vec<DVec2> = pinched
            .iter()
            .map(|&(x, y)| {
                let (x, y) = if swap { (y, x) } else { (x, y) };
                DVec2::new(sx * x, sy * y)
            })
            .collect();
        assert!(
            matches!(
                Obstacle::polygon(&outline),
                Err(ShapeError::SelfIntersecting { .. })
            ),
            "{outline:?} accepted"
        );
    }
    // Two vertices at one place (a figure of eight meeting at a point).
    let eight = [
        DVec2::new(0.0, 0.0),
        DVec2::new(4.0, 0.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(4.0, 4.0),
        DVec2::new(0.0, 4.0),
        DVec2::new(2.0, 2.0),
    ];
    assert!(matches!(
        Obstacle::polygon(&eight),
        Err(ShapeError::SelfIntersecting { .. })
    ));
}

proptest! {
    /// Four points around a circle joined out of order (a bow tie, or a quadrilateral with one
    /// corner pulled across) cross themselves, however the outline is started and whichever way
    /// it runs: the crossing is found whatever the signs of its orientation tests.
    #[test]
    fn crossed_outlines_are_refused_in_every_orientation(
        center in (-50.0..50.0f64, -50.0..50.0f64).prop_map(|(x, y)| DVec2::new(x, y)),
        angles in prop::collection::vec(0.0..std::f64::consts::TAU, 4),
        radius in 1.0..30.0f64,
        start in 0usize..4,
        reverse in any::<bool>(),
    ) {
        let mut angles = angles;
        angles.sort_by(f64::total_cmp);
        prop_assume!(angles.windows(2).all(|w| w[1] - w[0] > 0.05));
        prop_assume!(angles[0] + std::f64::consts::TAU - angles[3] > 0.05);
        let on_circle: Vec<DVec2> =
            angles.iter().map(|a| center + DVec2::from_angle(*a) * radius).collect();
        // Convex order 0, 1, 2, 3; crossed order 0, 2, 1, 3.
        let mut crossed = vec![on_circle[0], on_circle[2], on_circle[1], on_circle[3]];
        crossed.rotate_left(start);
        if reverse {
            crossed.reverse();
        }
        prop_assert!(
            matches!(Obstacle::polygon(&crossed), Err(ShapeError::SelfIntersecting { .. })),
            "{:?} accepted", crossed
        );
        let mut convex = on_circle.clone();
        convex.rotate_left(start);
        if reverse {
            convex.reverse();
        }
        prop_assert!(Obstacle::polygon(&convex).is_ok());
    }
}

#[test]
fn clockwise_polygons_are_stored_counter_clockwise() {
    let cw = [
        DVec2::ZERO,
        DVec2::new(0.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 0.0),
    ];
    let o = Obstacle::polygon(&cw).unwrap();
    let ObstacleShape::Polygon { vertices } = o.shape() else {
        panic!("not a polygon")
    };
    let area2: f64 = (0..4)
        .map(|i| vertices[i].perp_dot(vertices[(i + 1) % 4]))
        .sum();
    assert!(area2 > 0.0);
}

#[test]
fn concave_polygon_inside_and_rays() {
    // A "U": the notch between x = 1 and x = 2 is outside.
    let u = [
        DVec2::new(0.0, 0.0),
        DVec2::new(3.0, 0.0),
        DVec2::new(3.0, 3.0),
        DVec2::new(2.0, 3.0),
        DVec2::new(2.0, 1.0),
        DVec2::new(1.0, 1.0),
        DVec2::new(1.0, 3.0),
        DVec2::new(0.0, 3.0),
    ];
    let o = Obstacle::polygon(&u).unwrap();
    assert!(o.contains(DVec2::new(0.5, 2.0)));
    assert!(!o.contains(DVec2::new(1.5, 2.0)));
    assert!((o.distance_to_point(DVec2::new(1.5, 2.0)) - 0.5).abs() < 1e-12);
    // Down into the notch from above: hits the notch floor at y = 1.
    let r = o
        .cast_ray(DVec2::new(1.5, 5.0), DVec2::new(0.0, -1.0), 10.0)
        .unwrap();
    assert!((r - 4.0).abs() < 1e-12);
    // From inside: solid.
    assert_eq!(o.cast_ray(DVec2::new(0.5, 0.5), DVec2::X, 10.0), Some(0.0));
}

proptest! {
    #[test]
    fn distance_is_zero_exactly_inside(o in crate::obstacle(10.0), x in -20.0..20.0f64, y in -20.0..20.0f64) {
        let p = DVec2::new(x, y);
        let d = o.distance_to_point(p);
        prop_assert!(d >= 0.0);
        if o.contains(p) { prop_assert_eq!(d, 0.0); } else { prop_assert!(d > 0.0); }
    }

    /// Several points at once get each point's own distance, to the bit, for every kind of
    /// obstacle, inside and out.
    #[test]
    fn distances_to_points_are_each_points_distance(
        o in crate::obstacle(10.0),
        pts in prop::array::uniform3((-20.0..20.0f64, -20.0..20.0f64)),
    ) {
        let points = pts.map(|(x, y)| DVec2::new(x, y));
        let each = points.map(|p| o.distance_to_point(p).to_bits());
        prop_assert_eq!(o.distances_to_points(&points).map(f64::to_bits), each);
    }

    #[test]
    fn bounding_circle_contains_the_outline(o in crate::obstacle(10.0)) {
        let (c, r) = o.bounding_circle();
        for v in o.outline(32) {
            prop_assert!(v.distance(c) <= r + 1e-9);
        }
        let (lo, hi) = o.bounds();
        for v in o.outline(32) {
            prop_assert!(v.x >= lo.x - 1e-9 && v.y >= lo.y - 1e-9 && v.x <= hi.x + 1e-9 && v.y <= hi.y + 1e-9);
        }
    }

    /// The sonar's prepared cast is parry's shape cast to the last bit, for every kind of obstacle,
    /// from outside and from inside (range 0), with any limit.
    #[test]
    fn prepared_rays_equal_the_shape_cast(
        o in crate::obstacle(10.0),
        origins in prop::collection::vec((-20.0..20.0f64, -20.0..20.0f64), 1..6),
        headings in prop::collection::vec(-3.2..3.2f64, 1..24),
        max_range in 0.0..40.0f64,
    ) {
        for (x, y) in origins {
            let origin = DVec2::new(x, y);
            let rays = o.rays_from(origin);
            for &h in &headings {
                let dir = DVec2::from_angle(h);
                let expected = o.cast_ray(origin, dir, max_range);
                prop_assert_eq!(rays.cast(dir, max_range), expected);
                if o.contains(origin) {
                    prop_assert_eq!(expected, Some(0.0));
                }
            }
        }
    }

    /// Boxes, to the bit (sign of a zero range included): axis-aligned and turned, with rays
    /// parallel to a face (a zero direction component, of either sign) and origins on faces and
    /// corners, where parry's slab test takes its other branches.
    #[test]
    fn prepared_rays_equal_the_shape_cast_on_boxes(
        cx in -10.0..10.0f64, cy in -10.0..10.0f64, hx in 0.5..8.0f64, hy in 0.5..8.0f64,
        rotation in prop::sample::select(vec![0.0, 0.3, -1.2, std::f64::consts::FRAC_PI_2]),
        sx in prop::sample::select(vec![-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]),
        sy in prop::sample::select(vec![-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]),
        h in -3.2..3.2f64,
        max_range in prop_oneof![0.0..40.0f64, Just(f64::NAN), Just(f64::INFINITY)],
    ) {
        let center = DVec2::new(cx, cy);
        let o = Obstacle::rect(center, DVec2::new(hx, hy), rotation).unwrap();
        let origin = center + DVec2::from_angle(rotation).rotate(DVec2::new(sx * hx, sy * hy));
        let rays = o.rays_from(origin);
        let axes = [DVec2::X, DVec2::Y, -DVec2::X, -DVec2::Y, DVec2::new(1.0, -0.0), DVec2::new(-0.0, -1.0)];
        for dir in axes.into_iter().chain([DVec2::from_angle(h), DVec2::from_angle(rotation)]) {
            let expected = o.cast_ray(origin, dir, max_range).map(f64::to_bits);
            prop_assert_eq!(rays.cast(dir, max_range).map(f64::to_bits), expected);
        }
    }

    /// From inside a circle, and aimed at its centre, the prepared cast agrees too.
    #[test]
    fn prepared_rays_equal_the_shape_cast_near_circles(
        cx in -10.0..10.0f64, cy in -10.0..10.0f64, r in 0.5..8.0f64,
        a in -3.2..3.2f64, rel in 0.0..3.0f64, h in -3.2..3.2f64, max_range in 0.0..40.0f64,
    ) {
        let center = DVec2::new(cx, cy);
        let o = Obstacle::circle(center, r).unwrap();
        let origin = center + DVec2::from_angle(a) * (rel * r);
        let rays = o.rays_from(origin);
        for dir in [DVec2::from_angle(h), (center - origin).normalize_or(DVec2::X)] {
            prop_assert_eq!(rays.cast(dir, max_range), o.cast_ray(origin, dir, max_range));
        }
    }
}
