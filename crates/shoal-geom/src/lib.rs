//! shoal-geom: the world's geometry, the simulated sonar, perception (hits to convex hulls) and the
//! geometric queries the planners use. It must not depend on any other shoal crate, do I/O, read a
//! clock or own a random generator: randomness is passed in, seeded, by the caller.

pub mod math;

pub use math::{DVec2, Pose, angle_diff, deg, heading_of, heading_vector, wrap_angle};
