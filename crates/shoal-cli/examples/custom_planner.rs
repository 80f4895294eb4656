//! A planner of one's own inside the proposed method, beside the built-ins on the command line.
//!
//! `greedy` is the leader–follower method with every vehicle's sector planner replaced by the
//! simplest admissible one: of the sectors whose range is at least the safety distance, the one
//! nearest the goal's heading (the nearer to dead ahead on a tie). Compare it with the paper's
//! planner through the narrow waterway:
//!
//! ```text
//! cargo run --release -p shoal-cli --example custom_planner -- \
//!     compare scenarios/narrow-waterway.ron --algorithms proposed,greedy
//! ```
//!
//! Every other command works too (`run --algorithm greedy`, `validate`, `sweep`, `algorithms`).
//! What a planner is handed, and the sector convention, are in `shoal_planner::LocalPlanner`.

use std::process::ExitCode;

use shoal_cli::App;
use shoal_sim::shoal_behavior::planner::{HeadingChoice, LocalPlanner, PlanFailure, PlanRequest};
use shoal_sim::shoal_geom::{SectorLayout, angle_diff, wrap_angle};

/// The admissible sector nearest the goal's heading.
#[derive(Debug, Clone)]
struct Greedy {
    layout: SectorLayout,
}

impl LocalPlanner for Greedy {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        let mut best: Option<(f64, f64, usize)> = None;
        for (i, &range) in request.sector_ranges.iter().enumerate() {
            // The safety distance applies to the raw sector range.
            if range < request.safety_distance {
                continue;
            }
            // Sector 0 is the port-most: its bearing is the largest.
            let bearing = self.layout.sector_bearing(i);
            let heading = wrap_angle(request.heading + bearing);
            let off_goal = angle_diff(heading, request.goal_heading).abs();
            let key = (off_goal, bearing.abs(), i);
            if best.is_none_or(|b| (key.0, key.1) < (b.0, b.1)) {
                best = Some(key);
            }
        }
        match best {
            Some((off_goal, bearing, i)) => Ok(HeadingChoice {
                heading: wrap_angle(request.heading + self.layout.sector_bearing(i)),
                sector: Some(i),
                score: -(off_goal + 1e-3 * bearing),
            }),
            None => Err(PlanFailure::NoAdmissibleHeading {
                safety_distance: request.safety_distance,
                best_range: request.sector_ranges.iter().copied().fold(0.0, f64::max),
            }),
        }
    }
}

fn main() -> ExitCode {
    App::new()
        .algorithm(
            "greedy",
            "the proposed method with the admissible sector nearest the goal (example)",
            |scenario| {
                let config = scenario.behavior.planner;
                let layout =
                    SectorLayout::new(config.opening, config.sectors).map_err(|e| e.to_string())?;
                shoal_sim::proposed_pilots_with(scenario, || Greedy { layout })
                    .map_err(|e| e.to_string())
            },
        )
        .run()
}
