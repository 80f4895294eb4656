//! The paper's sector evaluation (§1):
//!
//! - Goal(psi_i) = 180 - |psi_goal - psi_i| (degrees, the difference wrapped to [0, 180]);
//! - Dist(psi_i) = (Ds - D_i) / Ds when D_i < Ds, else 0 (higher is riskier);
//! - each normalised by its sum over the N sectors (a zero sum gives zero terms);
//! - the chosen sector maximises alpha Goal_norm - beta Dist_norm over the admissible sectors
//!   (D_i >= the safety distance); the risk term counts against, see docs/algorithm.md.
//!
//! Ties are broken by the smaller deviation from the goal heading, then by the smaller turn from
//! the current heading, then towards port, so the choice is deterministic.

use shoal_geom::{SectorLayout, angle_diff, wrap_angle};

use crate::{HeadingChoice, LocalPlanner, PlanFailure, PlanRequest, PlannerError};

/// Parameters of the sector evaluation (the paper's Table 3 names alpha, beta and Ds).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectorPlannerConfig {
    /// Fan opening, rad (130 deg for the paper's sonar).
    pub opening: f64,
    /// Number of sectors N.
    pub sectors: usize,
    /// Weight alpha of the goal term, >= 0 (typical 1).
    pub alpha: f64,
    /// Weight beta of the risk term, >= 0 (typical 1).
    pub beta: f64,
    /// Ds: ranges below this count as risk, m (typical 30).
    pub risk_distance: f64,
}

impl Default for SectorPlannerConfig {
    fn default() -> Self {
        Self {
            opening: 130f64.to_radians(),
            sectors: 64,
            alpha: 1.0,
            beta: 1.0,
            risk_distance: 30.0,
        }
    }
}

/// The evaluation of one sector, kept for plots and debugging.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SectorTerms {
    /// Representative heading psi_i, rad (world frame).
    pub heading: f64,
    /// D_i, m.
    pub range: f64,
    /// Goal(psi_i), degrees in [0, 180].
    pub goal: f64,
    /// Dist(psi_i), in [0, 1].
    pub dist: f64,
    /// Goal normalised over the sectors.
    pub goal_norm: f64,
    /// Dist normalised over the sectors.
    pub dist_norm: f64,
    /// alpha Goal_norm - beta Dist_norm.
    pub score: f64,
    /// Whether D_i >= the safety distance.
    pub admissible: bool,
}

/// The paper's local planner.
#[derive(Debug, Clone)]
pub struct SectorPlanner {
    layout: SectorLayout,
    alpha: f64,
    beta: f64,
    risk_distance: f64,
    bearings: Vec<f64>,
    terms: Vec<SectorTerms>,
}

impl SectorPlanner {
    /// Validates the configuration.
    pub fn new(config: SectorPlannerConfig) -> Result<Self, PlannerError> {
        let layout = SectorLayout::new(config.opening, config.sectors)?;
        for (field, value) in [("alpha", config.alpha), ("beta", config.beta)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PlannerError::Weight { field, value });
            }
        }
        if !(config.risk_distance.is_finite() && config.risk_distance > 0.0) {
            return Err(PlannerError::Distance {
                field: "risk_distance",
                value: config.risk_distance,
            });
        }
        let bearings = (0..layout.count())
            .map(|i| layout.sector_bearing(i))
            .collect();
        Ok(Self {
            layout,
            alpha: config.alpha,
            beta: config.beta,
            risk_distance: config.risk_distance,
            bearings,
            terms: vec![SectorTerms::default(); layout.count()],
        })
    }

    /// The sector layout.
    pub fn layout(&self) -> SectorLayout {
        self.layout
    }
}

impl LocalPlanner for SectorPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        let n = self.layout.count();
        if request.sector_ranges.len() != n {
            return Err(PlanFailure::SectorCount {
                expected: n,
                got: request.sector_ranges.len(),
            });
        }
        for (field, value) in [
            ("heading", request.heading),
            ("goal_heading", request.goal_heading),
            ("safety_distance", request.safety_distance),
        ] {
            if !value.is_finite() {
                return Err(PlanFailure::NonFinite { field, value });
            }
        }
        let ds = self.risk_distance;
        let goal_in_body = angle_diff(request.goal_heading, request.heading);
        let (mut goal_sum, mut dist_sum) = (0.0, 0.0);
        for ((terms, &bearing), &range) in self
            .terms
            .iter_mut()
            .zip(&self.bearings)
            .zip(request.sector_ranges)
        {
            if !range.is_finite() {
                return Err(PlanFailure::NonFinite {
                    field: "sector_ranges",
                    value: range,
                });
            }
            let heading = wrap_angle(request.heading + bearing);
            let goal = 180.0 - angle_diff(goal_in_body, bearing).abs().to_degrees();
            let dist = if range < ds {
                (ds - range.max(0.0)) / ds
            } else {
                0.0
            };
            goal_sum += goal;
            dist_sum += dist;
            *terms = SectorTerms {
                heading,
                range,
                goal,
                dist,
                admissible: range >= request.safety_distance,
                ..SectorTerms::default()
            };
        }
        // A zero sum gives zero normalised terms (no sector is preferred by that term).
        let goal_scale = if goal_sum > 0.0 {
            self.alpha / goal_sum
        } else {
            0.0
        };
        let dist_scale = if dist_sum > 0.0 {
            self.beta / dist_sum
        } else {
            0.0
        };
        let inv_goal_sum = if goal_sum > 0.0 {
            goal_sum.recip()
        } else {
            0.0
        };
        let inv_dist_sum = if dist_sum > 0.0 {
            dist_sum.recip()
        } else {
            0.0
        };
        let mut best: Option<usize> = None;
        for i in 0..n {
            let t = &mut self.terms[i];
            t.goal_norm = t.goal * inv_goal_sum;
            t.dist_norm = t.dist * inv_dist_sum;
            t.score = t.goal * goal_scale - t.dist * dist_scale;
            if t.admissible && best.is_none_or(|b| self.prefer(i, b)) {
                best = Some(i);
            }
        }
        match best {
            Some(i) => {
                let t = &self.terms[i];
                Ok(HeadingChoice {
                    heading: t.heading,
                    sector: Some(i),
                    score: t.score,
                })
            }
            None => Err(PlanFailure::NoAdmissibleHeading {
                safety_distance: request.safety_distance,
                best_range: request
                    .sector_ranges
                    .iter()
                    .copied()
                    .fold(f64::NEG_INFINITY, f64::max),
            }),
        }
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        &self.terms
    }
}

impl SectorPlanner {
    /// Whether sector `a` beats sector `b`: higher score, then nearer the goal, then the smaller
    /// turn; `a > b` is to starboard, so an exact tie keeps the port-most.
    fn prefer(&self, a: usize, b: usize) -> bool {
        let (ta, tb) = (&self.terms[a], &self.terms[b]);
        if ta.score != tb.score {
            return ta.score > tb.score;
        }
        if ta.goal != tb.goal {
            return ta.goal > tb.goal;
        }
        self.bearings[a].abs() < self.bearings[b].abs()
    }
}
