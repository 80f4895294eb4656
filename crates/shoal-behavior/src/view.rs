//! A pilot's picture of the obstacles: its sonar returns and perceived hulls, minus whatever
//! belongs to the other vehicles it knows about from their messages (they are kept apart by
//! [`crate::keep_apart`], not avoided as obstacles).

use shoal_geom::{DVec2, Hull, Pose, Scan, SectorLayout};
use shoal_planner::{corridor_range, corridor_ranges};

/// How close to a known vehicle's (extrapolated) position a return must be to count as that
/// vehicle, m: half a hull length plus what a few seconds of dead reckoning can be off by.
pub const VEHICLE_MASK_RADIUS: f64 = 4.0;

/// A return counts only with support within this distance, m (the perception's default link
/// distance): the neighbouring return in beam order, or a perceived hull. A lone return is what
/// a sonar's false returns look like; a real obstacle's is confirmed at the next ping (it is in
/// the hull memory then, see `shoal_geom::CONFIRM_WITHIN_S`).
pub(crate) const RETURN_SUPPORT_M: f64 = 3.0;

/// Spacing of the points sampled along a hull's edges, m. A clearance disc of radius R can dip
/// between two samples by R - sqrt(R^2 - (s/2)^2): 4.5 cm for s = 2 m and R = 11 m.
const EDGE_SAMPLE_SPACING: f64 = 2.0;

/// The obstacles a pilot plans around, rebuilt every decision (buffers are reused).
#[derive(Debug, Clone, Default)]
pub struct ObstacleView {
    points: Vec<DVec2>,
    hull_ids: Vec<usize>,
    sees_obstacle: bool,
    sector_ranges: Vec<f64>,
}

fn near_any(p: DVec2, vehicles: &[DVec2], radius: f64) -> bool {
    vehicles
        .iter()
        .any(|v| v.distance_squared(p) <= radius * radius)
}

/// The sample indices k in 1..steps whose points `a.lerp(b, k / steps)` may lie within `radius`
/// of `center` (a hair more, never fewer), or `None`.
fn indices_within(
    a: DVec2,
    b: DVec2,
    steps: usize,
    center: DVec2,
    radius: f64,
) -> Option<(usize, usize)> {
    if steps < 2 {
        return None;
    }
    // |a + t (b - a) - center|^2 = radius^2, solved for t.
    let d = b - a;
    let f = a - center;
    let (qa, qb, qc) = (
        d.length_squared(),
        2.0 * f.dot(d),
        f.length_squared() - radius * radius,
    );
    let disc = qb * qb - 4.0 * qa * qc;
    if !(qa > 0.0 && disc >= 0.0) {
        return None;
    }
    let root = disc.sqrt();
    let (t0, t1) = ((-qb - root) / (2.0 * qa), (-qb + root) / (2.0 * qa));
    let n = steps as f64;
    // One index of slack either side absorbs rounding.
    let first = ((t0 * n).floor() - 1.0).max(1.0);
    let last = ((t1 * n).ceil() + 1.0).min(n - 1.0);
    (first <= last).then_some((first as usize, last as usize))
}

impl ObstacleView {
    /// Rebuilds the view from a scan and the perceived hulls, ignoring returns and hulls within
    /// [`VEHICLE_MASK_RADIUS`] of the `vehicles`, and lone returns (no other return or hull
    /// within `RETURN_SUPPORT_M`, 3 m). `reach` is how far from the scan's origin any
    /// query of the view will look: hulls beyond it are left out, and hull edges are sampled
    /// only within it (a hair beyond, never short of it).
    pub fn update(&mut self, scan: &Scan, hulls: &[Hull], vehicles: &[DVec2], reach: f64) {
        self.points.clear();
        self.hull_ids.clear();
        self.sees_obstacle = false;
        let origin = scan.pose.position;
        let support2 = RETURN_SUPPORT_M * RETURN_SUPPORT_M;
        let hits = &scan.hits;
        for (i, hit) in hits.iter().enumerate() {
            let p = hit.point_in_world;
            if near_any(p, vehicles, VEHICLE_MASK_RADIUS) {
                continue;
            }
            let neighbour = |j: Option<usize>| {
                j.and_then(|j| hits.get(j))
                    .is_some_and(|h| h.point_in_world.distance_squared(p) <= support2)
            };
            let by_neighbour = neighbour(i.checked_sub(1)) || neighbour(Some(i + 1));
            // The hulls are asked only while they can still change something.
            let by_hull = (!by_neighbour || !self.sees_obstacle)
                && hulls
                    .iter()
                    .any(|h| h.distance_to_point(p) <= RETURN_SUPPORT_M);
            if by_neighbour || by_hull {
                self.points.push(p);
            }
            // An obstacle is in the fan when a return lies on something the perception holds:
            // two false returns can support each other (close ahead of the vehicle they always
            // lie within the support distance), but the hull memory does not take them in.
            self.sees_obstacle |= by_hull;
        }
        for (id, hull) in hulls.iter().enumerate() {
            let vertices = hull.vertices();
            if vertices
                .iter()
                .all(|v| near_any(*v, vehicles, VEHICLE_MASK_RADIUS))
            {
                continue;
            }
            if !hull.within(origin, reach) {
                continue;
            }
            self.hull_ids.push(id);
            let n = vertices.len();
            // A long wall is sampled only where it comes within reach: no query looks farther.
            for i in 0..n {
                let (a, b) = (vertices[i], vertices[(i + 1) % n]);
                let steps = if n == 1 {
                    0
                } else {
                    (a.distance(b) / EDGE_SAMPLE_SPACING).ceil() as usize
                };
                self.points.push(a);
                if let Some((first, last)) = indices_within(a, b, steps, origin, reach) {
                    let n = steps as f64;
                    self.points
                        .extend((first..last + 1).map(|k| a.lerp(b, k as f64 / n)));
                }
            }
        }
    }

    /// Whether the sonar currently sees an obstacle (not a vehicle) in its fan: the paper's
    /// "obstacles exist within the forward-looking sonar's field of view". Seen means a return
    /// within `RETURN_SUPPORT_M` of a perceived hull, so false returns the perception has not
    /// confirmed do not count.
    pub fn sees_obstacle(&self) -> bool {
        self.sees_obstacle
    }

    /// The obstacle points (returns and hull edge samples).
    pub fn points(&self) -> &[DVec2] {
        &self.points
    }

    /// Indices (into the hulls given to [`ObstacleView::update`]) of the hulls that are obstacles
    /// within the view's reach.
    pub fn hull_ids(&self) -> &[usize] {
        &self.hull_ids
    }

    /// The distance from `origin` to the nearest obstacle point, m (infinite when there is
    /// none).
    pub fn nearest_distance(&self, origin: DVec2) -> f64 {
        self.points
            .iter()
            .map(|p| p.distance_squared(origin))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }

    /// Free travel along `heading` for a vehicle needing `half_width` of room, capped at
    /// `max_range`.
    pub fn range_along(&self, origin: DVec2, heading: f64, half_width: f64, max_range: f64) -> f64 {
        corridor_range(origin, heading, half_width, max_range, &self.points)
    }

    /// Per-sector free travel for the planner (see [`shoal_planner::corridor_ranges`]).
    pub fn sector_ranges(
        &mut self,
        layout: &SectorLayout,
        pose: &Pose,
        half_width: f64,
        max_range: f64,
    ) -> &[f64] {
        corridor_ranges(
            layout,
            pose,
            half_width,
            max_range,
            &self.points,
            &mut self.sector_ranges,
        );
        &self.sector_ranges
    }
}
