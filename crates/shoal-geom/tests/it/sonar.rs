use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, MAX_BEAMS_PER_SECTOR, MAX_RANGE_M, MAX_SECTORS, Obstacle, Pose, SectorLayout, Sonar,
    SonarConfig, SonarError, SonarNoise, VehicleHull, World, deg, heading_vector,
};

fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

fn sonar(range: f64, noise: SonarNoise) -> Sonar {
    Sonar::new(SonarConfig {
        max_range: range,
        sectors: 16,
        beams_per_sector: 3,
        noise,
        ..SonarConfig::default()
    })
    .unwrap()
}

fn noise() -> impl Strategy<Value = SonarNoise> {
    (0.0..2.0f64, 0.0..0.3f64, 0.0..0.3f64).prop_map(|(s, d, c)| SonarNoise {
        range_sigma: s,
        dropout_probability: d,
        clutter_probability: c,
    })
}

fn pose() -> impl Strategy<Value = Pose> {
    (-50.0..50.0f64, -50.0..50.0f64, -3.2..3.2f64)
        .prop_map(|(x, y, h)| Pose::new(DVec2::new(x, y), h))
}

#[test]
fn invalid_configurations_are_refused() {
    let ok = SonarConfig::default();
    for sectors in [0, MAX_SECTORS + 1, 1_000_000_000, usize::MAX] {
        assert_eq!(
            Sonar::new(SonarConfig { sectors, ..ok }).unwrap_err(),
            SonarError::Count {
                field: "sectors",
                value: sectors,
                max: MAX_SECTORS
            }
        );
    }
    for beams_per_sector in [0, MAX_BEAMS_PER_SECTOR + 1, usize::MAX] {
        assert_eq!(
            Sonar::new(SonarConfig {
                beams_per_sector,
                ..ok
            })
            .unwrap_err(),
            SonarError::Count {
                field: "beams_per_sector",
                value: beams_per_sector,
                max: MAX_BEAMS_PER_SECTOR
            }
        );
    }
    // The largest counts are taken (and cost no more than their product of beams).
    assert!(
        Sonar::new(SonarConfig {
            sectors: MAX_SECTORS,
            beams_per_sector: MAX_BEAMS_PER_SECTOR,
            ..ok
        })
        .is_ok()
    );
    assert!(matches!(
        Sonar::new(SonarConfig {
            max_range: 2.0 * MAX_RANGE_M,
            ..ok
        }),
        Err(SonarError::Distance { .. })
    ));
    assert!(matches!(
        Sonar::new(SonarConfig {
            opening: deg(361.0),
            ..ok
        }),
        Err(SonarError::Opening { .. })
    ));
    assert!(matches!(
        Sonar::new(SonarConfig { opening: 0.0, ..ok }),
        Err(SonarError::Opening { .. })
    ));
    assert!(matches!(
        Sonar::new(SonarConfig {
            max_range: -1.0,
            ..ok
        }),
        Err(SonarError::Distance {
            field: "max_range",
            ..
        })
    ));
    let bad_noise = SonarNoise {
        dropout_probability: 1.5,
        ..SonarNoise::default()
    };
    assert!(matches!(
        Sonar::new(SonarConfig {
            noise: bad_noise,
            ..ok
        }),
        Err(SonarError::Noise {
            field: "noise.dropout_probability",
            ..
        })
    ));
    assert!(Sonar::new(SonarConfig::p900_130()).is_ok());
}

#[test]
fn sector_layout_matches_the_paper() {
    // N = 13 over 130 deg: sector i (paper's i + 1) spans [65 - 10 i, 65 - 10 (i + 1)) deg.
    let layout = SectorLayout::new(deg(130.0), 13).unwrap();
    for i in 0..13 {
        let expected = deg(65.0 - 10.0 * (i as f64 + 0.5));
        assert!((layout.sector_bearing(i) - expected).abs() < 1e-12);
        assert_eq!(layout.sector_of_bearing(expected), Some(i));
        assert_eq!(
            layout.sector_of_bearing(deg(65.0 - 10.0 * i as f64) - 1e-9),
            Some(i)
        );
    }
    assert_eq!(layout.sector_of_bearing(deg(66.0)), None);
    assert_eq!(layout.sector_of_bearing(deg(-65.0)), None); // the interval is half-open
    assert_eq!(layout.sector_of_bearing(deg(180.0)), None);
}

#[test]
fn noise_free_scan_of_a_circle_is_analytic() {
    // Circle of radius 5 centred 30 m dead ahead; each beam's range is the exact ray-circle root.
    let (c, r) = (DVec2::new(30.0, 0.0), 5.0);
    let world = World::new(vec![Obstacle::circle(c, r).unwrap()]);
    let s = sonar(60.0, SonarNoise::default());
    let scan = s.scan(&world, &[], &Pose::default(), &mut rng(0));
    let mut hits = 0;
    for (k, &bearing) in s.beam_bearings().iter().enumerate() {
        let d = heading_vector(bearing);
        let b = d.dot(c);
        let disc = b * b - c.length_squared() + r * r;
        if disc > 1e-9 {
            let expected = b - disc.sqrt();
            assert!((scan.beam_ranges[k] - expected).abs() < 1e-9, "beam {k}");
            assert!(scan.beam_hit[k]);
            hits += 1;
        } else if disc < -1e-9 {
            assert_eq!(scan.beam_ranges[k], 60.0);
            assert!(!scan.beam_hit[k]);
        }
    }
    assert!(hits >= 2);
    // Dead ahead the range is 25 m; the returns lie on the circle.
    assert!((scan.range_along(0.0).unwrap() - 25.0).abs() < 0.5);
    for h in &scan.hits {
        assert!((h.point_in_world.distance(c) - r).abs() < 1e-9);
    }
}

#[test]
fn a_blank_scan_is_the_scan_of_empty_water_from_the_same_pose() {
    let world = World::new(vec![Obstacle::circle(DVec2::new(30.0, 0.0), 5.0).unwrap()]);
    let s = sonar(60.0, SonarNoise::default());
    let pose = Pose::new(DVec2::new(1.0, 2.0), 0.1);
    let mut scan = s.scan(&world, &[], &pose, &mut rng(0));
    assert!(scan.sees_anything());
    scan.blank();
    let empty = s.scan(&World::default(), &[], &pose, &mut rng(0));
    assert_eq!(scan.beam_ranges, empty.beam_ranges);
    assert_eq!(scan.beam_hit, empty.beam_hit);
    assert_eq!(scan.sector_ranges, empty.sector_ranges);
    assert!(!scan.sees_anything());
    assert_eq!(scan.beam_dirs_in_world(), empty.beam_dirs_in_world());
    assert!(scan.blind && !empty.blind);
    // The next ping sees again.
    s.scan_into(&world, &[], &pose, &mut rng(0), &mut scan);
    assert!(!scan.blind && scan.sees_anything());
}

proptest! {
    /// A ping reframed to a pose believed elsewhere is the ping of the same scene moved with
    /// the vehicle: the returns keep their ranges and bearings from the believed pose, and
    /// reframing back to the true pose gives the ping again.
    #[test]
    fn a_reframed_ping_moves_its_returns_with_the_believed_pose(
        truth in pose(),
        believed in pose(),
    ) {
        let world = World::new(vec![
            Obstacle::circle(DVec2::new(20.0, 5.0), 4.0).unwrap(),
            Obstacle::rect(DVec2::new(-10.0, 30.0), DVec2::new(8.0, 3.0), 0.4).unwrap(),
            Obstacle::circle(DVec2::new(0.0, -25.0), 6.0).unwrap(),
        ]);
        let s = sonar(60.0, SonarNoise::default());
        let scan = s.scan(&world, &[], &truth, &mut rng(0));
        let mut moved = scan.clone();
        moved.reframe(&believed);
        prop_assert_eq!(moved.pose, believed);
        prop_assert_eq!(&moved.beam_ranges, &scan.beam_ranges);
        prop_assert_eq!(&moved.sector_ranges, &scan.sector_ranges);
        for (a, b) in scan.hits.iter().zip(&moved.hits) {
            let (ra, rb) = (truth.body_from_world(a.point_in_world), believed.body_from_world(b.point_in_world));
            prop_assert!((ra - rb).length() < 1e-9, "{:?} {:?}", ra, rb);
        }
        for (k, dir) in moved.beam_dirs_in_world().iter().enumerate() {
            let expected = heading_vector(believed.heading + s.beam_bearings()[k]);
            prop_assert!((*dir - expected).length() < 1e-9);
        }
        moved.reframe(&truth);
        for (a, b) in scan.hits.iter().zip(&moved.hits) {
            prop_assert!(a.point_in_world.distance(b.point_in_world) < 1e-9);
        }
    }
}

#[test]
fn other_vehicles_are_seen() {
    let s = sonar(60.0, SonarNoise::default());
    let other = VehicleHull::at(&Pose::new(DVec2::new(20.0, 0.0), 1.57), 1.6, 0.1);
    let scan = s.scan(&World::default(), &[other], &Pose::default(), &mut rng(0));
    assert!(scan.sees_anything());
    let ahead = scan.range_along(0.0).unwrap();
    assert!((19.0..20.0).contains(&ahead), "{ahead}");
}

/// Each beam of a noise-free scan from `pose` is, to the last bit, the minimum of the shapes' own
/// casts (`Obstacle::cast_ray`, `VehicleHull::cast_ray`) along the same direction.
fn assert_scan_is_the_shape_casts(
    sonar: &Sonar,
    world: &World,
    hulls: &[VehicleHull],
    pose: &Pose,
) -> Result<(), TestCaseError> {
    let range = sonar.max_range();
    let scan = sonar.scan(world, hulls, pose, &mut rng(1));
    let world_from_body = heading_vector(pose.heading);
    for (k, &bearing) in sonar.beam_bearings().iter().enumerate() {
        let dir = world_from_body.rotate(heading_vector(bearing));
        let casts = world
            .obstacles()
            .iter()
            .map(|o| o.cast_ray(pose.position, dir, range));
        let best = casts
            .chain(hulls.iter().map(|h| h.cast_ray(pose.position, dir, range)))
            .flatten()
            .fold(None, |b: Option<f64>, r| Some(b.map_or(r, |b| r.min(b))));
        prop_assert_eq!(scan.beam_hit[k], best.is_some(), "beam {}", k);
        prop_assert_eq!(
            scan.beam_ranges[k].to_bits(),
            best.unwrap_or(range).to_bits(),
            "beam {}",
            k
        );
    }
    Ok(())
}

proptest! {
    #[test]
    fn ranges_are_within_zero_and_d1(
        obstacles in prop::collection::vec(crate::obstacle(50.0), 0..30),
        pose in pose(), noise in noise(), seed in any::<u64>(), range in 5.0..80.0f64,
    ) {
        let world = World::new(obstacles);
        let s = sonar(range, noise);
        let scan = s.scan(&world, &[], &pose, &mut rng(seed));
        prop_assert_eq!(scan.beam_ranges.len(), 48);
        prop_assert_eq!(scan.sector_ranges.len(), 16);
        for &r in scan.beam_ranges.iter().chain(&scan.sector_ranges) {
            prop_assert!((0.0..=range).contains(&r), "{r}");
        }
        for (i, chunk) in scan.beam_ranges.chunks(3).enumerate() {
            prop_assert_eq!(scan.sector_ranges[i], chunk.iter().copied().fold(f64::INFINITY, f64::min));
        }
    }

    /// Culling is exact: each beam's range equals the brute force over every obstacle and body.
    #[test]
    fn scan_equals_brute_force(
        obstacles in prop::collection::vec(crate::obstacle(60.0), 0..40),
        pose in pose(), others in prop::collection::vec(pose(), 0..3),
        range in 5.0..80.0f64, opening in 10.0..360.0f64,
    ) {
        let world = World::new(obstacles);
        let hulls: Vec<VehicleHull> = others.iter().map(|p| VehicleHull::at(p, 1.6, 0.2)).collect();
        let s = Sonar::new(SonarConfig { opening: deg(opening), max_range: range, sectors: 20, beams_per_sector: 3, noise: SonarNoise::default() }).unwrap();
        let scan = s.scan(&world, &hulls, &pose, &mut rng(1));
        for (k, &bearing) in s.beam_bearings().iter().enumerate() {
            let dir = heading_vector(pose.heading + bearing);
            let mut best = world.cast_ray_brute_force(pose.position, dir, range).map(|(_, r)| r);
            for h in &hulls {
                if let Some(r) = h.cast_ray(pose.position, dir, range) {
                    best = Some(best.map_or(r, |b: f64| b.min(r)));
                }
            }
            prop_assert_eq!(scan.beam_hit[k], best.is_some(), "beam {}", k);
            prop_assert!((scan.beam_ranges[k] - best.unwrap_or(range)).abs() < 1e-9);
        }
    }

    /// The culled scan's fast casts are the shapes' own casts to the last bit: each beam's range is
    /// the minimum of `Obstacle::cast_ray` over every obstacle and body along the same direction.
    #[test]
    fn scan_equals_the_shape_casts_bit_for_bit(
        obstacles in prop::collection::vec(crate::obstacle(60.0), 0..40),
        pose in pose(), others in prop::collection::vec(pose(), 0..3),
        range in 5.0..80.0f64, opening in 10.0..360.0f64,
    ) {
        let world = World::new(obstacles);
        let hulls: Vec<VehicleHull> = others.iter().map(|p| VehicleHull::at(p, 1.6, 0.2)).collect();
        let s = Sonar::new(SonarConfig { opening: deg(opening), max_range: range, sectors: 20, beams_per_sector: 3, noise: SonarNoise::default() }).unwrap();
        assert_scan_is_the_shape_casts(&s, &world, &hulls, &pose)?;
    }

    /// Long walls and slabs around the vehicle, beside it, across its bow, with it on an edge
    /// or inside: the corner-bounded beam intervals drop no beam that hits.
    #[test]
    fn walls_are_scanned_as_the_shape_casts_bit_for_bit(
        walls in prop::collection::vec(
            ((-40.0..40.0f64, -40.0..40.0f64), (0.5..200.0f64, 0.2..10.0f64), -3.2..3.2f64),
            1..6,
        ),
        pose in pose(), opening in 10.0..360.0f64,
    ) {
        let obstacles: Vec<Obstacle> = walls
            .iter()
            .map(|&((x, y), (a, b), r)| Obstacle::rect(pose.position + DVec2::new(x, y), DVec2::new(a, b), r).unwrap())
            .collect();
        let world = World::new(obstacles);
        let range = 60.0;
        let s = Sonar::new(SonarConfig { opening: deg(opening), max_range: range, sectors: 64, beams_per_sector: 3, noise: SonarNoise::default() }).unwrap();
        assert_scan_is_the_shape_casts(&s, &world, &[], &pose)?;
    }

    #[test]
    fn scan_is_deterministic_for_a_seed(
        obstacles in prop::collection::vec(crate::obstacle(50.0), 0..20),
        pose in pose(), noise in noise(), seed in any::<u64>(),
    ) {
        let world = World::new(obstacles);
        let s = sonar(60.0, noise);
        let a = s.scan(&world, &[], &pose, &mut rng(seed));
        let b = s.scan(&world, &[], &pose, &mut rng(seed));
        prop_assert_eq!(a, b);
    }

    #[test]
    fn hits_lie_on_their_beams(obstacles in prop::collection::vec(crate::obstacle(50.0), 0..20), pose in pose()) {
        let world = World::new(obstacles);
        let s = sonar(60.0, SonarNoise::default());
        let scan = s.scan(&world, &[], &pose, &mut rng(0));
        for h in &scan.hits {
            let expected = pose.position + heading_vector(pose.heading + s.beam_bearings()[h.beam]) * h.range;
            prop_assert!(h.point_in_world.distance(expected) < 1e-9);
            // An ideal return is on an obstacle's surface.
            let d = world.obstacles().iter().map(|o| o.distance_to_point(h.point_in_world)).fold(f64::INFINITY, f64::min);
            prop_assert!(d < 1e-6, "{d}");
        }
    }
}
