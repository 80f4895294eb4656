//! The hull building is parry's quickhull redone without per-edge allocations, and merging
//! simplifies incrementally: both must give the very same vertices, bit for bit, as the plain
//! construction on parry's `convex_hull` (kept here as the reference), degenerate inputs included.

use parry2d_f64::shape::ConvexPolygon;
use parry2d_f64::transformation::convex_hull;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{DVec2, Hull, Pose, Sonar, SonarConfig, World};

fn twice_signed_area(v: &[DVec2]) -> f64 {
    let n = v.len();
    (0..n).map(|i| v[i].perp_dot(v[(i + 1) % n])).sum()
}

/// The hull's vertices as built on parry's `convex_hull`.
fn reference_from_points(points: &[DVec2]) -> Option<Vec<DVec2>> {
    if points.is_empty() || points.iter().any(|p| !p.is_finite()) {
        return None;
    }
    let spread = points
        .iter()
        .map(|p| p.distance_squared(points[0]))
        .fold(0.0, f64::max);
    if points.len() >= 3 && spread > 1e-12 {
        let mut vertices = convex_hull(points);
        vertices.dedup();
        let mut area2 = twice_signed_area(&vertices);
        if area2 < 0.0 {
            vertices.reverse();
            area2 = -area2;
        }
        if vertices.len() >= 3
            && area2 > 0.0
            && let Some(poly) = ConvexPolygon::from_convex_polyline_unmodified(vertices)
        {
            return Some(poly.points().to_vec());
        }
    }
    let origin = points[0];
    let far = points.iter().copied().max_by(|a, b| {
        a.distance_squared(origin)
            .total_cmp(&b.distance_squared(origin))
    })?;
    let dir = far - origin;
    let along = |p: &DVec2| (*p - origin).dot(dir);
    let lo = points
        .iter()
        .copied()
        .min_by(|a, b| along(a).total_cmp(&along(b)))?;
    let hi = points
        .iter()
        .copied()
        .max_by(|a, b| along(a).total_cmp(&along(b)))?;
    Some(if lo == hi { vec![lo] } else { vec![lo, hi] })
}

/// The merged hull's vertices, simplified by dropping one vertex per full pass.
fn reference_merged(a: &[DVec2], b: &[DVec2]) -> Vec<DVec2> {
    let points: Vec<DVec2> = a.iter().chain(b).copied().collect();
    let Some(mut v) = reference_from_points(&points) else {
        return a.to_vec();
    };
    if v.len() <= 3 {
        return v;
    }
    // A vertex's cut: the farthest any original vertex strictly between its two kept neighbours
    // stands off their chord (segment).
    let original = v.clone();
    let total = original.len();
    let mut kept: Vec<usize> = (0..total).collect();
    let cut = |kept: &[usize], i: usize| {
        let n = kept.len();
        let (before, after) = (kept[(i + n - 1) % n], kept[(i + 1) % n]);
        let (a, b) = (original[before], original[after]);
        let chord = b - a;
        let len2 = chord.length_squared();
        let mut worst = 0.0f64;
        let mut j = (before + 1) % total;
        while j != after {
            let p = original[j];
            let t = if len2 > 0.0 {
                ((p - a).dot(chord) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            worst = worst.max(p.distance(a + chord * t));
            j = (j + 1) % total;
        }
        worst
    };
    while kept.len() > 3 {
        let (i, d) = (0..kept.len())
            .map(|i| (i, cut(&kept, i)))
            .fold((0, f64::INFINITY), |b, c| if c.1 < b.1 { c } else { b });
        if d >= Hull::SIMPLIFY_TOLERANCE {
            break;
        }
        kept.remove(i);
    }
    v = kept.iter().map(|&k| original[k]).collect();
    reference_from_points(&v).unwrap()
}

fn bits(v: &[DVec2]) -> Vec<(u64, u64)> {
    v.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect()
}

/// Point sets a sonar makes and the ones that trip hull routines: scattered, on a line give or
/// take rounding (a wall), on an integer grid (exact collinearity, ties, duplicates), on an arc,
/// on the axes with signed zeros.
fn cloud() -> impl Strategy<Value = Vec<DVec2>> {
    let scattered = prop::collection::vec(
        (-20.0..20.0f64, -20.0..20.0f64).prop_map(|(x, y)| DVec2::new(x, y)),
        1..40,
    );
    let wall = (
        -400.0..400.0f64,
        -400.0..400.0f64,
        prop_oneof![Just(0.0), Just(std::f64::consts::FRAC_PI_2), -3.2..3.2f64],
        prop::collection::vec(
            (-30.0..30.0f64, prop_oneof![Just(0.0), -1e-12..1e-12f64]),
            2..60,
        ),
    )
        .prop_map(|(x, y, angle, ts)| {
            let (o, dir) = (DVec2::new(x, y), DVec2::from_angle(angle));
            ts.iter()
                .map(|(t, off)| o + dir * *t + dir.perp() * *off)
                .collect()
        });
    let grid = prop::collection::vec(
        (-4i32..4, -4i32..4).prop_map(|(x, y)| DVec2::new(x as f64, y as f64)),
        1..30,
    );
    let arc = (
        -100.0..100.0f64,
        -100.0..100.0f64,
        1.0..10.0f64,
        prop::collection::vec(-3.2..3.2f64, 1..50),
    )
        .prop_map(|(x, y, r, angles)| {
            angles
                .iter()
                .map(|a| DVec2::new(x, y) + DVec2::from_angle(*a) * r)
                .collect()
        });
    // Signed zeros: equal points that differ in their bits, so ties must break the same way.
    let zeros = prop::collection::vec(
        (
            prop_oneof![Just(0.0), Just(-0.0)],
            -3i32..3,
            prop::bool::weighted(0.9),
        )
            .prop_map(|(z, k, vertical)| {
                if vertical {
                    DVec2::new(z, k as f64)
                } else {
                    DVec2::new(k as f64, z)
                }
            }),
        1..20,
    );
    prop_oneof![scattered, wall, grid, arc, zeros]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn hulls_are_the_reference_hulls(pts in cloud()) {
        let hull = Hull::from_points(&pts).unwrap();
        prop_assert_eq!(bits(hull.vertices()), bits(&reference_from_points(&pts).unwrap()));
    }

    #[test]
    fn merged_hulls_are_the_reference_merged_hulls(a in cloud(), b in cloud(), shift in prop::collection::vec(-5.0..5.0f64, 2)) {
        let b: Vec<DVec2> = b.iter().map(|p| *p + DVec2::new(shift[0], shift[1])).collect();
        let (ha, hb) = (Hull::from_points(&a).unwrap(), Hull::from_points(&b).unwrap());
        prop_assert_eq!(
            bits(ha.merged(&hb).vertices()),
            bits(&reference_merged(ha.vertices(), hb.vertices()))
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The shortcut for sightings that clearly touch answers as the exact gap does.
    #[test]
    fn gap_at_most_is_the_gap_compared(
        a in cloud(),
        b in cloud(),
        shift in prop::collection::vec(-3.0..3.0f64, 2),
        distance in prop_oneof![Just(0.0), Just(1.0), 0.0..3.0f64],
    ) {
        let b: Vec<DVec2> = b.iter().map(|p| *p + DVec2::new(shift[0], shift[1])).collect();
        let (ha, hb) = (Hull::from_points(&a).unwrap(), Hull::from_points(&b).unwrap());
        prop_assert_eq!(ha.gap_at_most(&hb, distance), ha.gap(&hb) <= distance);
        prop_assert_eq!(hb.gap_at_most(&ha, distance), hb.gap(&ha) <= distance);
    }

    /// Right at the boundary, hulls a hair's breadth nearer or farther than `distance`, the
    /// shortcut still answers as the exact gap does: its margins only ever send a close call to
    /// the exact query.
    #[test]
    fn gap_at_most_is_the_gap_compared_at_the_boundary(
        a in cloud(),
        b in cloud(),
        bearing in -3.2..3.2f64,
        separation in 1.5..40.0f64,
    ) {
        let ha = Hull::from_points(&a).unwrap();
        // Move b clear of a (by both hulls' extents) and then some.
        let (ca, ra) = ha.bounding_circle();
        let hb0 = Hull::from_points(&b).unwrap();
        let (cb, rb) = hb0.bounding_circle();
        let offset = ca - cb + DVec2::from_angle(bearing) * (ra + rb + separation);
        let b: Vec<DVec2> = b.iter().map(|p| *p + offset).collect();
        let hb = Hull::from_points(&b).unwrap();
        let gap = ha.gap(&hb);
        for nudge in [-1e-7, -1e-9, 0.0, 1e-9, 1e-7] {
            let distance = gap + nudge * (1.0 + gap);
            prop_assert_eq!(ha.gap_at_most(&hb, distance), gap <= distance, "{} vs {}", gap, distance);
            let (back, distance_back) = (hb.gap(&ha), hb.gap(&ha) + nudge * (1.0 + gap));
            prop_assert_eq!(hb.gap_at_most(&ha, distance_back), back <= distance_back);
        }
    }

    /// The same for `within`: points a hair's breadth nearer or farther than `distance`.
    #[test]
    fn within_is_the_distance_compared_at_the_boundary(
        a in cloud(),
        bearing in -3.2..3.2f64,
        separation in 1.5..40.0f64,
    ) {
        let hull = Hull::from_points(&a).unwrap();
        let (center, radius) = hull.bounding_circle();
        let point = center + DVec2::from_angle(bearing) * (radius + separation);
        let d = hull.distance_to_point(point);
        for nudge in [-1e-7, -1e-9, 0.0, 1e-9, 1e-7] {
            let distance = d + nudge * (1.0 + d);
            prop_assert_eq!(hull.within(point, distance), d <= distance, "{} vs {}", d, distance);
        }
    }

    /// The shortcut for a hull clearly near or clearly far answers as the exact distance does,
    /// for a point inside, beside or far off the hull, on a vertex and near one.
    #[test]
    fn within_is_the_distance_compared(
        a in cloud(),
        x in -8.0..8.0f64,
        y in -8.0..8.0f64,
        on_vertex in any::<prop::sample::Index>(),
        distance in prop_oneof![Just(0.0), Just(1.0), Just(f64::NAN), 0.0..6.0f64],
    ) {
        let hull = Hull::from_points(&a).unwrap();
        let vertex = *on_vertex.get(hull.vertices());
        for point in [DVec2::new(x, y), vertex, vertex + DVec2::new(x, y) * 0.1] {
            prop_assert_eq!(
                hull.within(point, distance),
                hull.distance_to_point(point).partial_cmp(&distance) != Some(std::cmp::Ordering::Greater)
            );
        }
    }
}

proptest! {
    /// Runs of consecutive returns of real pings, as clustering hands them over.
    #[test]
    fn hulls_of_sonar_returns_are_the_reference_hulls(
        obstacles in prop::collection::vec(crate::obstacle(40.0), 1..8),
        heading in -3.2..3.2f64,
        seed in 0u64..1000,
        cuts in prop::collection::vec(0.0..1.0f64, 2),
    ) {
        let world = World::new(obstacles);
        let sonar = Sonar::new(SonarConfig::default()).unwrap();
        let pose = Pose::new(DVec2::new(-45.0, 3.0), heading);
        let scan = sonar.scan(&world, &[], &pose, &mut ChaCha8Rng::seed_from_u64(seed));
        let pts: Vec<DVec2> = scan.hits.iter().map(|h| h.point_in_world).collect();
        let (i, j) = ((cuts[0] * pts.len() as f64) as usize, (cuts[1] * pts.len() as f64) as usize);
        let run = &pts[i.min(j)..i.max(j).max(i.min(j) + 1).min(pts.len())];
        if let Some(reference) = reference_from_points(run) {
            prop_assert_eq!(bits(Hull::from_points(run).unwrap().vertices()), bits(&reference));
        }
    }
}

#[test]
fn a_wall_seen_along_its_length_is_the_reference_hull() {
    // Returns along an axis-aligned wall, where many points tie in the quickhull's choices.
    let pts: Vec<DVec2> = (0..80)
        .map(|k| DVec2::new(150.0 + 0.37 * k as f64, 20.0))
        .chain((0..5).map(|k| DVec2::new(150.0 + 7.0 * k as f64, 20.000000000001)))
        .collect();
    let hull = Hull::from_points(&pts).unwrap();
    assert_eq!(
        bits(hull.vertices()),
        bits(&reference_from_points(&pts).unwrap())
    );
}

#[test]
fn a_return_right_at_the_quickhulls_threshold_is_the_reference_hull() {
    // The quickhull counts a point beyond an edge when it stands more than 100 f64::EPSILON off
    // it: exactly that far is on the line, a hair farther is a vertex, as in parry.
    let threshold = f64::EPSILON * 100.0;
    for off in [
        threshold,
        threshold.next_up(),
        -threshold,
        (-threshold).next_down(),
    ] {
        let pts = [
            DVec2::new(0.0, 0.0),
            DVec2::new(1.0, 0.0),
            DVec2::new(0.5, off),
        ];
        let hull = Hull::from_points(&pts).unwrap();
        assert_eq!(
            bits(hull.vertices()),
            bits(&reference_from_points(&pts).unwrap()),
            "{off:e}"
        );
        let expected = if off.abs() > threshold { 3 } else { 2 };
        assert_eq!(hull.vertices().len(), expected, "{off:e}");
    }
}
