//! Hulls never cover water the ping saw free: generated bent, stepped and concave walls (chains of
//! 2-6 straight segments, each a thin rectangle, with random turns) scanned by the real sonar
//! from random poses, one ping at a time and through the memory.

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, Hull, HullMemory, Obstacle, PerceptionConfig, Pose, Scan, Sonar, SonarConfig, World,
    cluster_hulls, free_water_allowance,
};

/// Thickness of a generated wall, m.
const WALL_THICKNESS: f64 = 2.0;

fn sonar() -> Sonar {
    Sonar::new(SonarConfig::default()).unwrap()
}

/// How far beam `k`'s free segment runs through the hull past its allowance, m (0 when within
/// it), by parry's ray casts (from the sonar forward, and from the segment's end back):
/// independent of the code under test.
fn free_run_excess(scan: &Scan, k: usize, hull: &Hull) -> f64 {
    let origin = scan.pose.position;
    let dir = scan.beam_dirs_in_world()[k];
    let length = scan.beam_ranges[k];
    let Some(t_in) = hull.cast_ray(origin, dir, length) else {
        return 0.0;
    };
    let end = origin + dir * length;
    let back = hull.cast_ray(end, -dir, length).unwrap_or(0.0);
    let inside = (length - t_in - back).max(0.0);
    let beam_width = scan.layout().unwrap().opening() / scan.beam_ranges.len() as f64;
    (inside - free_water_allowance(t_in, beam_width)).max(0.0)
}

/// The farthest any free segment of the scan runs through any of the hulls past its allowance, m
/// (only polygons have an interior to run through).
fn worst_free_run(scan: &Scan, hulls: &[Hull]) -> f64 {
    let mut worst = 0.0f64;
    for hull in hulls.iter().filter(|h| h.vertices().len() >= 3) {
        for k in 0..scan.beam_ranges.len() {
            worst = worst.max(free_run_excess(scan, k, hull));
        }
    }
    worst
}

/// A chain of straight walls from a start point, each turning from the last by its angle; each
/// segment is a rectangle reaching half the thickness past its ends, so the joints are closed.
#[derive(Debug, Clone)]
struct Chain {
    vertices: Vec<DVec2>,
}

impl Chain {
    fn obstacles(&self) -> Vec<Obstacle> {
        self.vertices
            .windows(2)
            .map(|w| {
                let (a, b) = (w[0], w[1]);
                let half = DVec2::new(
                    0.5 * a.distance(b) + 0.5 * WALL_THICKNESS,
                    0.5 * WALL_THICKNESS,
                );
                Obstacle::rect(0.5 * (a + b), half, shoal_geom::heading_of(b - a)).unwrap()
            })
            .collect()
    }

    /// A point on segment `i` at fraction `t`.
    fn point(&self, i: usize, t: f64) -> DVec2 {
        let i = i % (self.vertices.len() - 1);
        self.vertices[i].lerp(self.vertices[i + 1], t)
    }
}

/// Chains of 2-6 segments, 8-40 m long, turning by steps, bends, right angles and U-turns.
fn chain() -> impl Strategy<Value = Chain> {
    let turn = prop_oneof![
        -0.35..0.35f64,                    // bends
        Just(std::f64::consts::FRAC_PI_2), // L, steps
        Just(-std::f64::consts::FRAC_PI_2),
        (1.2..1.9f64), // sharp corners
        (-1.9..-1.2f64),
    ];
    (
        -3.2..3.2f64,
        prop::collection::vec((8.0..40.0f64, turn), 2..=6),
    )
        .prop_map(|(heading, segments)| {
            let mut p = DVec2::ZERO;
            let mut h = heading;
            let mut vertices = vec![p];
            for (length, turn) in segments {
                p += DVec2::from_angle(h) * length;
                vertices.push(p);
                h += turn;
            }
            Chain { vertices }
        })
}

/// A pose looking at the chain: 3-40 m off a point of it, on either side, facing that point give
/// or take 60 degrees. `None` when it falls inside a wall.
fn pose_near(chain: &Chain, world: &World, pick: (usize, f64, f64, f64, f64)) -> Option<Pose> {
    let (segment, t, off, side, aim) = pick;
    let target = chain.point(segment, t);
    let i = segment % (chain.vertices.len() - 1);
    let along = (chain.vertices[i + 1] - chain.vertices[i]).normalize();
    let position = target + along.perp() * side.signum() * off;
    if world.obstacles().iter().any(|o| o.contains(position)) {
        return None;
    }
    let heading = shoal_geom::heading_of(target - position) + aim;
    Some(Pose::new(position, heading))
}

fn pick() -> impl Strategy<Value = (usize, f64, f64, f64, f64)> {
    (
        0..6usize,
        0.0..1.0f64,
        3.0..40.0f64,
        -1.0..1.0f64,
        -1.05..1.05f64,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// One ping: no free segment runs through a hull deeper than the tolerance, and every return
    /// lies in or on a hull.
    #[test]
    fn hulls_of_one_ping_keep_out_of_its_free_water(chain in chain(), pick in pick()) {
        let world = World::new(chain.obstacles());
        let Some(pose) = pose_near(&chain, &world, pick) else { return Ok(()) };
        let scan = sonar().scan(&world, &[], &pose, &mut ChaCha8Rng::seed_from_u64(0));
        let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
        let worst = worst_free_run(&scan, &hulls);
        prop_assert!(worst <= 1e-6, "a free segment runs {worst} m too far through a hull");
        for hit in &scan.hits {
            let d = hulls.iter().map(|h| h.distance_to_point(hit.point_in_world)).fold(f64::INFINITY, f64::min);
            prop_assert!(d < 1e-6, "return {:?} is {d} m from every hull", hit.point_in_world);
        }
        // Same inputs, same hulls, bit for bit.
        let again = cluster_hulls(&scan, &PerceptionConfig::default());
        prop_assert_eq!(bits(&hulls), bits(&again));
    }

    /// Several pings through the memory, from poses along and around the chain: after each, no
    /// free segment of that ping runs through a remembered hull deeper than the tolerance, and
    /// each of its returns lies within the merge simplification of a remembered hull, but for a
    /// small piece (one return, or two within the link distance) that waits for a later ping to confirm it.
    #[test]
    fn memory_keeps_out_of_the_latest_free_water(
        chain in chain(),
        picks in prop::collection::vec(pick(), 2..8),
    ) {
        let world = World::new(chain.obstacles());
        let sonar = sonar();
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
        let mut t = 0.0;
        for pick in picks {
            let Some(pose) = pose_near(&chain, &world, pick) else { continue };
            let scan = sonar.scan(&world, &[], &pose, &mut rng);
            memory.update(t, &scan);
            t += 0.5;
            let worst = worst_free_run(&scan, memory.hulls());
            prop_assert!(worst <= 1e-6, "a free segment runs {worst} m too far through a remembered hull at t = {t}");
            // Small pieces wait for a later ping to confirm them.
            let small: Vec<Hull> = cluster_hulls(&scan, &PerceptionConfig::default())
                .into_iter()
                .filter(|h| match h.vertices() {
                    [_] => true,
                    [a, b] => a.distance(*b) <= PerceptionConfig::default().link_distance,
                    _ => false,
                })
                .collect();
            for hit in &scan.hits {
                let d = memory.hulls().iter().map(|h| h.distance_to_point(hit.point_in_world)).fold(f64::INFINITY, f64::min);
                let waits = small.iter().any(|h| h.distance_to_point(hit.point_in_world) < 1e-9);
                prop_assert!(d <= Hull::SIMPLIFY_TOLERANCE + 1e-6 || waits, "return {:?} is {d} m from every remembered hull", hit.point_in_world);
            }
            prop_assert!(memory.hulls().len() <= HullMemory::MAX_HULLS);
        }
    }

    /// Convex obstacles seen from outside (any of the generated kinds but the star-shaped
    /// outlines), and the obstacles of generated worlds, obey the rule too.
    #[test]
    fn hulls_of_any_world_keep_out_of_its_free_water(
        obstacles in prop::collection::vec(crate::obstacle(40.0), 1..6),
        x in -60.0..60.0f64, y in -60.0..60.0f64, heading in -3.2..3.2f64,
    ) {
        let world = World::new(obstacles);
        let position = DVec2::new(x, y);
        prop_assume!(!world.obstacles().iter().any(|o| o.contains(position)));
        let scan = sonar().scan(&world, &[], &Pose::new(position, heading), &mut ChaCha8Rng::seed_from_u64(0));
        let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
        let worst = worst_free_run(&scan, &hulls);
        prop_assert!(worst <= 1e-6, "a free segment runs {worst} m too far through a hull");
    }

    /// A straight wall (one rectangle) in front of the sonar is one hull, however it is seen.
    #[test]
    fn a_straight_wall_is_one_hull(
        length in 10.0..40.0f64, rotation in -3.2..3.2f64,
        off in 5.0..30.0f64, along in -0.5..0.5f64, aim in -0.5..0.5f64,
    ) {
        let wall = Obstacle::rect(DVec2::ZERO, DVec2::new(0.5 * length, 1.0), rotation).unwrap();
        let axis = DVec2::from_angle(rotation);
        let target = axis * along * length;
        let position = target + axis.perp() * (off + 1.0);
        let heading = shoal_geom::heading_of(target - position) + aim;
        let scan = sonar().scan(&World::new(vec![wall]), &[], &Pose::new(position, heading), &mut ChaCha8Rng::seed_from_u64(0));
        prop_assume!(!scan.hits.is_empty());
        let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
        prop_assert_eq!(hulls.len(), 1, "{:?}", hulls.iter().map(|h| h.vertices().to_vec()).collect::<Vec<_>>());
    }

    /// A cylinder seen from outside is never split for free water: where its returns link, they
    /// are one hull (pieces split for free water share the return where they meet; clusters the
    /// link distance separates, at the grazing silhouette of a large one, share none).
    #[test]
    fn a_cylinder_is_not_split(radius in 1.0..20.0f64, off in 3.0..35.0f64, bearing in -3.2..3.2f64, aim in -0.9..0.9f64) {
        let position = DVec2::from_angle(bearing) * (radius + off);
        let heading = shoal_geom::heading_of(-position) + aim;
        let world = World::new(vec![Obstacle::circle(DVec2::ZERO, radius).unwrap()]);
        let scan = sonar().scan(&world, &[], &Pose::new(position, heading), &mut ChaCha8Rng::seed_from_u64(0));
        let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
        for (i, a) in hulls.iter().enumerate() {
            for b in &hulls[i + 1..] {
                prop_assert!(!a.vertices().iter().any(|v| b.vertices().contains(v)), "split: {:?} and {:?}", a.vertices(), b.vertices());
            }
        }
    }
}

fn bits(hulls: &[Hull]) -> Vec<Vec<(u64, u64)>> {
    hulls
        .iter()
        .map(|h| {
            h.vertices()
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect()
        })
        .collect()
}

/// The narrow waterway's step from the 60 m to the 40 m section (walls as in the scenario): a
/// vehicle 12 m from the wall before the step, turned 23 degrees toward it, saw the returns of
/// wall and step as one hull whose edge cut across the inside corner, 1.5 m nearer than the
/// nearest wall (8.7 m for 10.2 m at 10 m before the step). Now every piece, in one ping or
/// remembered, keeps within the allowance of the true walls.
#[test]
fn the_step_into_a_narrower_section_is_not_cut_across() {
    let world = World::new(vec![
        Obstacle::rect(DVec2::new(75.0, 40.0), DVec2::new(75.0, 10.0), 0.0).unwrap(),
        Obstacle::rect(DVec2::new(225.0, 30.0), DVec2::new(75.0, 10.0), 0.0).unwrap(),
    ]);
    let s = sonar();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let nearest = |hulls: &[Hull], p: DVec2| {
        hulls
            .iter()
            .map(|h| h.distance_to_point(p))
            .fold(f64::INFINITY, f64::min)
    };
    let (mut worst_single, mut worst_memory, mut worst_old) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..=60 {
        // Along y = 18, 12 m from the 60 m section's wall, up to 5 m before the step at x = 150.
        let pose = Pose::new(DVec2::new(100.0 + 0.75 * k as f64, 18.0), 0.4);
        let scan = s.scan(&world, &[], &pose, &mut rng);
        memory.update(0.5 * k as f64, &scan);
        let truth = world
            .obstacles()
            .iter()
            .map(|o| o.distance_to_point(pose.position))
            .fold(f64::INFINITY, f64::min);
        let pieces = cluster_hulls(&scan, &PerceptionConfig::default());
        worst_single = worst_single.max(truth - nearest(&pieces, pose.position));
        worst_memory = worst_memory.max(truth - nearest(memory.hulls(), pose.position));
        // What used to be perceived: one hull of all the returns.
        let all: Vec<DVec2> = scan.hits.iter().map(|h| h.point_in_world).collect();
        let old = Hull::from_points(&all).unwrap();
        worst_old = worst_old.max(truth - old.distance_to_point(pose.position));
    }
    assert!(
        worst_old > 1.5,
        "the one hull was only {worst_old} m too near"
    );
    assert!(
        worst_single <= 0.5,
        "a piece is {worst_single} m nearer than the walls"
    );
    assert!(
        worst_memory <= 0.5,
        "a remembered hull is {worst_memory} m nearer than the walls"
    );
}

/// A sonar's false returns in open water (clutter, one beam in twenty) seldom come back to the
/// same place: held until a later ping confirms them, few become obstacles; taken at their word,
/// nearly every one would.
#[test]
fn lone_false_returns_wait_for_a_confirmation_that_seldom_comes() {
    let mut config = SonarConfig::default();
    config.noise.clutter_probability = 0.05;
    let sonar = Sonar::new(config).unwrap();
    let world = World::new(Vec::new());
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let mut false_returns = 0;
    for k in 0..20 {
        let scan = sonar.scan(&world, &[], &pose, &mut rng);
        false_returns += scan.hits.len();
        memory.update(0.5 * k as f64, &scan);
    }
    assert!(false_returns > 100, "{false_returns}");
    let remembered: usize = memory.hulls().iter().map(|h| h.vertices().len()).sum();
    assert!(
        remembered * 10 < false_returns,
        "{remembered} of {false_returns} false returns remembered"
    );
}

/// A real obstacle's lone return (a post seen by one beam) is confirmed by the next ping.
#[test]
fn a_lone_return_seen_again_is_remembered() {
    let world = World::new(vec![Obstacle::circle(DVec2::new(55.0, 0.3), 0.1).unwrap()]);
    let sonar = sonar();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let scan = sonar.scan(&world, &[], &pose, &mut rng);
    let fresh = cluster_hulls(&scan, &PerceptionConfig::default());
    assert!(
        matches!(fresh.as_slice(), [h] if h.vertices().len() == 1),
        "{fresh:?}"
    );
    memory.update(0.0, &scan);
    assert!(memory.hulls().is_empty());
    memory.update(0.5, &sonar.scan(&world, &[], &pose, &mut rng));
    assert_eq!(memory.hulls().len(), 1);
}

/// A vehicle creeping up a 23 m channel through clutter (one beam in fifty): false returns close
/// ahead of it, where every beam lands within a few metres of every other, used to confirm one
/// another, and the memory filled with them until the walls beside the vehicle were forgotten.
/// Water the previous ping saw free holds no obstacle a lone return can claim: no false obstacle
/// comes near the vehicle, and the walls stay remembered.
#[test]
fn clutter_close_ahead_does_not_confirm_itself_or_crowd_out_the_walls() {
    let world = World::new(vec![
        Obstacle::rect(DVec2::new(100.0, 21.5), DVec2::new(150.0, 10.0), 0.0).unwrap(),
        Obstacle::rect(DVec2::new(100.0, -21.5), DVec2::new(150.0, 10.0), 0.0).unwrap(),
    ]);
    let mut config = SonarConfig::default();
    config.noise.clutter_probability = 0.02;
    let sonar = Sonar::new(config).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    let (mut nearest_false, mut worst_wall) = (f64::INFINITY, 0.0f64);
    for k in 0..600 {
        // 0.1 m per ping, weaving by 30 degrees so the walls leave and enter the fan.
        let heading = 0.5 * (0.02 * k as f64).sin();
        let pose = Pose::new(DVec2::new(0.1 * k as f64, 0.0), heading);
        let scan = sonar.scan(&world, &[], &pose, &mut rng);
        memory.update(0.5 * k as f64, &scan);
        if k < 60 {
            continue;
        }
        let p = pose.position;
        for h in memory.hulls() {
            // A hull with a vertex 2 m or more off the walls holds a false return.
            if h.vertices().iter().any(|v| v.y.abs() < 9.5) {
                nearest_false = nearest_false.min(h.distance_to_point(p));
            }
        }
        let perceived = memory
            .hulls()
            .iter()
            .map(|h| h.distance_to_point(p))
            .fold(f64::INFINITY, f64::min);
        // The walls are 11.5 m away: the memory must see one within 1 m of that.
        worst_wall = worst_wall.max(perceived.min(20.0) - 11.5);
    }
    assert!(
        nearest_false > 5.0,
        "a false obstacle was remembered {nearest_false:.1} m from the vehicle"
    );
    assert!(
        worst_wall < 1.0,
        "the nearest wall was perceived {worst_wall:.1} m farther than it is"
    );
}

/// Past `MAX_HULLS` the farthest hulls are forgotten, not the least recently seen: a wall 12 m
/// abeam, seen once before the vehicle turned to look over a field of 168 posts, moving to and
/// fro along the wall, is what the next decisions need, and a wall out of the fan is not seen again
/// however near it is.
#[test]
fn a_full_memory_forgets_the_farthest_hulls_first() {
    let mut obstacles =
        vec![Obstacle::rect(DVec2::new(0.0, 13.0), DVec2::new(60.0, 1.0), 0.0).unwrap()];
    for i in 0..21 {
        for j in 0..8 {
            let c = DVec2::new(-60.0 + 6.0 * i as f64, -12.0 - 6.0 * j as f64);
            obstacles.push(Obstacle::circle(c, 1.0).unwrap());
        }
    }
    let world = World::new(obstacles);
    let sonar = sonar();
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let mut memory = HullMemory::new(PerceptionConfig::default()).unwrap();
    // The nearest remembered hull north of `at` (the posts are all south of the track).
    let wall_gap = |memory: &HullMemory, at: DVec2| {
        memory
            .hulls()
            .iter()
            .filter(|h| h.vertices().iter().all(|v| v.y > 0.0))
            .map(|h| h.distance_to_point(at))
            .fold(f64::INFINITY, f64::min)
    };
    let mut at = DVec2::ZERO;
    let north = Pose::new(at, std::f64::consts::FRAC_PI_2);
    memory.update(0.0, &sonar.scan(&world, &[], &north, &mut rng));
    assert!((wall_gap(&memory, at) - 12.0).abs() < 0.5);
    let mut full = false;
    for k in 1..=20 {
        // Back and forth along the wall, looking south over the posts this way and that.
        at = DVec2::new(10.0 * (0.7 * k as f64).sin(), 0.0);
        let heading = (-90.0 + 40.0 * (1.3 * k as f64).sin()).to_radians();
        let south = Pose::new(at, heading);
        memory.update(0.5 * k as f64, &sonar.scan(&world, &[], &south, &mut rng));
        full |= memory.hulls().len() == HullMemory::MAX_HULLS;
    }
    assert!(
        full,
        "the memory never filled: {} hulls",
        memory.hulls().len()
    );
    assert!(
        (wall_gap(&memory, at) - 12.0).abs() < 0.5,
        "the wall 12 m abeam was forgotten: nearest hull {:.1} m",
        wall_gap(&memory, at)
    );
}

/// Two walls meeting in a point toward the sonar, with a gap of about a metre at the point: the
/// returns either side of the gap lie within the link distance, so they are one cluster, and
/// the chain they make turns toward the sonar at every return, yet the beams through the gap
/// saw far past. A cluster with a gap is no gapless chain: its hull must be split where those
/// beams ran, not kept whole over the water they saw.
#[test]
fn a_gap_in_a_chain_that_faces_the_sonar_splits_it() {
    let wall = |a: DVec2, b: DVec2| {
        let half = DVec2::new(0.5 * a.distance(b), 0.25);
        Obstacle::rect(0.5 * (a + b), half, shoal_geom::heading_of(b - a)).unwrap()
    };
    for gap in [0.8, 1.0, 1.4] {
        let world = World::new(vec![
            wall(
                DVec2::new(30.0, 0.5 * gap),
                DVec2::new(37.0, 0.5 * gap + 7.0),
            ),
            wall(
                DVec2::new(30.0, -0.5 * gap),
                DVec2::new(37.0, -0.5 * gap - 7.0),
            ),
        ]);
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let scan = sonar().scan(&world, &[], &pose, &mut ChaCha8Rng::seed_from_u64(0));
        // The set-up holds: a beam through the gap saw past the walls.
        let through = (0..scan.beam_ranges.len()).any(|k| {
            let d = scan.beam_dirs_in_world()[k];
            !scan.beam_hit[k] && (d.y / d.x).abs() * 30.0 < 0.5 * gap
        });
        assert!(through, "gap {gap}: no beam saw through");
        let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
        let worst = worst_free_run(&scan, &hulls);
        assert!(
            worst == 0.0,
            "gap {gap}: a free segment runs {worst} m through a hull"
        );
        // Both walls are still seen.
        assert!(hulls.iter().any(|h| h.centroid().y > 0.0));
        assert!(hulls.iter().any(|h| h.centroid().y < 0.0));
    }
}

/// A fence of thin posts along two straight arms that meet in a point toward the sonar, one post
/// on every other beam: each return has a beam between it and the next that saw far past, the
/// posts lie within the link distance of each other (one cluster), and the returns lie on the
/// arms, so the chain turns toward the sonar at every return. Only the beams between the posts
/// say that the water behind the point is free: the cluster is no gapless chain, and its hull
/// must be split where they ran.
#[test]
fn a_fence_seen_on_every_other_beam_is_not_a_gapless_chain() {
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let empty = sonar().scan(
        &World::new(vec![]),
        &[],
        &pose,
        &mut ChaCha8Rng::seed_from_u64(0),
    );
    let dirs = empty.beam_dirs_in_world().to_vec();
    let middle = dirs.len() / 2;
    const POST: f64 = 0.08;
    // The arms run back from (30, 0) at 45 degrees either way: a beam at angle a off the axis
    // meets them at 30 / (cos a - |sin a|). Each post is centred a radius past that point on its
    // beam, so its return lies on the arm.
    let posts: Vec<Obstacle> = (-10i64..=10)
        .map(|j| {
            let d = dirs[(middle as i64 + 2 * j) as usize];
            let on_arm = 30.0 / (d.x - d.y.abs());
            Obstacle::circle(d * (on_arm + POST), POST).unwrap()
        })
        .collect();
    let world = World::new(posts);
    let scan = sonar().scan(&world, &[], &pose, &mut ChaCha8Rng::seed_from_u64(0));
    let hits: Vec<usize> = scan.hits.iter().map(|h| h.beam).collect();
    assert_eq!(hits.len(), 21, "one return per post: {hits:?}");
    assert!(hits.windows(2).all(|w| w[1] == w[0] + 2), "{hits:?}");
    let hulls = cluster_hulls(&scan, &PerceptionConfig::default());
    let worst = worst_free_run(&scan, &hulls);
    assert!(
        worst == 0.0,
        "a free segment runs {worst} m through a hull of {hulls:?}"
    );
}
