//! shoal-benches: criterion benches across shoal's crates, and the fixtures they share. A tool, not
//! a layer: nothing depends on it.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shoal_geom::{DVec2, Obstacle, World};

/// Mean area per obstacle in the bench fields, m^2: one disc per 20 m x 20 m, so a 60 m sonar
/// sees about 28 obstacles in range whatever the world's size.
pub const AREA_PER_OBSTACLE: f64 = 400.0;

/// A square field of `count` discs (radius 1–3 m) at constant density, centred on the origin,
/// seeded; the origin itself is kept free (5 m) so a vehicle can sit there.
pub fn disc_field(count: usize, seed: u64) -> World {
    let half = 0.5 * (count as f64 * AREA_PER_OBSTACLE).sqrt();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut obstacles = Vec::with_capacity(count);
    while obstacles.len() < count {
        let center = DVec2::new(rng.random_range(-half..half), rng.random_range(-half..half));
        let radius = rng.random_range(1.0..3.0);
        if center.length() < radius + 5.0 {
            continue;
        }
        if let Ok(o) = Obstacle::circle(center, radius) {
            obstacles.push(o);
        }
    }
    World::new(obstacles)
}
