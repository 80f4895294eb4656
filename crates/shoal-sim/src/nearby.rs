//! Which vehicles are near one another, found without comparing every pair (with a thousand
//! vehicles, comparing every pair was most of a tick):
//! - the other hulls a ping can reach: the hulls in a uniform grid of cells as wide as the
//!   sonar's reach, so that only the 3 × 3 cells around a vehicle are looked at. Passing every
//!   other hull to the sonar (the plain twin) gives the same scan to the bit, since the sonar
//!   drops every hull beyond its reach itself;
//! - the pairs of hulls close enough to touch, by a sweep along x, the same pairs as comparing
//!   every one.
//!
//! Properties below check each against its plain twin.

use shoal_geom::{DVec2, VehicleHull};

/// A fleet's hulls by grid cell.
#[derive(Debug, Clone, Default)]
pub(crate) struct HullGrid {
    /// Cell width, m: at least the reach plus the largest hull's bounding radius.
    cell: f64,
    /// (cell, hull index), sorted, so a column's three cells are one run of entries.
    entries: Vec<((i64, i64), usize)>,
    /// Indices found by a query, before they are sorted.
    found: Vec<usize>,
}

impl HullGrid {
    /// Files `hulls` for queries within `reach` (m) of a point, leaving out those `absent` says
    /// are not in the water.
    pub(crate) fn rebuild(
        &mut self,
        hulls: &[VehicleHull],
        reach: f64,
        absent: impl Fn(usize) -> bool,
    ) {
        let largest = hulls
            .iter()
            .map(|h| h.bounding_circle().1)
            .fold(0.0, f64::max);
        // A margin over the sonar's own test, which allows 1e-9 of relative rounding.
        self.cell = ((reach + largest) * (1.0 + 1e-6)).max(1e-3);
        self.entries.clear();
        for (i, hull) in hulls.iter().enumerate().filter(|(i, _)| !absent(*i)) {
            let key = self.key(hull.bounding_circle().0);
            self.entries.push((key, i));
        }
        self.entries.sort_unstable();
    }

    fn key(&self, p: DVec2) -> (i64, i64) {
        // Positions are finite and within the working range (±1e7 m); a cast saturates anyway.
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }

    /// Writes into `out`, in index order, every hull but the one at `except` whose bounding
    /// circle may come within the reach of `origin` (some farther ones too: the sonar's own test
    /// decides).
    pub(crate) fn near_into(
        &mut self,
        hulls: &[VehicleHull],
        origin: DVec2,
        except: usize,
        out: &mut Vec<VehicleHull>,
    ) {
        let (cx, cy) = self.key(origin);
        self.found.clear();
        for x in [cx.saturating_sub(1), cx, cx.saturating_add(1)] {
            let (lo, hi) = ((x, cy.saturating_sub(1)), (x, cy.saturating_add(1)));
            let start = self.entries.partition_point(|e| e.0 < lo);
            for &(key, i) in &self.entries[start..] {
                if key > hi {
                    break;
                }
                if i != except {
                    self.found.push(i);
                }
            }
        }
        self.found.sort_unstable();
        self.found.dedup();
        out.clear();
        out.extend(self.found.iter().filter_map(|&i| hulls.get(i).copied()));
    }
}

/// Writes into `out` every pair `(i, j)`, `i < j`, of hulls whose bounding-circle centres are at
/// most `reach` apart (squared distance at most `reach²`), in that order; `order` is scratch.
pub(crate) fn pairs_within(
    hulls: &[VehicleHull],
    reach: f64,
    order: &mut Vec<(f64, usize)>,
    out: &mut Vec<(usize, usize)>,
) {
    out.clear();
    order.clear();
    order.extend(
        hulls
            .iter()
            .enumerate()
            .map(|(i, h)| (h.bounding_circle().0.x, i)),
    );
    order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let reach2 = reach * reach;
    // A pair within reach is within reach along x; the sweep's bound allows for rounding.
    let along_x = reach * (1.0 + 1e-9) + 1e-9;
    for (k, &(x, i)) in order.iter().enumerate() {
        let a = hulls[i].bounding_circle().0;
        for &(x2, j) in &order[k + 1..] {
            if x2 - x > along_x {
                break;
            }
            if a.distance_squared(hulls[j].bounding_circle().0) <= reach2 {
                out.push((i.min(j), i.max(j)));
            }
        }
    }
    out.sort_unstable();
}

/// Every pair of hulls within `reach`, comparing each: the plain twin of [`pairs_within`].
#[cfg(test)]
pub(crate) fn pairs_within_by_all(hulls: &[VehicleHull], reach: f64) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    for (i, a) in hulls.iter().enumerate() {
        for (j, b) in hulls.iter().enumerate().skip(i + 1) {
            if a.bounding_circle()
                .0
                .distance_squared(b.bounding_circle().0)
                <= reach * reach
            {
                out.push((i, j));
            }
        }
    }
    out
}

/// Every hull but the one at `except`: the plain twin of [`HullGrid::near_into`].
#[cfg(test)]
pub(crate) fn all_but(hulls: &[VehicleHull], except: usize) -> Vec<VehicleHull> {
    hulls
        .iter()
        .enumerate()
        .filter(|&(j, _)| j != except)
        .map(|(_, h)| *h)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use shoal_geom::{Obstacle, Pose, Sonar, SonarConfig, World};

    proptest! {
        #[test]
        fn a_ping_sees_the_same_through_the_grid_as_past_every_hull(
            fleet in prop::collection::vec(
                (-400.0..400.0f64, -400.0..400.0f64, -3.2..3.2f64), 1..60),
            spread in 0.05..1.0f64,
            range in 5.0..150.0f64,
        ) {
            let sonar = Sonar::new(SonarConfig { max_range: range, ..SonarConfig::default() })
                .unwrap();
            let world = World::new(vec![Obstacle::circle(DVec2::new(30.0, 10.0), 5.0).unwrap()]);
            let poses: Vec<Pose> = fleet
                .iter()
                .map(|&(x, y, h)| Pose { position: DVec2::new(x, y) * spread, heading: h })
                .collect();
            let hulls: Vec<VehicleHull> = poses
                .iter()
                .map(|p| VehicleHull::facing(p.position, DVec2::from_angle(p.heading), 1.6, 0.095))
                .collect();
            let mut grid = HullGrid::default();
            grid.rebuild(&hulls, sonar.max_range(), |_| false);
            let mut near = Vec::new();
            for (i, pose) in poses.iter().enumerate() {
                grid.near_into(&hulls, pose.position, i, &mut near);
                let mut rng = ChaCha8Rng::seed_from_u64(1);
                let through_grid = sonar.scan(&world, &near, pose, &mut rng);
                let past_all = sonar.scan(&world, &all_but(&hulls, i), pose, &mut rng);
                prop_assert!(through_grid == past_all, "vehicle {i}: the scans differ");
                prop_assert!(near.len() < hulls.len());
            }
        }

        #[test]
        fn the_sweep_finds_the_pairs_that_comparing_every_one_does(
            fleet in prop::collection::vec((-50.0..50.0f64, -50.0..50.0f64, -3.2..3.2f64), 0..80),
            spread in 0.01..1.0f64,
            reach in 0.0..10.0f64,
            repeat in 0usize..4,
        ) {
            let mut hulls: Vec<VehicleHull> = fleet
                .iter()
                .map(|&(x, y, h)| {
                    VehicleHull::facing(DVec2::new(x, y) * spread, DVec2::from_angle(h), 1.6, 0.095)
                })
                .collect();
            // Vehicles at the same place, and on one line.
            let copies: Vec<VehicleHull> = hulls.iter().take(repeat).copied().collect();
            hulls.extend(copies);
            let (mut order, mut pairs) = (Vec::new(), Vec::new());
            pairs_within(&hulls, reach, &mut order, &mut pairs);
            prop_assert_eq!(pairs, pairs_within_by_all(&hulls, reach));
        }
    }
}
