//! The ocean current model.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::DVec2;
use shoal_vehicle::{Current, GaussMarkov, TimeStep};

fn variation() -> GaussMarkov {
    GaussMarkov {
        speed_mu: 0.01,
        speed_sigma: 0.05,
        speed_min: 0.1,
        speed_max: 0.5,
        direction_mu: 0.01,
        direction_sigma: 0.05,
        direction_max_deviation: 0.4,
    }
}

#[test]
fn constant_current_points_where_it_flows_and_never_changes() {
    let mut c = Current::constant(0.5, std::f64::consts::FRAC_PI_2).unwrap();
    assert!((c.velocity() - DVec2::new(0.0, 0.5)).length() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let dt = TimeStep::new(1.0).unwrap();
    for _ in 0..100 {
        c.step(&mut rng, dt);
    }
    assert!((c.velocity() - DVec2::new(0.0, 0.5)).length() < 1e-12);
    assert_eq!(Current::none().velocity(), DVec2::ZERO);
}

#[test]
fn gauss_markov_current_varies_within_its_bounds() {
    let mut c = Current::gauss_markov(0.3, 1.0, variation()).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let dt = TimeStep::new(0.5).unwrap();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..20_000 {
        c.step(&mut rng, dt);
        let s = c.speed();
        assert!((0.1..=0.5).contains(&s), "speed {s}");
        assert!(shoal_geom::angle_diff(c.direction(), 1.0).abs() <= 0.4 + 1e-12);
        lo = lo.min(s);
        hi = hi.max(s);
    }
    assert!(
        hi - lo > 0.1,
        "the current should actually vary: [{lo}, {hi}]"
    );
}

#[test]
fn gauss_markov_current_is_reproducible_from_its_seed() {
    let run = |seed| {
        let mut c = Current::gauss_markov(0.3, 1.0, variation()).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let dt = TimeStep::new(0.1).unwrap();
        (0..1000)
            .map(|_| {
                c.step(&mut rng, dt);
                c.velocity()
            })
            .collect::<Vec<_>>()
    };
    assert_eq!(run(3), run(3));
    assert_ne!(run(3), run(4));
}
