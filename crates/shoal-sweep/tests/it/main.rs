//! Integration tests of shoal-sweep: statistics against known values, plans, shards, resumption
//! and determinism across thread counts and shards.

mod plans;
mod runs;
mod stats;

use std::path::{Path, PathBuf};

use shoal_sim::shoal_behavior::{FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup, Pilot};
use shoal_sim::{Algorithms, Built, Scenario};

/// The test double of the algorithm registry: the proposed method, and a variant of it that
/// weighs risk twice as much (a second algorithm to compare with).
pub(crate) struct TwoAlgorithms;

impl Algorithms for TwoAlgorithms {
    fn list(&self) -> Vec<(String, String)> {
        vec![
            ("proposed".into(), "the paper's method".into()),
            (
                "cautious".into(),
                "the paper's method with beta doubled".into(),
            ),
        ]
    }

    fn build(&self, name: &str, scenario: &Scenario) -> Result<Built, String> {
        let mut params = scenario.behavior;
        match name {
            "proposed" => {}
            "cautious" => params.planner.beta *= 2.0,
            other => return Err(format!("unknown algorithm `{other}`")),
        }
        let mut pilots: Vec<Box<dyn Pilot>> = Vec::new();
        for spec in &scenario.vehicles {
            match spec.slot {
                None => pilots.push(Box::new(
                    LeaderPilot::new(
                        LeaderSetup {
                            id: spec.id,
                            goal: scenario.goal,
                            original: scenario.formation.clone(),
                            narrow: scenario.narrow.clone(),
                        },
                        params,
                    )
                    .map_err(|e| e.to_string())?,
                )),
                Some(slot) => pilots.push(Box::new(
                    FollowerPilot::new(
                        FollowerSetup {
                            id: spec.id,
                            leader: 0,
                            slot,
                        },
                        params,
                    )
                    .map_err(|e| e.to_string())?,
                )),
            }
        }
        Ok(Built {
            pilots,
            parameters: serde_json::json!({ "beta": params.planner.beta }),
        })
    }
}

pub(crate) fn scenario_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"))
}

pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shoal-sweep-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}
