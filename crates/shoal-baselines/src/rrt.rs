//! RRT (LaValle 1998) for one vehicle (paper §3.1, Table 2): a tree grown from the vehicle's
//! position by seeded random samples (with a goal bias) in a box around start and goal, every edge
//! kept `clearance` away from the obstacles the sonar has revealed so far (the perceived hulls),
//! tracked waypoint by waypoint at constant speed, and replanned when a newly perceived obstacle
//! cuts the remaining path.

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

use shoal_behavior::{
    BehaviorKind, Command, Decision, MemberState, Message, MessageBody, Observation, Pilot,
    PilotStatus,
};
use shoal_geom::{DVec2, Hull, heading_of, point_segment_distance};

use crate::SingleSetup;
use crate::apf::hold;
use crate::error::{BaselineError, non_negative, positive};
use crate::stuck;

/// The tree's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtConfig {
    /// Longest edge of the tree, m (typical 5).
    pub step: f64,
    /// Probability that a sample is the goal itself, in [0, 1] (typical 0.1).
    pub goal_bias: f64,
    /// Samples drawn before giving up, the planning budget (typical 5000, >= 1).
    pub max_iterations: usize,
    /// Samples are drawn in the bounding box of start and goal grown by this on every side, m
    /// (typical 40).
    pub margin: f64,
    /// Greedy shortcutting of the found path (each waypoint joined to the farthest later one it
    /// sees). Off by default: plain RRT, with the tortuous paths the paper reports.
    pub shortcut: bool,
}

impl Default for RrtConfig {
    fn default() -> Self {
        Self {
            step: 5.0,
            goal_bias: 0.1,
            max_iterations: 5000,
            margin: 40.0,
            shortcut: false,
        }
    }
}

impl RrtConfig {
    /// Checks every field.
    pub fn validate(self) -> Result<Self, BaselineError> {
        positive("step", self.step)?;
        positive("margin", self.margin)?;
        if !(self.goal_bias.is_finite() && (0.0..=1.0).contains(&self.goal_bias)) {
            return Err(BaselineError::Parameter {
                field: "goal_bias",
                value: self.goal_bias,
                expected: "a probability in [0, 1]",
            });
        }
        if self.max_iterations == 0 {
            return Err(BaselineError::Parameter {
                field: "max_iterations",
                value: 0.0,
                expected: "at least 1",
            });
        }
        Ok(self)
    }
}

/// Why [`plan_rrt`] returned no path.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum RrtFailure {
    /// An input is not finite (or the configuration is invalid).
    #[error("rrt input {field} is invalid: {value}")]
    InvalidInput {
        /// The offending input.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The start is inside a perceived obstacle: no edge can leave it.
    #[error("the start is inside a perceived obstacle")]
    StartBlocked,
    /// The goal is nearer to a perceived obstacle than the clearance.
    #[error(
        "the goal is {distance} m from a perceived obstacle, nearer than the clearance {clearance} m"
    )]
    GoalBlocked {
        /// The clearance asked for, m.
        clearance: f64,
        /// The goal's distance to the nearest obstacle, m.
        distance: f64,
    },
    /// The budget ran out before the tree reached the goal.
    #[error("no path after {iterations} samples ({nodes} tree nodes)")]
    BudgetExhausted {
        /// Samples drawn.
        iterations: usize,
        /// Nodes in the tree.
        nodes: usize,
    },
}

impl RrtFailure {
    /// The failure's name, as reported in [`PilotStatus::Stuck`].
    pub fn name(&self) -> &'static str {
        match self {
            Self::InvalidInput { .. } | Self::BudgetExhausted { .. } => stuck::RRT_NO_PATH,
            Self::StartBlocked => stuck::RRT_START_BLOCKED,
            Self::GoalBlocked { .. } => stuck::RRT_GOAL_BLOCKED,
        }
    }
}

/// The exact distance from the segment `a`-`b` to `hull`: 0 when they touch or overlap.
///
/// Two disjoint convex sets are nearest at a vertex of one and the other set, so the distance is
/// the least of the endpoints' distances to the hull and the vertices' distances to the segment.
pub fn segment_clearance(a: DVec2, b: DVec2, hull: &Hull) -> f64 {
    let length = a.distance(b);
    if length > 0.0 && hull.cast_ray(a, (b - a) / length, length).is_some() {
        return 0.0;
    }
    let vertices = hull.vertices();
    // A one-vertex hull is a small disc.
    let radius = if vertices.len() == 1 {
        Hull::POINT_RADIUS
    } else {
        0.0
    };
    vertices
        .iter()
        .map(|v| (point_segment_distance(*v, a, b) - radius).max(0.0))
        .fold(
            hull.distance_to_point(a).min(hull.distance_to_point(b)),
            f64::min,
        )
}

/// The least distance from any edge of `path` to any of the `hulls` (infinite without either).
pub fn path_clearance(path: &[DVec2], hulls: &[Hull]) -> f64 {
    let single = path.first().map(|p| [*p, *p]);
    let edges: Vec<(DVec2, DVec2)> = if path.len() >= 2 {
        path.windows(2).map(|w| (w[0], w[1])).collect()
    } else {
        single.iter().map(|p| (p[0], p[1])).collect()
    };
    edges
        .iter()
        .flat_map(|(a, b)| hulls.iter().map(move |h| segment_clearance(*a, *b, h)))
        .fold(f64::INFINITY, f64::min)
}

/// The obstacles an RRT plans around, with each one's required clearance and bounding circle.
struct Map<'a> {
    hulls: &'a [Hull],
    /// Per hull: (centre, radius, required clearance).
    bounds: Vec<(DVec2, f64, f64)>,
}

impl<'a> Map<'a> {
    /// Each hull needs `clearance`, except one the start is already nearer to: it needs only the
    /// start's distance, so a vehicle that drifted close can still plan its way out.
    fn new(hulls: &'a [Hull], start: DVec2, clearance: f64) -> Self {
        let bounds = hulls
            .iter()
            .map(|h| {
                let centre = h.centroid();
                let radius = h
                    .vertices()
                    .iter()
                    .map(|v| v.distance(centre))
                    .fold(Hull::POINT_RADIUS, f64::max);
                (centre, radius, clearance.min(h.distance_to_point(start)))
            })
            .collect();
        Self { hulls, bounds }
    }

    fn edge_free(&self, a: DVec2, b: DVec2) -> bool {
        self.hulls
            .iter()
            .zip(&self.bounds)
            .all(|(hull, &(centre, radius, need))| {
                point_segment_distance(centre, a, b) - radius >= need
                    || segment_clearance(a, b, hull) >= need
            })
    }
}

/// Plans a path from `start` to `goal` around the `obstacles`, every edge at least `clearance`
/// from each (relaxed, for an obstacle the start is already nearer to, to the start's distance):
/// plain RRT with goal bias, drawing from `rng`. The path starts at `start` and ends at `goal`.
pub fn plan_rrt(
    start: DVec2,
    goal: DVec2,
    obstacles: &[Hull],
    clearance: f64,
    config: &RrtConfig,
    rng: &mut ChaCha8Rng,
) -> Result<Vec<DVec2>, RrtFailure> {
    for (field, value) in [
        ("start.x", start.x),
        ("start.y", start.y),
        ("goal.x", goal.x),
        ("goal.y", goal.y),
    ] {
        if !value.is_finite() {
            return Err(RrtFailure::InvalidInput { field, value });
        }
    }
    if !(clearance.is_finite() && clearance >= 0.0) {
        return Err(RrtFailure::InvalidInput {
            field: "clearance",
            value: clearance,
        });
    }
    if let Err(BaselineError::Parameter { field, value, .. }) = config.validate() {
        return Err(RrtFailure::InvalidInput { field, value });
    }
    if obstacles.iter().any(|h| h.contains(start)) {
        return Err(RrtFailure::StartBlocked);
    }
    let map = Map::new(obstacles, start, clearance);
    if let Some(distance) = obstacles
        .iter()
        .zip(&map.bounds)
        .filter(|(h, b)| h.distance_to_point(goal) < b.2)
        .map(|(h, _)| h.distance_to_point(goal))
        .reduce(f64::min)
    {
        return Err(RrtFailure::GoalBlocked {
            clearance,
            distance,
        });
    }
    // The box holds start, goal and every known obstacle, grown by the margin: a path around an
    // obstacle wider than the start-goal box must be samplable.
    let (lo, hi) = obstacles
        .iter()
        .flat_map(|h| h.vertices().iter().copied())
        .fold((start.min(goal), start.max(goal)), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    let lo = lo - DVec2::splat(config.margin);
    let span = hi + DVec2::splat(config.margin) - lo;

    let mut nodes = vec![start];
    let mut parents = vec![0usize];
    let reached = |nodes: &[DVec2], i: usize| {
        nodes[i].distance(goal) <= config.step && map.edge_free(nodes[i], goal)
    };
    let mut last = if reached(&nodes, 0) { Some(0) } else { None };
    let mut iterations = 0;
    while last.is_none() && iterations < config.max_iterations {
        iterations += 1;
        let sample = if rng.random::<f64>() < config.goal_bias {
            goal
        } else {
            lo + span * DVec2::new(rng.random::<f64>(), rng.random::<f64>())
        };
        let (nearest, d2) = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (i, n.distance_squared(sample)))
            .fold(
                (0, f64::INFINITY),
                |best, c| if c.1 < best.1 { c } else { best },
            );
        let d = d2.sqrt();
        if d < 1e-9 {
            continue;
        }
        let from = nodes[nearest];
        let new = if d <= config.step {
            sample
        } else {
            from + (sample - from) * (config.step / d)
        };
        if !map.edge_free(from, new) {
            continue;
        }
        nodes.push(new);
        parents.push(nearest);
        if reached(&nodes, nodes.len() - 1) {
            last = Some(nodes.len() - 1);
        }
    }
    let Some(last) = last else {
        return Err(RrtFailure::BudgetExhausted {
            iterations,
            nodes: nodes.len(),
        });
    };
    let mut path = vec![goal];
    let mut i = last;
    loop {
        if nodes[i] != goal {
            path.push(nodes[i]);
        }
        if i == 0 {
            break;
        }
        i = parents[i];
    }
    if path.last() != Some(&start) {
        path.push(start);
    }
    path.reverse();
    if config.shortcut {
        path = shortcut(&path, &map);
    }
    Ok(path)
}

/// Joins each waypoint to the farthest later one it can reach by a free edge.
fn shortcut(path: &[DVec2], map: &Map<'_>) -> Vec<DVec2> {
    let mut out = vec![path[0]];
    let mut i = 0;
    while i + 1 < path.len() {
        let j = (i + 1..path.len())
            .rev()
            .find(|&j| map.edge_free(path[i], path[j]))
            .unwrap_or(i + 1);
        out.push(path[j]);
        i = j;
    }
    out
}

/// The RRT pilot's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtParams {
    /// Seed of the pilot's sampler (ChaCha8): one seed, one sequence of plans.
    pub seed: u64,
    /// The tree.
    pub planner: RrtConfig,
    /// Least distance from a planned edge to a perceived obstacle, m (typical 10, the proposed
    /// method's D_min).
    pub clearance: f64,
    /// Constant cruise speed, m/s (1.5, the paper's single-vehicle speed).
    pub cruise_speed: f64,
    /// Within this distance of the goal the speed falls in proportion (floored at `min_speed`), m
    /// (typical 20).
    pub approach_radius: f64,
    /// The slowest commanded speed while underway, m/s (typical 0.5).
    pub min_speed: f64,
    /// A waypoint is passed within this distance (or once the vehicle is past it along its
    /// edge), m (typical 3).
    pub waypoint_radius: f64,
    /// The goal is reached within this distance, m (typical 5).
    pub arrival_radius: f64,
    /// After a failed plan, wait this long before planning again, s (typical 5).
    pub retry_s: f64,
    /// The behaviour reads AvoidObstacle while a perceived obstacle is within this distance, m
    /// (typical 30, the sector planner's Ds).
    pub avoid_range: f64,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            seed: 0,
            planner: RrtConfig::default(),
            clearance: 10.0,
            cruise_speed: 1.5,
            approach_radius: 20.0,
            min_speed: 0.5,
            waypoint_radius: 3.0,
            arrival_radius: 5.0,
            retry_s: 5.0,
            avoid_range: 30.0,
        }
    }
}

impl RrtParams {
    /// Checks every field.
    pub fn validate(self) -> Result<Self, BaselineError> {
        self.planner.validate()?;
        for (field, value) in [
            ("cruise_speed", self.cruise_speed),
            ("approach_radius", self.approach_radius),
            ("waypoint_radius", self.waypoint_radius),
            ("arrival_radius", self.arrival_radius),
        ] {
            positive(field, value)?;
        }
        for (field, value) in [
            ("clearance", self.clearance),
            ("min_speed", self.min_speed),
            ("retry_s", self.retry_s),
            ("avoid_range", self.avoid_range),
        ] {
            non_negative(field, value)?;
        }
        if self.min_speed > self.cruise_speed {
            return Err(BaselineError::Parameter {
                field: "min_speed",
                value: self.min_speed,
                expected: "no more than cruise_speed",
            });
        }
        Ok(self)
    }
}

/// How the RRT pilot follows its path and when it gives up, beside [`RrtParams`].
///
/// The path is tracked by carrot chasing: the vehicle steers at the point `lookahead` metres
/// further along the path than its own projection on the edge being tracked; past the goal the
/// path is continued along its last edge, so the goal is approached along that edge instead of
/// being pursued as a point (which a vehicle with a 20 m turning radius orbits when it lies
/// inside its turning circle).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RrtTracking {
    /// Carrot distance along the path ahead of the vehicle's projection, m (typical 10, the
    /// clearance: from a point of the path the chord to the carrot stays within the planned
    /// clearance corridor, so steering at it never cuts into a hull the path avoids).
    pub lookahead: f64,
    /// No-progress detection: the distance to the goal must reach a new low, at least
    /// `min_progress` below the previous one, within this long, s (typical 180: going round a
    /// 150 m obstacle on a tortuous path; infinite disables the test).
    pub progress_window_s: f64,
    /// No-progress detection: the improvement that counts as progress, m (typical 5).
    pub min_progress: f64,
}

impl Default for RrtTracking {
    fn default() -> Self {
        Self {
            lookahead: 10.0,
            progress_window_s: 180.0,
            min_progress: 5.0,
        }
    }
}

impl RrtTracking {
    /// Checks every field.
    pub fn validate(self) -> Result<Self, BaselineError> {
        positive("lookahead", self.lookahead)?;
        non_negative("min_progress", self.min_progress)?;
        if self.progress_window_s.is_nan() || self.progress_window_s <= 0.0 {
            return Err(BaselineError::Parameter {
                field: "progress_window_s",
                value: self.progress_window_s,
                expected: "> 0 (infinite disables the test)",
            });
        }
        Ok(self)
    }
}

/// The point of segment `a`-`b` nearest to `p`, as the fraction along it (unclamped) and the
/// segment's length.
fn projection(p: DVec2, a: DVec2, b: DVec2) -> (f64, f64) {
    let ab = b - a;
    let len = ab.length();
    if len > 1e-9 {
        ((p - a).dot(ab) / (len * len), len)
    } else {
        (1.0, 0.0)
    }
}

/// The single-vehicle RRT pilot: plans on the perceived hulls from its position, tracks the path
/// at constant speed by carrot chasing ([`RrtTracking`]), replans when the remaining path meets a
/// newly perceived obstacle or the vehicle has passed the goal without reaching it. A failed plan
/// reports [`PilotStatus::Stuck`] with the failure's name and stops; so does a vehicle that gets
/// no nearer to the goal for the progress window (`"rrt_no_progress"`, latched).
#[derive(Debug, Clone)]
pub struct RrtPilot {
    setup: SingleSetup,
    params: RrtParams,
    tracking: RrtTracking,
    rng: ChaCha8Rng,
    path: Vec<DVec2>,
    /// The edge being tracked: `path[edge]`-`path[edge + 1]`.
    edge: usize,
    plans: usize,
    failure: Option<(f64, RrtFailure)>,
    /// The lowest distance to the goal that counted as progress, and when.
    best: Option<(f64, f64)>,
    arrived: bool,
    no_progress: bool,
}

impl RrtPilot {
    /// A pilot with validated parameters and the default [`RrtTracking`].
    pub fn new(setup: SingleSetup, params: RrtParams) -> Result<Self, BaselineError> {
        Self::with_tracking(setup, params, RrtTracking::default())
    }

    /// A pilot with validated parameters and path tracking.
    pub fn with_tracking(
        setup: SingleSetup,
        params: RrtParams,
        tracking: RrtTracking,
    ) -> Result<Self, BaselineError> {
        let params = params.validate()?;
        Ok(Self {
            setup: setup.validate()?,
            rng: ChaCha8Rng::seed_from_u64(params.seed),
            params,
            tracking: tracking.validate()?,
            path: Vec::new(),
            edge: 0,
            plans: 0,
            failure: None,
            best: None,
            arrived: false,
            no_progress: false,
        })
    }

    /// The current path (start of the latest plan to the goal); empty before the first plan or
    /// after a failed one.
    pub fn path(&self) -> &[DVec2] {
        &self.path
    }

    /// How many plans succeeded so far (the first plan plus the replans).
    pub fn plans(&self) -> usize {
        self.plans
    }

    /// The latest planning failure, if the pilot is stuck.
    pub fn failure(&self) -> Option<RrtFailure> {
        self.failure.map(|(_, f)| f)
    }

    /// Whether the rest of the path (from the edge being tracked) still keeps its clearance.
    fn remaining_free(&self, position: DVec2, hulls: &[Hull]) -> bool {
        let map = Map::new(hulls, position, self.params.clearance);
        self.path[self.edge..]
            .windows(2)
            .all(|w| map.edge_free(w[0], w[1]))
    }

    /// Moves to the next edge while the vehicle is beyond the end of the tracked one along it,
    /// or within `waypoint_radius` of that end, and on to a later edge within the look-ahead
    /// that is nearer to the vehicle than the tracked one. Returns whether the vehicle is past the goal
    /// along the last edge (with its distance from that edge's line).
    fn advance(&mut self, position: DVec2) -> Option<f64> {
        let last = self.path.len().checked_sub(2)?;
        while self.edge < last {
            let (a, b) = (self.path[self.edge], self.path[self.edge + 1]);
            let (t, _) = projection(position, a, b);
            if t >= 1.0 || position.distance(b) <= self.params.waypoint_radius {
                self.edge += 1;
            } else {
                break;
            }
        }
        // A tortuous path folds back on itself: jump to a later edge within the look-ahead that
        // is nearer to the vehicle than the tracked one (the vehicle has cut across the fold).
        let (t, len) = projection(position, self.path[self.edge], self.path[self.edge + 1]);
        let mut ahead = (1.0 - t.clamp(0.0, 1.0)) * len;
        let mut nearest = (
            point_segment_distance(position, self.path[self.edge], self.path[self.edge + 1]),
            self.edge,
        );
        for k in self.edge + 1..=last {
            if ahead > self.tracking.lookahead {
                break;
            }
            let (a, b) = (self.path[k], self.path[k + 1]);
            let d = point_segment_distance(position, a, b);
            if d < nearest.0 {
                nearest = (d, k);
            }
            ahead += a.distance(b);
        }
        self.edge = nearest.1;
        if self.edge < last {
            return None;
        }
        let (a, b) = (self.path[last], self.path[last + 1]);
        let (t, len) = projection(position, a, b);
        (t >= 1.0 && len > 0.0).then(|| ((position - a).perp_dot(b - a) / len).abs())
    }

    /// The carrot: `lookahead` metres along the path from the vehicle's projection on the
    /// tracked edge, continued past the goal along the last edge.
    fn carrot(&self, position: DVec2) -> DVec2 {
        let mut remaining = self.tracking.lookahead;
        let mut direction = None;
        for (k, w) in self.path.windows(2).enumerate().skip(self.edge) {
            let (t, len) = projection(position, w[0], w[1]);
            if len <= 0.0 {
                continue;
            }
            let from = if k == self.edge {
                t.clamp(0.0, 1.0)
            } else {
                0.0
            };
            let rest = (1.0 - from) * len;
            let unit = (w[1] - w[0]) / len;
            if remaining <= rest {
                return w[0] + unit * (from * len + remaining);
            }
            remaining -= rest;
            direction = Some(unit);
        }
        let goal = self.path.last().copied().unwrap_or(self.setup.goal);
        match direction {
            Some(unit) => goal + unit * remaining,
            None => goal,
        }
    }

    /// Records the distance to the goal; says whether it failed to reach a new low (by
    /// `min_progress`) within the progress window.
    fn stalled(&mut self, now: f64, distance: f64) -> bool {
        if !(now.is_finite() && distance.is_finite()) {
            return false;
        }
        match self.best {
            Some((d, t)) if t <= now && distance > d - self.tracking.min_progress => {
                now - t >= self.tracking.progress_window_s
            }
            _ => {
                self.best = Some((distance, now));
                false
            }
        }
    }
}

impl Pilot for RrtPilot {
    fn decide(&mut self, observation: &Observation<'_>, outbox: &mut Vec<Message>) -> Decision {
        let now = observation.time_s;
        let pose = observation.pose;
        outbox.push(Message {
            from: self.setup.id,
            sent_at_s: now,
            body: MessageBody::Member(MemberState {
                pose,
                speed: observation.speed,
            }),
        });
        let position = pose.position;
        let rho = self.setup.goal.distance(position);
        if rho <= self.params.arrival_radius {
            self.arrived = true;
        }
        // Past the goal along the path's last edge, within the arrival radius of it: the vehicle
        // went by the goal that close.
        let past_goal = self.advance(position);
        if past_goal.is_some_and(|off| off <= self.params.arrival_radius) {
            self.arrived = true;
        }
        if self.arrived {
            return hold(pose.heading, PilotStatus::Arrived, None);
        }
        let stopped = |name: &'static str| Decision {
            command: Command {
                speed: 0.0,
                heading: pose.heading,
            },
            behavior: BehaviorKind::Other,
            status: PilotStatus::Stuck(name),
            formation: None,
        };
        if self.no_progress {
            return stopped(stuck::RRT_NO_PROGRESS);
        }
        if let Some((at, failure)) = self.failure
            && now - at < self.params.retry_s
        {
            return stopped(failure.name());
        }
        if self.stalled(now, rho) {
            self.no_progress = true;
            return stopped(stuck::RRT_NO_PROGRESS);
        }
        let hulls = observation.hulls;
        let need_plan =
            self.path.len() < 2 || past_goal.is_some() || !self.remaining_free(position, hulls);
        if need_plan {
            match plan_rrt(
                position,
                self.setup.goal,
                hulls,
                self.params.clearance,
                &self.params.planner,
                &mut self.rng,
            ) {
                Ok(mut path) => {
                    if path.len() < 2 {
                        path.insert(0, position);
                    }
                    self.path = path;
                    self.edge = 0;
                    self.plans += 1;
                    self.failure = None;
                }
                Err(failure) => {
                    self.path.clear();
                    self.edge = 0;
                    self.failure = Some((now, failure));
                    return stopped(failure.name());
                }
            }
        }
        let carrot = self.carrot(position);
        let heading = if carrot.distance(position) > 1e-9 {
            heading_of(carrot - position)
        } else {
            pose.heading
        };
        let fraction = (rho / self.params.approach_radius).clamp(0.0, 1.0);
        let speed = (self.params.cruise_speed * fraction).max(self.params.min_speed);
        let avoiding = hulls
            .iter()
            .any(|h| h.distance_to_point(position) <= self.params.avoid_range);
        Decision {
            command: Command { speed, heading },
            behavior: if avoiding {
                BehaviorKind::AvoidObstacle
            } else {
                BehaviorKind::MoveToGoal
            },
            status: PilotStatus::Underway,
            formation: None,
        }
    }
}
