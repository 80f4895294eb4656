//! Sector ranges for a vehicle that needs room: the distance a disc of radius `half_width` can
//! travel along each sector heading before it touches an obstacle point.
//!
//! With `half_width = 0` this is the paper's D_i (the nearest return in the sector). A positive
//! half-width makes the ranges account for obstacles beside the heading, so a decision heading
//! that is admissible also keeps that lateral clearance (see docs/algorithm.md, "Corridor
//! ranges").

use shoal_geom::{DVec2, Pose, SectorLayout, angle_diff, heading_of, heading_vector};

/// How far a disc of radius `half_width` centred at `origin` travels along the unit `dir` before
/// it touches `point`; `None` if it never does (the point is behind or beside the corridor).
#[inline]
fn travel_to_contact(origin: DVec2, dir: DVec2, half_width: f64, point: DVec2) -> Option<f64> {
    let offset = point - origin;
    let along = offset.dot(dir);
    if along <= 0.0 && offset.length_squared() > half_width * half_width {
        return None;
    }
    let across = offset.perp_dot(dir);
    let reach2 = half_width * half_width - across * across;
    if reach2 < 0.0 {
        return None;
    }
    Some((along - reach2.sqrt()).max(0.0))
}

/// Free travel along one heading for a disc of radius `half_width`, capped at `max_range`.
pub fn corridor_range(
    origin: DVec2,
    heading: f64,
    half_width: f64,
    max_range: f64,
    points: &[DVec2],
) -> f64 {
    let dir = heading_vector(heading);
    points
        .iter()
        .filter_map(|p| travel_to_contact(origin, dir, half_width, *p))
        .fold(max_range, f64::min)
}

/// Per-sector free travel (port to starboard) for a disc of radius `half_width` from `pose`,
/// capped at `max_range`, written into `out`. Each point only visits the sectors whose heading
/// passes within `half_width` of it.
pub fn corridor_ranges(
    layout: &SectorLayout,
    pose: &Pose,
    half_width: f64,
    max_range: f64,
    points: &[DVec2],
    out: &mut Vec<f64>,
) {
    let n = layout.count();
    out.clear();
    out.resize(n, max_range);
    let width = layout.sector_width();
    let half_opening = 0.5 * layout.opening();
    let dirs = |i: usize| heading_vector(pose.heading + layout.sector_bearing(i));
    for &p in points {
        let offset = p - pose.position;
        let dist = offset.length();
        if dist - half_width >= max_range {
            continue;
        }
        let (first, last) = if dist <= half_width {
            (0, n - 1)
        } else {
            let bearing = angle_diff(heading_of(offset), pose.heading);
            let spread = (half_width / dist).asin() + 1e-12;
            // Sector i's heading is h - w (i + 1/2).
            let lo = ((half_opening - (bearing + spread)) / width - 0.5).ceil();
            let hi = ((half_opening - (bearing - spread)) / width - 0.5).floor();
            if hi < 0.0 || lo > (n - 1) as f64 {
                // A full-circle fan wraps: fall back to checking every sector.
                if layout.opening() < std::f64::consts::TAU - 1e-9 {
                    continue;
                }
                (0, n - 1)
            } else {
                (lo.max(0.0) as usize, (hi as usize).min(n - 1))
            }
        };
        for (i, range) in out.iter_mut().enumerate().take(last + 1).skip(first) {
            if let Some(d) = travel_to_contact(pose.position, dirs(i), half_width, p) {
                *range = range.min(d);
            }
        }
    }
}
