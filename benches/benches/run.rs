//! A whole bundled run, start to finish, as `shoal run` does it (proposed pilots, every tick
//! recorded): the narrow waterway, three vehicles, 736.55 s simulated. The real-time factor of
//! the run is 736.55 s / the median.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, criterion_group, criterion_main};
use shoal_sim::Scenario;

fn narrow_waterway(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/narrow-waterway.ron");
    let scenario = Scenario::load(&path).expect("the bundled narrow waterway is valid");
    let mut group = c.benchmark_group("run");
    group.sample_size(20);
    group.bench_function("narrow-waterway", |b| {
        b.iter(|| {
            let pilots = shoal_sim::proposed_pilots(&scenario).expect("valid pilots");
            black_box(shoal_sim::run(&scenario, pilots).expect("valid simulation"))
        })
    });
    group.finish();
}

criterion_group!(benches, narrow_waterway);
criterion_main!(benches);
