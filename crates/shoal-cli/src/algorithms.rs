//! The algorithms a run can use, by name: the proposed method and the baselines. This is the only
//! place that knows concrete pilots; the simulator only knows the `Pilot` seam. Baseline
//! parameters come from the scenario's `baselines` table (`apf: (k_rep: 3000.0)`), on top of the
//! documented defaults, and are validated like the rest.

use serde::{Deserialize, Serialize};
use shoal_baselines::{
    ApfFormationPilot, ApfParams, ApfPilot, RrtConfig, RrtParams, RrtPilot, RrtTracking,
    SingleSetup, SplitPilot,
};
use shoal_sim::shoal_behavior::{FollowerSetup, LeaderSetup, Pilot};
use shoal_sim::{Algorithms, Built, Scenario};

/// Every selectable algorithm and what it is.
pub const ALGORITHMS: &[(&str, &str)] = &[
    (
        "proposed",
        "leader-follower + behaviour selection with the sonar-sector planner (the paper's method)",
    ),
    (
        "apf",
        "artificial potential field: single vehicle, or the formation APF with inter-vehicle terms",
    ),
    (
        "rrt",
        "RRT on the obstacles the sonar has revealed, replanned as more appear (single vehicle)",
    ),
    (
        "split",
        "formation split: each vehicle avoids on its own toward its slot, regrouping after",
    ),
];

/// The scenario's overrides of the APF parameters (every field optional).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
struct RawApf {
    cruise_speed: f64,
    k_att: f64,
    attract_distance: f64,
    k_rep: f64,
    influence: f64,
    repulsion_bins: usize,
    k_rep_vehicle: f64,
    vehicle_influence: f64,
    arrival_radius: f64,
    approach_radius: f64,
    min_speed: f64,
    max_speed: f64,
    speed_gain: f64,
    lookahead: f64,
    progress_window_s: f64,
    min_progress: f64,
    stall_force: f64,
    stall_s: f64,
    stuck_speed: f64,
}

impl Default for RawApf {
    fn default() -> Self {
        let d = ApfParams::default();
        Self {
            cruise_speed: d.cruise_speed,
            k_att: d.k_att,
            attract_distance: d.attract_distance,
            k_rep: d.k_rep,
            influence: d.influence,
            repulsion_bins: d.repulsion_bins,
            k_rep_vehicle: d.k_rep_vehicle,
            vehicle_influence: d.vehicle_influence,
            arrival_radius: d.arrival_radius,
            approach_radius: d.approach_radius,
            min_speed: d.min_speed,
            max_speed: d.max_speed,
            speed_gain: d.speed_gain,
            lookahead: d.lookahead,
            progress_window_s: d.progress_window_s,
            min_progress: d.min_progress,
            stall_force: d.stall_force,
            stall_s: d.stall_s,
            stuck_speed: d.stuck_speed,
        }
    }
}

impl From<RawApf> for ApfParams {
    fn from(r: RawApf) -> Self {
        Self {
            cruise_speed: r.cruise_speed,
            k_att: r.k_att,
            attract_distance: r.attract_distance,
            k_rep: r.k_rep,
            influence: r.influence,
            repulsion_bins: r.repulsion_bins,
            k_rep_vehicle: r.k_rep_vehicle,
            vehicle_influence: r.vehicle_influence,
            arrival_radius: r.arrival_radius,
            approach_radius: r.approach_radius,
            min_speed: r.min_speed,
            max_speed: r.max_speed,
            speed_gain: r.speed_gain,
            lookahead: r.lookahead,
            progress_window_s: r.progress_window_s,
            min_progress: r.min_progress,
            stall_force: r.stall_force,
            stall_s: r.stall_s,
            stuck_speed: r.stuck_speed,
        }
    }
}

/// The scenario's overrides of the RRT parameters (every field optional; without a `seed` the
/// scenario's seed is used).
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
struct RawRrt {
    seed: u64,
    step: f64,
    goal_bias: f64,
    max_iterations: usize,
    margin: f64,
    shortcut: bool,
    clearance: f64,
    cruise_speed: f64,
    approach_radius: f64,
    min_speed: f64,
    waypoint_radius: f64,
    arrival_radius: f64,
    retry_s: f64,
    avoid_range: f64,
    lookahead: f64,
    progress_window_s: f64,
    min_progress: f64,
}

impl Default for RawRrt {
    fn default() -> Self {
        let (d, p, t) = (
            RrtParams::default(),
            RrtConfig::default(),
            RrtTracking::default(),
        );
        Self {
            seed: d.seed,
            step: p.step,
            goal_bias: p.goal_bias,
            max_iterations: p.max_iterations,
            margin: p.margin,
            shortcut: p.shortcut,
            clearance: d.clearance,
            cruise_speed: d.cruise_speed,
            approach_radius: d.approach_radius,
            min_speed: d.min_speed,
            waypoint_radius: d.waypoint_radius,
            arrival_radius: d.arrival_radius,
            retry_s: d.retry_s,
            avoid_range: d.avoid_range,
            lookahead: t.lookahead,
            progress_window_s: t.progress_window_s,
            min_progress: t.min_progress,
        }
    }
}

impl RawRrt {
    fn into_params(self, seed: u64) -> (RrtParams, RrtTracking) {
        let params = RrtParams {
            seed,
            planner: RrtConfig {
                step: self.step,
                goal_bias: self.goal_bias,
                max_iterations: self.max_iterations,
                margin: self.margin,
                shortcut: self.shortcut,
            },
            clearance: self.clearance,
            cruise_speed: self.cruise_speed,
            approach_radius: self.approach_radius,
            min_speed: self.min_speed,
            waypoint_radius: self.waypoint_radius,
            arrival_radius: self.arrival_radius,
            retry_s: self.retry_s,
            avoid_range: self.avoid_range,
        };
        let tracking = RrtTracking {
            lookahead: self.lookahead,
            progress_window_s: self.progress_window_s,
            min_progress: self.min_progress,
        };
        (params, tracking)
    }
}

/// The scenario's `baselines.<name>` table parsed as `T` (defaults when absent).
fn overrides<T: for<'de> Deserialize<'de> + Default>(
    scenario: &Scenario,
    name: &str,
) -> Result<T, String> {
    match scenario.raw.baselines.get(name) {
        None => Ok(T::default()),
        Some(value) => value
            .clone()
            .into_rust::<T>()
            .map_err(|e| format!("{}: baselines.{name}: {e}", scenario.name)),
    }
}

fn leader_setup(scenario: &Scenario) -> LeaderSetup {
    LeaderSetup {
        id: 0,
        goal: scenario.goal,
        original: scenario.formation.clone(),
        narrow: scenario.narrow.clone(),
    }
}

fn single_vehicle(scenario: &Scenario, algorithm: &str) -> Result<(), String> {
    if scenario.vehicles.len() == 1 {
        Ok(())
    } else {
        Err(format!(
            "{}: `{algorithm}` drives a single vehicle, the scenario has {}",
            scenario.name,
            scenario.vehicles.len()
        ))
    }
}

/// The algorithms shoal ships: the proposed method and the paper's baselines.
#[derive(Debug, Clone, Copy, Default)]
pub struct Builtin;

impl Algorithms for Builtin {
    fn list(&self) -> Vec<(String, String)> {
        ALGORITHMS
            .iter()
            .map(|(n, w)| (n.to_string(), w.to_string()))
            .collect()
    }

    fn build(&self, name: &str, scenario: &Scenario) -> Result<Built, String> {
        build(name, scenario)
    }

    fn check(&self, name: &str, scenario: &Scenario) -> Result<(), String> {
        check(name, scenario)
    }
}

fn json(value: &impl Serialize) -> serde_json::Value {
    serde_json::to_value(value).unwrap_or(serde_json::Value::Null)
}

/// Whether the scenario's `baselines.rrt` table names a seed.
fn rrt_seed_given(scenario: &Scenario) -> bool {
    matches!(scenario.raw.baselines.get("rrt"), Some(ron::Value::Map(m))
        if m.iter().any(|(k, _)| matches!(k, ron::Value::String(s) if s == "seed")))
}

/// Checks `algorithm`'s parameters in the scenario's `baselines` table (and the behaviour
/// parameters the proposed method and formation-split use) without regard to the group size.
fn check(algorithm: &str, scenario: &Scenario) -> Result<(), String> {
    let named =
        |e: &dyn std::fmt::Display| format!("{}: baselines.{algorithm}: {e}", scenario.name);
    let single = SingleSetup {
        id: 0,
        goal: scenario.goal,
    };
    match algorithm {
        "proposed" | "split" => build(algorithm, scenario).map(|_| ()),
        "apf" => {
            let params: ApfParams = overrides::<RawApf>(scenario, "apf")?.into();
            ApfPilot::new(single, params).map_err(|e| named(&e))?;
            Ok(())
        }
        "rrt" => {
            let (params, tracking) =
                overrides::<RawRrt>(scenario, "rrt")?.into_params(scenario.seed);
            RrtPilot::with_tracking(single, params, tracking).map_err(|e| named(&e))?;
            Ok(())
        }
        other => Err(unknown(other)),
    }
}

fn unknown(name: &str) -> String {
    format!(
        "unknown algorithm `{name}`; choose one of: {}",
        ALGORITHMS
            .iter()
            .map(|(n, _)| *n)
            .collect::<Vec<_>>()
            .join(", ")
    )
}

/// The pilots of `algorithm` for `scenario`, leader first, and the parameters they run with.
fn build(algorithm: &str, scenario: &Scenario) -> Result<Built, String> {
    let parameters = match algorithm {
        "proposed" | "split" => json(&scenario.raw.behavior),
        "apf" => json(&overrides::<RawApf>(scenario, "apf")?),
        "rrt" => {
            let mut raw = overrides::<RawRrt>(scenario, "rrt")?;
            if !rrt_seed_given(scenario) {
                raw.seed = scenario.seed;
            }
            json(&raw)
        }
        _ => serde_json::Value::Null,
    };
    Ok(Built {
        pilots: pilots(algorithm, scenario)?,
        parameters,
    })
}

/// The pilots of `algorithm` for `scenario`, leader first.
fn pilots(algorithm: &str, scenario: &Scenario) -> Result<Vec<Box<dyn Pilot>>, String> {
    let named = |e: &dyn std::fmt::Display| format!("{}: {algorithm}: {e}", scenario.name);
    let followers = || {
        scenario.vehicles.iter().filter_map(|v| {
            v.slot.map(|slot| FollowerSetup {
                id: v.id,
                leader: 0,
                slot,
            })
        })
    };
    match algorithm {
        "proposed" => shoal_sim::proposed_pilots(scenario).map_err(|e| named(&e)),
        "apf" => {
            let params: ApfParams = overrides::<RawApf>(scenario, "apf")?.into();
            if scenario.vehicles.len() == 1 {
                let setup = SingleSetup {
                    id: 0,
                    goal: scenario.goal,
                };
                return Ok(vec![Box::new(
                    ApfPilot::new(setup, params).map_err(|e| named(&e))?,
                )]);
            }
            let mut pilots: Vec<Box<dyn Pilot>> = vec![Box::new(
                ApfFormationPilot::leader(leader_setup(scenario), params).map_err(|e| named(&e))?,
            )];
            for setup in followers() {
                pilots.push(Box::new(
                    ApfFormationPilot::follower(setup, params).map_err(|e| named(&e))?,
                ));
            }
            Ok(pilots)
        }
        "rrt" => {
            single_vehicle(scenario, algorithm)?;
            let raw = overrides::<RawRrt>(scenario, "rrt")?;
            // The run's seed unless the table names one.
            let seed = if rrt_seed_given(scenario) {
                raw.seed
            } else {
                scenario.seed
            };
            let (params, tracking) = raw.into_params(seed);
            let setup = SingleSetup {
                id: 0,
                goal: scenario.goal,
            };
            Ok(vec![Box::new(
                RrtPilot::with_tracking(setup, params, tracking).map_err(|e| named(&e))?,
            )])
        }
        "split" => {
            let params = scenario.behavior;
            let mut pilots: Vec<Box<dyn Pilot>> = vec![Box::new(
                SplitPilot::leader(leader_setup(scenario), params).map_err(|e| named(&e))?,
            )];
            for setup in followers() {
                pilots.push(Box::new(
                    SplitPilot::follower(setup, params).map_err(|e| named(&e))?,
                ));
            }
            Ok(pilots)
        }
        other => Err(unknown(other)),
    }
}
