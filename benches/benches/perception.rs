//! Perception on the pings of a real run: clustering a scan into hulls, and the whole hull-memory
//! update (clustering, forgetting, merging), per ping of one vehicle.
//!
//! The pings are those of the narrow-waterway scenario (walls on both sides, the three-vehicle
//! target run) and of the complex three-vehicle field: the scenario is run once with the proposed
//! pilots, untimed, recording every vehicle's pose at each ping; each ping is then re-made with
//! the scenario's sonar (the other vehicles included, and masked as the pilots mask them). The
//! leader's and a follower's pings are each replayed in order into a memory, which starts empty
//! again after the last ping, so every sample averages over the same run. Times are per ping.

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, HullMemory, PerceptionConfig, Pose, Scan, Sonar, VehicleHull, cluster_hulls_excluding,
};
use shoal_sim::{Observer, Scenario, Simulation, Tick};

/// Radius kept out of memory around a known vehicle, m (as the pilots mask).
const MASK_RADIUS: f64 = shoal_behavior::VEHICLE_MASK_RADIUS;

/// One ping of one vehicle: when, what it saw, and where it knew the others were.
struct Ping {
    time_s: f64,
    scan: Scan,
    others: Vec<DVec2>,
}

/// Records every vehicle's pose at each ping.
struct PoseLog {
    steps_per_ping: u64,
    pings: Vec<(f64, Vec<Pose>)>,
}

impl Observer for PoseLog {
    fn on_tick(&mut self, tick: &Tick<'_>) {
        if tick.step.is_multiple_of(self.steps_per_ping) {
            let poses = tick.vehicles.iter().map(|v| v.pose).collect();
            self.pings.push((tick.time_s, poses));
        }
    }
}

/// Every vehicle's pings over a run of the scenario, vehicle by vehicle.
fn pings(scenario: &Scenario) -> Vec<Vec<Ping>> {
    let pilots = shoal_sim::proposed_pilots(scenario).expect("valid pilots");
    let mut sim = Simulation::new(scenario, pilots).expect("valid simulation");
    let mut log = PoseLog {
        steps_per_ping: scenario.steps_per_ping.into(),
        pings: Vec::new(),
    };
    sim.run(&mut log);
    let sonar = Sonar::new(scenario.sonar).expect("valid sonar");
    let hull = scenario.model.hull();
    let mut rng = ChaCha8Rng::seed_from_u64(scenario.seed);
    let n = scenario.vehicles.len();
    let mut out: Vec<Vec<Ping>> = (0..n).map(|_| Vec::new()).collect();
    for (time_s, poses) in &log.pings {
        for (i, pings) in out.iter_mut().enumerate() {
            let others: Vec<_> = (0..n).filter(|&j| j != i).collect();
            let bodies: Vec<_> = others
                .iter()
                .map(|&j| VehicleHull::at(&poses[j], hull.length, hull.radius()))
                .collect();
            let mut scan = Scan::default();
            sonar.scan_into(&scenario.world, &bodies, &poses[i], &mut rng, &mut scan);
            pings.push(Ping {
                time_s: *time_s,
                scan,
                others: others.iter().map(|&j| poses[j].position).collect(),
            });
        }
    }
    out
}

/// Replays one vehicle's pings in order into a memory, starting over after the last.
struct Replay<'a> {
    config: PerceptionConfig,
    pings: &'a [Ping],
    next: usize,
    memory: HullMemory,
}

impl<'a> Replay<'a> {
    fn new(config: PerceptionConfig, pings: &'a [Ping]) -> Self {
        Self {
            config,
            pings,
            next: 0,
            memory: HullMemory::new(config).expect("valid perception"),
        }
    }

    /// The next ping; after the last one the run starts over with an empty memory.
    fn advance(&mut self) -> &'a Ping {
        if self.next == self.pings.len() {
            self.next = 0;
            self.memory = HullMemory::new(self.config).expect("valid perception");
        }
        self.next += 1;
        &self.pings[self.next - 1]
    }

    fn update(&mut self, iters: u64) -> Duration {
        let started = Instant::now();
        for _ in 0..iters {
            let ping = self.advance();
            self.memory
                .update_excluding(ping.time_s, &ping.scan, &ping.others, MASK_RADIUS);
            black_box(self.memory.hulls().len());
        }
        started.elapsed()
    }

    fn cluster(&mut self, iters: u64) -> Duration {
        let started = Instant::now();
        for _ in 0..iters {
            let ping = self.advance();
            let hulls =
                cluster_hulls_excluding(&ping.scan, &self.config, &ping.others, MASK_RADIUS);
            black_box(hulls.len());
        }
        started.elapsed()
    }
}

fn perception(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios");
    let mut group = c.benchmark_group("perception");
    group.throughput(Throughput::Elements(1));
    for name in ["narrow-waterway", "formation-complex"] {
        let scenario =
            Scenario::load(&root.join(format!("{name}.ron"))).expect("a bundled scenario");
        let pings = pings(&scenario);
        // The leader and a follower: the follower's pings include the other vehicles.
        for (who, vehicle) in [("leader", 0), ("follower", 1)] {
            let id = format!("{name}/{who}");
            let mut replay = Replay::new(scenario.perception, &pings[vehicle]);
            group.bench_function(BenchmarkId::new("memory_update", &id), |b| {
                b.iter_custom(|iters| replay.update(iters))
            });
            let mut replay = Replay::new(scenario.perception, &pings[vehicle]);
            group.bench_function(BenchmarkId::new("cluster", &id), |b| {
                b.iter_custom(|iters| replay.cluster(iters))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, perception);
criterion_main!(benches);
