//! Formation-split (paper §3.2.2, Fig. 18 / Table 7): every vehicle avoids obstacles on its own
//! with the paper's sector planner toward its own goal — the leader's goal, or a follower's slot of
//! the leader's broadcast formation — ignoring the formation while an obstacle is near, and
//! regroups (moves to its slot with the along-track speed law) once clear. No circle-intersection
//! target, no formation change.

use std::sync::Arc;

use shoal_behavior::{
    BehaviorKind, BehaviorParams, Command, Decision, FollowerSetup, LeaderBroadcast, LeaderSetup,
    MemberState, Message, MessageBody, Neighbour, Observation, ObstacleView, Pilot, PilotStatus,
    SeparationLimits, keep_apart, most_open,
};
use shoal_formation::{Formation, virtual_target};
use shoal_geom::{DVec2, Pose, heading_of, heading_vector};
use shoal_planner::{LocalPlanner, PlanRequest, SectorPlanner, SectorTerms};

use crate::Role;
use crate::apf::hold;
use crate::error::{BaselineError, finite_point};
use crate::roster::Roster;

/// A formation-split pilot, leader or follower, with the proposed method's parameters (the
/// paper's Table 3), so the comparison changes only the cooperation.
#[derive(Debug, Clone)]
pub struct SplitPilot {
    role: Role,
    formation: Arc<Formation>,
    params: BehaviorParams,
    planner: SectorPlanner,
    view: ObstacleView,
    roster: Roster,
    others: Vec<DVec2>,
    neighbours: Vec<Neighbour>,
    /// The command keeping apart put in place of the choice at the last decision, if any.
    detour: Option<Command>,
    arrived: bool,
}

/// What one decision settled on before keeping apart.
struct Choice {
    command: Command,
    behavior: BehaviorKind,
    status: PilotStatus,
}

impl SplitPilot {
    /// A pilot in `role` with validated parameters.
    pub fn new(role: Role, params: BehaviorParams) -> Result<Self, BaselineError> {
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
            planner: SectorPlanner::new(params.planner)?,
            params,
            view: ObstacleView::default(),
            roster: Roster::default(),
            others: Vec::new(),
            neighbours: Vec::new(),
            detour: None,
            arrived: false,
        })
    }

    /// The leader.
    pub fn leader(setup: LeaderSetup, params: BehaviorParams) -> Result<Self, BaselineError> {
        Self::new(Role::Leader(setup), params)
    }

    /// A follower.
    pub fn follower(setup: FollowerSetup, params: BehaviorParams) -> Result<Self, BaselineError> {
        Self::new(Role::Follower(setup), params)
    }

    /// Whether an obstacle point lies within `range` of `position`.
    fn obstacle_within(&self, position: DVec2, range: f64) -> bool {
        self.view
            .points()
            .iter()
            .any(|p| p.distance_squared(position) < range * range)
    }

    /// The sector planner's heading toward `goal_heading` at `speed`, or the most open sector at
    /// minimum speed when no sector is admissible.
    fn avoid(&mut self, pose: &Pose, max_range: f64, goal_heading: f64, speed: f64) -> Choice {
        let half_width = self.params.corridor_half_width();
        let layout = self.planner.layout();
        let ranges = self
            .view
            .sector_ranges(&layout, pose, half_width, max_range);
        let request = PlanRequest {
            heading: pose.heading,
            goal_heading,
            sector_ranges: ranges,
            safety_distance: self.params.obstacle_safety,
        };
        match self.planner.plan(&request) {
            Ok(choice) => Choice {
                command: Command {
                    speed,
                    heading: choice.heading,
                },
                behavior: BehaviorKind::AvoidObstacle,
                status: PilotStatus::Underway,
            },
            Err(_) => Choice {
                command: Command {
                    speed: self.params.min_speed,
                    heading: most_open(self.planner.sector_terms(), pose.heading),
                },
                behavior: BehaviorKind::AvoidObstacle,
                status: PilotStatus::NoAdmissibleHeading,
            },
        }
    }

    fn decide_leader(
        &mut self,
        id: usize,
        goal: DVec2,
        observation: &Observation<'_>,
        outbox: &mut Vec<Message>,
    ) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        self.neighbours.clear();
        self.roster
            .member_neighbours(now, &[id], &mut self.neighbours);
        self.others.clear();
        self.others
            .extend(self.neighbours.iter().map(|n| n.position));
        let max_range = observation.scan.max_range.max(1.0);
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            self.params.obstacle_reach(max_range, observation.speed),
        );
        let to_goal = goal - pose.position;
        let rho = to_goal.length();
        if rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        let kind = Some(self.formation.kind());
        let decision = if self.arrived {
            hold(pose.heading, PilotStatus::Arrived, kind)
        } else {
            let goal_heading = heading_of(to_goal);
            // Constant speed, slowing only for the final approach (as the proposed leader).
            let speed = self.params.leader_speed
                * (rho / (4.0 * self.params.arrival_radius)).clamp(0.3, 1.0);
            let choice = if self.obstacle_within(pose.position, self.params.leader_avoid_range) {
                self.avoid(&pose, max_range, goal_heading, speed)
            } else {
                Choice {
                    command: Command {
                        speed,
                        heading: goal_heading,
                    },
                    behavior: BehaviorKind::MoveToGoal,
                    status: PilotStatus::Underway,
                }
            };
            self.finish(observation, choice, kind)
        };
        outbox.push(Message {
            from: id,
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
                heading: observation.course,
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
        let to_target = target - pose.position;
        let rho = to_target.length();
        if leader_arrived && rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        if self.arrived {
            return hold(pose.heading, PilotStatus::Arrived, kind);
        }
        self.neighbours.clear();
        self.neighbours
            .push(Neighbour::moving(&leader, leader_speed));
        self.roster
            .member_neighbours(now, &[setup.id, setup.leader], &mut self.neighbours);
        self.others.clear();
        self.others
            .extend(self.neighbours.iter().map(|n| n.position));
        let max_range = observation.scan.max_range.max(1.0);
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            self.params.obstacle_reach(max_range, observation.speed),
        );

        let leader_dir = heading_vector(leader.heading);
        let lookahead = if leader_arrived {
            0.0
        } else {
            self.params.lookahead
        };
        let aim = target + leader_dir * lookahead;
        let target_heading = heading_of(aim - pose.position);
        let choice = if self.obstacle_within(pose.position, self.params.follower_avoid_range) {
            // On its own: the configured cruise speed, no formation speed law.
            let speed = self.params.clamp_speed(self.params.leader_speed);
            self.avoid(&pose, max_range, target_heading, speed)
        } else if (aim - pose.position).dot(heading_vector(pose.heading)) > 0.0 {
            let along = to_target.dot(leader_dir);
            Choice {
                command: Command {
                    speed: self
                        .params
                        .clamp_speed(leader_speed + self.params.speed_gain * along),
                    heading: target_heading,
                },
                behavior: BehaviorKind::MoveToGoal,
                status: PilotStatus::Underway,
            }
        } else {
            // The slot is behind: hold heading and let it come up (never reverse).
            let cos = (heading_of(to_target) - observation.course).cos();
            Choice {
                command: Command {
                    speed: self.params.clamp_speed(cos * rho),
                    heading: observation.course,
                },
                behavior: BehaviorKind::Keep,
                status: PilotStatus::Underway,
            }
        };
        self.finish(observation, choice, kind)
    }

    /// Keeps apart from the other vehicles (never by turning toward an obstacle, as the proposed
    /// followers) and wraps the choice up.
    fn finish(
        &mut self,
        observation: &Observation<'_>,
        choice: Choice,
        formation: Option<shoal_formation::FormationKind>,
    ) -> Decision {
        let floor = if choice.behavior == BehaviorKind::AvoidObstacle {
            self.params.avoid_min_speed
        } else {
            self.params.min_speed
        };
        let command = keep_apart(
            &observation.pose,
            observation.speed,
            choice.command,
            self.detour,
            &self.neighbours,
            self.view.points(),
            &SeparationLimits {
                current: observation.current,
                ..self.params.separation_limits(floor)
            },
        );
        self.detour = (command != choice.command).then_some(command);
        Decision {
            command,
            behavior: choice.behavior,
            status: choice.status,
            formation,
        }
    }
}

impl Pilot for SplitPilot {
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

    fn sector_terms(&self) -> &[SectorTerms] {
        self.planner.sector_terms()
    }
}
