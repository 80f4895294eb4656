//! shoal-behavior: the paper's leader and follower behaviours (§2.3, §2.4) — behaviour selection,
//! formation selection, the messages they exchange — behind the [`Pilot`] seam that every
//! algorithm (and every baseline) implements. It depends on shoal-planner, shoal-formation and
//! shoal-geom only, and never sees the true world: a pilot decides from its scan, its perceived
//! hulls, its own state and the messages it received.

/// The formation geometry the behaviours use, re-exported so the layers above need not depend on
/// it directly.
pub use shoal_formation as formation;
/// The planners the behaviours use, re-exported likewise.
pub use shoal_planner as planner;

mod config;
pub mod conformance;
mod escape;
mod follower;
mod leader;
mod message;
mod route;
mod separation;
mod steering;
pub mod testing;
mod view;

pub use config::{BehaviorError, BehaviorParams};
pub use follower::{FollowerPilot, FollowerSetup};
pub use leader::{LeaderPilot, LeaderSetup, most_open};
pub use message::{
    FRESH_REPORT_S, LeaderBroadcast, MemberState, Message, MessageBody, VehicleId, extrapolate,
};
pub use separation::{
    Neighbour, SeparationLimits, TurnCheck, keep_apart, predicted_violation, stop_short,
    track_clear,
};
pub use view::{ObstacleView, VEHICLE_MASK_RADIUS};

use shoal_formation::FormationKind;
use shoal_geom::{DVec2, Hull, Pose, Scan};

/// Everything a pilot may know at a decision tick.
#[derive(Debug, Clone, Copy)]
pub struct Observation<'a> {
    /// Simulation time, s.
    pub time_s: f64,
    /// The vehicle's own pose (from its navigation system).
    pub pose: Pose,
    /// The vehicle's own surge speed, m/s.
    pub speed: f64,
    /// The direction the vehicle makes good over ground, as its navigation estimates it (its
    /// heading plus the crab angle its autopilot holds against the current it estimates), rad:
    /// the heading itself in still water. What "hold the course" holds, since every commanded
    /// direction is steered as a course over ground.
    pub course: f64,
    /// The water's velocity over ground, world frame, m/s, as the vehicle's navigation
    /// estimates it (a DVL's water track against its bottom track); zero in still water. Pilots
    /// predict their tracks drifting with it.
    pub current: DVec2,
    /// The latest sonar ping.
    pub scan: &'a Scan,
    /// The perceived obstacles (the vehicle's hull memory); may include other vehicles, which
    /// pilots tell apart using the messages they received.
    pub hulls: &'a [Hull],
    /// Messages delivered since the previous decision, oldest first.
    pub inbox: &'a [Message],
}

/// What the vehicle is told to do: the paper's decision velocity (speed magnitude and heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// Surge speed set-point, m/s (never negative).
    pub speed: f64,
    /// Heading set-point, rad (world frame), in (-pi, pi].
    pub heading: f64,
}

/// The behaviour a pilot chose at a tick (the row of the selection matrix J that is 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BehaviorKind {
    /// Toward the goal (leader) or the virtual target (follower).
    MoveToGoal,
    /// The sector planner's heading (followers: toward the circle-intersection target).
    AvoidObstacle,
    /// Hold heading and slow down while the virtual target is behind (followers).
    Keep,
    /// Track the leader's trajectory points in an established inline formation (followers).
    Follow,
    /// Straight to the new slot after a formation-change command (followers).
    Reform,
    /// At the goal: stopped.
    Hold,
    /// A baseline's own behaviour (APF, RRT, ...), for timelines.
    Other,
}

impl BehaviorKind {
    /// Every behaviour, in declaration order.
    pub const ALL: [BehaviorKind; 7] = [
        Self::MoveToGoal,
        Self::AvoidObstacle,
        Self::Keep,
        Self::Follow,
        Self::Reform,
        Self::Hold,
        Self::Other,
    ];

    /// A short lower-case name for tables and CSV files.
    pub fn name(self) -> &'static str {
        match self {
            Self::MoveToGoal => "move_to_goal",
            Self::AvoidObstacle => "avoid_obstacle",
            Self::Keep => "keep",
            Self::Follow => "follow",
            Self::Reform => "reform",
            Self::Hold => "hold",
            Self::Other => "other",
        }
    }

    /// Whether the vehicle is avoiding an obstacle (for the recovery-time metric).
    pub fn is_avoiding(self) -> bool {
        self == Self::AvoidObstacle
    }
}

/// How the pilot is doing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PilotStatus {
    /// On its way.
    Underway,
    /// At its goal (a follower: at its slot with the leader arrived).
    Arrived,
    /// The planner found no admissible heading; the command turns toward the most open sector at
    /// minimum speed. A simulator ends the run if this lasts.
    NoAdmissibleHeading,
    /// The pilot has no information to act on (a follower that has not heard its leader).
    Waiting,
    /// A baseline's own failure mode (an APF local minimum, an RRT out of budget), by name.
    Stuck(&'static str),
    /// The pilot has concluded it cannot reach its goal and says why and where; a simulator ends
    /// the run at once. The command is safe (the vehicle slows down or holds).
    Failed(PilotFailure),
}

/// Why a pilot gave up, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PilotFailure {
    /// What went wrong.
    pub kind: FailureKind,
    /// Where (world frame, m): the vehicle's position when it concluded, or the passage's.
    pub at: shoal_geom::DVec2,
    /// The width of the passage that was too narrow, m, when that is the reason.
    pub width_m: Option<f64>,
}

/// The ways the proposed method gives up.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FailureKind {
    /// The only way toward the goal is a passage narrower than the group can take (the narrow
    /// formation's, or a lone vehicle's, narrowest passage), decided before entering it.
    PassageTooNarrow,
    /// The leader has stopped closing on the goal, and escaping along the obstacles' boundary
    /// on both sides did not bring it closer (a local minimum it cannot leave).
    NoProgress,
    /// A follower is cut off from its group: far from its slot, not closing on it, and unable
    /// to rejoin along the leader's track.
    Lost,
}

impl FailureKind {
    /// The outcome's name in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::PassageTooNarrow => "passage_too_narrow",
            Self::NoProgress => "no_progress",
            Self::Lost => "follower_lost",
        }
    }
}

/// A pilot's answer at one decision tick.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decision {
    /// Speed and heading set-points for the autopilot.
    pub command: Command,
    /// The behaviour chosen.
    pub behavior: BehaviorKind,
    /// How the pilot is doing.
    pub status: PilotStatus,
    /// The formation the vehicle believes is commanded, if it flies in one.
    pub formation: Option<FormationKind>,
}

/// The decision seam: from what one vehicle knows, decide its speed and heading, and say what it
/// tells the others. The proposed method's leader and followers implement it, and so does every
/// baseline, so a simulator runs any of them unchanged.
pub trait Pilot {
    /// Decides, pushing any messages to send into `outbox`.
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision;

    /// The latest per-sector planner terms, for plots; empty for pilots without sectors.
    fn sector_terms(&self) -> &[shoal_planner::SectorTerms] {
        &[]
    }

    /// Where this pilot believes the other vehicles are (from their messages), so perception
    /// can keep their sonar returns out of the obstacle memory: a moving vehicle remembered as
    /// an obstacle would leave a trail of phantom hulls. Empty for pilots that do not know.
    fn known_vehicles(&self) -> &[shoal_geom::DVec2] {
        &[]
    }
}

impl<P: Pilot + ?Sized> Pilot for Box<P> {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        (**self).decide(observation, outbox)
    }

    fn sector_terms(&self) -> &[shoal_planner::SectorTerms] {
        (**self).sector_terms()
    }

    fn known_vehicles(&self) -> &[shoal_geom::DVec2] {
        (**self).known_vehicles()
    }
}
