//! Keeping vehicles apart (the paper's concern with "inter-AUV collisions"): a safety filter on a
//! pilot's command. It predicts the vehicle's own track under a command (turning and changing
//! speed at the rates its hull allows) and every known vehicle's track (dead-reckoned at its
//! reported velocity) over a short horizon. A command that keeps d_min from everyone over that
//! horizon passes unchanged; otherwise the nearest command that does is taken, among headings
//! that do not turn toward an obstacle. When no command keeps d_min (the others already too
//! close, or closing too fast), the one that violates it least is taken: d_min is never
//! knowingly violated when it can be kept.

use shoal_geom::{DVec2, Pose, heading_vector, wrap_angle};

use crate::Command;
use crate::view::VEHICLE_MASK_RADIUS;

/// Another vehicle as a pilot knows it: where it is now and how it moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Neighbour {
    /// Its position now (dead-reckoned from its last report), m.
    pub position: DVec2,
    /// Its velocity, m/s (reported speed along reported heading).
    pub velocity: DVec2,
    /// Whether it keeps its course whatever happens, so that giving way to it is always this
    /// vehicle's duty (otherwise the rules of the road decide).
    pub keeps_course: bool,
}

impl Neighbour {
    /// A neighbour moving at `speed` along the heading of `pose`, keeping apart as this vehicle
    /// does.
    pub fn moving(pose: &Pose, speed: f64) -> Self {
        Self {
            position: pose.position,
            velocity: heading_vector(pose.heading) * speed,
            keeps_course: false,
        }
    }

    /// A neighbour that keeps its course: this vehicle always gives way to it.
    pub fn keeping_course(pose: &Pose, speed: f64) -> Self {
        Self {
            keeps_course: true,
            ..Self::moving(pose, speed)
        }
    }
}

/// What the filter needs to know: d_min, the speeds it may command, how the vehicle answers its
/// helm, and how far ahead it looks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeparationLimits {
    /// The distance to keep from any other vehicle, m (d_min plus the clearance margin, see
    /// [`crate::BehaviorParams::separation_limits`]).
    pub spacing: f64,
    /// The slowest speed the filter may command, m/s.
    pub min_speed: f64,
    /// The fastest speed the filter may command, m/s.
    pub max_speed: f64,
    /// The radius of the vehicle's tightest turn at speed, m: its yaw rate is at most speed /
    /// radius.
    pub turning_radius: f64,
    /// Below this speed the rudder no longer holds the vehicle on that circle: the circle
    /// widens as `steerage_speed / speed`, m/s. See [`SeparationLimits::max_yaw_rate`].
    pub steerage_speed: f64,
    /// How fast the vehicle changes speed, m/s².
    pub speed_rate: f64,
    /// Without brakes a vehicle loses speed only to drag: it slows by at most
    /// `coast_drag · speed²`, 1/m, and by no more than `speed_rate` either.
    pub coast_drag: f64,
    /// How far ahead tracks are predicted, s.
    pub horizon_s: f64,
    /// How far from obstacles a turn made to keep apart must keep the vehicle, m (D_min plus
    /// the clearance margin).
    pub clearance: f64,
    /// How far ahead the corridor along a new heading must be clear, m (the follower's
    /// avoidance threshold).
    pub clear_ahead: f64,
    /// The water's velocity over ground, world frame, m/s, as the vehicle's navigation
    /// estimates it (zero in still water): every predicted track drifts with it, the vehicle's
    /// own and its neighbours', so a turn beside a wall in a cross current is judged where the
    /// current carries the vehicle, and keeping apart is judged as before (the same water
    /// carries everyone).
    pub current: DVec2,
}

impl SeparationLimits {
    /// The fastest the vehicle can turn at `speed` (m/s, finite and >= 0), rad/s: speed over the
    /// turning radius, which widens below the steerage speed (a rudder's force goes with the
    /// square of the speed through the water), so a slow vehicle turns slowly and a stopped one
    /// not at all.
    pub fn max_yaw_rate(&self, speed: f64) -> f64 {
        (speed / self.turning_radius_at(speed)).max(0.0)
    }

    /// The radius of the tightest turn at `speed` (m/s, finite and >= 0), m: infinite at rest.
    pub fn turning_radius_at(&self, speed: f64) -> f64 {
        self.turning_radius * (self.steerage_speed / speed).max(1.0)
    }

    /// The most the vehicle can slow down at `speed` (m/s, finite and >= 0) in one second, m/s:
    /// the speed rate, or drag alone where drag is weaker (it coasts on).
    pub fn max_deceleration(&self, speed: f64) -> f64 {
        self.speed_rate.min(self.coast_drag * speed * speed)
    }

    /// How far from the vehicle [`keep_apart`] looks for obstacle points when it sails at
    /// `speed`, m: as far as the vehicle could get within the horizon, plus the clearance.
    pub fn obstacle_reach(&self, speed: f64) -> f64 {
        (self.max_speed.max(speed) + self.current.length()) * self.horizon_s + self.clearance
    }
}

/// Heading offsets tried from the desired heading, in steps of this many degrees, starboard
/// first (the rules of the road: in a head-on meeting both vehicles turn the same way, so they
/// pass instead of mirroring).
const HEADING_STEP_DEG: f64 = 10.0;
/// Steps tried to either side: up to 90 degrees.
const HEADING_STEPS: usize = 9;
/// The share of the horizon over which a vehicle that has the right of way watches a
/// neighbour: it stands on, and acts only when the give-way vehicle has not.
const STAND_ON_FRACTION: f64 = 0.4;
/// Speeds tried between the limits, besides the desired one.
const SPEED_STEPS: usize = 5;

/// The command nearest `desired` (in velocity) that keeps `limits.spacing` from every neighbour
/// over the horizon, for a vehicle at `pose` moving at `speed`. Obstacle clearance comes first:
/// another heading is taken only where the corridor of half-width `limits.clearance` is clear of
/// the `obstacles` points for `limits.clear_ahead`, and any other command only if its predicted
/// track gets no deeper inside that clearance than the desired command's track does (not at
/// all, in open water). When no command keeps the spacing, the one with the least
/// predicted violation (its depth, squared, integrated over time) is returned; inside the
/// spacing of a neighbour already, one that does not close on it if there is one.
/// `previous`, the command this filter returned at the last decision, is held while it still
/// keeps the spacing.
pub fn keep_apart(
    pose: &Pose,
    speed: f64,
    desired: Command,
    previous: Option<Command>,
    neighbours: &[Neighbour],
    obstacles: &[DVec2],
    limits: &SeparationLimits,
) -> Command {
    let finite = pose.position.is_finite()
        && pose.heading.is_finite()
        && desired.speed.is_finite()
        && desired.heading.is_finite();
    if !finite {
        return desired;
    }
    let mut prediction = Prediction::new(pose, speed, neighbours, limits);
    if !prediction.violates(desired) {
        return desired;
    }
    // Obstacle points the vehicle could reach within the horizon.
    let reach = limits.obstacle_reach(speed);
    let near: Vec<DVec2> = obstacles
        .iter()
        .copied()
        .filter(|p| p.distance_squared(pose.position) <= reach * reach)
        .collect();
    let mut desired_intrusion = None;
    let mut obstacle_ok = |prediction: &mut Prediction<'_>, candidate: Command| {
        if candidate.heading != desired.heading
            && !corridor_clear(pose.position, candidate.heading, limits, &near)
        {
            return false;
        }
        let allowed = *desired_intrusion
            .get_or_insert_with(|| prediction.intrusion(desired, &near, limits.clearance));
        prediction.intrusion_until(candidate, &near, limits.clearance, allowed) <= allowed
    };
    // A way round chosen at the previous decision is held while it stays clear and still one
    // of the candidates: re-choosing from scratch every decision would cut back toward the
    // neighbour before passing it.
    let max_offset = HEADING_STEPS as f64 * HEADING_STEP_DEG.to_radians() + 1e-9;
    if let Some(previous) = previous
        && wrap_angle(previous.heading - desired.heading).abs() <= max_offset
        && !prediction.violates(previous)
        && obstacle_ok(&mut prediction, previous)
    {
        return previous;
    }
    let wanted = heading_vector(desired.heading) * desired.speed;
    let low = limits.min_speed.min(limits.max_speed);
    let speed_at = |k: usize| low + (limits.max_speed - low) * k as f64 / (SPEED_STEPS - 1) as f64;
    // (violation, cost, command, direction), starboard first so that ties go to starboard.
    // Violations are predicted lazily: most of the time one of the nearest commands keeps the
    // spacing.
    let mut candidates = Vec::with_capacity((2 * HEADING_STEPS + 1) * (SPEED_STEPS + 1));
    for step in 0..=2 * HEADING_STEPS {
        // 0, -10, +10, -20, +20, … degrees.
        let magnitude = step.div_ceil(2) as f64 * HEADING_STEP_DEG.to_radians();
        let offset = if step % 2 == 1 { -magnitude } else { magnitude };
        let heading = wrap_angle(desired.heading + offset);
        let dir = heading_vector(heading);
        let speeds = std::iter::once(desired.speed).chain((0..SPEED_STEPS).map(speed_at));
        for candidate_speed in speeds {
            let candidate = Command {
                speed: candidate_speed,
                heading,
            };
            let cost = (dir * candidate_speed - wanted).length_squared();
            candidates.push((None, cost, candidate, dir));
        }
    }
    // Inside d_min of someone already, headings that turn away from them are tried too, however
    // far they are from the desired one.
    for n in neighbours {
        let offset = pose.position - n.position;
        if offset.length() >= limits.spacing || offset == DVec2::ZERO {
            continue;
        }
        let away = offset.y.atan2(offset.x);
        for turn in [0.0, -0.25, 0.25, -0.5, 0.5].map(|f| f * std::f64::consts::PI) {
            let heading = wrap_angle(away + turn);
            let dir = heading_vector(heading);
            for k in 0..SPEED_STEPS {
                let candidate = Command {
                    speed: speed_at(k),
                    heading,
                };
                let cost = (dir * candidate.speed - wanted).length_squared();
                candidates.push((None, cost, candidate, dir));
            }
        }
    }
    // Inside d_min of someone already, never close on them further while anything else will
    // do; only if nothing else will, the least violation regardless.
    let opens = |candidate: &Command, dir: DVec2| {
        let velocity = dir * candidate.speed;
        neighbours.iter().all(|n| {
            let offset = n.position - pose.position;
            offset.length() >= limits.spacing || (velocity - n.velocity).dot(offset) <= 0.0
        })
    };
    // The nearest command that keeps the spacing, if any: the same as the first of the full
    // ranking below, found without predicting every candidate.
    candidates.sort_by(|a, b| a.1.total_cmp(&b.1));
    for &(_, _, candidate, dir) in &candidates {
        if !prediction.violates(candidate)
            && opens(&candidate, dir)
            && obstacle_ok(&mut prediction, candidate)
        {
            return candidate;
        }
    }
    for entry in &mut candidates {
        entry.0 = Some(prediction.violation(entry.2));
    }
    let violation = |entry: &(Option<f64>, f64, Command, DVec2)| entry.0.unwrap_or(f64::INFINITY);
    candidates.sort_by(|a, b| {
        violation(a)
            .total_cmp(&violation(b))
            .then(a.1.total_cmp(&b.1))
    });
    for must_open in [true, false] {
        for &(_, _, candidate, dir) in &candidates {
            if (!must_open || opens(&candidate, dir)) && obstacle_ok(&mut prediction, candidate) {
                return candidate;
            }
        }
    }
    desired
}

/// How deep (squared, summed over the predicted steps, m² s) the vehicle at `pose` moving at
/// `speed` would get inside the spacing of the `neighbours` under `command`, with the rules of
/// the road applied: what [`keep_apart`] minimises. 0 means the command keeps d_min.
pub fn predicted_violation(
    pose: &Pose,
    speed: f64,
    command: Command,
    neighbours: &[Neighbour],
    limits: &SeparationLimits,
) -> f64 {
    Prediction::new(pose, speed, neighbours, limits).violation(command)
}

/// The last word on separation: `command`, or a stop when `command` would take the vehicle
/// inside d_min (`limits.spacing` is not used: `d_min` is) of a neighbour within `horizon_s`
/// and stopping would take it less deep, or would bring it within [`VEHICLE_MASK_RADIUS`] of
/// one (where contact is possible) nearer than stopping would. [`keep_apart`] keeps way on
/// near obstacles so the vehicle can still turn; where it cannot (a column in a channel behind
/// a leader that has stopped), running into the vehicle ahead is worse than stopping.
pub fn stop_short(
    pose: &Pose,
    speed: f64,
    command: Command,
    neighbours: &[Neighbour],
    limits: &SeparationLimits,
    d_min: f64,
    horizon_s: f64,
) -> Command {
    let near = SeparationLimits {
        spacing: d_min,
        horizon_s,
        ..*limits
    };
    let mut prediction = Prediction::new(pose, speed, neighbours, &near);
    let going = prediction.violation(command);
    if going <= 0.0 {
        return command;
    }
    let stop = Command {
        speed: 0.0,
        heading: command.heading,
    };
    if prediction.violation(stop) < going {
        return stop;
    }
    // The integrated depth may favour a quick pass that runs through the other hull (two
    // vehicles at rest a few metres apart, one pointed at the other, both about to turn away).
    // Within the reach of a dead-reckoned position's error of another vehicle, contact is
    // possible: never come that close where stopping keeps farther.
    let going_closest = prediction.closest(command);
    if going_closest < VEHICLE_MASK_RADIUS && going_closest < prediction.closest(stop) {
        return stop;
    }
    command
}

/// Whether the vehicle at `pose` moving at `speed` keeps `limits.clearance` from every
/// `obstacles` point over the first `limits.clear_ahead` metres of its predicted track under
/// `command`: the corridor test of a heading, made with the turn the vehicle needs to come round
/// to it. For several commands from one pose, [`TurnCheck`] gathers the points once.
pub fn track_clear(
    pose: &Pose,
    speed: f64,
    command: Command,
    obstacles: &[DVec2],
    limits: &SeparationLimits,
) -> bool {
    TurnCheck::new(pose, speed, obstacles, limits).clear(command)
}

/// [`track_clear`] for many commands from one pose: the obstacle points within reach are
/// gathered, and the prediction's buffer allocated, once.
pub struct TurnCheck {
    prediction: Prediction<'static>,
    near: Vec<DVec2>,
}

impl TurnCheck {
    /// Gathers the `obstacles` points that the first `limits.clear_ahead` metres of any track
    /// from `pose` could touch.
    pub fn new(pose: &Pose, speed: f64, obstacles: &[DVec2], limits: &SeparationLimits) -> Self {
        let reach = limits.clear_ahead + limits.clearance;
        let near = obstacles
            .iter()
            .copied()
            .filter(|p| p.distance_squared(pose.position) <= reach * reach)
            .collect();
        Self {
            prediction: Prediction::new(pose, speed, &[], limits),
            near,
        }
    }

    /// Whether the track under `command` keeps the clearance (see [`track_clear`]).
    pub fn clear(&mut self, command: Command) -> bool {
        if self.near.is_empty() {
            return true;
        }
        let w2 = self.prediction.limits.clearance * self.prediction.limits.clearance;
        let near = &self.near;
        !ahead(&mut self.prediction, command).any(|(_, position)| any_within(near, position, w2))
    }

    /// The least distance from the track under `command`, over its first `limits.clear_ahead`
    /// metres, to the obstacle points within reach (infinite when there are none): how near a
    /// manoeuvre would take the vehicle, to choose the least bad one when none keeps the
    /// clearance.
    pub fn least_clearance(&mut self, command: Command) -> f64 {
        if self.near.is_empty() {
            return f64::INFINITY;
        }
        let near = &self.near;
        ahead(&mut self.prediction, command)
            .map(|(_, position)| least_distance_squared(near, position))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// How far the vehicle under `command` sails before its track first comes within `contact`
    /// of an obstacle point within reach, m, over the first `limits.clear_ahead` metres (when it
    /// never does: all it sails within the horizon, or `clear_ahead` with no points near):
    /// among manoeuvres that all touch, the one with the most water before it.
    pub fn room(&mut self, command: Command, contact: f64) -> f64 {
        let clear_ahead = self.prediction.limits.clear_ahead;
        if self.near.is_empty() {
            return clear_ahead;
        }
        let c2 = contact * contact;
        let near = &self.near;
        let mut sailed = 0.0;
        for (travelled, position) in ahead(&mut self.prediction, command) {
            sailed = travelled;
            if any_within(near, position, c2) {
                return travelled;
            }
        }
        sailed.min(clear_ahead)
    }
}

/// The predicted track under `command` over its first `limits.clear_ahead` metres, each position
/// with the distance sailed to it (the step that reaches `clear_ahead` included): what the
/// [`TurnCheck`] questions walk.
fn ahead<'p>(
    prediction: &'p mut Prediction<'static>,
    command: Command,
) -> impl Iterator<Item = (f64, DVec2)> + 'p {
    let clear_ahead = prediction.limits.clear_ahead;
    prediction.predict_for(command, clear_ahead + 1.0);
    let mut previous = prediction.pose.position;
    let mut travelled = 0.0;
    let mut done = false;
    prediction.track.iter().map_while(move |&position| {
        if done {
            return None;
        }
        travelled += position.distance(previous);
        previous = position;
        done = travelled >= clear_ahead;
        Some((travelled, position))
    })
}

/// The least squared distance from `center` to any of `points` (infinity for none), with four
/// running minima, which the compiler keeps in one vector register: the least of the same
/// values, in any order, is the same.
fn least_distance_squared(points: &[DVec2], center: DVec2) -> f64 {
    let mut chunks = points.chunks_exact(4);
    let mut least = [f64::INFINITY; 4];
    for four in &mut chunks {
        for (least, p) in least.iter_mut().zip(four) {
            *least = least.min(p.distance_squared(center));
        }
    }
    let rest = chunks
        .remainder()
        .iter()
        .map(|p| p.distance_squared(center));
    least.into_iter().chain(rest).fold(f64::INFINITY, f64::min)
}

/// Whether any of `points` lies nearer than the root of `r2` to `center`. Four points at a time
/// with no early exit among the four: straight-line code the compiler vectorises.
pub(crate) fn any_within(points: &[DVec2], center: DVec2, r2: f64) -> bool {
    let mut chunks = points.chunks_exact(4);
    let near = |p: &DVec2| p.distance_squared(center) < r2;
    chunks.any(|four| four.iter().fold(false, |any, p| any | near(p)))
        || chunks.remainder().iter().any(near)
}

/// Whether a disc of radius `limits.clearance` moves `limits.clear_ahead` along `heading` from
/// `origin` without touching any of the `obstacles` points.
fn corridor_clear(
    origin: DVec2,
    heading: f64,
    limits: &SeparationLimits,
    obstacles: &[DVec2],
) -> bool {
    let dir = heading_vector(heading);
    let w = limits.clearance;
    // Each point's tests in full, with `&` rather than `&&`, so that four points at a time run
    // in straight lines the compiler vectorises.
    let clear = |p: &DVec2| {
        let offset = *p - origin;
        let along = offset.dot(dir);
        let lateral = offset.perp_dot(dir).abs();
        let beside = (0.0..=limits.clear_ahead).contains(&along) & (lateral < w);
        !beside
            & (offset.length_squared() >= w * w)
            & ((along <= limits.clear_ahead)
                | ((offset - dir * limits.clear_ahead).length_squared() >= w * w))
    };
    let mut chunks = obstacles.chunks_exact(4);
    chunks.all(|four| four.iter().fold(true, |all, p| all & clear(p)))
        && chunks.remainder().iter().all(clear)
}

/// Time step of the predicted tracks, s.
const PREDICTION_STEP_S: f64 = 0.5;

/// The vehicle's state and its neighbours', ready to score commands.
struct Prediction<'a> {
    pose: Pose,
    speed: f64,
    neighbours: &'a [Neighbour],
    limits: SeparationLimits,
    steps: usize,
    stand_on_steps: usize,
    /// The vehicle's heading as a unit vector.
    dir: DVec2,
    track: Vec<DVec2>,
    /// Obstacle points near the track being judged (scratch).
    candidates: Vec<DVec2>,
}

impl<'a> Prediction<'a> {
    fn new(
        pose: &Pose,
        speed: f64,
        neighbours: &'a [Neighbour],
        limits: &SeparationLimits,
    ) -> Self {
        let steps = (limits.horizon_s / PREDICTION_STEP_S).ceil().max(1.0) as usize;
        Self {
            pose: *pose,
            speed: if speed.is_finite() {
                speed.max(0.0)
            } else {
                0.0
            },
            neighbours,
            limits: *limits,
            steps,
            stand_on_steps: ((steps as f64 * STAND_ON_FRACTION).ceil() as usize).max(1),
            dir: heading_vector(pose.heading),
            candidates: Vec::new(),
            track: Vec::with_capacity(steps),
        }
    }

    /// The vehicle's predicted positions under `command`, one per step after the present: it
    /// turns at no more than speed / turning radius and changes speed at no more than the
    /// speed rate.
    fn predict(&mut self, command: Command) {
        self.predict_for(command, f64::INFINITY);
    }

    /// [`Prediction::predict`], stopped at the first step that reaches `distance` of travel
    /// (the steps up to there are the same). Callers measuring travel their own way ask for a
    /// little more than they need.
    fn predict_for(&mut self, command: Command, distance: f64) {
        let dt = PREDICTION_STEP_S;
        let max_accel = self.limits.speed_rate * dt;
        let mut position = self.pose.position;
        let mut heading = wrap_angle(self.pose.heading);
        // The pose's heading is normally wrapped already, and its vector known.
        let mut dir = if heading.to_bits() == self.pose.heading.to_bits() {
            self.dir
        } else {
            heading_vector(heading)
        };
        let mut speed = self.speed;
        let mut travelled = 0.0;
        let drift = self.limits.current * dt;
        self.track.clear();
        for done in 1..=self.steps {
            // `max` also turns a NaN from a non-finite command into "no turn".
            let max_turn = (self.limits.max_yaw_rate(speed) * dt).max(0.0);
            let error = wrap_angle(command.heading - heading);
            let turn = error.clamp(-max_turn, max_turn);
            if turn != 0.0 {
                heading = wrap_angle(heading + turn);
                dir = heading_vector(heading);
            }
            let max_decel = self.limits.max_deceleration(speed) * dt;
            let change = (command.speed - speed).clamp(-max_decel, max_accel);
            speed += change;
            let step = dir * (speed * dt) + drift;
            position += step;
            self.track.push(position);
            if distance.is_finite() {
                travelled += step.length();
                if travelled >= distance {
                    return;
                }
            }
            if error == 0.0 && change == 0.0 {
                // On the commanded heading at the commanded speed: every later step is this one.
                let length = step.length();
                for _ in done..self.steps {
                    position += step;
                    self.track.push(position);
                    if distance.is_finite() {
                        travelled += length;
                        if travelled >= distance {
                            return;
                        }
                    }
                }
                return;
            }
        }
    }

    /// How deep, squared and summed over the predicted steps, the vehicle under `command` gets
    /// inside the spacing of any neighbour, m² s; 0 when it keeps the spacing throughout. The present moment
    /// is left out: no command changes it.
    fn violation(&mut self, command: Command) -> f64 {
        self.violation_until(command, false)
    }

    /// Whether the vehicle under `command` gets inside the spacing of any neighbour at all:
    /// [`Prediction::violation`] > 0, stopping at the first step that does.
    fn violates(&mut self, command: Command) -> bool {
        self.violation_until(command, true) > 0.0
    }

    fn violation_until(&mut self, command: Command, first: bool) -> f64 {
        let dt = PREDICTION_STEP_S;
        let spacing = self.limits.spacing;
        let horizon = self.limits.horizon_s;
        let reach = self.limits.max_speed.max(self.speed) * horizon;
        let mut predicted = false;
        let mut total = 0.0;
        for n in self.neighbours {
            // Too far to meet within the horizon, whatever either does.
            let gap = n.position.distance(self.pose.position);
            if gap - reach - n.velocity.length() * horizon >= spacing {
                continue;
            }
            if !predicted {
                self.predict(command);
                predicted = true;
            }
            // The rules of the road: a vehicle that has the other on its starboard side gives
            // way; the other stands on and watches only the near term. So in a symmetric
            // crossing one passes astern of the other instead of both holding back.
            let offset = n.position - self.pose.position;
            let on_port = self.dir.perp_dot(offset) > 0.0;
            let watched = if on_port && !n.keeps_course {
                self.stand_on_steps
            } else {
                self.steps
            };
            // Before this step neither can have closed the gap to the spacing, whatever the
            // command (a hair of slack for rounding).
            let closing = (self.limits.max_speed.max(self.speed) + n.velocity.length()) * dt;
            let skip = ((gap - spacing - 1e-6) / closing).floor().max(0.0) as usize;
            let skip = skip.saturating_sub(1);
            for (k, &position) in self.track.iter().enumerate().take(watched).skip(skip) {
                let other = n.position + (n.velocity + self.limits.current) * ((k + 1) as f64 * dt);
                let d2 = position.distance_squared(other);
                if d2 < spacing * spacing {
                    // Squared, so that passing deep inside counts for more than lingering at
                    // the edge.
                    total += (spacing - d2.sqrt()).powi(2) * dt;
                    if first && total > 0.0 {
                        return total;
                    }
                }
            }
        }
        total
    }

    /// The nearest the vehicle under `command` comes to any neighbour over the horizon, m (the
    /// present moment left out, as in [`Prediction::violation`]).
    fn closest(&mut self, command: Command) -> f64 {
        if self.neighbours.is_empty() {
            return f64::INFINITY;
        }
        self.predict(command);
        let dt = PREDICTION_STEP_S;
        let mut nearest = f64::INFINITY;
        for n in self.neighbours {
            for (k, &position) in self.track.iter().enumerate() {
                let other = n.position + (n.velocity + self.limits.current) * ((k + 1) as f64 * dt);
                nearest = nearest.min(position.distance_squared(other));
            }
        }
        nearest.sqrt()
    }

    /// How deep, summed over the predicted steps, the vehicle under `command` gets inside
    /// `clearance` of the `obstacles` points, m s; 0 when it keeps the clearance throughout.
    fn intrusion(&mut self, command: Command, obstacles: &[DVec2], clearance: f64) -> f64 {
        self.intrusion_until(command, obstacles, clearance, f64::INFINITY)
    }

    /// [`Prediction::intrusion`], stopped as soon as it exceeds `bound` (the partial sums only
    /// grow, so whether it exceeds `bound` is answered exactly).
    fn intrusion_until(
        &mut self,
        command: Command,
        obstacles: &[DVec2],
        clearance: f64,
        bound: f64,
    ) -> f64 {
        self.predict(command);
        // Only points within the clearance of the track's box can be within the clearance of
        // the track.
        let (lo, hi) = self
            .track
            .iter()
            .fold((self.pose.position, self.pose.position), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        let (lo, hi) = (lo - DVec2::splat(clearance), hi + DVec2::splat(clearance));
        self.candidates.clear();
        self.candidates.extend(
            obstacles
                .iter()
                .filter(|p| p.cmpge(lo).all() && p.cmple(hi).all()),
        );
        let mut total = 0.0;
        if self.candidates.is_empty() {
            return total;
        }
        for position in &self.track {
            let least = least_distance_squared(&self.candidates, *position).sqrt();
            if least < clearance {
                total += (clearance - least) * PREDICTION_STEP_S;
                if total > bound {
                    return total;
                }
            }
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn limits() -> SeparationLimits {
        SeparationLimits {
            spacing: 10.0,
            min_speed: 0.5,
            max_speed: 2.5,
            turning_radius: 25.0,
            steerage_speed: 0.75,
            speed_rate: 0.2,
            coast_drag: 0.2,
            horizon_s: 15.0,
            clearance: 11.0,
            clear_ahead: 20.0,
            current: DVec2::ZERO,
        }
    }

    /// The water before contact: straight at a point 12 m ahead, the track first comes within
    /// 1 m of it after about 11 m; turned away from it, never: all it sails in the 15 s horizon.
    #[test]
    fn room_is_the_water_sailed_before_contact() {
        let point = [DVec2::new(12.0, 0.0)];
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let mut turns = TurnCheck::new(&pose, 1.0, &point, &limits());
        let ahead = turns.room(
            Command {
                speed: 1.0,
                heading: 0.0,
            },
            1.0,
        );
        assert!((10.5..=11.5).contains(&ahead), "{ahead}");
        let away = turns.room(
            Command {
                speed: 1.0,
                heading: std::f64::consts::PI,
            },
            1.0,
        );
        assert!((away - 15.0).abs() < 0.1, "{away}");
        // No obstacle points: all of it.
        let mut open = TurnCheck::new(&pose, 1.0, &[], &limits());
        assert_eq!(
            open.room(
                Command {
                    speed: 1.0,
                    heading: 0.0
                },
                1.0
            ),
            20.0
        );
    }

    /// A wall 13 m to port, the vehicle heading along it at 1 m/s: clear in still water, and
    /// with a current setting away from the wall; a 0.3 m/s current setting onto it carries
    /// the track inside the 11 m clearance within the 20 m looked at.
    #[test]
    fn a_track_drifts_with_the_current() {
        let wall: Vec<DVec2> = (0..=40).map(|k| DVec2::new(k as f64, 13.0)).collect();
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let ahead = Command {
            speed: 1.0,
            heading: 0.0,
        };
        let check = |current: DVec2| {
            let limits = SeparationLimits {
                current,
                ..limits()
            };
            TurnCheck::new(&pose, 1.0, &wall, &limits).clear(ahead)
        };
        assert!(check(DVec2::ZERO));
        assert!(check(DVec2::new(0.0, -0.3)));
        assert!(!check(DVec2::new(0.0, 0.3)));
    }

    fn still(x: f64, y: f64) -> Neighbour {
        Neighbour {
            position: DVec2::new(x, y),
            velocity: DVec2::ZERO,
            keeps_course: false,
        }
    }

    const EAST: Command = Command {
        speed: 1.5,
        heading: 0.0,
    };

    /// Two vehicles at rest a few metres apart, one pointed at the other (two followers avoiding
    /// in a random field of clutter collided so): full thrust with the rudder hard over runs
    /// into the other before the turn tells, yet its depth inside d_min, integrated, is less
    /// than waiting's, the pass being quick. Within `VEHICLE_MASK_RADIUS` of a neighbour, a
    /// command never comes nearer than stopping would.
    #[test]
    fn a_vehicle_close_ahead_is_not_run_into_for_a_quicker_pass() {
        let limits = crate::BehaviorParams::default().separation_limits(1.0);
        // At rest, the other 2.5 m ahead, 20 degrees to starboard.
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let bearing = (-20f64).to_radians();
        let ahead = [still(2.5 * bearing.cos(), 2.5 * bearing.sin())];
        let full_turn = Command {
            speed: 2.5,
            heading: -std::f64::consts::FRAC_PI_2,
        };
        let stop = Command {
            speed: 0.0,
            ..full_turn
        };
        let command = stop_short(&pose, 0.0, full_turn, &ahead, &limits, 10.0, 10.0);
        let closest = |c: Command| {
            let mut p = Prediction::new(&pose, 0.0, &ahead, &limits);
            p.predict(c);
            p.track
                .iter()
                .map(|q| q.distance(ahead[0].position))
                .fold(f64::INFINITY, f64::min)
        };
        assert!(closest(full_turn) < 1.0, "the full turn runs into it");
        assert!(
            closest(command) >= closest(stop) - 1e-9,
            "{command:?} closes to {:.2} m, stopping to {:.2} m",
            closest(command),
            closest(stop)
        );
    }

    /// A vehicle without brakes coasts on: the prediction of a cut thrust from 1 m/s must not
    /// stop it sooner than the REMUS 100 stops (8.5 m to 0.1 m/s, docs/vehicle.md).
    #[test]
    fn a_cut_thrust_coasts_on_as_far_as_the_vehicle_does() {
        let limits = SeparationLimits {
            horizon_s: 60.0,
            ..limits()
        };
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let mut prediction = Prediction::new(&pose, 1.0, &[], &limits);
        prediction.predict(Command {
            speed: 0.0,
            heading: 0.0,
        });
        let end = prediction.track.last().copied().unwrap_or_default();
        assert!(end.x > 8.5, "{end}");
    }

    #[test]
    fn far_away_changes_nothing() {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let c = keep_apart(&pose, 1.5, EAST, None, &[still(100.0, 0.0)], &[], &limits());
        assert_eq!(c, EAST);
    }

    #[test]
    fn a_parallel_neighbour_beyond_d_min_changes_nothing() {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let beside = Neighbour {
            position: DVec2::new(0.0, 12.0),
            velocity: DVec2::new(1.5, 0.0),
            keeps_course: false,
        };
        assert_eq!(
            keep_apart(&pose, 1.5, EAST, None, &[beside], &[], &limits()),
            EAST
        );
    }

    #[test]
    fn a_crossing_neighbour_on_the_starboard_side_is_given_room() {
        // It crosses our track from starboard, 25 m ahead, in 17 s; we would meet it there.
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let crossing = Neighbour {
            position: DVec2::new(25.0, -25.0),
            velocity: DVec2::new(0.0, 1.5),
            keeps_course: false,
        };
        let neighbours = [crossing];
        let mut prediction = Prediction::new(&pose, 1.5, &neighbours, &limits());
        assert!(prediction.violation(EAST) > 0.0);
        let c = keep_apart(&pose, 1.5, EAST, None, &[crossing], &[], &limits());
        assert_ne!(c, EAST);
        assert_eq!(prediction.violation(c), 0.0, "{c:?}");
    }

    #[test]
    fn from_port_it_stands_on_unless_the_other_keeps_course() {
        // The mirror image: the other has us on its starboard side, so it gives way and we
        // stand on...
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let crossing = Neighbour {
            position: DVec2::new(25.0, 25.0),
            velocity: DVec2::new(0.0, -1.5),
            keeps_course: false,
        };
        let c = keep_apart(&pose, 1.5, EAST, None, &[crossing], &[], &limits());
        assert_eq!(c, EAST);
        // ...but a leader keeps its course, so we give way to it from either side.
        let leader = Neighbour {
            keeps_course: true,
            ..crossing
        };
        let c = keep_apart(&pose, 1.5, EAST, None, &[leader], &[], &limits());
        assert_ne!(c, EAST);
    }

    #[test]
    fn head_on_gives_way_to_starboard() {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let head_on = Neighbour {
            position: DVec2::new(40.0, 0.0),
            velocity: DVec2::new(-1.5, 0.0),
            keeps_course: false,
        };
        let c = keep_apart(&pose, 1.5, EAST, None, &[head_on], &[], &limits());
        assert!(c.heading < 0.0, "{c:?}");
    }

    #[test]
    fn it_does_not_turn_toward_an_obstacle_to_keep_apart() {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let ahead = still(20.0, 0.0);
        // Walls 12 m to port and to starboard: any turn brings the track within 11 m of one, so
        // the filter can only change speed.
        let walls: Vec<DVec2> = (0..60)
            .flat_map(|i| [DVec2::new(i as f64, 12.0), DVec2::new(i as f64, -12.0)])
            .collect();
        let c = keep_apart(&pose, 1.5, EAST, None, &[ahead], &walls, &limits());
        assert_eq!(c.heading, EAST.heading);
        assert!(c.speed < EAST.speed);
        // In open water it finds a command that keeps d_min.
        let c = keep_apart(&pose, 1.5, EAST, None, &[ahead], &[], &limits());
        let neighbours = [ahead];
        let mut prediction = Prediction::new(&pose, 1.5, &neighbours, &limits());
        assert_eq!(prediction.violation(c), 0.0, "{c:?}");
    }

    #[test]
    fn inside_d_min_it_gets_out_as_fast_as_it_can() {
        let pose = Pose::new(DVec2::ZERO, 0.0);
        let close = still(5.0, 0.0);
        let c = keep_apart(&pose, 1.0, EAST, None, &[close], &[], &limits());
        let neighbours = [close];
        let mut prediction = Prediction::new(&pose, 1.0, &neighbours, &limits());
        assert!(
            prediction.violation(c) < prediction.violation(EAST),
            "{c:?}"
        );
    }

    /// The track, stepped plainly: every step turns and changes speed as far as allowed. Each
    /// position comes with the length of the step to it.
    fn plain_track(
        pose: &Pose,
        speed: f64,
        command: Command,
        limits: &SeparationLimits,
    ) -> Vec<(DVec2, f64)> {
        let dt = PREDICTION_STEP_S;
        let steps = (limits.horizon_s / dt).ceil().max(1.0) as usize;
        let (mut position, mut heading) = (pose.position, wrap_angle(pose.heading));
        let mut dir = heading_vector(heading);
        let mut speed = if speed.is_finite() {
            speed.max(0.0)
        } else {
            0.0
        };
        let mut track = Vec::new();
        for _ in 0..steps {
            let radius = limits.turning_radius * (limits.steerage_speed / speed).max(1.0);
            let max_turn = (speed / radius * dt).max(0.0);
            let turn = wrap_angle(command.heading - heading).clamp(-max_turn, max_turn);
            if turn != 0.0 {
                heading = wrap_angle(heading + turn);
                dir = heading_vector(heading);
            }
            let slowing = limits.speed_rate.min(limits.coast_drag * speed * speed);
            speed += (command.speed - speed).clamp(-slowing * dt, limits.speed_rate * dt);
            let step = dir * (speed * dt);
            position += step;
            track.push((position, step.length()));
        }
        track
    }

    proptest::proptest! {
        /// Slower never turns tighter, and at rest the vehicle does not turn at all.
        #[test]
        fn a_slower_vehicle_never_turns_tighter(a in 0.0..3.0f64, b in 0.0..3.0f64) {
            let limits = limits();
            let (slow, fast) = if a <= b { (a, b) } else { (b, a) };
            proptest::prop_assert!(limits.turning_radius_at(slow) >= limits.turning_radius_at(fast));
            proptest::prop_assert!(limits.turning_radius_at(fast) >= limits.turning_radius);
            proptest::prop_assert!(limits.max_deceleration(slow) <= limits.max_deceleration(fast));
            proptest::prop_assert_eq!(limits.max_yaw_rate(0.0), 0.0);
        }

        /// Once on the commanded heading at the commanded speed the prediction repeats its last
        /// step instead of stepping: the track is still the plainly stepped one, to the bit.
        #[test]
        fn the_settled_track_is_the_stepped_one(
            x in -50.0..50.0f64, y in -50.0..50.0f64, heading in -3.2..3.2f64,
            speed in 0.0..2.5f64, turn in proptest::prop_oneof![proptest::strategy::Just(0.0), -3.2..3.2f64],
            command_speed in proptest::prop_oneof![0.0..2.5f64, proptest::strategy::Just(1.5)],
            horizon in 1.0..30.0f64,
            distance in 0.0..80.0f64,
        ) {
            let limits = SeparationLimits { horizon_s: horizon, ..limits() };
            let pose = Pose::new(DVec2::new(x, y), heading);
            let command = Command { speed: command_speed, heading: pose.heading + turn };
            let mut prediction = Prediction::new(&pose, speed, &[], &limits);
            prediction.predict(command);
            let bits = |t: &[DVec2]| t.iter().map(|p| (p.x.to_bits(), p.y.to_bits())).collect::<Vec<_>>();
            let plain = plain_track(&pose, speed, command, &limits);
            let positions: Vec<DVec2> = plain.iter().map(|(p, _)| *p).collect();
            proptest::prop_assert_eq!(bits(&prediction.track), bits(&positions));
            // Stopped at the first step that reaches `distance` of travel.
            let mut travelled = 0.0;
            let upto = plain.iter().position(|(_, length)| {
                travelled += length;
                travelled >= distance
            });
            prediction.predict_for(command, distance);
            let expected = upto.map_or(&positions[..], |k| &positions[..=k]);
            proptest::prop_assert_eq!(bits(&prediction.track), bits(expected));
        }

        /// The corridor test four points at a time answers as the plain one, point by point.
        #[test]
        fn corridor_clear_is_every_point_clear(
            points in proptest::collection::vec((-60.0..60.0f64, -60.0..60.0f64), 0..11),
            heading in -3.2..3.2f64,
        ) {
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            let limits = limits();
            let (dir, w) = (heading_vector(heading), limits.clearance);
            let plain = points.iter().all(|p| {
                let along = p.dot(dir);
                let beside = (0.0..=limits.clear_ahead).contains(&along) && p.perp_dot(dir).abs() < w;
                !beside
                    && p.length_squared() >= w * w
                    && (along <= limits.clear_ahead || (*p - dir * limits.clear_ahead).length_squared() >= w * w)
            });
            proptest::prop_assert_eq!(corridor_clear(DVec2::ZERO, heading, &limits, &points), plain);
        }

        /// Four running minima or one, the same least distance to the bit.
        #[test]
        fn least_distance_squared_is_the_plain_minimum(
            points in proptest::collection::vec((-20.0..20.0f64, -20.0..20.0f64), 0..23),
            x in -20.0..20.0f64, y in -20.0..20.0f64,
        ) {
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            let center = DVec2::new(x, y);
            let plain = points.iter().map(|p| p.distance_squared(center)).fold(f64::INFINITY, f64::min);
            proptest::prop_assert_eq!(least_distance_squared(&points, center).to_bits(), plain.to_bits());
        }

        /// Four at a time or one by one, the same answer, whatever the count (remainders too).
        #[test]
        fn any_within_is_any(
            points in proptest::collection::vec((-20.0..20.0f64, -20.0..20.0f64), 0..23),
            x in -20.0..20.0f64, y in -20.0..20.0f64, r in 0.0..15.0f64,
        ) {
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            let center = DVec2::new(x, y);
            let plain = points.iter().any(|p| p.distance_squared(center) < r * r);
            proptest::prop_assert_eq!(any_within(&points, center, r * r), plain);
        }
    }
}
