//! RRT: the planner core and the pilot.

use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_baselines::{
    RrtConfig, RrtFailure, RrtParams, RrtPilot, SingleSetup, path_clearance, plan_rrt,
    segment_clearance,
};
use shoal_behavior::testing::{ScriptedScan, p};
use shoal_behavior::{Pilot, PilotStatus};
use shoal_geom::{DVec2, Hull, Obstacle, Pose, heading_vector};

use crate::{Drive, observe};

/// A convex polygon approximating a disc.
fn disc(centre: DVec2, radius: f64) -> Hull {
    let points: Vec<_> = (0..12)
        .map(|k| centre + heading_vector(k as f64 * std::f64::consts::TAU / 12.0) * radius)
        .collect();
    Hull::from_points(&points).expect("hull")
}

fn rect(min: DVec2, max: DVec2) -> Hull {
    Hull::from_points(&[min, p(max.x, min.y), max, p(min.x, max.y)]).expect("hull")
}

/// The least distance to `hull` over points sampled every `spacing` m along `a`-`b`.
fn sampled_clearance(a: DVec2, b: DVec2, hull: &Hull, spacing: f64) -> f64 {
    let n = (a.distance(b) / spacing).ceil().max(1.0) as usize;
    (0..=n)
        .map(|k| hull.distance_to_point(a.lerp(b, k as f64 / n as f64)))
        .fold(f64::INFINITY, f64::min)
}

fn obstacle_set() -> impl Strategy<Value = Vec<Hull>> {
    prop::collection::vec(
        (
            20.0..180.0f64,
            -60.0..60.0f64,
            2.0..10.0f64,
            prop::bool::ANY,
        ),
        0..6,
    )
    .prop_map(|specs| {
        specs
            .into_iter()
            .map(|(x, y, r, round)| {
                if round {
                    disc(p(x, y), r)
                } else {
                    rect(p(x - r, y - 0.5 * r), p(x + r, y + 0.5 * r))
                }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Whenever start and goal are clear, the plan exists, joins them, and keeps every edge the
    /// clearance away from every hull (checked by sampling, independently of the planner's own
    /// test).
    #[test]
    fn plans_are_collision_free(
        hulls in obstacle_set(),
        gx in 150.0..220.0f64, gy in -50.0..50.0f64, seed in 0u64..1000,
    ) {
        let (start, goal, clearance) = (p(0.0, 0.0), p(gx, gy), 5.0);
        for hull in &hulls {
            prop_assume!(hull.distance_to_point(start) > clearance + 1.0);
            prop_assume!(hull.distance_to_point(goal) > clearance + 1.0);
        }
        let config = RrtConfig::default();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let path = plan_rrt(start, goal, &hulls, clearance, &config, &mut rng);
        let path = match path {
            Ok(path) => path,
            Err(e) => return Err(TestCaseError::fail(format!("no path: {e}"))),
        };
        prop_assert_eq!(path.first().copied(), Some(start));
        prop_assert_eq!(path.last().copied(), Some(goal));
        prop_assert!(path_clearance(&path, &hulls) >= clearance - 1e-9);
        for w in path.windows(2) {
            prop_assert!(w[0].distance(w[1]) <= config.step + 1e-9);
            for hull in &hulls {
                prop_assert!(sampled_clearance(w[0], w[1], hull, 0.05) >= clearance - 1e-9);
            }
        }
    }

    /// The exact segment clearance agrees with a dense sampling (which can only overestimate, by
    /// at most half the spacing).
    #[test]
    fn segment_clearance_is_exact(
        hulls in obstacle_set(),
        ax in 0.0..200.0f64, ay in -70.0..70.0f64, bx in 0.0..200.0f64, by in -70.0..70.0f64,
    ) {
        let (a, b) = (p(ax, ay), p(bx, by));
        for hull in &hulls {
            let exact = segment_clearance(a, b, hull);
            let sampled = sampled_clearance(a, b, hull, 0.02);
            prop_assert!(sampled >= exact - 1e-9, "sampled {} < exact {}", sampled, exact);
            prop_assert!(sampled <= exact + 0.011, "sampled {} > exact {}", sampled, exact);
        }
    }
}

/// Four walls around the goal, overlapping at the corners.
fn box_around(c: DVec2, half: f64) -> Vec<Hull> {
    let t = 2.0;
    vec![
        rect(c + p(-half - t, -half - t), c + p(half + t, -half)),
        rect(c + p(-half - t, half), c + p(half + t, half + t)),
        rect(c + p(-half - t, -half - t), c + p(-half, half + t)),
        rect(c + p(half, -half - t), c + p(half + t, half + t)),
    ]
}

#[test]
fn an_enclosed_goal_is_a_named_failure() {
    let goal = p(100.0, 0.0);
    let hulls = box_around(goal, 20.0);
    let config = RrtConfig {
        max_iterations: 3000,
        ..RrtConfig::default()
    };
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let failure = plan_rrt(p(0.0, 0.0), goal, &hulls, 5.0, &config, &mut rng)
        .expect_err("no way into the box");
    assert!(
        matches!(
            failure,
            RrtFailure::BudgetExhausted {
                iterations: 3000,
                ..
            }
        ),
        "{failure:?}"
    );
    assert_eq!(failure.name(), "rrt_no_path");
}

#[test]
fn a_goal_inside_the_clearance_is_refused_at_once() {
    let hulls = vec![disc(p(100.0, 0.0), 5.0)];
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    let failure = plan_rrt(
        p(0.0, 0.0),
        p(108.0, 0.0),
        &hulls,
        10.0,
        &RrtConfig::default(),
        &mut rng,
    )
    .expect_err("goal too close to the obstacle");
    assert!(matches!(failure, RrtFailure::GoalBlocked { .. }));
    assert_eq!(failure.name(), "rrt_goal_blocked");
    let failure = plan_rrt(
        p(100.0, 0.0),
        p(0.0, 0.0),
        &hulls,
        10.0,
        &RrtConfig::default(),
        &mut rng,
    )
    .expect_err("start inside");
    assert_eq!(failure, RrtFailure::StartBlocked);
    let failure = plan_rrt(
        p(f64::NAN, 0.0),
        p(0.0, 0.0),
        &hulls,
        10.0,
        &RrtConfig::default(),
        &mut rng,
    )
    .expect_err("not finite");
    assert!(matches!(
        failure,
        RrtFailure::InvalidInput {
            field: "start.x",
            ..
        }
    ));
}

#[test]
fn same_seed_same_path_other_seeds_differ() {
    let hulls = vec![
        disc(p(60.0, 0.0), 10.0),
        rect(p(100.0, -40.0), p(110.0, 5.0)),
    ];
    let plan = |seed| {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        plan_rrt(
            p(0.0, 0.0),
            p(160.0, 10.0),
            &hulls,
            5.0,
            &RrtConfig::default(),
            &mut rng,
        )
        .expect("a path")
    };
    assert_eq!(plan(42), plan(42));
    let reference = plan(0);
    let differing = (1..6).filter(|&s| plan(s) != reference).count();
    assert!(differing >= 4, "only {differing} of 5 seeds differ");
}

#[test]
fn shortcutting_shortens_without_losing_clearance() {
    let hulls = vec![disc(p(60.0, 0.0), 10.0)];
    let length = |path: &[DVec2]| path.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>();
    let plain = plan_rrt(
        p(0.0, 0.0),
        p(120.0, 0.0),
        &hulls,
        5.0,
        &RrtConfig::default(),
        &mut ChaCha8Rng::seed_from_u64(3),
    )
    .expect("a path");
    let smooth = plan_rrt(
        p(0.0, 0.0),
        p(120.0, 0.0),
        &hulls,
        5.0,
        &RrtConfig {
            shortcut: true,
            ..RrtConfig::default()
        },
        &mut ChaCha8Rng::seed_from_u64(3),
    )
    .expect("a path");
    assert!(length(&smooth) <= length(&plain) + 1e-9);
    assert!(smooth.len() < plain.len());
    assert!(path_clearance(&smooth, &hulls) >= 5.0 - 1e-9);
}

#[test]
fn the_pilot_replans_around_what_the_sonar_reveals_and_arrives() {
    let goal = p(250.0, 0.0);
    let obstacle = Obstacle::rect(p(120.0, 0.0), p(8.0, 25.0), 0.0).expect("rect");
    let truth = obstacle.clone();
    let mut scan = ScriptedScan::new(vec![obstacle], 60.0, 64);
    let mut drive = Drive::new(Pose::new(p(0.0, 0.0), 0.0));
    let mut pilot = RrtPilot::new(SingleSetup { id: 0, goal }, RrtParams::default()).expect("ok");
    let mut min_distance = f64::INFINITY;
    let mut arrived = false;
    for _ in 0..1500 {
        let d = drive.step(&mut pilot, &mut scan, &[]);
        min_distance = min_distance.min(truth.distance_to_point(drive.pose.position));
        assert!(!matches!(d.status, PilotStatus::Stuck(_)), "{:?}", d.status);
        if d.status == PilotStatus::Arrived {
            arrived = true;
            break;
        }
    }
    assert!(arrived);
    // The first plan knew nothing of the obstacle; its discovery forced at least one replan.
    assert!(pilot.plans() >= 2, "{} plans", pilot.plans());
    assert!(min_distance > 3.0, "came within {min_distance} m");
}

#[test]
fn the_pilot_reports_no_path_and_stops() {
    let goal = p(100.0, 0.0);
    let hulls = box_around(goal, 20.0);
    let params = RrtParams {
        planner: RrtConfig {
            max_iterations: 500,
            ..RrtConfig::default()
        },
        clearance: 5.0,
        ..RrtParams::default()
    };
    let mut pilot = RrtPilot::new(SingleSetup { id: 0, goal }, params).expect("ok");
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let pose = Pose::new(p(0.0, 0.0), 0.3);
    let (ping, _) = scan.ping(0.0, &pose, &[]);
    for t in [0.0, 0.5, 6.0] {
        let d = pilot.decide(&observe(t, pose, 1.0, &ping, &hulls, &[]), &mut Vec::new());
        assert_eq!(d.status, PilotStatus::Stuck("rrt_no_path"));
        assert_eq!(d.command.speed, 0.0);
        assert_eq!(d.command.heading, pose.heading);
    }
    assert!(pilot.path().is_empty());
}

/// A vehicle that cannot turn on the spot: heading follows the command at no more than
/// `speed / radius` rad/s (a 20 m turning radius, the REMUS 100's at full rudder).
fn turn_limited_step(
    pilot: &mut RrtPilot,
    scan: &mut ScriptedScan,
    pose: &mut Pose,
    t: f64,
) -> shoal_behavior::Decision {
    const DT: f64 = 0.5;
    const RADIUS: f64 = 20.0;
    let (ping, hulls) = scan.ping(t, pose, &[]);
    let d = pilot.decide(&observe(t, *pose, 1.5, &ping, &hulls, &[]), &mut Vec::new());
    let c = d.command;
    let max_turn = c.speed / RADIUS * DT;
    let turn = shoal_geom::angle_diff(c.heading, pose.heading).clamp(-max_turn, max_turn);
    let heading = pose.heading + turn;
    *pose = Pose::new(
        pose.position + heading_vector(heading) * c.speed * DT,
        heading,
    );
    d
}

#[test]
fn a_goal_abeam_is_reached_along_the_path_not_orbited() {
    // The goal lies abeam, a little more than a turning circle away: the tortuous path's last
    // waypoints turn tighter than the vehicle can, and pursuing them as points ends in an orbit
    // round the goal. Tracking the path (and its last edge through the goal) gets there.
    for (seed, goal) in [(0, p(0.0, 50.0)), (1, p(0.0, -45.0)), (2, p(-10.0, 45.0))] {
        let params = RrtParams {
            seed,
            ..RrtParams::default()
        };
        let mut pilot = RrtPilot::new(SingleSetup { id: 0, goal }, params).expect("ok");
        let mut scan = ScriptedScan::open_water(60.0, 64);
        let mut pose = Pose::new(p(0.0, 0.0), 0.0);
        let mut arrived_at = None;
        for k in 0..1200 {
            let d = turn_limited_step(&mut pilot, &mut scan, &mut pose, k as f64 * 0.5);
            if d.status == PilotStatus::Arrived {
                arrived_at = Some(k);
                break;
            }
            assert_eq!(d.status, PilotStatus::Underway, "seed {seed}");
        }
        let k = arrived_at.unwrap_or_else(|| panic!("seed {seed}: never arrived"));
        // Within 5 m of the goal: at it, or just past it along the last edge.
        assert!(
            pose.position.distance(goal) <= 5.0 + 1.0,
            "seed {seed}: {} m away",
            pose.position.distance(goal)
        );
        // Well under the time of a few laps of the turning circle (84 s each at 1.5 m/s).
        assert!(k < 600, "seed {seed}: {k} decisions");
    }
}

#[test]
fn a_vehicle_that_circles_without_closing_in_is_reported_stuck() {
    // Whatever it commands, this vehicle runs round a 20 m circle 100 m from the goal.
    let goal = p(100.0, 0.0);
    let mut pilot = RrtPilot::new(SingleSetup { id: 0, goal }, RrtParams::default()).expect("ok");
    let mut scan = ScriptedScan::open_water(60.0, 64);
    let window = shoal_baselines::RrtTracking::default().progress_window_s;
    let mut stuck_at = None;
    for k in 0..2000 {
        let t = k as f64 * 0.5;
        let angle = 1.5 / 20.0 * t;
        let pose = Pose::new(
            p(-20.0 * angle.sin(), 20.0 * angle.cos() - 20.0),
            angle + std::f64::consts::PI,
        );
        let (ping, hulls) = scan.ping(t, &pose, &[]);
        let d = pilot.decide(&observe(t, pose, 1.5, &ping, &hulls, &[]), &mut Vec::new());
        match d.status {
            PilotStatus::Underway => assert!(stuck_at.is_none(), "stuck is latched"),
            PilotStatus::Stuck(name) => {
                assert_eq!(name, "rrt_no_progress");
                assert_eq!(d.command.speed, 0.0);
                assert_eq!(d.command.heading, pose.heading);
                stuck_at.get_or_insert(t);
            }
            other => panic!("{other:?}"),
        }
    }
    let t = stuck_at.expect("circling is detected");
    // Not before the window has passed without a new low, and within one lap after it.
    assert!(t >= window && t <= window + 84.0, "stuck at {t} s");
}

#[test]
fn tracking_parameters_are_validated() {
    use shoal_baselines::{BaselineError, RrtTracking};
    let setup = SingleSetup {
        id: 0,
        goal: p(10.0, 0.0),
    };
    for (tracking, field) in [
        (
            RrtTracking {
                lookahead: 0.0,
                ..RrtTracking::default()
            },
            "lookahead",
        ),
        (
            RrtTracking {
                progress_window_s: f64::NAN,
                ..RrtTracking::default()
            },
            "progress_window_s",
        ),
        (
            RrtTracking {
                min_progress: -1.0,
                ..RrtTracking::default()
            },
            "min_progress",
        ),
    ] {
        match RrtPilot::with_tracking(setup, RrtParams::default(), tracking) {
            Err(BaselineError::Parameter { field: f, .. }) => assert_eq!(f, field),
            other => panic!("{field}: {other:?}"),
        }
    }
}
