//! Perception: sonar returns in the world frame, clustered, each cluster modelled by its minimum
//! convex polygon (paper §1), and a memory that keeps recently seen hulls so an obstacle beside the
//! vehicle does not vanish when it leaves the fan.

use crate::hull::{Hull, HullScratch};
use crate::math::DVec2;
use crate::sonar::Scan;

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
/// returns of neighbouring beams, see [`PerceptionConfig::min_incidence`]), and returns each
/// cluster's convex hull.
pub fn cluster_hulls(scan: &Scan, config: &PerceptionConfig) -> Vec<Hull> {
    cluster_hulls_excluding(scan, config, &[], 0.0)
}

/// [`cluster_hulls`] over the returns farther than `radius` from every point of `exclude` (the
/// places where the vehicle knows other vehicles are).
pub fn cluster_hulls_excluding(
    scan: &Scan,
    config: &PerceptionConfig,
    exclude: &[DVec2],
    radius: f64,
) -> Vec<Hull> {
    let mut hulls = Vec::new();
    cluster_into(
        scan,
        config,
        exclude,
        radius,
        &mut HullScratch::default(),
        &mut hulls,
    );
    hulls
}

/// [`cluster_hulls_excluding`], appending to `hulls` and reusing `scratch`.
fn cluster_into(
    scan: &Scan,
    config: &PerceptionConfig,
    exclude: &[DVec2],
    radius: f64,
    scratch: &mut HullScratch,
    hulls: &mut Vec<Hull>,
) {
    let beam_width = match scan.layout() {
        Some(layout) if !scan.beam_ranges.is_empty() => {
            layout.opening() / scan.beam_ranges.len() as f64
        }
        _ => 0.0,
    };
    let mut cluster = std::mem::take(&mut scratch.points);
    cluster.clear();
    let mut previous: Option<&crate::sonar::SonarHit> = None;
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
                hulls.extend(Hull::from_points_with(&cluster, scratch));
                cluster.clear();
            }
        }
        cluster.push(hit.point_in_world);
        previous = Some(hit);
    }
    hulls.extend(Hull::from_points_with(&cluster, scratch));
    scratch.points = cluster;
}

/// When a remembered hull was first and last seen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sighting {
    /// Simulation time of the first sighting, s.
    pub first_seen_s: f64,
    /// Simulation time of the latest sighting, s.
    pub last_seen_s: f64,
}

/// The vehicle's picture of its surroundings: every hull seen within the memory time.
#[derive(Debug, Clone, Default)]
pub struct HullMemory {
    config: PerceptionConfig,
    /// The remembered hulls, and beside each (same index) when it was seen.
    hulls: Vec<Hull>,
    sightings: Vec<Sighting>,
    /// Buffers reused by every update.
    scratch: HullScratch,
    fresh: Vec<Hull>,
}

impl HullMemory {
    /// An empty memory.
    pub fn new(config: PerceptionConfig) -> Result<Self, PerceptionError> {
        Ok(Self {
            config: config.validate()?,
            hulls: Vec::new(),
            sightings: Vec::new(),
            scratch: HullScratch::default(),
            fresh: Vec::new(),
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
    /// 3. each fresh cluster hull is merged into the remembered hulls within the merge distance,
    ///    or remembered as a new obstacle.
    pub fn update(&mut self, now_s: f64, scan: &Scan) {
        self.update_excluding(now_s, scan, &[], 0.0);
    }

    /// [`HullMemory::update`], keeping out of the memory the returns within `radius` of the
    /// points of `exclude` (where the vehicle knows other vehicles are, from their messages).
    pub fn update_excluding(&mut self, now_s: f64, scan: &Scan, exclude: &[DVec2], radius: f64) {
        let mut fresh = std::mem::take(&mut self.fresh);
        fresh.clear();
        cluster_into(
            scan,
            &self.config,
            exclude,
            radius,
            &mut self.scratch,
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
        for mut merged in fresh.drain(..) {
            let mut first_seen_s = now_s;
            let mut i = 0;
            while i < self.hulls.len() {
                // Bounding circles first: the exact gap only for hulls that may be close.
                let (ca, ra) = self.hulls[i].bounding_circle();
                let (cb, rb) = merged.bounding_circle();
                let near = ca.distance(cb) - ra - rb <= merge;
                if near && self.hulls[i].gap_at_most(&merged, merge) {
                    let old = self.hulls.swap_remove(i);
                    first_seen_s = first_seen_s.min(self.sightings.swap_remove(i).first_seen_s);
                    merged = merged.merged_with(&old, &mut self.scratch);
                } else {
                    i += 1;
                }
            }
            self.hulls.push(merged);
            self.sightings.push(Sighting {
                first_seen_s,
                last_seen_s: now_s,
            });
        }
        self.fresh = fresh;
    }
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
    let beam_width = layout.opening() / beams as f64;
    hull.vertices().iter().any(|v| {
        let offset = *v - scan.pose.position;
        let dist = offset.length();
        if dist >= scan.max_range - tolerance {
            return false;
        }
        let bearing = crate::math::angle_diff(crate::math::heading_of(offset), scan.pose.heading);
        let from_port = 0.5 * layout.opening() - bearing;
        if !(0.0..layout.opening()).contains(&from_port) {
            return false;
        }
        let k = ((from_port / beam_width) as usize).min(beams - 1);
        if k == 0 || k == beams - 1 {
            return false;
        }
        scan.beam_ranges[k - 1..=k + 1]
            .iter()
            .all(|&r| r > dist + tolerance)
    })
}
