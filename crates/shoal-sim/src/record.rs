//! The recorder: an observer that keeps the frames at the recording rate and the running figures
//! every tick (path length, heading change, clearance, inter-vehicle distances, formation
//! deviation and switches, recovery episodes, decision times). Metrics are computed from it.
//! A streaming recorder hands every frame to a [`FrameSink`] (a file being written) and keeps only
//! a thinned copy, so its memory does not grow with the run's duration.

use shoal_behavior::BehaviorKind;
use shoal_behavior::formation::{FormationKind, RecoveryTracker, deviation_among};
use shoal_geom::{DVec2, angle_diff};

use crate::scenario::Scenario;
use crate::scenario::faults::Fault;
use crate::sim::{Observer, Outcome, Tick, VehicleSample};

/// One recorded frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulation time, s.
    pub time_s: f64,
    /// Every vehicle, by id.
    pub vehicles: Vec<VehicleSample>,
    /// The formation the leader commands.
    pub formation: Option<FormationKind>,
    /// Formation deviation delta against that formation, m (groups only).
    pub delta: Option<f64>,
}

/// A change of commanded formation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FormationSwitch {
    /// When the leader's decision first reported the new formation, s.
    pub time_s: f64,
    /// The formation before.
    pub from: FormationKind,
    /// The formation after.
    pub to: FormationKind,
}

/// Running figures of one vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VehicleTrack {
    /// Distance travelled, m.
    pub path_length_m: f64,
    /// Total absolute heading change while the vehicle was avoiding obstacles, rad (the paper's
    /// smoothness measure).
    pub heading_change_avoiding_rad: f64,
    /// Total absolute heading change over the whole run, rad.
    pub heading_change_rad: f64,
    /// Smallest ground-truth clearance to an obstacle, m.
    pub min_clearance_m: f64,
    /// When it first reported arrival, s.
    pub arrived_at_s: Option<f64>,
    /// Sum of its decision times, ns.
    pub decide_ns_total: u64,
    /// Slowest decision, ns.
    pub decide_ns_max: u64,
    /// Number of decisions.
    pub decisions: u64,
    /// Time spent in each behaviour, s, indexed like [`BEHAVIORS`].
    pub behavior_time_s: [f64; 7],
    /// When it was lost (a scheduled fault), s; its figures stop there, but for the way it
    /// drifted.
    pub lost_at_s: Option<f64>,
}

/// The behaviours in the order of [`VehicleTrack::behavior_time_s`].
pub const BEHAVIORS: [BehaviorKind; 7] = [
    BehaviorKind::MoveToGoal,
    BehaviorKind::AvoidObstacle,
    BehaviorKind::Keep,
    BehaviorKind::Follow,
    BehaviorKind::Reform,
    BehaviorKind::Hold,
    BehaviorKind::Other,
];

/// Everything a run leaves behind.
#[derive(Debug, Clone)]
pub struct Recording {
    /// Frames at the recording rate (and t = 0).
    pub frames: Vec<Frame>,
    /// Per-vehicle running figures, by id.
    pub tracks: Vec<VehicleTrack>,
    /// Smallest centre distance between two vehicles, m.
    pub min_inter_vehicle_m: Option<f64>,
    /// Largest centre distance between two vehicles, m.
    pub max_inter_vehicle_m: Option<f64>,
    /// Formation changes the leader commanded.
    pub switches: Vec<FormationSwitch>,
    /// Completed recovery episodes, s each.
    pub recovery_times_s: Vec<f64>,
    /// Whether the last avoidance episode had not recovered when the run ended.
    pub recovery_pending: bool,
    /// Mean delta over the recorded frames, m.
    pub mean_delta_m: Option<f64>,
    /// Delta at the last recorded frame, m.
    pub final_delta_m: Option<f64>,
    /// Largest delta over the recorded frames, m.
    pub peak_delta_m: Option<f64>,
    /// Time during which delta was at or above the scenario's recovery threshold, s (counted
    /// from each recorded frame to the next).
    pub time_delta_at_threshold_s: f64,
    /// Who led the group from when, after the scenario's leader: `(time_s, vehicle)` at each
    /// change ([`Tick::leader`]).
    pub leaders: Vec<(f64, usize)>,
    /// How the run ended.
    pub outcome: Option<Outcome>,
}

/// How many vehicle states a streaming recorder keeps in memory at most, for figures (about
/// 20 MB); the paper's scenes record fewer, so their figures show every recorded frame.
pub const KEPT_SAMPLES: usize = 100_000;

/// Receives every recorded frame as the run goes (in time order, the state at the outcome last):
/// what a streaming recorder writes to disk instead of keeping.
pub trait FrameSink {
    /// Takes one frame. A sink that cannot (a full disk) keeps its error for its owner to read
    /// after the run; the run goes on.
    fn frame(&mut self, frame: &Frame);
}

/// Which recorded frames a recorder keeps in [`Recording::frames`].
#[derive(Debug, Clone, Copy, PartialEq)]
enum Keep {
    /// Every one.
    All,
    /// None (the running figures only).
    None,
    /// At most `at_most` (at least 2), evenly thinned: every `stride`-th recorded frame, the
    /// stride doubling whenever they would be more.
    Thinned { at_most: usize, stride: u64 },
}

/// Records a run of `scenario`.
pub struct Recorder<'s> {
    scenario: &'s Scenario,
    recording: Recording,
    last: Vec<VehicleSample>,
    last_time_s: f64,
    recovery: RecoveryTracker,
    delta_sum: f64,
    delta_count: usize,
    positions: Vec<DVec2>,
    scratch: Vec<DVec2>,
    /// The latest recorded frame's time and delta.
    last_delta: Option<(f64, f64)>,
    /// Which frames are kept.
    keep: Keep,
    /// Frames recorded so far (kept or not).
    recorded: u64,
    /// The latest recorded frame's time.
    last_recorded_s: Option<f64>,
    /// Where every frame goes as well, for a streaming recorder.
    sink: Option<&'s mut dyn FrameSink>,
    /// The vehicle leading at the latest tick.
    leader: usize,
}

impl std::fmt::Debug for Recorder<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder")
            .field("scenario", &self.scenario.name)
            .field("keep", &self.keep)
            .field("recorded", &self.recorded)
            .field("streaming", &self.sink.is_some())
            .finish_non_exhaustive()
    }
}

impl<'s> Recorder<'s> {
    /// A recorder for a run of `scenario`.
    pub fn new(scenario: &'s Scenario) -> Self {
        let recovery = RecoveryTracker::new(scenario.recovery_threshold).unwrap_or_default();
        Self {
            scenario,
            recording: Recording {
                frames: Vec::new(),
                tracks: vec![
                    VehicleTrack {
                        min_clearance_m: f64::INFINITY,
                        ..Default::default()
                    };
                    scenario.vehicles.len()
                ],
                min_inter_vehicle_m: None,
                max_inter_vehicle_m: None,
                switches: Vec::new(),
                recovery_times_s: Vec::new(),
                recovery_pending: false,
                mean_delta_m: None,
                final_delta_m: None,
                peak_delta_m: None,
                time_delta_at_threshold_s: 0.0,
                leaders: Vec::new(),
                outcome: None,
            },
            leader: scenario.leader().id,
            last: Vec::new(),
            last_time_s: 0.0,
            recovery,
            delta_sum: 0.0,
            delta_count: 0,
            positions: Vec::new(),
            scratch: Vec::new(),
            last_delta: None,
            keep: Keep::All,
            recorded: 0,
            last_recorded_s: None,
            sink: None,
        }
    }

    /// A recorder that keeps the running figures but no frames: what a run needs for its
    /// metrics alone (a sweep), in memory that does not grow with the duration.
    pub fn without_frames(scenario: &'s Scenario) -> Self {
        Self {
            keep: Keep::None,
            ..Self::new(scenario)
        }
    }

    /// A streaming recorder: every frame goes to `sink` as it is recorded, and
    /// [`Recording::frames`] keeps a thinned copy for figures, at most [`KEPT_SAMPLES`] vehicle
    /// states (see [`Recorder::keeping_at_most`]). Its memory does not grow with the duration;
    /// the running figures, and so the metrics, are those of [`Recorder::new`] to the bit.
    pub fn streaming(scenario: &'s Scenario, sink: &'s mut dyn FrameSink) -> Self {
        let frames = KEPT_SAMPLES / scenario.vehicles.len().max(1);
        Self {
            sink: Some(sink),
            ..Self::new(scenario)
        }
        .keeping_at_most(frames)
    }

    /// Keeps at most `frames` frames (at least 2), evenly spaced in time, with the first and
    /// the state at the outcome: every `s`-th recorded frame, `s` doubling whenever they would
    /// be more.
    pub fn keeping_at_most(self, frames: usize) -> Self {
        Self {
            keep: Keep::Thinned {
                at_most: frames.max(2),
                stride: 1,
            },
            ..self
        }
    }

    /// Hands `frame` to the sink and keeps it if the recorder keeps that one (`last`: the
    /// state at the outcome, always kept).
    fn emit(&mut self, frame: Frame, last: bool) {
        if let Some(sink) = self.sink.as_deref_mut() {
            sink.frame(&frame);
        }
        let index = self.recorded;
        self.recorded += 1;
        self.last_recorded_s = Some(frame.time_s);
        let frames = &mut self.recording.frames;
        match &mut self.keep {
            Keep::All => frames.push(frame),
            Keep::None => {}
            Keep::Thinned { at_most, stride } => {
                if last || index.is_multiple_of(*stride) {
                    frames.push(frame);
                }
                // Kept are the recorded frames 0, s, 2s, ...: every other one of them is the
                // frames 0, 2s, 4s, ... (the state at the outcome, last, stays). One place is
                // left for that last state.
                let room = if last { *at_most } else { *at_most - 1 };
                while frames.len() > room {
                    let mut position = 0usize;
                    let end = frames.len() - usize::from(last);
                    frames.retain(|_| {
                        let keep = position >= end || position.is_multiple_of(2);
                        position += 1;
                        keep
                    });
                    *stride *= 2;
                }
            }
        }
    }

    /// The recording so far (complete once the run has finished).
    pub fn recording(&self) -> &Recording {
        &self.recording
    }

    /// Takes the recording.
    pub fn into_recording(self) -> Recording {
        self.recording
    }
}

impl Observer for Recorder<'_> {
    fn on_tick(&mut self, tick: &Tick<'_>) {
        let r = &mut self.recording;
        let dt = tick.time_s - self.last_time_s;
        for (k, v) in tick.vehicles.iter().enumerate() {
            let track = &mut r.tracks[k];
            if v.lost && track.lost_at_s.is_none() {
                // The fault's own time (the tick that shows it comes a step later).
                track.lost_at_s = Some(
                    self.scenario
                        .faults
                        .iter()
                        .filter(|f| {
                            matches!(f, Fault::VehicleLost { .. }) && f.vehicle() == Some(v.id)
                        })
                        .map(|f| f.start_s())
                        .fold(tick.time_s, f64::min),
                );
            }
            if !v.lost {
                track.min_clearance_m = track.min_clearance_m.min(v.clearance_m);
            }
            if let Some(prev) = self.last.get(k) {
                track.path_length_m += prev.pose.position.distance(v.pose.position);
                let turn = angle_diff(v.pose.heading, prev.pose.heading).abs();
                track.heading_change_rad += turn;
                if prev.behavior.is_avoiding() && !prev.lost {
                    track.heading_change_avoiding_rad += turn;
                }
                if !prev.lost {
                    let index = BEHAVIORS
                        .iter()
                        .position(|b| *b == prev.behavior)
                        .unwrap_or(6);
                    track.behavior_time_s[index] += dt;
                }
            }
            if tick.decided {
                track.decide_ns_total += v.decide_ns;
                track.decide_ns_max = track.decide_ns_max.max(v.decide_ns);
                track.decisions += 1;
            }
            if track.arrived_at_s.is_none() && v.status == shoal_behavior::PilotStatus::Arrived {
                track.arrived_at_s = Some(tick.time_s);
            }
        }
        // The nearest two among every hull in the water (a stopped lost vehicle can be run
        // into); the farthest two among the group still under way (not the wreck left behind).
        let (positions, scratch) = (&mut self.positions, &mut self.scratch);
        let extremes = spacing_among(positions, scratch, tick.vehicles, |v| !v.gone);
        let far = if tick.vehicles.iter().any(|v| v.lost) {
            spacing_among(positions, scratch, tick.vehicles, |v| !v.lost).map(|(_, far)| far)
        } else {
            extremes.map(|(_, far)| far)
        };
        if let Some((near, _)) = extremes {
            r.min_inter_vehicle_m = Some(r.min_inter_vehicle_m.map_or(near, |m| m.min(near)));
        }
        if let Some(far) = far {
            r.max_inter_vehicle_m = Some(r.max_inter_vehicle_m.map_or(far, |m| m.max(far)));
        }
        if tick.leader != self.leader {
            r.leaders.push((tick.time_s, tick.leader));
        }
        let same_leader = tick.leader == self.leader;
        self.leader = tick.leader;
        let formation = tick.vehicles.get(tick.leader).and_then(|l| l.formation);
        if let (Some(prev), Some(now)) = (
            self.last.get(tick.leader).and_then(|l| l.formation),
            formation,
        ) && prev != now
            && same_leader
        {
            r.switches.push(FormationSwitch {
                time_s: tick.time_s,
                from: prev,
                to: now,
            });
        }
        if tick.on_record_rate {
            let delta = formation_deviation(
                &mut self.positions,
                self.scenario,
                tick.vehicles,
                tick.leader,
                formation,
            );
            if let Some(d) = delta {
                if let Some((t0, d0)) = self.last_delta
                    && d0 >= self.scenario.recovery_threshold
                {
                    r.time_delta_at_threshold_s += tick.time_s - t0;
                }
                self.last_delta = Some((tick.time_s, d));
                r.peak_delta_m = Some(r.peak_delta_m.map_or(d, |p| p.max(d)));
                self.delta_sum += d;
                self.delta_count += 1;
                r.mean_delta_m = Some(self.delta_sum / self.delta_count as f64);
                r.final_delta_m = Some(d);
                let avoiding = tick
                    .vehicles
                    .iter()
                    .any(|v| !v.lost && v.behavior.is_avoiding());
                if let Ok(Some(_)) = self.recovery.update(tick.time_s, avoiding, d) {
                    r.recovery_times_s = self.recovery.recovery_times().to_vec();
                }
                r.recovery_pending = self.recovery.pending().is_some();
            } else {
                // No δ at the end (a follower leads): no final figure from before.
                r.final_delta_m = None;
            }
            if self.keep != Keep::None || self.sink.is_some() {
                self.emit(
                    Frame {
                        time_s: tick.time_s,
                        vehicles: tick.vehicles.to_vec(),
                        formation,
                        delta,
                    },
                    false,
                );
            }
        }
        self.last.clear();
        self.last.extend_from_slice(tick.vehicles);
        self.last_time_s = tick.time_s;
    }

    fn on_finish(&mut self, outcome: &Outcome) {
        self.recording.outcome = Some(*outcome);
        // The state at the outcome is the last frame, on the recording rate or not (a collision
        // between two recorded ticks is shown where it happened). Only the frames gain it: the
        // formation statistics stay on the recording rate.
        let recorded = self.last_recorded_s == Some(self.last_time_s);
        let kept = self
            .recording
            .frames
            .last()
            .is_some_and(|f| f.time_s == self.last_time_s);
        let wanted = match self.keep {
            Keep::None => self.sink.is_some() && !recorded,
            _ => !kept,
        };
        if wanted && !self.last.is_empty() {
            let formation = self.last.get(self.leader).and_then(|l| l.formation);
            let delta = formation_deviation(
                &mut self.positions,
                self.scenario,
                &self.last,
                self.leader,
                formation,
            );
            let frame = Frame {
                time_s: self.last_time_s,
                vehicles: self.last.clone(),
                formation,
                delta,
            };
            if recorded {
                // On the rate, written, and thinned away: kept again so that the figures end
                // where the run did.
                self.recording.frames.push(frame);
            } else {
                self.emit(frame, true);
            }
        }
    }
}

/// [`spacing_extremes`] of the `vehicles` that `keep` keeps, through the `positions` buffer.
fn spacing_among(
    positions: &mut Vec<DVec2>,
    scratch: &mut Vec<DVec2>,
    vehicles: &[VehicleSample],
    keep: impl Fn(&VehicleSample) -> bool,
) -> Option<(f64, f64)> {
    positions.clear();
    positions.extend(vehicles.iter().filter(|v| keep(v)).map(|v| v.pose.position));
    spacing_extremes(positions, scratch)
}

/// The nearest and the farthest two of `points` are apart, m (`None` for fewer than two),
/// without comparing every pair: the nearest by a sweep along x (a pair farther apart in x than
/// the nearest found so far cannot be nearer), the farthest among the corners of their convex
/// hull (the farthest pair of a set is a pair of its hull's corners). `points` is reordered;
/// `scratch` holds the hull. Both are distances between the same two points as a comparison of
/// all pairs finds, so the figures are the same to the bit. Kept beside its plain twin
/// [`spacing_extremes_by_pairs`], which a property compares it with.
pub(crate) fn spacing_extremes(
    points: &mut [DVec2],
    scratch: &mut Vec<DVec2>,
) -> Option<(f64, f64)> {
    if points.len() < 2 {
        return None;
    }
    points.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut near = f64::INFINITY;
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            if b.x - a.x > near {
                break;
            }
            near = near.min(a.distance(*b));
        }
    }
    // Andrew's monotone chain over the sorted points, collinear ones dropped.
    scratch.clear();
    let cross = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
    for &p in points.iter() {
        while scratch.len() >= 2
            && cross(scratch[scratch.len() - 2], scratch[scratch.len() - 1], p) <= 0.0
        {
            scratch.pop();
        }
        scratch.push(p);
    }
    let lower = scratch.len() + 1;
    for &p in points.iter().rev().skip(1) {
        while scratch.len() >= lower
            && cross(scratch[scratch.len() - 2], scratch[scratch.len() - 1], p) <= 0.0
        {
            scratch.pop();
        }
        scratch.push(p);
    }
    let mut far: f64 = 0.0;
    for (i, a) in scratch.iter().enumerate() {
        for b in &scratch[i + 1..] {
            far = far.max(a.distance(*b));
        }
    }
    Some((near, far))
}

/// [`spacing_extremes`] by comparing every pair.
#[cfg(test)]
pub(crate) fn spacing_extremes_by_pairs(points: &[DVec2]) -> Option<(f64, f64)> {
    if points.len() < 2 {
        return None;
    }
    let (mut near, mut far) = (f64::INFINITY, 0.0f64);
    for (i, a) in points.iter().enumerate() {
        for b in &points[i + 1..] {
            let d = a.distance(*b);
            near = near.min(d);
            far = far.max(d);
        }
    }
    Some((near, far))
}

/// The formation deviation δ of `vehicles` against the shape of `formation` (the scenario's
/// shape of that kind), through the `positions` buffer, over the pairs of vehicles not lost;
/// `None` for a lone vehicle (or one left), and once another than the scenario's leader leads
/// (`leader`): the shape's distances are those of the original group.
fn formation_deviation(
    positions: &mut Vec<DVec2>,
    scenario: &Scenario,
    vehicles: &[VehicleSample],
    leader: usize,
    formation: Option<FormationKind>,
) -> Option<f64> {
    if vehicles.iter().filter(|v| !v.lost).count() < 2 || leader != scenario.leader().id {
        return None;
    }
    positions.clear();
    positions.extend(vehicles.iter().map(|v| v.pose.position));
    deviation_among(positions, scenario.formation_of(formation), |i| {
        !vehicles[i].lost
    })
    .ok()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn check(points: &[DVec2]) -> Result<(), TestCaseError> {
        let mut sorted = points.to_vec();
        let fast = spacing_extremes(&mut sorted, &mut Vec::new());
        prop_assert_eq!(fast, spacing_extremes_by_pairs(points));
        Ok(())
    }

    proptest! {
        #[test]
        fn the_sweep_and_the_hull_find_what_every_pair_does(
            points in prop::collection::vec((-500.0..500.0f64, -500.0..500.0f64), 0..80),
        ) {
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            check(&points)?;
        }

        #[test]
        fn lines_grids_and_repeats_too(
            n in 2usize..40,
            step in 0.1..20.0f64,
            angle in 0.0..std::f64::consts::TAU,
            repeat in 0usize..3,
        ) {
            // Collinear points, a grid (many equal spacings), and repeated points.
            let dir = DVec2::from_angle(angle);
            let line: Vec<DVec2> = (0..n).map(|k| dir * (k as f64 * step)).collect();
            check(&line)?;
            let grid: Vec<DVec2> = (0..n)
                .map(|k| DVec2::new((k % 5) as f64, (k / 5) as f64) * step)
                .collect();
            check(&grid)?;
            let mut repeated = grid.clone();
            repeated.extend(grid.iter().take(repeat));
            check(&repeated)?;
        }
    }
}
