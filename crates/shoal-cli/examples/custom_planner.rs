//! A planner of one's own inside the proposed method, beside the built-in algorithms on the
//! command line:
//!
//! ```text
//! cargo run --release -p shoal-cli --example custom_planner -- \
//!     compare scenarios/narrow-waterway.ron --algorithms proposed,greedy
//! ```
//!
//! `greedy` is the leader–follower method with every vehicle's sector planner replaced by
//! a greedy one: of the admissible sectors (range at least the safety distance), the one nearest
//! the goal heading, ties to the longer range. It follows the sector convention of
//! `shoal_planner` (sector 0 is the port-most; headings are the fan's centre minus
//! `w (i + 1/2)` from its port edge) and passes the planner conformance kit, which the program
//! runs before anything else.

use std::process::ExitCode;

use shoal_cli::App;
use shoal_sim::shoal_behavior::planner::{
    HeadingChoice, LocalPlanner, PlanFailure, PlanRequest, conformance,
};
use shoal_sim::shoal_geom::{SectorLayout, angle_diff, wrap_angle};

/// The greedy planner.
#[derive(Debug, Clone)]
struct Greedy {
    layout: SectorLayout,
}

impl LocalPlanner for Greedy {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        // What every planner must refuse: a wrong number of ranges, a non-finite field.
        request.check(self.layout.count())?;
        let ranges = request.sector_ranges;
        let best = ranges
            .iter()
            .enumerate()
            .filter(|(_, r)| **r >= request.safety_distance)
            .map(|(i, &r)| {
                let heading = wrap_angle(request.heading + self.layout.sector_bearing(i));
                (
                    i,
                    r,
                    heading,
                    angle_diff(heading, request.goal_heading).abs(),
                )
            })
            .min_by(|a, b| a.3.total_cmp(&b.3).then(b.1.total_cmp(&a.1)));
        match best {
            Some((sector, _, heading, off)) => Ok(HeadingChoice {
                heading,
                sector: Some(sector),
                score: -off,
            }),
            None => Err(PlanFailure::NoAdmissibleHeading {
                safety_distance: request.safety_distance,
                best_range: ranges.iter().copied().fold(0.0, f64::max),
            }),
        }
    }
}

fn main() -> ExitCode {
    let paper = shoal_sim::shoal_behavior::planner::SectorPlannerConfig::default();
    let paper_fan = match SectorLayout::new(paper.opening, paper.sectors) {
        Ok(layout) => layout,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    if let Err(e) = conformance::check(paper_fan, || Greedy { layout: paper_fan }) {
        eprintln!("greedy breaks the planner conformance kit: {e}");
        return ExitCode::FAILURE;
    }
    App::new()
        .algorithm(
            "greedy",
            "the proposed method with a greedy planner: the admissible sector nearest the goal",
            |scenario| {
                // The fan the method hands its planner (`proposed_pilots_with`).
                let config = scenario.behavior.planner;
                let layout =
                    SectorLayout::new(config.opening, config.sectors).map_err(|e| e.to_string())?;
                shoal_sim::proposed_pilots_with(scenario, || Greedy { layout })
                    .map_err(|e| e.to_string())
            },
        )
        .run()
}
