use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, HullMemory, Obstacle, PerceptionConfig, Pose, Sonar, SonarConfig, VehicleHull, World,
    cluster_hulls, cluster_hulls_excluding,
};

fn sonar() -> Sonar {
    Sonar::new(SonarConfig {
        max_range: 60.0,
        sectors: 32,
        ..SonarConfig::default()
    })
    .unwrap()
}

#[test]
fn two_separate_obstacles_give_two_hulls() {
    let world = World::new(vec![
        Obstacle::circle(DVec2::new(30.0, 12.0), 4.0).unwrap(),
        Obstacle::circle(DVec2::new(30.0, -12.0), 4.0).unwrap(),
    ]);
    let scan = sonar().scan(
        &world,
        &[],
        &Pose::default(),
        &mut ChaCha8Rng::seed_from_u64(0),
    );
    let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
    assert_eq!(hulls.len(), 2);
    for h in &hulls {
        // Each hull lies on its circle's visible face.
        let c = if h.centroid().y > 0.0 {
            DVec2::new(30.0, 12.0)
        } else {
            DVec2::new(30.0, -12.0)
        };
        for v in h.vertices() {
            assert!((v.distance(c) - 4.0).abs() < 1e-6);
        }
    }
    assert!(hulls[0].gap(&hulls[1]) > 15.0);
}

#[test]
fn memory_keeps_an_obstacle_after_it_leaves_the_fan_then_forgets_it() {
    let world = World::new(vec![Obstacle::circle(DVec2::new(20.0, 0.0), 3.0).unwrap()]);
    let config = PerceptionConfig {
        memory_s: 10.0,
        ..PerceptionConfig::default()
    };
    let mut memory = HullMemory::new(config).unwrap();
    let s = sonar();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    memory.update(0.0, &s.scan(&world, &[], &Pose::default(), &mut rng));
    assert_eq!(memory.hulls().len(), 1);
    // Seen again a little later from a slightly different place: still one obstacle, merged.
    memory.update(
        1.0,
        &s.scan(
            &world,
            &[],
            &Pose::new(DVec2::new(2.0, 3.0), -0.1),
            &mut rng,
        ),
    );
    assert_eq!(memory.hulls().len(), 1);
    assert_eq!(memory.sightings()[0].first_seen_s, 0.0);
    assert_eq!(memory.sightings()[0].last_seen_s, 1.0);
    // Turned away (the obstacle is behind the fan): remembered while within the memory time ...
    let away = Pose::new(DVec2::ZERO, std::f64::consts::PI);
    memory.update(5.0, &s.scan(&world, &[], &away, &mut rng));
    assert_eq!(memory.hulls().len(), 1);
    // ... and forgotten after it.
    memory.update(11.5, &s.scan(&world, &[], &away, &mut rng));
    assert!(memory.hulls().is_empty());
}

#[test]
fn a_body_that_moved_away_is_forgotten_when_seen_through() {
    let s = sonar();
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let other = VehicleHull::at(&Pose::new(DVec2::new(15.0, 0.0), 1.57), 1.6, 0.2);
    // A body this small is remembered once a second ping confirms it.
    for t in [0.0, 0.5] {
        memory.update(
            t,
            &s.scan(&World::default(), &[other], &Pose::default(), &mut rng),
        );
    }
    assert_eq!(memory.hulls().len(), 1);
    // It left: the sonar now looks through where it was.
    memory.update(
        1.0,
        &s.scan(&World::default(), &[], &Pose::default(), &mut rng),
    );
    assert!(memory.hulls().is_empty());
}

#[test]
fn bad_perception_parameters_are_refused() {
    let bad = PerceptionConfig {
        link_distance: f64::NAN,
        ..PerceptionConfig::default()
    };
    assert!(HullMemory::new(bad).is_err());
    let bad = PerceptionConfig {
        memory_s: -1.0,
        ..PerceptionConfig::default()
    };
    assert!(HullMemory::new(bad).is_err());
    // The incidence limit is an angle strictly between 0 and 90 degrees.
    for min_incidence in [0.0, -0.2, std::f64::consts::FRAC_PI_2, 2.0] {
        let bad = PerceptionConfig {
            min_incidence,
            ..PerceptionConfig::default()
        };
        assert!(HullMemory::new(bad).is_err(), "{min_incidence}");
    }
    for min_incidence in [1e-3, 0.3, std::f64::consts::FRAC_PI_2 - 1e-3] {
        let good = PerceptionConfig {
            min_incidence,
            ..PerceptionConfig::default()
        };
        assert!(HullMemory::new(good).is_ok(), "{min_incidence}");
    }
}

#[test]
fn a_far_oblique_wall_stays_one_obstacle() {
    // Coarse beams (39 over 130 deg, 3.3 deg apart) on a wall 50 m away at 30 deg to the beams:
    // neighbouring returns are several metres apart, yet it is one obstacle.
    let wall = Obstacle::rect(DVec2::new(50.0, -15.0), DVec2::new(2.0, 14.0), 0.5).unwrap();
    let world = World::new(vec![wall]);
    let s = Sonar::new(SonarConfig {
        max_range: 80.0,
        sectors: 13,
        ..SonarConfig::default()
    })
    .unwrap();
    let scan = s.scan(
        &world,
        &[],
        &Pose::default(),
        &mut ChaCha8Rng::seed_from_u64(0),
    );
    assert!(scan.hits.len() >= 4);
    let spread = scan
        .hits
        .windows(2)
        .map(|w| w[0].point_in_world.distance(w[1].point_in_world))
        .fold(0.0, f64::max);
    assert!(
        spread > 3.0,
        "the test needs returns farther apart than the fixed link distance: {spread}"
    );
    assert_eq!(cluster_hulls(&scan, &PerceptionConfig::default()).len(), 1);
    // The fixed distance alone would split it.
    let fixed = PerceptionConfig {
        min_incidence: 1e-6,
        ..PerceptionConfig::default()
    };
    assert!(cluster_hulls(&scan, &fixed).len() > 1);
}

#[test]
fn a_moving_body_does_not_leave_a_trail() {
    // A vehicle crossing 20 m ahead: each ping's returns would merge into the last one's hull if
    // the part of it the sonar now sees through were kept.
    let s = sonar();
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for k in 0..20 {
        let t = k as f64 * 0.5;
        let other = VehicleHull::at(
            &Pose::new(DVec2::new(20.0, -10.0 + 0.75 * k as f64), 1.57),
            1.6,
            0.2,
        );
        memory.update(
            t,
            &s.scan(&World::default(), &[other], &Pose::default(), &mut rng),
        );
        for h in memory.hulls() {
            let extent = h
                .vertices()
                .iter()
                .map(|v| v.distance(h.centroid()))
                .fold(0.0, f64::max);
            assert!(
                extent < 2.5,
                "a hull of {extent} m around {:?} at t = {t}",
                h.centroid()
            );
        }
    }
}

#[test]
fn a_static_obstacle_stays_remembered_while_passing_it() {
    // Driving past a cylinder: it must stay in memory (not be seen through) all along.
    let world = World::new(vec![Obstacle::circle(DVec2::new(30.0, 12.0), 5.0).unwrap()]);
    let s = sonar();
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for k in 0..80 {
        let pose = Pose::new(DVec2::new(k as f64 * 0.75, 0.0), 0.0);
        memory.update(k as f64 * 0.5, &s.scan(&world, &[], &pose, &mut rng));
        if k > 0 {
            assert_eq!(memory.hulls().len(), 1, "at x = {}", pose.position.x);
        }
    }
}

#[test]
fn a_wall_passed_alongside_is_remembered_whole() {
    // A 60 m face at x = 150 passed heading south 13 m off it: the memory must keep the whole
    // stretch already seen, not just the latest returns.
    let wall = Obstacle::rect(DVec2::new(170.0, 5.0), DVec2::new(20.0, 30.0), 0.0).unwrap();
    let world = World::new(vec![wall]);
    let s = Sonar::new(SonarConfig {
        max_range: 60.0,
        sectors: 64,
        ..SonarConfig::default()
    })
    .unwrap();
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    for k in 0..60 {
        let pose = Pose::new(DVec2::new(137.0, 40.0 - k as f64 * 0.8), -1.45);
        memory.update(k as f64 * 0.5, &s.scan(&world, &[], &pose, &mut rng));
    }
    let ys: Vec<f64> = memory
        .hulls()
        .iter()
        .flat_map(|h| h.vertices().iter().map(|v| v.y))
        .collect();
    let (lo, hi) = ys
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
            (a.min(y), b.max(y))
        });
    assert!(hi - lo > 40.0, "remembered only y in [{lo:.1}, {hi:.1}]");
}

/// Two returns link into one obstacle within the link distance, or, on neighbouring beams,
/// within the adaptive breakpoint (the spacing a surface at the incidence limit gives at that
/// range); never farther apart, and not adaptively across a beam that saw between them.
#[test]
fn returns_link_within_the_link_distance_or_on_neighbouring_beams_the_breakpoint() {
    let sonar = Sonar::new(SonarConfig {
        max_range: 150.0,
        ..SonarConfig::default()
    })
    .unwrap();
    let bearings = sonar.beam_bearings().to_vec();
    let config = PerceptionConfig::default();
    const SPECK: f64 = 0.05;
    // The hulls of one ping of two specks whose returns are on beams `a` < `b` at ranges `ha`
    // and `hb` (a beam through a speck's centre returns from its near side).
    let pieces = |a: usize, ha: f64, b: usize, hb: f64| {
        let speck = |j: usize, h: f64| {
            let r = h + SPECK;
            Obstacle::circle(
                DVec2::new(r * bearings[j].cos(), r * bearings[j].sin()),
                SPECK,
            )
            .unwrap()
        };
        let world = World::new(vec![speck(a, ha), speck(b, hb)]);
        let scan = sonar.scan(
            &world,
            &[],
            &Pose::default(),
            &mut ChaCha8Rng::seed_from_u64(0),
        );
        let beams: Vec<usize> = scan.hits.iter().map(|h| h.beam).collect();
        assert_eq!(beams, vec![a, b]);
        let d = scan.hits[0]
            .point_in_world
            .distance(scan.hits[1].point_in_world);
        (cluster_hulls(&scan, &config).len(), d)
    };
    let k = 90;
    let w = bearings[k] - bearings[k + 1];
    let link = config.link_distance;
    // Four beams apart, at one range, a little beyond the link distance: two obstacles.
    let h = 1.027 * link / (2.0 * (2.0 * w).sin());
    let (n, d) = pieces(k, h, k + 4, h);
    assert!(d > link && d < 1.05 * link, "{d}");
    assert_eq!(n, 2, "{d} m apart across three beams that saw nothing");
    // ... and a little within it: one.
    let h = 0.97 * link / (2.0 * (2.0 * w).sin());
    assert_eq!(pieces(k, h, k + 4, h).0, 1);
    // Neighbouring beams far out: the breakpoint grows with the range of the first return.
    let h1 = 100.0;
    let adaptive = h1 * w.sin() / (config.min_incidence - w).sin();
    assert!(adaptive > 1.4 * link, "{adaptive}");
    let second = |d: f64| h1 * w.cos() + (d * d - (h1 * w.sin()).powi(2)).sqrt();
    let (n, d) = pieces(k, h1, k + 1, second(0.95 * adaptive));
    assert!(d > link, "{d}");
    assert_eq!(
        n, 1,
        "{d} m apart on neighbouring beams, within {adaptive} m"
    );
    let (n, d) = pieces(k, h1, k + 1, second(1.15 * adaptive));
    assert_eq!(
        n, 2,
        "{d} m apart on neighbouring beams, beyond {adaptive} m"
    );
    // The same spacing across a beam that saw between them is not linked adaptively.
    let (n, d) = pieces(k, h1, k + 2, second(0.95 * adaptive));
    assert!(d > link, "{d}");
    assert_eq!(n, 2, "{d} m apart across a beam that saw nothing");
}

/// Returns within the masking radius of a known vehicle's place are left out of the obstacles,
/// and only those: one just outside it still makes an obstacle.
#[test]
fn returns_near_a_known_vehicle_are_masked_and_only_those() {
    let world = World::new(vec![Obstacle::circle(DVec2::new(30.0, 0.0), 2.0).unwrap()]);
    let scan = sonar().scan(
        &world,
        &[],
        &Pose::default(),
        &mut ChaCha8Rng::seed_from_u64(0),
    );
    let config = PerceptionConfig::default();
    assert_eq!(cluster_hulls(&scan, &config).len(), 1);
    // The nearest return is at 28 m; every return lies within 2.9 m of (29, 0).
    let near = DVec2::new(29.0, 0.0);
    let farthest = scan
        .hits
        .iter()
        .map(|h| h.point_in_world.distance(near))
        .fold(0.0, f64::max);
    assert!(farthest < 2.9, "{farthest}");
    assert!(cluster_hulls_excluding(&scan, &config, &[near], 3.0).is_empty());
    // Masked from farther off, 6 m away with a 4.5 m radius: none of them is within it.
    let far = DVec2::new(22.0, 0.0);
    let nearest = scan
        .hits
        .iter()
        .map(|h| h.point_in_world.distance(far))
        .fold(f64::INFINITY, f64::min);
    assert!(nearest > 4.5 && nearest < 6.5, "{nearest}");
    assert_eq!(
        cluster_hulls_excluding(&scan, &config, &[far], 4.5).len(),
        1
    );
    assert!(cluster_hulls_excluding(&scan, &config, &[far], nearest + 4.0).is_empty());
}
