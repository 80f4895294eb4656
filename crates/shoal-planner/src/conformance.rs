//! Checks that any [`LocalPlanner`] can run from its own tests with one call, so that a planner
//! written elsewhere keeps the conventions the proposed method relies on:
//!
//! ```
//! use shoal_geom::SectorLayout;
//! use shoal_planner::{SectorPlanner, SectorPlannerConfig, conformance};
//!
//! let config = SectorPlannerConfig::default();
//! let layout = SectorLayout::new(config.opening, config.sectors).unwrap();
//! conformance::check(layout, || SectorPlanner::new(config).unwrap()).unwrap();
//! ```
//!
//! The rules, each over a few hundred requests drawn from a fixed seed (open water, one or two
//! obstacles, a wall, everything blocked, ranges at the safety distance exactly):
//! - **admissible**: a heading it returns is finite, wrapped into (-π, π], inside the fan, and
//!   the sector it lies in (sector 0 the port-most, [`SectorLayout::sector_of_bearing`]) has a
//!   range of at least the safety distance (the raw sector range: no margin is added for it); a
//!   sector it names is that one;
//! - **blocked**: with every range below the safety distance it returns
//!   [`PlanFailure::NoAdmissibleHeading`];
//! - **open**: with every range at the sonar's maximum it returns a heading;
//! - **deterministic**: a fresh planner given the same requests in the same order answers the
//!   same, to the bit;
//! - **bad input**: a NaN or infinite field, or a wrong number of ranges, gives an error, never a
//!   heading and never a panic.

use std::f64::consts::PI;
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};

use shoal_geom::seeded::SplitMix64;
use shoal_geom::{SectorLayout, wrap_angle};

use crate::{HeadingChoice, LocalPlanner, PlanFailure, PlanRequest};

/// Requests drawn per rule.
const CASES: usize = 300;

/// The sonar range of the drawn requests, m.
const MAX_RANGE: f64 = 60.0;

/// A rule a planner broke, with the request that showed it.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Which rule (see the module's description).
    pub rule: &'static str,
    /// What happened.
    pub detail: String,
    /// The request, as text.
    pub request: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rule `{}`: {} (request: {})",
            self.rule, self.detail, self.request
        )
    }
}

impl std::error::Error for Violation {}

/// Runs every rule on planners made by `make` for sectors laid out as `layout` (the layout the
/// planner is configured with: the pilots hand it one range per sector of it).
pub fn check<P: LocalPlanner>(
    layout: SectorLayout,
    mut make: impl FnMut() -> P,
) -> Result<(), Violation> {
    let requests = Requests::new(layout);
    let mut first = make();
    let mut answers = Vec::with_capacity(CASES);
    for case in requests.drawn() {
        let answer = plan(&mut first, &case, "admissible")?;
        admissible(layout, &case, &answer)?;
        answers.push(answer);
    }
    let mut again = make();
    for (case, earlier) in requests.drawn().zip(&answers) {
        let answer = plan(&mut again, &case, "deterministic")?;
        if !same(&answer, earlier) {
            return Err(violation(
                "deterministic",
                format!("answered {answer:?}, a fresh planner before {earlier:?}"),
                &case,
            ));
        }
    }
    let mut planner = make();
    for case in requests.blocked() {
        match plan(&mut planner, &case, "blocked")? {
            Err(PlanFailure::NoAdmissibleHeading { .. }) => {}
            other => {
                return Err(violation(
                    "blocked",
                    format!("answered {other:?} with every sector nearer than the safety distance"),
                    &case,
                ));
            }
        }
    }
    for case in requests.open() {
        let answer = plan(&mut planner, &case, "open")?;
        admissible(layout, &case, &answer)?;
        if answer.is_err() {
            return Err(violation(
                "open",
                format!("answered {answer:?} in open water"),
                &case,
            ));
        }
    }
    for case in requests.bad() {
        if let Ok(choice) = plan(&mut planner, &case, "bad input")? {
            return Err(violation(
                "bad input",
                format!("returned {choice:?} for a request it cannot judge"),
                &case,
            ));
        }
    }
    Ok(())
}

/// A request the kit owns.
#[derive(Debug, Clone)]
struct Case {
    heading: f64,
    goal_heading: f64,
    sector_ranges: Vec<f64>,
    safety_distance: f64,
}

impl Case {
    fn request(&self) -> PlanRequest<'_> {
        PlanRequest {
            heading: self.heading,
            goal_heading: self.goal_heading,
            sector_ranges: &self.sector_ranges,
            safety_distance: self.safety_distance,
        }
    }
}

fn violation(rule: &'static str, detail: String, case: &Case) -> Violation {
    Violation {
        rule,
        detail,
        request: format!("{case:?}"),
    }
}

/// The planner's answer, or the panic it raised as a violation of `rule`.
fn plan<P: LocalPlanner>(
    planner: &mut P,
    case: &Case,
    rule: &'static str,
) -> Result<Result<HeadingChoice, PlanFailure>, Violation> {
    catch_unwind(AssertUnwindSafe(|| planner.plan(&case.request())))
        .map_err(|_| violation(rule, "panicked".to_string(), case))
}

fn same(a: &Result<HeadingChoice, PlanFailure>, b: &Result<HeadingChoice, PlanFailure>) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => {
            a.heading.to_bits() == b.heading.to_bits()
                && a.sector == b.sector
                && a.score.to_bits() == b.score.to_bits()
        }
        (Err(a), Err(b)) => format!("{a:?}") == format!("{b:?}"),
        _ => false,
    }
}

/// The rule `admissible` for one answer.
fn admissible(
    layout: SectorLayout,
    case: &Case,
    answer: &Result<HeadingChoice, PlanFailure>,
) -> Result<(), Violation> {
    let Ok(choice) = answer else {
        return Ok(());
    };
    let fail = |detail: String| Err(violation("admissible", detail, case));
    if !choice.heading.is_finite() || choice.heading <= -PI || choice.heading > PI {
        return fail(format!(
            "heading {} is not finite and within (-pi, pi]",
            choice.heading
        ));
    }
    let bearing = wrap_angle(choice.heading - case.heading);
    let Some(sector) = layout.sector_of_bearing(bearing) else {
        return fail(format!(
            "heading {} lies outside the fan ({bearing} rad off the vehicle's heading)",
            choice.heading
        ));
    };
    if let Some(named) = choice.sector
        && named != sector
    {
        return fail(format!(
            "it names sector {named}, but its heading lies in sector {sector} (sector 0 is the \
             port-most)"
        ));
    }
    if case.sector_ranges[sector] < case.safety_distance {
        return fail(format!(
            "heading {} lies in sector {sector}, range {} m, nearer than the safety distance {} m",
            choice.heading, case.sector_ranges[sector], case.safety_distance
        ));
    }
    Ok(())
}

/// The requests of each rule, drawn from a fixed seed.
struct Requests {
    layout: SectorLayout,
}

impl Requests {
    fn new(layout: SectorLayout) -> Self {
        Self { layout }
    }

    fn sectors(&self) -> usize {
        self.layout.count()
    }

    /// Open water, one or two obstacles, walls, ranges at the safety distance.
    fn drawn(&self) -> impl Iterator<Item = Case> + '_ {
        let mut rng = SplitMix64::new(0x5eed_f5a1);
        (0..CASES).map(move |_| {
            let n = self.sectors();
            let mut ranges = vec![MAX_RANGE; n];
            let safety = 5.0 + 25.0 * rng.unit();
            let obstacles = (rng.unit() * 4.0) as usize;
            for _ in 0..obstacles {
                let centre = (rng.unit() * n as f64) as usize;
                let half = (rng.unit() * n as f64 * 0.3) as usize;
                let range = MAX_RANGE * rng.unit();
                for r in &mut ranges[centre.saturating_sub(half)..(centre + half + 1).min(n)] {
                    *r = r.min(range);
                }
            }
            if rng.unit() < 0.2 {
                // Some sectors exactly at the safety distance: admissible.
                let k = (rng.unit() * n as f64) as usize;
                ranges[k.min(n - 1)] = safety;
            }
            Case {
                heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
                goal_heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
                sector_ranges: ranges,
                safety_distance: safety,
            }
        })
    }

    fn blocked(&self) -> impl Iterator<Item = Case> + '_ {
        let mut rng = SplitMix64::new(0xb10c);
        (0..CASES / 10).map(move |_| {
            let safety = 5.0 + 25.0 * rng.unit();
            Case {
                heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
                goal_heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
                sector_ranges: (0..self.sectors())
                    .map(|_| safety * 0.999 * rng.unit())
                    .collect(),
                safety_distance: safety,
            }
        })
    }

    fn open(&self) -> impl Iterator<Item = Case> + '_ {
        let mut rng = SplitMix64::new(0x0fe2);
        (0..CASES / 10).map(move |_| Case {
            heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
            goal_heading: wrap_angle(PI * (2.0 * rng.unit() - 1.0)),
            sector_ranges: vec![MAX_RANGE; self.sectors()],
            safety_distance: 10.0,
        })
    }

    fn bad(&self) -> impl Iterator<Item = Case> + '_ {
        let n = self.sectors();
        let good = Case {
            heading: 0.0,
            goal_heading: 0.0,
            sector_ranges: vec![MAX_RANGE; n],
            safety_distance: 10.0,
        };
        let mut cases = Vec::new();
        for value in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            cases.push(Case {
                heading: value,
                ..good.clone()
            });
            cases.push(Case {
                goal_heading: value,
                ..good.clone()
            });
            cases.push(Case {
                safety_distance: value,
                ..good.clone()
            });
            let mut ranges = good.sector_ranges.clone();
            ranges[n / 2] = value;
            cases.push(Case {
                sector_ranges: ranges,
                ..good.clone()
            });
        }
        for count in [0, n - 1, n + 1] {
            cases.push(Case {
                sector_ranges: vec![MAX_RANGE; count],
                ..good.clone()
            });
        }
        cases.into_iter()
    }
}
