//! The water a ping saw free, and convex pieces that keep out of it.
//!
//! Every beam of a ping crossed open water from the sonar up to its range: to its return, or to
//! the maximum range when it had none (a beam whose return is a known vehicle crossed water up to
//! that vehicle). The convex hull of the returns along a bent, stepped or concave wall would
//! reach across such segments and put an obstacle where the sonar saw none, so a set of points is
//! split ([`split_into`]) until no free segment runs through the interior of any piece farther
//! than [`free_water_allowance`] (a quarter metre near the sonar, a beam spacing far out); each
//! piece is still the minimum convex polygon of its own points.

use std::f64::consts::{PI, TAU};
use std::ops::Range;

use crate::hull::{Hull, HullScratch};
use crate::math::{DVec2, approx_atan2, heading_vector};
use crate::sonar::Scan;

/// How far a free beam segment may run through a hull's interior near the sonar, m; farther out,
/// see [`free_water_allowance`].
///
/// An ideal ping of a straight wall or of a convex obstacle seen from outside gives hulls that
/// free segments only touch (a rounding's worth inside), so this only decides how deep a concave
/// turn must be before its returns are split: a quarter metre is far below the safety distances
/// the pilots keep (10 m), and above the jitter of a typical range noise (0.05 m); a noisier sonar
/// splits walls into more pieces, none of them wrong.
pub const FREE_WATER_TOLERANCE: f64 = 0.25;

/// How far a free segment may run through a hull's interior when it enters it `range_m` from the
/// sonar, whose beams are `beam_width` apart (rad), m: [`FREE_WATER_TOLERANCE`], or one beam
/// spacing at that range when wider (0.7 m at 60 m for 192 beams over 130 deg).
///
/// An inside corner that falls between two beams is cut by the edge joining their returns, about
/// a beam spacing deep: the ping cannot tell that corner from the cut one, and holding it to less
/// would only split off a sliver of two returns at every far corner. The clustering's adaptive
/// breakpoint grows with range for the same reason.
pub fn free_water_allowance(range_m: f64, beam_width: f64) -> f64 {
    FREE_WATER_TOLERANCE.max(range_m * beam_width)
}

/// Points this close to a splitting beam's line (m) lie on it and go to both sides: the split
/// return itself, which must end both pieces so that they touch.
const ON_LINE: f64 = 1e-9;

/// Widening of a hull's bearing interval, rad: more than [`approx_atan2`]'s error.
const ANGLE_MARGIN: f64 = 1e-4;

/// The free segments of one ping, beam by beam (borrowed from its scan).
#[derive(Debug)]
pub(crate) struct FreeSpace<'s> {
    origin: DVec2,
    /// World from body, as a unit vector: bearings of points in the body frame.
    facing: DVec2,
    half_opening: f64,
    beam_width: f64,
    inv_beam_width: f64,
    /// Whether a beam's bearing interval can be found for a hull (the fan spans at most half a
    /// turn, so a hull the sonar sees over less than half a turn meets it in one interval).
    narrow_fan: bool,
    /// Longest free segment, m: a hull farther than this from the origin meets none.
    reach: f64,
    dirs: &'s [DVec2],
    lengths: &'s [f64],
    hit: &'s [bool],
    /// Known vehicles: returns within the radius of these are theirs, not obstacles'.
    exclude: &'s [DVec2],
    exclude_radius2: f64,
    buffers: &'s mut FreeBuffers,
}

/// What [`FreeSpace`] keeps between pings.
#[derive(Debug, Clone, Default)]
pub(crate) struct FreeBuffers {
    /// Buffers of [`FreeSpace::worst`]: each vertex's position in beams, each beam's span inside.
    positions: Vec<f64>,
    spans: Vec<(f64, f64)>,
}

impl<'s> FreeSpace<'s> {
    /// The free segments of `scan`, the returns within `radius` of `exclude` (known vehicles)
    /// ending their beams without counting as obstacles. A scan no sonar made (without beam
    /// directions) gives none: nothing is split or refused for it.
    pub(crate) fn new(
        scan: &'s Scan,
        exclude: &'s [DVec2],
        radius: f64,
        buffers: &'s mut FreeBuffers,
    ) -> Self {
        let mut dirs = scan.beam_dirs_in_world();
        let opening = scan.layout().map_or(0.0, |l| l.opening());
        if dirs.len() != scan.beam_ranges.len()
            || dirs.len() != scan.beam_hit.len()
            || opening == 0.0
        {
            dirs = &[];
        }
        let beams = dirs.len().max(1) as f64;
        Self {
            origin: scan.pose.position,
            facing: heading_vector(scan.pose.heading),
            half_opening: 0.5 * opening,
            beam_width: opening / beams,
            inv_beam_width: beams / opening.max(f64::MIN_POSITIVE),
            narrow_fan: opening <= PI,
            // No range exceeds the maximum (noise is clamped to it).
            reach: scan.max_range,
            dirs,
            lengths: &scan.beam_ranges[..dirs.len()],
            hit: &scan.beam_hit[..dirs.len()],
            exclude,
            exclude_radius2: radius * radius,
            buffers,
        }
    }

    /// Whether the ping gave no free segments (nothing to respect).
    pub(crate) fn is_empty(&self) -> bool {
        self.dirs.is_empty()
    }

    /// Where beam `k` ends when that is an obstacle's return (not a known vehicle's): the return
    /// itself, to the bit.
    fn obstacle_return(&self, k: usize) -> Option<DVec2> {
        let p = self.origin + self.dirs[k] * self.lengths[k];
        let obstacle = self
            .exclude
            .iter()
            .all(|e| e.distance_squared(p) > self.exclude_radius2);
        (self.hit[k] && obstacle).then_some(p)
    }

    /// Whether no free segment runs through the hull farther than [`free_water_allowance`].
    pub(crate) fn admits(&mut self, hull: &Hull) -> bool {
        self.worst(hull).is_none()
    }

    /// [`FreeSpace::admits`] for the hull of two hulls, `union`, refusing it first, when it
    /// can, from the beams toward the vertices of the parts that it swallows. Bridging an inside
    /// corner, the hull swallows the corner's returns, and the beams that end there run deepest
    /// through it: one beam's clipping instead of the whole hull's, on the merges refused most.
    pub(crate) fn admits_union(&mut self, union: &Hull, parts: [&Hull; 2]) -> bool {
        let outline = union.vertices();
        if outline.len() < 3 || self.is_empty() || self.out_of_reach(union) {
            return true;
        }
        for v in parts.iter().flat_map(|p| p.vertices()) {
            if outline.contains(v) {
                continue;
            }
            if let Some(k) = self.beam_toward(*v)
                && let Some((t_in, t_out)) =
                    inside_span(self.origin, self.dirs[k], self.lengths[k], outline)
                && t_out - t_in > free_water_allowance(t_in, self.beam_width)
            {
                return false;
            }
        }
        self.admits(union)
    }

    /// The beam nearest the bearing of `p`, if that lies in the fan.
    fn beam_toward(&self, p: DVec2) -> Option<usize> {
        let d = p - self.origin;
        let bearing = approx_atan2(self.facing.perp_dot(d), self.facing.dot(d));
        let k = ((self.half_opening - bearing) * self.inv_beam_width - 0.5).round();
        (k >= 0.0 && k < self.dirs.len() as f64).then_some(k as usize)
    }

    /// The beam whose free segment runs through the hull's interior farthest past its
    /// [`free_water_allowance`], and by how much, m; `None` when none does (always for a one- or
    /// two-vertex hull, which has no interior). The first of equals, in beam order.
    ///
    /// A segment crosses a convex polygon through two edges, and only edges whose bearing
    /// interval (seen from the sonar) holds its bearing can be those: each edge is clipped
    /// against the beams of its own interval (a beam wider either side, so that a beam grazing
    /// a vertex meets both edges there and is found outside). That is Cyrus-Beck clipping
    /// against the two edges that bind, the same numbers as [`FreeSpace::worst_plain`], which
    /// clips each beam against every edge, at a fraction of the cost.
    pub(crate) fn worst(&mut self, hull: &Hull) -> Option<(usize, f64)> {
        let vertices = hull.vertices();
        if vertices.len() < 3 || self.is_empty() || self.out_of_reach(hull) || self.thin(vertices) {
            return None;
        }
        let Some(beams) = self.clip(vertices) else {
            return self.worst_plain(hull);
        };
        let mut worst: Option<(usize, f64)> = None;
        for (k, &(t_in, t_out)) in beams.zip(&self.buffers.spans) {
            if t_in < t_out {
                let excess = t_out - t_in - free_water_allowance(t_in, self.beam_width);
                if excess > worst.map_or(0.0, |(_, e)| e) {
                    worst = Some((k, excess));
                }
            }
        }
        worst
    }

    /// Clips the beams that may meet the polygon against the edges in their bearing intervals:
    /// `self.buffers.spans[j]` is beam `beams.start + j`'s part inside (empty when `t_in >= t_out`).
    /// `None` when the bearing intervals cannot be found (see [`FreeSpace::beam_positions`]).
    fn clip(&mut self, vertices: &[DVec2]) -> Option<Range<usize>> {
        let beams = self.beam_positions(vertices)?;
        let first = beams.start;
        self.buffers.spans.clear();
        self.buffers
            .spans
            .extend(self.lengths[beams.clone()].iter().map(|&l| (0.0, l)));
        let n = vertices.len();
        let last = beams.end as f64 - 1.0;
        let margin = self.margin_beams();
        for i in 0..n {
            let a = vertices[i];
            let edge = vertices[(i + 1) % n] - a;
            let num = edge.perp_dot(self.origin - a);
            let (pa, pb) = (
                self.buffers.positions[i],
                self.buffers.positions[(i + 1) % n],
            );
            let lo = (pa.min(pb) - margin).floor().max(first as f64);
            let hi = (pa.max(pb) + margin).ceil().min(last);
            if lo > hi {
                continue;
            }
            for k in lo as usize..=hi as usize {
                let span = &mut self.buffers.spans[k - first];
                let den = edge.perp_dot(self.dirs[k]);
                if den == 0.0 {
                    if num <= 0.0 {
                        *span = (f64::INFINITY, f64::NEG_INFINITY);
                    }
                    continue;
                }
                let t = -num / den;
                if den > 0.0 {
                    span.0 = span.0.max(t);
                } else {
                    span.1 = span.1.min(t);
                }
            }
        }
        Some(beams)
    }

    /// [`FreeSpace::worst`] the plain way: every beam that may meet the hull clipped against every
    /// edge (see [`inside_span`]). The reference the fast form is checked against, and what it
    /// falls back to when the sonar is inside the hull or sees it over half a turn.
    pub(crate) fn worst_plain(&self, hull: &Hull) -> Option<(usize, f64)> {
        let vertices = hull.vertices();
        if vertices.len() < 3 || self.is_empty() || self.out_of_reach(hull) {
            return None;
        }
        let mut worst: Option<(usize, f64)> = None;
        for k in self.beams_toward(vertices) {
            if let Some((t_in, t_out)) =
                inside_span(self.origin, self.dirs[k], self.lengths[k], vertices)
            {
                let excess = t_out - t_in - free_water_allowance(t_in, self.beam_width);
                if excess > worst.map_or(0.0, |(_, e)| e) {
                    worst = Some((k, excess));
                }
            }
        }
        worst
    }

    /// How many beams a bearing interval is widened by either side: one, and more than the error
    /// of the bearings. Every edge's interval is widened alike, so a beam within this of a vertex
    /// meets both of its edges.
    fn margin_beams(&self) -> f64 {
        1.0 + (ANGLE_MARGIN * self.inv_beam_width).ceil()
    }

    /// Whether no segment can run through the polygon farther than [`FREE_WATER_TOLERANCE`],
    /// whatever the beams: it lies within `w` of the line through its first vertex and the one
    /// farthest from it, seen from `d > w` off that line and at most `r` away, so a segment
    /// crosses that band of width `2 w` at a sine of at least `(d - w) / r`, within
    /// `2 w r / (d - w)`. The returns along a wall give such slivers, `w` a rounding's worth.
    fn thin(&self, vertices: &[DVec2]) -> bool {
        let a = vertices[0];
        let b = vertices.iter().copied().fold(a, |far, v| {
            if v.distance_squared(a) > far.distance_squared(a) {
                v
            } else {
                far
            }
        });
        let axis = b - a;
        let length = axis.length();
        if length == 0.0 {
            return false;
        }
        let (mut w, mut r) = (0.0f64, 0.0f64);
        for v in vertices {
            w = w.max(axis.perp_dot(*v - a).abs());
            r = r.max(v.distance(self.origin));
        }
        let w = w / length;
        let d = axis.perp_dot(self.origin - a).abs() / length;
        d > w && 2.0 * w * r <= FREE_WATER_TOLERANCE * (d - w)
    }

    /// Whether the hull lies beyond every free segment.
    fn out_of_reach(&self, hull: &Hull) -> bool {
        let (center, radius) = hull.bounding_circle();
        center.distance(self.origin) - radius > self.reach
    }

    /// Each vertex's bearing as a position in beams (beam `k` lies at position `k`) into
    /// `self.buffers.positions`, and the beams the hull's bearing interval holds, a beam wider either
    /// side; `None` when that interval cannot be found (the sonar inside the hull or seeing it
    /// over half a turn or more, or a fan wider than half a turn).
    fn beam_positions(&mut self, vertices: &[DVec2]) -> Option<Range<usize>> {
        if !self.narrow_fan {
            return None;
        }
        let v0 = vertices[0] - self.origin;
        if v0.length_squared() == 0.0 {
            return None;
        }
        self.buffers.positions.clear();
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for v in vertices {
            let d = *v - self.origin;
            let rel = approx_atan2(v0.perp_dot(d), v0.dot(d));
            lo = lo.min(rel);
            hi = hi.max(rel);
            self.buffers.positions.push(rel);
        }
        if hi - lo >= PI - 1e-3 {
            return None;
        }
        let bearing0 = approx_atan2(self.facing.perp_dot(v0), self.facing.dot(v0));
        // The one turn of the interval that can meet a fan of at most half a turn.
        let h = self.half_opening + ANGLE_MARGIN;
        let shift = [0.0, -TAU, TAU]
            .into_iter()
            .find(|s| bearing0 + hi + s >= -h && bearing0 + lo + s <= h)?;
        // Beam k lies at bearing h - w (k + 1/2): bearing b is at position (h - b) / w - 1/2.
        let (half, inv_w) = (self.half_opening, self.inv_beam_width);
        for p in &mut self.buffers.positions {
            *p = (half - (bearing0 + *p + shift)) * inv_w - 0.5;
        }
        let margin = self.margin_beams();
        let last = self.dirs.len() as f64 - 1.0;
        let first = ((half - (bearing0 + hi + shift)) * inv_w - 0.5 - margin).floor();
        let end = ((half - (bearing0 + lo + shift)) * inv_w - 0.5 + margin).ceil();
        if end < 0.0 || first > last {
            return Some(0..0);
        }
        Some(first.max(0.0) as usize..end.min(last) as usize + 1)
    }

    /// The beams that may meet a polygon with these vertices: those within its bearing interval
    /// seen from the origin (widened by a beam either side); every beam when the origin is inside
    /// it or sees it over half a turn or more.
    fn beams_toward(&self, vertices: &[DVec2]) -> Range<usize> {
        let beams = self.dirs.len();
        let v0 = vertices[0] - self.origin;
        if v0.length_squared() == 0.0 {
            return 0..beams;
        }
        let (mut lo, mut hi) = (0.0f64, 0.0f64);
        for v in &vertices[1..] {
            let d = *v - self.origin;
            let rel = approx_atan2(v0.perp_dot(d), v0.dot(d));
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
        if hi - lo >= PI - 1e-3 {
            return 0..beams;
        }
        let bearing0 = approx_atan2(self.facing.perp_dot(v0), self.facing.dot(v0));
        let (b_lo, b_hi) = (bearing0 + lo - ANGLE_MARGIN, bearing0 + hi + ANGLE_MARGIN);
        // Beam k lies at bearing h - w (k + 1/2): bearing b is at k = (h - b) / w - 1/2.
        let last = beams as f64 - 1.0;
        let (mut first, mut end) = (beams, 0);
        // The interval may reach past +-pi: its images a turn away may meet the fan too.
        for shift in [0.0, -TAU, TAU] {
            let k_first =
                ((self.half_opening - (b_hi + shift)) * self.inv_beam_width - 0.5).floor() - 1.0;
            let k_last =
                ((self.half_opening - (b_lo + shift)) * self.inv_beam_width - 0.5).ceil() + 1.0;
            if k_last < 0.0 || k_first > last {
                continue;
            }
            first = first.min(k_first.max(0.0) as usize);
            end = end.max(k_last.min(last) as usize + 1);
        }
        if first < end { first..end } else { 0..0 }
    }
}

/// The part `(t_in, t_out)` of the segment from `origin` along the unit `dir` for `length` (m
/// along it) that lies strictly inside the convex polygon `vertices` (counter-clockwise); `None`
/// when it misses it or only touches or runs along its outline.
///
/// Cyrus-Beck clipping: inside is left of every edge, `e x (p - a) > 0`, which along the segment
/// is `num + den t > 0` for each edge; edges the segment is heading into bound it from below,
/// edges it is leaving bound it from above.
pub(crate) fn inside_span(
    origin: DVec2,
    dir: DVec2,
    length: f64,
    vertices: &[DVec2],
) -> Option<(f64, f64)> {
    let n = vertices.len();
    let (mut t_in, mut t_out) = (0.0f64, length);
    for i in 0..n {
        let a = vertices[i];
        let edge = vertices[(i + 1) % n] - a;
        let num = edge.perp_dot(origin - a);
        let den = edge.perp_dot(dir);
        if den == 0.0 {
            // Parallel to the edge: on or outside its line all along, or inside all along.
            if num <= 0.0 {
                return None;
            }
            continue;
        }
        let t = -num / den;
        if den > 0.0 {
            t_in = t_in.max(t);
        } else {
            t_out = t_out.min(t);
        }
        if t_in >= t_out {
            return None;
        }
    }
    Some((t_in, t_out))
}

/// Whether every point of the chain (in beam order, port to starboard) lies on the sonar's side of
/// the chord between its neighbours, or on it give or take rounding: then the chain is convex
/// toward the sonar (its points go round the sonar by less than half a turn), it is the near side
/// of its hull, and the beams that end on it enter nothing.
fn turns_toward_sonar(chain: &[DVec2]) -> bool {
    chain.windows(3).all(|w| {
        let (a, b, c) = (w[0], w[1], w[2]);
        let chord = c - a;
        // Port to starboard, the sonar is right of the chord (a negative cross product) and a
        // point beyond it left. Rounding puts the returns of a wall some 1e-13 m off its line.
        chord.perp_dot(b - a) <= 1e-9 * chord.length_squared()
    })
}

/// Buffers of [`split_into`].
#[derive(Debug, Clone, Default)]
pub(crate) struct SplitScratch {
    /// The point sets waiting to be hulled, one after the other; `sets` holds their ranges, the
    /// last one ending the pool.
    pool: Vec<DVec2>,
    sets: Vec<(usize, usize)>,
    parent: Vec<DVec2>,
}

/// How the points handed to [`split_into`] are ordered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Points {
    /// Returns of consecutive beams, in beam order, with no beam between them that saw past
    /// them (a cluster without gaps): a chain that turns toward the sonar at every return is the
    /// near side of its hull, which no free segment then enters.
    GaplessChain,
    /// Any points (the vertices of a remembered hull, a cluster with gaps).
    Any,
}

/// Appends to `out` the hulls of `points` split until the ping's free segments run through none
/// of them farther than [`free_water_allowance`].
///
/// A hull that a segment runs through too far is split along the line of the beam that runs
/// farthest past its allowance: its points to port and to starboard of that line become two sets,
/// each hulled and checked again. Points on the line go to both, and so does that beam's return
/// when it lies inside the hull (a point on the obstacle's face): the two pieces touch there, so
/// no gap opens between the parts of one wall. For returns in beam order (a cluster) the line
/// falls between consecutive returns or on one, so this is split-and-merge on the return chain
/// with the hull's own evidence as the test: it splits where a bend, step or inside corner turns
/// away from the sonar, and never a straight wall or a convex obstacle seen from outside, which no
/// free segment enters. Pieces come out port to starboard; each split removes at least one point
/// from each side, and a budget of splits (never reached in practice) keeps termination
/// unconditional.
pub(crate) fn split_into(
    points: &[DVec2],
    order: Points,
    free: &mut FreeSpace<'_>,
    scratch: &mut SplitScratch,
    hulls: &mut HullScratch,
    out: &mut Vec<Hull>,
) {
    if free.is_empty() || points.len() < 3 {
        out.extend(Hull::from_points_with(points, hulls));
        return;
    }
    let chain = order == Points::GaplessChain && free.narrow_fan;
    let SplitScratch { pool, sets, parent } = scratch;
    pool.clear();
    sets.clear();
    pool.extend_from_slice(points);
    sets.push((0, pool.len()));
    let mut budget = 2 * points.len() + 8;
    while let Some((a, b)) = sets.pop() {
        debug_assert_eq!(b, pool.len());
        let Some(hull) = Hull::from_points_with(&pool[a..b], hulls) else {
            pool.truncate(a);
            continue;
        };
        let seen_whole = chain && turns_toward_sonar(&pool[a..b]);
        let cut = if budget > 0 && !seen_whole {
            free.worst(&hull)
        } else {
            None
        };
        let Some((k, _)) = cut else {
            out.push(hull);
            pool.truncate(a);
            continue;
        };
        budget -= 1;
        parent.clear();
        parent.extend_from_slice(&pool[a..b]);
        let (origin, dir) = (free.origin, free.dirs[k]);
        let side = |p: DVec2| dir.perp_dot(p - origin);
        let port = parent.iter().any(|p| side(*p) > ON_LINE);
        let starboard = parent.iter().any(|p| side(*p) < -ON_LINE);
        if !(port && starboard) {
            // The line leaves every point on one side (only rounding puts the segment inside):
            // nothing to split along.
            out.push(hull);
            pool.truncate(a);
            continue;
        }
        let end = free
            .obstacle_return(k)
            .filter(|e| !parent.contains(e) && hull.contains(*e));
        pool.truncate(a);
        // Starboard first, so that port is popped, and comes out, first.
        let sides: [fn(f64) -> bool; 2] = [|s| s <= ON_LINE, |s| s >= -ON_LINE];
        for keep in sides {
            let start = pool.len();
            pool.extend(parent.iter().copied().filter(|p| keep(side(*p))));
            pool.extend(end);
            sets.push((start, pool.len()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Obstacle, Pose, Sonar, SonarConfig, World};
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn scan(world: &World, pose: &Pose, opening_deg: f64) -> Scan {
        let sonar = Sonar::new(SonarConfig {
            opening: opening_deg.to_radians(),
            ..SonarConfig::default()
        })
        .unwrap();
        sonar.scan(world, &[], pose, &mut ChaCha8Rng::seed_from_u64(0))
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(2000))]

        /// The edge-by-interval clipping gives each beam the part inside that clipping it against
        /// every edge gives, and the same worst beam.
        #[test]
        fn clipping_by_bearing_interval_is_plain_clipping(
            circles in prop::collection::vec((-50.0..50.0f64, -50.0..50.0f64, 1.0..15.0f64), 0..4),
            center in (-60.0..60.0f64, -60.0..60.0f64),
            spread in prop_oneof![0.5..5.0f64, 5.0..40.0f64],
            points in prop::collection::vec((-1.0..1.0f64, -1.0..1.0f64), 3..12),
            sliver in prop::bool::weighted(0.3),
            heading in -3.2..3.2f64,
            opening_deg in prop_oneof![Just(130.0), 20.0..180.0f64],
        ) {
            let world = World::new(circles.iter().filter(|c| c.0.hypot(c.1) > c.2 + 0.5).map(|&(x, y, r)| Obstacle::circle(DVec2::new(x, y), r).unwrap()).collect());
            let scan = scan(&world, &Pose::new(DVec2::ZERO, heading), opening_deg);
            let mut buffers = FreeBuffers::default();
            let mut free = FreeSpace::new(&scan, &[], 0.0, &mut buffers);
            // Points along a line, a rounding off it, make the slivers walls give.
            let c = DVec2::new(center.0, center.1);
            let pts: Vec<DVec2> = if sliver {
                let (a, b) = (c + DVec2::new(points[0].0, points[0].1) * spread, c + DVec2::new(points[1].0, points[1].1) * spread);
                points.iter().enumerate().map(|(i, p)| a.lerp(b, 0.5 * p.0 + 0.5) + (b - a).perp() * (1e-9 * (i % 3) as f64)).collect()
            } else {
                points.iter().map(|&(x, y)| c + DVec2::new(x, y) * spread).collect()
            };
            let Some(hull) = Hull::from_points(&pts) else { return Ok(()) };
            let vertices = hull.vertices().to_vec();
            prop_assume!(vertices.len() >= 3);
            if let Some(beams) = free.clip(&vertices) {
                for k in 0..free.dirs.len() {
                    let plain = inside_span(free.origin, free.dirs[k], free.lengths[k], &vertices)
                        .map_or(0.0, |(a, b)| b - a);
                    let fast = if beams.contains(&k) {
                        let (a, b) = free.buffers.spans[k - beams.start];
                        (b - a).max(0.0)
                    } else {
                        0.0
                    };
                    prop_assert!((plain - fast).abs() <= 1e-7 * (1.0 + plain), "beam {k}: {plain} vs {fast}");
                }
            }
            let (fast, plain) = (free.worst(&hull), free.worst_plain(&hull));
            match (fast, plain) {
                (None, None) => {}
                (Some((_, a)), Some((_, b))) => prop_assert!((a - b).abs() <= 1e-7 * (1.0 + b), "{a} vs {b}"),
                (Some((_, e)), None) | (None, Some((_, e))) => prop_assert!(e <= 1e-7, "{fast:?} vs {plain:?}"),
            }
        }
    }
}
