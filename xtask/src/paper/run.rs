//! What `cargo xtask paper` reads back from a `shoal compare` folder: the fields of the CLI's
//! `comparison.json` (one `Metrics` per algorithm) that the report uses, and a few series taken
//! from each run's `trajectory.csv` (formation deviation over time, the leader's position).

use std::collections::BTreeMap;
use std::fs;
use std::path::Path;

use serde::{Deserialize, Deserializer};

/// A formation change the leader commanded.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub(crate) struct Switch {
    /// When, s.
    pub(crate) t: f64,
    /// From which formation.
    pub(crate) from: String,
    /// To which.
    pub(crate) to: String,
}

/// One vehicle's figures (mirrors `shoal_sim::VehicleMetrics`).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub(crate) struct Vehicle {
    pub(crate) id: usize,
    pub(crate) role: String,
    pub(crate) reached_goal: bool,
    pub(crate) time_s: Option<f64>,
    pub(crate) path_length_m: f64,
    /// Heading change while avoiding, degrees (the paper's smoothness).
    pub(crate) heading_change_deg: f64,
    pub(crate) heading_change_total_deg: f64,
    #[serde(deserialize_with = "infinite_if_null")]
    pub(crate) min_obstacle_clearance_m: f64,
    /// Wall clock: not deterministic, kept out of results.md (absent with `--no-timing`).
    #[serde(default)]
    pub(crate) mean_decision_us: Option<f64>,
    /// Wall clock: not deterministic, kept out of results.md (absent with `--no-timing`).
    #[serde(default)]
    pub(crate) max_decision_us: Option<f64>,
    pub(crate) behavior_time_s: BTreeMap<String, f64>,
}

impl Vehicle {
    /// Seconds spent in `behavior` (0 if never).
    pub(crate) fn time_in(&self, behavior: &str) -> f64 {
        self.behavior_time_s.get(behavior).copied().unwrap_or(0.0)
    }
}

/// One frame of a run's trajectory, reduced to what the report needs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Frame {
    /// Simulated time, s.
    pub(crate) t: f64,
    /// The leader's x, m.
    pub(crate) leader_x: f64,
    /// Formation deviation, m (none for a single vehicle).
    pub(crate) delta: Option<f64>,
}

/// One run's figures (mirrors `shoal_sim::Metrics`), plus its trajectory frames.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub(crate) struct Run {
    pub(crate) scenario: String,
    pub(crate) algorithm: String,
    pub(crate) seed: u64,
    pub(crate) outcome: String,
    pub(crate) outcome_detail: String,
    pub(crate) collisions: u32,
    pub(crate) sim_time_s: f64,
    /// Wall clock: not deterministic, kept out of results.md (absent with `--no-timing`).
    #[serde(default)]
    pub(crate) wall_time_s: Option<f64>,
    /// Wall clock: not deterministic, kept out of results.md (absent with `--no-timing`).
    #[serde(default)]
    pub(crate) real_time_factor: Option<f64>,
    #[serde(deserialize_with = "infinite_if_null")]
    pub(crate) min_obstacle_clearance_m: f64,
    pub(crate) min_inter_vehicle_distance_m: Option<f64>,
    pub(crate) max_inter_vehicle_distance_m: Option<f64>,
    pub(crate) mean_formation_deviation_m: Option<f64>,
    pub(crate) final_formation_deviation_m: Option<f64>,
    pub(crate) formation_recovery_time_s: Option<f64>,
    pub(crate) recovery_episodes_s: Vec<f64>,
    pub(crate) formation_switches: Vec<Switch>,
    pub(crate) vehicles: Vec<Vehicle>,
    /// From `trajectory.csv`; empty until [`read_frames`] fills it.
    #[serde(skip)]
    pub(crate) frames: Vec<Frame>,
}

/// serde_json writes a non-finite float as `null`; a clearance of `null` means nothing was near.
fn infinite_if_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
}

impl Run {
    /// Every vehicle reached its goal and nothing touched anything.
    pub(crate) fn reached(&self) -> bool {
        self.outcome == "reached" && self.collisions == 0
    }

    /// The followers, in id order.
    pub(crate) fn followers(&self) -> impl Iterator<Item = &Vehicle> {
        self.vehicles.iter().filter(|v| v.role == "follower")
    }

    /// The leader (the first vehicle).
    pub(crate) fn leader(&self) -> Option<&Vehicle> {
        self.vehicles.first()
    }

    /// Largest formation deviation of the run, m.
    pub(crate) fn peak_delta(&self) -> Option<f64> {
        self.frames
            .iter()
            .filter_map(|f| f.delta)
            .fold(None, |m, d| Some(m.map_or(d, |m: f64| m.max(d))))
    }

    /// Time the formation deviation spent at or above `threshold`, s.
    pub(crate) fn time_delta_at_least(&self, threshold: f64) -> f64 {
        self.frames
            .windows(2)
            .filter(|w| w[0].delta.is_some_and(|d| d >= threshold))
            .fold(0.0, |total, w| total + (w[1].t - w[0].t))
    }

    /// The leader's x at the first frame at or after `t`.
    pub(crate) fn leader_x_at(&self, t: f64) -> Option<f64> {
        self.frames.iter().find(|f| f.t >= t).map(|f| f.leader_x)
    }

    /// The first time the leader's x reaches `x`.
    pub(crate) fn time_leader_passes(&self, x: f64) -> Option<f64> {
        self.frames.iter().find(|f| f.leader_x >= x).map(|f| f.t)
    }

    /// Seconds from `t` until the deviation is first below `threshold` (none if it never is).
    pub(crate) fn time_to_delta_below(&self, t: f64, threshold: f64) -> Option<f64> {
        self.frames
            .iter()
            .filter(|f| f.t >= t)
            .find(|f| f.delta.is_some_and(|d| d < threshold))
            .map(|f| f.t - t)
    }
}

/// Reads `<dir>/comparison.json`.
pub(crate) fn read_comparison(dir: &Path) -> Result<Vec<Run>, String> {
    let path = dir.join("comparison.json");
    let text =
        fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

/// Parses a run's `trajectory.csv` (header `t,id,role,x,y,...,delta`; plain numbers and names,
/// never quoted) into one frame per recorded time.
pub(crate) fn parse_frames(text: &str) -> Result<Vec<Frame>, String> {
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .ok_or_else(|| format!("trajectory.csv has no `{name}` column"))
    };
    let (t, role, x, delta) = (
        column("t")?,
        column("role")?,
        column("x")?,
        column("delta")?,
    );
    let number = |cell: &str, line: usize| {
        cell.parse::<f64>()
            .map_err(|e| format!("trajectory.csv line {line}: `{cell}`: {e}"))
    };
    let mut frames = Vec::new();
    for (i, line) in lines.enumerate() {
        let cells: Vec<&str> = line.split(',').collect();
        let line_no = i + 2;
        if cells.len() != header.len() {
            return Err(format!(
                "trajectory.csv line {line_no}: {} cells, expected {}",
                cells.len(),
                header.len()
            ));
        }
        if cells[role] != "leader" {
            continue;
        }
        frames.push(Frame {
            t: number(cells[t], line_no)?,
            leader_x: number(cells[x], line_no)?,
            delta: match cells[delta] {
                "" => None,
                d => Some(number(d, line_no)?),
            },
        });
    }
    Ok(frames)
}

/// Fills `run.frames` from `<dir>/<algorithm>/trajectory.csv`.
pub(crate) fn read_frames(dir: &Path, run: &mut Run) -> Result<(), String> {
    let path = dir.join(&run.algorithm).join("trajectory.csv");
    let text =
        fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    run.frames = parse_frames(&text).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn trajectory_frames_follow_the_leader() {
        let text = "t,id,role,x,y,psi,u,v,r,behaviour,formation,delta\n\
                    0.00,0,leader,1.0,0,0,0,0,0,move_to_goal,triangle,0.0000\n\
                    0.00,1,follower,-3.0,0,0,0,0,0,keep,triangle,0.0000\n\
                    0.50,0,leader,2.0,0,0,0,0,0,move_to_goal,triangle,8.0000\n\
                    1.00,0,leader,3.0,0,0,0,0,0,move_to_goal,triangle,1.0000\n";
        let mut run: Run = serde_json::from_str(&sample_json()).unwrap();
        run.frames = parse_frames(text).unwrap();
        assert_eq!(run.frames.len(), 3);
        assert_eq!(run.peak_delta(), Some(8.0));
        assert_eq!(run.time_delta_at_least(7.5), 0.5);
        assert_eq!(run.leader_x_at(0.4), Some(2.0));
        assert_eq!(run.time_leader_passes(2.5), Some(1.0));
        assert_eq!(run.time_to_delta_below(0.5, 7.5), Some(0.5));
        assert!(parse_frames("t,role\n").is_err());
    }

    fn sample_json() -> String {
        r#"{"scenario":"s","algorithm":"proposed","seed":1,"outcome":"reached",
            "outcome_detail":"","collisions":0,"sim_time_s":1.0,"wall_time_s":0.1,
            "real_time_factor":10.0,"min_obstacle_clearance_m":null,
            "min_inter_vehicle_distance_m":null,"max_inter_vehicle_distance_m":null,
            "mean_formation_deviation_m":null,"final_formation_deviation_m":null,
            "formation_recovery_time_s":null,"recovery_episodes_s":[],
            "formation_switches":[],"vehicles":[]}"#
            .to_string()
    }

    #[test]
    fn a_null_clearance_is_infinite() {
        let run: Run = serde_json::from_str(&sample_json()).unwrap();
        assert!(run.min_obstacle_clearance_m.is_infinite());
        assert!(run.reached());
    }
}
