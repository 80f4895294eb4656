//! Perception: sonar returns in the world frame, clustered, each cluster modelled by minimum
//! convex polygons (paper §1) that keep out of the water the ping saw free, and a memory that
//! keeps recently seen hulls so an obstacle beside the vehicle does not vanish when it leaves the
//! fan.

use crate::free_space::{FreeBuffers, FreeSpace, Points, SplitScratch, split_into};
use crate::hull::{Hull, HullScratch};
use crate::math::DVec2;
use crate::sonar::Scan;

pub use crate::free_space::{FREE_WATER_TOLERANCE, free_water_allowance};

/// A perception parameter out of its range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("perception.{field} must be {expected}, got {value}")]
pub struct PerceptionError {
    /// The offending field.
    pub field: &'static str,
    /// Its value.
    pub value: f64,
    /// The admissible range, in words.
    pub expected: &'static str,
}

/// Parameters of clustering and memory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PerceptionConfig {
    /// Two consecutive returns closer than this always belong to one obstacle, m (typical 3).
    pub link_distance: f64,
    /// The shallowest angle between a beam and a surface that still links neighbouring returns,
    /// rad (typical 15 deg). Far away, neighbouring beams land far apart on one surface; the
    /// adaptive breakpoint rule (Borges and Aldon, 2004) widens the link distance to
    /// `r sin(dphi) / sin(lambda - dphi)` so a surface at least this steep stays one cluster.
    pub min_incidence: f64,
    /// A hull not seen again for this long is forgotten, s (typical 30).
    pub memory_s: f64,
    /// A fresh hull this close to a remembered one is the same obstacle and is merged into it, m
    /// (typical 1).
    pub merge_distance: f64,
}

impl Default for PerceptionConfig {
    fn default() -> Self {
        Self {
            link_distance: 3.0,
            min_incidence: 15f64.to_radians(),
            memory_s: 30.0,
            merge_distance: 1.0,
        }
    }
}

impl PerceptionConfig {
    /// Checks every field.
    pub fn validate(self) -> Result<Self, PerceptionError> {
        for (field, value) in [
            ("link_distance", self.link_distance),
            ("merge_distance", self.merge_distance),
            ("memory_s", self.memory_s),
        ] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(PerceptionError {
                    field,
                    value,
                    expected: "finite and >= 0",
                });
            }
        }
        if !(self.min_incidence > 0.0 && self.min_incidence < std::f64::consts::FRAC_PI_2) {
            return Err(PerceptionError {
                field: "min_incidence",
                value: self.min_incidence,
                expected: "an angle in (0, 90) degrees, in radians",
            });
        }
        Ok(self)
    }
}

/// Splits the scan's returns, taken in beam order, into clusters wherever two consecutive returns
/// are farther apart than the link distance (widened with range by the adaptive breakpoint rule for
/// returns of neighbouring beams, see [`PerceptionConfig::min_incidence`]), and returns the convex
/// pieces of each cluster: its convex hull, split where it would cover water the ping saw free
/// (see [`free_water_allowance`]), so a bent, stepped or concave wall becomes several pieces, each
/// the minimum convex polygon of its own returns, neighbours sharing the return where they meet.
pub fn cluster_hulls(scan: &Scan, config: &PerceptionConfig) -> Vec<Hull> {
    cluster_hulls_excluding(scan, config, &[], 0.0)
}

/// [`cluster_hulls`] over the returns farther than `radius` from every point of `exclude` (the
/// places where the vehicle knows other vehicles are); their beams still saw free water up to
/// them.
pub fn cluster_hulls_excluding(
    scan: &Scan,
    config: &PerceptionConfig,
    exclude: &[DVec2],
    radius: f64,
) -> Vec<Hull> {
    let mut hulls = Vec::new();
    let Buffers { hull, split, free } = &mut Buffers::default();
    let mut free = FreeSpace::new(scan, exclude, radius, free);
    cluster_into(
        scan, config, exclude, radius, &mut free, hull, split, &mut hulls,
    );
    hulls
}

/// Buffers reused by every clustering and memory update.
#[derive(Debug, Clone, Default)]
struct Buffers {
    hull: HullScratch,
    split: SplitScratch,
    free: FreeBuffers,
}

/// [`cluster_hulls_excluding`] against the ping's free segments `free`, appending to `hulls`.
#[allow(clippy::too_many_arguments)]
fn cluster_into(
    scan: &Scan,
    config: &PerceptionConfig,
    exclude: &[DVec2],
    radius: f64,
    free: &mut FreeSpace<'_>,
    hull: &mut HullScratch,
    split: &mut SplitScratch,
    hulls: &mut Vec<Hull>,
) {
    let beam_width = match scan.layout() {
        Some(layout) if !scan.beam_ranges.is_empty() => {
            layout.opening() / scan.beam_ranges.len() as f64
        }
        _ => 0.0,
    };
    let mut cluster = std::mem::take(&mut hull.points);
    cluster.clear();
    let mut previous: Option<&crate::sonar::SonarHit> = None;
    // Whether the cluster's returns are of consecutive beams (no beam between saw past them).
    let mut gapless = true;
    let order = |gapless: bool| {
        if gapless {
            Points::GaplessChain
        } else {
            Points::Any
        }
    };
    let r2 = radius * radius;
    // Squared distances below this have a root below the link distance, a hair to spare for
    // rounding: such neighbours link without the root being taken.
    let linked2 = config.link_distance * config.link_distance * (1.0 - 1e-9);
    for hit in scan.hits.iter().filter(|h| {
        exclude
            .iter()
            .all(|e| e.distance_squared(h.point_in_world) > r2)
    }) {
        if let Some(q) = previous
            && hit.point_in_world.distance_squared(q.point_in_world) >= linked2
        {
            // Only neighbouring beams link adaptively: a beam between them that saw nothing has
            // looked through the gap. The widened distance is only needed beyond the fixed one.
            let dphi = beam_width;
            let d = hit.point_in_world.distance(q.point_in_world);
            let adaptive = if d > config.link_distance
                && hit.beam == q.beam + 1
                && dphi < config.min_incidence
            {
                q.range * dphi.sin() / (config.min_incidence - dphi).sin()
            } else {
                0.0
            };
            if d > config.link_distance.max(adaptive) {
                split_into(&cluster, order(gapless), free, split, hull, hulls);
                cluster.clear();
                gapless = true;
            }
        }
        if let Some(q) = previous
            && !cluster.is_empty()
        {
            gapless &= hit.beam == q.beam + 1;
        }
        cluster.push(hit.point_in_world);
        previous = Some(hit);
    }
    split_into(&cluster, order(gapless), free, split, hull, hulls);
    hull.points = cluster;
}

/// When a remembered hull was first and last seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// Simulation time of the first sighting, s.
    pub first_seen_s: f64,
    /// Simulation time of the latest sighting, s.
    pub last_seen_s: f64,
}

/// The perception seam: from each ping, the obstacle model a vehicle's pilot plans on (the
/// paper's "minimum convex polygon" hulls). The simulator owns one per vehicle, folds every ping
/// into it and hands its hulls to the pilot; [`HullMemory`] is the method's.
pub trait Perception {
    /// Folds the ping `scan` made at `now_s` into the model. Returns within `mask_radius` of the
    /// points of `known_vehicles` (where the vehicle knows the others are, from their messages)
    /// are the other vehicles and must not become obstacles: this is the one place they are
    /// masked.
    fn update(&mut self, now_s: f64, scan: &Scan, known_vehicles: &[DVec2], mask_radius: f64);

    /// The obstacles as perceived, for the pilot.
    fn hulls(&self) -> &[Hull];
}

impl Perception for HullMemory {
    fn update(&mut self, now_s: f64, scan: &Scan, known_vehicles: &[DVec2], mask_radius: f64) {
        self.update_excluding(now_s, scan, known_vehicles, mask_radius);
    }

    fn hulls(&self) -> &[Hull] {
        HullMemory::hulls(self)
    }
}

/// The vehicle's picture of its surroundings: every hull seen within the memory time, none of
/// them covering water the latest ping saw free, at most [`HullMemory::MAX_HULLS`] of them.
#[derive(Debug, Clone, Default)]
pub struct HullMemory {
    config: PerceptionConfig,
    /// The remembered hulls, and beside each (same index) when it was seen.
    hulls: Vec<Hull>,
    sightings: Vec<Sighting>,
    /// Buffers reused by every update.
    buffers: Buffers,
    fresh: Vec<Hull>,
    pieces: Vec<Hull>,
    status: Vec<Status>,
    /// Returns of recent small clusters not yet confirmed, and when each was seen.
    tentative: Vec<(DVec2, f64)>,
    /// What the previous ping saw, for the fresh clusters of the next.
    last_ping: LastPing,
}

/// The beams of the previous ping: where it was made and how far each beam saw.
#[derive(Debug, Clone, Default)]
struct LastPing {
    pose: crate::math::Pose,
    opening: f64,
    max_range: f64,
    beam_ranges: Vec<f64>,
}

impl LastPing {
    fn remember(&mut self, scan: &Scan) {
        self.pose = scan.pose;
        self.opening = scan.layout().map_or(0.0, |l| l.opening());
        self.max_range = scan.max_range;
        self.beam_ranges.clear();
        self.beam_ranges.extend_from_slice(&scan.beam_ranges);
    }

    /// Whether this ping saw clear water more than `tolerance` beyond `point` (see
    /// [`sees_past`]). A return there now is no obstacle that stood there half a second ago: it
    /// is a false return (or a moving body).
    fn saw_free(&self, point: DVec2, tolerance: f64) -> bool {
        sees_past(
            &self.pose,
            self.opening,
            self.max_range,
            &self.beam_ranges,
            point,
            tolerance,
        )
    }
}

/// Whether a ping from `pose` over `opening` radians with these per-beam ranges saw clear water
/// more than `tolerance` beyond `point`: both beams either side of its bearing reach that far.
fn sees_past(
    pose: &crate::math::Pose,
    opening: f64,
    max_range: f64,
    beam_ranges: &[f64],
    point: DVec2,
    tolerance: f64,
) -> bool {
    let beams = beam_ranges.len();
    let Some((beam, dist)) = beam_position(pose, opening, beams, max_range - tolerance, point)
    else {
        return false;
    };
    // Beam centres lie at half-integer positions: the two whose centres bracket the point.
    let below = ((beam - 0.5).floor().max(0.0) as usize).min(beams - 1);
    let above = ((beam - 0.5).ceil().max(0.0) as usize).min(beams - 1);
    beam_ranges[below] > dist + tolerance && beam_ranges[above] > dist + tolerance
}

/// Where `point` lies in a fan of `beams` beams over `opening` radians from `pose`: its position
/// counted in beam widths from the port edge, and its distance; `None` outside the fan or
/// farther than `reach`.
fn beam_position(
    pose: &crate::math::Pose,
    opening: f64,
    beams: usize,
    reach: f64,
    point: DVec2,
) -> Option<(f64, f64)> {
    if beams == 0 || opening <= 0.0 {
        return None;
    }
    let offset = point - pose.position;
    let dist = offset.length();
    if dist >= reach {
        return None;
    }
    let bearing = crate::math::angle_diff(crate::math::heading_of(offset), pose.heading);
    let from_port = 0.5 * opening - bearing;
    if !(0.0..opening).contains(&from_port) {
        return None;
    }
    Some((from_port * beams as f64 / opening, dist))
}

/// A small piece (one return, or two within the link distance, near nothing remembered) stays
/// tentative until a return of a later ping within the link distance confirms it, for at most
/// this long, s: a sonar's false returns (clutter, a fish) seldom come back to the same place, a
/// real obstacle does at the next ping.
pub const CONFIRM_WITHIN_S: f64 = 2.0;

/// Whether a fresh piece is small enough to wait for confirmation: a single return, or a segment
/// no longer than the link distance. With one false return in fifty beams, a 192-beam ping has
/// false returns on two neighbouring beams about once in thirteen pings, and close ahead of the
/// vehicle such a pair is linked; three in a row come once in 700 pings. (A straight wall's
/// piece is a segment too, but a long one.)
fn is_small(piece: &Hull, link: f64) -> bool {
    match piece.vertices() {
        [_] => true,
        [a, b] => a.distance(*b) <= link,
        _ => false,
    }
}

/// The most tentative returns kept: past it, the oldest are dropped.
pub const MAX_TENTATIVE: usize = 1024;

impl HullMemory {
    /// The most hulls remembered: past it, the farthest from the vehicle are forgotten first.
    /// Far above what the bundled scenarios hold (a few tens at most), it bounds what every
    /// pilot query costs.
    pub const MAX_HULLS: usize = 64;

    /// The most vertices a merged hull keeps: past it, the vertices whose removal cuts least off
    /// are dropped (merging already drops those that cut off less than
    /// [`Hull::SIMPLIFY_TOLERANCE`], which keeps hulls far below this). A hull fresh from a ping
    /// has at most one vertex per return.
    pub const MAX_VERTICES: usize = 64;

    /// An empty memory.
    pub fn new(config: PerceptionConfig) -> Result<Self, PerceptionError> {
        Ok(Self {
            config: config.validate()?,
            hulls: Vec::new(),
            sightings: Vec::new(),
            buffers: Buffers::default(),
            fresh: Vec::new(),
            pieces: Vec::new(),
            status: Vec::new(),
            tentative: Vec::new(),
            last_ping: LastPing::default(),
        })
    }

    /// When each remembered hull was seen, index for index with [`HullMemory::hulls`].
    pub fn sightings(&self) -> &[Sighting] {
        &self.sightings
    }

    /// The remembered hulls, for the planners' queries.
    pub fn hulls(&self) -> &[Hull] {
        &self.hulls
    }

    /// Folds a new scan made at time `now_s` into the memory:
    /// 1. hulls not seen for longer than the memory time are forgotten;
    /// 2. a remembered hull the sonar now sees through (a vertex in the fan with the beams toward
    ///    it reaching well beyond it) is forgotten: it was a moving body or a false return;
    /// 3. a fresh piece all of whose returns lie where the previous ping saw clear water beyond
    ///    them is dropped (a false return); a small one near nothing remembered waits for a later
    ///    ping to confirm it (see [`CONFIRM_WITHIN_S`]);
    /// 4. each other fresh piece is merged into the remembered hulls within the merge distance
    ///    whose merged hull the ping's free segments do not run through (farther than
    ///    [`free_water_allowance`]; the others are kept apart), or remembered as a new obstacle;
    /// 5. a remembered hull no fresh piece merged into that the ping's free segments run through
    ///    is cut back into pieces of its vertices that they do not, as a cluster is split: it
    ///    had bridged water no earlier ping showed free;
    /// 6. past [`HullMemory::MAX_HULLS`], the farthest from the vehicle are forgotten.
    ///
    /// So after an update no remembered hull covers water the ping saw free.
    pub fn update(&mut self, now_s: f64, scan: &Scan) {
        self.update_excluding(now_s, scan, &[], 0.0);
    }

    /// [`HullMemory::update`], keeping out of the memory the returns within `radius` of the
    /// points of `exclude` (where the vehicle knows other vehicles are, from their messages).
    pub fn update_excluding(&mut self, now_s: f64, scan: &Scan, exclude: &[DVec2], radius: f64) {
        let Buffers {
            hull: scratch,
            split,
            free,
        } = &mut self.buffers;
        let mut free = FreeSpace::new(scan, exclude, radius, free);
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        cluster_into(
            scan,
            &self.config,
            exclude,
            radius,
            &mut free,
            scratch,
            split,
            &mut fresh,
        );
        let memory_s = self.config.memory_s;
        let tolerance = self.config.merge_distance.max(self.config.link_distance);
        // Forget in place, keeping the order (it decides the merge order below).
        let mut kept = 0;
        for i in 0..self.hulls.len() {
            let s = &self.sightings[i];
            if now_s - s.last_seen_s <= memory_s && !seen_through(scan, &self.hulls[i], tolerance) {
                self.hulls.swap(kept, i);
                self.sightings.swap(kept, i);
                kept += 1;
            }
        }
        self.hulls.truncate(kept);
        self.sightings.truncate(kept);
        let merge = self.config.merge_distance;
        // What became of each hull in this update, index for index.
        let status = &mut self.status;
        status.clear();
        status.resize(self.hulls.len(), Status::Remembered);
        // Tentative returns from pings older than the confirmation window are dropped, and so
        // are those this ping sees clear water beyond.
        let opening = scan.layout().map_or(0.0, |l| l.opening());
        self.tentative.retain(|(point, seen_s)| {
            now_s - seen_s <= CONFIRM_WITHIN_S
                && !sees_past(
                    &scan.pose,
                    opening,
                    scan.max_range,
                    &scan.beam_ranges,
                    *point,
                    tolerance,
                )
        });
        let link = self.config.link_distance;
        let previously = self.tentative.len();
        for mut merged in fresh.drain(..) {
            let mut first_seen_s = now_s;
            let mut took_in = false;
            if merged
                .vertices()
                .iter()
                .all(|v| self.last_ping.saw_free(*v, tolerance))
            {
                // Every return lies where the previous ping saw open water: no obstacle stood
                // there half a second ago. False returns (or a moving body) confirm nothing and
                // wait for nothing. (Close ahead of the vehicle every beam lands within the link
                // distance of every other, so false returns there would otherwise confirm one
                // another.)
                continue;
            }
            // A small cluster near nothing remembered is an obstacle only once it confirms a
            // tentative return of an earlier ping; until then its returns wait to be confirmed.
            if is_small(&merged, link) && !self.hulls.iter().any(|h| within(h, &merged, merge)) {
                let confirmed = self.tentative[..previously]
                    .iter()
                    .filter(|(p, _)| merged.vertices().iter().any(|v| p.distance(*v) <= link))
                    .map(|(_, seen_s)| *seen_s)
                    .reduce(f64::min);
                match confirmed {
                    Some(seen_s) => first_seen_s = seen_s,
                    None => {
                        let vertices = merged.vertices().iter();
                        self.tentative.extend(vertices.map(|v| (*v, now_s)));
                        continue;
                    }
                }
            }
            let mut i = 0;
            while i < self.hulls.len() {
                if within(&self.hulls[i], &merged, merge)
                    // Two pieces of a bent wall are near each other, but their hull would
                    // bridge the bend: they are kept apart. So is a remembered hull the ping
                    // sees into (it is cut back below).
                    && let Some(union) = merged
                        .union_with(&self.hulls[i], scratch)
                        .filter(|u| free.admits_union(u, [&merged, &self.hulls[i]]))
                {
                    self.hulls.swap_remove(i);
                    first_seen_s = first_seen_s.min(self.sightings.swap_remove(i).first_seen_s);
                    status.swap_remove(i);
                    merged = union;
                    took_in = true;
                } else {
                    i += 1;
                }
            }
            self.hulls.push(merged);
            self.sightings.push(Sighting {
                first_seen_s,
                last_seen_s: now_s,
            });
            status.push(if took_in {
                Status::Merged
            } else {
                Status::Fresh
            });
        }
        self.fresh = fresh;
        if self.tentative.len() > MAX_TENTATIVE {
            let excess = self.tentative.len() - MAX_TENTATIVE;
            self.tentative.drain(..excess);
        }
        for (hull, status) in self.hulls.iter_mut().zip(self.status.iter()) {
            if *status == Status::Merged {
                // Simplified once all are in, so that no return is simplified away twice.
                // Simplifying only shrinks a hull: what the ping admitted stays admitted.
                if let Some(simple) = hull.simplified(scratch) {
                    *hull = simple;
                }
                if let Some(bounded) = hull.with_at_most(Self::MAX_VERTICES, scratch) {
                    *hull = bounded;
                }
            }
        }
        // Fresh and merged hulls were checked against the ping; the others are now.
        let mut memory = Remembered {
            hulls: &mut self.hulls,
            sightings: &mut self.sightings,
        };
        memory.cut_back(&self.status, &mut free, split, scratch, &mut self.pieces);
        let here = scan.pose.position;
        while self.hulls.len() > Self::MAX_HULLS {
            // The first of the farthest: the next decisions need the near obstacles, and a wall
            // beside the vehicle, out of the fan, is not seen again however near it is.
            let (farthest, _) =
                self.hulls
                    .iter()
                    .enumerate()
                    .fold((0, f64::NEG_INFINITY), |best, (i, h)| {
                        let d = h.distance_to_point(here);
                        if d > best.1 { (i, d) } else { best }
                    });
            self.hulls.remove(farthest);
            self.sightings.remove(farthest);
        }
        self.last_ping.remember(scan);
    }
}

/// Whether hulls `a` and `b` are at most `distance` apart: bounding circles first, the exact gap
/// only for hulls that may be close.
fn within(a: &Hull, b: &Hull, distance: f64) -> bool {
    let (ca, ra) = a.bounding_circle();
    let (cb, rb) = b.bounding_circle();
    ca.distance(cb) - ra - rb <= distance && a.gap_at_most(b, distance)
}

/// The remembered hulls and, index for index, their sightings.
struct Remembered<'m> {
    hulls: &'m mut Vec<Hull>,
    sightings: &'m mut Vec<Sighting>,
}

impl Remembered<'_> {
    /// Replaces, in place, each hull still [`Status::Remembered`] that the ping's free segments
    /// run through by the pieces of its vertices they do not (each with the hull's sighting).
    fn cut_back(
        &mut self,
        status: &[Status],
        free: &mut FreeSpace<'_>,
        split: &mut SplitScratch,
        scratch: &mut HullScratch,
        pieces: &mut Vec<Hull>,
    ) {
        let Some(first) = (0..self.hulls.len())
            .position(|i| status[i] == Status::Remembered && !free.admits(&self.hulls[i]))
        else {
            return;
        };
        let hulls = std::mem::take(self.hulls);
        let sightings = std::mem::take(self.sightings);
        for (i, (hull, sighting)) in hulls.into_iter().zip(sightings).enumerate() {
            if i < first || status[i] != Status::Remembered || free.admits(&hull) {
                self.hulls.push(hull);
                self.sightings.push(sighting);
                continue;
            }
            pieces.clear();
            split_into(hull.vertices(), Points::Any, free, split, scratch, pieces);
            self.sightings
                .extend(std::iter::repeat_n(sighting, pieces.len()));
            self.hulls.append(pieces);
        }
    }
}

/// What became of a hull in a memory update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    /// Remembered, and no fresh hull merged into it.
    Remembered,
    /// Fresh from this ping, as it came.
    Fresh,
    /// Fresh hulls merged into it (not yet simplified).
    Merged,
}

/// Whether the scan looked clean through one of the hull's vertices: the beam toward it and both
/// its neighbours reach more than `tolerance` beyond it. Every vertex of a hull is a return, a
/// point on a surface, so a static obstacle's vertex can be hidden behind its own front face but
/// never seen through; one that is was a moving body (another vehicle) or a false return. Asking
/// the neighbours too keeps a vertex on an obstacle's silhouette, where the nearest beam may just
/// miss, from counting.
fn seen_through(scan: &Scan, hull: &Hull, tolerance: f64) -> bool {
    let Some(layout) = scan.layout() else {
        return false;
    };
    let beams = scan.beam_ranges.len();
    if beams < 3 {
        return false;
    }
    hull.vertices().iter().any(|v| {
        let Some((beam, dist)) = beam_position(
            &scan.pose,
            layout.opening(),
            beams,
            scan.max_range - tolerance,
            *v,
        ) else {
            return false;
        };
        let k = (beam as usize).min(beams - 1);
        if k == 0 || k == beams - 1 {
            return false;
        }
        scan.beam_ranges[k - 1..=k + 1]
            .iter()
            .all(|&r| r > dist + tolerance)
    })
}
