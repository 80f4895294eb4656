//! The paper's sector evaluation (Goal, Dist, normalisation, argmax) for N = 16 … 128 sectors.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shoal_planner::{LocalPlanner, PlanRequest, SectorPlanner, SectorPlannerConfig};

fn planner_eval(c: &mut Criterion) {
    let mut group = c.benchmark_group("planner_eval");
    for n in [16usize, 32, 64, 128] {
        let mut planner = SectorPlanner::new(SectorPlannerConfig {
            sectors: n,
            ..SectorPlannerConfig::default()
        })
        .expect("valid planner");
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        // A typical cluttered view: about a third of the sectors see something within 60 m.
        let ranges: Vec<f64> = (0..n)
            .map(|_| {
                if rng.random_bool(0.35) {
                    rng.random_range(3.0..60.0)
                } else {
                    60.0
                }
            })
            .collect();
        group.bench_with_input(BenchmarkId::from_parameter(n), &ranges, |b, ranges| {
            b.iter(|| {
                let request = PlanRequest {
                    heading: black_box(0.3),
                    goal_heading: black_box(-0.4),
                    sector_ranges: black_box(ranges),
                    safety_distance: 10.0,
                };
                black_box(planner.plan(&request))
            })
        });
    }
    group.finish();
}

criterion_group!(benches, planner_eval);
criterion_main!(benches);
