use proptest::prelude::*;
use shoal_geom::{DVec2, Hull, passes_between, range_along, wrap_angle};

fn points() -> impl Strategy<Value = Vec<DVec2>> {
    prop::collection::vec(
        (-20.0..20.0f64, -20.0..20.0f64).prop_map(|(x, y)| DVec2::new(x, y)),
        1..30,
    )
}

fn square(center: DVec2, half: f64) -> Hull {
    let h = DVec2::splat(half);
    Hull::from_points(&[
        center - h,
        center + DVec2::new(half, -half),
        center + h,
        center + DVec2::new(-half, half),
    ])
    .unwrap()
}

proptest! {
    #[test]
    fn hull_of_hits_contains_every_hit(pts in points()) {
        let hull = Hull::from_points(&pts).unwrap();
        for p in &pts {
            prop_assert!(hull.distance_to_point(*p) < 1e-9, "{p:?} outside");
        }
    }

    #[test]
    fn contains_is_a_distance_of_zero(pts in points(), qx in -30.0..30.0f64, qy in -30.0..30.0f64) {
        let hull = Hull::from_points(&pts).unwrap();
        for v in hull.vertices() {
            prop_assert!(hull.contains(*v), "{v:?} not in its own hull");
        }
        let q = DVec2::new(qx, qy);
        let d = hull.distance_to_point(q);
        if hull.contains(q) {
            prop_assert!(d < 1e-9, "{q:?} contained at {d} m");
        } else {
            prop_assert!(d > 0.0, "{q:?} not contained at 0 m");
        }
        prop_assert!(!hull.contains(DVec2::new(25.0, 25.0)));
    }

    /// The bounding circle is centred on the mean of the vertices and reaches the farthest one
    /// (at least the one-return disc): the leader sizes an obstacle by it.
    #[test]
    fn bounding_circle_is_centred_on_the_centroid_and_holds_the_hull(pts in points()) {
        let hull = Hull::from_points(&pts).unwrap();
        let (center, radius) = hull.bounding_circle();
        prop_assert!((center - hull.centroid()).length() < 1e-12);
        let farthest = hull
            .vertices()
            .iter()
            .map(|v| v.distance(center))
            .fold(Hull::POINT_RADIUS, f64::max);
        prop_assert_eq!(radius, farthest);
        for p in &pts {
            prop_assert!(p.distance(center) <= radius + 1e-9);
        }
    }

    /// Every heading strictly between the tangents meets the hull (it is convex), and just
    /// outside them none does: the tangents are tight, a single return's included.
    #[test]
    fn headings_between_the_tangents_meet_the_hull(
        pts in points(),
        fx in -60.0..60.0f64,
        fy in 25.0..60.0f64,
        fraction in 0.01..0.99f64,
    ) {
        let hull = Hull::from_points(&pts).unwrap();
        let from = DVec2::new(fx, fy);
        let t = hull.tangents(from).unwrap();
        let width = shoal_geom::angle_diff(t.left, t.right).rem_euclid(std::f64::consts::TAU);
        let heading = t.right + fraction * width;
        prop_assert!(t.covers(heading));
        let hit = range_along(from, heading, std::slice::from_ref(&hull), 500.0);
        prop_assert!(hit.is_some(), "heading {} between {} and {} misses", heading, t.right, t.left);
    }

    #[test]
    fn a_single_return_is_seen_across_its_disc(d in 0.5..200.0f64, bearing in -3.2..3.2f64) {
        let hull = Hull::from_points(&[DVec2::from_angle(bearing) * d]).unwrap();
        let t = hull.tangents(DVec2::ZERO).unwrap();
        let half = (Hull::POINT_RADIUS / d).asin();
        prop_assert!(shoal_geom::angle_diff(t.left, bearing) - half < 1e-9);
        prop_assert!(shoal_geom::angle_diff(bearing, t.right) - half < 1e-9);
        prop_assert!((shoal_geom::angle_diff(t.left, t.right) - 2.0 * half).abs() < 1e-9);
    }

    #[test]
    fn gap_is_symmetric_and_zero_on_overlap(a in points(), b in points(), shift in -30.0..30.0f64) {
        let a = Hull::from_points(&a).unwrap();
        let b: Vec<DVec2> = b.iter().map(|p| *p + DVec2::new(shift, 0.0)).collect();
        let b = Hull::from_points(&b).unwrap();
        let (ab, ba) = (a.gap(&b), b.gap(&a));
        prop_assert!((ab - ba).abs() < 1e-9);
        prop_assert!(ab >= 0.0);
        if a.vertices().iter().any(|v| b.contains(*v)) || b.vertices().iter().any(|v| a.contains(*v)) {
            prop_assert!(ab < 1e-9);
        }
        prop_assert!(a.gap(&a) < 1e-12);
    }

    #[test]
    fn tangents_bound_every_vertex(pts in points(), fx in -60.0..60.0f64, fy in 25.0..60.0f64) {
        let hull = Hull::from_points(&pts).unwrap();
        let from = DVec2::new(fx, fy);
        let t = hull.tangents(from).unwrap();
        for v in hull.vertices() {
            let h = shoal_geom::heading_of(*v - from);
            prop_assert!(t.covers(h) || (wrap_angle(h - t.right)).abs() < 1e-9 || (wrap_angle(h - t.left)).abs() < 1e-9);
        }
        // Just outside the tangents the hull is missed.
        let miss = |h: f64| range_along(from, h, std::slice::from_ref(&hull), 500.0).is_none();
        prop_assert!(miss(t.left + 1e-6) && miss(t.right - 1e-6));
    }
}

#[test]
fn range_along_meets_the_nearest_hull() {
    let hulls = [
        square(DVec2::new(10.0, 0.0), 1.0),
        square(DVec2::new(20.0, 0.0), 1.0),
    ];
    let r = range_along(DVec2::ZERO, 0.0, &hulls, 100.0).unwrap();
    assert!((r - 9.0).abs() < 1e-12);
    assert_eq!(range_along(DVec2::ZERO, 1.0, &hulls, 100.0), None);
    assert_eq!(range_along(DVec2::ZERO, 0.0, &hulls, 5.0), None);
}

#[test]
fn degenerate_hulls_still_answer() {
    let point = Hull::from_points(&[DVec2::new(5.0, 0.0)]).unwrap();
    assert_eq!(point.vertices().len(), 1);
    assert!(
        (range_along(DVec2::ZERO, 0.0, std::slice::from_ref(&point), 10.0).unwrap() - 4.95).abs()
            < 1e-9
    );
    let line = Hull::from_points(&[
        DVec2::new(5.0, -1.0),
        DVec2::new(5.0, 0.0),
        DVec2::new(5.0, 1.0),
    ])
    .unwrap();
    assert_eq!(line.vertices().len(), 2);
    assert!(
        (range_along(DVec2::ZERO, 0.0, std::slice::from_ref(&line), 10.0).unwrap() - 5.0).abs()
            < 1e-9
    );
    assert!((point.gap(&line) - 0.0).abs() < 0.06);
}

#[test]
fn heading_through_a_gap_passes_between() {
    // Two squares 20 m ahead, at y = +6 and y = -6, 4 m wide each: the gap is 8 m.
    let port = square(DVec2::new(20.0, 6.0), 2.0);
    let stbd = square(DVec2::new(20.0, -6.0), 2.0);
    assert!((port.gap(&stbd) - 8.0).abs() < 1e-12);
    assert!(passes_between(DVec2::ZERO, 0.0, &port, &stbd));
    assert!(passes_between(DVec2::ZERO, 0.0, &stbd, &port));
    // Aimed at one of them, or past both on one side: not between.
    assert!(!passes_between(
        DVec2::ZERO,
        (6.0f64 / 20.0).atan(),
        &port,
        &stbd
    ));
    assert!(!passes_between(DVec2::ZERO, 1.2, &port, &stbd));
    // Facing away: the obstacles are behind, not on either side of the way ahead.
    assert!(!passes_between(
        DVec2::ZERO,
        std::f64::consts::PI,
        &port,
        &stbd
    ));
}

#[test]
fn hulls_just_passed_abeam_are_no_longer_a_gap_ahead() {
    // Two walls from abeam to 10 m astern, 5 m to port and to starboard: the inner tangents point
    // straight to either side, an opening of exactly half a turn, which is not narrower than
    // one: the vehicle is through, not about to pass between them.
    let port = Hull::from_points(&[DVec2::new(0.0, 5.0), DVec2::new(-10.0, 5.0)]).unwrap();
    let stbd = Hull::from_points(&[DVec2::new(0.0, -5.0), DVec2::new(-10.0, -5.0)]).unwrap();
    assert_eq!(
        port.tangents(DVec2::ZERO).unwrap().right,
        std::f64::consts::FRAC_PI_2
    );
    assert_eq!(
        stbd.tangents(DVec2::ZERO).unwrap().left,
        -std::f64::consts::FRAC_PI_2
    );
    assert!(!passes_between(DVec2::ZERO, 0.0, &port, &stbd));
    assert!(!passes_between(DVec2::ZERO, 0.0, &stbd, &port));
    // A little further back they still are a gap ahead.
    let from = DVec2::new(-0.5, 0.0);
    assert!(passes_between(from, 0.0, &port, &stbd));
}

proptest! {
    #[test]
    fn merging_keeps_every_vertex_within_tolerance(a in points(), b in points()) {
        let (ha, hb) = (Hull::from_points(&a).unwrap(), Hull::from_points(&b).unwrap());
        let m = ha.merged(&hb);
        for v in ha.vertices().iter().chain(hb.vertices()) {
            prop_assert!(m.distance_to_point(*v) <= Hull::SIMPLIFY_TOLERANCE + 1e-9);
        }
    }
}

#[test]
fn dropping_vertices_one_by_one_never_cuts_deeper_than_the_tolerance() {
    // Dropping vertices one at a time, each judged only against its current neighbours, used to
    // leave an earlier-dropped vertex 0.205 m outside the result.
    let a = Hull::from_points(&[
        DVec2::new(-5.4229, -19.4386),
        DVec2::new(-14.3943, -19.2671),
    ])
    .unwrap();
    let b = Hull::from_points(&[
        DVec2::new(6.1621, -19.4306),
        DVec2::new(-16.9548, -19.0369),
        DVec2::new(0.0, 0.0),
    ])
    .unwrap();
    let m = a.merged(&b);
    for v in a.vertices().iter().chain(b.vertices()) {
        let d = m.distance_to_point(*v);
        assert!(d <= Hull::SIMPLIFY_TOLERANCE + 1e-9, "{v:?} is {d} m out");
    }
}

#[test]
fn a_circle_seen_many_times_keeps_few_vertices() {
    let mut hull = Hull::from_points(&[DVec2::new(10.0, 0.0)]).unwrap();
    for k in 0..2000 {
        let a = k as f64 * 0.0137;
        let sighting = Hull::from_points(&[
            DVec2::from_angle(a) * 10.0,
            DVec2::from_angle(a + 0.01) * 10.0,
        ])
        .unwrap();
        hull = hull.merged(&sighting);
    }
    // Sagitta 0.2 m on a 10 m circle: about 16 vertices around.
    assert!(hull.vertices().len() <= 24, "{}", hull.vertices().len());
    assert!(hull.vertices().len() >= 12, "{}", hull.vertices().len());
}

#[test]
fn collinear_sightings_merge_into_the_whole_segment() {
    let a = Hull::from_points(&[
        DVec2::new(150.0, 10.0),
        DVec2::new(150.0, 0.0),
        DVec2::new(150.0, 5.0),
    ])
    .unwrap();
    let b = Hull::from_points(&[DVec2::new(150.0, -2.0), DVec2::new(150.0, -12.0)]).unwrap();
    assert!(a.gap(&b) < 2.5);
    let m = a.merged(&b);
    let ys: Vec<f64> = m.vertices().iter().map(|v| v.y).collect();
    assert!(ys.contains(&10.0) && ys.contains(&-12.0), "{ys:?}");
}

#[test]
fn merging_slivers_keeps_their_ends() {
    // Returns along a wall, a hair off collinear: the merged hull must keep both ends.
    let mut hull = Hull::from_points(&[
        DVec2::new(150.0, 30.0),
        DVec2::new(150.000001, 25.0),
        DVec2::new(150.0, 20.0),
    ])
    .unwrap();
    for k in 0..20 {
        let y = 20.0 - 2.5 * k as f64;
        let s = Hull::from_points(&[
            DVec2::new(150.0, y),
            DVec2::new(150.000002, y - 1.0),
            DVec2::new(150.0, y - 2.5),
        ])
        .unwrap();
        hull = hull.merged(&s);
    }
    let ys: Vec<f64> = hull.vertices().iter().map(|v| v.y).collect();
    let (lo, hi) = ys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
            (a.min(y), b.max(y))
        });
    assert!(hi >= 30.0 - 1e-9 && lo <= -30.0 + 1e-9, "{ys:?}");
}

proptest! {
    /// Any collinear set gives the segment between its two extremes.
    #[test]
    fn collinear_points_give_their_extremes(
        ts in prop::collection::vec((-50.0..50.0f64, -1e-9..1e-9f64), 2..8), angle in -3.2..3.2f64,
    ) {
        // On a line, give or take rounding (returns along a wall are never exactly collinear).
        let dir = DVec2::from_angle(angle);
        let pts: Vec<DVec2> = ts.iter().map(|(t, off)| DVec2::new(150.0, -20.0) + dir * *t + dir.perp() * *off).collect();
        let hull = Hull::from_points(&pts).unwrap();
        for p in &pts {
            prop_assert!(hull.distance_to_point(*p) < 1e-6, "{p:?} outside {:?}", hull.vertices());
        }
    }
}

#[test]
fn gap_at_most_sees_hulls_whose_boxes_touch_but_which_stand_apart() {
    // Two right triangles whose bounding boxes meet at a corner while their hypotenuses face each
    // other 20 / sqrt(2) m apart, in each of the four diagonal orientations: the shortcut must
    // not take a vertex beside one edge of the other hull for a vertex inside it.
    let gap = 20.0 / 2f64.sqrt();
    for (sx, sy) in [(1.0, 1.0), (-1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)] {
        let m = |x: f64, y: f64| DVec2::new(sx * x, sy * y);
        let a = Hull::from_points(&[m(0.0, 0.0), m(10.0, 0.0), m(0.0, 10.0)]).unwrap();
        let b = Hull::from_points(&[m(20.0, 20.0), m(10.0, 20.0), m(20.0, 10.0)]).unwrap();
        assert!((a.gap(&b) - gap).abs() < 1e-9);
        for distance in [0.0, 1.0, 5.0, gap - 1e-3, gap + 1e-3, 20.0] {
            assert_eq!(a.gap_at_most(&b, distance), gap <= distance, "{distance}");
            assert_eq!(b.gap_at_most(&a, distance), gap <= distance, "{distance}");
        }
        // And a point just beyond the hypotenuse, inside the box.
        let p = m(5.5, 5.5);
        assert!((a.distance_to_point(p) - 0.5 * 2f64.sqrt()).abs() < 1e-9);
        assert!(!a.within(p, 0.5));
        assert!(a.within(p, 0.75));
    }
}

#[test]
fn a_point_that_is_not_finite_gives_no_hull() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for points in [
            vec![DVec2::new(bad, 0.0)],
            vec![DVec2::ZERO, DVec2::new(1.0, 0.0), DVec2::new(0.0, bad)],
            vec![
                DVec2::new(bad, 1.0),
                DVec2::ZERO,
                DVec2::new(1.0, 0.0),
                DVec2::Y,
            ],
        ] {
            assert!(Hull::from_points(&points).is_none(), "{points:?}");
        }
    }
    assert!(Hull::from_points(&[]).is_none());
}

#[test]
fn returns_within_a_micrometre_of_the_first_span_no_polygon() {
    // A ping from inside a hull puts its returns (almost) on one spot: those within 1e-6 m of the
    // first are taken as one line, the segment between the extremes, never a polygon of
    // rounding noise; one exactly 1e-6 m away is not yet farther.
    let clouds = [
        vec![DVec2::ZERO, DVec2::new(1e-7, 0.0), DVec2::new(0.0, 1e-7)],
        vec![DVec2::ZERO, DVec2::new(1e-6, 0.0), DVec2::new(0.0, 5e-7)],
        vec![DVec2::new(3.0, 4.0); 5],
    ];
    for cloud in &clouds {
        let hull = Hull::from_points(cloud).unwrap();
        assert!(
            hull.vertices().len() <= 2,
            "{cloud:?} -> {:?}",
            hull.vertices()
        );
    }
    let segment = Hull::from_points(&clouds[1]).unwrap();
    assert_eq!(segment.vertices(), [DVec2::ZERO, DVec2::new(1e-6, 0.0)]);
    // Just farther than 1e-6 m: a polygon.
    let polygon =
        Hull::from_points(&[DVec2::ZERO, DVec2::new(2e-6, 0.0), DVec2::new(0.0, 2e-6)]).unwrap();
    assert_eq!(polygon.vertices().len(), 3);
}

#[test]
fn returns_too_far_apart_for_their_edges_to_have_a_length_still_make_a_hull() {
    // Finite points whose edges overflow (2e300 m long): no polygon can be built from them, so
    // the hull falls back to the segment between the extremes instead of failing.
    for points in [
        vec![
            DVec2::new(-1e300, 0.0),
            DVec2::new(1e300, 0.0),
            DVec2::new(0.0, 1e300),
        ],
        vec![
            DVec2::new(-f64::MAX, -f64::MAX),
            DVec2::new(f64::MAX, -f64::MAX),
            DVec2::new(f64::MAX, f64::MAX),
            DVec2::new(-f64::MAX, f64::MAX),
        ],
    ] {
        let hull = Hull::from_points(&points).unwrap();
        assert!(hull.vertices().len() <= 2, "{:?}", hull.vertices());
        for v in hull.vertices() {
            assert!(points.contains(v));
        }
    }
}
