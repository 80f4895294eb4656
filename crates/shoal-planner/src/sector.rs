//! The paper's sector evaluation (§1):
//!
//! - Goal(psi_i) = 180 - |psi_goal - psi_i| (degrees, the difference wrapped to [0, 180]);
//! - Dist(psi_i) = (Ds - D_i) / Ds when D_i < Ds, else 0 (higher is riskier);
//! - each normalised by its sum over the N sectors (a zero sum gives zero terms), as the paper
//!   writes it ([`Normalization::Sum`]), or by its largest possible value, 180 and 1
//!   ([`Normalization::Max`]), so that alpha and beta weigh comparable quantities (see
//!   docs/algorithm.md, "The weights");
//! - the chosen sector maximises alpha Goal_norm - beta Dist_norm over the admissible sectors
//!   (D_i >= the safety distance); the risk term counts against, see docs/algorithm.md.
//!
//! Ties are broken by the smaller deviation from the goal heading, then by the smaller turn from
//! the current heading, then towards port, so the choice is deterministic.

use std::f64::consts::{PI, TAU};
use std::sync::{Mutex, OnceLock, PoisonError};

use shoal_geom::{SectorLayout, angle_diff, wrap_angle};

use crate::{HeadingChoice, LocalPlanner, PlanFailure, PlanRequest, PlannerError};

/// How the two terms are normalised before they are weighed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Normalization {
    /// By their sums over the N sectors, as the paper writes it. The goal term then varies by
    /// about 1/(50 N) between neighbouring sectors while the risk term of a sector is its share
    /// of the total risk, so the risk term decides alone unless alpha/beta is in the tens, and
    /// a slight risk in one sector weighs as much as a great one in many.
    #[default]
    Sum,
    /// By their largest possible values (Goal by 180, Dist by 1): the score is
    /// alpha (1 - deviation/180 deg) - beta risk, the same scale at every decision, so the
    /// weights trade goal deviation against risk directly (alpha = beta = 1: 18 deg of
    /// deviation weigh as much as 0.1 of risk).
    Max,
}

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
    /// How Goal and Dist are normalised.
    pub normalization: Normalization,
}

impl Default for SectorPlannerConfig {
    fn default() -> Self {
        Self {
            opening: 130f64.to_radians(),
            sectors: 64,
            alpha: 1.0,
            beta: 1.0,
            risk_distance: 30.0,
            normalization: Normalization::Sum,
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
    /// Goal normalised (over the sectors, or by 180).
    pub goal_norm: f64,
    /// Dist normalised (over the sectors, or by 1).
    pub dist_norm: f64,
    /// alpha Goal_norm - beta Dist_norm.
    pub score: f64,
    /// Whether D_i >= the safety distance.
    pub admissible: bool,
}

/// The paper's local planner.
///
/// `plan` computes only what the choice needs (Goal, Dist, the scores); the full
/// [`SectorTerms`] are built from the kept per-sector values the first time
/// [`LocalPlanner::sector_terms`] asks after a plan, since callers read them only for plots and
/// fallbacks. Both use the same expressions, so the terms equal what an eager plan would write.
#[derive(Debug)]
pub struct SectorPlanner {
    layout: SectorLayout,
    alpha: f64,
    beta: f64,
    risk_distance: f64,
    normalization: Normalization,
    bearings: Vec<f64>,
    /// Goal(psi_i), Dist(psi_i) and D_i of the latest plan, per sector.
    goal: Vec<f64>,
    dist: Vec<f64>,
    ranges: Vec<f64>,
    /// What the latest plan shared across its sectors.
    latest: Shared,
    /// The terms of the latest plan, built on first request.
    terms: OnceLock<Vec<SectorTerms>>,
    /// The buffer of the previous terms, reused so building them does not allocate.
    spare: Mutex<Vec<SectorTerms>>,
}

/// The per-plan values every sector's terms use.
#[derive(Debug, Clone, Copy, Default)]
struct Shared {
    heading: f64,
    safety_distance: f64,
    goal_scale: f64,
    dist_scale: f64,
    inv_goal_sum: f64,
    inv_dist_sum: f64,
}

impl Clone for SectorPlanner {
    fn clone(&self) -> Self {
        Self {
            layout: self.layout,
            alpha: self.alpha,
            beta: self.beta,
            risk_distance: self.risk_distance,
            normalization: self.normalization,
            bearings: self.bearings.clone(),
            goal: self.goal.clone(),
            dist: self.dist.clone(),
            ranges: self.ranges.clone(),
            latest: self.latest,
            terms: self.terms.clone(),
            spare: Mutex::new(Vec::new()),
        }
    }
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
        let n = layout.count();
        let bearings = (0..n).map(|i| layout.sector_bearing(i)).collect();
        Ok(Self {
            layout,
            alpha: config.alpha,
            beta: config.beta,
            risk_distance: config.risk_distance,
            normalization: config.normalization,
            bearings,
            goal: vec![0.0; n],
            dist: vec![0.0; n],
            ranges: vec![0.0; n],
            latest: Shared::default(),
            terms: OnceLock::from(vec![SectorTerms::default(); n]),
            spare: Mutex::new(Vec::with_capacity(n)),
        })
    }

    /// The sector layout.
    pub fn layout(&self) -> SectorLayout {
        self.layout
    }
}

/// Goal(psi_i) in degrees from the goal's bearing in the body frame (in (-pi, pi]) and the
/// sector's bearing (|bearing| < pi, as the fan is at most a full turn).
///
/// Equals `180 - |angle_diff(goal_in_body, bearing)|` in degrees bit for bit: the difference is
/// within one turn, so its wrapped magnitude is |d| or 2 pi - |d| (at most pi), without branches.
#[inline]
fn goal_term(goal_in_body: f64, bearing: f64) -> f64 {
    let d = (goal_in_body - bearing).abs();
    let wrapped = if d > PI { (TAU - d).min(PI) } else { d };
    180.0 - wrapped.to_degrees()
}

/// Dist(psi_i): (Ds - D_i) / Ds below Ds, else 0. Clamping the numerator at 0 (the `+ 0.0`
/// turns a -0 into +0) gives the 0 for D_i >= Ds without a branch on the (unpredictable) range;
/// below Ds the numerator is positive and unchanged.
#[inline]
fn dist_term(range: f64, ds: f64) -> f64 {
    ((ds - range.max(0.0)).max(0.0) + 0.0) / ds
}

/// alpha Goal_norm - beta Dist_norm, with the weights folded into the scales.
#[inline]
fn score_term(goal: f64, dist: f64, goal_scale: f64, dist_scale: f64) -> f64 {
    goal * goal_scale - dist * dist_scale
}

/// 1 / sum, or 0 for a zero sum (then no sector is preferred by that term).
#[inline]
fn scale(weight: f64, sum: f64) -> f64 {
    if sum > 0.0 { weight / sum } else { 0.0 }
}

impl SectorPlanner {
    /// Whether sector `a` (with its score) beats sector `b`: higher score, then nearer the goal,
    /// then the smaller turn. A NaN score (only from overflowing weights) neither wins nor loses,
    /// so the first one seen stays.
    #[inline]
    fn prefer(&self, (a, score_a): (usize, f64), (b, score_b): (usize, f64)) -> bool {
        if score_a != score_b {
            return score_a > score_b;
        }
        let (goal_a, goal_b) = (self.goal[a], self.goal[b]);
        if goal_a != goal_b {
            return goal_a > goal_b;
        }
        self.bearings[a].abs() < self.bearings[b].abs()
    }
}

impl LocalPlanner for SectorPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        let n = self.layout.count();
        let ranges = request.sector_ranges;
        request.check(n)?;
        let ds = self.risk_distance;
        let goal_in_body = angle_diff(request.goal_heading, request.heading);
        let (mut goal_sum, mut dist_sum) = (0.0, 0.0);
        for (((goal, dist), &bearing), &range) in self
            .goal
            .iter_mut()
            .zip(self.dist.iter_mut())
            .zip(&self.bearings)
            .zip(ranges)
        {
            *goal = goal_term(goal_in_body, bearing);
            *dist = dist_term(range, ds);
            goal_sum += *goal;
            dist_sum += *dist;
        }
        let (inv_goal, inv_dist) = match self.normalization {
            Normalization::Sum => (scale(1.0, goal_sum), scale(1.0, dist_sum)),
            Normalization::Max => (1.0 / 180.0, 1.0),
        };
        let (goal_scale, dist_scale) = match self.normalization {
            Normalization::Sum => (scale(self.alpha, goal_sum), scale(self.beta, dist_sum)),
            Normalization::Max => (self.alpha * inv_goal, self.beta),
        };
        // One scan port to starboard; a sector replaces the best only on a strict win, so an
        // exact tie keeps the port-most. The cheap score test filters before the full one.
        let mut best: Option<(usize, f64)> = None;
        let mut best_score = f64::NEG_INFINITY;
        for (i, ((&goal, &dist), &range)) in
            self.goal.iter().zip(&self.dist).zip(ranges).enumerate()
        {
            let score = score_term(goal, dist, goal_scale, dist_scale);
            let admissible = range >= request.safety_distance;
            // Admissibility is unpredictable, so it is a select first: -inf never beats a best.
            let candidate = if admissible { score } else { f64::NEG_INFINITY };
            if (candidate >= best_score || best.is_none())
                && admissible
                && best.is_none_or(|b| self.prefer((i, score), b))
            {
                best = Some((i, score));
                best_score = score;
            }
        }
        self.ranges.copy_from_slice(ranges);
        self.latest = Shared {
            heading: request.heading,
            safety_distance: request.safety_distance,
            goal_scale,
            dist_scale,
            inv_goal_sum: inv_goal,
            inv_dist_sum: inv_dist,
        };
        if let Some(old) = self.terms.take() {
            *self.spare.get_mut().unwrap_or_else(PoisonError::into_inner) = old;
        }
        match best {
            Some((i, score)) => Ok(HeadingChoice {
                heading: wrap_angle(request.heading + self.bearings[i]),
                sector: Some(i),
                score,
            }),
            None => Err(PlanFailure::NoAdmissibleHeading {
                safety_distance: request.safety_distance,
                best_range: ranges.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            }),
        }
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        self.terms.get_or_init(|| {
            let mut terms =
                std::mem::take(&mut *self.spare.lock().unwrap_or_else(PoisonError::into_inner));
            let s = self.latest;
            terms.clear();
            terms.extend(
                self.goal
                    .iter()
                    .zip(&self.dist)
                    .zip(&self.ranges)
                    .zip(&self.bearings)
                    .map(|(((&goal, &dist), &range), &bearing)| SectorTerms {
                        heading: wrap_angle(s.heading + bearing),
                        range,
                        goal,
                        dist,
                        goal_norm: goal * s.inv_goal_sum,
                        dist_norm: dist * s.inv_dist_sum,
                        score: score_term(goal, dist, s.goal_scale, s.dist_scale),
                        admissible: range >= s.safety_distance,
                    }),
            );
            terms
        })
    }
}
