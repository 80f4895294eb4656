//! The paper's sector evaluation (Goal, Dist, normalisation, argmax) for N = 16 … 128 sectors,
//! and the corridor ranges a follower plans on in a waterway.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shoal_geom::{DVec2, Pose, SectorLayout};
use shoal_planner::{
    LocalPlanner, PlanRequest, SectorPlanner, SectorPlannerConfig, corridor_ranges,
};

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

/// Per-sector corridor ranges in a 40 m wide waterway, as a follower sees it: both walls'
/// faces sampled every 2 m out to 71 m (the view's reach), beside the returns of one ping; 64
/// sectors over 130 deg, an 11 m half-width, 60 m range.
fn corridor(c: &mut Criterion) {
    let layout = SectorLayout::new(130f64.to_radians(), 64).expect("valid layout");
    let pose = Pose::new(DVec2::new(0.0, 4.0), 0.15);
    let mut points = Vec::new();
    for wall in [-20.0, 20.0] {
        for k in -35..=35 {
            points.push(DVec2::new(2.0 * k as f64, wall));
        }
        for k in 0..60 {
            points.push(DVec2::new(
                8.0 + 0.9 * k as f64,
                wall + 0.01 * (k % 3) as f64,
            ));
        }
    }
    let mut out = Vec::new();
    c.bench_function("corridor_ranges/waterway", |b| {
        b.iter(|| {
            corridor_ranges(
                &layout,
                black_box(&pose),
                11.0,
                60.0,
                black_box(&points),
                &mut out,
            );
            black_box(out[32])
        })
    });
}

criterion_group!(benches, planner_eval, corridor);
criterion_main!(benches);
