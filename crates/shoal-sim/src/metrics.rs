//! The paper's metrics (§3, DESIGN.md §3.7), computed from a [`Recording`], never inside the
//! pilots. Serialisable as the `metrics.json` a run writes.

use std::collections::BTreeMap;

use serde::Serialize;

use crate::record::{BEHAVIORS, Recording};
use crate::scenario::Scenario;
use crate::scenario::faults::{Fault, Loss};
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
    /// Mean wall-clock time of a decision, microseconds (not deterministic; left out when the
    /// run's timing is).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_decision_us: Option<f64>,
    /// Slowest decision, microseconds (not deterministic; left out when the run's timing is).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_decision_us: Option<f64>,
    /// Time spent in each behaviour, s.
    pub behavior_time_s: BTreeMap<String, f64>,
    /// When it was lost (a scheduled fault), s; left out when it was not.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lost_at_s: Option<f64>,
}

/// A scheduled fault, as written to JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FaultRecord {
    /// `vehicle_lost`, `rudder_stuck`, `thrust_lost`, `sonar_blackout` or `comms_blackout`.
    pub kind: String,
    /// The vehicle it struck (null: every vehicle).
    pub vehicle: Option<usize>,
    /// When it struck, s.
    pub from_s: f64,
    /// When it ended, s (null: it lasted).
    pub to_s: Option<f64>,
    /// A lost vehicle's fate: `stops` or `disappears` (left out for other faults).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub how: Option<String>,
    /// A stuck rudder's angle, degrees (left out for other faults).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub angle_deg: Option<f64>,
}

/// A change of the vehicle leading the group, as written to JSON.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LeaderRecord {
    /// From when, s.
    pub t: f64,
    /// Which vehicle leads from then.
    pub vehicle: usize,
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
    /// How the run ended (`reached`, `collision`, `timeout`, `no_admissible_heading`, `stuck`,
    /// `passage_too_narrow`, `no_progress`, `follower_lost`, `numerical_failure`, `all_lost`).
    pub outcome: String,
    /// The outcome in words (who, with what, when).
    pub outcome_detail: String,
    /// Contacts with obstacles or vehicles (the run stops at the first).
    pub collisions: u32,
    /// What the collision was with: `obstacle` or `vehicle` (null without one).
    pub collision_with: Option<String>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Wall-clock time of the run, s (not deterministic; left out with `--no-timing`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub wall_time_s: Option<f64>,
    /// Simulated seconds per wall-clock second (not deterministic; left out with the wall time).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub real_time_factor: Option<f64>,
    /// Smallest clearance of any vehicle, m.
    pub min_obstacle_clearance_m: f64,
    /// Smallest distance between two vehicles, m.
    pub min_inter_vehicle_distance_m: Option<f64>,
    /// Largest distance between two vehicles, m.
    pub max_inter_vehicle_distance_m: Option<f64>,
    /// Mean formation deviation over the run, m.
    pub mean_formation_deviation_m: Option<f64>,
    /// Formation deviation at the end, m (null when it is not computed there).
    pub final_formation_deviation_m: Option<f64>,
    /// Largest formation deviation, m.
    pub peak_formation_deviation_m: Option<f64>,
    /// Time with the formation deviation at or above the recovery threshold, s (null for one
    /// vehicle).
    pub time_deviation_at_threshold_s: Option<f64>,
    /// Recovery time after the last avoidance episode, s (null without one, or if the
    /// formation had not recovered by the end).
    pub formation_recovery_time_s: Option<f64>,
    /// Every completed recovery episode, s.
    pub recovery_episodes_s: Vec<f64>,
    /// Formation changes the leader commanded.
    pub formation_switches: Vec<SwitchRecord>,
    /// The scheduled faults (left out when there were none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<FaultRecord>,
    /// Every change of the vehicle leading the group after the first (a follower took over
    /// from a lost leader; left out when there was none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub leader_changes: Vec<LeaderRecord>,
    /// Per-vehicle figures.
    pub vehicles: Vec<VehicleMetrics>,
    /// What produced these figures, so that the run can be made again.
    pub provenance: Provenance,
}

/// Where a run's figures came from: with these, `shoal run` makes the same run again.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Provenance {
    /// The version of shoal that ran it.
    pub shoal_version: String,
    /// The scenario file as it was named.
    pub scenario_file: String,
    /// `sha256:` of the effective scenario's canonical RON (file, overrides and seed).
    pub scenario_hash: String,
    /// The `--set` overrides, in order (`--seed` appears as `seed=N`).
    pub overrides: Vec<String>,
    /// The algorithm's effective parameters (defaults included), as the algorithm reports them.
    pub parameters: serde_json::Value,
}

impl Provenance {
    /// The provenance of a run of `scenario` whose algorithm reported `parameters`.
    pub fn new(scenario: &Scenario, parameters: serde_json::Value) -> Self {
        Self {
            shoal_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario_file: scenario.origin.clone(),
            scenario_hash: scenario.hash(),
            overrides: scenario.overrides.iter().map(|o| o.to_string()).collect(),
            parameters,
        }
    }
}

fn kind_name(kind: shoal_behavior::formation::FormationKind) -> String {
    format!("{kind:?}").to_lowercase()
}

impl Metrics {
    /// The metrics of a finished run. `wall_time_s` is measured by whoever ran it; without it
    /// every wall-clock figure is left out, so that the figures are the same on every machine.
    /// The provenance's parameters are null until the caller sets them.
    pub fn new(
        scenario: &Scenario,
        algorithm: &str,
        recording: &Recording,
        wall_time_s: Option<f64>,
    ) -> Self {
        let timed = wall_time_s.is_some();
        let outcome = recording.outcome.unwrap_or(Outcome::Timeout {
            time_s: scenario.duration_s,
        });
        let sim_time_s = outcome.time_s();
        let lost: Vec<String> = scenario
            .vehicles
            .iter()
            .zip(&recording.tracks)
            .filter_map(|(spec, t)| {
                t.lost_at_s
                    .map(|at| format!("vehicle {} lost at t = {at:.1} s", spec.id))
            })
            .collect();
        let detail = match outcome {
            Outcome::Reached { time_s } if lost.is_empty() => {
                format!("every vehicle reached its goal by t = {time_s:.1} s")
            }
            Outcome::Reached { time_s } => {
                format!(
                    "every vehicle not lost reached its goal by t = {time_s:.1} s ({})",
                    lost.join(", ")
                )
            }
            Outcome::AllLost { time_s } => {
                format!("every vehicle was lost by t = {time_s:.1} s")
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
            Outcome::Failed {
                time_s,
                vehicle,
                failure,
            } => {
                let width = failure
                    .width_m
                    .map_or(String::new(), |w| format!(", {w:.1} m wide"));
                format!(
                    "vehicle {vehicle} gave up ({}) at ({:.1}, {:.1}){width}, t = {time_s:.1} s",
                    failure.kind.name(),
                    failure.at.x,
                    failure.at.y
                )
            }
            Outcome::NumericalFailure {
                time_s,
                vehicle,
                quantity,
                value,
            } => {
                format!(
                    "vehicle {vehicle}'s state diverged at t = {time_s:.2} s: {quantity} = {value:e} \
                     (the integration failed; see docs/limits.md)"
                )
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
                mean_decision_us: timed.then(|| {
                    if t.decisions > 0 {
                        t.decide_ns_total as f64 / t.decisions as f64 / 1e3
                    } else {
                        0.0
                    }
                }),
                max_decision_us: timed.then(|| t.decide_ns_max as f64 / 1e3),
                behavior_time_s: BEHAVIORS
                    .iter()
                    .zip(t.behavior_time_s)
                    .filter(|(_, s)| *s > 0.0)
                    .map(|(b, s)| (b.name().to_string(), s))
                    .collect(),
                lost_at_s: t.lost_at_s,
            })
            .collect();
        Self {
            scenario: scenario.name.clone(),
            algorithm: algorithm.to_string(),
            seed: scenario.seed,
            outcome: outcome.name().to_string(),
            outcome_detail: detail,
            collisions: u32::from(matches!(outcome, Outcome::Collision { .. })),
            collision_with: match outcome {
                Outcome::Collision { with, .. } => Some(
                    match with {
                        Contact::Obstacle(_) => "obstacle",
                        Contact::Vehicle(_) => "vehicle",
                    }
                    .to_string(),
                ),
                _ => None,
            },
            sim_time_s,
            wall_time_s,
            real_time_factor: wall_time_s.map(|w| if w > 0.0 { sim_time_s / w } else { 0.0 }),
            min_obstacle_clearance_m: vehicles
                .iter()
                .map(|v| v.min_obstacle_clearance_m)
                .fold(f64::INFINITY, f64::min),
            min_inter_vehicle_distance_m: recording.min_inter_vehicle_m,
            max_inter_vehicle_distance_m: recording.max_inter_vehicle_m,
            mean_formation_deviation_m: recording.mean_delta_m,
            final_formation_deviation_m: recording.final_delta_m,
            peak_formation_deviation_m: recording.peak_delta_m,
            time_deviation_at_threshold_s: recording
                .mean_delta_m
                .map(|_| recording.time_delta_at_threshold_s),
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
            faults: scenario
                .faults
                .iter()
                .map(|f| FaultRecord {
                    kind: f.name().to_string(),
                    vehicle: f.vehicle(),
                    from_s: f.start_s(),
                    to_s: f.end_s(),
                    how: match f {
                        Fault::VehicleLost { how, .. } => Some(
                            match how {
                                Loss::Stops => "stops",
                                Loss::Disappears => "disappears",
                            }
                            .to_string(),
                        ),
                        _ => None,
                    },
                    angle_deg: match f {
                        Fault::RudderStuck { angle, .. } => Some(angle.to_degrees()),
                        _ => None,
                    },
                })
                .collect(),
            leader_changes: recording
                .leaders
                .iter()
                .map(|&(t, vehicle)| LeaderRecord { t, vehicle })
                .collect(),
            vehicles,
            provenance: Provenance::new(scenario, serde_json::Value::Null),
        }
    }
}
