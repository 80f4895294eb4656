//! Formation deviation delta (paper §3.2.1).

use shoal_geom::DVec2;

use crate::error::FormationError;
use crate::shape::Formation;

/// The formation deviation delta = (1/P) Σ |d_ij − l_ij| over all P = n (n − 1) / 2 pairs of the
/// n vehicles (paper §3.2.1), m: d_ij is the current distance between vehicles i and j,
/// l_ij their distance in `formation`'s desired shape ([`Formation::desired_distances`]).
///
/// `positions[0]` is the leader, `positions[k]` follower k (slot k − 1), world frame, m. For
/// three vehicles P = 3, the paper's n. Only distances enter, so delta does not change when the
/// whole group is translated or rotated. A single vehicle has no pairs: delta = 0.
///
/// Errors: the number of positions is not [`Formation::vehicle_count`], or a position is not
/// finite.
pub fn deviation(positions: &[DVec2], formation: &Formation) -> Result<f64, FormationError> {
    deviation_among(positions, formation, |_| true)
}

/// [`deviation`] over the pairs of vehicles that are both `present` (by index): the group that
/// is left when some are lost. Delta is 0 when fewer than two are present.
pub fn deviation_among(
    positions: &[DVec2],
    formation: &Formation,
    present: impl Fn(usize) -> bool,
) -> Result<f64, FormationError> {
    if positions.len() != formation.vehicle_count() {
        return Err(FormationError::PositionCount {
            expected: formation.vehicle_count(),
            got: positions.len(),
        });
    }
    if let Some((index, p)) = positions.iter().enumerate().find(|(_, p)| !p.is_finite()) {
        return Err(FormationError::NonFinitePosition {
            index,
            x: p.x,
            y: p.y,
        });
    }
    let pairs = formation.desired_distances();
    let (total, count) = pairs
        .iter()
        .filter(|pair| present(pair.first) && present(pair.second))
        .map(|pair| {
            let current = (positions[pair.first] - positions[pair.second]).length();
            (current - pair.distance).abs()
        })
        .fold((0.0, 0usize), |(sum, n), d| (sum + d, n + 1));
    if count == 0 {
        return Ok(0.0);
    }
    Ok(total / count as f64)
}
