//! Integration tests of shoal-geom: one binary, a module per concept.

mod body;
mod free_water;
mod hull;
mod hull_reference;
mod math;
mod perception;
mod shape;
mod sonar;
mod world;

use proptest::prelude::*;
use shoal_geom::{DVec2, Obstacle};

/// Any obstacle of the three kinds inside a square of half-side `extent` around the origin.
pub(crate) fn obstacle(extent: f64) -> impl Strategy<Value = Obstacle> {
    let center = (-extent..extent, -extent..extent).prop_map(|(x, y)| DVec2::new(x, y));
    prop_oneof![
        (center.clone(), 0.5..8.0f64).prop_map(|(c, r)| Obstacle::circle(c, r).unwrap()),
        (center.clone(), 0.5..6.0f64, 0.5..6.0f64, -3.2..3.2f64)
            .prop_map(|(c, hx, hy, rot)| Obstacle::rect(c, DVec2::new(hx, hy), rot).unwrap()),
        (
            center,
            prop::collection::vec(1.0..8.0f64, 5..12),
            any::<bool>()
        )
            .prop_map(|(c, radii, star)| {
                // A star-shaped outline around c: simple by construction, non-convex when `star`.
                let n = radii.len();
                let vertices: Vec<DVec2> = radii
                    .iter()
                    .enumerate()
                    .map(|(i, &r)| {
                        let a = std::f64::consts::TAU * i as f64 / n as f64;
                        let r = if star && i % 2 == 1 { r * 0.4 } else { r };
                        c + DVec2::from_angle(a) * r
                    })
                    .collect();
                Obstacle::polygon(&vertices).unwrap()
            }),
    ]
}
