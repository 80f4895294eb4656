//! shoal-planner: local path planning from the forward-looking sonar — the [`LocalPlanner`] seam
//! and the paper's sector evaluation ([`SectorPlanner`], paper §1). It depends on shoal-geom only;
//! it never sees the true world, only the sector ranges a scan measured.

pub mod conformance;
mod corridor;
mod sector;

pub use corridor::{corridor_range, corridor_ranges};
pub use sector::{Normalization, SectorPlanner, SectorPlannerConfig, SectorTerms};

use shoal_geom::SonarError;

/// What a planner is asked: where the vehicle looks, where it wants to go, what the sonar saw.
#[derive(Debug, Clone, Copy)]
pub struct PlanRequest<'a> {
    /// The vehicle's heading, which is the centre of the sonar fan, rad (world frame).
    pub heading: f64,
    /// The heading the vehicle would take without obstacles (towards its goal), rad.
    pub goal_heading: f64,
    /// The sonar's per-sector minimum ranges D_i, port to starboard, m.
    pub sector_ranges: &'a [f64],
    /// A sector is admissible only if its range is at least this, m.
    pub safety_distance: f64,
}

impl PlanRequest<'_> {
    /// Whether the request can be judged by a planner of `sectors` sectors: the right number of
    /// ranges, and every field finite. What every planner must refuse (the conformance kit's
    /// "bad input" rule), as the error to refuse it with.
    pub fn check(&self, sectors: usize) -> Result<(), PlanFailure> {
        let ranges = self.sector_ranges;
        if ranges.len() != sectors {
            return Err(PlanFailure::SectorCount {
                expected: sectors,
                got: ranges.len(),
            });
        }
        for (field, value) in [
            ("heading", self.heading),
            ("goal_heading", self.goal_heading),
            ("safety_distance", self.safety_distance),
        ] {
            if !value.is_finite() {
                return Err(PlanFailure::NonFinite { field, value });
            }
        }
        // A non-short-circuiting check (it vectorises); the slow search only on failure.
        if !ranges.iter().fold(true, |ok, r| ok & r.is_finite()) {
            let value = ranges.iter().copied().find(|r| !r.is_finite());
            return Err(PlanFailure::NonFinite {
                field: "sector_ranges",
                value: value.unwrap_or(f64::NAN),
            });
        }
        Ok(())
    }
}

/// The heading a planner chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingChoice {
    /// The decision heading, rad (world frame), in (-pi, pi].
    pub heading: f64,
    /// The index of the chosen sector (0 = port-most), for planners that use sectors.
    pub sector: Option<usize>,
    /// The chosen heading's score (planner-specific, larger is better).
    pub score: f64,
}

/// Why a planner chose no heading.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum PlanFailure {
    /// Every candidate heading is closer to an obstacle than the safety distance.
    #[error(
        "no admissible heading: every sector is nearer than the safety distance {safety_distance} m (best range {best_range} m)"
    )]
    NoAdmissibleHeading {
        /// The safety distance asked for, m.
        safety_distance: f64,
        /// The largest sector range seen, m.
        best_range: f64,
    },
    /// The request's sector ranges do not match the planner's layout.
    #[error("expected {expected} sector ranges, got {got}")]
    SectorCount {
        /// Sectors in the planner's layout.
        expected: usize,
        /// Ranges in the request.
        got: usize,
    },
    /// A request field is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Why a planner configuration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlannerError {
    /// The sector layout (opening, N) is invalid.
    #[error("sector layout: {0}")]
    Layout(#[from] SonarError),
    /// A weight is negative or not finite.
    #[error("{field} must be a finite weight >= 0, got {value}")]
    Weight {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A distance is not positive and finite.
    #[error("{field} must be a positive finite distance, got {value} m")]
    Distance {
        /// The offending field.
        field: &'static str,
        /// Its value, m.
        value: f64,
    },
}

/// The local-planning seam: from what the sonar measured, choose a heading.
///
/// Implementations may keep state between calls (a tree, a path, scratch buffers), hence
/// `&mut self`. Planners are deterministic functions of their inputs and state.
pub trait LocalPlanner {
    /// Chooses a heading, or says why none is admissible.
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure>;

    /// The per-sector terms of the latest plan, for plots and debugging; empty for planners that
    /// do not evaluate sectors.
    fn sector_terms(&self) -> &[SectorTerms] {
        &[]
    }
}

/// A planner that always answers the same, for testing the layers above without the real one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedPlanner(pub Result<HeadingChoice, PlanFailure>);

impl LocalPlanner for FixedPlanner {
    fn plan(&mut self, _request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        self.0
    }
}
