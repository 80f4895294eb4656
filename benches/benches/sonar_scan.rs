//! One sonar ping (64 sectors x 3 beams, 130 deg, 60 m) in worlds of 10 … 10 000 discs at the same
//! density, three ways on the same worlds: the project's culled scan, brute force over every
//! obstacle per beam, and parry's BVH cast per beam.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_benches::disc_field;
use shoal_geom::{Pose, Scan, Sonar, SonarConfig, heading_vector};

fn sonar_scan(c: &mut Criterion) {
    let sonar = Sonar::new(SonarConfig {
        max_range: 60.0,
        sectors: 64,
        beams_per_sector: 3,
        ..SonarConfig::default()
    })
    .expect("valid sonar");
    let pose = Pose::new(Default::default(), 0.4);
    let mut group = c.benchmark_group("sonar_scan");
    for count in [10usize, 100, 1_000, 10_000] {
        let world = disc_field(count, 42);
        let mut rng = ChaCha8Rng::seed_from_u64(0);
        let mut scan = Scan::default();
        group.bench_with_input(BenchmarkId::new("culled", count), &world, |b, world| {
            b.iter(|| {
                sonar.scan_into(world, &[], black_box(&pose), &mut rng, &mut scan);
                black_box(scan.sector_ranges[0])
            })
        });
        let beams: Vec<_> = sonar
            .beam_bearings()
            .iter()
            .map(|b| heading_vector(pose.heading + b))
            .collect();
        group.bench_with_input(
            BenchmarkId::new("bvh_per_beam", count),
            &world,
            |b, world| {
                b.iter(|| {
                    let mut sum = 0.0;
                    for dir in &beams {
                        sum += world
                            .cast_ray(pose.position, *dir, 60.0)
                            .map_or(60.0, |(_, r)| r);
                    }
                    black_box(sum)
                })
            },
        );
        if count <= 1_000 {
            group.bench_with_input(
                BenchmarkId::new("brute_force", count),
                &world,
                |b, world| {
                    b.iter(|| {
                        let mut sum = 0.0;
                        for dir in &beams {
                            sum += world
                                .cast_ray_brute_force(pose.position, *dir, 60.0)
                                .map_or(60.0, |(_, r)| r);
                        }
                        black_box(sum)
                    })
                },
            );
        }
    }
    group.finish();
}

criterion_group!(benches, sonar_scan);
criterion_main!(benches);
