//! shoal-formation: the l-psi formation geometry of the paper (§2.1, §2.4, §3.2.1) — formation
//! shapes, followers' virtual targets, the circle-intersection avoidance target, formation width
//! for the leader's formation selection, formation deviation and recovery time. It depends only
//! on shoal-geom's math types (`DVec2`, `Pose`, angle helpers): never on the world, the sonar,
//! behaviours or the simulator, and it does no I/O, reads no clock and draws no random numbers.
//!
//! Frames: a formation's shape is given in the leader's body frame (x forward, y to port); the
//! leader sits at the origin and follower `i` (vehicle `i + 1`) at
//! `l_i (cos phi_i, sin phi_i)`. Vehicles are indexed 0 = leader, 1..=n = followers, so
//! follower `k` uses slot `k - 1`.
//!
//! ```
//! use shoal_formation::{Formation, virtual_target};
//! use shoal_geom::{DVec2, Pose};
//!
//! let triangle = Formation::paper_triangle();
//! let leader = Pose::new(DVec2::new(100.0, 50.0), 0.0);
//! let port = virtual_target(&leader, &triangle.slots()[0]);
//! // 20 m at 150 deg: 17.3 m behind, 10 m to port.
//! assert!((port.position - DVec2::new(100.0 - 17.320508, 60.0)).length() < 1e-5);
//! ```

mod deviation;
mod error;
mod recovery;
mod shape;
mod target;

pub use deviation::{deviation, deviation_among};
pub use error::FormationError;
pub use recovery::{DEFAULT_RECOVERY_THRESHOLD, RecoveryTracker};
pub use shape::{
    Formation, FormationKind, INLINE_SPACING, MIN_SLOT_SEPARATION, PairDistance, Slot,
    TRIANGLE_ANGLE, TRIANGLE_DISTANCE,
};
pub use target::{
    AvoidanceTarget, IntersectionRule, avoidance_target, avoidance_target_with, virtual_target,
};
