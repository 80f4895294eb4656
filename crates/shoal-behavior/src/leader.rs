//! The leader (paper §2.3): constant speed, move-to-goal or avoid-obstacle by the selection rule,
//! the enlarged safety distance, formation selection from the gap it is about to pass through,
//! the recovery command T_recover after the fan is clear, and the broadcast.

use std::sync::Arc;

use shoal_formation::{Formation, FormationKind};
use shoal_geom::{DVec2, passes_between};
use shoal_planner::{LocalPlanner, PlanRequest, SectorPlanner, SectorTerms};

use crate::config::{BehaviorError, BehaviorParams};
use crate::message::{LeaderBroadcast, Message, MessageBody, Roster, VehicleId};
use crate::view::ObstacleView;
use crate::{BehaviorKind, Command, Decision, Observation, Pilot, PilotStatus};

/// Who the leader is, where it goes, and which formations it chooses between.
#[derive(Debug, Clone, PartialEq)]
pub struct LeaderSetup {
    /// The leader's id (0 by convention).
    pub id: VehicleId,
    /// The obstacle-avoidance goal, world frame, m.
    pub goal: DVec2,
    /// The original formation (the paper's triangle).
    pub original: Formation,
    /// The formation for narrow water (the paper's inline column).
    pub narrow: Formation,
}

/// The leader's pilot.
#[derive(Debug, Clone)]
pub struct LeaderPilot {
    setup: LeaderSetup,
    params: BehaviorParams,
    planner: SectorPlanner,
    view: ObstacleView,
    roster: Roster,
    others: Vec<DVec2>,
    original: Arc<Formation>,
    narrow: Arc<Formation>,
    current: Arc<Formation>,
    formation_seq: u32,
    min_compressible_width: f64,
    last_obstacle_s: f64,
    arrived: bool,
}

impl LeaderPilot {
    /// A leader with validated parameters.
    pub fn new(setup: LeaderSetup, params: BehaviorParams) -> Result<Self, BehaviorError> {
        let params = params.validate()?;
        if setup.narrow.follower_count() != setup.original.follower_count() {
            return Err(BehaviorError::Parameter {
                field: "narrow formation followers",
                value: setup.narrow.follower_count() as f64,
                expected: "the same number of followers as the original formation",
            });
        }
        if !setup.goal.is_finite() {
            return Err(BehaviorError::Parameter {
                field: "goal",
                value: if setup.goal.x.is_finite() {
                    setup.goal.y
                } else {
                    setup.goal.x
                },
                expected: "finite coordinates",
            });
        }
        let min_compressible_width = setup
            .original
            .min_compressible_width(params.vehicle_spacing, params.obstacle_safety)?;
        let original = Arc::new(setup.original.clone());
        let narrow = Arc::new(setup.narrow.clone());
        Ok(Self {
            planner: SectorPlanner::new(params.planner)?,
            view: ObstacleView::default(),
            roster: Roster::default(),
            others: Vec::new(),
            current: original.clone(),
            original,
            narrow,
            formation_seq: 0,
            min_compressible_width,
            last_obstacle_s: f64::NEG_INFINITY,
            arrived: false,
            setup,
            params,
        })
    }

    /// The formation currently commanded.
    pub fn formation(&self) -> &Formation {
        &self.current
    }

    /// The minimum compressible width of the original formation, m (d_min + 2 D_min for the
    /// triangle): narrower gaps make the leader command the narrow formation.
    pub fn min_compressible_width(&self) -> f64 {
        self.min_compressible_width
    }

    /// The safety distance the leader's planner uses in the current formation.
    pub fn safety_distance(&self) -> f64 {
        if self.current.kind() == FormationKind::Inline {
            self.params.inline_safety
        } else {
            self.params.leader_safety()
        }
    }

    /// The narrowest gap between two perceived obstacles that `heading` passes between, if any.
    fn narrowest_gap(&self, observation: &Observation<'_>, heading: f64) -> Option<f64> {
        let origin = observation.pose.position;
        let ids = self.view.hull_ids();
        let mut narrowest: Option<f64> = None;
        for (k, &a) in ids.iter().enumerate() {
            for &b in &ids[k + 1..] {
                let (ha, hb) = (&observation.hulls[a], &observation.hulls[b]);
                if passes_between(origin, heading, ha, hb) {
                    let gap = ha.gap(hb);
                    narrowest = Some(narrowest.map_or(gap, |g: f64| g.min(gap)));
                }
            }
        }
        narrowest
    }

    fn switch_to(&mut self, formation: Arc<Formation>) {
        self.current = formation;
        self.formation_seq += 1;
    }
}

impl Pilot for LeaderPilot {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        for message in observation.inbox {
            if let MessageBody::Member(state) = &message.body {
                self.roster.absorb(message.from, message.sent_at_s, *state);
            }
        }
        self.others.clear();
        self.roster.positions(now, self.setup.id, &mut self.others);
        let max_range = observation.scan.max_range.max(1.0);
        let half_width = self.params.corridor_half_width();
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            max_range + half_width,
        );
        if self.view.sees_obstacle() {
            self.last_obstacle_s = now;
        }

        let to_goal = self.setup.goal - pose.position;
        let rho = to_goal.length();
        if rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        let (command, behavior, status) = if self.arrived {
            (
                Command {
                    speed: 0.0,
                    heading: pose.heading,
                },
                BehaviorKind::Hold,
                PilotStatus::Arrived,
            )
        } else {
            let goal_heading = shoal_geom::heading_of(to_goal);
            // Constant speed, except for the approach to the final goal.
            let speed = self.params.leader_speed
                * (rho / (4.0 * self.params.arrival_radius)).clamp(0.3, 1.0);
            let range_to_goal =
                self.view
                    .range_along(pose.position, goal_heading, half_width, max_range);
            // Free travel equal to the sonar range means nothing was found at all (rule a), even
            // if the sonar reaches less far than the threshold.
            let clear = range_to_goal >= max_range
                || range_to_goal >= self.params.leader_avoid_range.min(rho);
            if clear {
                (
                    Command {
                        speed,
                        heading: goal_heading,
                    },
                    BehaviorKind::MoveToGoal,
                    PilotStatus::Underway,
                )
            } else {
                let safety = self.safety_distance();
                let layout = self.planner.layout();
                let ranges = self
                    .view
                    .sector_ranges(&layout, &pose, half_width, max_range);
                let request = PlanRequest {
                    heading: pose.heading,
                    goal_heading,
                    sector_ranges: ranges,
                    safety_distance: safety,
                };
                match self.planner.plan(&request) {
                    Ok(choice) => (
                        Command {
                            speed,
                            heading: choice.heading,
                        },
                        BehaviorKind::AvoidObstacle,
                        PilotStatus::Underway,
                    ),
                    Err(_) => {
                        let heading = most_open(self.planner.sector_terms(), pose.heading);
                        let speed = self.params.min_speed;
                        (
                            Command { speed, heading },
                            BehaviorKind::AvoidObstacle,
                            PilotStatus::NoAdmissibleHeading,
                        )
                    }
                }
            }
        };

        if !self.arrived {
            if Arc::ptr_eq(&self.current, &self.original) {
                if self
                    .narrowest_gap(observation, command.heading)
                    .is_some_and(|gap| gap < self.min_compressible_width)
                {
                    self.switch_to(self.narrow.clone());
                }
            } else if now - self.last_obstacle_s >= self.params.recover_after_s {
                self.switch_to(self.original.clone());
            }
        }

        outbox.push(Message {
            from: self.setup.id,
            sent_at_s: now,
            body: MessageBody::Leader(LeaderBroadcast {
                pose,
                speed: if self.arrived { 0.0 } else { observation.speed },
                formation: self.current.clone(),
                formation_seq: self.formation_seq,
                arrived: self.arrived,
            }),
        });
        Decision {
            command,
            behavior,
            status,
            formation: Some(self.current.kind()),
        }
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        self.planner.sector_terms()
    }

    fn known_vehicles(&self) -> &[DVec2] {
        &self.others
    }
}

/// The heading of the sector with the longest range (the way out when nothing is admissible).
pub fn most_open(terms: &[SectorTerms], fallback: f64) -> f64 {
    terms
        .iter()
        .max_by(|a, b| a.range.total_cmp(&b.range))
        .map_or(fallback, |t| t.heading)
}
