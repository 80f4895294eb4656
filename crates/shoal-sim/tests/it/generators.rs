//! `world.generator`: the bundled generated scenes validate and follow the run's seed; every
//! family keeps its path guarantee over seeds and parameters (property tests, each checked
//! independently of the generator's own construction); bad parameters are refused by name.

use proptest::prelude::*;
use shoal_sim::scenario::generate::{ChannelLayout, Layout, ScatterLayout, SectionKind};
use shoal_sim::scenario::raw::RawGenerator;
use shoal_sim::shoal_geom::{DVec2, ObstacleShape, World};
use shoal_sim::{Override, Scenario, ScenarioError};

use crate::scenario_path;

const GENERATED: &[&str] = &[
    "gen-channel-triangle",
    "gen-channel-current-triangle",
    "gen-clutter-single",
    "gen-clutter-triangle",
    "gen-mixed-single",
    "gen-mixed-triangle",
    "gen-mixed-five",
];

fn load(name: &str, seed: u64) -> Scenario {
    let o = Override::new("seed", seed.to_string());
    Scenario::load_with(&scenario_path(name), &[o]).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Every coordinate of every obstacle, as bits: equal when the worlds are the same to the bit.
fn world_bits(s: &Scenario) -> Vec<u64> {
    let mut bits = Vec::new();
    for o in s.world.obstacles() {
        match o.shape() {
            ObstacleShape::Circle { center, radius } => {
                bits.extend([center.x, center.y, *radius].map(f64::to_bits));
            }
            ObstacleShape::Rect {
                center,
                half_extents,
                rotation,
            } => bits.extend(
                [
                    center.x,
                    center.y,
                    half_extents.x,
                    half_extents.y,
                    *rotation,
                ]
                .map(f64::to_bits),
            ),
            ObstacleShape::Polygon { vertices } => {
                bits.extend(vertices.iter().flat_map(|v| [v.x.to_bits(), v.y.to_bits()]));
            }
        }
        bits.push(u64::MAX);
    }
    bits
}

fn channel(s: &Scenario) -> &ChannelLayout {
    match &s.generated {
        Some(Layout::Channel(c)) => c,
        other => panic!("{}: not a channel: {other:?}", s.name),
    }
}

fn scatter(s: &Scenario) -> &ScatterLayout {
    match &s.generated {
        Some(Layout::Scatter(c)) => c,
        other => panic!("{}: not a scattered field: {other:?}", s.name),
    }
}

/// Points every `step` metres along a polyline, its vertices included.
fn samples(path: &[DVec2], step: f64) -> Vec<DVec2> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        let n = (w[0].distance(w[1]) / step).ceil().max(1.0) as usize;
        out.extend((0..n).map(|k| w[0].lerp(w[1], k as f64 / n as f64)));
    }
    out.extend(path.last());
    out
}

fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-300)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

fn polyline_distance(p: DVec2, line: &[DVec2]) -> f64 {
    line.windows(2)
        .map(|w| point_segment_distance(p, w[0], w[1]))
        .fold(f64::INFINITY, f64::min)
}

/// The nearest obstacle's distance from `p` if it is within `radius` (through the world's
/// broad phase; each distance is the obstacle's exact one).
fn clearance_at(world: &World, p: DVec2, radius: f64) -> f64 {
    world.nearest(p, radius).map_or(f64::INFINITY, |(_, d)| d)
}

/// The disc of `radius` fits at every point of `path` (sampled every 0.25 m, which the paths'
/// margins between samples cover), and the path runs from `from` to `to`.
fn assert_disc_travels(world: &World, path: &[DVec2], radius: f64, from: DVec2, to: DVec2) {
    assert_eq!(path.first(), Some(&from));
    assert_eq!(path.last(), Some(&to));
    for p in samples(path, 0.25) {
        let d = clearance_at(world, p, radius);
        assert!(
            d >= radius - 1e-6,
            "at ({:.3}, {:.3}) the nearest obstacle is {d:.6} m away (clearance {radius} m)",
            p.x,
            p.y
        );
    }
}

/// `path` never turns tighter than `radius`: from `heading` at its start, the heading changes by
/// at most a step's length over the radius between one step and the next (the last step, onto
/// the goal, aside).
fn assert_turns_no_tighter(path: &[DVec2], heading: f64, radius: f64) {
    let n = path.len();
    assert!(n >= 3, "a path of {n} points");
    let mut h = heading;
    for k in 0..n - 2 {
        let step = path[k + 1] - path[k];
        let next = step.y.atan2(step.x);
        let turn = shoal_sim::shoal_geom::angle_diff(next, h).abs();
        assert!(
            turn <= step.length() / radius + 1e-9,
            "at ({:.2}, {:.2}) the path turns {:.3} deg in {:.3} m (radius {radius} m)",
            path[k].x,
            path[k].y,
            turn.to_degrees(),
            step.length()
        );
        h = next;
    }
}

#[test]
fn every_generated_scenario_validates_and_draws_its_world_from_the_run_seed() {
    for name in GENERATED {
        let a = load(name, 1);
        assert!(a.seeded_parts().contains(&"world.generator"), "{name}");
        assert!(a.generated.is_some(), "{name}");
        assert!(!a.world.obstacles().is_empty(), "{name}");
        let again = load(name, 1);
        assert_eq!(
            world_bits(&a),
            world_bits(&again),
            "{name}: same seed, same world"
        );
        assert_eq!(a.hash(), again.hash(), "{name}");
        let b = load(name, 2);
        assert_ne!(
            world_bits(&a),
            world_bits(&b),
            "{name}: another seed, another world"
        );
    }
}

#[test]
fn the_generated_current_follows_the_seed_and_keeps_the_world() {
    let with = load("gen-channel-current-triangle", 3);
    let without = load("gen-channel-triangle", 3);
    assert_eq!(world_bits(&with), world_bits(&without));
    let speed = with.current.speed();
    assert!(speed > 0.0 && speed <= 0.3, "{speed}");
    assert_eq!(without.current.speed(), 0.0);
    let other = load("gen-channel-current-triangle", 4);
    assert_ne!(with.current.velocity(), other.current.velocity());
}

#[test]
fn bundled_channels_keep_their_clearance_and_have_land_beyond() {
    for name in ["gen-channel-triangle", "gen-channel-current-triangle"] {
        for seed in 1..=20 {
            let s = load(name, seed);
            let c = channel(&s);
            assert_disc_travels(
                &s.world,
                &c.path,
                c.clearance_m,
                s.leader().start.position,
                s.goal,
            );
            assert_no_way_round(&s, c);
            assert_walls_are_sealed(&s, c);
            for sec in &c.sections {
                assert!(sec.width_start_m.min(sec.width_end_m) >= 21.0);
                assert!(sec.bend.abs() <= 30f64.to_radians() + 1e-12);
                assert!(sec.heading.abs() <= 45f64.to_radians() + 1e-12);
            }
        }
    }
}

#[test]
fn bundled_channels_have_steps_tapers_and_bends() {
    let mut kinds = [0usize; 3];
    let mut sharp = 0;
    for seed in 1..=20 {
        let s = load("gen-channel-triangle", seed);
        for sec in &channel(&s).sections {
            kinds[match sec.kind {
                SectionKind::Keep => 0,
                SectionKind::Step => 1,
                SectionKind::Taper => 2,
            }] += 1;
            sharp += usize::from(sec.bend.abs() > 20f64.to_radians());
        }
    }
    assert!(kinds.iter().all(|&k| k > 10), "{kinds:?}");
    assert!(sharp > 5, "{sharp}");
}

#[test]
fn bundled_fields_keep_a_path_for_every_start() {
    for name in [
        "gen-clutter-single",
        "gen-clutter-triangle",
        "gen-mixed-single",
        "gen-mixed-triangle",
        "gen-mixed-five",
    ] {
        for seed in 1..=10 {
            let s = load(name, seed);
            let f = scatter(&s);
            assert_eq!(f.paths.len(), s.vehicles.len());
            assert_eq!(f.turn_radius_m, s.behavior.turning_radius);
            assert_eq!(f.unsmoothed, 0, "{name} seed {seed}");
            for (v, path) in s.vehicles.iter().zip(&f.paths) {
                assert_disc_travels(&s.world, path, f.clearance_m, v.start.position, s.goal);
                assert_inside(path, f.domain_min, f.domain_max);
                assert_turns_no_tighter(path, v.start.heading, f.turn_radius_m);
            }
        }
    }
}

fn assert_inside(path: &[DVec2], min: DVec2, max: DVec2) {
    for p in path {
        assert!(
            p.cmpge(min - 1e-9).all() && p.cmple(max + 1e-9).all(),
            "{p:?}"
        );
    }
}

/// With the channel's corridor blocked, a disc of the clearance cannot get from the leader's
/// start to the goal within the land's span: the channel is the only way through. Free cells
/// are over-approximated (a cell counts as free when a point of it might be the clearance from
/// the land) and 8-connected, so a way round would be found if there were one; without the
/// corridor blocked, the same fill does connect (through the channel).
fn assert_no_way_round(s: &Scenario, c: &ChannelLayout) {
    let (mut lo, mut hi) = (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY));
    for o in s.world.obstacles() {
        let (a, b) = o.bounds();
        lo = lo.min(a);
        hi = hi.max(b);
    }
    // The land's span across the line to the goal, and everything along it.
    let start = s.leader().start.position;
    let axis = c.axis;
    let across = axis.perp();
    let local = |p: DVec2| DVec2::new((p - start).dot(axis), (p - start).dot(across));
    let corners = [lo, DVec2::new(hi.x, lo.y), hi, DVec2::new(lo.x, hi.y)].map(local);
    let (mut y0, mut y1) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in corners {
        y0 = y0.min(k.y);
        y1 = y1.max(k.y);
    }
    let goal = local(s.goal);
    // Cells of about 5 m tiling the land's span exactly, so the outermost rows lie on land.
    let res = 5.0;
    let x0 = -10.0;
    let nx = ((goal.x + 10.0 - x0) / res).ceil() as usize;
    let ny = ((y1 - y0) / res).ceil() as usize;
    let res_y = (y1 - y0) / ny as f64;
    let half = 0.5 * res.hypot(res_y);
    let widest = c
        .sections
        .iter()
        .map(|k| k.width_start_m.max(k.width_end_m))
        .fold(0.0, f64::max);
    let corridor = 0.5 * widest / 15f64.to_radians().cos() + res;
    let centre = |i: usize, j: usize| {
        let l = DVec2::new(x0 + (i as f64 + 0.5) * res, y0 + (j as f64 + 0.5) * res_y);
        start + axis * l.x + across * l.y
    };
    let off_land: Vec<bool> = (0..nx * ny)
        .map(|k| {
            let p = centre(k % nx, k / nx);
            s.world
                .nearest(p, (c.clearance_m - half).max(0.0))
                .is_none()
        })
        .collect();
    let off_corridor: Vec<bool> = (0..nx * ny)
        .map(|k| polyline_distance(centre(k % nx, k / nx), &c.centre_line) > corridor)
        .collect();
    let cell = |p: DVec2| {
        let l = local(p);
        let i = (((l.x - x0) / res) as usize).min(nx - 1);
        let j = (((l.y - y0) / res_y).max(0.0) as usize).min(ny - 1);
        j * nx + i
    };
    let (from, to) = (cell(start), cell(s.goal));
    let connects = |free: &dyn Fn(usize) -> bool| {
        let mut seen = vec![false; nx * ny];
        let mut stack = vec![from];
        seen[from] = true;
        while let Some(k) = stack.pop() {
            if k == to {
                return true;
            }
            let (i, j) = ((k % nx) as isize, (k / nx) as isize);
            for (di, dj) in [
                (-1, -1),
                (-1, 0),
                (-1, 1),
                (0, -1),
                (0, 1),
                (1, -1),
                (1, 0),
                (1, 1),
            ] {
                let (a, b) = (i + di, j + dj);
                if a < 0 || b < 0 || a >= nx as isize || b >= ny as isize {
                    continue;
                }
                let n = b as usize * nx + a as usize;
                if free(n) && !seen[n] {
                    seen[n] = true;
                    stack.push(n);
                }
            }
        }
        false
    };
    assert!(
        connects(&|k| off_land[k]),
        "{}: the channel itself does not connect",
        s.name
    );
    assert!(
        !connects(&|k| off_land[k] && off_corridor[k]),
        "{}: a way round the channel",
        s.name
    );
}

/// Rays square to each section from the middle of its centre line hit a wall within the
/// channel's reach on both sides, or leave through the open end (past the mouth's or the exit's
/// coast): no ray slips out between wall pieces.
fn assert_walls_are_sealed(s: &Scenario, c: &ChannelLayout) {
    let widest = c
        .sections
        .iter()
        .map(|k| k.width_start_m.max(k.width_end_m))
        .fold(0.0, f64::max);
    let reach = 0.5 * widest / 30f64.to_radians().cos() + 1.0;
    let start = s.leader().start.position;
    let along = |p: DVec2| (p - start).dot(c.axis);
    let (mouth, exit) = (
        along(c.centre_line[0]),
        along(c.centre_line[c.sections.len()]),
    );
    for k in 0..c.sections.len() {
        let (a, b) = (c.centre_line[k], c.centre_line[k + 1]);
        let heading = (b - a).normalize();
        for t in [0.25, 0.5, 0.75] {
            let p = a.lerp(b, t);
            for dir in [heading.perp(), -heading.perp()] {
                match s.world.cast_ray(p, dir, 10.0 * reach).map(|(_, r)| r) {
                    Some(r) => assert!(
                        r >= c.clearance_m - 1e-6 && r <= reach,
                        "{}: section {k} at {t}: a wall {r} m away (reach {reach})",
                        s.name
                    ),
                    None => {
                        let out = along(p + dir * reach);
                        assert!(
                            out < mouth || out > exit,
                            "{}: section {k} at {t}: a ray leaves the channel",
                            s.name
                        );
                    }
                }
            }
        }
    }
}

/// A one-vehicle scenario around `generator` (RON text), leader at the origin heading +x.
fn scenario_text(generator: &str, goal_x: f64, extra: &str) -> String {
    format!(
        "(name: \"g\", duration_s: 10.0, vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))], \
         formation: Single, narrow_formation: Single, goal: ({goal_x}, 0.0), {extra} \
         world: (generator: Some({generator})))"
    )
}

fn channel_text(
    seed: u64,
    sections: usize,
    (length_min, length_max): (f64, f64),
    (width_min, width_max): (f64, f64),
    (bend, heading): (f64, f64),
    (step, taper): (f64, f64),
    clearance: f64,
) -> String {
    format!(
        "Channel(seed: {seed}, sections: {sections}, length_min_m: {length_min}, length_max_m: \
         {length_max}, width_min_m: {width_min}, width_max_m: {width_max}, max_bend_deg: {bend}, \
         max_heading_deg: {heading}, step_probability: {step}, taper_probability: {taper}, \
         clearance_m: Some({clearance}))"
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    /// Over seeds and parameters: the disc fits along the whole guaranteed path, the widths,
    /// bends and headings keep their limits, the walls are sealed and there is no way round.
    #[test]
    fn channels_keep_their_clearance_for_any_parameters(
        seed in any::<u64>(),
        sections in 1usize..=8,
        clearance in 4.0f64..14.0,
        width_extra in (0.0f64..6.0, 0.0f64..40.0),
        bend in 0.0f64..=30.0,
        heading in 0.0f64..=60.0,
        length_extra in (0.0f64..60.0, 0.0f64..80.0),
        step in 0.0f64..=1.0,
        taper_share in 0.0f64..=1.0,
    ) {
        let width = (2.0 * clearance + width_extra.0, 2.0 * clearance + width_extra.0 + width_extra.1);
        let (b, h) = (bend.to_radians(), heading.to_radians().max(bend.to_radians()));
        let length_min = 0.5 * width.1 * (b.tan() + h.tan()) + length_extra.0 + 1.0;
        let length = (length_min, length_min + length_extra.1);
        let taper = (1.0 - step) * taper_share;
        let goal_x = 150.0 + sections as f64 * length.1 + 150.0 + 10.0;
        let text = scenario_text(
            &channel_text(seed, sections, length, width, (bend, heading), (step, taper), clearance),
            goal_x,
            "",
        );
        let s = Scenario::from_ron(&text, "prop.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
        let c = channel(&s);
        prop_assert_eq!(c.sections.len(), sections);
        assert_disc_travels(&s.world, &c.path, clearance, DVec2::ZERO, s.goal);
        for sec in &c.sections {
            prop_assert!(sec.width_start_m >= width.0 && sec.width_end_m <= width.1 + 1e-9);
            prop_assert!(sec.bend.abs() <= b + 1e-12);
            prop_assert!(sec.heading.abs() <= heading.to_radians() + 1e-12);
        }
        assert_walls_are_sealed(&s, c);
        assert_no_way_round(&s, c);
        let again = Scenario::from_ron(&text, "prop.ron").unwrap();
        prop_assert_eq!(world_bits(&s), world_bits(&again));
    }

    /// Over seeds and parameters, sparse to dense: the count is kept, every obstacle keeps
    /// clear of the start and goal and lies in the box, and a disc of the clearance travels
    /// from the start to the goal along the returned path, which (when it could be smoothed)
    /// never turns tighter than the turning radius asked for.
    #[test]
    fn fields_keep_a_path_for_any_parameters(
        seed in any::<u64>(),
        mixed in any::<bool>(),
        count in 1usize..250,
        side in (150.0f64..500.0, 150.0f64..500.0),
        radius in (0.5f64..5.0, 0.0f64..5.0),
        rect_fraction in 0.0f64..=0.5,
        rock_fraction in 0.0f64..=0.5,
        clearance in 3.0f64..12.0,
        min_gap in 0.0f64..3.0,
        turn_radius in prop_oneof![Just(0.0), 5.0f64..40.0],
    ) {
        // At most a fifth of the box under bounding circles, so the obstacles fit (denser
        // asks are refused by name, tested below).
        let bounding = (radius.0 + radius.1).max(8.0 * std::f64::consts::FRAC_1_SQRT_2).max(if mixed { 9.0 } else { 0.0 });
        let fit = 0.2 * side.0 * side.1 / (std::f64::consts::PI * (bounding + 0.5 * min_gap).powi(2));
        let count = count.min(fit as usize).max(1);
        let keep = clearance * 1.5 + 5.0;
        let box_min = (keep + 5.0, -0.5 * side.1);
        let box_max = (keep + 5.0 + side.0, 0.5 * side.1);
        let goal_x = box_max.0 + keep + 5.0;
        let common = format!(
            "seed: {seed}, box_min_m: {box_min:?}, box_max_m: {box_max:?}, count: {count}, \
             radius_min_m: {}, radius_max_m: {}, rect_fraction: {rect_fraction}, \
             rect_side_min_m: 2.0, rect_side_max_m: 8.0, keep_clear_m: {keep}, \
             min_gap_m: {min_gap}, clearance_m: Some({clearance}), \
             turn_radius_m: Some({turn_radius})",
            radius.0, radius.0 + radius.1
        );
        let generator = if mixed {
            format!("Mixed({common}, rock_fraction: {rock_fraction}, rock_radius_min_m: 3.0, rock_radius_max_m: 9.0)")
        } else {
            format!("Clutter({common})")
        };
        let text = scenario_text(&generator, goal_x, "");
        let s = Scenario::from_ron(&text, "prop.ron").unwrap_or_else(|e| panic!("{e}\n{text}"));
        let f = scatter(&s);
        prop_assert_eq!(s.world.obstacles().len(), count);
        let goal = s.goal;
        for o in s.world.obstacles() {
            prop_assert!(o.distance_to_point(DVec2::ZERO) >= keep - 1e-9);
            prop_assert!(o.distance_to_point(goal) >= keep - 1e-9);
            // A cylinder's or a cuboid's centre lies in the box; a rock holds the point it was
            // drawn around, so its bounds meet the box.
            let (lo, hi) = o.bounds();
            prop_assert!(lo.x <= box_max.0 && hi.x >= box_min.0 && lo.y <= box_max.1 && hi.y >= box_min.1);
            if let ObstacleShape::Circle { center, .. } | ObstacleShape::Rect { center, .. } = o.shape() {
                prop_assert!(center.x >= box_min.0 && center.x <= box_max.0);
                prop_assert!(center.y >= box_min.1 && center.y <= box_max.1);
            }
        }
        prop_assert_eq!(f.paths.len(), 1);
        assert_disc_travels(&s.world, &f.paths[0], clearance, DVec2::ZERO, goal);
        assert_inside(&f.paths[0], f.domain_min, f.domain_max);
        if turn_radius > 0.0 && f.unsmoothed == 0 {
            assert_turns_no_tighter(&f.paths[0], 0.0, turn_radius);
        }
        let again = Scenario::from_ron(&text, "prop.ron").unwrap();
        prop_assert_eq!(world_bits(&s), world_bits(&again));
    }
}

/// Every seed of the robustness sweep (1-200) gives every bundled generated scene its world,
/// each scattered field with paths a vehicle turning on its turning radius can follow.
#[test]
fn every_seed_of_the_robustness_sweep_gives_a_world() {
    std::thread::scope(|scope| {
        let workers: Vec<_> = GENERATED
            .chunks(GENERATED.len().div_ceil(2))
            .map(|names| {
                scope.spawn(move || {
                    for name in names {
                        let raw = Scenario::read_raw(&scenario_path(name)).unwrap();
                        for seed in 1..=200 {
                            let mut r = raw.clone();
                            r.seed = seed;
                            let s = Scenario::validate(r, name)
                                .unwrap_or_else(|e| panic!("{name} --seed {seed}: {e}"));
                            if let Some(Layout::Scatter(f)) = &s.generated {
                                assert_eq!(f.unsmoothed, 0, "{name} --seed {seed}");
                            }
                        }
                    }
                })
            })
            .collect();
        for w in workers {
            w.join().unwrap();
        }
    });
}

#[test]
fn dense_clutter_moves_what_stands_in_the_way() {
    let s = load("gen-clutter-single", 1);
    let f = scatter(&s);
    assert_eq!(s.world.obstacles().len(), 200);
    assert!(
        f.moved > 0,
        "a 1250 per km^2 field blocks an 11.3 m disc somewhere"
    );
}

#[test]
fn mixed_fields_hold_every_kind_of_obstacle() {
    let (mut circles, mut rects, mut convex, mut concave) = (0, 0, 0, 0);
    for seed in 1..=5 {
        for o in load("gen-mixed-single", seed).world.obstacles() {
            match o.shape() {
                ObstacleShape::Circle { .. } => circles += 1,
                ObstacleShape::Rect { .. } => rects += 1,
                ObstacleShape::Polygon { vertices } => {
                    if is_convex(vertices) {
                        convex += 1;
                    } else {
                        concave += 1;
                    }
                }
            }
        }
    }
    assert!(
        circles > 0 && rects > 0 && convex > 0 && concave > 0,
        "{circles} {rects} {convex} {concave}"
    );
}

fn is_convex(vertices: &[DVec2]) -> bool {
    let n = vertices.len();
    (0..n).all(|i| {
        let (a, b, c) = (vertices[i], vertices[(i + 1) % n], vertices[(i + 2) % n]);
        (b - a).perp_dot(c - b) >= 0.0
    })
}

#[test]
fn generator_fields_can_be_set_from_the_command_line() {
    let path = scenario_path("gen-channel-triangle");
    let set = |spec: &str| -> Result<Scenario, ScenarioError> {
        Scenario::load_with(&path, &[spec.parse().unwrap()])
    };
    let s = set("world.generator.width_min_m=25.0").unwrap();
    let Some(RawGenerator::Channel { width_min_m, .. }) = &s.raw.world.generator else {
        panic!("{:?}", s.raw.world.generator)
    };
    assert_eq!(*width_min_m, 25.0);
    assert!(
        channel(&s)
            .sections
            .iter()
            .all(|k| k.width_start_m >= 25.0 && k.width_end_m >= 25.0)
    );
    assert_ne!(s.hash(), Scenario::load(&path).unwrap().hash());
    let s = set("world.generator.current=Some((max_speed_mps: 0.2))").unwrap();
    assert!(s.current.speed() <= 0.2);
    let e = set("world.generator.width_min_m=5.0").unwrap_err();
    assert!(
        matches!(&e, ScenarioError::Invalid { field, .. } if field == "world.generator.width_min_m"),
        "{e}"
    );
    let e = set("world.generator.width_mn_m=25.0").unwrap_err();
    assert!(e.to_string().contains("width_min_m"), "{e}");
}

#[test]
fn a_generator_can_be_added_to_a_scenario_without_one_and_others_keep_their_hash() {
    let path = scenario_path("formation-simple");
    let plain = Scenario::load(&path).unwrap();
    assert!(!plain.canonical_ron().contains("generator"));
    let e = Scenario::load_with(&path, &["world.generator.count=20".parse().unwrap()]).unwrap_err();
    assert!(e.to_string().contains("give it whole first"), "{e}");
    let clutter = "world.generator=Some(Clutter(box_min_m: (100.0, -150.0), box_max_m: \
                   (300.0, -60.0), count: 20, seed_from_run: true))";
    let s = Scenario::load_with(&path, &[clutter.parse().unwrap()]).unwrap();
    assert_eq!(
        s.world.obstacles().len(),
        plain.world.obstacles().len() + 20
    );
    assert!(s.seeded_parts().contains(&"world.generator"));
    // The listed obstacles stay, and the path is kept around them too.
    assert_disc_travels(
        &s.world,
        &scatter(&s).paths[0],
        scatter(&s).clearance_m,
        s.leader().start.position,
        s.goal,
    );
    let back = Scenario::from_ron(&s.canonical_ron(), "canonical").unwrap();
    assert_eq!(back.hash(), s.hash());
    assert_eq!(world_bits(&back), world_bits(&s));
}

/// The refusal of one bad value: the field it names, and a word of the reason.
fn refused(text: &str) -> (String, String) {
    match Scenario::from_ron(text, "bad.ron") {
        Err(ScenarioError::Invalid { field, reason, .. }) => (field, reason),
        Err(e) => (String::new(), e.to_string()),
        Ok(_) => panic!("accepted: {text}"),
    }
}

const CHANNEL: &str = "Channel(seed: 1)";
const CLUTTER: &str =
    "Clutter(seed: 1, box_min_m: (50.0, -100.0), box_max_m: (450.0, 100.0), count: 50)";
const MIXED: &str =
    "Mixed(seed: 1, box_min_m: (50.0, -100.0), box_max_m: (450.0, 100.0), count: 20)";

#[test]
fn the_defaults_are_usable() {
    for (generator, goal) in [(CHANNEL, 1300.0), (CLUTTER, 500.0), (MIXED, 500.0)] {
        Scenario::from_ron(&scenario_text(generator, goal, ""), "ok.ron")
            .unwrap_or_else(|e| panic!("{generator}: {e}"));
    }
}

#[test]
fn bad_generator_parameters_are_refused_by_name() {
    let channel = |fields: &str| scenario_text(&format!("Channel(seed: 1, {fields})"), 1300.0, "");
    let clutter = |fields: &str| {
        scenario_text(
            &CLUTTER.replace("count: 50)", &format!("{fields})")),
            500.0,
            "",
        )
    };
    let mixed = |fields: &str| {
        scenario_text(
            &MIXED.replace("count: 20)", &format!("count: 20, {fields})")),
            500.0,
            "",
        )
    };
    let cases: Vec<(String, &str, &str)> = vec![
        (channel("sections: 0"), "world.generator.sections", "1 to 64"),
        (channel("sections: 1000"), "world.generator.sections", "1 to 64"),
        (channel("width_min_m: 20.0"), "world.generator.width_min_m", "twice clearance_m"),
        (channel("width_min_m: 30.0, width_max_m: 28.0"), "world.generator.width_max_m", ">="),
        (channel("width_max_m: NaN"), "world.generator.width_max_m", "> 0"),
        (channel("length_min_m: -1.0"), "world.generator.length_min_m", "> 0"),
        (channel("length_min_m: 20.0"), "world.generator.length_min_m", "corners"),
        (channel("length_max_m: 1e9"), "world.generator.length_max_m", "at most"),
        (channel("max_bend_deg: 45.0"), "world.generator.max_bend_deg", "[0, 30]"),
        (channel("max_heading_deg: 90.0"), "world.generator.max_heading_deg", "[0, 60]"),
        (channel("step_probability: 1.5"), "world.generator.step_probability", "probability"),
        (channel("step_probability: 0.7, taper_probability: 0.7"), "world.generator.taper_probability", "at most 1"),
        (channel("approach_m: 10.0"), "world.generator.approach_m", "keep_clear_m"),
        (channel("departure_min_m: 5.0"), "world.generator.departure_min_m", "keep_clear_m"),
        (channel("coast_m: 0.0"), "world.generator.coast_m", "> 0"),
        (channel("clearance_m: Some(-1.0)"), "world.generator.clearance_m", "> 0"),
        (channel("seed_from_run: true"), "world.generator.seed", "not both"),
        (channel("sections: 12"), "goal", "at least"),
        (channel("current: Some((max_speed_mps: 9.0))"), "world.generator.current.max_speed_mps", "m/s"),
        (
            scenario_text(CHANNEL, 1300.0, "current: Constant(speed: 0.1, direction_deg: 0.0),")
                .replace("Channel(seed: 1)", "Channel(seed: 1, current: Some((max_speed_mps: 0.2)))"),
            "world.generator.current",
            "None",
        ),
        (
            scenario_text(CHANNEL, 1300.0, "").replace(
                "world: (",
                "world: (obstacles: [Circle(center: (50.0, 50.0), radius: 2.0)], ",
            ),
            "world.obstacles",
            "whole world",
        ),
        (
            scenario_text(CLUTTER, 500.0, "").replace(
                "world: (",
                "world: (field: Some((count: 1, min: (0.0, 50.0), max: (10.0, 60.0), radius: (1.0, 2.0))), ",
            ),
            "world.generator",
            "not both",
        ),
        (clutter("count: 0"), "world.generator.count", "give count"),
        (clutter("count: 20, density_per_km2: 100.0"), "world.generator.density_per_km2", "not both"),
        (clutter("count: 20000"), "world.generator.count", "at most 10000"),
        (clutter("density_per_km2: 1e9"), "world.generator.density_per_km2", "at most 10000"),
        (clutter("density_per_km2: -5.0"), "world.generator.density_per_km2", ">= 0"),
        (
            scenario_text(&CLUTTER.replace("box_max_m: (450.0, 100.0)", "box_max_m: (40.0, 100.0)"), 500.0, ""),
            "world.generator.box_max_m",
            "above and right",
        ),
        (
            scenario_text(&CLUTTER.replace("box_min_m: (50.0, -100.0)", "box_min_m: (inf, -100.0)"), 500.0, ""),
            "world.generator.box_min_m",
            "finite",
        ),
        (clutter("count: 50, radius_min_m: 0.0"), "world.generator.radius_min_m", "> 0"),
        (clutter("count: 50, turn_radius_m: Some(-1.0)"), "world.generator.turn_radius_m", ">= 0"),
        (
            scenario_text(CLUTTER, 500.0, "behavior: (turning_radius: 5e5),"),
            "world.generator.turn_radius_m",
            "give turn_radius_m",
        ),
        (clutter("count: 50, rect_fraction: 2.0"), "world.generator.rect_fraction", "probability"),
        (clutter("count: 50, rect_side_min_m: 5.0, rect_side_max_m: 4.0"), "world.generator.rect_side_max_m", ">="),
        (clutter("count: 50, min_gap_m: -1.0"), "world.generator.min_gap_m", ">= 0"),
        (clutter("count: 50, keep_clear_m: 11.0"), "world.generator.keep_clear_m", "cell diagonal"),
        (clutter("count: 1500, min_gap_m: 5.0"), "world.generator.count", "only"),
        (clutter("count: 50, seed_from_run: true"), "world.generator.seed", "not both"),
        (mixed("rock_fraction: 0.8"), "world.generator.rock_fraction", "at most 1"),
        (mixed("rock_vertices_min: 3"), "world.generator.rock_vertices_min", "6 to 32"),
        (mixed("rock_vertices_max: 100"), "world.generator.rock_vertices_max", "6 to 32"),
        (mixed("rock_vertices_min: 9, rock_vertices_max: 7"), "world.generator.rock_vertices_max", ">="),
        (mixed("rock_depth: 1.0"), "world.generator.rock_depth", "(0, 0.9]"),
        (mixed("rock_concave_fraction: -0.1"), "world.generator.rock_concave_fraction", "probability"),
        (mixed("rock_radius_min_m: 0.0"), "world.generator.rock_radius_min_m", "> 0"),
        (
            scenario_text(CLUTTER, 500.0, "").replace(
                "world: (",
                "world: (obstacles: [Rect(center: (250.0, 0.0), size: (20.0, 400.0))], ",
            ),
            "world.obstacles",
            "no way",
        ),
    ];
    for (text, field, reason) in cases {
        let (f, r) = refused(&text);
        assert_eq!(f, field, "{text}: {r}");
        assert!(r.contains(reason), "{field}: `{r}` lacks `{reason}`");
    }
}

#[test]
fn unknown_generator_fields_are_named_with_their_line() {
    let text = scenario_text("Channel(seed: 1, widht_min_m: 30.0)", 1300.0, "");
    let e = Scenario::from_ron(&text, "bad.ron").unwrap_err();
    assert!(matches!(e, ScenarioError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("widht_min_m"), "{e}");
    let text = scenario_text("Clutter(seed: 1, count: 5)", 500.0, "");
    let e = Scenario::from_ron(&text, "bad.ron").unwrap_err();
    assert!(e.to_string().contains("box_min_m"), "{e}");
}

/// Generation time per family (`cargo test --release -p shoal-sim --test it -- --ignored
/// generation_time --nocapture`): scenario validation with and without the generator, the
/// fastest of five per seed (the machine may be shared), median and slowest over 50 seeds.
#[test]
#[ignore = "a timing, meaningful in release builds only"]
fn generation_time() {
    use std::time::Instant;
    let fastest = |raw: &shoal_sim::scenario::raw::RawScenario, name: &str| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                std::hint::black_box(Scenario::validate(raw.clone(), name).unwrap());
                t.elapsed().as_secs_f64() * 1e3
            })
            .fold(f64::INFINITY, f64::min)
    };
    for name in GENERATED {
        let raw = Scenario::read_raw(&scenario_path(name)).unwrap();
        let seeds = 50;
        let mut times: Vec<f64> = (0..seeds as u64)
            .map(|seed| {
                let mut r = raw.clone();
                r.seed = seed;
                fastest(&r, name)
            })
            .collect();
        let mut without = raw.clone();
        without.world.generator = None;
        let base = fastest(&without, name);
        times.sort_by(f64::total_cmp);
        println!(
            "{name}: median {:.2} ms, slowest {:.2} ms (without the generator {base:.3} ms)",
            times[seeds / 2],
            times[seeds - 1]
        );
    }
}
