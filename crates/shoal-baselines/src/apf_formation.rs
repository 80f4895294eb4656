//! The formation potential field (paper §3.2.2, the comparison of Fig. 17 / Table 6): each
//! follower is attracted to its l-psi slot of the leader's broadcast pose, the leader to the goal;
//! everyone is repelled by the obstacles and by the other vehicles.

use std::sync::Arc;

use shoal_behavior::{
    BehaviorKind, Command, Decision, FollowerSetup, LeaderBroadcast, LeaderSetup, MemberState,
    Message, MessageBody, Observation, ObstacleView, Pilot, PilotStatus,
};
use shoal_formation::{Formation, virtual_target};
use shoal_geom::{DVec2, heading_of, heading_vector};

use crate::Role;
use crate::apf::{
    ApfForces, ApfParams, attractive_force, hold, label, obstacle_repulsion, stalled,
    stuck_decision, vehicle_repulsion,
};
use crate::error::{BaselineError, finite_point};
use crate::progress::{ProgressLimits, ProgressMonitor};
use crate::roster::Roster;

/// A formation potential-field pilot, leader or follower.
///
/// The leader flies like [`ApfPilot`](crate::ApfPilot) (plus the other vehicles' repulsion) and
/// broadcasts its pose and the formation like the proposed leader; a follower is attracted to a
/// point `lookahead` ahead of its slot, its speed set by the along-track distance to the slot.
#[derive(Debug, Clone)]
pub struct ApfFormationPilot {
    role: Role,
    formation: Arc<Formation>,
    params: ApfParams,
    view: ObstacleView,
    roster: Roster,
    others: Vec<DVec2>,
    monitor: ProgressMonitor,
    forces: ApfForces,
    arrived: bool,
    stuck: bool,
}

impl ApfFormationPilot {
    /// A pilot in `role` with validated parameters.
    pub fn new(role: Role, params: ApfParams) -> Result<Self, BaselineError> {
        let params = params.validate()?;
        let formation = match &role {
            Role::Leader(setup) => {
                finite_point("goal", setup.goal)?;
                Arc::new(setup.original.clone())
            }
            Role::Follower(_) => Arc::new(Formation::default()),
        };
        Ok(Self {
            role,
            formation,
            params,
            view: ObstacleView::default(),
            roster: Roster::default(),
            others: Vec::new(),
            monitor: ProgressMonitor::default(),
            forces: ApfForces::default(),
            arrived: false,
            stuck: false,
        })
    }

    /// The leader.
    pub fn leader(setup: LeaderSetup, params: ApfParams) -> Result<Self, BaselineError> {
        Self::new(Role::Leader(setup), params)
    }

    /// A follower.
    pub fn follower(setup: FollowerSetup, params: ApfParams) -> Result<Self, BaselineError> {
        Self::new(Role::Follower(setup), params)
    }

    /// The forces of the latest decision.
    pub fn forces(&self) -> ApfForces {
        self.forces
    }

    fn decide_leader(
        &mut self,
        setup_id: usize,
        goal: DVec2,
        observation: &Observation<'_>,
        outbox: &mut Vec<Message>,
    ) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        self.others.clear();
        self.roster
            .member_positions(now, &[setup_id], &mut self.others);
        let rho = goal.distance(pose.position);
        if rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        let kind = Some(self.formation.kind());
        let decision = if self.arrived {
            hold(pose.heading, PilotStatus::Arrived, kind)
        } else if self.stuck {
            stuck_decision(&self.params, pose.heading, kind)
        } else {
            self.view.update(
                observation.scan,
                observation.hulls,
                &self.others,
                self.params.influence,
            );
            self.forces = ApfForces {
                attractive: attractive_force(pose.position, goal, &self.params),
                obstacle: obstacle_repulsion(pose.position, self.view.points(), &self.params),
                vehicle: vehicle_repulsion(pose.position, &self.others, &self.params),
            };
            let total = self.forces.total();
            let stalled = stalled(total, &self.params);
            if self
                .monitor
                .update(now, rho, stalled, self.params.progress_limits())
            {
                self.stuck = true;
                stuck_decision(&self.params, pose.heading, kind)
            } else {
                Decision {
                    command: Command {
                        speed: self.params.approach_speed(rho),
                        heading: if stalled {
                            pose.heading
                        } else {
                            heading_of(total)
                        },
                    },
                    behavior: label(&self.forces),
                    status: PilotStatus::Underway,
                    formation: kind,
                }
            }
        };
        outbox.push(Message {
            from: setup_id,
            sent_at_s: now,
            body: MessageBody::Leader(LeaderBroadcast {
                pose,
                speed: if self.arrived { 0.0 } else { observation.speed },
                course: observation.course,
                formation: self.formation.clone(),
                formation_seq: 0,
                arrived: self.arrived,
            }),
        });
        decision
    }

    fn decide_follower(&mut self, setup: FollowerSetup, observation: &Observation<'_>) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        let waiting = Decision {
            command: Command {
                speed: self.params.min_speed,
                heading: pose.heading,
            },
            behavior: BehaviorKind::Keep,
            status: PilotStatus::Waiting,
            formation: None,
        };
        let Some((leader, broadcast)) = self.roster.leader_now(now) else {
            return waiting;
        };
        let Some(slot) = broadcast.formation.slots().get(setup.slot).copied() else {
            return waiting;
        };
        let kind = Some(broadcast.formation.kind());
        let leader_arrived = broadcast.arrived;
        let leader_speed = if leader_arrived { 0.0 } else { broadcast.speed };
        let target = virtual_target(&leader, &slot).position;
        let rho = target.distance(pose.position);
        if leader_arrived && rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        if self.arrived {
            return hold(pose.heading, PilotStatus::Arrived, kind);
        }
        let leader_dir = heading_vector(leader.heading);
        let lookahead = if leader_arrived {
            0.0
        } else {
            self.params.lookahead
        };
        let aim = target + leader_dir * lookahead;

        self.others.clear();
        self.others.push(leader.position);
        self.roster
            .member_positions(now, &[setup.id, setup.leader], &mut self.others);
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            self.params.influence,
        );
        self.forces = ApfForces {
            attractive: attractive_force(pose.position, aim, &self.params),
            obstacle: obstacle_repulsion(pose.position, self.view.points(), &self.params),
            vehicle: vehicle_repulsion(pose.position, &self.others, &self.params),
        };
        let total = self.forces.total();
        let stalled = stalled(total, &self.params);
        // The slot moves, so only a lasting vanished force counts as stuck (no progress window).
        let limits = ProgressLimits {
            window_s: f64::INFINITY,
            ..self.params.progress_limits()
        };
        if self.stuck || self.monitor.update(now, rho, stalled, limits) {
            self.stuck = true;
            return stuck_decision(&self.params, pose.heading, kind);
        }
        let along = (target - pose.position).dot(leader_dir);
        Decision {
            command: Command {
                speed: self
                    .params
                    .clamp_speed(leader_speed + self.params.speed_gain * along),
                heading: if stalled {
                    pose.heading
                } else {
                    heading_of(total)
                },
            },
            behavior: label(&self.forces),
            status: PilotStatus::Underway,
            formation: kind,
        }
    }
}

impl Pilot for ApfFormationPilot {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        let leader_id = match &self.role {
            Role::Leader(_) => None,
            Role::Follower(setup) => Some(setup.leader),
        };
        for message in observation.inbox {
            self.roster.absorb(message, leader_id);
        }
        match &self.role {
            Role::Leader(setup) => {
                let (id, goal) = (setup.id, setup.goal);
                self.decide_leader(id, goal, observation, outbox)
            }
            Role::Follower(setup) => {
                let setup = *setup;
                outbox.push(Message {
                    from: setup.id,
                    sent_at_s: observation.time_s,
                    body: MessageBody::Member(MemberState {
                        pose: observation.pose,
                        speed: observation.speed,
                    }),
                });
                self.decide_follower(setup, observation)
            }
        }
    }
}
