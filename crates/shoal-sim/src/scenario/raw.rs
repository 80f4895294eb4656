//! The scenario file as written: serde types mirroring the RON, with defaults for everything a
//! user may leave out. Angles here are in degrees (`*_deg`); validation turns them into radians.

use schemars::JsonSchema;
use serde::{Deserialize, Deserializer, Serialize};

/// A count: a whole number, so that `sectors: 64.5` says so instead of a parser's
/// "expected comma" (and `-3` that it must not be negative).
fn whole<'de, D: Deserializer<'de>>(deserializer: D) -> Result<usize, D::Error> {
    use serde::de::Error;
    #[derive(Deserialize)]
    #[serde(untagged)]
    enum Number {
        Whole(u64),
        Other(f64),
    }
    match Number::deserialize(deserializer)? {
        Number::Whole(n) => usize::try_from(n)
            .map_err(|_| D::Error::custom(format!("{n} is too large for a count"))),
        Number::Other(x) if x < 0.0 => Err(D::Error::custom(format!(
            "expected a whole number >= 0, got {x}"
        ))),
        Number::Other(x) => Err(D::Error::custom(format!(
            "expected a whole number, got {x}"
        ))),
    }
}

/// A point `(x, y)` in metres.
pub type RawPoint = (f64, f64);

/// The whole file.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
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
    /// What each vehicle's navigation tells its pilot of its own pose (the true pose by
    /// default). Left out of the canonical text while perfect, so scenarios without it keep
    /// their hash.
    #[serde(default, skip_serializing_if = "RawNavigation::is_perfect")]
    pub navigation: RawNavigation,
    /// The ocean current.
    #[serde(default)]
    pub current: RawCurrent,
    /// A vehicle with no admissible heading (or stuck) for this long ends the run, s. Longer
    /// than a vehicle needs to turn round at its minimum speed (the REMUS 100: about 240 s), so
    /// that a vehicle still turning out of a pocket is not counted as stuck.
    #[serde(default = "default_trapped_after")]
    pub trapped_after_s: f64,
    /// Parameters of the baselines, by algorithm name (`apf: (k_rep: 3000.0)`): read by whoever
    /// builds the baseline pilots; the simulator itself does not look inside.
    #[serde(default)]
    #[schemars(with = "std::collections::BTreeMap<String, serde_json::Value>")]
    pub baselines: std::collections::BTreeMap<String, ron::Value>,
    /// What goes wrong during the run, and when (none by default): vehicles lost, actuators
    /// failing, sonar or link blackouts. Left out of the canonical text when empty, so
    /// scenarios without faults keep their hash.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<RawFault>,
}

/// One scheduled fault. A vehicle is named by its id, as `trajectory.csv` names it: 0 is the
/// leader, the followers are 1, 2, ... in the order `vehicles` lists them.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub enum RawFault {
    /// The vehicle is lost at `at_s`: it decides, sends and drives no more. The others learn it
    /// only from its silence.
    VehicleLost {
        /// Which vehicle, by id.
        #[serde(deserialize_with = "whole")]
        vehicle: usize,
        /// When, s.
        at_s: f64,
        /// What becomes of it.
        #[serde(default)]
        how: RawLoss,
    },
    /// From `at_s` on, the rudder stays at `angle_deg` whatever the autopilot commands (the
    /// model still limits it to its own maximum, 15 degrees for the REMUS 100).
    RudderStuck {
        /// Which vehicle, by id.
        #[serde(deserialize_with = "whole")]
        vehicle: usize,
        /// When, s.
        at_s: f64,
        /// The angle it sticks at, degrees; positive turns the bow to port.
        angle_deg: f64,
    },
    /// From `at_s` on, the propeller stops: the vehicle coasts to rest and drifts.
    ThrustLost {
        /// Which vehicle, by id.
        #[serde(deserialize_with = "whole")]
        vehicle: usize,
        /// When, s.
        at_s: f64,
    },
    /// From `from_s` to `to_s` the sonar of `vehicle` (of every vehicle when `None`) returns
    /// nothing, and the pilot knows it is blind; the hulls it remembers are kept as they were (a
    /// blind ping cannot show them gone) and nothing new is learnt. The proposed method halts
    /// until it sees again.
    SonarBlackout {
        /// Which vehicle, by id; `None`: all.
        #[serde(default)]
        vehicle: Option<usize>,
        /// Start, s.
        from_s: f64,
        /// End, s.
        to_s: f64,
    },
    /// From `from_s` to `to_s` nothing `vehicle` sends or is sent arrives (every vehicle's link
    /// when `None`).
    CommsBlackout {
        /// Which vehicle, by id; `None`: all.
        #[serde(default)]
        vehicle: Option<usize>,
        /// Start, s.
        from_s: f64,
        /// End, s.
        to_s: f64,
    },
}

/// What becomes of a lost vehicle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
pub enum RawLoss {
    /// Its propeller and rudder come to rest: it coasts to a stop (a few metres) and stays in
    /// the water, where the others' sonars still see it and it can still be run into.
    #[default]
    Stops,
    /// It leaves the water at once (surfaced, recovered): nobody senses or touches it again,
    /// and its recorded pose stays where it left.
    Disappears,
}

/// `raw` with every number of its untyped values (`baselines`) in one form per value: a float
/// as an `f64`, a whole number as a `u64` (or an `i64` below 0). RON reads a float as an `f32`
/// when that holds it exactly, and writes an `f32` by its shortest `f32` digits, which may read
/// back as another `f64` (18446744073709551616 was written `1.8446744e19`, read back as
/// 18446744000000000000); and it reads a whole number into the smallest type that holds it,
/// so `-0` was an `i8` and read back from its text `0` a `u8`. In this form the canonical text
/// reads back to the same values.
pub fn with_wide_numbers(mut raw: RawScenario) -> RawScenario {
    fn widen(value: &mut ron::Value) {
        use ron::value::{F64, Number};
        let whole = |n: i64| u64::try_from(n).map_or(Number::I64(n), Number::U64);
        match value {
            ron::Value::Number(n) => {
                *n = match *n {
                    Number::F32(x) => Number::F64(F64::new(f64::from(x.get()))),
                    Number::I8(v) => whole(i64::from(v)),
                    Number::I16(v) => whole(i64::from(v)),
                    Number::I32(v) => whole(i64::from(v)),
                    Number::I64(v) => whole(v),
                    Number::U8(v) => Number::U64(u64::from(v)),
                    Number::U16(v) => Number::U64(u64::from(v)),
                    Number::U32(v) => Number::U64(u64::from(v)),
                    other => other,
                };
            }
            ron::Value::Map(map) => {
                *map = std::mem::take(map)
                    .into_iter()
                    .map(|(mut k, mut v)| {
                        widen(&mut k);
                        widen(&mut v);
                        (k, v)
                    })
                    .collect();
            }
            ron::Value::Seq(items) => items.iter_mut().for_each(widen),
            ron::Value::Option(Some(inner)) => widen(inner),
            _ => {}
        }
    }
    raw.baselines.values_mut().for_each(widen);
    raw
}

fn default_trapped_after() -> f64 {
    300.0
}

/// Update rates, Hz.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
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
#[derive(Debug, Clone, Default, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RawWorld {
    /// Obstacles given one by one.
    pub obstacles: Vec<RawObstacle>,
    /// A seeded random field of cylinders.
    pub field: Option<RawField>,
    /// A seeded procedural world (a channel, clutter, a mixed field): see `docs/generators.md`.
    /// Left out of the canonical text when `None`, so scenarios without one keep their hash.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub generator: Option<RawGenerator>,
}

/// One obstacle.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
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
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawField {
    /// How many cylinders.
    #[serde(deserialize_with = "whole")]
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

/// Where and which way a vehicle starts, written `(x: 0.0, y: 0.0, heading_deg: 90.0)`; the
/// three numbers alone, `(0.0, 0.0, 90.0)`, in that order, are read the same.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct RawStart {
    /// x, m.
    pub x: f64,
    /// y, m.
    pub y: f64,
    /// Heading, degrees counter-clockwise from +x.
    pub heading_deg: f64,
}

/// [`RawStart`] as its named form reads.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NamedStart {
    x: f64,
    y: f64,
    heading_deg: f64,
}

impl<'de> Deserialize<'de> for RawStart {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(NamedOrNumbers {
            form: "(x: .., y: .., heading_deg: ..)",
            numbers: |[x, y, heading_deg]: [f64; 3]| RawStart { x, y, heading_deg },
            named: |n: NamedStart| RawStart {
                x: n.x,
                y: n.y,
                heading_deg: n.heading_deg,
            },
        })
    }
}

/// One follower's slot of a `Slots` formation, written `(distance: 20.0, angle_deg: 150.0)`:
/// the paper's l_i, m, and phi_i, degrees from the leader's heading (positive to port); the two
/// numbers alone, `(20.0, 150.0)`, in that order, are read the same.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, JsonSchema)]
pub struct RawSlot {
    /// l_i, m.
    pub distance: f64,
    /// phi_i, degrees from the leader's heading (positive to port).
    pub angle_deg: f64,
}

/// [`RawSlot`] as its named form reads.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct NamedSlot {
    distance: f64,
    angle_deg: f64,
}

impl<'de> Deserialize<'de> for RawSlot {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_any(NamedOrNumbers {
            form: "(distance: .., angle_deg: ..)",
            numbers: |[distance, angle_deg]: [f64; 2]| RawSlot {
                distance,
                angle_deg,
            },
            named: |n: NamedSlot| RawSlot {
                distance: n.distance,
                angle_deg: n.angle_deg,
            },
        })
    }
}

/// Reads a value written with its fields named (as `Named` reads them) or as its `N` numbers in
/// order; `form` is the named form, for the error messages.
struct NamedOrNumbers<T, Named, const N: usize> {
    form: &'static str,
    numbers: fn([f64; N]) -> T,
    named: fn(Named) -> T,
}

impl<'de, T, Named: Deserialize<'de>, const N: usize> serde::de::Visitor<'de>
    for NamedOrNumbers<T, Named, N>
{
    type Value = T;

    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} or its {N} numbers in that order", self.form)
    }

    fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<T, A::Error> {
        use serde::de::Error;
        let mut numbers = [0.0; N];
        for (i, n) in numbers.iter_mut().enumerate() {
            *n = seq
                .next_element()?
                .ok_or_else(|| A::Error::invalid_length(i, &self))?;
        }
        if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
            return Err(A::Error::invalid_length(N + 1, &self));
        }
        Ok((self.numbers)(numbers))
    }

    fn visit_map<A: serde::de::MapAccess<'de>>(self, map: A) -> Result<T, A::Error> {
        Named::deserialize(serde::de::value::MapAccessDeserializer::new(map)).map(self.named)
    }
}

/// A vehicle.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawVehicle {
    /// Leader or follower.
    pub role: RawRole,
    /// Start `(x: .., y: .., heading_deg: ..)`; a follower without one starts at its slot.
    #[serde(default)]
    pub start: Option<RawStart>,
    /// This vehicle's navigation, in place of the scenario's `navigation`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub navigation: Option<RawNavigation>,
    /// This vehicle's sonar, in place of the scenario's `sonar` (a whole section: fields left
    /// out take the section's defaults, not the scenario's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sonar: Option<RawSonar>,
    /// This vehicle's modem, where it differs from the scenario's `comms` (fields left out take
    /// the scenario's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub comms: Option<RawModem>,
}

/// One vehicle's modem: how often it sends, how much it loses, how far it reaches. A message
/// between two vehicles is as likely to be lost as the poorer of their two modems makes it and
/// reaches no farther than the shorter-ranged one. Latency, jitter and bursts belong to the
/// water between them and stay the scenario's (`comms`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawModem {
    /// It sends at most this often, Hz (left out: `comms.rate_hz`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rate_hz: Option<f64>,
    /// Probability that a message to or from it is lost, per recipient (left out:
    /// `comms.loss_probability`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loss_probability: Option<f64>,
    /// Messages to or from it reach no farther than this, m (left out: `comms.range_m`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_m: Option<f64>,
}

/// A vehicle's navigation: the pose its pilot is given is the true one plus an error made of a
/// drift (a random walk of the position, as dead reckoning between fixes accumulates), a fresh
/// noise on every fix, and a compass error. The sonar's returns are placed from the believed
/// pose, so what the vehicle maps moves with its error; the simulator's checks use the truth.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RawNavigation {
    /// Noise of each position fix, m (one standard deviation along each axis).
    pub position_sigma_m: f64,
    /// Drift of the position estimate, m/sqrt(s): a random walk whose spread grows with the
    /// square root of time (0.25 is about 7.5 m after 15 minutes).
    pub drift_m_per_sqrt_s: f64,
    /// Noise of each heading fix, degrees (one standard deviation).
    pub heading_sigma_deg: f64,
    /// A constant compass error, degrees (the believed heading minus the true one).
    pub heading_bias_deg: f64,
}

impl Default for RawNavigation {
    fn default() -> Self {
        Self {
            position_sigma_m: 0.0,
            drift_m_per_sqrt_s: 0.0,
            heading_sigma_deg: 0.0,
            heading_bias_deg: 0.0,
        }
    }
}

impl RawNavigation {
    /// Whether it tells the true pose.
    pub fn is_perfect(&self) -> bool {
        *self == Self::default()
    }
}

/// A vehicle's role.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
pub enum RawRole {
    /// Plans the group's path and chooses the formation.
    Leader,
    /// Keeps its slot.
    Follower,
}

/// The vehicle model.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize, JsonSchema)]
pub enum RawModel {
    /// The 3-DOF Fossen-form REMUS 100 preset.
    #[default]
    Remus100,
    /// The fast kinematic model with REMUS-100-like limits.
    Kinematic,
}

/// A formation.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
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
        #[serde(deserialize_with = "whole")]
        followers: usize,
    },
    /// The five-vehicle wedge (paper Fig. 19 as we read it).
    FiveVehicle,
    /// Any shape: `(distance: l_i, angle_deg: phi_i)` per follower.
    Slots(Vec<RawSlot>),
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
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RawSonar {
    /// Horizontal opening, degrees.
    pub opening_deg: f64,
    /// D1, m.
    pub range: f64,
    /// N sectors.
    #[serde(deserialize_with = "whole")]
    pub sectors: usize,
    /// Beams per sector.
    #[serde(deserialize_with = "whole")]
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
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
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
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Deserialize, Serialize, JsonSchema)]
pub enum RawNormalization {
    /// By their sums over the sectors, as the paper writes it.
    Sum,
    /// By their largest possible values (180 and 1): the default.
    #[default]
    Max,
}

/// The behaviour parameters (the paper's Table 3 and the project's own; the reasons for each
/// default are in `docs/algorithm.md` and `shoal_behavior::BehaviorParams`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields, default)]
pub struct RawBehavior {
    /// alpha: weight of the goal term in the sector score (paper §1).
    pub alpha: f64,
    /// beta: weight of the risk term in the sector score (paper §1).
    pub beta: f64,
    /// How the goal and risk terms are normalised.
    pub normalization: RawNormalization,
    /// Ds: ranges below this count as risk in the sector score, m.
    pub risk_distance: f64,
    /// V_l: the leader's constant speed, m/s (1.5 in the paper).
    pub leader_speed: f64,
    /// Slowest a follower is commanded while underway, m/s (never astern).
    pub min_speed: f64,
    /// Slowest a follower is commanded while avoiding an obstacle, m/s: turning away takes way on.
    pub avoid_min_speed: f64,
    /// Fastest a follower is commanded, m/s (the REMUS 100's top speed is 2.5).
    pub max_speed: f64,
    /// epsilon: speed gain on the distance to the target, 1/s.
    pub speed_gain: f64,
    /// The leader avoids when the range along its goal heading is below this, m.
    pub leader_avoid_range: f64,
    /// A follower avoids when the range along its target (or current) heading is below this, m.
    pub follower_avoid_range: f64,
    /// D_min: the vehicle-to-obstacle safety distance, m.
    pub obstacle_safety: f64,
    /// Added to D_min for the half-width of every vehicle's clearance corridor, m.
    pub clearance_margin: f64,
    /// d_min: the minimum distance between vehicles, m.
    pub vehicle_spacing: f64,
    /// The leader's safety distance in the inline formation, m (10 in the paper).
    pub inline_safety: f64,
    /// T_recover: the fan must be clear this long before the leader restores the original formation, s (40 in the paper).
    pub recover_after_s: f64,
    /// Followers aim this far ahead of their virtual target along the leader's heading, m.
    pub lookahead: f64,
    /// A new formation counts as established for a follower within this distance of its slot, m.
    pub established_tolerance: f64,
    /// The goal (or the slot at the goal) is reached within this distance, m.
    pub arrival_radius: f64,
    /// Following: a point of the leader's track is passed within this distance, m.
    pub waypoint_radius: f64,
    /// The radius of the vehicle's tightest turn as its pilot predicts it, m (the REMUS 100 turns on about 20 m at full rudder).
    pub turning_radius: f64,
    /// Below this speed the predicted turning circle widens as `steerage_speed / speed`, m/s.
    pub steerage_speed: f64,
    /// How fast the pilot predicts the vehicle changes speed, m/s².
    pub speed_rate: f64,
    /// A vehicle with its thrust cut is predicted to slow by at most `coast_drag · speed²`, 1/m.
    pub coast_drag: f64,
    /// How far ahead keeping apart predicts the tracks, s.
    pub separation_horizon_s: f64,
    /// Formation deviation below which the formation counts as recovered, m (7.5 in the paper).
    pub recovery_threshold: f64,
    /// Margin kept beyond the safety distance in tight water, m; the narrowest passage is 2 (safety + `tight_margin`).
    pub tight_margin: f64,
    /// A tight-water heading is taken when it is nearer the goal heading than the full corridor's best by more than this, degrees.
    pub tight_detour_deg: f64,
    /// In tight water a heading needs this much free travel beyond the safety distance, m.
    pub tight_stop_m: f64,
    /// Speed in tight water, m/s.
    pub tight_speed: f64,
    /// The leader has made no progress when its distance to the goal has not come down by `min_progress` in this long, s.
    pub progress_window_s: f64,
    /// Progress that counts within `progress_window_s`, m.
    pub min_progress: f64,
    /// Escaping a local minimum along a boundary, the leader travels at most this far on each side, m.
    pub escape_budget_m: f64,
    /// The leader slows down before a narrow passage until the column has formed, for at most this long, s.
    pub column_wait_s: f64,
    /// The leader's speed while the column forms, m/s.
    pub column_speed: f64,
    /// A vehicle not heard from for this long is presumed lost, s: a follower whose leader falls
    /// silent goes on alone toward the mission's goal, or takes the lead if it has the lowest id
    /// of the followers it still hears.
    pub lost_link_s: f64,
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
            steerage_speed: d.steerage_speed,
            speed_rate: d.speed_rate,
            coast_drag: d.coast_drag,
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
            lost_link_s: d.lost_link_s,
        }
    }
}

/// The acoustic link.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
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
    /// Largest extra delay of a message beyond `latency_s`, s: each transmission is late by a
    /// uniform draw up to this, and never arrives before the one sent before it (the link
    /// stays first in, first out). Left out of the canonical text at 0.
    #[serde(skip_serializing_if = "is_zero")]
    #[schemars(extend("default" = 0.0))]
    pub jitter_s: f64,
    /// Losses come in bursts of this many messages on average, per sender and recipient (a
    /// two-state Gilbert-Elliott channel whose long-run loss is `loss_probability`; at least 1
    /// and `p / (1 - p)`); `None`: each message is lost on its own. Left out of the canonical
    /// text when `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub burst_length: Option<f64>,
}

/// Whether a number is zero (a field left out of the canonical text at its default).
fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

impl Default for RawComms {
    fn default() -> Self {
        Self {
            rate_hz: 1.0,
            latency_s: 0.2,
            loss_probability: 0.0,
            range_m: None,
            jitter_s: 0.0,
            burst_length: None,
        }
    }
}

/// The ocean current.
#[derive(Debug, Clone, Copy, Default, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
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

/// A seeded procedural world, one family per variant; every field is in `docs/generators.md`
/// with its unit, default and range. Each draws from its own `seed`, or from the run's seed
/// when `seed_from_run` is `true` (then `seed` must be left out).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub enum RawGenerator {
    /// A winding channel of sections from the leader's start toward the goal, with land beyond
    /// its walls, so the channel is the only way through.
    Channel {
        /// Seed of the channel, independent of the run's seed (unless `seed_from_run`).
        #[serde(default)]
        seed: u64,
        /// Take the seed from the run's seed (`--seed`, a sweep's repetitions).
        #[serde(default)]
        seed_from_run: bool,
        /// How many sections, 1-64.
        #[serde(default = "defaults::channel_sections")]
        #[serde(deserialize_with = "whole")]
        sections: usize,
        /// Shortest section, m.
        #[serde(default = "defaults::channel_length_min_m")]
        length_min_m: f64,
        /// Longest section, m.
        #[serde(default = "defaults::channel_length_max_m")]
        length_max_m: f64,
        /// Narrowest width, m (at least twice the clearance).
        #[serde(default = "defaults::channel_width_min_m")]
        width_min_m: f64,
        /// Widest width, m.
        #[serde(default = "defaults::channel_width_max_m")]
        width_max_m: f64,
        /// Largest bend at a section's start, degrees (at most 30).
        #[serde(default = "defaults::channel_max_bend_deg")]
        max_bend_deg: f64,
        /// Largest angle between a section and the line from the leader's start to the goal,
        /// degrees (at most 60).
        #[serde(default = "defaults::channel_max_heading_deg")]
        max_heading_deg: f64,
        /// Probability that a section starts with a new width (an abrupt step).
        #[serde(default = "defaults::channel_step_probability")]
        step_probability: f64,
        /// Probability that a section's width changes linearly to a new width along it.
        #[serde(default = "defaults::channel_taper_probability")]
        taper_probability: f64,
        /// Open water from the leader's start to the mouth, m.
        #[serde(default = "defaults::channel_approach_m")]
        approach_m: f64,
        /// Least open water from the exit to the goal, along the line to the goal, m.
        #[serde(default = "defaults::channel_departure_min_m")]
        departure_min_m: f64,
        /// How far the land reaches beyond the channel's outermost wall on either side, m.
        #[serde(default = "defaults::channel_coast_m")]
        coast_m: f64,
        /// The land keeps this far from every vehicle's start and from the goal, m.
        #[serde(default = "defaults::keep_clear_m")]
        keep_clear_m: f64,
        /// Radius of the disc that must fit everywhere along the centre line, m (default:
        /// `behavior.inline_safety` + the hull's bounding radius + 0.5 m).
        #[serde(default)]
        clearance_m: Option<f64>,
        /// A constant current drawn from the same seed (the scenario's `current` must then be
        /// `None`).
        #[serde(default)]
        current: Option<RawGeneratedCurrent>,
    },
    /// Cylinders and rotated rectangles scattered in a box, sparse or dense.
    Clutter {
        /// Seed of the clutter, independent of the run's seed (unless `seed_from_run`).
        #[serde(default)]
        seed: u64,
        /// Take the seed from the run's seed (`--seed`, a sweep's repetitions).
        #[serde(default)]
        seed_from_run: bool,
        /// Lower-left corner of the box the obstacles' centres lie in, m.
        box_min_m: RawPoint,
        /// Upper-right corner of the box, m.
        box_max_m: RawPoint,
        /// How many obstacles (give this or `density_per_km2`).
        #[serde(default)]
        #[serde(deserialize_with = "whole")]
        count: usize,
        /// How many obstacles per square kilometre of the box (give this or `count`).
        #[serde(default)]
        density_per_km2: f64,
        /// Smallest cylinder radius, m.
        #[serde(default = "defaults::clutter_radius_min_m")]
        radius_min_m: f64,
        /// Largest cylinder radius, m.
        #[serde(default = "defaults::clutter_radius_max_m")]
        radius_max_m: f64,
        /// Share of the obstacles that are rectangles (the rest are cylinders).
        #[serde(default = "defaults::clutter_rect_fraction")]
        rect_fraction: f64,
        /// Shortest rectangle side, m.
        #[serde(default = "defaults::clutter_rect_side_min_m")]
        rect_side_min_m: f64,
        /// Longest rectangle side, m.
        #[serde(default = "defaults::clutter_rect_side_max_m")]
        rect_side_max_m: f64,
        /// Least gap between two obstacles' bounding circles, m.
        #[serde(default)]
        min_gap_m: f64,
        /// Obstacles keep this far from every vehicle's start and from the goal, m.
        #[serde(default = "defaults::keep_clear_m")]
        keep_clear_m: f64,
        /// Radius of the disc that must be able to travel from every start to the goal, m
        /// (default: `behavior.inline_safety` + the hull's bounding radius + 0.5 m).
        #[serde(default)]
        clearance_m: Option<f64>,
        /// The disc's way never turns tighter than this, m, so a vehicle that cannot turn on
        /// the spot can take it (default: `behavior.turning_radius`; 0: any chain of cells).
        #[serde(default)]
        turn_radius_m: Option<f64>,
    },
    /// Cylinders, rotated rectangles and irregular rocks (convex and concave), as in the
    /// paper's complex scenes.
    Mixed {
        /// Seed of the field, independent of the run's seed (unless `seed_from_run`).
        #[serde(default)]
        seed: u64,
        /// Take the seed from the run's seed (`--seed`, a sweep's repetitions).
        #[serde(default)]
        seed_from_run: bool,
        /// Lower-left corner of the box the obstacles' centres lie in, m.
        box_min_m: RawPoint,
        /// Upper-right corner of the box, m.
        box_max_m: RawPoint,
        /// How many obstacles (give this or `density_per_km2`).
        #[serde(default)]
        #[serde(deserialize_with = "whole")]
        count: usize,
        /// How many obstacles per square kilometre of the box (give this or `count`).
        #[serde(default)]
        density_per_km2: f64,
        /// Smallest cylinder radius, m.
        #[serde(default = "defaults::mixed_radius_min_m")]
        radius_min_m: f64,
        /// Largest cylinder radius, m.
        #[serde(default = "defaults::mixed_radius_max_m")]
        radius_max_m: f64,
        /// Share of the obstacles that are rectangles.
        #[serde(default = "defaults::mixed_rect_fraction")]
        rect_fraction: f64,
        /// Shortest rectangle side, m.
        #[serde(default = "defaults::mixed_rect_side_min_m")]
        rect_side_min_m: f64,
        /// Longest rectangle side, m.
        #[serde(default = "defaults::mixed_rect_side_max_m")]
        rect_side_max_m: f64,
        /// Share of the obstacles that are rocks (the rest, after rectangles, are cylinders).
        #[serde(default = "defaults::mixed_rock_fraction")]
        rock_fraction: f64,
        /// Smallest rock radius (its vertices' farthest distance from its centre), m.
        #[serde(default = "defaults::mixed_rock_radius_min_m")]
        rock_radius_min_m: f64,
        /// Largest rock radius, m.
        #[serde(default = "defaults::mixed_rock_radius_max_m")]
        rock_radius_max_m: f64,
        /// Fewest vertices of a rock, 5-32.
        #[serde(default = "defaults::mixed_rock_vertices_min")]
        #[serde(deserialize_with = "whole")]
        rock_vertices_min: usize,
        /// Most vertices of a rock, 5-32.
        #[serde(default = "defaults::mixed_rock_vertices_max")]
        #[serde(deserialize_with = "whole")]
        rock_vertices_max: usize,
        /// Share of the rocks that are concave (notched); the others are convex.
        #[serde(default = "defaults::mixed_rock_concave_fraction")]
        rock_concave_fraction: f64,
        /// How deep a concave rock's notches reach, as a share of the way to its centre
        /// (0 < depth <= 0.9).
        #[serde(default = "defaults::mixed_rock_depth")]
        rock_depth: f64,
        /// Least gap between two obstacles' bounding circles, m.
        #[serde(default)]
        min_gap_m: f64,
        /// Obstacles keep this far from every vehicle's start and from the goal, m.
        #[serde(default = "defaults::keep_clear_m")]
        keep_clear_m: f64,
        /// Radius of the disc that must be able to travel from every start to the goal, m
        /// (default: `behavior.inline_safety` + the hull's bounding radius + 0.5 m).
        #[serde(default)]
        clearance_m: Option<f64>,
        /// The disc's way never turns tighter than this, m, so a vehicle that cannot turn on
        /// the spot can take it (default: `behavior.turning_radius`; 0: any chain of cells).
        #[serde(default)]
        turn_radius_m: Option<f64>,
    },
}

/// A constant current a generator draws: a speed uniform in `[0, max_speed_mps]` and a
/// direction uniform over the circle.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RawGeneratedCurrent {
    /// Fastest speed drawn, m/s.
    pub max_speed_mps: f64,
}

/// The generators' defaults, one function per field (serde names them by path).
mod defaults {
    pub(super) fn keep_clear_m() -> f64 {
        30.0
    }
    pub(super) fn channel_sections() -> usize {
        6
    }
    pub(super) fn channel_length_min_m() -> f64 {
        80.0
    }
    pub(super) fn channel_length_max_m() -> f64 {
        160.0
    }
    pub(super) fn channel_width_min_m() -> f64 {
        25.0
    }
    pub(super) fn channel_width_max_m() -> f64 {
        60.0
    }
    pub(super) fn channel_max_bend_deg() -> f64 {
        20.0
    }
    pub(super) fn channel_max_heading_deg() -> f64 {
        40.0
    }
    pub(super) fn channel_step_probability() -> f64 {
        0.35
    }
    pub(super) fn channel_taper_probability() -> f64 {
        0.35
    }
    pub(super) fn channel_approach_m() -> f64 {
        150.0
    }
    pub(super) fn channel_departure_min_m() -> f64 {
        150.0
    }
    pub(super) fn channel_coast_m() -> f64 {
        400.0
    }
    pub(super) fn clutter_radius_min_m() -> f64 {
        1.0
    }
    pub(super) fn clutter_radius_max_m() -> f64 {
        3.0
    }
    pub(super) fn clutter_rect_fraction() -> f64 {
        0.3
    }
    pub(super) fn clutter_rect_side_min_m() -> f64 {
        2.0
    }
    pub(super) fn clutter_rect_side_max_m() -> f64 {
        6.0
    }
    pub(super) fn mixed_radius_min_m() -> f64 {
        4.0
    }
    pub(super) fn mixed_radius_max_m() -> f64 {
        9.0
    }
    pub(super) fn mixed_rect_fraction() -> f64 {
        0.3
    }
    pub(super) fn mixed_rect_side_min_m() -> f64 {
        8.0
    }
    pub(super) fn mixed_rect_side_max_m() -> f64 {
        30.0
    }
    pub(super) fn mixed_rock_fraction() -> f64 {
        0.3
    }
    pub(super) fn mixed_rock_radius_min_m() -> f64 {
        8.0
    }
    pub(super) fn mixed_rock_radius_max_m() -> f64 {
        18.0
    }
    pub(super) fn mixed_rock_vertices_min() -> usize {
        6
    }
    pub(super) fn mixed_rock_vertices_max() -> usize {
        11
    }
    pub(super) fn mixed_rock_concave_fraction() -> f64 {
        0.5
    }
    pub(super) fn mixed_rock_depth() -> f64 {
        0.5
    }
}
