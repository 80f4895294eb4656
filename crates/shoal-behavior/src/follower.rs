//! A follower (paper §2.4): virtual target from the leader's broadcast; move-to-goal, avoid
//! (toward the circle-intersection target), keep, follow (the leader's trajectory in an
//! established inline formation); the selection steps a)–d); the formation-change mode; and
//! keeping apart from the other vehicles.

use std::collections::VecDeque;

use shoal_formation::{FormationKind, avoidance_target, virtual_target};
use shoal_geom::SectorLayout;
use shoal_geom::{DVec2, Pose, heading_of, heading_vector};
use shoal_planner::{LocalPlanner, SectorPlanner, SectorTerms};

use crate::config::{BehaviorError, BehaviorParams};
use crate::leader::LeaderPilot;
use crate::message::{
    FRESH_REPORT_S, LeaderBroadcast, MemberState, Message, MessageBody, Roster, VehicleId,
    extrapolate,
};
use crate::separation::{Neighbour, TurnCheck, any_within, keep_apart, stop_short};
use crate::steering::{SideMemory, Steer, SteerRequest, guarded, halted_if_blind, steer};
use crate::view::ObstacleView;
use crate::{BehaviorKind, Command, Decision, Observation, Pilot, PilotStatus};

/// How far ahead the last check against running into a neighbour looks, s: the time a
/// follower needs to coast to a stop from its avoidance speed.
const STOP_SHORT_HORIZON_S: f64 = 10.0;

/// The most leader trajectory points a follower keeps.
const MAX_TRAJECTORY_POINTS: usize = 4096;
/// Leader positions closer than this to the previous kept point are not kept, m.
const TRAJECTORY_SPACING: f64 = 1.0;

/// Who a follower is and whom it follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerSetup {
    /// The follower's id.
    pub id: VehicleId,
    /// The leader's id.
    pub leader: VehicleId,
    /// Index of its slot in the formations' slot lists (follower k uses slot k - 1).
    pub slot: usize,
}

/// A follower's pilot, around obstacles with the local planner `P` (the paper's sector planner
/// by default; any [`LocalPlanner`] goes in with [`FollowerPilot::with_planner`]).
#[derive(Debug, Clone)]
pub struct FollowerPilot<P = SectorPlanner> {
    setup: FollowerSetup,
    params: BehaviorParams,
    planner: P,
    /// The sectors the planner is handed ranges for (`params.planner`'s opening and count).
    layout: SectorLayout,
    view: ObstacleView,
    roster: Roster,
    others: Vec<DVec2>,
    neighbours: Vec<Neighbour>,
    /// The current its navigation estimated at this decision (see [`Observation::current`]).
    current: DVec2,
    /// The command keeping apart put in place of the behaviour's at the last decision, if any.
    detour: Option<Command>,
    leader: Option<(f64, LeaderBroadcast)>,
    seen_seq: Option<u32>,
    reforming: bool,
    established: bool,
    arrived: bool,
    trajectory: VecDeque<DVec2>,
    /// The sector terms of the plan behind the latest avoidance decision.
    terms: Vec<SectorTerms>,
    /// This follower's place in the column the leader last commanded, if it is one.
    column_rank: Option<usize>,
    /// A formation command arrived whose column place is still to be worked out.
    rank_pending: bool,
    /// Where the leader was when it first said it had arrived.
    arrived_leader: Option<Pose>,
    /// The mission's goal, if the follower was told it before launch.
    mission_goal: Option<DVec2>,
    /// The time of its first decision, s.
    first_decision_s: Option<f64>,
    /// Where it was at its first decision.
    start: Option<DVec2>,
    /// When the vehicle last avoided, and on which side of its goal heading.
    avoid_side: SideMemory,
    /// The leader this follower becomes if its own is lost (see
    /// [`FollowerPilot::with_successor`]).
    successor: Option<Box<LeaderPilot<P>>>,
    /// Whether it leads the group now: its successor decides.
    leading: bool,
}

impl FollowerPilot {
    /// A follower with validated parameters and the paper's sector planner.
    pub fn new(setup: FollowerSetup, params: BehaviorParams) -> Result<Self, BehaviorError> {
        let planner = SectorPlanner::new(params.validate()?.planner)?;
        Self::with_planner(setup, params, planner)
    }
}

impl<P: LocalPlanner> FollowerPilot<P> {
    /// A follower with validated parameters that plans around obstacles with `planner`, handed
    /// sector ranges as [`LeaderPilot::with_planner`] says.
    pub fn with_planner(
        setup: FollowerSetup,
        params: BehaviorParams,
        planner: P,
    ) -> Result<Self, BehaviorError> {
        let params = params.validate()?;
        Ok(Self {
            setup,
            planner,
            layout: SectorPlanner::new(params.planner)?.layout(),
            params,
            view: ObstacleView::default(),
            roster: Roster::forgetting_after(params.lost_link_s),
            others: Vec::new(),
            neighbours: Vec::new(),
            current: DVec2::ZERO,
            detour: None,
            leader: None,
            seen_seq: None,
            reforming: false,
            established: false,
            arrived: false,
            trajectory: VecDeque::new(),
            terms: Vec::new(),
            column_rank: None,
            rank_pending: false,
            arrived_leader: None,
            mission_goal: None,
            successor: None,
            leading: false,
            first_decision_s: None,
            start: None,
            avoid_side: SideMemory::default(),
        })
    }

    /// Whether the commanded formation is established (this follower is at its slot).
    pub fn established(&self) -> bool {
        self.established
    }

    /// The leader's trajectory points this follower holds.
    pub fn trajectory(&self) -> impl Iterator<Item = &DVec2> {
        self.trajectory.iter()
    }

    /// Whether a leader's broadcast from `from`, sent at `sent_at_s`, is the one to follow: its
    /// own leader's; a lower id's (the group's leader is the lowest id that leads: an original
    /// leader heard again after a blackout); or any other's once its own has been silent for
    /// `lost_link_s` (a follower that took the lead). A stranger is not followed before that.
    /// While it leads itself, only a lower id's broadcast is.
    fn follows(&self, from: VehicleId, sent_at_s: f64) -> bool {
        if from == self.setup.id {
            return false;
        }
        if self.leading {
            return from < self.setup.id;
        }
        // Silent since its last broadcast, or, never heard, since this follower's first decision.
        let silent_since = match &self.leader {
            Some((t, _)) => Some(*t),
            None => self.first_decision_s,
        };
        from <= self.setup.leader
            || silent_since.is_some_and(|t| sent_at_s - t > self.params.lost_link_s)
    }

    /// Whether this follower leads the group at `now`, taking the lead or giving it back: it
    /// takes it when its leader has been silent for `lost_link_s` while other followers are
    /// still heard (the link works: the leader is lost) and it has the lowest id of them; it
    /// gives it back when a lower id is heard leading.
    fn leads(&mut self, now: f64) -> bool {
        if self.successor.is_none() {
            return false;
        }
        let lost_link_s = self.params.lost_link_s;
        let since_news = match (&self.leader, self.first_decision_s) {
            (Some((sent, _)), _) => now - sent,
            (None, Some(first)) => now - first,
            (None, None) => 0.0,
        };
        if self.leading {
            if since_news <= lost_link_s && self.setup.leader < self.setup.id {
                self.leading = false;
            }
        } else if since_news > lost_link_s {
            let (me, leader) = (self.setup.id, self.setup.leader);
            let mut others = self
                .roster
                .members(now)
                .map(|(id, _)| id)
                .filter(|&id| id != leader && id != me)
                .peekable();
            self.leading = others.peek().is_some() && others.all(|id| id > me);
        }
        self.leading
    }

    fn absorb(&mut self, message: &Message) {
        match &message.body {
            MessageBody::Leader(_)
                if message.from != self.setup.leader
                    && self.follows(message.from, message.sent_at_s) =>
            {
                // A new leader: what was known of the old one's track and commands is void.
                self.setup.leader = message.from;
                self.leader = None;
                self.seen_seq = None;
                self.trajectory.clear();
                self.column_rank = None;
                self.rank_pending = false;
                self.arrived_leader = None;
                self.established = false;
                self.reforming = true;
                self.absorb(message);
            }
            MessageBody::Leader(broadcast) if message.from == self.setup.leader => {
                if self
                    .leader
                    .as_ref()
                    .is_some_and(|(t, _)| *t > message.sent_at_s)
                {
                    return;
                }
                if self
                    .seen_seq
                    .is_some_and(|seq| seq != broadcast.formation_seq)
                {
                    self.reforming = true;
                    self.established = false;
                    self.rank_pending = true;
                }
                self.seen_seq = Some(broadcast.formation_seq);
                let p = broadcast.pose.position;
                if self
                    .trajectory
                    .back()
                    .is_none_or(|last| last.distance(p) >= TRAJECTORY_SPACING)
                {
                    if self.trajectory.len() == MAX_TRAJECTORY_POINTS {
                        self.trajectory.pop_front();
                    }
                    self.trajectory.push_back(p);
                }
                self.leader = Some((message.sent_at_s, broadcast.clone()));
            }
            MessageBody::Leader(_) => {}
            MessageBody::Member(state) => {
                self.roster.absorb(message.from, message.sent_at_s, *state)
            }
        }
    }

    /// This follower's place among the followers along the leader's heading (0 = nearest the
    /// leader), from the positions it knows; ties go by id.
    fn rank_along(&self, now: f64, pose: &Pose, leader: &Pose) -> usize {
        let dir = heading_vector(leader.heading);
        let along = |p: DVec2| (p - leader.position).dot(dir);
        let mine = along(pose.position);
        self.roster
            .members(now)
            .filter(|(id, _)| *id != self.setup.leader && *id != self.setup.id)
            .filter(|&(id, p)| {
                let a = along(p);
                a > mine || (a == mine && id < self.setup.id)
            })
            .count()
    }

    /// `command` kept apart from the other vehicles (`floor`, m/s, the slowest that may choose),
    /// then stopped short of any it would still run into. Trapped, the
    /// speed is the one steering chose (it may have cut the thrust to coast clear): keeping
    /// apart may slow the vehicle further, never speed it up.
    fn separate(
        &mut self,
        pose: &Pose,
        speed: f64,
        command: Command,
        status: PilotStatus,
        floor: f64,
    ) -> Command {
        let mut limits = self.params.separation_limits(floor);
        limits.current = self.current;
        let mut separated = keep_apart(
            pose,
            speed,
            command,
            self.detour,
            &self.neighbours,
            self.view.points(),
            &limits,
        );
        if status == PilotStatus::NoAdmissibleHeading {
            separated.speed = separated.speed.min(command.speed);
        }
        self.detour = (separated != command).then_some(separated);
        stop_short(
            pose,
            speed,
            separated,
            &self.neighbours,
            &limits,
            self.params.vehicle_spacing,
            STOP_SHORT_HORIZON_S,
        )
    }

    /// Following (§2.4-4): drop the trajectory points already passed, aim at the point one
    /// look-ahead down the path, and set the speed by the path distance to the leader.
    fn follow(
        &mut self,
        pose: &Pose,
        leader: &Pose,
        slot_distance: f64,
        base_speed: f64,
    ) -> Option<Command> {
        let nearest = self
            .trajectory
            .iter()
            .enumerate()
            .min_by(|a, b| {
                a.1.distance_squared(pose.position)
                    .total_cmp(&b.1.distance_squared(pose.position))
            })?
            .0;
        self.trajectory.drain(..nearest);
        while self.trajectory.len() > 1
            && self.trajectory[0].distance(pose.position) < self.params.waypoint_radius
        {
            self.trajectory.pop_front();
        }
        let mut aim = *self.trajectory.back()?;
        let mut travelled = self.trajectory[0].distance(pose.position);
        let mut aim_found = false;
        for (a, b) in self.trajectory.iter().zip(self.trajectory.iter().skip(1)) {
            if !aim_found && travelled >= self.params.lookahead {
                aim = *a;
                aim_found = true;
            }
            travelled += a.distance(*b);
        }
        if !aim_found && travelled >= self.params.lookahead {
            aim = *self.trajectory.back()?;
        } else if !aim_found {
            aim = leader.position;
        }
        let path_to_leader = travelled + self.trajectory.back()?.distance(leader.position);
        let speed = self
            .params
            .clamp_speed(base_speed + self.params.speed_gain * (path_to_leader - slot_distance));
        Some(Command {
            speed,
            heading: heading_of(aim - pose.position),
        })
    }
}

impl<P: LocalPlanner> FollowerPilot<P> {
    /// The leader this follower becomes if its own is lost: one briefed on the mission like the
    /// group's leader (the goal, both formations), under this follower's id. A follower that
    /// has heard nothing from its leader for `lost_link_s`, while it still hears other
    /// followers, takes the lead if its id is the lowest of theirs: its successor decides from
    /// then on, the others follow its broadcasts, and its own slot stays empty. It gives the
    /// lead back to a lower id heard leading (a leader that was only out of touch). Without a
    /// successor a follower never leads.
    pub fn with_successor(mut self, leader: LeaderPilot<P>) -> Self {
        self.successor = Some(Box::new(leader));
        self
    }

    /// Whether this follower leads the group now (it took over from a lost leader).
    pub fn is_leading(&self) -> bool {
        self.leading
    }

    /// The mission's goal, known before launch: a follower that hears nothing from its leader
    /// for `lost_link_s` heads there on its own (without it, it only holds its course, avoiding).
    pub fn with_mission_goal(mut self, goal: DVec2) -> Self {
        self.mission_goal = goal.is_finite().then_some(goal);
        self
    }

    /// A decision without a leader to follow: news for `since_news` seconds is missing. Until
    /// `lost_link_s`, the follower holds its course at minimum speed; after it, it makes for its
    /// own place at the goal: slot k (0-based) lies (k + 1) 1.5 d_min behind the goal along the
    /// line from where it started, so the followers on their own do not all aim at one point.
    /// Obstacles are avoided throughout, other vehicles kept apart from.
    fn without_leader(
        &mut self,
        observation: &Observation<'_>,
        since_news: f64,
        start: DVec2,
    ) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        self.neighbours.clear();
        self.others.clear();
        // A leader silent for `lost_link_s` is presumed lost, like anyone else.
        if let Some((sent, b)) = &self.leader
            && now - sent <= self.params.lost_link_s
        {
            let at = extrapolate(&b.track_pose(), b.speed, now - sent);
            self.neighbours.push(Neighbour::moving(&at, b.speed));
            if now - sent <= FRESH_REPORT_S {
                self.others.push(at.position);
            }
        }
        self.roster
            .neighbours(now, self.setup.id, &mut self.neighbours);
        self.roster.positions(now, self.setup.id, &mut self.others);
        let max_range = observation.scan.max_range.max(1.0);
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            self.params.obstacle_reach(max_range, observation.speed),
        );
        let alone = since_news >= self.params.lost_link_s;
        let place = self.mission_goal.filter(|_| alone).map(|goal| {
            let back = (goal - start).normalize_or_zero();
            goal - back * ((self.setup.slot + 1) as f64 * 1.5 * self.params.vehicle_spacing)
        });
        if let Some(place) = place
            && (self.arrived || place.distance(pose.position) <= self.params.arrival_radius)
        {
            self.arrived = true;
            return Decision {
                command: Command {
                    speed: 0.0,
                    heading: pose.heading,
                },
                behavior: BehaviorKind::Hold,
                status: PilotStatus::Arrived,
                formation: None,
            };
        }
        let (wanted, speed, status) = match place {
            Some(place) => {
                let rho = place.distance(pose.position);
                (
                    heading_of(place - pose.position),
                    (0.05 * rho).clamp(self.params.min_speed, self.params.leader_speed),
                    PilotStatus::Underway,
                )
            }
            None => (
                observation.course,
                self.params.min_speed,
                PilotStatus::Waiting,
            ),
        };
        let half_width = self.params.corridor_half_width();
        let free = self
            .view
            .range_along(pose.position, wanted, half_width, max_range);
        let blocked = free < max_range && free < self.params.follower_avoid_range;
        let (mut command, behavior) = (
            Command {
                speed,
                heading: wanted,
            },
            if blocked {
                BehaviorKind::AvoidObstacle
            } else if place.is_some() {
                BehaviorKind::MoveToGoal
            } else {
                BehaviorKind::Keep
            },
        );
        let mut status = status;
        if blocked {
            let request = SteerRequest {
                pose,
                speed: observation.speed,
                command_speed: speed.max(self.params.avoid_min_speed),
                goal_heading: wanted,
                safety: self.params.obstacle_safety,
                tight_safety: self.params.obstacle_safety,
                max_range,
                side: self.avoid_side.recent(now),
                trapped_turn: self.avoid_side.trapped_turn(now),
                current: self.current,
            };
            let steered = steer(
                &mut self.planner,
                self.layout,
                &mut self.view,
                &self.params,
                &request,
                &mut self.terms,
            );
            self.avoid_side
                .note(now, &request, steered, self.params.steerage_speed);
            match steered {
                Steer::Clear(heading) | Steer::Tight(heading) => {
                    command = Command {
                        speed: speed.max(self.params.avoid_min_speed),
                        heading,
                    };
                }
                Steer::Trapped { heading, speed } => {
                    command = Command { speed, heading };
                    status = PilotStatus::NoAdmissibleHeading;
                }
            }
        }
        let floor = if blocked {
            self.params.avoid_min_speed
        } else {
            self.params.min_speed
        };
        let separated = self.separate(&pose, observation.speed, command, status, floor);
        Decision {
            command: separated,
            behavior,
            status,
            formation: None,
        }
    }
}

/// Whether `point` lies inside either circle a vehicle at `pose` turns on at `radius`.
fn inside_turning_circle(pose: &Pose, point: DVec2, radius: f64) -> bool {
    let port = DVec2::new(-pose.heading.sin(), pose.heading.cos()) * radius;
    [pose.position + port, pose.position - port]
        .iter()
        .any(|centre| centre.distance(point) < radius)
}

impl<P: LocalPlanner> FollowerPilot<P> {
    /// The decision before the heading guard of [`Pilot::decide`].
    fn decide_unguarded(
        &mut self,
        observation: &Observation<'_>,
        outbox: &mut Vec<Message>,
    ) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        self.current = observation.current;
        outbox.push(Message {
            from: self.setup.id,
            sent_at_s: now,
            body: MessageBody::Member(MemberState {
                pose,
                speed: observation.speed,
            }),
        });
        let first_s = *self.first_decision_s.get_or_insert(now);
        let start = *self.start.get_or_insert(pose.position);
        // Without news from the leader (none yet, or none for `lost_link_s`) obstacle avoidance
        // still comes first; after `lost_link_s` the follower heads for the goal on its own.
        let since_news = self
            .leader
            .as_ref()
            .map_or(now - first_s, |(sent, _)| now - sent);
        if self.leader.is_none() || since_news > self.params.lost_link_s {
            return self.without_leader(observation, since_news, start);
        }
        let waiting = Decision {
            command: Command {
                speed: self.params.min_speed,
                heading: observation.course,
            },
            behavior: BehaviorKind::Keep,
            status: PilotStatus::Waiting,
            formation: None,
        };
        let Some((sent_at, broadcast)) = self.leader.clone() else {
            return waiting;
        };
        let formation = broadcast.formation.clone();
        let leader_speed = if broadcast.arrived {
            0.0
        } else {
            broadcast.speed
        };
        // Once the leader has arrived, the slots are where it arrived: a current may carry the
        // stopped leader off, the slots at the goal stay.
        if broadcast.arrived && self.arrived_leader.is_none() {
            self.arrived_leader = Some(broadcast.track_pose());
            // A column arrives in the order its members are in now: a follower that fell
            // behind (cut off, or late to the column) takes the last place rather than one it
            // would have to pass the others, stopped, to reach.
            if formation.kind() == FormationKind::Inline {
                self.rank_pending = true;
            }
        }
        // Where the leader is now: the vehicle to keep apart from (and to mask from the sonar).
        let leader_now = extrapolate(&broadcast.track_pose(), leader_speed, now - sent_at);
        let leader = self.arrived_leader.unwrap_or(leader_now);
        // A column is taken in the order the followers are in along the leader's heading when
        // it is commanded, so nobody has to overtake anybody in narrow water.
        if self.rank_pending {
            self.rank_pending = false;
            self.column_rank = (formation.kind() == FormationKind::Inline)
                .then(|| self.rank_along(now, &pose, &leader))
                .filter(|&r| r < formation.slots().len());
        }
        let slot_index = match (formation.kind(), self.column_rank) {
            (FormationKind::Inline, Some(rank)) => rank,
            _ => self.setup.slot,
        };
        let Some(slot) = formation.slots().get(slot_index).copied() else {
            return waiting;
        };
        let target = virtual_target(&leader, &slot).position;
        let to_target = target - pose.position;
        let rho = to_target.length();

        self.neighbours.clear();
        // The leader keeps its course, but the rules of the road are applied to it as to anyone:
        // a follower that has it on the port side stands on, watching the near term (see
        // docs/algorithm.md, "Keeping apart").
        self.neighbours
            .push(Neighbour::moving(&leader_now, leader_speed));
        self.roster
            .neighbours(now, self.setup.id, &mut self.neighbours);
        // The vehicles whose returns are masked: those a fresh report places.
        self.others.clear();
        if now - sent_at <= FRESH_REPORT_S {
            self.others.push(leader_now.position);
        }
        self.roster.positions(now, self.setup.id, &mut self.others);
        let max_range = observation.scan.max_range.max(1.0);
        let half_width = self.params.corridor_half_width();
        self.view.update(
            observation.scan,
            observation.hulls,
            &self.others,
            self.params.obstacle_reach(max_range, observation.speed),
        );

        // Turn checks from this pose, gathered once when first needed (rule c, avoidance).
        let mut turn_limits = self.params.separation_limits(self.params.min_speed);
        turn_limits.current = self.current;
        let mut turns: Option<TurnCheck> = None;
        let kind = Some(formation.kind());
        if broadcast.arrived && rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        if self.arrived {
            return Decision {
                command: Command {
                    speed: 0.0,
                    heading: pose.heading,
                },
                behavior: BehaviorKind::Hold,
                status: PilotStatus::Arrived,
                formation: kind,
            };
        }
        if rho <= self.params.established_tolerance {
            self.established = true;
            self.reforming = false;
        }

        let leader_dir = heading_vector(leader.heading);
        // A stopped leader has no direction of travel to converge along: aim at the slot itself.
        let lookahead = if broadcast.arrived {
            0.0
        } else {
            self.params.lookahead
        };
        let aim = target + leader_dir * lookahead;
        // Signed along-track error: positive when the slot is ahead of the follower.
        let along = to_target.dot(leader_dir);
        // A slot at rest is approached at a speed that falls with the distance to it, the
        // paper's speed law with the leader's speed 0 and the whole distance as the error: a
        // follower that has passed its slot comes back with way on (at its minimum speed it
        // would turn on a wide circle, and take minutes for each loop).
        let error = if broadcast.arrived { rho } else { along };
        let track_speed = self
            .params
            .clamp_speed(leader_speed + self.params.speed_gain * error);
        // A slot at rest inside one of the follower's turning circles cannot be turned onto: it
        // would circle it for ever. It holds its course until the slot is outside them. The
        // circle is the one at the slower of its speed and the one it is about to take: slow,
        // a vehicle turns wide.
        let turn_speed = observation.speed.min(track_speed);
        let target_heading = if broadcast.arrived
            && inside_turning_circle(&pose, target, turn_limits.turning_radius_at(turn_speed))
        {
            observation.course
        } else {
            heading_of(aim - pose.position)
        };
        // "Ahead or behind" is judged along the formation's direction of travel (the leader's
        // heading): the slot is behind when the follower is ahead of it.
        // Once the leader has stopped, waiting for the slot to come up would wait forever: a
        // follower past its slot goes back to it.
        let ahead = along > 0.0 || broadcast.arrived;
        // Keeping only makes sense while the follower sails roughly with the formation; turned
        // away from it, holding heading would carry it off, so it steers back instead.
        let aligned = (pose.heading - leader.heading).cos() > 0.0;
        let range = |view: &ObstacleView, heading: f64| {
            view.range_along(pose.position, heading, half_width, max_range)
        };
        // Blocked: an obstacle found along the heading, nearer than the threshold.
        let avoid_range = self.params.follower_avoid_range;
        let blocked = |r: f64| r < max_range && r < avoid_range;
        let toward_slot = Command {
            speed: track_speed,
            heading: target_heading,
        };

        let mut status = PilotStatus::Underway;
        let mut avoid_toward = None;
        // The column is followed along the leader's track while the leader is under way, or
        // stopped with this follower's place still ahead; a place the follower has passed (it
        // was catching up when the leader stopped) is come back to like any slot at rest,
        // outside the turning circles, rather than pressed on toward the vehicles ahead.
        let (mut command, mut behavior) = if formation.kind() == FormationKind::Inline
            && self.established
            && (!broadcast.arrived || along > 0.0)
        {
            match self.follow(&pose, &leader, slot.distance, leader_speed) {
                Some(command) => (command, BehaviorKind::Follow),
                None => (toward_slot, BehaviorKind::MoveToGoal),
            }
        } else if self.reforming
            && range(&self.view, heading_of(to_target)) >= rho
            && turns
                .get_or_insert_with(|| {
                    TurnCheck::new(&pose, observation.speed, self.view.points(), &turn_limits)
                })
                .clear(toward_slot)
        {
            (toward_slot, BehaviorKind::Reform)
        } else if ahead || !aligned {
            // The vehicle comes round to the target heading on a turning circle: the arc it
            // sails until then must be clear as well.
            if blocked(range(&self.view, target_heading))
                || !turns
                    .get_or_insert_with(|| {
                        TurnCheck::new(&pose, observation.speed, self.view.points(), &turn_limits)
                    })
                    .clear(toward_slot)
            {
                avoid_toward = Some(target_heading);
                (toward_slot, BehaviorKind::AvoidObstacle)
            } else {
                (toward_slot, BehaviorKind::MoveToGoal)
            }
        } else if blocked(range(&self.view, observation.course)) {
            avoid_toward = Some(observation.course);
            (
                Command {
                    speed: track_speed,
                    heading: observation.course,
                },
                BehaviorKind::AvoidObstacle,
            )
        } else {
            let cos = (heading_of(to_target) - observation.course).cos();
            (
                Command {
                    speed: self.params.clamp_speed(cos * rho),
                    heading: observation.course,
                },
                BehaviorKind::Keep,
            )
        };

        // Obstacle avoidance comes before any formation rule: a follow heading (the leader's
        // track) is checked like any other, with the tight corridor, since the track may run
        // through water narrower than the full corridor.
        if avoid_toward.is_none() && behavior == BehaviorKind::Follow {
            let tight = self.params.tight_corridor(
                self.params.obstacle_safety,
                self.view.nearest_distance(pose.position),
            );
            let free = self
                .view
                .range_along(pose.position, command.heading, tight, max_range);
            // The turn onto it as well: a track point well abeam is reached on a turning circle
            // that may run into what lies ahead.
            let mut limits = turn_limits;
            limits.clearance = tight;
            let turn_clear = TurnCheck::new(&pose, observation.speed, self.view.points(), &limits)
                .clear(command);
            if free < self.params.obstacle_safety.min(max_range) || !turn_clear {
                avoid_toward = Some(command.heading);
                behavior = BehaviorKind::AvoidObstacle;
            }
        }
        if let Some(goal_heading) = avoid_toward {
            let request = SteerRequest {
                pose,
                speed: observation.speed,
                command_speed: command.speed.max(self.params.avoid_min_speed),
                goal_heading,
                safety: self.params.obstacle_safety,
                tight_safety: self.params.obstacle_safety,
                max_range,
                side: self.avoid_side.recent(now),
                trapped_turn: self.avoid_side.trapped_turn(now),
                current: self.current,
            };
            let steered = steer(
                &mut self.planner,
                self.layout,
                &mut self.view,
                &self.params,
                &request,
                &mut self.terms,
            );
            self.avoid_side
                .note(now, &request, steered, self.params.steerage_speed);
            match steered {
                steered @ (Steer::Clear(heading) | Steer::Tight(heading)) => {
                    command.heading = heading;
                    // The target on the leader's circle lies along the decision heading; how far
                    // away it is sets the speed. Steering needs way on, hence the floor.
                    let to_go =
                        avoidance_target(leader.position, pose.position, heading, slot.distance)
                            .map_or(along, |t| if t.along > 0.0 { t.along } else { along });
                    command.speed = self
                        .params
                        .clamp_speed(leader_speed + self.params.speed_gain * to_go)
                        .max(self.params.avoid_min_speed);
                    if matches!(steered, Steer::Tight(_)) {
                        command.speed = command.speed.min(self.params.tight_speed);
                    }
                }
                Steer::Trapped { heading, speed } => {
                    command = Command { speed, heading };
                    status = PilotStatus::NoAdmissibleHeading;
                }
            }
        }
        // Keep apart from the other vehicles, but never at the cost of obstacle clearance; near
        // an obstacle keep way on, so that the vehicle can still turn away.
        let near = self.params.follower_avoid_range + half_width;
        let obstacle_near = any_within(self.view.points(), pose.position, near * near);
        let floor = if behavior == BehaviorKind::AvoidObstacle || obstacle_near {
            self.params.avoid_min_speed
        } else {
            self.params.min_speed
        };
        command = self.separate(&pose, observation.speed, command, status, floor);
        Decision {
            command,
            behavior,
            status,
            formation: kind,
        }
    }
}

impl<P: LocalPlanner> Pilot for FollowerPilot<P> {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        for message in observation.inbox {
            self.absorb(message);
        }
        if self.leads(observation.time_s)
            && let Some(leader) = self.successor.as_deref_mut()
        {
            return leader.decide(observation, outbox);
        }
        // Way on is never commanded at a hull nearer than the safety distance, nor into water a
        // blind sonar cannot see.
        let decision = halted_if_blind(self.decide_unguarded(observation, outbox), observation);
        guarded(decision, observation, self.params.obstacle_safety)
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        match self.successor.as_deref() {
            Some(leader) if self.leading => leader.sector_terms(),
            _ => &self.terms,
        }
    }

    fn known_vehicles(&self) -> &[DVec2] {
        match self.successor.as_deref() {
            Some(leader) if self.leading => leader.known_vehicles(),
            _ => &self.others,
        }
    }
}
