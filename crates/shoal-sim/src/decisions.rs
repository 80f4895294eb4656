//! What each vehicle knew and chose at its decisions: the ping it had, the hulls it remembered,
//! the sectors its planner judged and the command it gave. The simulator shows every decision to
//! its observer ([`crate::Observer::on_decision`]); a [`DecisionLog`] keeps a sample of them for
//! a replay, so that a user can set what a vehicle believed beside what was there. Runs that do
//! not ask for it keep nothing and pay one empty call per decision.

use std::collections::HashMap;

use shoal_behavior::planner::SectorTerms;
use shoal_behavior::{BehaviorKind, Decision};
use shoal_geom::{DVec2, Hull, Pose, Scan};

/// What one vehicle knew and chose at one decision.
#[derive(Debug, Clone, Copy)]
pub struct DecisionDetail<'a> {
    /// The vehicle's id.
    pub vehicle: usize,
    /// When it decided, s.
    pub time_s: f64,
    /// Its latest ping, placed where its navigation believes it was.
    pub scan: &'a Scan,
    /// The obstacles it remembers (its hull memory, other vehicles included if it mapped them).
    pub hulls: &'a [Hull],
    /// Its planner's latest sector terms (empty for a pilot without sectors). They belong to
    /// this decision only when it avoided obstacles; otherwise they are the last avoidance's.
    pub sector_terms: &'a [SectorTerms],
    /// What it decided.
    pub decision: &'a Decision,
}

/// Samples kept at most per run: about 15 MB at the default sonar's 64 sectors and a few dozen
/// hulls in view, enough for every recorded frame of an hour-long run of a small group.
pub const MAX_DECISION_SAMPLES: usize = 50_000;

/// Distinct hull vertices kept at most per run (about 16 MB).
pub const MAX_HULL_VERTICES: usize = 1_000_000;

/// The planner's view of one decision: its sectors, port to starboard.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanSample {
    /// Each sector's representative heading, rad (world frame).
    pub headings: Vec<f64>,
    /// Each sector's free range D_i as the planner had it, m.
    pub ranges: Vec<f64>,
    /// Whether each sector was admissible.
    pub admissible: Vec<bool>,
}

/// One kept decision of one vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct DecisionSample {
    /// When, s.
    pub time_s: f64,
    /// Whose.
    pub vehicle: usize,
    /// Where the sonar was and which way it looked, as the vehicle believed.
    pub sonar: Pose,
    /// The fan's opening, rad.
    pub opening: f64,
    /// The ping's per-sector ranges, port to starboard, m (the sonar's D1 where nothing
    /// returned).
    pub sector_ranges: Vec<f64>,
    /// The ping's maximum range, m.
    pub max_range: f64,
    /// Whether the sonar was blind.
    pub blind: bool,
    /// The planner's sectors, when this decision avoided obstacles with them.
    pub plan: Option<PlanSample>,
    /// The commanded heading, rad.
    pub heading: f64,
    /// The commanded speed, m/s.
    pub speed: f64,
    /// The hulls it remembered: indices into [`DecisionLog::hulls`].
    pub hulls: Vec<u32>,
}

/// Keeps each vehicle's first decision at or after every `period_s`, up to
/// [`MAX_DECISION_SAMPLES`] and [`MAX_HULL_VERTICES`]; a hull remembered unchanged over many
/// decisions is kept once.
#[derive(Debug, Clone)]
pub struct DecisionLog {
    period_s: f64,
    /// Per vehicle: when its next sample is due, s.
    due_s: Vec<f64>,
    /// The kept samples, in time order.
    pub samples: Vec<DecisionSample>,
    /// Every distinct hull outline kept, counter-clockwise.
    pub hulls: Vec<Vec<DVec2>>,
    /// A hull's outline (its coordinates' bits) to its index in `hulls`.
    index: HashMap<Vec<u64>, u32>,
    vertices: usize,
    /// When the log stopped keeping for lack of room, if it did, s.
    pub full_at_s: Option<f64>,
}

impl DecisionLog {
    /// A log sampling every `period_s` (the recording period, so that a replay has a decision
    /// for every frame); a period that is not positive keeps every decision.
    pub fn new(period_s: f64) -> Self {
        Self {
            period_s: if period_s > 0.0 { period_s } else { 0.0 },
            due_s: Vec::new(),
            samples: Vec::new(),
            hulls: Vec::new(),
            index: HashMap::new(),
            vertices: 0,
            full_at_s: None,
        }
    }

    /// A log at `scenario`'s recording rate.
    pub fn at_record_rate(scenario: &crate::Scenario) -> Self {
        Self::new(scenario.dt.seconds() * f64::from(scenario.steps_per_record))
    }

    /// Looks at one decision, keeping it if it is due.
    pub fn note(&mut self, detail: &DecisionDetail<'_>) {
        if self.full_at_s.is_some() {
            return;
        }
        let id = detail.vehicle;
        if self.due_s.len() <= id {
            self.due_s.resize(id + 1, f64::NEG_INFINITY);
        }
        // Decisions fall on the dynamics step; a nanosecond of slack keeps a period that is a
        // multiple of the decision period from slipping by one decision through rounding.
        if detail.time_s + 1e-9 < self.due_s[id] {
            return;
        }
        let keys: Vec<Vec<u64>> = detail.hulls.iter().map(key).collect();
        let new_vertices: usize = detail
            .hulls
            .iter()
            .zip(&keys)
            .filter(|(_, k)| !self.index.contains_key(*k))
            .map(|(h, _)| h.vertices().len())
            .sum();
        if self.samples.len() >= MAX_DECISION_SAMPLES
            || self.vertices + new_vertices > MAX_HULL_VERTICES
        {
            self.full_at_s = Some(detail.time_s);
            return;
        }
        self.due_s[id] = detail.time_s + self.period_s;
        let hulls = detail
            .hulls
            .iter()
            .zip(keys)
            .map(|(hull, k)| {
                if let Some(&i) = self.index.get(&k) {
                    return i;
                }
                let i = self.hulls.len() as u32;
                self.vertices += hull.vertices().len();
                self.hulls.push(hull.vertices().to_vec());
                self.index.insert(k, i);
                i
            })
            .collect();
        let scan = detail.scan;
        let terms = detail.sector_terms;
        let plan = (detail.decision.behavior == BehaviorKind::AvoidObstacle && !terms.is_empty())
            .then(|| PlanSample {
                headings: terms.iter().map(|t| t.heading).collect(),
                ranges: terms.iter().map(|t| t.range).collect(),
                admissible: terms.iter().map(|t| t.admissible).collect(),
            });
        self.samples.push(DecisionSample {
            time_s: detail.time_s,
            vehicle: id,
            sonar: scan.pose,
            opening: scan.layout().map_or(0.0, |l| l.opening()),
            sector_ranges: scan.sector_ranges.clone(),
            max_range: scan.max_range,
            blind: scan.blind,
            plan,
            heading: detail.decision.command.heading,
            speed: detail.decision.command.speed,
            hulls,
        });
    }
}

/// A hull's identity for sharing: the bits of its vertices.
fn key(hull: &Hull) -> Vec<u64> {
    hull.vertices()
        .iter()
        .flat_map(|v| [v.x.to_bits(), v.y.to_bits()])
        .collect()
}
