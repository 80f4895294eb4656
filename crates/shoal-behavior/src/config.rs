//! The behaviour parameters (the paper's Table 3 and the thresholds its text names), with units,
//! typical values and validation.

use shoal_formation::FormationError;
use shoal_geom::DVec2;
use shoal_planner::{PlannerError, SectorPlannerConfig};

use crate::separation::SeparationLimits;

/// Why a behaviour configuration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BehaviorError {
    /// A parameter is out of its range.
    #[error("{field} must be {expected}, got {value}")]
    Parameter {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
    /// The planner configuration is invalid.
    #[error("planner: {0}")]
    Planner(#[from] PlannerError),
    /// A formation is invalid or does not fit the group.
    #[error("formation: {0}")]
    Formation(#[from] FormationError),
    /// The follower's slot does not exist in a formation.
    #[error("follower slot {slot} does not exist in the {formation} formation ({slots} slots)")]
    Slot {
        /// The slot index asked for.
        slot: usize,
        /// The formation's name.
        formation: &'static str,
        /// How many slots it has.
        slots: usize,
    },
}

/// How much nearer than its present clearance a heading may take a vehicle that is already
/// inside its tight corridor, m: the sampling of walls into points (a few centimetres) and no
/// more.
const CLOSING_TOLERANCE: f64 = 0.1;

/// Every tunable number of the leader and follower behaviours.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BehaviorParams {
    /// The sector planner (alpha, beta, Ds, opening, N).
    pub planner: SectorPlannerConfig,
    /// V_l: the leader's constant speed, m/s (1.5 in the paper).
    pub leader_speed: f64,
    /// Slowest a follower is commanded while underway, m/s (typical 0.5; never reverse).
    pub min_speed: f64,
    /// Slowest a follower is commanded while avoiding an obstacle, m/s (typical 1.0): turning
    /// away takes way on.
    pub avoid_min_speed: f64,
    /// Fastest a follower is commanded, m/s (typical 2.5, the REMUS 100's top speed).
    pub max_speed: f64,
    /// epsilon: speed gain on the distance to the target, 1/s (typical 0.05).
    pub speed_gain: f64,
    /// The leader avoids when the range along its goal heading is below this, m (typical 30).
    pub leader_avoid_range: f64,
    /// A follower avoids when the range along its target (or current) heading is below this, m
    /// (typical 20).
    pub follower_avoid_range: f64,
    /// D_min: the follower-to-obstacle safety distance, m (typical 10). With the margin below it
    /// is the half-width of every vehicle's clearance corridor.
    pub obstacle_safety: f64,
    /// Added to D_min for the clearance corridor, m (typical 1): it absorbs the hull's own size,
    /// the time between decisions and the turning circle, so the hull itself keeps D_min.
    pub clearance_margin: f64,
    /// d_min: the minimum distance between vehicles, m (typical 10).
    pub vehicle_spacing: f64,
    /// The leader's safety distance in the inline formation, m (10 in the paper).
    pub inline_safety: f64,
    /// T_recover: the fan must be clear this long before the leader restores the original
    /// formation, s (40 in the paper).
    pub recover_after_s: f64,
    /// Followers aim this far ahead of their virtual target along the leader's heading, so they
    /// converge onto the slot instead of circling it, m (typical 10).
    pub lookahead: f64,
    /// A new formation counts as established for a follower within this distance of its slot, m
    /// (typical 5).
    pub established_tolerance: f64,
    /// The goal (or the slot at the goal) is reached within this distance, m (typical 5).
    pub arrival_radius: f64,
    /// Following: a trajectory point is passed within this distance, m (typical 4).
    pub waypoint_radius: f64,
    /// The radius of the vehicle's tightest turn, m, as the pilot predicts its own track for
    /// keeping apart (typical 25: the REMUS 100 turns on a 20 m radius at full rudder; a little
    /// wider, so the prediction never promises a turn the autopilot does not deliver).
    pub turning_radius: f64,
    /// Below this speed the rudder no longer turns the vehicle on `turning_radius`: the circle
    /// widens as `steerage_speed / speed`, m/s (typical 0.75: the REMUS 100's circle at full
    /// rudder is 31.7 m in radius at 0.5 m/s and 26.6 m at 0.7 m/s, docs/vehicle.md; 25 m ·
    /// 0.75 / speed stays above it at every speed down to a stop, where it cannot turn).
    pub steerage_speed: f64,
    /// How fast the vehicle changes speed, m/s², likewise (typical 0.2).
    pub speed_rate: f64,
    /// A vehicle without brakes slows down by drag alone: at no more than `coast_drag · speed²`
    /// (and `speed_rate`), 1/m (typical 0.2: the REMUS 100 with its thrust cut loses speed at
    /// about 0.23 · speed², docs/vehicle.md), so a slow vehicle coasts on for metres.
    pub coast_drag: f64,
    /// How far ahead keeping apart predicts the tracks, s (typical 25).
    pub separation_horizon_s: f64,
    /// The lateral margin kept beyond the safety distance in tight water, m (typical 0.2: the
    /// hull's radius, 0.1 m, and as much again for steering). Where no heading keeps the full
    /// clearance corridor (D_min + `clearance_margin`), a vehicle may still pass with this much
    /// beyond its safety distance on each side; so the narrowest passage is
    /// 2 (safety + `tight_margin`), 20.4 m with the defaults. Never more than
    /// `clearance_margin` (tight water keeps less room, not more).
    pub tight_margin: f64,
    /// A heading that keeps only the tight corridor is taken instead of the full corridor's best
    /// when it is nearer the goal heading by more than this, deg (typical 30): a passage toward
    /// the goal beats going round it, a slightly shorter way past an obstacle does not beat
    /// keeping the margin.
    pub tight_detour_deg: f64,
    /// In tight water a heading is admissible only with this much free travel beyond the
    /// safety distance, m (typical 8: most of the way a REMUS 100 coasts from 1 m/s, about
    /// 9 m, while it also turns away), so a vehicle that cannot turn round can still stop short
    /// of what is ahead. More makes the narrowest passage harder to enter: a vehicle off the
    /// channel's centre line finds no sector heading with that much free travel.
    pub tight_stop_m: f64,
    /// Speed in tight water, m/s (typical 1.0): slower than V_l, so the vehicle steers within
    /// its small margin and stops within `tight_stop_m`.
    pub tight_speed: f64,
    /// The leader has made no progress when its distance to the goal has not come down by
    /// `min_progress` in this long, s (typical 120: at 1.5 m/s, 180 m of travel).
    pub progress_window_s: f64,
    /// Progress, m (typical 10).
    pub min_progress: f64,
    /// Escaping a local minimum along the boundary of what it perceives, the leader travels at
    /// most this far on each side before it tries the other or gives up, m (typical 1000).
    pub escape_budget_m: f64,
    /// The leader slows down before a narrow passage until the column has formed behind it, but
    /// no longer than this, s (typical 60).
    pub column_wait_s: f64,
    /// A vehicle not heard from for this long is presumed lost, s (typical 60: sixty broadcast
    /// periods at 1 Hz): it is no longer kept apart from, and a follower whose leader falls
    /// silent goes on alone toward the mission's goal, or takes the lead if it has the lowest id
    /// of the followers it still hears (see [`crate::FollowerPilot::with_successor`]).
    pub lost_link_s: f64,
    /// The leader's speed while the column forms, m/s (typical 1.0: slower than V_l, so the
    /// followers that must fall back can, at their minimum speed).
    pub column_speed: f64,
}

impl Default for BehaviorParams {
    fn default() -> Self {
        Self {
            planner: SectorPlannerConfig {
                opening: 130f64.to_radians(),
                sectors: 64,
                alpha: 1.0,
                beta: 1.0,
                risk_distance: 45.0,
                normalization: shoal_planner::Normalization::Max,
            },
            leader_speed: 1.5,
            min_speed: 0.5,
            avoid_min_speed: 1.0,
            max_speed: 2.5,
            speed_gain: 0.05,
            leader_avoid_range: 45.0,
            follower_avoid_range: 20.0,
            obstacle_safety: 10.0,
            clearance_margin: 1.0,
            vehicle_spacing: 10.0,
            inline_safety: 10.0,
            recover_after_s: 40.0,
            lookahead: 10.0,
            established_tolerance: 5.0,
            arrival_radius: 5.0,
            waypoint_radius: 4.0,
            turning_radius: 25.0,
            steerage_speed: 0.75,
            speed_rate: 0.2,
            coast_drag: 0.2,
            separation_horizon_s: 25.0,
            tight_margin: 0.2,
            tight_detour_deg: 30.0,
            tight_stop_m: 8.0,
            tight_speed: 1.0,
            progress_window_s: 120.0,
            min_progress: 10.0,
            escape_budget_m: 1000.0,
            column_wait_s: 60.0,
            column_speed: 1.0,
            lost_link_s: 60.0,
        }
    }
}

/// The largest value any behaviour parameter takes (m, s, m/s or degrees): far beyond any
/// sensible setting, and a bound that keeps every product of them finite.
pub(crate) const MAX_PARAMETER: f64 = 1e6;
/// The longest separation horizon, s: each predicted track holds a point per half second, and
/// a decision predicts a few dozen of them.
pub(crate) const MAX_SEPARATION_HORIZON_S: f64 = 300.0;

impl BehaviorParams {
    /// The leader's safety distance in the original formation: D_min + 2 d_min (the paper's
    /// "D_min = d_min + 2 d_min", read as in DESIGN.md §3.3), so the followers beside it fit.
    pub fn leader_safety(&self) -> f64 {
        self.obstacle_safety + 2.0 * self.vehicle_spacing
    }

    /// Half-width of every vehicle's clearance corridor: D_min plus the margin, m.
    pub fn corridor_half_width(&self) -> f64 {
        self.obstacle_safety + self.clearance_margin
    }

    /// Half-width of the corridor in tight water for a vehicle keeping `safety` from obstacles:
    /// the safety distance and the tight margin, m.
    pub fn tight_half_width(&self, safety: f64) -> f64 {
        safety + self.tight_margin.min(self.clearance_margin)
    }

    /// The tight corridor's half-width for a vehicle keeping `safety` whose nearest obstacle
    /// point is `nearest` away, m. A vehicle that has come nearer than the tight corridor (a
    /// wall alongside in a narrow channel, after a turn) plans with a corridor as wide as its
    /// clearance, less a tolerance: it may go along or away, never closer. Below half the
    /// tight corridor it keeps half (then only headings away from the point are open).
    pub fn tight_corridor(&self, safety: f64, nearest: f64) -> f64 {
        let full = self.tight_half_width(safety);
        (nearest - CLOSING_TOLERANCE).min(full).max(0.5 * full)
    }

    /// The narrowest passage a vehicle keeping `safety` from obstacles can take: a tight
    /// corridor on each side, m.
    pub fn narrowest_passage(&self, safety: f64) -> f64 {
        2.0 * self.tight_half_width(safety)
    }

    /// How far from a vehicle sailing at `speed` an obstacle matters to a pilot that plans
    /// clearance corridors out to `max_range` and keeps apart: the corridors reach `max_range`
    /// plus their half-width, keeping apart as far as its horizon (the view it plans on need
    /// hold nothing farther).
    pub fn obstacle_reach(&self, max_range: f64, speed: f64) -> f64 {
        (max_range + self.corridor_half_width())
            .max(self.separation_limits(self.min_speed).obstacle_reach(speed))
    }

    /// What keeping apart needs, with `min_speed` the slowest speed it may command. The
    /// clearance margin is added to d_min as it is to D_min: it absorbs what the prediction
    /// cannot know (the others' next turns, the time between decisions).
    pub fn separation_limits(&self, min_speed: f64) -> SeparationLimits {
        SeparationLimits {
            spacing: self.vehicle_spacing + self.clearance_margin,
            min_speed,
            max_speed: self.max_speed,
            turning_radius: self.turning_radius,
            steerage_speed: self.steerage_speed,
            speed_rate: self.speed_rate,
            coast_drag: self.coast_drag,
            horizon_s: self.separation_horizon_s,
            clearance: self.corridor_half_width(),
            clear_ahead: self.follower_avoid_range,
            current: DVec2::ZERO,
        }
    }

    /// Checks every field.
    pub fn validate(self) -> Result<Self, BehaviorError> {
        shoal_planner::SectorPlanner::new(self.planner)?;
        let positive = [
            ("leader_speed", self.leader_speed),
            ("max_speed", self.max_speed),
            ("avoid_min_speed", self.avoid_min_speed),
            ("leader_avoid_range", self.leader_avoid_range),
            ("follower_avoid_range", self.follower_avoid_range),
            ("obstacle_safety", self.obstacle_safety),
            ("vehicle_spacing", self.vehicle_spacing),
            ("inline_safety", self.inline_safety),
            ("established_tolerance", self.established_tolerance),
            ("arrival_radius", self.arrival_radius),
            ("waypoint_radius", self.waypoint_radius),
            ("turning_radius", self.turning_radius),
            ("speed_rate", self.speed_rate),
            ("separation_horizon_s", self.separation_horizon_s),
            ("progress_window_s", self.progress_window_s),
            ("column_speed", self.column_speed),
            ("escape_budget_m", self.escape_budget_m),
            ("lost_link_s", self.lost_link_s),
            ("tight_speed", self.tight_speed),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0 && value <= MAX_PARAMETER) {
                return Err(BehaviorError::Parameter {
                    field,
                    value,
                    expected: "> 0 and at most 1e6",
                });
            }
        }
        let non_negative = [
            ("min_speed", self.min_speed),
            ("steerage_speed", self.steerage_speed),
            ("coast_drag", self.coast_drag),
            ("speed_gain", self.speed_gain),
            ("recover_after_s", self.recover_after_s),
            ("lookahead", self.lookahead),
            ("clearance_margin", self.clearance_margin),
            ("tight_margin", self.tight_margin),
            ("tight_detour_deg", self.tight_detour_deg),
            ("tight_stop_m", self.tight_stop_m),
            ("min_progress", self.min_progress),
            ("column_wait_s", self.column_wait_s),
        ];
        for (field, value) in non_negative {
            if !(value.is_finite() && (0.0..=MAX_PARAMETER).contains(&value)) {
                return Err(BehaviorError::Parameter {
                    field,
                    value,
                    expected: ">= 0 and at most 1e6",
                });
            }
        }
        if self.separation_horizon_s > MAX_SEPARATION_HORIZON_S {
            return Err(BehaviorError::Parameter {
                field: "separation_horizon_s",
                value: self.separation_horizon_s,
                expected: "at most 300 s (each predicted track is a step per 0.5 s)",
            });
        }
        if self.min_speed > self.max_speed {
            return Err(BehaviorError::Parameter {
                field: "min_speed",
                value: self.min_speed,
                expected: "no more than max_speed",
            });
        }
        if self.avoid_min_speed > self.max_speed {
            return Err(BehaviorError::Parameter {
                field: "avoid_min_speed",
                value: self.avoid_min_speed,
                expected: "no more than max_speed",
            });
        }
        if self.tight_speed > self.max_speed {
            return Err(BehaviorError::Parameter {
                field: "tight_speed",
                value: self.tight_speed,
                expected: "no more than max_speed",
            });
        }
        if self.column_speed > self.leader_speed {
            return Err(BehaviorError::Parameter {
                field: "column_speed",
                value: self.column_speed,
                expected: "no more than leader_speed",
            });
        }
        if self.leader_speed > self.max_speed {
            return Err(BehaviorError::Parameter {
                field: "leader_speed",
                value: self.leader_speed,
                expected: "no more than max_speed (followers must be able to catch up)",
            });
        }
        Ok(self)
    }

    /// Clamps a follower speed to [min_speed, max_speed] (min_speed when not finite).
    pub fn clamp_speed(&self, speed: f64) -> f64 {
        if speed.is_finite() {
            speed.clamp(self.min_speed, self.max_speed)
        } else {
            self.min_speed
        }
    }
}
