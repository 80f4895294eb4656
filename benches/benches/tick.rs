//! One full simulation tick (sense → perceive → decide → comms → autopilot → dynamics, plus the
//! ground-truth checks: `Simulation::advance(&mut ())`) for groups of 1, 3, 5, 50 and 1000
//! vehicles in a field of cylinders, and the decision part alone (`Pilot::decide` of a leader
//! and a follower). The throughput is per vehicle, so the per-vehicle cost of each group size
//! can be read off directly.
//!
//! Rates are the scenario defaults: dynamics at 20 Hz, sonar pings and decisions every 10th
//! dynamics step (2 Hz). So two figures per group:
//! - `tick/period/N`: one decision period, the 10 `advance()` calls from a decision step to the
//!   next (throughput in vehicle dynamics steps: the time per vehicle per step);
//! - `tick/decision/N`: the `advance()` call of the decision step alone (ping, hull memory,
//!   decisions, comms, then one dynamics step; throughput per vehicle); the other 9 steps run
//!   untimed.
//!
//! A `Simulation` is not `Clone`, so each group runs one simulation in a fixed window: built,
//! advanced 200 steps (10 s, the group among the obstacles) untimed, then measured over the next
//! 400 steps (40 decision periods, t = 10 … 30 s); when the window is used up a fresh simulation
//! is built and warmed up, untimed. Every sample thus averages over the same repeating cycle of
//! periods.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use shoal_behavior::formation::Formation;
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, BehaviorParams, FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup,
    Observation, Pilot,
};
use shoal_geom::{DVec2, Obstacle, Pose};
use shoal_sim::{Scenario, Simulation};

/// Group sizes benched.
const GROUPS: [usize; 5] = [1, 3, 5, 50, 1000];
/// Untimed steps after building a simulation.
const WARM_UP_STEPS: u64 = 200;
/// Measured decision periods per simulation before a fresh one is built.
const PERIODS_PER_RUN: u64 = 40;
/// Dynamics steps per decision (20 Hz / 2 Hz, the scenario defaults).
const STEPS_PER_DECISION: u64 = 10;
/// Distance between consecutive ranks of the wedge, m, and the wedge's angle, degrees: rank 1
/// is the paper's triangle (20 m, ±150°), ranks 1–2 its five-vehicle wedge.
const RANK_DISTANCE: f64 = 20.0;
const WEDGE_ANGLE_DEG: f64 = 150.0;

/// The RON text of an `n`-vehicle group (leader at the origin heading +x, followers in a wedge
/// at their slots) in a 900 m x 600 m seeded field of 4–9 m cylinders at least 30 m apart, one
/// per 4000 m^2, kept 40 m clear of every start and spread around the whole group, so the
/// vehicles are among obstacles from the first pings on.
fn scenario_text(n: usize) -> String {
    let mut vehicles = String::from("(role: Leader, start: Some((0.0, 0.0, 0.0))),");
    let mut slots = Vec::with_capacity(n - 1);
    for k in 1..n {
        let rank = k.div_ceil(2) as f64;
        let side = if k % 2 == 1 { 1.0 } else { -1.0 };
        vehicles.push_str("(role: Follower),");
        slots.push(format!(
            "({:.1}, {:.1})",
            rank * RANK_DISTANCE,
            side * WEDGE_ANGLE_DEG
        ));
    }
    let (formation, narrow) = if n == 1 {
        ("Single".to_string(), "Single".to_string())
    } else {
        (
            format!("Slots([{}])", slots.join(", ")),
            format!("Inline(spacing: 15.0, followers: {})", n - 1),
        )
    };
    format!(
        r#"(
    name: "bench-tick-{n}",
    seed: 1,
    duration_s: 3600.0,
    vehicles: [{vehicles}],
    formation: {formation},
    narrow_formation: {narrow},
    goal: (3000.0, 0.0),
    world: (
        field: Some((count: 135, min: (-480.0, -300.0), max: (420.0, 300.0), radius: (4.0, 9.0), keep_clear: 40.0, min_gap: 30.0, seed: 3)),
    ),
)"#
    )
}

fn scenario(n: usize) -> Scenario {
    Scenario::from_ron(&scenario_text(n), "<bench>").expect("valid bench scenario")
}

/// A simulation of `scenario` with the proposed pilots, warmed up.
fn warmed_up(scenario: &Scenario) -> Simulation<'_> {
    let pilots = shoal_sim::proposed_pilots(scenario).expect("valid pilots");
    let mut sim = Simulation::new(scenario, pilots).expect("valid simulation");
    for _ in 0..WARM_UP_STEPS {
        assert!(sim.advance(&mut ()).is_none(), "run ended in the warm-up");
    }
    sim
}

/// One simulation in its measurement window, rebuilt (untimed) when the window is used up.
struct Window<'s> {
    scenario: &'s Scenario,
    sim: Simulation<'s>,
    periods: u64,
}

impl<'s> Window<'s> {
    fn new(scenario: &'s Scenario) -> Self {
        Self {
            scenario,
            sim: warmed_up(scenario),
            periods: 0,
        }
    }

    /// Runs one decision period; returns the time of all of it, or of its decision step alone.
    fn period(&mut self, decision_step_only: bool) -> Duration {
        if self.periods == PERIODS_PER_RUN {
            self.sim = warmed_up(self.scenario);
            self.periods = 0;
        }
        self.periods += 1;
        let started = Instant::now();
        let ended = black_box(self.sim.advance(&mut ()));
        let decision = started.elapsed();
        assert!(ended.is_none(), "run ended in the measurement window");
        for _ in 1..STEPS_PER_DECISION {
            black_box(self.sim.advance(&mut ()));
        }
        if decision_step_only {
            decision
        } else {
            started.elapsed()
        }
    }
}

fn tick(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    group.sample_size(30);
    for n in GROUPS {
        let scenario = scenario(n);
        let mut window = Window::new(&scenario);
        if n >= 1000 {
            group.sample_size(10);
        }
        group.throughput(Throughput::Elements(STEPS_PER_DECISION * n as u64));
        group.bench_function(BenchmarkId::new("period", n), |b| {
            b.iter_custom(|iters| (0..iters).map(|_| window.period(false)).sum())
        });
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::new("decision", n), |b| {
            b.iter_custom(|iters| (0..iters).map(|_| window.period(true)).sum())
        });
    }
    group.finish();
}

/// A few obstacles: ahead of the leader within its 45 m avoidance range, and one on the
/// follower's track about 15 m ahead of its slot (inside its 20 m range).
/// The follower's slot (20 m, +150°) relative to the leader heading +x, m.
const PORT_SLOT: DVec2 = DVec2::new(-17.320508, 10.0);
/// Decisions made before the measured one, 0.5 s apart.
const WARM_UP_DECISIONS: usize = 4;

fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::circle(p(38.0, 4.0), 6.0).expect("valid disc"),
        Obstacle::circle(p(50.0, -20.0), 8.0).expect("valid disc"),
        Obstacle::rect(p(-5.0, 30.0), p(8.0, 4.0), 0.3).expect("valid rect"),
        Obstacle::circle(p(20.0, 40.0), 5.0).expect("valid disc"),
        Obstacle::circle(p(5.0, 12.0), 4.0).expect("valid disc"),
    ]
}

fn decide(c: &mut Criterion) {
    let params = BehaviorParams::default();
    let triangle = Formation::paper_triangle();
    let sectors = params.planner.sectors;
    let mut group = c.benchmark_group("decide");
    let mut outbox = Vec::new();

    // The leader at the origin heading +x toward a goal 500 m ahead, obstacles 30–45 m ahead, a
    // follower in its port slot; four decisions at 2 Hz before the measured one.
    let mut leader = LeaderPilot::new(
        LeaderSetup {
            id: 0,
            goal: p(500.0, 0.0),
            original: triangle.clone(),
            narrow: Formation::inline(15.0, 2).expect("valid inline"),
        },
        params,
    )
    .expect("valid leader");
    let mut scan = ScriptedScan::new(obstacles(), 60.0, sectors);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    let follower_pose = Pose::new(PORT_SLOT, 0.0);
    for k in 0..=WARM_UP_DECISIONS {
        let t = 0.5 * k as f64;
        let (ping, hulls) = scan.ping(t, &pose, &[follower_pose]);
        let observation = Observation {
            time_s: t,
            pose,
            speed: 1.5,
            course: pose.heading,
            current: DVec2::ZERO,
            scan: &ping,
            hulls: &hulls,
            inbox: &[],
        };
        if k < WARM_UP_DECISIONS {
            outbox.clear();
            leader.decide(&observation, &mut outbox);
            continue;
        }
        let d = leader.clone().decide(&observation, &mut outbox);
        assert_eq!(
            d.behavior,
            BehaviorKind::AvoidObstacle,
            "leader bench setup"
        );
        group.bench_function("leader", |b| {
            b.iter_batched_ref(
                || (leader.clone(), Vec::with_capacity(4)),
                |(pilot, outbox)| black_box(pilot.decide(black_box(&observation), outbox)),
                BatchSize::SmallInput,
            )
        });
    }

    // A follower at its port slot (20 m, +150°) of a scripted leader on a straight track, a disc
    // on its track, the leader's hull in its scans; four decisions before the measured one.
    let scripted = ScriptedLeader::new(Pose::new(p(0.0, 0.0), 0.0), 1.5, triangle);
    let mut follower = FollowerPilot::new(
        FollowerSetup {
            id: 1,
            leader: 0,
            slot: 0,
        },
        params,
    )
    .expect("valid follower");
    let mut scan = ScriptedScan::new(obstacles(), 60.0, sectors);
    for k in 0..=WARM_UP_DECISIONS {
        let t = 0.5 * k as f64;
        let leader_pose = scripted.pose_at(t);
        let pose = Pose::new(leader_pose.position + PORT_SLOT, 0.05);
        let (ping, hulls) = scan.ping(t, &pose, &[leader_pose]);
        let inbox = [scripted.broadcast(t)];
        let observation = Observation {
            time_s: t,
            pose,
            speed: 1.5,
            course: pose.heading,
            current: DVec2::ZERO,
            scan: &ping,
            hulls: &hulls,
            inbox: &inbox,
        };
        if k < WARM_UP_DECISIONS {
            outbox.clear();
            follower.decide(&observation, &mut outbox);
            continue;
        }
        let d = follower.clone().decide(&observation, &mut outbox);
        assert_eq!(
            d.behavior,
            BehaviorKind::AvoidObstacle,
            "follower bench setup"
        );
        group.bench_function("follower", |b| {
            b.iter_batched_ref(
                || (follower.clone(), Vec::with_capacity(4)),
                |(pilot, outbox)| black_box(pilot.decide(black_box(&observation), outbox)),
                BatchSize::SmallInput,
            )
        });
    }
    group.finish();
}

criterion_group!(benches, tick, decide);
criterion_main!(benches);
