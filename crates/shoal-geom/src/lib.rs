//! shoal-geom: the world's geometry, the simulated sonar, perception (hits to convex hulls) and the
//! geometric queries the planners use. It must not depend on any other shoal crate, do I/O, read a
//! clock or own a random generator: randomness is passed in, seeded, by the caller.
//!
//! Only [`Sonar`] and the simulator's ground-truth checks read a [`World`]; everything a pilot
//! decides from goes through a [`Scan`] and the [`Hull`]s of a [`HullMemory`].

pub mod body;
mod free_space;
pub mod hull;
pub mod math;
pub mod perception;
pub mod seeded;
pub mod shape;
pub mod sonar;
pub mod world;

pub use body::VehicleHull;
pub use hull::{Hull, Tangents, passes_between, range_along};
pub use math::{
    APPROX_ATAN2_ERROR, DVec2, Pose, angle_diff, approx_atan2, deg, heading_of, heading_vector,
    point_segment_distance, segment_fraction, wrap_angle,
};
pub use perception::{
    CONFIRM_WITHIN_S, FREE_WATER_TOLERANCE, HullMemory, MAX_TENTATIVE, Perception,
    PerceptionConfig, PerceptionError, Sighting, cluster_hulls, cluster_hulls_excluding,
    free_water_allowance,
};
pub use shape::{Obstacle, ObstacleShape, ShapeError};
pub use sonar::{
    MAX_BEAMS_PER_SECTOR, MAX_RANGE_M, MAX_SECTORS, Scan, SectorLayout, Sonar, SonarConfig,
    SonarError, SonarHit, SonarNoise,
};
pub use world::World;
