//! The paper's metrics (§3, DESIGN.md §3.7), computed from a [`Recording`], never inside the
//! pilots. Serialisable as the `metrics.json` a run writes.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::record::{BEHAVIORS, Recording};
use crate::scenario::Scenario;
use crate::sim::{Contact, Outcome};

/// A formation change, as written to JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SwitchRecord {
    /// When, s.
    pub t: f64,
    /// From which formation.
    pub from: String,
    /// To which.
    pub to: String,
}

/// One vehicle's figures.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VehicleMetrics {
    /// Its id.
    pub id: usize,
    /// `leader` or `follower`.
    pub role: String,
    /// Whether it reached its goal.
    pub reached_goal: bool,
    /// When it arrived, s.
    pub time_s: Option<f64>,
    /// Distance travelled, m.
    pub path_length_m: f64,
    /// Total heading change while avoiding obstacles, degrees (the paper's smoothness).
    pub heading_change_deg: f64,
    /// Total heading change over the run, degrees.
    pub heading_change_total_deg: f64,
    /// Smallest ground-truth clearance to an obstacle, m.
    pub min_obstacle_clearance_m: f64,
    /// Mean wall-clock time of a decision, microseconds (not deterministic).
    pub mean_decision_us: f64,
    /// Slowest decision, microseconds (not deterministic).
    pub max_decision_us: f64,
    /// Time spent in each behaviour, s.
    pub behavior_time_s: BTreeMap<String, f64>,
}

/// The figures of one run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metrics {
    /// The scenario's name.
    pub scenario: String,
    /// The algorithm's name.
    pub algorithm: String,
    /// The seed.
    pub seed: u64,
    /// How the run ended (`reached`, `collision`, `timeout`, `no_admissible_heading`, `stuck`).
    pub outcome: String,
    /// The outcome in words (who, with what, when).
    pub outcome_detail: String,
    /// Contacts with obstacles or vehicles (the run stops at the first).
    pub collisions: u32,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s (not deterministic).
    pub wall_time_s: f64,
    /// Simulated seconds per wall-clock second (not deterministic).
    pub real_time_factor: f64,
    /// Smallest clearance of any vehicle, m.
    pub min_obstacle_clearance_m: f64,
    /// Smallest distance between two vehicles, m.
    pub min_inter_vehicle_distance_m: Option<f64>,
    /// Largest distance between two vehicles, m.
    pub max_inter_vehicle_distance_m: Option<f64>,
    /// Mean formation deviation over the run, m.
    pub mean_formation_deviation_m: Option<f64>,
    /// Formation deviation at the end, m.
    pub final_formation_deviation_m: Option<f64>,
    /// Recovery time after the last avoidance episode, s (null without one, or if the
    /// formation had not recovered by the end).
    pub formation_recovery_time_s: Option<f64>,
    /// Every completed recovery episode, s.
    pub recovery_episodes_s: Vec<f64>,
    /// Formation changes the leader commanded.
    pub formation_switches: Vec<SwitchRecord>,
    /// Per-vehicle figures.
    pub vehicles: Vec<VehicleMetrics>,
}

fn kind_name(kind: shoal_behavior::formation::FormationKind) -> String {
    format!("{kind:?}").to_lowercase()
}

impl Metrics {
    /// The metrics of a finished run. `wall_time_s` is measured by whoever ran it.
    pub fn new(
        scenario: &Scenario,
        algorithm: &str,
        recording: &Recording,
        wall_time_s: f64,
    ) -> Self {
        let outcome = recording.outcome.unwrap_or(Outcome::Timeout {
            time_s: scenario.duration_s,
        });
        let sim_time_s = outcome.time_s();
        let detail = match outcome {
            Outcome::Reached { time_s } => {
                format!("every vehicle reached its goal by t = {time_s:.1} s")
            }
            Outcome::Collision {
                time_s,
                vehicle,
                with: Contact::Obstacle(o),
            } => {
                format!("vehicle {vehicle} touched obstacle {o} at t = {time_s:.1} s")
            }
            Outcome::Collision {
                time_s,
                vehicle,
                with: Contact::Vehicle(o),
            } => {
                format!("vehicle {vehicle} touched vehicle {o} at t = {time_s:.1} s")
            }
            Outcome::NoAdmissibleHeading { time_s, vehicle } => {
                format!(
                    "vehicle {vehicle} had no admissible heading for {:.0} s (t = {time_s:.1} s)",
                    scenario.trapped_after_s
                )
            }
            Outcome::Stuck {
                time_s,
                vehicle,
                reason,
            } => {
                format!("vehicle {vehicle} was stuck ({reason}) at t = {time_s:.1} s")
            }
            Outcome::Timeout { time_s } => {
                format!("the duration ({time_s:.0} s) passed before every vehicle arrived")
            }
        };
        let vehicles: Vec<VehicleMetrics> = scenario
            .vehicles
            .iter()
            .zip(&recording.tracks)
            .map(|(spec, t)| VehicleMetrics {
                id: spec.id,
                role: spec.role.name().to_string(),
                reached_goal: t.arrived_at_s.is_some(),
                time_s: t.arrived_at_s,
                path_length_m: t.path_length_m,
                heading_change_deg: t.heading_change_avoiding_rad.to_degrees(),
                heading_change_total_deg: t.heading_change_rad.to_degrees(),
                min_obstacle_clearance_m: t.min_clearance_m,
                mean_decision_us: if t.decisions > 0 {
                    t.decide_ns_total as f64 / t.decisions as f64 / 1e3
                } else {
                    0.0
                },
                max_decision_us: t.decide_ns_max as f64 / 1e3,
                behavior_time_s: BEHAVIORS
                    .iter()
                    .zip(t.behavior_time_s)
                    .filter(|(_, s)| *s > 0.0)
                    .map(|(b, s)| (b.name().to_string(), s))
                    .collect(),
            })
            .collect();
        Self {
            scenario: scenario.name.clone(),
            algorithm: algorithm.to_string(),
            seed: scenario.seed,
            outcome: outcome.name().to_string(),
            outcome_detail: detail,
            collisions: u32::from(matches!(outcome, Outcome::Collision { .. })),
            sim_time_s,
            wall_time_s,
            real_time_factor: if wall_time_s > 0.0 {
                sim_time_s / wall_time_s
            } else {
                0.0
            },
            min_obstacle_clearance_m: vehicles
                .iter()
                .map(|v| v.min_obstacle_clearance_m)
                .fold(f64::INFINITY, f64::min),
            min_inter_vehicle_distance_m: recording.min_inter_vehicle_m,
            max_inter_vehicle_distance_m: recording.max_inter_vehicle_m,
            mean_formation_deviation_m: recording.mean_delta_m,
            final_formation_deviation_m: recording.final_delta_m,
            formation_recovery_time_s: if recording.recovery_pending {
                None
            } else {
                recording.recovery_times_s.last().copied()
            },
            recovery_episodes_s: recording.recovery_times_s.clone(),
            formation_switches: recording
                .switches
                .iter()
                .map(|s| SwitchRecord {
                    t: s.time_s,
                    from: kind_name(s.from),
                    to: kind_name(s.to),
                })
                .collect(),
            vehicles,
        }
    }
}
