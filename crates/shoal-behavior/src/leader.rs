//! The leader (paper §2.3): constant speed, move-to-goal or avoid-obstacle by the selection rule,
//! the enlarged safety distance, formation selection from the gap it is about to pass through,
//! the recovery command T_recover after the fan is clear, and the broadcast.

use std::sync::Arc;

use shoal_formation::{Formation, FormationKind, virtual_target};
use shoal_geom::SectorLayout;
use shoal_geom::{DVec2, Hull, Pose, passes_between};
use shoal_planner::{LocalPlanner, SectorPlanner, SectorTerms};

use crate::config::{BehaviorError, BehaviorParams};
use crate::escape::Escape;
use crate::message::{LeaderBroadcast, Message, MessageBody, Roster, VehicleId};
use crate::route::{Route, Router, Side};
use crate::separation::TurnCheck;
use crate::steering::{SideMemory, Steer, SteerRequest, guarded, halted_if_blind, steer};
use crate::view::ObstacleView;
use crate::{
    BehaviorKind, Command, Decision, FailureKind, Observation, Pilot, PilotFailure, PilotStatus,
};

/// Following a boundary, the leader keeps this much beyond its corridor and half its
/// formation's width from it, m.
const BOUNDARY_EXTRA_M: f64 = 4.0;

/// A gap is a passage the group must take or give up on only between obstacles at least this
/// share of the narrowest passage across: between smaller ones (rocks, piles, clutter) there
/// is a way round close by, which the route and the planner look for, and a stall there is a
/// local minimum (the escape's), not a passage too narrow.
const PASSAGE_FLANK_SHARE: f64 = 0.5;

/// Whether the leader is still closing on its goal: the best distance so far, and when it last
/// came down by `min_progress`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Progress {
    best_m: f64,
    since_s: f64,
}

impl Progress {
    /// Updates with the distance to the goal at `now`; `paused_s` is time not to count (the
    /// leader waiting for its column). Returns how long it has gone without progress, s.
    fn update(&mut self, now: f64, distance: f64, min_progress: f64, paused_s: f64) -> f64 {
        self.since_s += paused_s;
        if distance <= self.best_m - min_progress || !self.best_m.is_finite() {
            self.best_m = distance;
            self.since_s = now;
        }
        now - self.since_s
    }
}

/// A passage narrower than the group can take, seen on the way to the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
struct NarrowPassage {
    width_m: f64,
    seen_at: DVec2,
    seen_s: f64,
    /// The leader's distance to the goal when it saw it, m.
    goal_distance_m: f64,
}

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

/// The leader's pilot, around obstacles with the local planner `P` (the paper's sector planner
/// by default; any [`LocalPlanner`] goes in with [`LeaderPilot::with_planner`]).
#[derive(Debug, Clone)]
pub struct LeaderPilot<P = SectorPlanner> {
    setup: LeaderSetup,
    params: BehaviorParams,
    planner: P,
    /// The sectors the planner is handed ranges for (`params.planner`'s opening and count).
    layout: SectorLayout,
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
    /// When the current formation was commanded, s.
    commanded_s: f64,
    /// The previous decision's time, s.
    last_decision_s: Option<f64>,
    progress: Progress,
    too_narrow: Option<NarrowPassage>,
    /// The sector terms of the plan behind the latest avoidance decision.
    terms: Vec<SectorTerms>,
    /// When the vehicle last avoided, and on which side of its goal heading.
    avoid_side: SideMemory,
    /// The escape from a local minimum under way, if any.
    escape: Option<Escape>,
    /// Why the leader gave up, once it has.
    failure: Option<PilotFailure>,
    /// Since when the leader has found no admissible heading, s.
    trapped_since_s: Option<f64>,
    /// The way to the goal round what it has seen.
    router: Router,
    /// Whether the leader heads along its route rather than the goal's bearing.
    routing: bool,
    /// The side its route has been going round, kept unless the other is much shorter.
    route_side: Option<Side>,
}

impl LeaderPilot {
    /// A leader with validated parameters and the paper's sector planner.
    pub fn new(setup: LeaderSetup, params: BehaviorParams) -> Result<Self, BehaviorError> {
        let planner = SectorPlanner::new(params.validate()?.planner)?;
        Self::with_planner(setup, params, planner)
    }
}

impl<P: LocalPlanner> LeaderPilot<P> {
    /// A leader with validated parameters that plans around obstacles with `planner`. It is
    /// handed the minimum range of each of `params.planner.sectors` sectors over the fan's
    /// `params.planner.opening`, port-most first (see [`LocalPlanner`]).
    pub fn with_planner(
        setup: LeaderSetup,
        params: BehaviorParams,
        planner: P,
    ) -> Result<Self, BehaviorError> {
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
            planner,
            layout: SectorPlanner::new(params.planner)?.layout(),
            view: ObstacleView::default(),
            roster: Roster::forgetting_after(params.lost_link_s),
            others: Vec::new(),
            current: original.clone(),
            original,
            narrow,
            formation_seq: 0,
            min_compressible_width,
            last_obstacle_s: f64::NEG_INFINITY,
            arrived: false,
            commanded_s: 0.0,
            last_decision_s: None,
            progress: Progress {
                best_m: f64::INFINITY,
                since_s: 0.0,
            },
            too_narrow: None,
            terms: Vec::new(),
            avoid_side: SideMemory::default(),
            escape: None,
            failure: None,
            trapped_since_s: None,
            router: Router::default(),
            routing: false,
            route_side: None,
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

    /// The safety distance the leader's planner uses in the current formation: the enlarged
    /// one (paper §2.3) is there so that the followers beside it fit, so a leader without
    /// followers (a lone vehicle, as in the paper's single-AUV experiments of §1) keeps D_min.
    pub fn safety_distance(&self) -> f64 {
        if self.current.kind() == FormationKind::Inline {
            self.params.inline_safety
        } else if self.current.follower_count() == 0 {
            self.params.obstacle_safety
        } else {
            self.params.leader_safety()
        }
    }

    /// The distance the leader keeps from obstacles in tight water: the inline safety distance
    /// in the column, D_min otherwise (its enlarged safety distance is for open water, where the
    /// followers fly beside it).
    pub fn tight_safety(&self) -> f64 {
        if self.current.kind() == FormationKind::Inline {
            self.params.inline_safety
        } else {
            self.params.obstacle_safety
        }
    }

    /// The narrowest passage the group can take: the leader's tight corridor in the narrow
    /// formation (a lone vehicle's: its own), m.
    pub fn narrowest_passage(&self) -> f64 {
        let safety = if self.narrow.kind() == FormationKind::Inline {
            self.params.inline_safety
        } else {
            self.params.obstacle_safety
        };
        self.params.narrowest_passage(safety)
    }

    /// How far from the goal the leader must still be to recover the original formation from a
    /// formed column, m: the followers need about a turning circle's diameter to move sideways
    /// into their slots, and the farthest slot's distance to fall back or catch up on the way.
    /// Nearer the goal a formed column arrives as a column: a reform begun a few metres before
    /// the goal left followers stopped where the leader stopped, pointed at it, with no way
    /// forward that keeps d_min. A column that is not formed (a follower fell behind) recovers
    /// as before: the original slots are nearer the leader than the column's last places.
    pub fn reform_way(&self) -> f64 {
        let farthest = self
            .original
            .slots()
            .iter()
            .map(|slot| slot.distance)
            .fold(0.0, f64::max);
        farthest + 2.0 * self.params.turning_radius
    }

    /// Whether every slot of the current formation has a follower near it.
    fn column_formed(&self, now: f64, pose: &Pose) -> bool {
        let tolerance = self.params.established_tolerance;
        let mut free: Vec<DVec2> = self.roster.members(now).map(|(_, p)| p).collect();
        // Each slot taken by a follower of its own (the followers choose their places in a
        // column by their order, so any follower may fill any slot).
        self.current.slots().iter().all(|slot| {
            let target = virtual_target(pose, slot).position;
            match free.iter().position(|p| p.distance(target) <= tolerance) {
                Some(i) => {
                    free.swap_remove(i);
                    true
                }
                None => false,
            }
        })
    }

    /// The narrowest gap between two perceived obstacles that `heading` passes between, if any,
    /// counting only obstacles at least `min_flank` across (their bounding circles').
    fn narrowest_gap(
        &self,
        observation: &Observation<'_>,
        heading: f64,
        min_flank: f64,
    ) -> Option<f64> {
        let origin = observation.pose.position;
        let ids = self.view.hull_ids();
        let across = |h: &Hull| 2.0 * h.bounding_circle().1;
        let mut narrowest: Option<f64> = None;
        for (k, &a) in ids.iter().enumerate() {
            for &b in &ids[k + 1..] {
                let (ha, hb) = (&observation.hulls[a], &observation.hulls[b]);
                if across(ha) >= min_flank
                    && across(hb) >= min_flank
                    && passes_between(origin, heading, ha, hb)
                {
                    let gap = ha.gap(hb);
                    narrowest = Some(narrowest.map_or(gap, |g: f64| g.min(gap)));
                }
            }
        }
        narrowest
    }

    /// The escape's state machine: a stall begins one (unless a passage too narrow for the
    /// group lies on the way: then the leader gives up, before entering it); the way to the
    /// goal clear again, nearer than where it began, ends it; a loop or an exhausted budget
    /// tries the other side, then gives up.
    fn update_escape(&mut self, now: f64, pose: &Pose, rho: f64, goal_clear: bool, stalled_s: f64) {
        if self.failure.is_some() {
            return;
        }
        // Trapped (no admissible heading) through half a window: the boundary leads nowhere.
        let trapped_long = self
            .trapped_since_s
            .is_some_and(|t| now - t >= 0.5 * self.params.progress_window_s);
        match &mut self.escape {
            Some(e) => {
                e.advance(pose.position);
                if goal_clear && rho < e.start_goal_m - self.params.min_progress {
                    self.escape = None;
                    self.progress = Progress {
                        best_m: rho,
                        since_s: now,
                    };
                } else if trapped_long || e.failed(pose.position, self.params.escape_budget_m) {
                    self.trapped_since_s = None;
                    if e.second_side {
                        self.failure = Some(PilotFailure {
                            kind: FailureKind::NoProgress,
                            at: pose.position,
                            width_m: None,
                        });
                    } else {
                        *e = Escape::new(-e.boundary_side, pose.position, e.start_goal_m, true);
                    }
                }
            }
            None if stalled_s >= self.params.progress_window_s => {
                // The passage was seen while the leader closed on it, so up to a window before
                // the stall began.
                let since = now - stalled_s - self.params.progress_window_s;
                if let Some(n) = self.too_narrow.filter(|n| n.seen_s >= since) {
                    self.failure = Some(PilotFailure {
                        kind: FailureKind::PassageTooNarrow,
                        at: n.seen_at,
                        width_m: Some(n.width_m),
                    });
                } else {
                    // Keep the boundary on the side away from which the leader has been going
                    // round, by its route or else its avoidance (it turned port of the goal: the
                    // obstacle is to starboard).
                    let side = self
                        .route_side
                        .filter(|_| self.routing)
                        .or(self.avoid_side.last())
                        .map_or(-1.0, |s| -s);
                    // Left when nearer the goal than the vehicle ever came before the stall (the
                    // Bug algorithms' leave rule, measured from the hit point): leaving when
                    // nearer than where the escape began lets it circle, if that is farther.
                    let reference = rho.min(self.progress.best_m);
                    self.escape = Some(Escape::new(side, pose.position, reference, false));
                }
            }
            None => {}
        }
    }

    /// Where the leader heads for its goal: the goal's bearing, or, once the straight way has
    /// been closed within the avoidance threshold (the paper's trigger for avoiding), the start
    /// of the way round what it has seen (see [`crate::route`]) until the router finds the
    /// straight way open again. Returns the heading and whether it is the route's.
    fn aim(
        &mut self,
        observation: &Observation<'_>,
        bearing: f64,
        straight_clear: bool,
    ) -> (f64, bool) {
        if straight_clear && !self.routing {
            return (bearing, false);
        }
        self.routing = true;
        // Changing sides means turning round: the toll is half a turning circle.
        let toll_m = std::f64::consts::PI * self.params.turning_radius;
        let route = self.router.route(
            observation.pose.position,
            self.setup.goal,
            observation.hulls,
            self.view.hull_ids(),
            0.5 * self.narrowest_passage(),
            observation.scan.max_range.max(1.0),
            self.route_side.map(|side| (side, toll_m)),
        );
        match route {
            Route::Round { heading, side, .. } => {
                self.route_side = Some(side);
                (heading, true)
            }
            Route::Direct => {
                self.routing = false;
                self.route_side = None;
                (bearing, false)
            }
            Route::Closed => (bearing, false),
        }
    }

    fn switch_to(&mut self, formation: Arc<Formation>, now: f64) {
        self.current = formation;
        self.formation_seq += 1;
        self.commanded_s = now;
    }
}

impl<P: LocalPlanner> LeaderPilot<P> {
    /// The decision before the heading guard of [`Pilot::decide`].
    fn decide_unguarded(
        &mut self,
        observation: &Observation<'_>,
        outbox: &mut Vec<Message>,
    ) -> Decision {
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
        let interval = self.last_decision_s.map_or(0.0, |t| (now - t).max(0.0));
        self.last_decision_s = Some(now);
        // Waiting for the column before a narrow passage: slow, and not counted as a stall; nor
        // is a halt while the sonar is blind.
        let waiting = observation.scan.blind
            || (!Arc::ptr_eq(&self.current, &self.original)
                && now - self.commanded_s < self.params.column_wait_s
                && !self.column_formed(now, &pose));
        let stalled_s = self.progress.update(
            now,
            rho,
            self.params.min_progress,
            if waiting { interval } else { 0.0 },
        );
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
            let bearing = shoal_geom::heading_of(to_goal);
            // Constant speed, except for the approach to the final goal and while the column
            // forms before a narrow passage.
            let speed = if waiting {
                self.params.column_speed
            } else {
                self.params.leader_speed
                    * (rho / (4.0 * self.params.arrival_radius)).clamp(0.3, 1.0)
            };
            // Free travel equal to the sonar range means nothing was found at all (rule a), even
            // if the sonar reaches less far than the threshold.
            let threshold = self.params.leader_avoid_range.min(rho);
            let clear_along = |view: &ObstacleView, heading: f64| {
                let range = view.range_along(pose.position, heading, half_width, max_range);
                range >= max_range || range >= threshold
            };
            let straight_clear = clear_along(&self.view, bearing);
            let was_routing = self.routing;
            let (route_heading, routed) = self.aim(observation, bearing, straight_clear);
            // A route heading the leader cannot turn onto without cutting into its corridor (the
            // way back out of a bay too narrow to turn round in) is no aim; the goal's bearing
            // is, as in the paper.
            let mut limits = self.params.separation_limits(self.params.min_speed);
            limits.clearance = half_width;
            limits.current = observation.current;
            let mut turns: Option<TurnCheck> = None;
            let mut turn_clear = |view: &ObstacleView, heading: f64| {
                turns
                    .get_or_insert_with(|| {
                        TurnCheck::new(&pose, observation.speed, view.points(), &limits)
                    })
                    .clear(Command { speed, heading })
            };
            let turnable = routed && turn_clear(&self.view, route_heading);
            let goal_heading = if turnable { route_heading } else { bearing };
            // Along a route taken up before this decision, its heading is the one judged clear.
            let clear = if turnable && was_routing {
                clear_along(&self.view, goal_heading)
            } else {
                straight_clear
            };
            self.update_escape(now, &pose, rho, clear, stalled_s);
            let escape_heading = self.escape.map(|e| {
                let desired = self.params.corridor_half_width()
                    + 0.5 * self.current.lateral_extent()
                    + BOUNDARY_EXTRA_M;
                e.heading(&pose, self.view.points(), desired, desired + max_range)
            });
            // Rule a) with the turn the vehicle needs to come round to the goal heading: a clear
            // line ahead is no way to go when the arc onto it cuts into the corridor.
            if clear && escape_heading.is_none() && turn_clear(&self.view, goal_heading) {
                (
                    Command {
                        speed,
                        heading: goal_heading,
                    },
                    BehaviorKind::MoveToGoal,
                    PilotStatus::Underway,
                )
            } else {
                // A passage on the way to the goal narrower than the group can take.
                if let Some(width_m) = self
                    .narrowest_gap(
                        observation,
                        bearing,
                        PASSAGE_FLANK_SHARE * self.narrowest_passage(),
                    )
                    .filter(|&gap| gap < self.narrowest_passage())
                {
                    // The sighting nearest the goal is the passage the way depends on.
                    let stale = now - 2.0 * self.params.progress_window_s;
                    if self
                        .too_narrow
                        .is_none_or(|n| rho < n.goal_distance_m || n.seen_s < stale)
                    {
                        self.too_narrow = Some(NarrowPassage {
                            width_m,
                            seen_at: pose.position,
                            seen_s: now,
                            goal_distance_m: rho,
                        });
                    }
                }
                let request = SteerRequest {
                    pose,
                    speed: observation.speed,
                    command_speed: speed,
                    goal_heading: escape_heading.unwrap_or(goal_heading),
                    safety: self.safety_distance(),
                    tight_safety: self.tight_safety(),
                    max_range,
                    side: self.avoid_side.recent(now),
                    trapped_turn: self.avoid_side.trapped_turn(now),
                    current: observation.current,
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
                    Steer::Clear(heading) => (
                        Command { speed, heading },
                        BehaviorKind::AvoidObstacle,
                        PilotStatus::Underway,
                    ),
                    Steer::Tight(heading) => (
                        Command {
                            speed: speed.min(self.params.tight_speed),
                            heading,
                        },
                        BehaviorKind::AvoidObstacle,
                        PilotStatus::Underway,
                    ),
                    Steer::Trapped { heading, speed } => (
                        Command { speed, heading },
                        BehaviorKind::AvoidObstacle,
                        PilotStatus::NoAdmissibleHeading,
                    ),
                }
            }
        };
        self.trapped_since_s = if status == PilotStatus::NoAdmissibleHeading {
            self.trapped_since_s.or(Some(now))
        } else {
            None
        };
        // Given up (a passage too narrow, or no way round on either side): the vehicle holds.
        let (command, status) = match self.failure.filter(|_| !self.arrived) {
            Some(failure) => (
                Command {
                    speed: 0.0,
                    heading: pose.heading,
                },
                PilotStatus::Failed(failure),
            ),
            None => (command, status),
        };

        if !self.arrived {
            if Arc::ptr_eq(&self.current, &self.original) {
                // A gap too narrow even for the column (two posts of a fence, or the pieces of
                // a wall seen through a noisy sonar) calls for a way round, not for the column.
                if self
                    .narrowest_gap(observation, command.heading, 0.0)
                    .is_some_and(|gap| {
                        gap >= self.narrowest_passage() && gap < self.min_compressible_width
                    })
                {
                    self.switch_to(self.narrow.clone(), now);
                }
            } else if now - self.last_obstacle_s >= self.params.recover_after_s
                && (rho >= self.reform_way() || !self.column_formed(now, &pose))
            {
                self.switch_to(self.original.clone(), now);
            }
        }

        outbox.push(Message {
            from: self.setup.id,
            sent_at_s: now,
            body: MessageBody::Leader(LeaderBroadcast {
                pose,
                speed: if self.arrived { 0.0 } else { observation.speed },
                course: observation.course,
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
}

impl<P: LocalPlanner> Pilot for LeaderPilot<P> {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        // Way on is never commanded at a hull nearer than the safety distance, nor into water a
        // blind sonar cannot see.
        let decision = halted_if_blind(self.decide_unguarded(observation, outbox), observation);
        guarded(decision, observation, self.params.obstacle_safety)
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        &self.terms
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
