//! The scenario file as written: serde types mirroring the RON, with defaults for everything a
//! user may leave out. Angles here are in degrees (`*_deg`); validation turns them into radians.

use serde::{Deserialize, Serialize};

/// A point `(x, y)` in metres.
pub type RawPoint = (f64, f64);

/// The whole file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawScenario {
    /// Short name, used for the output folder.
    pub name: String,
    /// What the scenario stands for.
    #[serde(default)]
    pub description: String,
    /// Seed of every random draw in the run.
    #[serde(default)]
    pub seed: u64,
    /// The run ends at this simulated time, s.
    pub duration_s: f64,
    /// Update rates.
    #[serde(default)]
    pub rates: RawRates,
    /// The obstacles.
    #[serde(default)]
    pub world: RawWorld,
    /// The vehicles: exactly one leader (listed first or not), then followers in slot order.
    pub vehicles: Vec<RawVehicle>,
    /// The vehicle model every vehicle uses.
    #[serde(default)]
    pub model: RawModel,
    /// The original formation.
    #[serde(default)]
    pub formation: RawFormation,
    /// The formation for narrow water.
    #[serde(default = "RawFormation::default_narrow")]
    pub narrow_formation: RawFormation,
    /// The obstacle-avoidance goal of the leader, m.
    pub goal: RawPoint,
    /// The sonar.
    #[serde(default)]
    pub sonar: RawSonar,
    /// Clustering and memory of perceived hulls.
    #[serde(default)]
    pub perception: RawPerception,
    /// The behaviour parameters (Table 3-like).
    #[serde(default)]
    pub behavior: RawBehavior,
    /// The acoustic link.
    #[serde(default)]
    pub comms: RawComms,
    /// The ocean current.
    #[serde(default)]
    pub current: RawCurrent,
    /// A vehicle with no admissible heading (or stuck) for this long ends the run, s.
    #[serde(default = "default_trapped_after")]
    pub trapped_after_s: f64,
    /// Parameters of the baselines, by algorithm name (`apf: (k_rep: 3000.0)`): read by whoever
    /// builds the baseline pilots; the simulator itself does not look inside.
    #[serde(default)]
    pub baselines: std::collections::BTreeMap<String, ron::Value>,
}

fn default_trapped_after() -> f64 {
    30.0
}

/// Update rates, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawRates {
    /// Vehicle dynamics and autopilot.
    pub dynamics_hz: f64,
    /// Pilot decisions.
    pub decision_hz: f64,
    /// Sonar pings.
    pub sonar_hz: f64,
    /// Recorded frames (trajectory.csv rows).
    pub record_hz: f64,
}

impl Default for RawRates {
    fn default() -> Self {
        Self {
            dynamics_hz: 20.0,
            decision_hz: 2.0,
            sonar_hz: 2.0,
            record_hz: 2.0,
        }
    }
}

/// The obstacles: listed, generated, or both.
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawWorld {
    /// Obstacles given one by one.
    pub obstacles: Vec<RawObstacle>,
    /// A seeded random field of cylinders.
    pub field: Option<RawField>,
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub enum RawObstacle {
    /// A cylinder.
    Circle {
        /// Centre, m.
        center: RawPoint,
        /// Radius, m.
        radius: f64,
    },
    /// A cuboid, seen at depth as a rectangle.
    Rect {
        /// Centre, m.
        center: RawPoint,
        /// Side lengths along its own axes, m.
        size: RawPoint,
        /// Rotation from +x, degrees.
        #[serde(default)]
        rotation_deg: f64,
    },
    /// An irregular obstacle: a simple polygon (convex or not).
    Polygon {
        /// Vertices, m.
        vertices: Vec<RawPoint>,
    },
}

/// A seeded random field of cylinders in a box.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawField {
    /// How many cylinders.
    pub count: usize,
    /// Lower-left corner of the box, m.
    pub min: RawPoint,
    /// Upper-right corner of the box, m.
    pub max: RawPoint,
    /// Radius range `(min, max)`, m.
    pub radius: RawPoint,
    /// Keep this far from every vehicle's start and from the goal, m.
    #[serde(default = "default_keep_clear")]
    pub keep_clear: f64,
    /// Minimum gap between two cylinders, m.
    #[serde(default)]
    pub min_gap: f64,
    /// Seed of the field, independent of the run's seed (unless `seed_from_run`).
    #[serde(default)]
    pub seed: u64,
    /// Take the field's seed from the run's seed (`--seed`, a sweep's repetitions), so that one
    /// seed varies both the noise and the geometry; `seed` must then be left out.
    #[serde(default)]
    pub seed_from_run: bool,
}

fn default_keep_clear() -> f64 {
    30.0
}

/// A vehicle.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// Leader or follower.
    pub role: RawRole,
    /// Start `(x, y, heading_deg)`; a follower without one starts at its slot.
    #[serde(default)]
    pub start: Option<(f64, f64, f64)>,
}

/// A vehicle's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub enum RawRole {
    /// Plans the group's path and chooses the formation.
    Leader,
    /// Keeps its slot.
    Follower,
}

/// The vehicle model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize)]
pub enum RawModel {
    /// The 3-DOF Fossen-form REMUS 100 preset.
    #[default]
    Remus100,
    /// The fast kinematic model with REMUS-100-like limits.
    Kinematic,
}

/// A formation.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub enum RawFormation {
    /// No followers.
    Single,
    /// Two followers at (distance, +-angle_deg).
    Triangle {
        /// l, m.
        distance: f64,
        /// phi, degrees from the leader's heading.
        angle_deg: f64,
    },
    /// A column behind the leader.
    Inline {
        /// Spacing, m.
        spacing: f64,
        /// Followers in the column.
        followers: usize,
    },
    /// The five-vehicle wedge (paper Fig. 19 as we read it).
    FiveVehicle,
    /// Any shape: (l_i m, phi_i degrees) per follower.
    Slots(Vec<(f64, f64)>),
}

impl Default for RawFormation {
    fn default() -> Self {
        Self::Triangle {
            distance: 20.0,
            angle_deg: 150.0,
        }
    }
}

impl RawFormation {
    fn default_narrow() -> Self {
        Self::Inline {
            spacing: 15.0,
            followers: 2,
        }
    }
}

/// The sonar.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawSonar {
    /// Horizontal opening, degrees.
    pub opening_deg: f64,
    /// D1, m.
    pub range: f64,
    /// N sectors.
    pub sectors: usize,
    /// Beams per sector.
    pub beams_per_sector: usize,
    /// Range noise standard deviation, m.
    pub range_sigma: f64,
    /// Probability that a return is lost.
    pub dropout_probability: f64,
    /// Probability of a false return per beam.
    pub clutter_probability: f64,
}

impl Default for RawSonar {
    fn default() -> Self {
        Self {
            opening_deg: 130.0,
            range: 60.0,
            sectors: 64,
            beams_per_sector: 3,
            range_sigma: 0.0,
            dropout_probability: 0.0,
            clutter_probability: 0.0,
        }
    }
}

/// Clustering and memory.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawPerception {
    /// Fixed link distance between consecutive returns, m.
    pub link_distance: f64,
    /// Shallowest beam-to-surface angle still linked, degrees.
    pub min_incidence_deg: f64,
    /// How long unseen hulls are remembered, s.
    pub memory_s: f64,
    /// Fresh hulls this close to remembered ones are merged, m.
    pub merge_distance: f64,
}

impl Default for RawPerception {
    fn default() -> Self {
        Self {
            link_distance: 3.0,
            min_incidence_deg: 15.0,
            memory_s: 30.0,
            merge_distance: 1.0,
        }
    }
}

/// How the planner normalises its goal and risk terms (`shoal_planner::Normalization`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize)]
pub enum RawNormalization {
    /// By their sums over the sectors, as the paper writes it.
    Sum,
    /// By their largest possible values (180 and 1): the default.
    #[default]
    Max,
}

/// The behaviour parameters; see `shoal_behavior::BehaviorParams` for each one's meaning.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
#[allow(missing_docs)]
pub struct RawBehavior {
    pub alpha: f64,
    pub beta: f64,
    pub normalization: RawNormalization,
    pub risk_distance: f64,
    pub leader_speed: f64,
    pub min_speed: f64,
    pub avoid_min_speed: f64,
    pub max_speed: f64,
    pub speed_gain: f64,
    pub leader_avoid_range: f64,
    pub follower_avoid_range: f64,
    pub obstacle_safety: f64,
    pub clearance_margin: f64,
    pub vehicle_spacing: f64,
    pub inline_safety: f64,
    pub recover_after_s: f64,
    pub lookahead: f64,
    pub established_tolerance: f64,
    pub arrival_radius: f64,
    pub waypoint_radius: f64,
    pub turning_radius: f64,
    pub speed_rate: f64,
    pub separation_horizon_s: f64,
    /// Formation deviation below which the formation counts as recovered, m (7.5 in the paper).
    pub recovery_threshold: f64,
    pub tight_margin: f64,
    pub tight_detour_deg: f64,
    pub tight_stop_m: f64,
    pub tight_speed: f64,
    pub progress_window_s: f64,
    pub min_progress: f64,
    pub escape_budget_m: f64,
    pub column_wait_s: f64,
    pub column_speed: f64,
}

impl Default for RawBehavior {
    fn default() -> Self {
        let d = shoal_behavior::BehaviorParams::default();
        Self {
            alpha: d.planner.alpha,
            beta: d.planner.beta,
            normalization: match d.planner.normalization {
                shoal_behavior::planner::Normalization::Sum => RawNormalization::Sum,
                shoal_behavior::planner::Normalization::Max => RawNormalization::Max,
            },
            risk_distance: d.planner.risk_distance,
            leader_speed: d.leader_speed,
            min_speed: d.min_speed,
            avoid_min_speed: d.avoid_min_speed,
            max_speed: d.max_speed,
            speed_gain: d.speed_gain,
            leader_avoid_range: d.leader_avoid_range,
            follower_avoid_range: d.follower_avoid_range,
            obstacle_safety: d.obstacle_safety,
            clearance_margin: d.clearance_margin,
            vehicle_spacing: d.vehicle_spacing,
            inline_safety: d.inline_safety,
            recover_after_s: d.recover_after_s,
            lookahead: d.lookahead,
            established_tolerance: d.established_tolerance,
            arrival_radius: d.arrival_radius,
            waypoint_radius: d.waypoint_radius,
            turning_radius: d.turning_radius,
            speed_rate: d.speed_rate,
            separation_horizon_s: d.separation_horizon_s,
            recovery_threshold: 7.5,
            tight_margin: d.tight_margin,
            tight_detour_deg: d.tight_detour_deg,
            tight_stop_m: d.tight_stop_m,
            tight_speed: d.tight_speed,
            progress_window_s: d.progress_window_s,
            min_progress: d.min_progress,
            escape_budget_m: d.escape_budget_m,
            column_wait_s: d.column_wait_s,
            column_speed: d.column_speed,
        }
    }
}

/// The acoustic link.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RawComms {
    /// Each vehicle sends at most this often, Hz.
    pub rate_hz: f64,
    /// Delay from sending to delivery, s.
    pub latency_s: f64,
    /// Probability that a message is lost (per recipient).
    pub loss_probability: f64,
    /// Messages do not reach farther than this, m (none: unlimited).
    pub range_m: Option<f64>,
}

impl Default for RawComms {
    fn default() -> Self {
        Self {
            rate_hz: 1.0,
            latency_s: 0.2,
            loss_probability: 0.0,
            range_m: None,
        }
    }
}

/// The ocean current.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize)]
pub enum RawCurrent {
    /// Still water.
    #[default]
    None,
    /// A constant current.
    Constant {
        /// Speed, m/s.
        speed: f64,
        /// Direction it flows toward, degrees from +x.
        direction_deg: f64,
    },
    /// A current varying as a bounded first-order Gauss-Markov process around its mean (Fossen).
    GaussMarkov {
        /// Mean speed, m/s.
        speed: f64,
        /// Mean direction it flows toward, degrees.
        direction_deg: f64,
        /// Slowest speed, m/s.
        speed_min: f64,
        /// Fastest speed, m/s.
        speed_max: f64,
        /// Correlation time of the variation, s (typical 100).
        time_constant_s: f64,
        /// Noise intensity of the speed, (m/s)/sqrt(s) (typical 0.01).
        speed_sigma: f64,
        /// Noise intensity of the direction, deg/sqrt(s) (typical 0.5).
        direction_sigma_deg: f64,
        /// Largest deviation of the direction from its mean, degrees (typical 30).
        direction_max_deviation_deg: f64,
    },
}
