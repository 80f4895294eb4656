//! The artificial potential field (Khatib 1986) for one vehicle (paper §3.1, Table 2): an
//! attraction toward the goal, a repulsion from the perceived obstacle points within an influence
//! distance, heading along the total force, constant cruise speed.

use std::f64::consts::TAU;

use shoal_behavior::{
    BehaviorKind, Command, Decision, MemberState, Message, MessageBody, Observation, ObstacleView,
    Pilot, PilotStatus, VehicleId,
};
use shoal_geom::{DVec2, heading_of};

use crate::error::{BaselineError, finite_point, non_negative, positive};
use crate::progress::{ProgressLimits, ProgressMonitor};
use crate::stuck;

/// Below this distance (m) a repulsive point counts as this close: keeps the force finite.
const MIN_REPULSION_DISTANCE: f64 = 0.1;

/// The gains and thresholds of both potential-field pilots ([`ApfPilot`] and
/// [`ApfFormationPilot`](crate::ApfFormationPilot)).
///
/// Forces are in "force units": normalised so that the attraction far from the goal has
/// magnitude `k_att`. Only the direction of the total force steers; its magnitude decides
/// stalls.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ApfParams {
    /// Cruise speed, m/s (1.5, the paper's constant single-vehicle speed). The formation leader's
    /// speed too.
    pub cruise_speed: f64,
    /// k_att: the attraction's magnitude beyond `attract_distance`, force units (typical 1).
    pub k_att: f64,
    /// d_att: within this distance of the attractor the attraction falls linearly to zero
    /// (quadratic well), beyond it is constant (conic), m (typical 10).
    pub attract_distance: f64,
    /// k_rep: the obstacle repulsion gain, force units x m^3 (typical 67500: heading straight
    /// at one obstacle point, repulsion and attraction balance at D_min + R_turn = 30 m, where a
    /// U-turn on the 20 m turning radius still keeps D_min = 10 m; see docs/algorithm.md).
    pub k_rep: f64,
    /// rho0: obstacle points farther than this do not repel, m (typical 50 = D_min + 2 R_turn,
    /// a turning circle beyond the balance distance, inside the 60 m sonar range).
    pub influence: f64,
    /// Obstacle points are grouped by bearing into this many equal sectors around the vehicle
    /// and only the nearest of each repels, so a densely sampled wall does not push harder than a
    /// sparsely sampled one (typical 36, 10 deg each; >= 1).
    pub repulsion_bins: usize,
    /// The inter-vehicle repulsion gain, force units x m^3 (typical 3000: a vehicle at 10 m with
    /// a 15 m influence pushes with the far-field attraction's magnitude). Formation APF only.
    pub k_rep_vehicle: f64,
    /// The inter-vehicle influence distance, m (typical 15). Formation APF only.
    pub vehicle_influence: f64,
    /// The goal (a follower: its slot, with the leader arrived) is reached within this, m
    /// (typical 5).
    pub arrival_radius: f64,
    /// Within this distance of the goal the speed falls in proportion to the distance (floored
    /// at `min_speed`), m (typical 20).
    pub approach_radius: f64,
    /// The slowest commanded speed while underway, m/s (typical 0.5).
    pub min_speed: f64,
    /// The fastest commanded speed (followers catching up), m/s (typical 2.5).
    pub max_speed: f64,
    /// Followers: speed gain on the along-track distance to the slot, 1/s (typical 0.05, as the
    /// proposed method's epsilon).
    pub speed_gain: f64,
    /// Followers are attracted to a point this far ahead of their slot along the leader's
    /// heading, so the attraction does not vanish at the slot, m (typical 10).
    pub lookahead: f64,
    /// Local-minimum detection: the window over which progress toward the goal is measured, s
    /// (typical 60).
    pub progress_window_s: f64,
    /// Local-minimum detection: the least decrease of the distance to the goal over the window,
    /// m (typical 5; cruising straight at 1.5 m/s makes 90).
    pub min_progress: f64,
    /// A total force no larger than this counts as vanished (the vehicle then holds heading),
    /// force units (typical 0.02).
    pub stall_force: f64,
    /// A vanished force lasting this long away from the goal is a local minimum, s (typical 5).
    pub stall_s: f64,
    /// The speed commanded once stuck, heading held, m/s (typical 0: stop where it is).
    pub stuck_speed: f64,
}

impl Default for ApfParams {
    fn default() -> Self {
        Self {
            cruise_speed: 1.5,
            k_att: 1.0,
            attract_distance: 10.0,
            k_rep: 67500.0,
            influence: 50.0,
            repulsion_bins: 36,
            k_rep_vehicle: 3000.0,
            vehicle_influence: 15.0,
            arrival_radius: 5.0,
            approach_radius: 20.0,
            min_speed: 0.5,
            max_speed: 2.5,
            speed_gain: 0.05,
            lookahead: 10.0,
            progress_window_s: 60.0,
            min_progress: 5.0,
            stall_force: 0.02,
            stall_s: 5.0,
            stuck_speed: 0.0,
        }
    }
}

impl ApfParams {
    /// Checks every field.
    pub fn validate(self) -> Result<Self, BaselineError> {
        for (field, value) in [
            ("cruise_speed", self.cruise_speed),
            ("k_att", self.k_att),
            ("attract_distance", self.attract_distance),
            ("influence", self.influence),
            ("vehicle_influence", self.vehicle_influence),
            ("arrival_radius", self.arrival_radius),
            ("approach_radius", self.approach_radius),
            ("max_speed", self.max_speed),
            ("progress_window_s", self.progress_window_s),
        ] {
            positive(field, value)?;
        }
        for (field, value) in [
            ("k_rep", self.k_rep),
            ("k_rep_vehicle", self.k_rep_vehicle),
            ("min_speed", self.min_speed),
            ("speed_gain", self.speed_gain),
            ("lookahead", self.lookahead),
            ("min_progress", self.min_progress),
            ("stall_force", self.stall_force),
            ("stall_s", self.stall_s),
            ("stuck_speed", self.stuck_speed),
        ] {
            non_negative(field, value)?;
        }
        if self.repulsion_bins == 0 {
            return Err(BaselineError::Parameter {
                field: "repulsion_bins",
                value: 0.0,
                expected: "at least 1",
            });
        }
        for (field, value) in [
            ("min_speed", self.min_speed),
            ("cruise_speed", self.cruise_speed),
            ("stuck_speed", self.stuck_speed),
        ] {
            if value > self.max_speed {
                return Err(BaselineError::Parameter {
                    field,
                    value,
                    expected: "no more than max_speed",
                });
            }
        }
        Ok(self)
    }

    /// The speed at `distance` m from the goal: cruise, slowing within `approach_radius`.
    pub(crate) fn approach_speed(&self, distance: f64) -> f64 {
        let fraction = (distance / self.approach_radius).clamp(0.0, 1.0);
        (self.cruise_speed * fraction).max(self.min_speed.min(self.cruise_speed))
    }

    /// Clamps a follower speed to [min_speed, max_speed].
    pub(crate) fn clamp_speed(&self, speed: f64) -> f64 {
        if speed.is_finite() {
            speed.clamp(self.min_speed, self.max_speed)
        } else {
            self.min_speed
        }
    }

    pub(crate) fn progress_limits(&self) -> ProgressLimits {
        ProgressLimits {
            window_s: self.progress_window_s,
            min_progress: self.min_progress,
            stall_s: self.stall_s,
        }
    }
}

/// The attraction toward `attractor`: `k_att (p_g - p) / d_att` within `d_att`, else
/// `k_att` along the unit vector to the attractor (a quadratic well inside a cone).
pub fn attractive_force(position: DVec2, attractor: DVec2, params: &ApfParams) -> DVec2 {
    let offset = attractor - position;
    let distance = offset.length();
    if !(distance.is_finite() && distance > 0.0) {
        return DVec2::ZERO;
    }
    offset / distance * (params.k_att * (distance / params.attract_distance).min(1.0))
}

/// Khatib's repulsion of one point: `gain (1/rho - 1/rho0) / rho^2` along the unit vector from
/// `point` to `position` when `rho < rho0`, else zero (rho floored at 0.1 m). Zero for a point
/// exactly at `position` (there is no away direction) or for non-finite input.
pub fn khatib_repulsion(position: DVec2, point: DVec2, gain: f64, influence: f64) -> DVec2 {
    let away = position - point;
    let rho = away.length();
    if !(rho.is_finite() && rho > 0.0 && rho < influence) {
        return DVec2::ZERO;
    }
    let r = rho.max(MIN_REPULSION_DISTANCE);
    let magnitude = gain * (1.0 / r - 1.0 / influence) / (r * r);
    if magnitude.is_finite() {
        away / rho * magnitude
    } else {
        DVec2::ZERO
    }
}

/// The obstacles' repulsion: the Khatib force (`k_rep`, `influence`) of the nearest point in
/// each of `repulsion_bins` bearing bins around `position`.
pub fn obstacle_repulsion(position: DVec2, points: &[DVec2], params: &ApfParams) -> DVec2 {
    let bins = params.repulsion_bins.max(1);
    let mut nearest: Vec<Option<(f64, DVec2)>> = vec![None; bins];
    let width = TAU / bins as f64;
    for &p in points {
        let offset = p - position;
        let d2 = offset.length_squared();
        if !(d2.is_finite() && d2 < params.influence * params.influence) {
            continue;
        }
        let bearing = heading_of(offset) + std::f64::consts::PI; // (0, 2pi]
        let bin = ((bearing / width) as usize).min(bins - 1);
        if nearest[bin].is_none_or(|(best, _)| d2 < best) {
            nearest[bin] = Some((d2, p));
        }
    }
    nearest
        .iter()
        .flatten()
        .map(|(_, p)| khatib_repulsion(position, *p, params.k_rep, params.influence))
        .sum()
}

/// The other vehicles' repulsion: the Khatib force (`k_rep_vehicle`, `vehicle_influence`) of
/// each.
pub fn vehicle_repulsion(position: DVec2, others: &[DVec2], params: &ApfParams) -> DVec2 {
    others
        .iter()
        .map(|o| khatib_repulsion(position, *o, params.k_rep_vehicle, params.vehicle_influence))
        .sum()
}

/// The forces of a potential-field pilot's latest decision, for plots and tests.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ApfForces {
    /// Toward the goal (or slot), force units.
    pub attractive: DVec2,
    /// Away from the obstacles, force units.
    pub obstacle: DVec2,
    /// Away from the other vehicles, force units (zero for the single-vehicle pilot).
    pub vehicle: DVec2,
}

impl ApfForces {
    /// The total force.
    pub fn total(&self) -> DVec2 {
        self.attractive + self.obstacle + self.vehicle
    }
}

/// Who a single-vehicle baseline is and where it goes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SingleSetup {
    /// The vehicle's id (its state reports carry it).
    pub id: VehicleId,
    /// The goal, world frame, m.
    pub goal: DVec2,
}

impl From<&shoal_behavior::LeaderSetup> for SingleSetup {
    /// A single-vehicle run of a leader's scenario: same id, same goal.
    fn from(leader: &shoal_behavior::LeaderSetup) -> Self {
        Self {
            id: leader.id,
            goal: leader.goal,
        }
    }
}

impl SingleSetup {
    pub(crate) fn validate(self) -> Result<Self, BaselineError> {
        finite_point("goal", self.goal)?;
        Ok(self)
    }
}

/// The single-vehicle potential-field pilot.
///
/// Steers along attraction + obstacle repulsion at the cruise speed; reports
/// [`PilotStatus::Stuck`]`("apf_local_minimum")` and stops (latched) when it makes no progress or
/// its force vanishes, see docs/algorithm.md ("Baselines").
#[derive(Debug, Clone)]
pub struct ApfPilot {
    setup: SingleSetup,
    params: ApfParams,
    view: ObstacleView,
    monitor: ProgressMonitor,
    forces: ApfForces,
    arrived: bool,
    stuck: bool,
}

impl ApfPilot {
    /// A pilot with validated parameters.
    pub fn new(setup: SingleSetup, params: ApfParams) -> Result<Self, BaselineError> {
        Ok(Self {
            setup: setup.validate()?,
            params: params.validate()?,
            view: ObstacleView::default(),
            monitor: ProgressMonitor::default(),
            forces: ApfForces::default(),
            arrived: false,
            stuck: false,
        })
    }

    /// The forces of the latest decision.
    pub fn forces(&self) -> ApfForces {
        self.forces
    }
}

impl Pilot for ApfPilot {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        let pose = observation.pose;
        outbox.push(Message {
            from: self.setup.id,
            sent_at_s: observation.time_s,
            body: MessageBody::Member(MemberState {
                pose,
                speed: observation.speed,
            }),
        });
        let rho = self.setup.goal.distance(pose.position);
        if rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        if self.arrived {
            return hold(pose.heading, PilotStatus::Arrived, None);
        }
        if self.stuck {
            return stuck_decision(&self.params, pose.heading, None);
        }
        self.view.update(
            observation.scan,
            observation.hulls,
            &[],
            self.params.influence,
        );
        self.forces = ApfForces {
            attractive: attractive_force(pose.position, self.setup.goal, &self.params),
            obstacle: obstacle_repulsion(pose.position, self.view.points(), &self.params),
            vehicle: DVec2::ZERO,
        };
        let total = self.forces.total();
        let stalled = stalled(total, &self.params);
        if self.monitor.update(
            observation.time_s,
            rho,
            stalled,
            self.params.progress_limits(),
        ) {
            self.stuck = true;
            return stuck_decision(&self.params, pose.heading, None);
        }
        let heading = if stalled {
            pose.heading
        } else {
            heading_of(total)
        };
        Decision {
            command: Command {
                speed: self.params.approach_speed(rho),
                heading,
            },
            behavior: label(&self.forces),
            status: PilotStatus::Underway,
            formation: None,
        }
    }
}

/// Whether the total force has vanished (or is not a number): the heading is then held.
pub(crate) fn stalled(total: DVec2, params: &ApfParams) -> bool {
    let magnitude = total.length();
    magnitude.is_nan() || magnitude <= params.stall_force
}

/// AvoidObstacle while any obstacle repels, MoveToGoal otherwise.
pub(crate) fn label(forces: &ApfForces) -> BehaviorKind {
    if forces.obstacle != DVec2::ZERO {
        BehaviorKind::AvoidObstacle
    } else {
        BehaviorKind::MoveToGoal
    }
}

/// Stopped at the goal.
pub(crate) fn hold(
    heading: f64,
    status: PilotStatus,
    formation: Option<shoal_formation::FormationKind>,
) -> Decision {
    Decision {
        command: Command {
            speed: 0.0,
            heading,
        },
        behavior: BehaviorKind::Hold,
        status,
        formation,
    }
}

/// The safe command once stuck in a local minimum: heading held, `stuck_speed`.
pub(crate) fn stuck_decision(
    params: &ApfParams,
    heading: f64,
    formation: Option<shoal_formation::FormationKind>,
) -> Decision {
    Decision {
        command: Command {
            speed: params.stuck_speed,
            heading,
        },
        behavior: BehaviorKind::Other,
        status: PilotStatus::Stuck(stuck::APF_LOCAL_MINIMUM),
        formation,
    }
}
