//! The forward-looking sonar (paper §1, Fig. 1): a fan of beams split into N sectors, cast against
//! the true world and the other vehicles' hulls, with optional seeded range noise, dropout and
//! clutter.
//!
//! Sector i (0-based here, i + 1 in the paper) spans body bearings
//! `[+h - w i, +h - w (i + 1))`, port to starboard, with `h` half the opening and `w = opening / N`;
//! its representative bearing is the middle. Each sector holds `beams_per_sector` beams at the
//! middles of equal sub-intervals, so with an odd count one beam lies on the sector's heading.
//!
//! The scan culls once: the broad phase gives the obstacles in the fan's bounding box, each
//! obstacle's bounding circle gives the angular interval of beams it can hit, and each beam is cast
//! only against the obstacles whose interval covers it.

use std::f64::consts::{PI, TAU};
use std::ops::Range;

use rand::{Rng, RngExt};
use rand_distr::{Distribution, Normal};

use crate::body::VehicleHull;
use crate::math::{DVec2, Pose, approx_atan2, heading_vector, wrap_angle};
use crate::world::World;

/// The most sectors a fan is divided into: far more than any forward-looking sonar resolves
/// (the paper's N is 64), and a bound on the work per ping.
pub const MAX_SECTORS: usize = 1024;
/// The most beams cast per sector.
pub const MAX_BEAMS_PER_SECTOR: usize = 64;
/// The longest sonar range, m (the working range of coordinates is far larger, so a ping never
/// reaches past it).
pub const MAX_RANGE_M: f64 = 100_000.0;

/// Why a sonar or sector configuration was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SonarError {
    /// The opening angle is not in (0, 360] degrees.
    #[error("opening must be in (0, 360] degrees, got {degrees} degrees")]
    Opening {
        /// The opening given, in degrees.
        degrees: f64,
    },
    /// A count (sectors, beams per sector) is zero or above its limit.
    #[error("{field} must be a whole number from 1 to {max}, got {value}")]
    Count {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: usize,
        /// The largest allowed.
        max: usize,
    },
    /// A distance is not positive, finite and at most [`MAX_RANGE_M`].
    #[error("{field} must be a positive distance of at most {MAX_RANGE_M} m, got {value} m")]
    Distance {
        /// The offending field.
        field: &'static str,
        /// Its value in metres.
        value: f64,
    },
    /// A noise parameter is out of its range.
    #[error("{field} must be {expected}, got {value}")]
    Noise {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The admissible range, in words.
        expected: &'static str,
    },
}

/// How the fan is divided: opening angle and number of sectors (the paper's N).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SectorLayout {
    opening: f64,
    count: usize,
}

impl SectorLayout {
    /// A layout of `count` sectors over `opening` radians, `0 < opening <= 2 pi`.
    pub fn new(opening: f64, count: usize) -> Result<Self, SonarError> {
        if !(opening.is_finite() && opening > 0.0 && opening <= TAU + 1e-12) {
            return Err(SonarError::Opening {
                degrees: opening.to_degrees(),
            });
        }
        if !(1..=MAX_SECTORS).contains(&count) {
            return Err(SonarError::Count {
                field: "sectors",
                value: count,
                max: MAX_SECTORS,
            });
        }
        Ok(Self {
            opening: opening.min(TAU),
            count,
        })
    }

    /// The fan's total opening, rad.
    pub fn opening(&self) -> f64 {
        self.opening
    }

    /// Number of sectors N.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Angular width of one sector, rad.
    pub fn sector_width(&self) -> f64 {
        self.opening / self.count as f64
    }

    /// Representative bearing of sector `i` (0-based) relative to the heading, rad:
    /// `+h - w (i + 1/2)`, so sector 0 is the port-most.
    pub fn sector_bearing(&self, i: usize) -> f64 {
        0.5 * self.opening - self.sector_width() * (i as f64 + 0.5)
    }

    /// The sector whose interval `[+h - w i, +h - w (i + 1))` contains the body bearing, if any.
    pub fn sector_of_bearing(&self, bearing_in_body: f64) -> Option<usize> {
        let b = wrap_angle(bearing_in_body);
        let from_port = 0.5 * self.opening - b; // in [0, opening) inside the fan
        if !(0.0..self.opening).contains(&from_port) {
            // A full circle has its seam behind the vehicle: fold it back in.
            if self.opening >= TAU && from_port < 0.0 {
                return Some(0);
            }
            return None;
        }
        Some(((from_port / self.sector_width()) as usize).min(self.count - 1))
    }
}

/// Optional imperfections of the sonar. All zero means an ideal sensor.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SonarNoise {
    /// Standard deviation of Gaussian range noise on each return, m (typical 0.1–0.5).
    pub range_sigma: f64,
    /// Probability that a beam's return is lost, in [0, 1] (typical 0.01).
    pub dropout_probability: f64,
    /// Probability that a beam reports a false return at a uniform range short of its true one,
    /// in [0, 1] (typical 0.005).
    pub clutter_probability: f64,
}

/// The sonar as configured by a user; validated into a [`Sonar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarConfig {
    /// Horizontal opening, rad (130 deg for the paper's sonar).
    pub opening: f64,
    /// Maximum range D1, m.
    pub max_range: f64,
    /// Number of sectors N the planner evaluates.
    pub sectors: usize,
    /// Beams cast per sector (3 is a good default; odd puts a beam on each sector heading).
    pub beams_per_sector: usize,
    /// Imperfections; `SonarNoise::default()` is ideal.
    pub noise: SonarNoise,
}

impl Default for SonarConfig {
    fn default() -> Self {
        Self {
            opening: 130f64.to_radians(),
            max_range: 60.0,
            sectors: 64,
            beams_per_sector: 3,
            noise: SonarNoise::default(),
        }
    }
}

impl SonarConfig {
    /// A preset like a Blueview P900-130: 130 deg opening, 100 m range.
    pub fn p900_130() -> Self {
        Self {
            max_range: 100.0,
            ..Self::default()
        }
    }
}

/// A validated sonar model.
#[derive(Debug, Clone)]
pub struct Sonar {
    layout: SectorLayout,
    max_range: f64,
    beams_per_sector: usize,
    noise: SonarNoise,
    /// Beam bearings in the body frame, port to starboard.
    beam_bearings: Vec<f64>,
    /// Their unit vectors in the body frame, so a scan rotates them instead of calling sin/cos.
    beam_dirs_in_body: Vec<DVec2>,
    /// The fan's port and starboard edges as unit vectors in the body frame.
    edges_in_body: [DVec2; 2],
    normal: Option<Normal<f64>>,
}

impl Sonar {
    /// Validates the configuration.
    pub fn new(config: SonarConfig) -> Result<Self, SonarError> {
        let layout = SectorLayout::new(config.opening, config.sectors)?;
        if !(config.max_range.is_finite()
            && config.max_range > 0.0
            && config.max_range <= MAX_RANGE_M)
        {
            return Err(SonarError::Distance {
                field: "max_range",
                value: config.max_range,
            });
        }
        if !(1..=MAX_BEAMS_PER_SECTOR).contains(&config.beams_per_sector) {
            return Err(SonarError::Count {
                field: "beams_per_sector",
                value: config.beams_per_sector,
                max: MAX_BEAMS_PER_SECTOR,
            });
        }
        let n = config.noise;
        if !(n.range_sigma.is_finite() && n.range_sigma >= 0.0) {
            return Err(SonarError::Noise {
                field: "noise.range_sigma",
                value: n.range_sigma,
                expected: "a finite standard deviation >= 0 m",
            });
        }
        for (field, value) in [
            ("noise.dropout_probability", n.dropout_probability),
            ("noise.clutter_probability", n.clutter_probability),
        ] {
            if !(0.0..=1.0).contains(&value) {
                return Err(SonarError::Noise {
                    field,
                    value,
                    expected: "a probability in [0, 1]",
                });
            }
        }
        let beams = config.sectors * config.beams_per_sector;
        let beam_width = layout.opening() / beams as f64;
        let beam_bearings: Vec<f64> = (0..beams)
            .map(|k| 0.5 * layout.opening() - beam_width * (k as f64 + 0.5))
            .collect();
        let beam_dirs_in_body = beam_bearings.iter().map(|&b| heading_vector(b)).collect();
        let normal = if n.range_sigma > 0.0 {
            Normal::new(0.0, n.range_sigma).ok()
        } else {
            None
        };
        Ok(Self {
            layout,
            max_range: config.max_range,
            beams_per_sector: config.beams_per_sector,
            noise: n,
            beam_bearings,
            beam_dirs_in_body,
            edges_in_body: [
                heading_vector(0.5 * layout.opening()),
                heading_vector(-0.5 * layout.opening()),
            ],
            normal,
        })
    }

    /// The sector layout (opening, N).
    pub fn layout(&self) -> SectorLayout {
        self.layout
    }

    /// Maximum range D1, m.
    pub fn max_range(&self) -> f64 {
        self.max_range
    }

    /// Beams per sector.
    pub fn beams_per_sector(&self) -> usize {
        self.beams_per_sector
    }

    /// Bearings of all beams in the body frame, port to starboard, rad.
    pub fn beam_bearings(&self) -> &[f64] {
        &self.beam_bearings
    }

    /// Scans from `pose` and returns a fresh [`Scan`]. See [`Sonar::scan_into`].
    pub fn scan<R: Rng + ?Sized>(
        &self,
        world: &World,
        others: &[VehicleHull],
        pose: &Pose,
        rng: &mut R,
    ) -> Scan {
        let mut scan = Scan::default();
        self.scan_into(world, others, pose, rng, &mut scan);
        scan
    }

    /// Scans from `pose` against the world's obstacles and the other vehicles' hulls, writing into
    /// `out` (its buffers are reused, so a steady loop allocates nothing). `rng` is drawn from only
    /// when noise is configured.
    pub fn scan_into<R: Rng + ?Sized>(
        &self,
        world: &World,
        others: &[VehicleHull],
        pose: &Pose,
        rng: &mut R,
        out: &mut Scan,
    ) {
        let beams = self.beam_bearings.len();
        out.pose = *pose;
        out.blind = false;
        out.max_range = self.max_range;
        out.layout = Some(self.layout);
        out.beams_per_sector = self.beams_per_sector;
        out.beam_ranges.clear();
        out.beam_ranges.resize(beams, self.max_range);
        out.beam_hit.clear();
        out.beam_hit.resize(beams, false);
        let world_from_body = heading_vector(pose.heading);
        let origin = pose.position;
        let dirs = &self.beam_dirs_in_body;
        let (mins, maxs) = self.fan_bounds(origin, pose.heading, world_from_body);
        world.for_each_in_box(mins, maxs, |_, obstacle| {
            let (center, radius) = obstacle.bounding_circle();
            let rays = obstacle.rays_from(origin);
            let cast = |span: Range<usize>| {
                rays.cast_beams(
                    world_from_body,
                    &dirs[span.clone()],
                    &mut out.beam_ranges[span.clone()],
                    &mut out.beam_hit[span],
                );
            };
            // A long wall's bounding circle holds the vehicle, and would have every beam cast at
            // it; its corners say which beams can reach it at all.
            match obstacle
                .convex_corners()
                .and_then(|corners| corner_interval(origin, world_from_body, corners, obstacle))
            {
                Some((bearing, half)) if self.within_reach(origin, center, radius) => {
                    self.for_each_in_interval(bearing, half, cast)
                }
                Some(_) => {}
                None => self.for_each_covered(origin, world_from_body, center, radius, cast),
            }
        });
        for hull in others {
            let (center, radius) = hull.bounding_circle();
            self.for_each_covered(origin, world_from_body, center, radius, |span| {
                for k in span {
                    let dir = world_from_body.rotate(dirs[k]);
                    if let Some(range) = hull.cast_ray(origin, dir, out.beam_ranges[k]) {
                        out.beam_ranges[k] = range.min(out.beam_ranges[k]);
                        out.beam_hit[k] = true;
                    }
                }
            });
        }
        self.apply_noise(rng, out);
        out.finish(world_from_body, dirs);
    }

    /// The world-frame box around the fan (apex, both edge ends, and the arc's extreme points
    /// inside the fan): every beam lies in it, and it is much smaller than the range square.
    fn fan_bounds(&self, origin: DVec2, heading: f64, world_from_body: DVec2) -> (DVec2, DVec2) {
        let half = 0.5 * self.layout.opening();
        let r = self.max_range;
        let (mut lo, mut hi) = (origin, origin);
        let mut include = |p: DVec2| {
            lo = lo.min(p);
            hi = hi.max(p);
        };
        for edge in self.edges_in_body {
            include(origin + world_from_body.rotate(edge) * r);
        }
        let axes = [
            (0.0, DVec2::X),
            (0.5 * PI, DVec2::Y),
            (PI, DVec2::NEG_X),
            (-0.5 * PI, DVec2::NEG_Y),
        ];
        for (angle, axis) in axes {
            if wrap_angle(angle - heading).abs() <= half + 1e-9 {
                include(origin + axis * r);
            }
        }
        // Padding absorbs the rounding of the edge directions.
        let pad = DVec2::splat(1e-6 * (r + 1.0));
        (lo - pad, hi + pad)
    }

    /// Calls `cast` with the spans of beams that can meet a body bounded by the circle (`center`,
    /// `radius`). The interval is found with a polynomial arctangent and widened by more than its
    /// error, so it holds every beam the exact tangents would (extra beams miss, changing nothing).
    fn for_each_covered(
        &self,
        origin: DVec2,
        world_from_body: DVec2,
        center: DVec2,
        radius: f64,
        mut cast: impl FnMut(Range<usize>),
    ) {
        let to_center = center - origin;
        let dist2 = to_center.length_squared();
        if !self.within_reach(origin, center, radius) {
            return;
        }
        let beams = self.beam_bearings.len();
        // Inside (or within rounding of) the bounding circle every beam may hit.
        let inside = radius * (1.0 + 1e-9);
        if dist2 <= inside * inside {
            cast(0..beams);
            return;
        }
        let (c, s) = (world_from_body.x, world_from_body.y);
        let forward = c * to_center.x + s * to_center.y;
        let port = c * to_center.y - s * to_center.x;
        let bearing = approx_atan2(port, forward);
        let half = approx_atan2(radius, (dist2 - radius * radius).sqrt()) + ANGLE_MARGIN;
        self.for_each_in_interval(bearing, half, cast);
    }

    /// Whether a body bounded by the circle (`center`, `radius`) may come within range.
    fn within_reach(&self, origin: DVec2, center: DVec2, radius: f64) -> bool {
        let reach = self.max_range + radius;
        center.distance_squared(origin) <= reach * reach * (1.0 + 1e-9)
    }

    /// Casts the beams whose bearing (body frame) lies within `half` of `bearing`, widened by
    /// nothing more: the caller's interval already holds its margin.
    fn for_each_in_interval(&self, bearing: f64, half: f64, mut cast: impl FnMut(Range<usize>)) {
        let beams = self.beam_bearings.len();
        let inv_beam_width = beams as f64 / self.layout.opening();
        let half_opening = 0.5 * self.layout.opening();
        let last_beam = beams as f64 - 1.0;
        let mut cast_image = |shift: f64| {
            let lo = bearing - half + shift;
            let hi = bearing + half + shift;
            // Beam k sits at bearing h - w (k + 1/2): k = (h - b) / w - 1/2.
            let k_first = ceil_clamped((half_opening - hi) * inv_beam_width - 0.5, last_beam);
            let k_last = floor_clamped((half_opening - lo) * inv_beam_width - 0.5, last_beam);
            if k_first <= k_last {
                cast(k_first as usize..k_last as usize + 1);
            }
        };
        // The fan lies in [-pi, pi]; an interval past the seam also shows at its other image.
        cast_image(0.0);
        if bearing + half > PI {
            cast_image(-TAU);
        }
        if bearing - half < -PI {
            cast_image(TAU);
        }
    }

    fn apply_noise<R: Rng + ?Sized>(&self, rng: &mut R, out: &mut Scan) {
        let n = self.noise;
        if n.range_sigma == 0.0 && n.dropout_probability == 0.0 && n.clutter_probability == 0.0 {
            return;
        }
        for k in 0..out.beam_ranges.len() {
            if out.beam_hit[k] {
                if n.dropout_probability > 0.0 && rng.random_bool(n.dropout_probability) {
                    out.beam_hit[k] = false;
                    out.beam_ranges[k] = self.max_range;
                } else if let Some(normal) = &self.normal {
                    let noisy = out.beam_ranges[k] + normal.sample(rng);
                    out.beam_ranges[k] = noisy.clamp(0.0, self.max_range);
                }
            }
            if n.clutter_probability > 0.0 && rng.random_bool(n.clutter_probability) {
                out.beam_ranges[k] *= rng.random::<f64>();
                out.beam_hit[k] = true;
            }
        }
    }
}

/// One sonar ping: per-beam ranges, per-sector minimum ranges D_i and the returns in world frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Scan {
    /// Where the sonar was, and which way it looked.
    pub pose: Pose,
    /// D1, m: the range reported by a beam without a return.
    pub max_range: f64,
    /// Per-beam range, m, port to starboard; `max_range` when the beam saw nothing.
    pub beam_ranges: Vec<f64>,
    /// Per beam: whether it returned an echo.
    pub beam_hit: Vec<bool>,
    /// Per-sector D_i, m: the minimum over the sector's beams.
    pub sector_ranges: Vec<f64>,
    /// The returns in the world frame, in beam order.
    pub hits: Vec<SonarHit>,
    /// The sonar was blind (a blackout): no beam could return, which is not open water. A
    /// vehicle knows when its sonar fails.
    pub blind: bool,
    layout: Option<SectorLayout>,
    beams_per_sector: usize,
    /// Each beam's unit direction in the world frame, as it was cast.
    beam_dirs_in_world: Vec<DVec2>,
}

/// One echo.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SonarHit {
    /// Index of the beam that saw it.
    pub beam: usize,
    /// Range along the beam, m.
    pub range: f64,
    /// Where it is, world frame.
    pub point_in_world: DVec2,
}

impl Scan {
    /// The sector layout of the sonar that made this scan (`None` for an empty default scan).
    pub fn layout(&self) -> Option<SectorLayout> {
        self.layout
    }

    /// Each beam's unit direction in the world frame, port to starboard, exactly as it was cast
    /// (a return is `pose.position + dir * range`); empty for a scan no [`Sonar`] made. With the
    /// ranges, these are the water the ping saw free: each beam's segment up to its range.
    pub fn beam_dirs_in_world(&self) -> &[DVec2] {
        &self.beam_dirs_in_world
    }

    /// The scan of a blind sonar at the same pose: every beam without a return, and
    /// [`Scan::blind`] set (a blackout).
    pub fn blank(&mut self) {
        self.blind = true;
        self.beam_ranges.fill(self.max_range);
        self.beam_hit.fill(false);
        self.sector_ranges.fill(self.max_range);
        self.hits.clear();
    }

    /// The same ping as a vehicle that believes it was at `believed` places it: every return
    /// and beam direction moved with the pose from [`Scan::pose`] to `believed` (ranges are what
    /// the sonar measured, so they stay). A navigation error so displaces what the vehicle maps.
    pub fn reframe(&mut self, believed: &Pose) {
        let from = self.pose;
        let turn = DVec2::from_angle(believed.heading - from.heading);
        for hit in &mut self.hits {
            hit.point_in_world =
                believed.position + turn.rotate(hit.point_in_world - from.position);
        }
        for dir in &mut self.beam_dirs_in_world {
            *dir = turn.rotate(*dir);
        }
        self.pose = *believed;
    }

    /// Whether any beam returned an echo: the paper's "obstacle in the field of view".
    pub fn sees_anything(&self) -> bool {
        !self.hits.is_empty()
    }

    /// The range measured along a world heading, if it lies inside the fan: the D_i of the sector
    /// containing it.
    pub fn range_along(&self, heading_in_world: f64) -> Option<f64> {
        let layout = self.layout?;
        let sector = layout.sector_of_bearing(heading_in_world - self.pose.heading)?;
        self.sector_ranges.get(sector).copied()
    }

    /// Per-sector minima and the returns in the world frame; a beam's world direction is
    /// `world_from_body.rotate(dirs_in_body[k])`, as it was cast.
    fn finish(&mut self, world_from_body: DVec2, dirs_in_body: &[DVec2]) {
        let Some(layout) = self.layout else { return };
        let per = self.beams_per_sector.max(1);
        debug_assert_eq!(self.beam_ranges.len(), layout.count() * per);
        self.sector_ranges.clear();
        self.hits.clear();
        self.beam_dirs_in_world.clear();
        self.beam_dirs_in_world
            .extend(dirs_in_body.iter().map(|&d| world_from_body.rotate(d)));
        let origin = self.pose.position;
        // Chunks, not an index modulo beams-per-sector: that division dominated the loop; three
        // beams (the default) unrolled, the same fold from infinity.
        let ranges = &self.beam_ranges;
        if per == 3 {
            self.sector_ranges.extend(
                ranges
                    .chunks_exact(3)
                    .map(|b| f64::INFINITY.min(b[0]).min(b[1]).min(b[2])),
            );
        } else {
            self.sector_ranges.extend(
                ranges
                    .chunks_exact(per)
                    .map(|b| b.iter().copied().fold(f64::INFINITY, f64::min)),
            );
        }
        // Returns come in runs (a body covers neighbouring beams): find each run, then copy it out
        // with one reservation instead of a test and a push per beam.
        let hit = &self.beam_hit;
        let mut from = 0;
        while let Some(start) = hit[from..].iter().position(|&h| h).map(|n| from + n) {
            let end = hit[start..]
                .iter()
                .position(|&h| !h)
                .map_or(hit.len(), |n| start + n);
            let run = ranges[start..end]
                .iter()
                .zip(&self.beam_dirs_in_world[start..end]);
            self.hits
                .extend(run.enumerate().map(|(i, (&range, &dir))| SonarHit {
                    beam: start + i,
                    range,
                    point_in_world: origin + dir * range,
                }));
            from = end;
        }
    }
}

/// The body-frame bearing interval (middle, half-width with margin) in which a convex body with
/// these `corners` lies as seen from `origin`, or `None` when the origin is inside or on it (every
/// beam may meet it then). Outside a convex body, all of it lies within less than half a turn of
/// the bearing of its centroid, so the corners' bearings relative to that one bound it.
fn corner_interval(
    origin: DVec2,
    world_from_body: DVec2,
    corners: &[DVec2],
    obstacle: &crate::shape::Obstacle,
) -> Option<(f64, f64)> {
    if obstacle.contains(origin) {
        return None;
    }
    let centroid = corners.iter().copied().sum::<DVec2>() / corners.len() as f64;
    let toward = centroid - origin;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &corner in corners {
        let v = corner - origin;
        let relative = approx_atan2(toward.perp_dot(v), toward.dot(v));
        lo = lo.min(relative);
        hi = hi.max(relative);
    }
    // Too near half a turn (the origin on the boundary, give or take rounding), or not a
    // number: no bound.
    let span = hi - lo;
    if span.is_nan() || span >= PI - 1e-3 {
        return None;
    }
    let (c, s) = (world_from_body.x, world_from_body.y);
    let forward = c * toward.x + s * toward.y;
    let port = c * toward.y - s * toward.x;
    let middle = approx_atan2(port, forward) + 0.5 * (lo + hi);
    // Two approximations add up: the margin covers twice the error of each.
    Some((middle, 0.5 * (hi - lo) + 2.0 * ANGLE_MARGIN))
}

/// More than twice the error of [`approx_atan2`] (bearing and half-width) plus rounding, rad; about
/// 1% of a beam's width at the default 192 beams over 130 deg.
const ANGLE_MARGIN: f64 = 1e-4;

/// `ceil(x)` as a beam index in `[0, last]`, or -1 (empty) below; no libm call.
#[inline]
fn ceil_clamped(x: f64, last: f64) -> i64 {
    let x = x.clamp(-1.0, last + 1.0);
    let t = x as i64;
    if (t as f64) < x { t + 1 } else { t.max(0) }
}

/// `floor(x)` as a beam index in `[0, last]`, or -1 (empty) below; no libm call.
#[inline]
fn floor_clamped(x: f64, last: f64) -> i64 {
    let x = x.clamp(-1.0, last);
    let t = x as i64;
    if (t as f64) > x { t - 1 } else { t }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn approx_atan2_is_within_its_margin() {
        let mut worst: f64 = 0.0;
        let n = 400_000;
        for i in 0..n {
            let a = -PI + TAU * (i as f64 + 0.5) / n as f64;
            for r in [1e-3, 1.0, 7e4] {
                let (y, x) = (r * a.sin(), r * a.cos());
                worst = worst.max((approx_atan2(y, x) - y.atan2(x)).abs());
            }
        }
        assert!(worst < 2e-5, "{worst}");
        assert!(2.0 * worst < 0.5 * ANGLE_MARGIN);
        assert_eq!(approx_atan2(0.0, 0.0), 0.0);
        assert_eq!(approx_atan2(0.0, -1.0), PI);
    }
}
