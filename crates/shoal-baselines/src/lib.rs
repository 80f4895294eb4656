//! shoal-baselines: the algorithms the paper compares its method against (§3.1, §3.2.2) — the
//! artificial potential field for one vehicle and for a formation, RRT with replanning, and
//! formation-split — behind the same [`Pilot`](shoal_behavior::Pilot) seam, deciding from the
//! same sonar scan and perceived hulls. It depends on shoal-behavior, shoal-planner,
//! shoal-formation and shoal-geom only: never on the simulator or the true world, and it does no
//! I/O, reads no clock and uses no global random generator (the RRT owns a generator seeded from
//! its configuration).
//!
//! Equations, parameters and interpretations are in docs/algorithm.md ("Baselines").

mod apf;
mod apf_formation;
mod error;
mod progress;
mod roster;
mod rrt;
mod split;

pub use apf::{
    ApfForces, ApfParams, ApfPilot, SingleSetup, attractive_force, khatib_repulsion,
    obstacle_repulsion, vehicle_repulsion,
};
pub use apf_formation::ApfFormationPilot;
pub use error::BaselineError;
pub use rrt::{
    RrtConfig, RrtFailure, RrtParams, RrtPilot, RrtTracking, path_clearance, plan_rrt,
    segment_clearance,
};
pub use split::SplitPilot;

use shoal_behavior::{FollowerSetup, LeaderSetup};

/// A vehicle's place in a group, for the formation baselines: the same setups as the proposed
/// method's leader and followers, so one scenario builds either.
///
/// The formation baselines never change formation: a leader commands `original` throughout and
/// ignores `narrow`.
#[derive(Debug, Clone, PartialEq)]
pub enum Role {
    /// The leader: goes to the goal and broadcasts the formation.
    Leader(LeaderSetup),
    /// A follower: goes to its slot of the leader's broadcast formation.
    Follower(FollowerSetup),
}

/// Names of the failure modes a baseline reports as [`PilotStatus::Stuck`](shoal_behavior::PilotStatus::Stuck).
pub mod stuck {
    /// APF: no progress toward the goal over the progress window, or a vanishing force away from
    /// the goal.
    pub const APF_LOCAL_MINIMUM: &str = "apf_local_minimum";
    /// RRT: the iteration budget ran out without reaching the goal.
    pub const RRT_NO_PATH: &str = "rrt_no_path";
    /// RRT: the goal lies within the clearance of a perceived obstacle.
    pub const RRT_GOAL_BLOCKED: &str = "rrt_goal_blocked";
    /// RRT: the vehicle is inside a perceived obstacle, so no edge can leave it.
    pub const RRT_START_BLOCKED: &str = "rrt_start_blocked";
    /// RRT: the distance to the goal reached no new low over the progress window (the vehicle
    /// circles or wanders without getting nearer).
    pub const RRT_NO_PROGRESS: &str = "rrt_no_progress";
}
