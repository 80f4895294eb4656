//! Seeded procedural worlds (`world.generator`): pure functions from a seed, the generator's
//! parameters and the scenario around it (starts, goal) to obstacles, so that `validate` sees
//! exactly the world a run will see. Every random draw comes from a `ChaCha8Rng` seeded by the
//! generator's `seed`, or by the run's seed on stream [`WORLD_STREAM`] with `seed_from_run`; the
//! same seed gives the same world, bit for bit.
//!
//! Each family guarantees by construction that a disc of radius `clearance_m` (the narrow
//! formation's clearance) can travel from the leader's start to the goal:
//!
//! - [`RawGenerator::Channel`]: the disc fits everywhere along a guaranteed path (start, mouth,
//!   the centre line, exit, goal) because every wall point is at least `clearance_m` from it;
//!   the two banks are one polygon each, reaching `coast_m` beyond the channel on either side
//!   and from the mouth's coast to the exit's, so the channel is the only way through.
//! - [`RawGenerator::Clutter`] and [`RawGenerator::Mixed`]: a grid over the rectangle spanned by
//!   the box, the starts and the goal marks the cells a disc centred anywhere in them might
//!   touch an obstacle from (conservative); the cheapest chain of cells from each start to the
//!   goal (a covered cell costs as much as crossing the grid) is followed by a vehicle that
//!   turns no tighter than `turn_radius_m` (pure pursuit), and the obstacles standing on the
//!   cells its track crosses are drawn again elsewhere, off them. A disc path alone may turn a
//!   right angle within a cell, which no vehicle without a spot turn can follow at the
//!   clearance.
//!
//! Parameters are refused with the field as the file names it (`world.generator.width_min_m`),
//! the value and why; every count and size has a limit checked before anything is allocated,
//! and every rejection loop is bounded. The criterion and each field's unit, default and range
//! are in `docs/generators.md`.

use std::collections::VecDeque;
use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};
use std::fmt::Display;

use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, Obstacle, ObstacleShape, Pose, angle_diff, deg, heading_of, point_segment_distance,
    segment_fraction,
};

use super::WORLD_STREAM;
use super::raw::{RawGeneratedCurrent, RawGenerator};

/// A pursuit along a scattering generator's chain (see `scatter::pursue`) takes at most this
/// many steps for each step-length of chain, and [`PURSUIT_EXTRA_STEPS`] more, before the chain
/// itself is taken instead.
const PURSUIT_STEPS_PER_LENGTH: f64 = 4.0;
/// See [`PURSUIT_STEPS_PER_LENGTH`].
const PURSUIT_EXTRA_STEPS: usize = 10_000;
/// The pursuit looks 1, 2, ... this many turning radii ahead along the chain, the first track
/// that stays in the domain being kept: a longer look turns earlier, overshooting less.
const PURSUIT_LOOKAHEADS: usize = 3;

/// The most sections a channel has.
pub const MAX_SECTIONS: usize = 64;
/// The most obstacles a scattering generator places (whether given as a count or a density).
pub const MAX_GENERATED_OBSTACLES: usize = 10_000;
/// The most vertices of a generated rock.
pub const MAX_ROCK_VERTICES: usize = 32;
/// The fewest vertices of a generated rock: enough for a notch between two corners less than
/// half a turn apart.
pub const MIN_ROCK_VERTICES: usize = 6;
/// The largest length, width, distance or box side a generator accepts, m (100 km).
pub const MAX_SIZE_M: f64 = 100_000.0;
/// The largest bend at a channel section's start, degrees.
pub const MAX_BEND_DEG: f64 = 30.0;
/// The largest angle between a channel section and the line from the start to the goal,
/// degrees: the channel always makes way toward the goal.
pub const MAX_HEADING_DEG: f64 = 60.0;
/// The fastest current a generator may draw, m/s (a tidal race; far beyond an AUV's speed).
pub const MAX_CURRENT_MPS: f64 = 5.0;
/// Margin added to the narrow formation's safety distance and the hull for the default
/// clearance, m.
pub const CLEARANCE_MARGIN_M: f64 = 0.5;
/// How many channels are drawn before giving up on parameters whose walls keep folding onto
/// the channel (with the validated parameters a first draw practically always fits).
pub const CHANNEL_ATTEMPTS: usize = 64;
/// Placement attempts per obstacle before a scattering generator reports that they do not fit.
pub const PLACEMENT_ATTEMPTS_PER_OBSTACLE: usize = 1000;
/// Placement attempts in all (the first placement and the re-placement beside the path
/// together) before a scattering generator reports that the obstacles do not fit: under half a
/// second, a rock's draw being the dearest (4096 obstacles in a box that holds 88 took 4
/// million draws, 3 s, to an error). 30 per obstacle at the most obstacles, where a sparse field
/// needs one or two.
pub const MAX_PLACEMENT_ATTEMPTS: usize = 300_000;
/// Placement attempts that fail in a row before a scattering generator reports that the
/// obstacles do not fit (the box is as full as it gets).
pub const MAX_PLACEMENT_MISSES: usize = 100_000;
/// The work of the placement in all, in checks (a draw, a start or listed obstacle kept clear
/// of, a placed obstacle compared with, a path cell looked at), before a scattering generator
/// reports that the obstacles do not fit: a draw's checks grow with large obstacles among
/// small ones and with many starts or listed obstacles (10 000 clutter obstacles with
/// rectangles of up to 360 m took 5 s for their million draws). About half a second.
pub const MAX_PLACEMENT_CHECKS: usize = 30_000_000;
/// The path grid's cells per clearance: the cell side is `clearance_m / 6` (coarser only when the
/// grid would exceed [`MAX_GRID_CELLS`]).
pub const GRID_CELLS_PER_CLEARANCE: f64 = 6.0;
/// The most cells of the path grid.
pub const MAX_GRID_CELLS: usize = 1 << 20;
/// How far short of a rock's radius each of its corners may fall, as a share of the radius: what
/// makes a rock irregular rather than a regular polygon.
pub const ROCK_IRREGULARITY: f64 = 0.35;
/// The random stream of a generated current (its geometry uses stream 0 of its own seed, or
/// [`WORLD_STREAM`] of the run's), so turning the current on or off keeps the same world.
pub const GENERATED_CURRENT_STREAM: u64 = 5;
/// Rounding allowance of the channel's clearance check, m: the walls are built at the clearance
/// exactly where a section is at `width_min_m`, and the last bits of a rotated coordinate differ.
pub const CLEARANCE_TOLERANCE_M: f64 = 1e-9;

const PREFIX: &str = "world.generator";
const MAX_BUCKETS: usize = 1 << 20;

/// Why a generator's parameters were refused: the field as the file names it, the value found,
/// and why (the scenario turns it into `ScenarioError::Invalid`).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field} = {value}: {reason}")]
pub struct GeneratorError {
    /// The field, as a path into the file (`world.generator.width_min_m`).
    pub field: String,
    /// The value found.
    pub value: String,
    /// Why it cannot be used.
    pub reason: String,
}

/// What a generator needs from the rest of the scenario.
#[derive(Debug, Clone, Copy)]
pub struct Surroundings<'a> {
    /// The run's seed (used with `seed_from_run`).
    pub run_seed: u64,
    /// Every vehicle's start, the leader's first, labelled as the file names it
    /// (`vehicles[0].start`).
    pub starts: &'a [(String, Pose)],
    /// The leader's goal.
    pub goal: DVec2,
    /// The obstacles listed in `world.obstacles`.
    pub listed: &'a [Obstacle],
    /// The clearance used when the generator gives none: the narrow formation's safety distance
    /// (`behavior.inline_safety`) + the hull's bounding radius + [`CLEARANCE_MARGIN_M`], m.
    pub default_clearance_m: f64,
    /// The turning radius used when a scattering generator gives none: `behavior.turning_radius`,
    /// m.
    pub default_turn_radius_m: f64,
    /// Whether the scenario's own `current` is set (a generated current then is refused).
    pub has_current: bool,
}

/// A generated world.
#[derive(Debug, Clone)]
pub struct Generated {
    /// The obstacles, to be added to the listed ones.
    pub obstacles: Vec<Obstacle>,
    /// The constant current drawn, if the generator draws one.
    pub current: Option<GeneratedCurrent>,
    /// What was laid out beside the obstacles (for tests, figures and tools).
    pub layout: Layout,
}

/// A constant current drawn by a generator.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneratedCurrent {
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Direction it flows toward, rad from +x.
    pub direction: f64,
}

/// What a generator laid out beside its obstacles.
#[derive(Debug, Clone, PartialEq)]
pub enum Layout {
    /// A channel.
    Channel(ChannelLayout),
    /// Scattered obstacles (clutter or a mixed field).
    Scatter(ScatterLayout),
}

/// How a channel section's width follows from the one before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionKind {
    /// The width of the section before, all along.
    Keep,
    /// A new width from the section's start: an abrupt step at the boundary.
    Step,
    /// From the width of the section before to a new width, linearly along the section.
    Taper,
}

/// One section of a generated channel.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChannelSection {
    /// Its bend at its start, rad (counter-clockwise positive): from the line to the goal for
    /// the first, from the section before for the others.
    pub bend: f64,
    /// Its heading from the line to the goal, rad.
    pub heading: f64,
    /// Its length along the centre line, m.
    pub length_m: f64,
    /// Its width at its start, m.
    pub width_start_m: f64,
    /// Its width at its end, m.
    pub width_end_m: f64,
    /// How its width follows from the section before.
    pub kind: SectionKind,
}

/// A generated channel, in the world frame.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelLayout {
    /// The centre line: the mouth, each section's end, the exit last.
    pub centre_line: Vec<DVec2>,
    /// The sections, mouth first.
    pub sections: Vec<ChannelSection>,
    /// The path the clearance is guaranteed along: the leader's start, the centre line, a point
    /// `clearance_m` out of the exit along the line to the goal, the goal.
    pub path: Vec<DVec2>,
    /// Radius of the disc that fits everywhere along `path`, m.
    pub clearance_m: f64,
    /// Unit vector from the leader's start toward the goal: the coasts are square to it.
    pub axis: DVec2,
    /// Channels drawn and refused before this one (their walls came within the clearance).
    pub redraws: usize,
}

/// Scattered obstacles and the grid their path was checked on.
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterLayout {
    /// Lower-left corner of the rectangle the path is guaranteed in (the box, the starts and the
    /// goal), m.
    pub domain_min: DVec2,
    /// Upper-right corner, m.
    pub domain_max: DVec2,
    /// The path grid's cell sides, m (about `clearance_m / 6`).
    pub cell_m: DVec2,
    /// Radius of the disc that can travel from every start to the goal, m.
    pub clearance_m: f64,
    /// Obstacles drawn again elsewhere because they stood on the path.
    pub moved: usize,
    /// The radius the paths never turn tighter than, m (0: no bound).
    pub turn_radius_m: f64,
    /// For every start (the leader's first), a path the disc can travel to the goal: from the
    /// start, on its heading, the track of a vehicle turning no tighter than `turn_radius_m`
    /// that pursues the cheapest chain of side-by-side cells, every cell it crosses free, then
    /// the goal; or, with no bound (or where that track would leave the rectangle or cross a
    /// listed obstacle), the start, the chain's cell centres and the goal.
    pub paths: Vec<Vec<DVec2>>,
    /// How many of `paths` are chains of cells although a turning radius was asked for.
    pub unsmoothed: usize,
}

/// Expands `raw` in `around`: the generator's obstacles (and current), or why its parameters
/// cannot be used.
pub fn generate(
    raw: &RawGenerator,
    around: &Surroundings<'_>,
) -> Result<Generated, GeneratorError> {
    match raw {
        RawGenerator::Channel { .. } => {
            channel::generate(&channel::Params::new(raw, around)?, around)
        }
        RawGenerator::Clutter { .. } | RawGenerator::Mixed { .. } => {
            scatter::generate(&scatter::Params::new(raw, around)?, around)
        }
    }
}

/// Whether `raw` takes its seed from the run's.
pub fn follows_run_seed(raw: &RawGenerator) -> bool {
    match raw {
        RawGenerator::Channel { seed_from_run, .. }
        | RawGenerator::Clutter { seed_from_run, .. }
        | RawGenerator::Mixed { seed_from_run, .. } => *seed_from_run,
    }
}

fn invalid(field: &str, value: impl Display, reason: impl Into<String>) -> GeneratorError {
    GeneratorError {
        field: format!("{PREFIX}.{field}"),
        value: value.to_string(),
        reason: reason.into(),
    }
}

/// A length, width or distance: finite, > 0 and at most [`MAX_SIZE_M`].
fn size(field: &str, value: f64) -> Result<f64, GeneratorError> {
    if value.is_finite() && value > 0.0 && value <= MAX_SIZE_M {
        Ok(value)
    } else {
        Err(invalid(
            field,
            value,
            format!("must be > 0 and at most {MAX_SIZE_M} m"),
        ))
    }
}

/// A margin or gap: finite, >= 0 and at most [`MAX_SIZE_M`].
fn margin(field: &str, value: f64) -> Result<f64, GeneratorError> {
    if value.is_finite() && (0.0..=MAX_SIZE_M).contains(&value) {
        Ok(value)
    } else {
        Err(invalid(
            field,
            value,
            format!("must be >= 0 and at most {MAX_SIZE_M} m"),
        ))
    }
}

fn probability(field: &str, value: f64) -> Result<f64, GeneratorError> {
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(invalid(field, value, "must be a probability in [0, 1]"))
    }
}

/// A `(min, max)` pair of sizes, the maximum at least the minimum.
fn size_range(
    min_field: &str,
    min: f64,
    max_field: &str,
    max: f64,
) -> Result<(f64, f64), GeneratorError> {
    let lo = size(min_field, min)?;
    let hi = size(max_field, max)?;
    if hi < lo {
        return Err(invalid(
            max_field,
            hi,
            format!("must be >= {PREFIX}.{min_field} ({lo})"),
        ));
    }
    Ok((lo, hi))
}

fn angle_deg(field: &str, value: f64, max: f64) -> Result<f64, GeneratorError> {
    if (0.0..=max).contains(&value) {
        Ok(deg(value))
    } else {
        Err(invalid(
            field,
            value,
            format!("must be in [0, {max}] degrees"),
        ))
    }
}

fn clearance(raw: Option<f64>, default: f64) -> Result<f64, GeneratorError> {
    match raw {
        Some(value) => size("clearance_m", value),
        None if default.is_finite() && default > 0.0 && default <= MAX_SIZE_M => Ok(default),
        None => Err(invalid(
            "clearance_m",
            "None",
            format!(
                "its default (behavior.inline_safety + hull radius + {CLEARANCE_MARGIN_M} m) is \
                 {default}; give clearance_m"
            ),
        )),
    }
}

/// The generator's random stream: its own seed (stream 0), or the run's on [`WORLD_STREAM`].
fn world_rng(seed: u64, seed_from_run: bool, run_seed: u64) -> Result<ChaCha8Rng, GeneratorError> {
    if seed_from_run {
        if seed != 0 {
            return Err(invalid(
                "seed",
                seed,
                "give either seed or seed_from_run: true, not both",
            ));
        }
        let mut rng = ChaCha8Rng::seed_from_u64(run_seed);
        rng.set_stream(WORLD_STREAM);
        Ok(rng)
    } else {
        Ok(ChaCha8Rng::seed_from_u64(seed))
    }
}

/// The same seed on [`GENERATED_CURRENT_STREAM`].
fn current_rng(seed: u64, seed_from_run: bool, run_seed: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(if seed_from_run { run_seed } else { seed });
    rng.set_stream(GENERATED_CURRENT_STREAM);
    rng
}

/// Uniform in `[lo, hi)` (`lo` when they are equal); never panics.
fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.random::<f64>()
}

fn draw_current(
    raw: Option<RawGeneratedCurrent>,
    rng: &mut ChaCha8Rng,
) -> Option<GeneratedCurrent> {
    raw.map(|c| GeneratedCurrent {
        speed_mps: uniform(rng, 0.0, c.max_speed_mps),
        direction: uniform(rng, -PI, PI),
    })
}

fn check_current(
    raw: Option<RawGeneratedCurrent>,
    around: &Surroundings<'_>,
) -> Result<(), GeneratorError> {
    let Some(c) = raw else { return Ok(()) };
    if !(0.0..=MAX_CURRENT_MPS).contains(&c.max_speed_mps) {
        return Err(invalid(
            "current.max_speed_mps",
            c.max_speed_mps,
            format!("must be in [0, {MAX_CURRENT_MPS}] m/s"),
        ));
    }
    if around.has_current {
        return Err(invalid(
            "current",
            format!("Some((max_speed_mps: {}))", c.max_speed_mps),
            "the scenario's `current` must be None when the generator draws one",
        ));
    }
    Ok(())
}

/// The point of segment `p0`-`p1` where it crosses segment `q0`-`q1`, if it does.
fn segment_intersection(p0: DVec2, p1: DVec2, q0: DVec2, q1: DVec2) -> Option<DVec2> {
    let r = p1 - p0;
    let s = q1 - q0;
    let denom = r.perp_dot(s);
    if denom == 0.0 {
        return None;
    }
    let t = (q0 - p0).perp_dot(s) / denom;
    let u = (q0 - p0).perp_dot(r) / denom;
    ((0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u)).then(|| p0 + r * t)
}

/// Distance between segments `a0`-`a1` and `b0`-`b1`.
fn segment_distance(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> f64 {
    if segment_intersection(a0, a1, b0, b1).is_some() {
        return 0.0;
    }
    point_segment_distance(a0, b0, b1)
        .min(point_segment_distance(a1, b0, b1))
        .min(point_segment_distance(b0, a0, a1))
        .min(point_segment_distance(b1, a0, a1))
}

fn internal(what: impl Display) -> GeneratorError {
    GeneratorError {
        field: PREFIX.to_string(),
        value: what.to_string(),
        reason: "internal: a generated shape was refused".to_string(),
    }
}

mod channel {
    //! The channel: sections drawn along the line from the leader's start to the goal (the
    //! axis), walls mitred so they keep their distance at bends and steps, and land beyond.

    use super::*;

    /// A channel's validated parameters.
    pub(super) struct Params {
        seed: u64,
        seed_from_run: bool,
        sections: usize,
        length_m: (f64, f64),
        width_m: (f64, f64),
        max_bend: f64,
        max_heading: f64,
        step_probability: f64,
        taper_probability: f64,
        approach_m: f64,
        departure_min_m: f64,
        coast_m: f64,
        keep_clear_m: f64,
        clearance_m: f64,
        current: Option<RawGeneratedCurrent>,
    }

    impl Params {
        pub(super) fn new(
            raw: &RawGenerator,
            around: &Surroundings<'_>,
        ) -> Result<Self, GeneratorError> {
            let RawGenerator::Channel {
                seed,
                seed_from_run,
                sections,
                length_min_m,
                length_max_m,
                width_min_m,
                width_max_m,
                max_bend_deg,
                max_heading_deg,
                step_probability,
                taper_probability,
                approach_m,
                departure_min_m,
                coast_m,
                keep_clear_m,
                clearance_m,
                current,
            } = raw
            else {
                return Err(internal("not a channel"));
            };
            if !(1..=MAX_SECTIONS).contains(sections) {
                return Err(invalid(
                    "sections",
                    sections,
                    format!("must be 1 to {MAX_SECTIONS}"),
                ));
            }
            let clearance_m = clearance(*clearance_m, around.default_clearance_m)?;
            let length_m =
                size_range("length_min_m", *length_min_m, "length_max_m", *length_max_m)?;
            let width_m = size_range("width_min_m", *width_min_m, "width_max_m", *width_max_m)?;
            if width_m.0 < 2.0 * clearance_m {
                return Err(invalid(
                    "width_min_m",
                    width_m.0,
                    format!(
                        "must be at least twice clearance_m ({clearance_m} m), so a disc of that \
                         radius fits everywhere along the centre line"
                    ),
                ));
            }
            let max_bend = angle_deg("max_bend_deg", *max_bend_deg, MAX_BEND_DEG)?;
            let max_heading = angle_deg("max_heading_deg", *max_heading_deg, MAX_HEADING_DEG)?;
            // The corners a bend or the coast cuts off a wall's two ends never meet.
            let trim = 0.5 * width_m.1 * (max_bend.tan() + max_bend.max(max_heading).tan());
            if length_m.0 < trim {
                return Err(invalid(
                    "length_min_m",
                    length_m.0,
                    format!(
                        "must be at least width_max_m / 2 x (tan max_bend_deg + tan max(max_bend_deg, \
                         max_heading_deg)) = {trim:.2} m, so the walls' corners at a section's two \
                         ends never meet"
                    ),
                ));
            }
            let step_probability = probability("step_probability", *step_probability)?;
            let taper_probability = probability("taper_probability", *taper_probability)?;
            if step_probability + taper_probability > 1.0 {
                return Err(invalid(
                    "taper_probability",
                    taper_probability,
                    format!(
                        "step_probability ({step_probability}) + taper_probability must be at most 1"
                    ),
                ));
            }
            let keep_clear_m = margin("keep_clear_m", *keep_clear_m)?;
            let approach_m = size("approach_m", *approach_m)?;
            if approach_m < keep_clear_m {
                return Err(invalid(
                    "approach_m",
                    approach_m,
                    format!("must be at least keep_clear_m ({keep_clear_m} m)"),
                ));
            }
            let departure_min_m = size("departure_min_m", *departure_min_m)?;
            if departure_min_m < keep_clear_m.max(clearance_m) {
                return Err(invalid(
                    "departure_min_m",
                    departure_min_m,
                    format!(
                        "must be at least keep_clear_m ({keep_clear_m} m) and clearance_m \
                         ({clearance_m} m)"
                    ),
                ));
            }
            let coast_m = size("coast_m", *coast_m)?;
            check_current(*current, around)?;
            if !around.listed.is_empty() {
                return Err(GeneratorError {
                    field: "world.obstacles".to_string(),
                    value: format!("{} obstacles", around.listed.len()),
                    reason: "a generated channel is the whole world: list no obstacles beside it"
                        .to_string(),
                });
            }
            let params = Self {
                seed: *seed,
                seed_from_run: *seed_from_run,
                sections: *sections,
                length_m,
                width_m,
                max_bend,
                max_heading,
                step_probability,
                taper_probability,
                approach_m,
                departure_min_m,
                coast_m,
                keep_clear_m,
                clearance_m,
                current: *current,
            };
            params.check_goal(around)?;
            Ok(params)
        }

        /// The goal lies beyond the longest channel these parameters can draw.
        fn check_goal(&self, around: &Surroundings<'_>) -> Result<(), GeneratorError> {
            let start = leader_start(around)?;
            let needed =
                self.approach_m + self.sections as f64 * self.length_m.1 + self.departure_min_m;
            let distance = start.distance(around.goal);
            if distance < needed {
                return Err(GeneratorError {
                    field: "goal".to_string(),
                    value: format!("({}, {})", around.goal.x, around.goal.y),
                    reason: format!(
                        "the channel needs the goal at least approach_m + sections x length_max_m + \
                         departure_min_m = {needed} m from the leader's start (it is {distance:.1} m)"
                    ),
                });
            }
            Ok(())
        }
    }

    fn leader_start(around: &Surroundings<'_>) -> Result<DVec2, GeneratorError> {
        around
            .starts
            .first()
            .map(|(_, p)| p.position)
            .ok_or_else(|| internal("no leader start"))
    }

    /// The left-hand unit normal of heading `h`.
    fn normal(h: f64) -> DVec2 {
        DVec2::new(-h.sin(), h.cos())
    }

    /// Draws the sections: per section a length, a bend, a kind and a new width, always in this
    /// order (four draws), so changing a probability leaves the other draws where they were.
    fn draw_sections(p: &Params, rng: &mut ChaCha8Rng) -> Vec<ChannelSection> {
        let mut width = uniform(rng, p.width_m.0, p.width_m.1);
        let mut heading = 0.0_f64;
        let mut out = Vec::with_capacity(p.sections);
        for _ in 0..p.sections {
            let length_m = uniform(rng, p.length_m.0, p.length_m.1);
            let bend_u = rng.random::<f64>();
            let kind_u = rng.random::<f64>();
            let new_width = uniform(rng, p.width_m.0, p.width_m.1);
            // The bend keeps the heading within max_heading of the axis.
            let lo = (-p.max_bend).max(-p.max_heading - heading);
            let hi = p.max_bend.min(p.max_heading - heading);
            let bend = lo + (hi - lo) * bend_u;
            heading += bend;
            let kind = if kind_u < p.step_probability {
                SectionKind::Step
            } else if kind_u < p.step_probability + p.taper_probability {
                SectionKind::Taper
            } else {
                SectionKind::Keep
            };
            let (width_start_m, width_end_m) = match kind {
                SectionKind::Keep => (width, width),
                SectionKind::Step => (new_width, new_width),
                SectionKind::Taper => (width, new_width),
            };
            width = width_end_m;
            out.push(ChannelSection {
                bend,
                heading,
                length_m,
                width_start_m,
                width_end_m,
                kind,
            });
        }
        out
    }

    /// The centre line in the axis frame (start at the origin, goal on +x): mouth first.
    fn centre_line(p: &Params, sections: &[ChannelSection]) -> Vec<DVec2> {
        let mut points = Vec::with_capacity(sections.len() + 1);
        let mut at = DVec2::new(p.approach_m, 0.0);
        points.push(at);
        for s in sections {
            at += DVec2::from_angle(s.heading) * s.length_m;
            points.push(at);
        }
        points
    }

    /// Section `k`'s wall on `side` (+1 left, -1 right): start and end.
    fn wall(sections: &[ChannelSection], points: &[DVec2], side: f64, k: usize) -> (DVec2, DVec2) {
        let n = normal(sections[k].heading) * side;
        (
            points[k] + n * (0.5 * sections[k].width_start_m),
            points[k + 1] + n * (0.5 * sections[k].width_end_m),
        )
    }

    /// The point of the line through `a` and `b` at abscissa `x` (the coast), if the line
    /// crosses it.
    fn at_x(a: DVec2, b: DVec2, x: f64) -> Option<DVec2> {
        let dx = b.x - a.x;
        (dx > 0.0).then(|| a + (b - a) * ((x - a.x) / dx))
    }

    fn push(chain: &mut Vec<DVec2>, p: DVec2) {
        if chain.last() != Some(&p) {
            chain.push(p);
        }
    }

    /// The wall vertices at the joint `at` between a section ending with wall `a` and one
    /// starting with wall `b`, on `side`, keeping every point at least the smaller half-width
    /// from the centre line. Inside a bend the walls are cut where they cross (or where one
    /// meets the other section's end); outside it, a mitre of the larger half-width closes the
    /// wedge; a straight joint with a new width is a square step.
    fn joint(
        chain: &mut Vec<DVec2>,
        side: f64,
        at: DVec2,
        (h0, h1): (f64, f64),
        (a_start, a_end): (DVec2, DVec2),
        (b_start, b_end): (DVec2, DVec2),
    ) {
        let turn = side * (h1 - h0);
        if turn > 0.0 {
            if let Some(x) = segment_intersection(a_start, a_end, b_start, b_end) {
                push(chain, x);
            } else if let Some(c) = segment_intersection(a_start, a_end, at, b_start) {
                push(chain, c);
                push(chain, b_start);
            } else if let Some(d) = segment_intersection(at, a_end, b_start, b_end) {
                push(chain, a_end);
                push(chain, d);
            } else {
                push(chain, a_end);
                push(chain, b_start);
            }
        } else if turn < 0.0 {
            let half = 0.5 * (h1 - h0);
            let radius = a_end.distance(at).max(b_start.distance(at)) / half.cos();
            let bisector = (normal(h0) + normal(h1)).normalize() * side;
            push(chain, a_end);
            push(chain, at + bisector * radius);
            push(chain, b_start);
        } else {
            push(chain, a_end);
            push(chain, b_start);
        }
    }

    /// One wall's vertices from the mouth's coast to the exit's, in the axis frame.
    fn wall_chain(sections: &[ChannelSection], points: &[DVec2], side: f64) -> Option<Vec<DVec2>> {
        let n = sections.len();
        let x_mouth = points[0].x;
        let x_exit = points[n].x;
        let mut chain = Vec::with_capacity(3 * n + 2);
        let (s0, e0) = wall(sections, points, side, 0);
        chain.push(at_x(s0, e0, x_mouth)?);
        for k in 1..n {
            joint(
                &mut chain,
                side,
                points[k],
                (sections[k - 1].heading, sections[k].heading),
                wall(sections, points, side, k - 1),
                wall(sections, points, side, k),
            );
        }
        let (s, e) = wall(sections, points, side, n - 1);
        push(&mut chain, at_x(s, e, x_exit)?);
        Some(chain)
    }

    /// The two banks' outlines in the axis frame: each wall closed by the coasts at the mouth
    /// and the exit and by a far edge `coast_m` beyond the channel's outermost point.
    fn banks(p: &Params, sections: &[ChannelSection], points: &[DVec2]) -> Option<[Vec<DVec2>; 2]> {
        let left = wall_chain(sections, points, 1.0)?;
        let right = wall_chain(sections, points, -1.0)?;
        let (x_mouth, x_exit) = (points[0].x, points[points.len() - 1].x);
        let ys = left.iter().chain(&right).map(|v| v.y);
        let top = ys.clone().fold(f64::NEG_INFINITY, f64::max) + p.coast_m;
        let bottom = ys.fold(f64::INFINITY, f64::min) - p.coast_m;
        let close = |chain: Vec<DVec2>, y: f64| {
            let mut outline = Vec::with_capacity(chain.len() + 2);
            outline.push(DVec2::new(x_mouth, y));
            outline.extend(chain);
            outline.push(DVec2::new(x_exit, y));
            outline
        };
        Some([close(left, top), close(right, bottom)])
    }

    /// Whether every edge of both banks keeps `clearance` from every segment of `path`, and the
    /// path lies outside them (then the disc fits all along it).
    fn clear_of(
        banks: &[Obstacle; 2],
        outlines: &[Vec<DVec2>; 2],
        path: &[DVec2],
        clearance: f64,
    ) -> bool {
        let limit = clearance - CLEARANCE_TOLERANCE_M;
        let edges_clear = outlines.iter().all(|outline| {
            let n = outline.len();
            (0..n).all(|i| {
                let (a, b) = (outline[i], outline[(i + 1) % n]);
                path.windows(2)
                    .all(|w| segment_distance(a, b, w[0], w[1]) >= limit)
            })
        });
        let inside = banks.iter().any(|bank| bank.contains(path[0]));
        edges_clear && !inside
    }

    /// One channel drawn and built, or `None` if its walls fold onto it (drawn again).
    fn build(
        p: &Params,
        around: &Surroundings<'_>,
        rng: &mut ChaCha8Rng,
    ) -> Result<Option<(Vec<Obstacle>, ChannelLayout)>, GeneratorError> {
        let start = leader_start(around)?;
        let axis = (around.goal - start).normalize();
        let to_world = |v: DVec2| start + axis.rotate(v);
        let sections = draw_sections(p, rng);
        let local = centre_line(p, &sections);
        let Some(outlines) = banks(p, &sections, &local) else {
            return Ok(None);
        };
        let outlines = outlines.map(|o| o.into_iter().map(to_world).collect::<Vec<_>>());
        let mut built = Vec::with_capacity(2);
        for outline in &outlines {
            match Obstacle::polygon(outline) {
                Ok(bank) => built.push(bank),
                Err(_) => return Ok(None),
            }
        }
        let [left, right]: [Obstacle; 2] = built.try_into().map_err(|_| internal("banks"))?;
        let banks = [left, right];
        let centre_line: Vec<DVec2> = local.iter().map(|&v| to_world(v)).collect();
        let exit = local[local.len() - 1];
        let mut path = Vec::with_capacity(centre_line.len() + 3);
        path.push(start);
        path.extend(&centre_line);
        path.push(to_world(exit + DVec2::new(p.clearance_m, 0.0)));
        path.push(around.goal);
        if !clear_of(&banks, &outlines, &path, p.clearance_m) {
            return Ok(None);
        }
        let layout = ChannelLayout {
            centre_line,
            sections,
            path,
            clearance_m: p.clearance_m,
            axis,
            redraws: 0,
        };
        Ok(Some((banks.into(), layout)))
    }

    /// The land keeps `keep_clear_m` from every start and the goal.
    fn check_keep_clear(
        p: &Params,
        around: &Surroundings<'_>,
        land: &[Obstacle],
    ) -> Result<(), GeneratorError> {
        let points = around.starts.iter().map(|(l, p)| (l.as_str(), p.position));
        for (label, point) in points.chain([("goal", around.goal)]) {
            let d = land
                .iter()
                .map(|o| o.distance_to_point(point))
                .fold(f64::INFINITY, f64::min);
            if d < p.keep_clear_m {
                return Err(GeneratorError {
                    field: label.to_string(),
                    value: format!("({:.2}, {:.2})", point.x, point.y),
                    reason: format!(
                        "lies {d:.2} m from the generated channel's land \
                         ({PREFIX}.keep_clear_m is {} m)",
                        p.keep_clear_m
                    ),
                });
            }
        }
        Ok(())
    }

    pub(super) fn generate(
        p: &Params,
        around: &Surroundings<'_>,
    ) -> Result<Generated, GeneratorError> {
        let mut rng = world_rng(p.seed, p.seed_from_run, around.run_seed)?;
        for redraws in 0..CHANNEL_ATTEMPTS {
            if let Some((obstacles, mut layout)) = build(p, around, &mut rng)? {
                check_keep_clear(p, around, &obstacles)?;
                layout.redraws = redraws;
                let current = draw_current(
                    p.current,
                    &mut current_rng(p.seed, p.seed_from_run, around.run_seed),
                );
                return Ok(Generated {
                    obstacles,
                    current,
                    layout: Layout::Channel(layout),
                });
            }
        }
        Err(invalid(
            "sections",
            p.sections,
            format!(
                "no channel of these parameters kept clearance_m ({} m) from its walls in \
                 {CHANNEL_ATTEMPTS} draws (they fold onto the channel): raise length_min_m or \
                 lower max_bend_deg or max_heading_deg",
                p.clearance_m
            ),
        ))
    }
}

mod scatter {
    //! Clutter and mixed fields: obstacles scattered in a box by bounded rejection sampling,
    //! then a path for the clearance disc opened on a conservative grid.

    use super::*;

    /// A rock family's validated parameters.
    struct Rocks {
        fraction: f64,
        radius_m: (f64, f64),
        vertices: (usize, usize),
        concave_fraction: f64,
        depth: f64,
    }

    /// A scattering generator's validated parameters.
    pub(super) struct Params {
        seed: u64,
        seed_from_run: bool,
        box_min: DVec2,
        box_max: DVec2,
        count: usize,
        radius_m: (f64, f64),
        rect_fraction: f64,
        rect_side_m: (f64, f64),
        rocks: Option<Rocks>,
        min_gap_m: f64,
        keep_clear_m: f64,
        clearance_m: f64,
        turn_radius_m: f64,
    }

    /// The fields both families share, borrowed from the raw variant.
    struct Common {
        seed: u64,
        seed_from_run: bool,
        box_min_m: (f64, f64),
        box_max_m: (f64, f64),
        count: usize,
        density_per_km2: f64,
        radius: (f64, f64),
        rect_fraction: f64,
        rect_side: (f64, f64),
        min_gap_m: f64,
        keep_clear_m: f64,
        clearance_m: Option<f64>,
        turn_radius_m: Option<f64>,
    }

    impl Params {
        pub(super) fn new(
            raw: &RawGenerator,
            around: &Surroundings<'_>,
        ) -> Result<Self, GeneratorError> {
            match raw {
                RawGenerator::Clutter {
                    seed,
                    seed_from_run,
                    box_min_m,
                    box_max_m,
                    count,
                    density_per_km2,
                    radius_min_m,
                    radius_max_m,
                    rect_fraction,
                    rect_side_min_m,
                    rect_side_max_m,
                    min_gap_m,
                    keep_clear_m,
                    clearance_m,
                    turn_radius_m,
                } => Self::common(
                    Common {
                        seed: *seed,
                        seed_from_run: *seed_from_run,
                        box_min_m: *box_min_m,
                        box_max_m: *box_max_m,
                        count: *count,
                        density_per_km2: *density_per_km2,
                        radius: (*radius_min_m, *radius_max_m),
                        rect_fraction: *rect_fraction,
                        rect_side: (*rect_side_min_m, *rect_side_max_m),
                        min_gap_m: *min_gap_m,
                        keep_clear_m: *keep_clear_m,
                        clearance_m: *clearance_m,
                        turn_radius_m: *turn_radius_m,
                    },
                    None,
                    around,
                ),
                RawGenerator::Mixed {
                    seed,
                    seed_from_run,
                    box_min_m,
                    box_max_m,
                    count,
                    density_per_km2,
                    radius_min_m,
                    radius_max_m,
                    rect_fraction,
                    rect_side_min_m,
                    rect_side_max_m,
                    rock_fraction,
                    rock_radius_min_m,
                    rock_radius_max_m,
                    rock_vertices_min,
                    rock_vertices_max,
                    rock_concave_fraction,
                    rock_depth,
                    min_gap_m,
                    keep_clear_m,
                    clearance_m,
                    turn_radius_m,
                } => {
                    let rocks = Rocks {
                        fraction: probability("rock_fraction", *rock_fraction)?,
                        radius_m: size_range(
                            "rock_radius_min_m",
                            *rock_radius_min_m,
                            "rock_radius_max_m",
                            *rock_radius_max_m,
                        )?,
                        vertices: vertex_range(*rock_vertices_min, *rock_vertices_max)?,
                        concave_fraction: probability(
                            "rock_concave_fraction",
                            *rock_concave_fraction,
                        )?,
                        depth: if *rock_depth > 0.0 && *rock_depth <= 0.9 {
                            *rock_depth
                        } else {
                            return Err(invalid(
                                "rock_depth",
                                rock_depth,
                                "must be in (0, 0.9]: a share of the way to the rock's centre",
                            ));
                        },
                    };
                    Self::common(
                        Common {
                            seed: *seed,
                            seed_from_run: *seed_from_run,
                            box_min_m: *box_min_m,
                            box_max_m: *box_max_m,
                            count: *count,
                            density_per_km2: *density_per_km2,
                            radius: (*radius_min_m, *radius_max_m),
                            rect_fraction: *rect_fraction,
                            rect_side: (*rect_side_min_m, *rect_side_max_m),
                            min_gap_m: *min_gap_m,
                            keep_clear_m: *keep_clear_m,
                            clearance_m: *clearance_m,
                            turn_radius_m: *turn_radius_m,
                        },
                        Some(rocks),
                        around,
                    )
                }
                RawGenerator::Channel { .. } => Err(internal("not a scattering generator")),
            }
        }

        fn common(
            c: Common,
            rocks: Option<Rocks>,
            around: &Surroundings<'_>,
        ) -> Result<Self, GeneratorError> {
            let box_min = point("box_min_m", c.box_min_m)?;
            let box_max = point("box_max_m", c.box_max_m)?;
            let side = box_max - box_min;
            if !(side.x > 0.0 && side.y > 0.0) || side.max_element() > MAX_SIZE_M {
                return Err(invalid(
                    "box_max_m",
                    format!("({}, {})", box_max.x, box_max.y),
                    format!(
                        "must lie above and right of box_min_m, with sides of at most {MAX_SIZE_M} m"
                    ),
                ));
            }
            let count = obstacle_count(c.count, c.density_per_km2, side)?;
            let rect_fraction = probability("rect_fraction", c.rect_fraction)?;
            if let Some(r) = &rocks
                && rect_fraction + r.fraction > 1.0
            {
                return Err(invalid(
                    "rock_fraction",
                    r.fraction,
                    format!("rect_fraction ({rect_fraction}) + rock_fraction must be at most 1"),
                ));
            }
            Ok(Self {
                seed: c.seed,
                seed_from_run: c.seed_from_run,
                box_min,
                box_max,
                count,
                radius_m: size_range("radius_min_m", c.radius.0, "radius_max_m", c.radius.1)?,
                rect_fraction,
                rect_side_m: size_range(
                    "rect_side_min_m",
                    c.rect_side.0,
                    "rect_side_max_m",
                    c.rect_side.1,
                )?,
                rocks,
                min_gap_m: margin("min_gap_m", c.min_gap_m)?,
                keep_clear_m: margin("keep_clear_m", c.keep_clear_m)?,
                clearance_m: clearance(c.clearance_m, around.default_clearance_m)?,
                turn_radius_m: match c.turn_radius_m {
                    Some(r) => margin("turn_radius_m", r)?,
                    None => {
                        let default = around.default_turn_radius_m;
                        if default.is_finite() && (0.0..=MAX_SIZE_M).contains(&default) {
                            default
                        } else {
                            return Err(invalid(
                                "turn_radius_m",
                                "None",
                                format!(
                                    "its default (behavior.turning_radius) is {default}; give \
                                     turn_radius_m"
                                ),
                            ));
                        }
                    }
                },
            })
        }

        /// The largest bounding radius an obstacle drawn from these parameters can have, m.
        fn max_bounding_m(&self) -> f64 {
            let rect = self.rect_side_m.1 * FRAC_1_SQRT_2;
            let rock = self.rocks.as_ref().map_or(0.0, |r| r.radius_m.1);
            self.radius_m.1.max(rect).max(rock)
        }
    }

    fn point(field: &str, p: (f64, f64)) -> Result<DVec2, GeneratorError> {
        if p.0.is_finite() && p.1.is_finite() && p.0.abs() <= MAX_SIZE_M && p.1.abs() <= MAX_SIZE_M
        {
            Ok(DVec2::new(p.0, p.1))
        } else {
            Err(invalid(
                field,
                format!("({}, {})", p.0, p.1),
                format!("coordinates must be finite and within {MAX_SIZE_M} m of the origin"),
            ))
        }
    }

    fn vertex_range(min: usize, max: usize) -> Result<(usize, usize), GeneratorError> {
        let allowed = MIN_ROCK_VERTICES..=MAX_ROCK_VERTICES;
        if !allowed.contains(&min) {
            return Err(invalid(
                "rock_vertices_min",
                min,
                format!("must be {MIN_ROCK_VERTICES} to {MAX_ROCK_VERTICES}"),
            ));
        }
        if !allowed.contains(&max) || max < min {
            return Err(invalid(
                "rock_vertices_max",
                max,
                format!(
                    "must be {MIN_ROCK_VERTICES} to {MAX_ROCK_VERTICES} and >= rock_vertices_min ({min})"
                ),
            ));
        }
        Ok((min, max))
    }

    /// The number of obstacles: `count`, or the density over the box's area (one of the two).
    fn obstacle_count(count: usize, density: f64, side: DVec2) -> Result<usize, GeneratorError> {
        if !(density.is_finite() && density >= 0.0) {
            return Err(invalid(
                "density_per_km2",
                density,
                "must be finite and >= 0",
            ));
        }
        let n = match (count, density > 0.0) {
            (0, false) => {
                return Err(invalid(
                    "count",
                    0,
                    "give count (> 0) or density_per_km2 (> 0)",
                ));
            }
            (n, false) => n,
            (0, true) => {
                let n = (density * side.x * side.y * 1e-6).round();
                if n > MAX_GENERATED_OBSTACLES as f64 {
                    return Err(invalid(
                        "density_per_km2",
                        density,
                        format!(
                            "gives {n} obstacles over the box; at most {MAX_GENERATED_OBSTACLES}"
                        ),
                    ));
                }
                n as usize
            }
            (n, true) => {
                return Err(invalid(
                    "density_per_km2",
                    density,
                    format!("give count ({n}) or density_per_km2, not both"),
                ));
            }
        };
        if n > MAX_GENERATED_OBSTACLES {
            return Err(invalid(
                "count",
                n,
                format!("at most {MAX_GENERATED_OBSTACLES} generated obstacles"),
            ));
        }
        Ok(n)
    }

    /// Square cells of side at least `cell` covering a rectangle of `side`, coarsened until
    /// there are at most `max` of them: (cell side, columns, rows).
    fn cells_over(side: DVec2, cell: f64, max: usize) -> (f64, usize, usize) {
        let mut cell = cell.max((side.x * side.y / max as f64).sqrt());
        loop {
            let nx = ((side.x / cell).ceil() as usize).max(1);
            let ny = ((side.y / cell).ceil() as usize).max(1);
            if nx.saturating_mul(ny) <= max {
                return (cell, nx, ny);
            }
            cell *= 1.25;
        }
    }

    /// A drawn obstacle with its bounding circle.
    struct Candidate {
        obstacle: Obstacle,
        center: DVec2,
        radius: f64,
    }

    /// Draws one obstacle: a kind, a centre in the box, then the kind's sizes.
    fn draw(p: &Params, rng: &mut ChaCha8Rng) -> Result<Candidate, GeneratorError> {
        let kind_u = rng.random::<f64>();
        let center = DVec2::new(
            uniform(rng, p.box_min.x, p.box_max.x),
            uniform(rng, p.box_min.y, p.box_max.y),
        );
        let rock_fraction = p.rocks.as_ref().map_or(0.0, |r| r.fraction);
        let built = if kind_u < p.rect_fraction {
            let size = DVec2::new(
                uniform(rng, p.rect_side_m.0, p.rect_side_m.1),
                uniform(rng, p.rect_side_m.0, p.rect_side_m.1),
            );
            Obstacle::rect(center, size * 0.5, uniform(rng, 0.0, PI))
        } else if let Some(rocks) = p
            .rocks
            .as_ref()
            .filter(|_| kind_u < p.rect_fraction + rock_fraction)
        {
            Obstacle::polygon(&rock(rocks, center, rng))
        } else {
            Obstacle::circle(center, uniform(rng, p.radius_m.0, p.radius_m.1))
        };
        let obstacle = built.map_err(internal)?;
        let (center, radius) = obstacle.bounding_circle();
        Ok(Candidate {
            obstacle,
            center,
            radius,
        })
    }

    /// A rock's outline: vertices at jittered, increasing angles around `center`, each at up
    /// to [`ROCK_IRREGULARITY`] short of the rock's radius. A convex rock is their convex hull;
    /// a concave one keeps them all, with every other vertex (never two side by side) pulled in
    /// past the chord of its two neighbours, a notch of 30-100 % of `depth` of the way from the
    /// chord to the centre. Star-shaped about its centre either way, so always simple.
    fn rock(r: &Rocks, center: DVec2, rng: &mut ChaCha8Rng) -> Vec<DVec2> {
        let radius = uniform(rng, r.radius_m.0, r.radius_m.1);
        let n = rng.random_range(r.vertices.0..=r.vertices.1);
        let concave = rng.random::<f64>() < r.concave_fraction;
        let turn = uniform(rng, 0.0, TAU);
        let step = TAU / n as f64;
        let mut points: Vec<DVec2> = (0..n)
            .map(|k| {
                let angle = turn + step * (k as f64 + uniform(rng, -0.25, 0.25));
                DVec2::from_angle(angle) * radius * (1.0 - ROCK_IRREGULARITY * rng.random::<f64>())
            })
            .collect();
        if concave {
            for k in (1..n - 1).step_by(2) {
                let (a, b) = (points[k - 1], points[k + 1]);
                let ray = points[k].normalize();
                // Where vertex k's ray from the centre crosses its neighbours' chord.
                let chord = a.perp_dot(b - a) / ray.perp_dot(b - a);
                points[k] = ray * chord * (1.0 - r.depth * uniform(rng, 0.3, 1.0));
            }
        } else {
            points = convex_hull(points);
        }
        points.into_iter().map(|p| center + p).collect()
    }

    /// The convex hull of `points`, counter-clockwise (Andrew's monotone chain).
    fn convex_hull(mut points: Vec<DVec2>) -> Vec<DVec2> {
        points.sort_by(|p, q| p.x.total_cmp(&q.x).then(p.y.total_cmp(&q.y)));
        let turn = |o: DVec2, a: DVec2, b: DVec2| (a - o).perp_dot(b - o);
        let mut hull: Vec<DVec2> = Vec::with_capacity(2 * points.len());
        for pass in 0..2 {
            let floor = hull.len();
            let ordered: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
                Box::new(points.iter())
            } else {
                Box::new(points.iter().rev())
            };
            for &p in ordered {
                while hull.len() >= floor + 2
                    && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
                {
                    hull.pop();
                }
                hull.push(p);
            }
            hull.pop();
        }
        hull
    }

    /// A uniform grid of buckets holding obstacle indices by bounding-circle centre: the
    /// neighbours of a candidate in constant time.
    struct Buckets {
        min: DVec2,
        cell: f64,
        nx: usize,
        ny: usize,
        cells: Vec<Vec<u32>>,
    }

    impl Buckets {
        fn new(min: DVec2, max: DVec2, cell: f64) -> Self {
            let side = max - min;
            let (cell, nx, ny) = cells_over(side, cell.max(1e-3), MAX_BUCKETS);
            Self {
                min,
                cell,
                nx,
                ny,
                cells: vec![Vec::new(); nx * ny],
            }
        }

        fn index(&self, v: f64, n: usize) -> usize {
            if v.is_nan() || v <= 0.0 {
                0
            } else {
                ((v / self.cell) as usize).min(n - 1)
            }
        }

        fn insert(&mut self, id: usize, center: DVec2) {
            let i = self.index(center.x - self.min.x, self.nx);
            let j = self.index(center.y - self.min.y, self.ny);
            self.cells[j * self.nx + i].push(id as u32);
        }

        /// Calls `f` with every id whose centre may lie within `reach` of `center`.
        fn near(&self, center: DVec2, reach: f64, mut f: impl FnMut(usize) -> bool) -> bool {
            let (i0, i1) = (
                self.index(center.x - reach - self.min.x, self.nx),
                self.index(center.x + reach - self.min.x, self.nx),
            );
            let (j0, j1) = (
                self.index(center.y - reach - self.min.y, self.ny),
                self.index(center.y + reach - self.min.y, self.ny),
            );
            for j in j0..=j1 {
                for i in i0..=i1 {
                    for &id in &self.cells[j * self.nx + i] {
                        if !f(id as usize) {
                            return false;
                        }
                    }
                }
            }
            true
        }
    }

    /// The obstacles placed so far.
    struct Placed {
        candidates: Vec<Candidate>,
        alive: Vec<bool>,
        buckets: Buckets,
        max_radius: f64,
    }

    impl Placed {
        fn add(&mut self, c: Candidate) {
            self.buckets.insert(self.candidates.len(), c.center);
            self.candidates.push(c);
            self.alive.push(true);
        }
    }

    /// Whether `c` keeps clear of the starts and goal, the listed obstacles and the placed ones.
    /// Whether `c` keeps clear of the starts, the goal, the listed and the placed obstacles; adds
    /// the checks it made to `checks`.
    fn fits(
        p: &Params,
        around: &Surroundings<'_>,
        placed: &Placed,
        c: &Candidate,
        checks: &mut usize,
    ) -> bool {
        *checks += around.starts.len() + 1 + around.listed.len();
        let keep = around
            .starts
            .iter()
            .map(|(_, q)| q.position)
            .chain(std::iter::once(around.goal))
            .all(|q| c.obstacle.distance_to_point(q) >= p.keep_clear_m);
        keep && around
            .listed
            .iter()
            .all(|o| o.distance_to_point(c.center) >= c.radius + p.min_gap_m)
            && placed
                .buckets
                .near(c.center, c.radius + placed.max_radius + p.min_gap_m, |id| {
                    *checks += 1;
                    !placed.alive[id] || {
                        let o = &placed.candidates[id];
                        o.center.distance(c.center) >= o.radius + c.radius + p.min_gap_m
                    }
                })
    }

    /// The path grid: cells tiling exactly the rectangle the path must stay in (so every
    /// cell's centre lies in it), about `clearance / 6` on a side.
    struct Grid {
        min: DVec2,
        /// A cell's sides, m.
        cell: DVec2,
        nx: usize,
        ny: usize,
        /// A disc centred anywhere in a cell whose centre is at least this far from every
        /// obstacle touches none: the clearance plus half the cell's diagonal.
        reach: f64,
    }

    impl Grid {
        fn new(min: DVec2, max: DVec2, clearance: f64) -> Self {
            let side = max - min;
            let (_, nx, ny) =
                cells_over(side, clearance / GRID_CELLS_PER_CLEARANCE, MAX_GRID_CELLS);
            let cell = side / DVec2::new(nx as f64, ny as f64);
            Self {
                min,
                cell,
                nx,
                ny,
                reach: clearance + 0.5 * cell.length(),
            }
        }

        /// A cell's diagonal, m.
        fn diagonal(&self) -> f64 {
            self.cell.length()
        }

        fn len(&self) -> usize {
            self.nx * self.ny
        }

        fn centre(&self, cell: usize) -> DVec2 {
            let (i, j) = (cell % self.nx, cell / self.nx);
            self.min + DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * self.cell
        }

        /// The index along one axis of offset `v` from the grid's corner, clamped to the grid.
        fn axis_index(v: f64, side: f64, n: usize) -> usize {
            if v.is_nan() || v <= 0.0 {
                0
            } else {
                ((v / side) as usize).min(n - 1)
            }
        }

        fn column(&self, x: f64) -> usize {
            Self::axis_index(x - self.min.x, self.cell.x, self.nx)
        }

        fn row(&self, y: f64) -> usize {
            Self::axis_index(y - self.min.y, self.cell.y, self.ny)
        }

        fn cell_of(&self, p: DVec2) -> usize {
            self.row(p.y) * self.nx + self.column(p.x)
        }

        /// Calls `f` with every cell whose centre is closer than `reach` to `o`; stops when it
        /// returns `false`.
        /// How many cells [`Grid::covered_by`] looks at for `o` (at most).
        fn footprint(&self, o: &Obstacle) -> usize {
            let (lo, hi) = o.bounds();
            let side = (hi - lo + DVec2::splat(2.0 * self.reach)) / self.cell + DVec2::splat(2.0);
            let cells = side.x.min(self.nx as f64) * side.y.min(self.ny as f64);
            if cells.is_finite() {
                cells as usize
            } else {
                self.nx * self.ny
            }
        }

        fn covered_by(&self, o: &Obstacle, mut f: impl FnMut(usize) -> bool) -> bool {
            let (lo, hi) = o.bounds();
            let r = DVec2::splat(self.reach);
            let (a, b) = (lo - r, hi + r);
            let max = self.min + DVec2::new(self.nx as f64, self.ny as f64) * self.cell;
            if b.x < self.min.x || b.y < self.min.y || a.x > max.x || a.y > max.y {
                return true;
            }
            for j in self.row(a.y)..=self.row(b.y) {
                for i in self.column(a.x)..=self.column(b.x) {
                    let cell = j * self.nx + i;
                    if within(o, self.centre(cell), self.reach) && !f(cell) {
                        return false;
                    }
                }
            }
            true
        }

        fn neighbours(&self, cell: usize) -> impl Iterator<Item = usize> + use<> {
            let (i, j, nx, ny) = (cell % self.nx, cell / self.nx, self.nx, self.ny);
            [
                (i > 0).then(|| cell - 1),
                (i + 1 < nx).then(|| cell + 1),
                (j > 0).then(|| cell - nx),
                (j + 1 < ny).then(|| cell + nx),
            ]
            .into_iter()
            .flatten()
        }
    }

    /// Whether `p` is nearer than `reach` to `o`: the bounding circle first, a cylinder's
    /// distance directly (the same comparison as `Obstacle::distance_to_point`, without the
    /// general query), the exact distance for the other shapes.
    fn within(o: &Obstacle, p: DVec2, reach: f64) -> bool {
        let (centre, radius) = o.bounding_circle();
        let far = radius + reach;
        if p.distance_squared(centre) >= far * far {
            return false;
        }
        match o.shape() {
            ObstacleShape::Circle { .. } => true,
            _ => o.distance_to_point(p) < reach,
        }
    }

    /// The cells of the grid and what blocks them.
    struct Blocking {
        /// Placed obstacles covering each cell.
        placed: Vec<u32>,
        /// Whether a listed (fixed) obstacle covers the cell.
        fixed: Vec<bool>,
    }

    fn blocking(grid: &Grid, around: &Surroundings<'_>, placed: &Placed) -> Blocking {
        let mut b = Blocking {
            placed: vec![0; grid.len()],
            fixed: vec![false; grid.len()],
        };
        for o in around.listed {
            grid.covered_by(o, |cell| {
                b.fixed[cell] = true;
                true
            });
        }
        for c in &placed.candidates {
            grid.covered_by(&c.obstacle, |cell| {
                b.placed[cell] = b.placed[cell].saturating_add(1);
                true
            });
        }
        b
    }

    /// From the goal's cell, each cell's parent on its cheapest chain, where a step into a cell
    /// costs 1 and a step into a covered cell as much again as the grid's columns and rows: a
    /// chain goes round a covered cell unless the detour is longer than crossing the whole grid.
    /// Cells covered by a listed obstacle are never entered. Dial's algorithm (a ring of
    /// buckets, one per cost), stopped once every start's cell is settled; `None` for a cell no
    /// chain reaches. Deterministic: a bucket is worked first in, first out.
    fn chains_to_goal(
        grid: &Grid,
        blocking: &Blocking,
        goal: usize,
        starts: &[usize],
    ) -> Vec<Option<u32>> {
        let covered_step = grid.nx + grid.ny + 1;
        let ring = covered_step + 1;
        let mut cost = vec![usize::MAX; grid.len()];
        let mut parent = vec![None; grid.len()];
        let mut buckets: Vec<VecDeque<u32>> = vec![VecDeque::new(); ring];
        let mut pending = 1;
        let mut unsettled = starts.len();
        cost[goal] = 0;
        parent[goal] = Some(goal as u32);
        buckets[0].push_back(goal as u32);
        let mut at = 0;
        while pending > 0 && unsettled > 0 {
            let Some(cell) = buckets[at % ring].pop_front() else {
                at += 1;
                continue;
            };
            pending -= 1;
            let cell = cell as usize;
            if cost[cell] != at {
                continue;
            }
            unsettled -= starts.iter().filter(|&&s| s == cell).count();
            for next in grid.neighbours(cell) {
                if blocking.fixed[next] {
                    continue;
                }
                let step = if blocking.placed[next] > 0 {
                    covered_step
                } else {
                    1
                };
                if at + step < cost[next] {
                    cost[next] = at + step;
                    parent[next] = Some(cell as u32);
                    buckets[(at + step) % ring].push_back(next as u32);
                    pending += 1;
                }
            }
        }
        parent
    }

    /// The chain from every start to the goal, its cells marked, the placed obstacles covering
    /// it taken away.
    struct Opened {
        on_path: Vec<bool>,
        removed: usize,
        paths: Vec<Vec<DVec2>>,
        unsmoothed: usize,
    }

    /// Marks the chain from every start to the goal and takes away the placed obstacles
    /// covering it.
    fn open_path(
        p: &Params,
        grid: &Grid,
        around: &Surroundings<'_>,
        placed: &mut Placed,
    ) -> Result<Opened, GeneratorError> {
        let blocking = blocking(grid, around, placed);
        let goal = grid.cell_of(around.goal);
        let start_cells: Vec<usize> = around
            .starts
            .iter()
            .map(|(_, p)| grid.cell_of(p.position))
            .collect();
        let parent = chains_to_goal(grid, &blocking, goal, &start_cells);
        let mut on_path = vec![false; grid.len()];
        let mut removed = 0;
        let mut paths = Vec::with_capacity(around.starts.len());
        let mut unsmoothed = 0;
        for (label, start) in around.starts {
            let mut cell = grid.cell_of(start.position);
            if parent[cell].is_none() || blocking.fixed[cell] || blocking.fixed[goal] {
                return Err(GeneratorError {
                    field: "world.obstacles".to_string(),
                    value: format!("{} obstacles", around.listed.len()),
                    reason: format!(
                        "the listed obstacles leave no way from {label} to the goal for a disc of \
                         clearance_m ({} m)",
                        p.clearance_m
                    ),
                });
            }
            let mut chain = vec![start.position];
            let mut cells = Vec::new();
            loop {
                chain.push(grid.centre(cell));
                cells.push(cell);
                match parent[cell] {
                    Some(up) if up as usize != cell => cell = up as usize,
                    _ => break,
                }
            }
            chain.push(around.goal);
            // The way a vehicle turning no tighter than the radius takes along the chain, where
            // it stays in the rectangle and off the listed obstacles; else the chain itself.
            let smooth = (p.turn_radius_m > 0.0)
                .then(|| {
                    let step = 0.5 * grid.cell.min_element();
                    let max = grid.min + DVec2::new(grid.nx as f64, grid.ny as f64) * grid.cell;
                    (1..=PURSUIT_LOOKAHEADS).find_map(|k| {
                        let lookahead = k as f64 * p.turn_radius_m;
                        pursue(
                            &chain,
                            start.heading,
                            p.turn_radius_m,
                            lookahead,
                            step,
                            (grid.min, max),
                        )
                    })
                })
                .flatten()
                .and_then(|track| {
                    let crossed = cells_along(grid, &track);
                    crossed
                        .iter()
                        .all(|&c| !blocking.fixed[c])
                        .then_some((track, crossed))
                });
            if smooth.is_none() && p.turn_radius_m > 0.0 {
                unsmoothed += 1;
            }
            let (path, crossed) = smooth.unwrap_or((chain, cells));
            for cell in crossed {
                if !on_path[cell] {
                    on_path[cell] = true;
                    if blocking.placed[cell] > 0 {
                        removed += remove_covering(grid, placed, cell);
                    }
                }
            }
            paths.push(path);
        }
        Ok(Opened {
            on_path,
            removed,
            paths,
            unsmoothed,
        })
    }

    /// The track of a vehicle that turns no tighter than `radius` and pursues the point
    /// `lookahead` ahead of it along `chain` (pure pursuit, Coulter 1992), from the chain's first
    /// point on `heading` to its last, in steps of `step`: its heading changes by at most
    /// `step / radius` per step, so it never turns tighter than `radius` (the last step, onto the
    /// chain's end, aside). `None` when it has not arrived within a bounded number of steps (it
    /// circles an end it cannot turn onto) or leaves the rectangle from `lo` to `hi`.
    fn pursue(
        chain: &[DVec2],
        heading: f64,
        radius: f64,
        lookahead: f64,
        step: f64,
        (lo, hi): (DVec2, DVec2),
    ) -> Option<Vec<DVec2>> {
        let mut arc = Vec::with_capacity(chain.len());
        let mut total = 0.0;
        arc.push(0.0);
        for w in chain.windows(2) {
            total += w[0].distance(w[1]);
            arc.push(total);
        }
        let point_at = |s: f64| {
            let k = arc.partition_point(|&a| a <= s).clamp(1, chain.len() - 1);
            let (a, b) = (chain[k - 1], chain[k]);
            let len = arc[k] - arc[k - 1];
            if len > 0.0 {
                a.lerp(b, ((s - arc[k - 1]) / len).clamp(0.0, 1.0))
            } else {
                b
            }
        };
        // The arc length of the chain's point nearest `q` within [from, to].
        let nearest_arc = |q: DVec2, from: f64, to: f64| {
            let mut best = (f64::INFINITY, from);
            for k in arc.partition_point(|&a| a <= from).max(1)..chain.len() {
                if arc[k - 1] > to {
                    break;
                }
                let (a, b) = (chain[k - 1], chain[k]);
                let t = segment_fraction(q, a, b);
                let d = q.distance(a + (b - a) * t);
                if d < best.0 {
                    best = (d, arc[k - 1] + t * (arc[k] - arc[k - 1]));
                }
            }
            best.1.max(from)
        };
        let end = *chain.last()?;
        let max_turn = step / radius;
        let max_steps = (PURSUIT_STEPS_PER_LENGTH * total / step) as usize + PURSUIT_EXTRA_STEPS;
        let (mut at, mut h, mut s) = (chain[0], heading, 0.0);
        let mut track = vec![at];
        for _ in 0..max_steps {
            if at.distance(end) <= step {
                track.push(end);
                return Some(track);
            }
            let aim = point_at((s + lookahead).min(total));
            h += angle_diff(heading_of(aim - at), h).clamp(-max_turn, max_turn);
            at += DVec2::new(h.cos(), h.sin()) * step;
            if !(at.cmpge(lo).all() && at.cmple(hi).all()) {
                return None;
            }
            track.push(at);
            s = nearest_arc(at, s, s + 2.0 * lookahead);
        }
        None
    }

    /// Every cell a point moving along `track` passes through: sampled at a quarter of a cell,
    /// with both cells beside a diagonal step (the corner the track may have cut).
    fn cells_along(grid: &Grid, track: &[DVec2]) -> Vec<usize> {
        let h = 0.25 * grid.cell.min_element();
        let mut cells = Vec::new();
        let mut last: Option<(usize, usize)> = None;
        let mut visit = |q: DVec2, cells: &mut Vec<usize>| {
            let (i, j) = (grid.column(q.x), grid.row(q.y));
            if let Some((pi, pj)) = last {
                if (pi, pj) == (i, j) {
                    return;
                }
                if pi != i && pj != j {
                    cells.push(pj * grid.nx + i);
                    cells.push(j * grid.nx + pi);
                }
            }
            cells.push(j * grid.nx + i);
            last = Some((i, j));
        };
        for w in track.windows(2) {
            let n = (w[0].distance(w[1]) / h).ceil().max(1.0) as usize;
            for k in 0..n {
                visit(w[0].lerp(w[1], k as f64 / n as f64), &mut cells);
            }
        }
        if let Some(&q) = track.last() {
            visit(q, &mut cells);
        }
        cells
    }

    /// Takes away the placed obstacles covering `cell`; returns how many.
    fn remove_covering(grid: &Grid, placed: &mut Placed, cell: usize) -> usize {
        let centre = grid.centre(cell);
        let mut hits = Vec::new();
        placed
            .buckets
            .near(centre, grid.reach + placed.max_radius, |id| {
                if placed.alive[id]
                    && placed.candidates[id].obstacle.distance_to_point(centre) < grid.reach
                {
                    hits.push(id);
                }
                true
            });
        for &id in &hits {
            placed.alive[id] = false;
        }
        hits.len()
    }

    /// Draws until `placed` holds `target` live obstacles that fit (and cover no cell of
    /// `on_path`, when given): at most [`PLACEMENT_ATTEMPTS_PER_OBSTACLE`] draws per obstacle,
    /// [`MAX_PLACEMENT_MISSES`] failed draws in a row, [`MAX_PLACEMENT_ATTEMPTS`] draws and
    /// [`MAX_PLACEMENT_CHECKS`] checks in all, counted in `drawn` (draws, checks) across calls.
    fn place(
        p: &Params,
        around: &Surroundings<'_>,
        rng: &mut ChaCha8Rng,
        placed: &mut Placed,
        wanted: usize,
        path: Option<(&Grid, &[bool])>,
        drawn: &mut (usize, usize),
    ) -> Result<(), GeneratorError> {
        let budget = PLACEMENT_ATTEMPTS_PER_OBSTACLE.saturating_mul(wanted.max(1));
        let mut done = 0;
        let mut attempts = 0;
        let mut misses = 0;
        while done < wanted {
            if attempts >= budget
                || misses >= MAX_PLACEMENT_MISSES
                || drawn.0 >= MAX_PLACEMENT_ATTEMPTS
                || drawn.1 >= MAX_PLACEMENT_CHECKS
            {
                let live = placed.alive.iter().filter(|&&a| a).count();
                return Err(invalid(
                    "count",
                    p.count,
                    format!(
                        "only {live} obstacles fit the box with these keep_clear_m and min_gap_m{} \
                         ({attempts} draws)",
                        if path.is_some() {
                            " beside a path of clearance_m"
                        } else {
                            ""
                        }
                    ),
                ));
            }
            attempts += 1;
            drawn.0 += 1;
            drawn.1 += 1;
            let c = draw(p, rng)?;
            let off_path = path.is_none_or(|(grid, on_path)| {
                drawn.1 += grid.footprint(&c.obstacle);
                grid.covered_by(&c.obstacle, |cell| !on_path[cell])
            });
            if off_path && fits(p, around, placed, &c, &mut drawn.1) {
                placed.add(c);
                done += 1;
                misses = 0;
            } else {
                misses += 1;
            }
        }
        Ok(())
    }

    /// The rectangle the path is guaranteed in: the box, every start and the goal.
    fn domain(p: &Params, around: &Surroundings<'_>) -> (DVec2, DVec2) {
        around
            .starts
            .iter()
            .map(|(_, q)| q.position)
            .chain([around.goal])
            .fold((p.box_min, p.box_max), |(lo, hi), q| (lo.min(q), hi.max(q)))
    }

    pub(super) fn generate(
        p: &Params,
        around: &Surroundings<'_>,
    ) -> Result<Generated, GeneratorError> {
        let (domain_min, domain_max) = domain(p, around);
        let grid = Grid::new(domain_min, domain_max, p.clearance_m);
        let needed = p.clearance_m + grid.diagonal();
        if p.keep_clear_m < needed {
            return Err(invalid(
                "keep_clear_m",
                p.keep_clear_m,
                format!(
                    "must be at least clearance_m + the path grid's cell diagonal = {needed:.2} m, \
                     so the starts' and the goal's cells are free"
                ),
            ));
        }
        let mut rng = world_rng(p.seed, p.seed_from_run, around.run_seed)?;
        let max_radius = p.max_bounding_m();
        let mut placed = Placed {
            candidates: Vec::with_capacity(p.count),
            alive: Vec::with_capacity(p.count),
            buckets: Buckets::new(p.box_min, p.box_max, 2.0 * max_radius + p.min_gap_m),
            max_radius,
        };
        let mut drawn = (0, 0);
        place(p, around, &mut rng, &mut placed, p.count, None, &mut drawn)?;
        let opened = open_path(p, &grid, around, &mut placed)?;
        let moved = opened.removed;
        place(
            p,
            around,
            &mut rng,
            &mut placed,
            moved,
            Some((&grid, &opened.on_path)),
            &mut drawn,
        )?;
        let obstacles = placed
            .candidates
            .into_iter()
            .zip(placed.alive)
            .filter_map(|(c, alive)| alive.then_some(c.obstacle))
            .collect();
        Ok(Generated {
            obstacles,
            current: None,
            layout: Layout::Scatter(ScatterLayout {
                domain_min,
                domain_max,
                cell_m: grid.cell,
                clearance_m: p.clearance_m,
                moved,
                turn_radius_m: p.turn_radius_m,
                paths: opened.paths,
                unsmoothed: opened.unsmoothed,
            }),
        })
    }
}
