//! Scenarios: a RON file ([`raw::RawScenario`]) parsed, then validated into a [`Scenario`] whose
//! every field is known to be usable (two stages, like ripgrep's flags). Every error names the
//! file, the line and column where RON gives one, the field, the value and the reason.

pub mod faults;
pub mod generate;
pub mod overrides;
pub mod raw;
pub mod reference;

use std::fmt::Display;
use std::path::Path;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shoal_behavior::BehaviorParams;
use shoal_behavior::formation::{Formation, FormationKind, Slot, virtual_target};
use shoal_behavior::planner::SectorPlannerConfig;
use shoal_geom::{
    DVec2, MAX_RANGE_M, Obstacle, PerceptionConfig, Pose, Sonar, SonarConfig, SonarError,
    SonarNoise, World, deg,
};
use shoal_vehicle::{Current, Fossen3DofParams, GaussMarkov, Hull, KinematicParams, TimeStep};

pub use crate::navigation::Navigation;
pub use overrides::{Override, OverrideError};
use raw::{RawCurrent, RawFormation, RawObstacle, RawRole, RawScenario, RawStart};

/// The largest scenario file read, bytes: far beyond any hand-written or generated scene, and
/// small enough that reading it cannot exhaust memory.
pub const MAX_FILE_BYTES: u64 = 16 << 20;
/// The most vehicles a scenario has (leader and followers).
pub const MAX_VEHICLES: usize = 1000;
/// The most vehicle states a run records (duration × record rate × vehicles): each is a row of
/// about 90 bytes in `trajectory.csv`, which is written as the run goes (memory does not grow
/// with the duration), so this bounds the file, at about 9 GB.
pub const MAX_RECORDED_SAMPLES: f64 = 1e8;
/// The slowest dynamics rate, Hz: at 10 Hz the fastest vehicle (2.5 m/s through a 5 m/s
/// current) moves 0.75 m a step, less than its hull's length, and contact is also checked along
/// each step's way.
pub const MIN_DYNAMICS_HZ: f64 = 10.0;
/// The fastest dynamics rate, Hz.
pub const MAX_DYNAMICS_HZ: f64 = 1000.0;
/// The most dynamics steps a run takes (duration × dynamics rate).
pub const MAX_STEPS: f64 = 1e8;
/// The most sonar beams (sectors × beams per sector): a ping's returns are clustered and split
/// against the ping's free beams, work that grows with the square of the beams (65 536 beams on
/// one cylinder took 1.6 s a ping).
pub const MAX_SONAR_BEAMS: usize = 4096;
/// The strongest current a scenario may give, m/s.
pub const MAX_CURRENT_MPS: f64 = 5.0;
/// Every coordinate of the world (starts, goal, obstacles, boxes) lies within this of the
/// origin, m: there f64 keeps positions to about a nanometre, so motion, contact and distances
/// keep their precision (at 1e16 m a step of a metre is lost).
pub const MAX_COORDINATE_M: f64 = 1e7;

const START_RANGE: &str =
    "must be (x, y, heading_deg) with x and y within ±1e7 m and the heading within ±3600 degrees";

/// A formation as a message shows it, in the file's words (a long list of slots by its count).
fn formation_value(raw: &RawFormation) -> String {
    match raw {
        RawFormation::Single => "Single".to_string(),
        RawFormation::FiveVehicle => "FiveVehicle".to_string(),
        RawFormation::Triangle {
            distance,
            angle_deg,
        } => format!(
            "Triangle(distance: {}, angle_deg: {})",
            compact(*distance),
            compact(*angle_deg)
        ),
        RawFormation::Inline { spacing, followers } => format!(
            "Inline(spacing: {}, followers: {followers})",
            compact(*spacing)
        ),
        RawFormation::Slots(slots) if slots.len() <= 4 => format!(
            "Slots([{}])",
            slots
                .iter()
                .map(|s| {
                    format!(
                        "(distance: {}, angle_deg: {})",
                        compact(s.distance),
                        compact(s.angle_deg)
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        ),
        RawFormation::Slots(slots) => format!("Slots of {} slots", slots.len()),
    }
}

/// A start as a message shows it, in the file's words.
fn start_value(s: &RawStart) -> String {
    format!(
        "(x: {}, y: {}, heading_deg: {})",
        compact(s.x),
        compact(s.y),
        compact(s.heading_deg)
    )
}

/// A current as a message shows it, in the file's words.
fn current_value(raw: &RawCurrent) -> String {
    match raw {
        RawCurrent::None => "None".to_string(),
        RawCurrent::Constant {
            speed,
            direction_deg,
        } => format!(
            "Constant(speed: {}, direction_deg: {})",
            compact(*speed),
            compact(*direction_deg)
        ),
        RawCurrent::GaussMarkov {
            speed,
            direction_deg,
            speed_min,
            speed_max,
            time_constant_s,
            speed_sigma,
            direction_sigma_deg,
            direction_max_deviation_deg,
        } => format!(
            "GaussMarkov(speed: {}, direction_deg: {}, speed_min: {}, speed_max: {}, \
             time_constant_s: {}, speed_sigma: {}, direction_sigma_deg: {}, \
             direction_max_deviation_deg: {})",
            compact(*speed),
            compact(*direction_deg),
            compact(*speed_min),
            compact(*speed_max),
            compact(*time_constant_s),
            compact(*speed_sigma),
            compact(*direction_sigma_deg),
            compact(*direction_max_deviation_deg)
        ),
    }
}

/// An obstacle as a message shows it: in the file's words, a polygon by its vertex count and
/// first vertex (the whole outline may be thousands of points).
fn obstacle_value(o: &RawObstacle) -> String {
    match o {
        RawObstacle::Circle { center, radius } => format!(
            "Circle(center: ({}, {}), radius: {})",
            compact(center.0),
            compact(center.1),
            compact(*radius)
        ),
        RawObstacle::Rect {
            center,
            size,
            rotation_deg,
        } => format!(
            "Rect(center: ({}, {}), size: ({}, {}), rotation_deg: {})",
            compact(center.0),
            compact(center.1),
            compact(size.0),
            compact(size.1),
            compact(*rotation_deg)
        ),
        RawObstacle::Polygon { vertices } => match vertices.first() {
            Some(&(x, y)) => format!(
                "Polygon of {} vertices from ({}, {})",
                vertices.len(),
                compact(x),
                compact(y)
            ),
            None => "Polygon of no vertices".to_string(),
        },
    }
}

fn within_working_range(p: DVec2) -> bool {
    p.is_finite() && p.abs().max_element() <= MAX_COORDINATE_M
}

fn valid_start(s: RawStart) -> bool {
    within_working_range(DVec2::new(s.x, s.y))
        && s.heading_deg.is_finite()
        && s.heading_deg.abs() <= 3600.0
}

/// A text as an error message shows it: quoted, a long one by its start and its length (a
/// name the file mangled into thousands of characters).
fn text_value(text: &str) -> String {
    const SHOWN: usize = 40;
    match text.char_indices().nth(SHOWN) {
        None => format!("{text:?}"),
        Some((cut, _)) => format!(
            "{:?}... ({} characters)",
            &text[..cut],
            text.chars().count()
        ),
    }
}

/// A number as an error message shows it: plainly, or in scientific notation when it would
/// take more than a dozen digits.
fn compact(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-4..1e9).contains(&magnitude) {
        value.to_string()
    } else {
        format!("{value:e}")
    }
}

/// Why a scenario could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{origin}: cannot read: {source}")]
    Io {
        /// The file.
        origin: String,
        /// What the OS said.
        source: std::io::Error,
    },
    /// The RON is malformed or has an unknown or missing field.
    #[error("{origin}:{line}:{column}: {message}")]
    Parse {
        /// The file.
        origin: String,
        /// Line of the error, 1-based.
        line: usize,
        /// Column of the error, 1-based.
        column: usize,
        /// What RON said.
        message: String,
    },
    /// A `--set PATH=VALUE` could not be applied.
    #[error("{origin}: {error}")]
    Override {
        /// The file.
        origin: String,
        /// Which override and why.
        error: OverrideError,
    },
    /// A value is out of its range or inconsistent with another.
    #[error("{origin}: {field} = {value}: {reason}")]
    Invalid {
        /// The file.
        origin: String,
        /// The field, as a path into the file (`vehicles[2].start`).
        field: String,
        /// The value found.
        value: String,
        /// Why it cannot be used.
        reason: String,
    },
}

/// A vehicle's part in the group.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Plans the group's path and chooses the formation.
    Leader,
    /// Keeps its slot.
    Follower,
}

impl Role {
    /// Lower-case name for CSV and JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Leader => "leader",
            Self::Follower => "follower",
        }
    }
}

/// One vehicle of the scenario.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSpec {
    /// Its id: 0 is the leader, followers 1..=n in slot order.
    pub id: usize,
    /// Leader or follower.
    pub role: Role,
    /// A follower's slot index in the formations.
    pub slot: Option<usize>,
    /// Where it starts.
    pub start: Pose,
    /// What its navigation tells its pilot of its pose.
    pub navigation: Navigation,
    /// Its sonar (the scenario's, or its own).
    pub sonar: SonarConfig,
    /// Its modem (the scenario's `comms`, or its own settings over them).
    pub modem: Modem,
}

/// One vehicle's modem (validated): a message between two vehicles is lost as often as the
/// poorer modem of the two makes it, and reaches no farther than the shorter range.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Modem {
    /// Minimum interval between two of its messages, s.
    pub period_s: f64,
    /// Probability that a message to or from it is lost, per recipient.
    pub loss_probability: f64,
    /// How far its messages reach, and from how far it hears, m (`None`: unlimited).
    pub range_m: Option<f64>,
}

impl Modem {
    /// The link between this modem and `other`: the higher loss and the shorter range.
    pub fn link(&self, other: &Modem) -> (f64, Option<f64>) {
        let range = match (self.range_m, other.range_m) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        };
        (self.loss_probability.max(other.loss_probability), range)
    }
}

/// Which vehicle model to simulate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VehicleModel {
    /// The 3-DOF Fossen-form model with the REMUS 100 preset.
    Remus100(Fossen3DofParams),
    /// The kinematic model.
    Kinematic(KinematicParams),
}

impl VehicleModel {
    /// The hull dimensions of the model.
    pub fn hull(&self) -> Hull {
        match self {
            Self::Remus100(p) => p.hull(),
            Self::Kinematic(p) => Hull {
                length: p.length,
                beam: p.beam,
            },
        }
    }
}

/// The acoustic link's model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommsConfig {
    /// Minimum interval between two messages of one sender, s.
    pub period_s: f64,
    /// Delay from sending to delivery, s.
    pub latency_s: f64,
    /// Probability that a message is lost, per recipient.
    pub loss_probability: f64,
    /// Maximum range, m.
    pub range_m: Option<f64>,
    /// Largest extra delay of a message, s (uniform from 0; the link stays first in, first out).
    pub jitter_s: f64,
    /// Mean length of a burst of losses, in messages (`None`: each message lost on its own).
    pub burst_length: Option<f64>,
}

impl CommsConfig {
    /// The modem every vehicle has unless it has its own.
    pub fn modem(&self) -> Modem {
        Modem {
            period_s: self.period_s,
            loss_probability: self.loss_probability,
            range_m: self.range_m,
        }
    }
}

/// A validated scenario.
#[derive(Debug, Clone)]
pub struct Scenario {
    /// Short name (used for the output folder).
    pub name: String,
    /// What the scenario stands for.
    pub description: String,
    /// Seed of every random draw of the run.
    pub seed: u64,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// Dynamics step.
    pub dt: TimeStep,
    /// Dynamics steps per decision.
    pub steps_per_decision: u32,
    /// Dynamics steps per sonar ping.
    pub steps_per_ping: u32,
    /// Dynamics steps per recorded frame.
    pub steps_per_record: u32,
    /// The true world.
    pub world: World,
    /// The vehicles, leader first.
    pub vehicles: Vec<VehicleSpec>,
    /// The vehicle model.
    pub model: VehicleModel,
    /// The original formation.
    pub formation: Formation,
    /// The formation for narrow water.
    pub narrow: Formation,
    /// The obstacle-avoidance goal.
    pub goal: DVec2,
    /// The sonar (validated).
    pub sonar: SonarConfig,
    /// Clustering and memory.
    pub perception: PerceptionConfig,
    /// Behaviour parameters (validated).
    pub behavior: BehaviorParams,
    /// Formation deviation below which the formation counts as recovered, m.
    pub recovery_threshold: f64,
    /// The acoustic link.
    pub comms: CommsConfig,
    /// The ocean current at t = 0.
    pub current: Current,
    /// A vehicle trapped (or stuck) this long ends the run, s.
    pub trapped_after_s: f64,
    /// What goes wrong during the run, in the file's order.
    pub faults: Vec<faults::Fault>,
    /// The file as written, with the overrides applied: for tools that need a field the domain
    /// type does not carry, and for the scenario's hash.
    pub raw: RawScenario,
    /// Where the scenario came from (a path, or `<memory>`).
    pub origin: String,
    /// The `--set` overrides applied to the file, in order (the run's `--seed` last).
    pub overrides: Vec<Override>,
    /// What `world.generator` laid out beside its obstacles (a channel's centre line, the grid
    /// a field's path was opened on), for tests and tools; `None` without a generator.
    pub generated: Option<generate::Layout>,
}

struct Checker<'a> {
    origin: &'a str,
}

/// The longest mean burst of lost messages accepted, messages (a link down for good is a
/// blackout, `faults`).
pub const MAX_BURST_LENGTH: f64 = 1e6;

/// A parser's message with the file's types named as docs/scenario-format.md names them
/// (`RawCurrent` is the section `Current`).
pub(crate) fn in_the_file_s_words(message: &str) -> String {
    message.replace("`Raw", "`")
}

/// The largest navigation error accepted, m or m/sqrt(s): beyond it a vehicle does not know
/// where it is at all.
pub const MAX_NAVIGATION_ERROR_M: f64 = 1000.0;

/// A section `sonar` (at `section`, as the file names it) validated.
fn sonar_config(
    c: &Checker<'_>,
    section: &str,
    s: &raw::RawSonar,
) -> Result<SonarConfig, ScenarioError> {
    let sonar = SonarConfig {
        opening: deg(s.opening_deg),
        max_range: s.range,
        sectors: s.sectors,
        beams_per_sector: s.beams_per_sector,
        noise: SonarNoise {
            range_sigma: s.range_sigma,
            dropout_probability: s.dropout_probability,
            clutter_probability: s.clutter_probability,
        },
    };
    Sonar::new(sonar).map_err(|e| {
        // The field and value as the file has them (degrees, `range`).
        let (field, value) = match &e {
            SonarError::Opening { .. } => ("opening_deg", s.opening_deg.to_string()),
            SonarError::Count { field, value, .. } => (*field, value.to_string()),
            SonarError::Distance { .. } => ("range", s.range.to_string()),
            SonarError::Noise { field, value, .. } => {
                (field.trim_start_matches("noise."), value.to_string())
            }
        };
        let reason = match &e {
            SonarError::Opening { .. } => "must be in (0, 360] degrees".to_string(),
            SonarError::Count { max, .. } => format!("must be a whole number from 1 to {max}"),
            SonarError::Distance { .. } => {
                format!("must be a positive distance of at most {MAX_RANGE_M} m")
            }
            SonarError::Noise { expected, .. } => format!("must be {expected}"),
        };
        c.invalid(format!("{section}.{field}"), value, reason)
    })?;
    let beams = s.sectors * s.beams_per_sector;
    if beams > MAX_SONAR_BEAMS {
        return Err(c.invalid(
            format!("{section}.beams_per_sector"),
            format!(
                "{} (with {} sectors: {beams} beams)",
                s.beams_per_sector, s.sectors
            ),
            format!(
                "at most {MAX_SONAR_BEAMS} beams in all: a forward-looking sonar has a few \
                 hundred (the P900-130 has 512), and the perception's work per ping grows \
                 with the square of the beams"
            ),
        ));
    }
    Ok(sonar)
}

/// A section `navigation` (at `section`, as the file names it) validated.
fn navigation(
    c: &Checker<'_>,
    section: &str,
    raw: &raw::RawNavigation,
) -> Result<Navigation, ScenarioError> {
    let bounded = |field: &str, value: f64, max: f64, unit: &str| {
        if value.is_finite() && (0.0..=max).contains(&value) {
            Ok(value)
        } else {
            Err(c.invalid(
                format!("{section}.{field}"),
                compact(value),
                format!("must be in [0, {max}] {unit}"),
            ))
        }
    };
    let bias = raw.heading_bias_deg;
    if !bias.is_finite() || bias.abs() > 180.0 {
        return Err(c.invalid(
            format!("{section}.heading_bias_deg"),
            compact(bias),
            "must be within ±180 degrees",
        ));
    }
    Ok(Navigation {
        position_sigma: bounded(
            "position_sigma_m",
            raw.position_sigma_m,
            MAX_NAVIGATION_ERROR_M,
            "m",
        )?,
        drift: bounded(
            "drift_m_per_sqrt_s",
            raw.drift_m_per_sqrt_s,
            MAX_NAVIGATION_ERROR_M,
            "m/sqrt(s)",
        )?,
        heading_sigma: deg(bounded(
            "heading_sigma_deg",
            raw.heading_sigma_deg,
            180.0,
            "degrees",
        )?),
        heading_bias: deg(bias),
    })
}

impl Checker<'_> {
    fn invalid(
        &self,
        field: impl Into<String>,
        value: impl Display,
        reason: impl Into<String>,
    ) -> ScenarioError {
        ScenarioError::Invalid {
            origin: self.origin.to_string(),
            field: field.into(),
            value: value.to_string(),
            reason: reason.into(),
        }
    }

    fn positive(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "must be finite and > 0"))
        }
    }

    fn non_negative(&self, field: &str, value: f64) -> Result<f64, ScenarioError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(self.invalid(field, value, "must be finite and >= 0"))
        }
    }

    fn finite_point(&self, field: &str, p: (f64, f64)) -> Result<DVec2, ScenarioError> {
        let q = DVec2::new(p.0, p.1);
        if within_working_range(q) {
            Ok(q)
        } else {
            Err(self.invalid(
                field,
                format!("({}, {})", compact(p.0), compact(p.1)),
                format!("coordinates must lie within ±{MAX_COORDINATE_M:e} m (the working range)"),
            ))
        }
    }

    fn steps(&self, field: &str, dynamics_hz: f64, hz: f64) -> Result<u32, ScenarioError> {
        self.positive(field, hz)?;
        let ratio = dynamics_hz / hz;
        let steps = ratio.round();
        if steps < 1.0 || (ratio - steps).abs() > 1e-9 * ratio.max(1.0) || steps > u32::MAX as f64 {
            return Err(self.invalid(
                field,
                hz,
                format!("must divide rates.dynamics_hz ({dynamics_hz}) a whole number of times"),
            ));
        }
        Ok(steps as u32)
    }

    fn formation(&self, field: &str, raw: &RawFormation) -> Result<Formation, ScenarioError> {
        let result = match raw {
            RawFormation::Single => Formation::new(FormationKind::Custom, Vec::new()),
            RawFormation::Triangle {
                distance,
                angle_deg,
            } => Formation::triangle(*distance, deg(*angle_deg)),
            RawFormation::Inline { followers, .. } if *followers > MAX_VEHICLES - 1 => {
                return Err(self.invalid(
                    format!("{field}.followers"),
                    followers,
                    format!("a group has at most {MAX_VEHICLES} vehicles"),
                ));
            }
            RawFormation::Inline { spacing, followers } => Formation::inline(*spacing, *followers),
            RawFormation::FiveVehicle => Ok(Formation::five_vehicle()),
            RawFormation::Slots(slots) => Formation::new(
                FormationKind::Custom,
                slots
                    .iter()
                    .map(|s| Slot::new(s.distance, deg(s.angle_deg)))
                    .collect(),
            ),
        };
        result.map_err(|e| self.invalid(field, formation_value(raw), e.to_string()))
    }
}

impl Scenario {
    /// Reads and validates a scenario file.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        Self::load_with(path, &[])
    }

    /// Reads a scenario file, applies `overrides` in order, and validates the result.
    pub fn load_with(path: &Path, overrides: &[Override]) -> Result<Self, ScenarioError> {
        let origin = path.display().to_string();
        let raw = Self::read_raw(path)?;
        Self::from_raw_with(raw, &origin, overrides)
    }

    /// Reads and parses a scenario file without validating it.
    pub fn read_raw(path: &Path) -> Result<RawScenario, ScenarioError> {
        let text = Self::read_text(path)?;
        Self::parse(&text, &path.display().to_string())
    }

    /// Reads an input file's text: at most [`MAX_FILE_BYTES`] (so that a device or a huge file
    /// is refused, not read until memory runs out), and UTF-8.
    pub fn read_text(path: &Path) -> Result<String, ScenarioError> {
        use std::io::Read as _;
        let origin = path.display().to_string();
        let io = |source| ScenarioError::Io {
            origin: origin.clone(),
            source,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        file.take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(io)?;
        if bytes.len() as u64 > MAX_FILE_BYTES {
            return Err(ScenarioError::Invalid {
                origin,
                field: "(file)".to_string(),
                value: format!("more than {MAX_FILE_BYTES} bytes"),
                reason: "a scenario file is at most 16 MiB".to_string(),
            });
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let offset = e.utf8_error().valid_up_to();
            ScenarioError::Invalid {
                origin: origin.clone(),
                field: "(file)".to_string(),
                value: format!("byte {offset}"),
                reason: "the file is not UTF-8 text".to_string(),
            }
        })?;
        Ok(text)
    }

    /// Parses RON text into the file's types; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<RawScenario, ScenarioError> {
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        ron::from_str(text)
            .map(raw::with_wide_numbers)
            .map_err(|e| ScenarioError::Parse {
                origin: origin.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
                message: in_the_file_s_words(&e.code.to_string()),
            })
    }

    /// Parses and validates RON text; `origin` names it in errors (a path, or `<memory>`).
    pub fn from_ron(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        Self::from_ron_with(text, origin, &[])
    }

    /// Parses RON text, applies `overrides` in order and validates the result.
    pub fn from_ron_with(
        text: &str,
        origin: &str,
        overrides: &[Override],
    ) -> Result<Self, ScenarioError> {
        Self::from_raw_with(Self::parse(text, origin)?, origin, overrides)
    }

    /// Applies `overrides` in order to a parsed file and validates the result.
    pub fn from_raw_with(
        raw: RawScenario,
        origin: &str,
        overrides: &[Override],
    ) -> Result<Self, ScenarioError> {
        let raw =
            overrides::apply_all(raw, overrides).map_err(|error| ScenarioError::Override {
                origin: origin.to_string(),
                error,
            })?;
        let mut scenario = if overrides.is_empty() {
            Self::validate(raw, origin)?
        } else {
            let list: Vec<String> = overrides.iter().map(Override::to_string).collect();
            let mut s = Self::validate(raw, &format!("{origin} (with --set {})", list.join(" ")))?;
            s.origin = origin.to_string();
            s
        };
        scenario.overrides = overrides.to_vec();
        Ok(scenario)
    }

    /// The canonical RON of the effective scenario (the file with its overrides, every default
    /// written out): what the run used, in a form `shoal run` reads back.
    pub fn canonical_ron(&self) -> String {
        overrides::canonical_ron(&self.raw)
    }

    /// `sha256:<hex>` of [`Scenario::canonical_ron`]: two runs with the same hash, algorithm and
    /// parameters ran the same scenario.
    pub fn hash(&self) -> String {
        use sha2::Digest as _;
        let digest = sha2::Sha256::digest(self.canonical_ron().as_bytes());
        let mut hex = String::with_capacity(7 + 64);
        hex.push_str("sha256:");
        for b in digest.iter() {
            use std::fmt::Write as _;
            let _ = write!(hex, "{b:02x}");
        }
        hex
    }

    /// What the run's seed drives in this scenario (empty when nothing draws from it: then
    /// `--seed` changes nothing, unless the algorithm itself is randomised, like RRT).
    pub fn seeded_parts(&self) -> Vec<&'static str> {
        let noisy = |n: SonarNoise| {
            n.range_sigma > 0.0 || n.dropout_probability > 0.0 || n.clutter_probability > 0.0
        };
        let mut parts = Vec::new();
        if noisy(self.sonar.noise) || self.vehicles.iter().any(|v| noisy(v.sonar.noise)) {
            parts.push("sonar noise");
        }
        if self.vehicles.len() > 1 && self.vehicles.iter().any(|v| v.modem.loss_probability > 0.0) {
            parts.push("comms loss");
        }
        if self.comms.jitter_s > 0.0 && self.vehicles.len() > 1 {
            parts.push("comms jitter");
        }
        if self.vehicles.iter().any(|v| {
            let n = v.navigation;
            n.position_sigma > 0.0 || n.drift > 0.0 || n.heading_sigma > 0.0
        }) {
            parts.push("navigation error");
        }
        if matches!(self.raw.current, RawCurrent::GaussMarkov { .. }) {
            parts.push("the current's variation");
        }
        if self
            .raw
            .world
            .field
            .as_ref()
            .is_some_and(|f| f.seed_from_run)
        {
            parts.push("world.field");
        }
        if self
            .raw
            .world
            .generator
            .as_ref()
            .is_some_and(generate::follows_run_seed)
        {
            parts.push("world.generator");
        }
        parts
    }

    /// Validates a parsed file.
    pub fn validate(raw: RawScenario, origin: &str) -> Result<Self, ScenarioError> {
        let c = Checker { origin };
        if raw.name.is_empty()
            || !raw
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || ch == '-' || ch == '_')
        {
            return Err(c.invalid(
                "name",
                text_value(&raw.name),
                "must be non-empty letters, digits, '-' or '_'",
            ));
        }
        c.positive("duration_s", raw.duration_s)?;
        c.positive("trapped_after_s", raw.trapped_after_s)?;
        let r = raw.rates;
        let dynamics_hz = c.positive("rates.dynamics_hz", r.dynamics_hz)?;
        if !(MIN_DYNAMICS_HZ..=MAX_DYNAMICS_HZ).contains(&dynamics_hz) {
            return Err(c.invalid(
                "rates.dynamics_hz",
                compact(dynamics_hz),
                format!(
                    "must be from {MIN_DYNAMICS_HZ} to {MAX_DYNAMICS_HZ} Hz: slower, the \
                     autopilot and the hull model are integrated too coarsely; faster, a run \
                     takes too many steps"
                ),
            ));
        }
        let steps = (raw.duration_s * dynamics_hz).ceil();
        if !steps.is_finite() || steps > MAX_STEPS {
            return Err(c.invalid(
                "duration_s",
                compact(raw.duration_s),
                format!(
                    "with rates.dynamics_hz = {dynamics_hz} a run would take {} steps; at most \
                     {MAX_STEPS:e}",
                    compact(steps)
                ),
            ));
        }
        let dt = TimeStep::new(1.0 / dynamics_hz)
            .map_err(|e| c.invalid("rates.dynamics_hz", r.dynamics_hz, e.to_string()))?;
        let steps_per_decision = c.steps("rates.decision_hz", dynamics_hz, r.decision_hz)?;
        let steps_per_ping = c.steps("rates.sonar_hz", dynamics_hz, r.sonar_hz)?;
        let steps_per_record = c.steps("rates.record_hz", dynamics_hz, r.record_hz)?;

        let model = match raw.model {
            raw::RawModel::Remus100 => VehicleModel::Remus100(Fossen3DofParams::remus100()),
            raw::RawModel::Kinematic => VehicleModel::Kinematic(KinematicParams::remus100_like()),
        };
        let hull_radius = model.hull().bounding_radius();

        if raw.vehicles.len() > MAX_VEHICLES {
            return Err(c.invalid(
                "vehicles",
                format!("{} vehicles", raw.vehicles.len()),
                format!("a scenario has at most {MAX_VEHICLES} vehicles"),
            ));
        }
        // Every recorded state is a row of trajectory.csv: the file a run can write is bounded.
        let samples = (raw.duration_s * r.record_hz).ceil() * raw.vehicles.len().max(1) as f64;
        if !samples.is_finite() || samples > MAX_RECORDED_SAMPLES {
            return Err(c.invalid(
                "duration_s",
                compact(raw.duration_s),
                format!(
                    "with rates.record_hz = {} and {} vehicles a run would record {} vehicle \
                     states; at most {MAX_RECORDED_SAMPLES:e} (about 9 GB of trajectory.csv): \
                     shorten the run or lower rates.record_hz",
                    r.record_hz,
                    raw.vehicles.len(),
                    compact(samples)
                ),
            ));
        }
        let formation = c.formation("formation", &raw.formation)?;
        let narrow = c.formation("narrow_formation", &raw.narrow_formation)?;
        let leaders = raw
            .vehicles
            .iter()
            .filter(|v| v.role == RawRole::Leader)
            .count();
        if leaders != 1 {
            return Err(c.invalid(
                "vehicles",
                format!("{leaders} leaders"),
                "there must be exactly one leader",
            ));
        }
        let followers = raw.vehicles.len() - 1;
        if formation.follower_count() != followers {
            return Err(c.invalid(
                "formation",
                format!("{} slots", formation.follower_count()),
                format!("must have one slot per follower ({followers} followers)"),
            ));
        }
        if narrow.follower_count() != followers {
            return Err(c.invalid(
                "narrow_formation",
                format!("{} slots", narrow.follower_count()),
                format!("must have one slot per follower ({followers} followers)"),
            ));
        }

        // Obstacles.
        let mut obstacles = Vec::with_capacity(raw.world.obstacles.len());
        for (i, o) in raw.world.obstacles.iter().enumerate() {
            let field = format!("world.obstacles[{i}]");
            let built = match o {
                RawObstacle::Circle { center, radius } => {
                    Obstacle::circle(DVec2::new(center.0, center.1), *radius)
                }
                RawObstacle::Rect {
                    center,
                    size,
                    rotation_deg,
                } => Obstacle::rect(
                    DVec2::new(center.0, center.1),
                    DVec2::new(size.0, size.1) * 0.5,
                    deg(*rotation_deg),
                ),
                RawObstacle::Polygon { vertices } => Obstacle::polygon(
                    &vertices
                        .iter()
                        .map(|&(x, y)| DVec2::new(x, y))
                        .collect::<Vec<_>>(),
                ),
            };
            let built = built.map_err(|e| c.invalid(&field, obstacle_value(o), e.to_string()))?;
            let (lo, hi) = built.bounds();
            if !(within_working_range(lo) && within_working_range(hi)) {
                return Err(c.invalid(
                    field,
                    obstacle_value(o),
                    format!("reaches beyond the working range (every coordinate within ±{MAX_COORDINATE_M:e} m)"),
                ));
            }
            obstacles.push(built);
        }

        let goal = c.finite_point("goal", raw.goal)?;
        // Starts: the leader's is required; a follower without one starts at its slot.
        let leader_raw = raw
            .vehicles
            .iter()
            .position(|v| v.role == RawRole::Leader)
            .unwrap_or(0);
        let leader_start = match raw.vehicles[leader_raw].start {
            Some(s) if valid_start(s) => Pose::new(DVec2::new(s.x, s.y), deg(s.heading_deg)),
            Some(s) => {
                return Err(c.invalid(
                    format!("vehicles[{leader_raw}].start"),
                    start_value(&s),
                    START_RANGE,
                ));
            }
            None => {
                return Err(c.invalid(
                    format!("vehicles[{leader_raw}].start"),
                    "none",
                    "the leader needs a start",
                ));
            }
        };
        let mut vehicles = vec![VehicleSpec {
            id: 0,
            role: Role::Leader,
            slot: None,
            start: leader_start,
            navigation: Navigation::default(),
            sonar: SonarConfig::default(),
            modem: Modem::default(),
        }];
        let mut file_index = vec![leader_raw];
        for (i, v) in raw
            .vehicles
            .iter()
            .enumerate()
            .filter(|(_, v)| v.role == RawRole::Follower)
        {
            let slot = vehicles.len() - 1;
            let start = match v.start {
                Some(s) if valid_start(s) => Pose::new(DVec2::new(s.x, s.y), deg(s.heading_deg)),
                Some(s) => {
                    return Err(c.invalid(
                        format!("vehicles[{i}].start"),
                        start_value(&s),
                        START_RANGE,
                    ));
                }
                None => {
                    let at = virtual_target(&leader_start, &formation.slots()[slot]);
                    if !within_working_range(at.position) {
                        // A slot far beyond the working range (a formation distance of 1.8e19
                        // m) put the follower there, and the run ended at its first step.
                        return Err(c.invalid(
                            format!("vehicles[{i}].start"),
                            format!(
                                "none (its slot in formation {} is at ({}, {}))",
                                formation_value(&raw.formation),
                                compact(at.position.x),
                                compact(at.position.y)
                            ),
                            format!(
                                "a follower without a start starts at its slot, which must lie \
                                 within ±{MAX_COORDINATE_M:e} m (the working range)"
                            ),
                        ));
                    }
                    at
                }
            };
            vehicles.push(VehicleSpec {
                id: vehicles.len(),
                role: Role::Follower,
                slot: Some(slot),
                start,
                navigation: Navigation::default(),
                sonar: SonarConfig::default(),
                modem: Modem::default(),
            });
            file_index.push(i);
        }
        let shared = navigation(&c, "navigation", &raw.navigation)?;
        for (v, &i) in vehicles.iter_mut().zip(&file_index) {
            v.navigation = match &raw.vehicles[i].navigation {
                Some(own) => navigation(&c, &format!("vehicles[{i}].navigation"), own)?,
                None => shared,
            };
        }

        if let Some(field) = &raw.world.field {
            let keep_clear: Vec<DVec2> = vehicles
                .iter()
                .map(|v| v.start.position)
                .chain([goal])
                .collect();
            obstacles.extend(generate_field(
                &c,
                field,
                raw.seed,
                &keep_clear,
                &obstacles,
            )?);
        }
        let generated = match &raw.world.generator {
            Some(generator) => {
                if raw.world.field.is_some() {
                    return Err(c.invalid(
                        "world.generator",
                        "Some(..)",
                        "give either world.field or world.generator, not both",
                    ));
                }
                let starts: Vec<(String, Pose)> = vehicles
                    .iter()
                    .zip(&file_index)
                    .map(|(v, &i)| (format!("vehicles[{i}].start"), v.start))
                    .collect();
                let around = generate::Surroundings {
                    run_seed: raw.seed,
                    starts: &starts,
                    goal,
                    listed: &obstacles,
                    default_clearance_m: raw.behavior.inline_safety
                        + hull_radius
                        + generate::CLEARANCE_MARGIN_M,
                    default_turn_radius_m: raw.behavior.turning_radius,
                    has_current: raw.current != RawCurrent::None,
                };
                let g =
                    generate::generate(generator, &around).map_err(|e| ScenarioError::Invalid {
                        origin: origin.to_string(),
                        field: e.field,
                        value: e.value,
                        reason: e.reason,
                    })?;
                obstacles.extend(g.obstacles);
                Some((g.layout, g.current))
            }
            None => None,
        };
        let (generated, generated_current) = match generated {
            Some((layout, current)) => (Some(layout), current),
            None => (None, None),
        };
        let world = World::new(obstacles);

        for (v, &i) in vehicles.iter().zip(&file_index) {
            if let Some((id, d)) = world.nearest(v.start.position, hull_radius) {
                return Err(c.invalid(
                    format!("vehicles[{i}].start"),
                    format!("({:.2}, {:.2})", v.start.position.x, v.start.position.y),
                    format!("the vehicle overlaps obstacle {id} (clearance {d:.2} m < hull radius {hull_radius:.2} m)"),
                ));
            }
        }
        for (a, b) in vehicles
            .iter()
            .enumerate()
            .flat_map(|(k, a)| vehicles[k + 1..].iter().map(move |b| (a, b)))
        {
            let d = a.start.position.distance(b.start.position);
            if d < 2.0 * hull_radius {
                return Err(c.invalid(
                    format!("vehicles[{}].start", file_index[b.id]),
                    format!("({:.2}, {:.2})", b.start.position.x, b.start.position.y),
                    format!("overlaps vehicle {} ({d:.2} m apart)", a.id),
                ));
            }
        }
        if let Some(id) = world.obstacle_at(goal) {
            return Err(c.invalid(
                "goal",
                format!("({}, {})", goal.x, goal.y),
                format!("lies inside obstacle {id}"),
            ));
        }

        let sonar = sonar_config(&c, "sonar", &raw.sonar)?;
        for (v, &i) in vehicles.iter_mut().zip(&file_index) {
            v.sonar = match &raw.vehicles[i].sonar {
                Some(own) => sonar_config(&c, &format!("vehicles[{i}].sonar"), own)?,
                None => sonar,
            };
        }
        let p = raw.perception;
        let perception = PerceptionConfig {
            link_distance: p.link_distance,
            min_incidence: deg(p.min_incidence_deg),
            memory_s: p.memory_s,
            merge_distance: p.merge_distance,
        }
        .validate()
        .map_err(|e| c.invalid(format!("perception.{}", e.field), e.value, e.to_string()))?;

        let b = raw.behavior;
        let behavior = BehaviorParams {
            planner: SectorPlannerConfig {
                opening: sonar.opening,
                sectors: sonar.sectors,
                alpha: b.alpha,
                beta: b.beta,
                risk_distance: b.risk_distance,
                normalization: match b.normalization {
                    raw::RawNormalization::Sum => shoal_behavior::planner::Normalization::Sum,
                    raw::RawNormalization::Max => shoal_behavior::planner::Normalization::Max,
                },
            },
            leader_speed: b.leader_speed,
            min_speed: b.min_speed,
            avoid_min_speed: b.avoid_min_speed,
            max_speed: b.max_speed,
            speed_gain: b.speed_gain,
            leader_avoid_range: b.leader_avoid_range,
            follower_avoid_range: b.follower_avoid_range,
            obstacle_safety: b.obstacle_safety,
            clearance_margin: b.clearance_margin,
            vehicle_spacing: b.vehicle_spacing,
            inline_safety: b.inline_safety,
            recover_after_s: b.recover_after_s,
            lookahead: b.lookahead,
            established_tolerance: b.established_tolerance,
            arrival_radius: b.arrival_radius,
            waypoint_radius: b.waypoint_radius,
            turning_radius: b.turning_radius,
            steerage_speed: b.steerage_speed,
            speed_rate: b.speed_rate,
            coast_drag: b.coast_drag,
            separation_horizon_s: b.separation_horizon_s,
            tight_margin: b.tight_margin,
            tight_detour_deg: b.tight_detour_deg,
            tight_stop_m: b.tight_stop_m,
            tight_speed: b.tight_speed,
            progress_window_s: b.progress_window_s,
            min_progress: b.min_progress,
            escape_budget_m: b.escape_budget_m,
            column_wait_s: b.column_wait_s,
            column_speed: b.column_speed,
            lost_link_s: b.lost_link_s,
        }
        .validate()
        .map_err(|e| {
            use shoal_behavior::BehaviorError as B;
            use shoal_behavior::planner::PlannerError as P;
            match &e {
                B::Parameter {
                    field,
                    value,
                    expected,
                } => c.invalid(
                    format!("behavior.{field}"),
                    compact(*value),
                    format!("must be {expected}"),
                ),
                B::Planner(P::Weight { field, value } | P::Distance { field, value }) => {
                    c.invalid(format!("behavior.{field}"), compact(*value), e.to_string())
                }
                _ => c.invalid("behavior", "(as given)", e.to_string()),
            }
        })?;
        let recovery_threshold = c.positive("behavior.recovery_threshold", b.recovery_threshold)?;

        let m = raw.comms;
        // A modem's settings (the scenario's, or a vehicle's own over them), validated under
        // the section's name.
        let modem = |section: &str, rate_hz: f64, loss: f64, range: Option<f64>| {
            Ok::<_, ScenarioError>(Modem {
                period_s: 1.0 / c.positive(&format!("{section}.rate_hz"), rate_hz)?,
                loss_probability: if (0.0..=1.0).contains(&loss) {
                    loss
                } else {
                    return Err(c.invalid(
                        format!("{section}.loss_probability"),
                        loss,
                        "must be a probability in [0, 1]",
                    ));
                },
                range_m: match range {
                    Some(r) => Some(c.positive(&format!("{section}.range_m"), r)?),
                    None => None,
                },
            })
        };
        let shared = modem("comms", m.rate_hz, m.loss_probability, m.range_m)?;
        // The section that sets the highest loss, and that loss: bursts must be able to be
        // that rare.
        let mut lossiest = ("comms".to_string(), shared.loss_probability);
        for (v, &i) in vehicles.iter_mut().zip(&file_index) {
            v.modem = match &raw.vehicles[i].comms {
                Some(own) => {
                    let section = format!("vehicles[{i}].comms");
                    let own = modem(
                        &section,
                        own.rate_hz.unwrap_or(m.rate_hz),
                        own.loss_probability.unwrap_or(m.loss_probability),
                        own.range_m.or(m.range_m),
                    )?;
                    if own.loss_probability > lossiest.1 {
                        lossiest = (section, own.loss_probability);
                    }
                    own
                }
                None => shared,
            };
        }
        let comms = CommsConfig {
            period_s: shared.period_s,
            latency_s: c.non_negative("comms.latency_s", m.latency_s)?,
            loss_probability: shared.loss_probability,
            range_m: shared.range_m,
            jitter_s: c.non_negative("comms.jitter_s", m.jitter_s)?,
            burst_length: match m.burst_length {
                None => None,
                Some(length) => {
                    // Bursts of mean length L start at rate p / (L (1 - p)) per message, which
                    // must be a probability: L >= p / (1 - p), for the lossiest link.
                    let (section, p) = &lossiest;
                    let p = *p;
                    let shortest = if p < 1.0 {
                        (p / (1.0 - p)).max(1.0)
                    } else {
                        1.0
                    };
                    if !length.is_finite() || length < shortest || length > MAX_BURST_LENGTH {
                        return Err(c.invalid(
                            "comms.burst_length",
                            compact(length),
                            format!(
                                "must be a mean burst of {} to {MAX_BURST_LENGTH:e} messages \
                                 (at least one, and at least p / (1 - p) with \
                                 {section}.loss_probability p = {}, so that bursts can be that \
                                 rare)",
                                compact(shortest),
                                compact(p)
                            ),
                        ));
                    }
                    Some(length)
                }
            },
        };

        // Currents beyond the strongest tidal streams are refused: the vehicle cannot make way
        // against them, and far beyond (20 m/s) the hull model's integration diverges.
        let speeds: &[(&str, f64)] = match &raw.current {
            RawCurrent::None => &[],
            RawCurrent::Constant { speed, .. } => &[("current.speed", *speed)],
            RawCurrent::GaussMarkov {
                speed, speed_max, ..
            } => &[("current.speed", *speed), ("current.speed_max", *speed_max)],
        };
        for &(field, speed) in speeds {
            if !speed.is_finite() || speed.abs() > MAX_CURRENT_MPS {
                return Err(c.invalid(
                    field,
                    compact(speed),
                    format!(
                        "must be at most {MAX_CURRENT_MPS} m/s (the strongest tidal streams; the \
                         REMUS 100 makes 2.5 m/s)"
                    ),
                ));
            }
        }
        let current = match raw.current {
            RawCurrent::None => match generated_current {
                Some(g) => Current::constant(g.speed_mps, g.direction),
                None => Ok(Current::none()),
            },
            RawCurrent::Constant {
                speed,
                direction_deg,
            } => Current::constant(speed, deg(direction_deg)),
            RawCurrent::GaussMarkov {
                speed,
                direction_deg,
                speed_min,
                speed_max,
                time_constant_s,
                speed_sigma,
                direction_sigma_deg,
                direction_max_deviation_deg,
            } => {
                let mu = 1.0 / c.positive("current.time_constant_s", time_constant_s)?;
                Current::gauss_markov(
                    speed,
                    deg(direction_deg),
                    GaussMarkov {
                        speed_mu: mu,
                        speed_sigma,
                        speed_min,
                        speed_max,
                        direction_mu: mu,
                        direction_sigma: deg(direction_sigma_deg),
                        direction_max_deviation: deg(direction_max_deviation_deg),
                    },
                )
            }
        }
        .map_err(|e| c.invalid("current", current_value(&raw.current), e.to_string()))?;
        let faults = faults::validate(&c, &raw.faults, vehicles.len(), raw.duration_s)?;

        Ok(Self {
            name: raw.name.clone(),
            description: raw.description.clone(),
            seed: raw.seed,
            duration_s: raw.duration_s,
            dt,
            steps_per_decision,
            steps_per_ping,
            steps_per_record,
            world,
            vehicles,
            model,
            formation,
            narrow,
            goal,
            sonar,
            perception,
            behavior,
            recovery_threshold,
            comms,
            current,
            trapped_after_s: raw.trapped_after_s,
            faults,
            raw,
            origin: origin.to_string(),
            overrides: Vec::new(),
            generated,
        })
    }

    /// The leader's spec.
    pub fn leader(&self) -> &VehicleSpec {
        &self.vehicles[0]
    }

    /// The formation of a kind the leader reports (the narrow one when it says inline and the
    /// original is not inline; the original otherwise).
    pub fn formation_of(&self, kind: Option<FormationKind>) -> &Formation {
        match kind {
            Some(k) if k == self.narrow.kind() && k != self.formation.kind() => &self.narrow,
            _ => &self.formation,
        }
    }
}

/// The random stream of a generated world that takes its seed from the run's (the sonar, comms
/// and current use streams 1-3 of the run's seed).
pub const WORLD_STREAM: u64 = 4;

/// A `world.field` gives up after this many failed placements in a row...
const MAX_FIELD_MISSES: usize = 100_000;
/// ... or this many attempts per cylinder in all...
const MAX_FIELD_ATTEMPTS_PER_OBSTACLE: usize = 1000;
/// ... or this many attempts in all (under half a second): a box filled close to the densest
/// random packing still takes a cylinder now and then, so neither bound above ends the search
/// soon (50 000 cylinders where 42 000 fit took 16 million draws, 5 s, to an error).
pub const MAX_FIELD_ATTEMPTS: usize = 1_000_000;
/// ... or this much work in all, in checks (a draw, a start, the goal or a listed obstacle kept
/// clear of, a placed cylinder compared with): a draw compares with every cylinder in the
/// neighbouring cells of a grid as wide as the largest, so small cylinders among large ones, or
/// many listed obstacles, make each draw dear.
pub const MAX_FIELD_CHECKS: usize = 30_000_000;

fn generate_field(
    c: &Checker<'_>,
    field: &raw::RawField,
    run_seed: u64,
    keep_clear: &[DVec2],
    existing: &[Obstacle],
) -> Result<Vec<Obstacle>, ScenarioError> {
    let min = c.finite_point("world.field.min", field.min)?;
    let max = c.finite_point("world.field.max", field.max)?;
    if !(max.x > min.x && max.y > min.y) {
        return Err(c.invalid(
            "world.field.max",
            format!("({}, {})", compact(max.x), compact(max.y)),
            "must lie above and right of world.field.min",
        ));
    }
    let (r_lo, r_hi) = field.radius;
    c.positive("world.field.radius.0", r_lo)?;
    if !(r_hi.is_finite() && r_hi >= r_lo) {
        return Err(c.invalid(
            "world.field.radius.1",
            r_hi,
            "must be finite and >= the minimum radius",
        ));
    }
    c.non_negative("world.field.keep_clear", field.keep_clear)?;
    c.non_negative("world.field.min_gap", field.min_gap)?;
    if field.count > 100_000 {
        return Err(c.invalid(
            "world.field.count",
            field.count,
            "at most 100000 generated obstacles",
        ));
    }
    let mut rng = if field.seed_from_run {
        if field.seed != 0 {
            return Err(c.invalid(
                "world.field.seed",
                field.seed,
                "give either seed or seed_from_run: true, not both",
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(run_seed);
        rng.set_stream(WORLD_STREAM);
        rng
    } else {
        ChaCha8Rng::seed_from_u64(field.seed)
    };
    // Discs of the smallest radius, each with half the gap round it, do not overlap, and lie
    // within the box grown by that radius (their centres are in the box): they cannot cover
    // more of it than the densest packing of equal discs does (pi / sqrt(12), Thue's theorem).
    // A count beyond that is refused at once instead of after a long search.
    let grown = r_lo + 0.5 * field.min_gap;
    let area = (max.x - min.x + 2.0 * grown) * (max.y - min.y + 2.0 * grown);
    let least = std::f64::consts::PI * grown.powi(2);
    let densest = std::f64::consts::PI / 12f64.sqrt();
    if field.count as f64 * least > densest * area {
        return Err(c.invalid(
            "world.field.count",
            field.count,
            format!(
                "{} cylinders of radius {} m at least {} m apart cannot fit a box of {} m × {} m: \
                 at most about {:.0} could",
                field.count,
                compact(r_lo),
                compact(field.min_gap),
                compact(max.x - min.x),
                compact(max.y - min.y),
                (densest * area / least).floor()
            ),
        ));
    }
    let mut placed: Vec<(DVec2, f64)> = Vec::with_capacity(field.count);
    // The cylinders placed, by cell of a grid as wide as the largest spacing a check needs, so
    // that each attempt looks at the neighbouring cells only.
    let cell = 2.0 * r_hi + field.min_gap;
    let cell_of = |p: DVec2| {
        (
            ((p.x - min.x) / cell).floor() as i64,
            ((p.y - min.y) / cell).floor() as i64,
        )
    };
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    // Dart throwing ends when a run of attempts in a row all fail (the box is as full as it
    // gets at this density), or after a budget in all: either way the work is bounded.
    let mut attempts = 0usize;
    let mut misses = 0usize;
    let mut checks = 0usize;
    while placed.len() < field.count {
        attempts += 1;
        if misses > MAX_FIELD_MISSES
            || attempts > MAX_FIELD_ATTEMPTS_PER_OBSTACLE * field.count
            || attempts > MAX_FIELD_ATTEMPTS
            || checks > MAX_FIELD_CHECKS
        {
            return Err(c.invalid(
                "world.field.count",
                field.count,
                format!(
                    "only {} cylinders fit the box with these keep_clear and min_gap (in {} \
                     draws)",
                    placed.len(),
                    attempts - 1
                ),
            ));
        }
        let center = DVec2::new(
            rng.random_range(min.x..max.x),
            rng.random_range(min.y..max.y),
        );
        let radius = if r_hi > r_lo {
            rng.random_range(r_lo..r_hi)
        } else {
            r_lo
        };
        let (ci, cj) = cell_of(center);
        checks += 1 + keep_clear.len() + existing.len();
        let clear = keep_clear
            .iter()
            .all(|p| p.distance(center) >= radius + field.keep_clear)
            && (ci - 1..=ci + 1).all(|i| {
                (cj - 1..=cj + 1).all(|j| {
                    grid.get(&(i, j)).is_none_or(|ids| {
                        ids.iter().all(|&k| {
                            checks += 1;
                            let (q, r) = placed[k];
                            q.distance(center) >= r + radius + field.min_gap
                        })
                    })
                })
            })
            && existing
                .iter()
                .all(|o| o.distance_to_point(center) >= radius + field.min_gap);
        if clear {
            grid.entry((ci, cj)).or_default().push(placed.len());
            placed.push((center, radius));
            misses = 0;
        } else {
            misses += 1;
        }
    }
    placed
        .into_iter()
        .map(|(center, radius)| {
            Obstacle::circle(center, radius).map_err(|e| {
                c.invalid(
                    "world.field",
                    format!("({}, {})", compact(center.x), compact(center.y)),
                    e.to_string(),
                )
            })
        })
        .collect()
}
