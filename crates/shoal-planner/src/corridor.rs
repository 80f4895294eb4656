//! Sector ranges for a vehicle that needs room: the distance a disc of radius `half_width` can
//! travel along each sector heading before it touches an obstacle point.
//!
//! With `half_width = 0` this is the paper's D_i (the nearest return in the sector). A positive
//! half-width makes the ranges account for obstacles beside the heading, so a decision heading
//! that is admissible also keeps that lateral clearance (see docs/algorithm.md, "Corridor
//! ranges").

use shoal_geom::{APPROX_ATAN2_ERROR, DVec2, Pose, SectorLayout, approx_atan2, heading_vector};

/// Widening of a point's sector interval, rad: more than the error of the two approximate angles
/// it adds up, twice over.
const CULL_MARGIN: f64 = 4.0 * APPROX_ATAN2_ERROR + 1e-9;

/// Widening of a point's sector index interval, in sectors, for rounding.
const INDEX_SLACK: f64 = 1e-6;

/// Points whose culling arithmetic is done side by side.
const CHUNK: usize = 4;

/// How far a disc of radius `half_width` centred at `origin` travels along the unit `dir` before
/// it touches `point`; `None` if it never does (the point is behind or beside the corridor).
#[inline]
fn travel_to_contact(origin: DVec2, dir: DVec2, half_width: f64, point: DVec2) -> Option<f64> {
    let offset = point - origin;
    let along = offset.dot(dir);
    if along <= 0.0 {
        // Behind or abeam: moving along `dir` never brings the point closer.
        return None;
    }
    if offset.length_squared() <= half_width * half_width {
        // Already inside the corridor's reach: any step that closes on it is a step too far.
        return Some(0.0);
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
    let inv_width = 1.0 / width;
    let half_opening = 0.5 * layout.opening();
    // Each sector's heading as a unit vector.
    let dirs: Vec<DVec2> = (0..n)
        .map(|i| heading_vector(pose.heading + layout.sector_bearing(i)))
        .collect();
    let heading_dir = heading_vector(pose.heading);
    let origin = pose.position;
    for chunk in points.chunks(CHUNK) {
        // Each point's offset, distance, bearing and angular spread, a few points at a time: the
        // arithmetic of one point at a time, but in straight lines that the processor runs side
        // by side (their square roots and divisions are most of a point's cost).
        let (mut ox, mut oy) = ([0.0; CHUNK], [0.0; CHUNK]);
        for (j, p) in chunk.iter().enumerate() {
            (ox[j], oy[j]) = (p.x - origin.x, p.y - origin.y);
        }
        let (mut dists, mut bearings, mut spreads) = ([0.0; CHUNK], [0.0; CHUNK], [0.0; CHUNK]);
        for j in 0..CHUNK {
            let offset = DVec2::new(ox[j], oy[j]);
            let dist = offset.length();
            dists[j] = dist;
            bearings[j] = approx_atan2(heading_dir.perp_dot(offset), heading_dir.dot(offset));
            // NaN for a point within the half-width, which does not use it.
            spreads[j] = approx_atan2(half_width, (dist * dist - half_width * half_width).sqrt())
                + CULL_MARGIN;
        }
        for (j, &p) in chunk.iter().enumerate() {
            let (offset, dist) = (DVec2::new(ox[j], oy[j]), dists[j]);
            // The disc travels at least this far before it touches the point: no sector is
            // longer than the range.
            if dist - half_width >= max_range {
                continue;
            }
            if dist <= half_width {
                for (range, &dir) in out.iter_mut().zip(&dirs) {
                    if let Some(d) = travel_to_contact(origin, dir, half_width, p) {
                        *range = range.min(d);
                    }
                }
                continue;
            }
            let (bearing, spread) = (bearings[j], spreads[j]);
            // Which sectors the point can touch: a culling interval, so approximate angles
            // widened past their error do (a sector too many only finds no contact). The interval
            // may straddle the seam at +-pi: try it at each of its three images.
            for shift in [-std::f64::consts::TAU, 0.0, std::f64::consts::TAU] {
                // An image two sector widths clear of the fan meets no sector (the index bounds
                // below would cross): skip the rounding work.
                let (near_edge, far_edge) = (bearing + shift - spread, bearing + shift + spread);
                if near_edge > half_opening + 2.0 * width || far_edge < -half_opening - 2.0 * width
                {
                    continue;
                }
                // Sector i's heading is h - w (i + 1/2). Multiplying by the inverse width rounds
                // differently from dividing: the indices are widened by a hair for it.
                let lo =
                    ((half_opening - (bearing + shift + spread)) * inv_width - 0.5 - INDEX_SLACK)
                        .ceil()
                        .max(0.0);
                let hi = ((half_opening - (bearing + shift - spread)) * inv_width - 0.5
                    + INDEX_SLACK)
                    .floor()
                    .min((n - 1) as f64);
                if lo > hi {
                    continue;
                }
                let (lo, hi) = (lo as usize, hi as usize);
                // `travel_to_contact` for a point beyond the half-width, skipping the root where
                // the contact, at least `along - half_width` away, cannot shorten the sector: most
                // sectors' ranges are already shorter, so a branch beats taking every root.
                for (range, &dir) in out[lo..=hi].iter_mut().zip(&dirs[lo..=hi]) {
                    let along = offset.dot(dir);
                    if along <= 0.0 || along - half_width > *range + 1e-9 {
                        continue;
                    }
                    let across = offset.perp_dot(dir);
                    let reach2 = half_width * half_width - across * across;
                    if reach2 >= 0.0 {
                        *range = range.min((along - reach2.sqrt()).max(0.0));
                    }
                }
            }
        }
    }
}
