//! The conformance kit: the sector planner passes it, and planners that break a convention are
//! caught by the rule they break.

use std::sync::atomic::{AtomicU32, Ordering};

use shoal_geom::{SectorLayout, wrap_angle};
use shoal_planner::conformance::check;
use shoal_planner::{
    HeadingChoice, LocalPlanner, Normalization, PlanFailure, PlanRequest, SectorPlanner,
    SectorPlannerConfig,
};

fn layout(config: &SectorPlannerConfig) -> SectorLayout {
    SectorLayout::new(config.opening, config.sectors).unwrap()
}

#[test]
fn the_sector_planner_passes_for_several_layouts_and_weights() {
    for (opening_deg, sectors, normalization) in [
        (130.0, 64, Normalization::Sum),
        (130.0, 64, Normalization::Max),
        (90.0, 7, Normalization::Sum),
        (360.0, 100, Normalization::Max),
        (60.0, 1, Normalization::Sum),
    ] {
        let config = SectorPlannerConfig {
            opening: f64::to_radians(opening_deg),
            sectors,
            normalization,
            ..SectorPlannerConfig::default()
        };
        let result = check(layout(&config), || SectorPlanner::new(config).unwrap());
        assert_eq!(result, Ok(()), "{opening_deg} deg, {sectors} sectors");
    }
}

/// What each broken planner gets wrong.
#[derive(Clone, Copy)]
enum Fault {
    /// Takes the sector nearest the goal, admissible or not.
    IgnoresSafety,
    /// Counts sectors from starboard.
    StarboardFirst,
    /// Panics on a NaN heading.
    Panics,
    /// Drifts with the number of plans every planner of its kind made (global state).
    Drifts,
}

static PLANS_MADE: AtomicU32 = AtomicU32::new(0);

struct Broken {
    fault: Fault,
    layout: SectorLayout,
}

impl LocalPlanner for Broken {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        let n = self.layout.count();
        if request.sector_ranges.len() != n || !request.heading.is_finite() {
            if let Fault::Panics = self.fault {
                panic!("not a number");
            }
            return Err(PlanFailure::SectorCount {
                expected: n,
                got: request.sector_ranges.len(),
            });
        }
        if request.sector_ranges.iter().any(|r| !r.is_finite())
            || !request.safety_distance.is_finite()
            || !request.goal_heading.is_finite()
        {
            return Err(PlanFailure::NonFinite {
                field: "request",
                value: f64::NAN,
            });
        }
        let admissible = |i: usize| request.sector_ranges[i] >= request.safety_distance;
        let candidates: Vec<usize> = match self.fault {
            Fault::IgnoresSafety => (0..n).collect(),
            _ => (0..n).filter(|&i| admissible(i)).collect(),
        };
        let off_goal = |i: usize| {
            let heading = wrap_angle(request.heading + self.layout.sector_bearing(i));
            shoal_geom::angle_diff(heading, request.goal_heading).abs()
        };
        let best = match self.fault {
            Fault::IgnoresSafety => candidates
                .into_iter()
                .min_by(|&a, &b| off_goal(a).total_cmp(&off_goal(b))),
            _ => candidates.into_iter().max_by(|&a, &b| {
                request.sector_ranges[a]
                    .total_cmp(&request.sector_ranges[b])
                    .then(b.cmp(&a))
            }),
        };
        let Some(i) = best else {
            return Err(PlanFailure::NoAdmissibleHeading {
                safety_distance: request.safety_distance,
                best_range: 0.0,
            });
        };
        let bearing = match self.fault {
            Fault::StarboardFirst => -self.layout.sector_bearing(i),
            _ => self.layout.sector_bearing(i),
        };
        let drift = match self.fault {
            Fault::Drifts => 1e-6 * f64::from(PLANS_MADE.fetch_add(1, Ordering::Relaxed)),
            _ => 0.0,
        };
        Ok(HeadingChoice {
            heading: wrap_angle(request.heading + bearing),
            sector: Some(i),
            score: request.sector_ranges[i] + drift,
        })
    }
}

#[test]
fn a_planner_that_breaks_a_convention_is_caught_by_that_rule() {
    let config = SectorPlannerConfig::default();
    let layout = layout(&config);
    for (fault, rule) in [
        (Fault::IgnoresSafety, "admissible"),
        (Fault::StarboardFirst, "admissible"),
        (Fault::Panics, "bad input"),
        (Fault::Drifts, "deterministic"),
    ] {
        let violation =
            check(layout, || Broken { fault, layout }).expect_err("a broken planner must fail");
        assert_eq!(violation.rule, rule, "{violation}");
    }
}
