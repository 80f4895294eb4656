//! The way to the goal round what the vehicle has already seen. The sector planner (paper §1)
//! looks one fan ahead and scores each sector by its angle to the goal; where the goal's
//! bearing leads into obstacles that memory already shows to be closed for the group (a gap
//! too narrow, a pocket in clutter, the bottom of a bay), it keeps steering into them. A route
//! searched on the perceived hulls, with water never seen taken as free, gives the planner the
//! bearing of the way round instead: the shortest path on a grid for a disc as wide as the
//! group's narrowest passage (the free-space assumption of navigation in unknown terrain), its
//! first leg pulled straight. Where nothing seen lies across the goal's bearing the route is the
//! bearing itself, so in open water the method is the paper's.

use pathfinding::prelude::astar;
use shoal_geom::{DVec2, Hull, angle_diff, heading_of, point_segment_distance};

/// The grid's cell, m: fine enough that a passage the group fits through shows as free cells
/// (the disc is shrunk by [`CELL_SLACK`] cells to make sure of it), coarse enough that a search
/// over the window costs a few milliseconds at most (the harbour scene of the robustness tests:
/// 0.45 ms per leader decision on average, 2.4 ms at most, wall clock).
const CELL_M: f64 = 2.5;
/// How much of a cell the disc is shrunk by: a passage exactly as wide as the disc then keeps a
/// strip of free cell centres at least a cell and a half wide, which an eight-connected path can
/// always follow whatever the passage's direction.
const CELL_SLACK: f64 = 0.75;
/// Half the side of the square window searched, centred on the vehicle, m. Beyond it the goal
/// is reached in a straight line from the window's edge (the heuristic exit).
const HALF_SPAN_M: f64 = 160.0;
/// A route is not worth searching for a disc narrower than this share of the one asked for
/// (the vehicle already closer to something than that): the planner's tight water decides.
const MIN_DISC_SHARE: f64 = 0.5;
/// The straight way is open when it keeps the leg's radius to within this, m: the distances
/// come from an iterative query whose precision is far finer.
const LEG_TOLERANCE_M: f64 = 1e-6;
/// Path costs in millimetres, so that the search runs on integers.
const MM: f64 = 1000.0;
/// Within this much beyond the disc, a cell costs more the nearer it is to an obstacle, m: the
/// route keeps to the middle of a gap and to open water where the detour is short, which leaves
/// the vehicle room to turn (a costmap's inflation).
const INFLATION_M: f64 = 10.0;
/// A step into a cell right at the disc costs this much more than one in open water (the extra
/// falls linearly to nothing at [`INFLATION_M`] beyond it).
const INFLATION_COST: f64 = 2.0;

/// Which way round the obstacle across the goal's bearing a route goes: the sign of its first
/// heading's angle from the bearing (positive: to port, counter-clockwise).
pub(crate) type Side = f64;

/// What the route says of the way to the goal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Route {
    /// Nothing seen lies across the straight line to the goal (within the window).
    Direct,
    /// The straight line is closed; the way round starts along this heading, rad, and is this
    /// long to the goal, m.
    Round {
        heading: f64,
        length_m: f64,
        side: Side,
    },
    /// No way is open on the grid (or the vehicle is too close to something to search one).
    Closed,
}

/// The search grid and its buffers, kept from decision to decision.
#[derive(Debug, Clone, Default)]
pub(crate) struct Router {
    /// Cells per side.
    n: usize,
    /// The window's lower-left corner, on a multiple of the cell (so that grids searched from
    /// nearby positions share their cells).
    origin: DVec2,
    /// Each cell centre's distance to the nearest hull outline, m, up to the disc plus
    /// [`INFLATION_M`] (farther ones hold that).
    clear: Vec<f64>,
    /// The disc's radius the grid was laid out for, m.
    disc: f64,
    /// The radius a straight leg must keep, m: the disc before its shrinking for the grid, so
    /// that a gap the group does not fit through is never taken for a straight way.
    leg: f64,
    /// Cells of the toll line (see [`Router::route`]'s `keep`).
    tolled: Vec<bool>,
    /// The toll in path cost, mm.
    toll: u64,
    path: Vec<DVec2>,
}

/// A node of the search: a cell's index, or the exit beyond the window.
type Node = u32;
const EXIT: Node = u32::MAX;

impl Router {
    /// The route from `from` to `goal` for a disc of radius `clearance` round the `hulls`
    /// (those listed in `ids`), its first leg pulled straight for at most `lookahead` m.
    ///
    /// With `keep = Some((side, toll_m))` a route round the other side costs `toll_m` more: a
    /// toll line runs from where the goal's bearing first meets an obstacle to the window's edge
    /// on that other side, which every way round that side must cross. As more of an obstacle
    /// comes into view the shorter side can change from one decision to the next; without the
    /// toll the vehicle would swing from one to the other and go round neither.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn route(
        &mut self,
        from: DVec2,
        goal: DVec2,
        hulls: &[Hull],
        ids: &[usize],
        clearance: f64,
        lookahead: f64,
        keep: Option<(Side, f64)>,
    ) -> Route {
        if !(from.is_finite() && goal.is_finite() && clearance > 0.0) {
            return Route::Direct;
        }
        let nearest = ids
            .iter()
            .map(|&i| hulls[i].distance_to_point(from))
            .fold(f64::INFINITY, f64::min);
        // The disc, shrunk so that the vehicle's own cell is free of it.
        let disc = (clearance - CELL_SLACK * CELL_M)
            .min(nearest - std::f64::consts::FRAC_1_SQRT_2 * CELL_M);
        if disc < MIN_DISC_SHARE * clearance {
            return Route::Closed;
        }
        self.lay_out(from, hulls, ids, disc);
        self.leg = clearance.min(nearest);
        let Some(start) = self.cell_of(from) else {
            return Route::Direct;
        };
        // The straight line, up to the goal or the window's edge, measured on the hulls
        // themselves: a cell's centre may lie farther from the line than a gap's margin.
        let end = self.clip(from, goal);
        let leg = self.leg;
        let straight_free = Hull::from_points(&[from, end]).is_none_or(|line| {
            ids.iter()
                .all(|&i| !hulls[i].gap_at_most(&line, leg - LEG_TOLERANCE_M))
        });
        if straight_free {
            return Route::Direct;
        }
        let goal_cell = self.cell_of(goal);
        if let Some(g) = goal_cell {
            self.clear[g as usize] = self.disc;
        }
        self.lay_toll(from, end, keep);
        let n = self.n as i64;
        let straight = (CELL_M * MM).round() as u64;
        let diagonal = (CELL_M * std::f64::consts::SQRT_2 * MM).round() as u64;
        let to_goal = |p: DVec2| (p.distance(goal) * MM).floor() as u64;
        let found = astar(
            &start,
            |&node| {
                // At most eight neighbours and the exit, without an allocation per node.
                let mut next = [(EXIT, 0u64); 9];
                let mut count = 0;
                if node != EXIT {
                    let (i, j) = ((node as i64) % n, (node as i64) / n);
                    for (di, dj) in [
                        (1, 0),
                        (-1, 0),
                        (0, 1),
                        (0, -1),
                        (1, 1),
                        (1, -1),
                        (-1, 1),
                        (-1, -1),
                    ] {
                        let (a, b) = (i + di, j + dj);
                        if a < 0 || b < 0 || a >= n || b >= n {
                            continue;
                        }
                        let k = (b * n + a) as usize;
                        if !self.blocked(k) {
                            let step = if di != 0 && dj != 0 {
                                diagonal
                            } else {
                                straight
                            };
                            next[count] = (k as Node, self.step_cost(k, step));
                            count += 1;
                        }
                    }
                    if goal_cell.is_none() && (i == 0 || j == 0 || i == n - 1 || j == n - 1) {
                        next[count] = (EXIT, to_goal(self.center(node)));
                        count += 1;
                    }
                }
                next.into_iter().take(count)
            },
            |&node| {
                if node == EXIT {
                    0
                } else {
                    to_goal(self.center(node))
                }
            },
            |&node| Some(node) == goal_cell || node == EXIT,
        );
        let Some((nodes, cost)) = found else {
            return Route::Closed;
        };
        let mut path = std::mem::take(&mut self.path);
        path.clear();
        path.extend(
            nodes
                .iter()
                .filter(|&&k| k != EXIT)
                .skip(1)
                .map(|&k| self.center(k)),
        );
        self.path = path;
        if goal_cell.is_some() {
            // The goal itself, not its cell's centre, ends the path.
            self.path.pop();
            self.path.push(goal);
        }
        let Some(aim) = self.pulled(from, lookahead) else {
            return Route::Closed;
        };
        let heading = heading_of(aim - from);
        Route::Round {
            heading,
            length_m: cost as f64 / MM,
            side: angle_diff(heading, heading_of(goal - from)).signum(),
        }
    }

    /// Marks the toll line for `keep` (none without it): from the first point of the segment
    /// `from`-`end` nearer an obstacle than a leg may come, square to the segment toward the side
    /// not kept, to the window's edge; two cells wide, so that no diagonal step slips through.
    fn lay_toll(&mut self, from: DVec2, end: DVec2, keep: Option<(Side, f64)>) {
        self.tolled.clear();
        self.tolled.resize(self.n * self.n, false);
        self.toll = 0;
        let Some((side, toll_m)) = keep.filter(|(side, toll)| *side != 0.0 && *toll > 0.0) else {
            return;
        };
        let own = self.cell_of(from);
        let steps = (from.distance(end) / (0.5 * CELL_M)).ceil().max(1.0) as usize;
        let Some(hit) = (1..=steps)
            .map(|k| from.lerp(end, k as f64 / steps as f64))
            .find(|&p| {
                self.cell_of(p)
                    .is_some_and(|c| Some(c) != own && self.clear[c as usize] < self.leg)
            })
        else {
            return;
        };
        self.toll = (toll_m * MM).round() as u64;
        let along = (end - from).normalize_or_zero();
        // Square to the bearing, away from the side kept.
        let away = DVec2::new(along.y, -along.x) * side;
        let length = 2.0 * HALF_SPAN_M * std::f64::consts::SQRT_2;
        let steps = (length / (0.5 * CELL_M)).ceil() as usize;
        for k in 0..=steps {
            let p = hit + away * (k as f64 * 0.5 * CELL_M);
            let Some(c) = self.cell_of(p) else {
                break;
            };
            let (i, j) = (c as usize % self.n, c as usize / self.n);
            for (a, b) in [(i, j), (i + 1, j), (i, j + 1), (i + 1, j + 1)] {
                if a < self.n && b < self.n {
                    self.tolled[b * self.n + a] = true;
                }
            }
        }
    }

    /// Whether cell `k`'s centre is within the disc of an obstacle.
    fn blocked(&self, k: usize) -> bool {
        self.clear[k] < self.disc
    }

    /// The cost of a step of `step` into cell `k` (see [`INFLATION_COST`]), and the toll on the
    /// toll line.
    fn step_cost(&self, k: usize, step: u64) -> u64 {
        let shortfall = ((self.disc + INFLATION_M - self.clear[k]) / INFLATION_M).clamp(0.0, 1.0);
        let toll = if self.tolled[k] { self.toll } else { 0 };
        step + (step as f64 * INFLATION_COST * shortfall).round() as u64 + toll
    }

    /// Each cell's distance to the hulls' outlines, up to the disc plus the inflation.
    fn lay_out(&mut self, from: DVec2, hulls: &[Hull], ids: &[usize], disc: f64) {
        self.n = (2.0 * HALF_SPAN_M / CELL_M).ceil() as usize;
        self.origin = ((from - DVec2::splat(HALF_SPAN_M)) / CELL_M).floor() * CELL_M;
        self.disc = disc;
        let reach = disc + INFLATION_M;
        self.clear.clear();
        self.clear.resize(self.n * self.n, reach);
        for &id in ids {
            let v = hulls[id].vertices();
            match v.len() {
                0 => {}
                1 => self.mark(v[0], v[0], reach),
                len => {
                    for k in 0..len {
                        self.mark(v[k], v[(k + 1) % len], reach);
                        if len == 2 {
                            break;
                        }
                    }
                }
            }
        }
    }

    /// Lowers the distance of the cells whose centres lie within `reach` of the segment `a`-`b`
    /// to theirs from it.
    fn mark(&mut self, a: DVec2, b: DVec2, reach: f64) {
        let n = self.n as f64;
        let lo = (a.min(b) - DVec2::splat(reach) - self.origin) / CELL_M - 0.5;
        let hi = (a.max(b) + DVec2::splat(reach) - self.origin) / CELL_M - 0.5;
        if hi.x < 0.0 || hi.y < 0.0 || lo.x > n - 1.0 || lo.y > n - 1.0 {
            return;
        }
        let (i0, j0) = (lo.x.ceil().max(0.0) as usize, lo.y.ceil().max(0.0) as usize);
        let (i1, j1) = (
            hi.x.floor().min(n - 1.0) as usize,
            hi.y.floor().min(n - 1.0) as usize,
        );
        for j in j0..=j1 {
            for i in i0..=i1 {
                let c = self.origin + DVec2::new(i as f64 + 0.5, j as f64 + 0.5) * CELL_M;
                let cell = &mut self.clear[j * self.n + i];
                *cell = cell.min(point_segment_distance(c, a, b));
            }
        }
    }

    fn cell_of(&self, p: DVec2) -> Option<Node> {
        let q = ((p - self.origin) / CELL_M).floor();
        let n = self.n as f64;
        (q.x >= 0.0 && q.y >= 0.0 && q.x < n && q.y < n)
            .then(|| (q.y as usize * self.n + q.x as usize) as Node)
    }

    fn center(&self, node: Node) -> DVec2 {
        let k = node as usize;
        self.origin + DVec2::new((k % self.n) as f64 + 0.5, (k / self.n) as f64 + 0.5) * CELL_M
    }

    /// `to`, or where the segment from `from` toward it leaves the window.
    fn clip(&self, from: DVec2, to: DVec2) -> DVec2 {
        let lo = self.origin;
        let hi = self.origin + DVec2::splat(self.n as f64 * CELL_M);
        let d = to - from;
        let mut t: f64 = 1.0;
        for (p, dp, l, h) in [(from.x, d.x, lo.x, hi.x), (from.y, d.y, lo.y, hi.y)] {
            if dp > 0.0 {
                t = t.min((h - p) / dp);
            } else if dp < 0.0 {
                t = t.min((l - p) / dp);
            }
        }
        from + d * t.clamp(0.0, 1.0)
    }

    /// Whether the segment from `from` to `to` crosses no cell nearer an obstacle than a leg
    /// may come (the vehicle's own cell aside), sampled every half cell.
    fn line_free(&self, from: DVec2, to: DVec2) -> bool {
        let own = self.cell_of(from);
        let steps = (from.distance(to) / (0.5 * CELL_M)).ceil().max(1.0) as usize;
        (1..=steps).all(|k| {
            let p = from.lerp(to, k as f64 / steps as f64);
            match self.cell_of(p) {
                Some(c) => Some(c) == own || self.clear[c as usize] >= self.leg,
                None => true,
            }
        })
    }

    /// The farthest point of the path, at most `lookahead` m along it, in a straight line of
    /// free cells from `from` (the path's first point if even that is not).
    fn pulled(&self, from: DVec2, lookahead: f64) -> Option<DVec2> {
        let first = *self.path.first()?;
        let mut aim = first;
        let mut along = from.distance(first);
        let mut previous = first;
        for &p in &self.path[1..] {
            along += previous.distance(p);
            previous = p;
            if along > lookahead || !self.line_free(from, p) {
                break;
            }
            aim = p;
        }
        Some(aim)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(center: DVec2, half: f64) -> Hull {
        let h = DVec2::splat(half);
        let hh = DVec2::new(half, -half);
        Hull::from_points(&[center - h, center + hh, center + h, center - hh]).unwrap()
    }

    #[test]
    fn in_open_water_the_route_is_the_goal_s_bearing() {
        let mut router = Router::default();
        let hulls = [square(DVec2::new(50.0, 60.0), 5.0)];
        let r = router.route(
            DVec2::ZERO,
            DVec2::new(500.0, 0.0),
            &hulls,
            &[0],
            10.2,
            60.0,
            None,
        );
        assert_eq!(r, Route::Direct);
    }

    #[test]
    fn a_gap_narrower_than_the_disc_is_gone_round() {
        // Two blocks 15 m apart across the goal's bearing, open water round them.
        let hulls = [
            square(DVec2::new(60.0, 12.5), 5.0),
            square(DVec2::new(60.0, -12.5), 5.0),
        ];
        let mut router = Router::default();
        let r = router.route(
            DVec2::ZERO,
            DVec2::new(500.0, 0.0),
            &hulls,
            &[0, 1],
            10.2,
            60.0,
            None,
        );
        let Route::Round {
            heading, length_m, ..
        } = r
        else {
            panic!("expected a way round, got {r:?}");
        };
        // Round one block or the other: well off the goal's bearing.
        assert!(
            heading.to_degrees().abs() > 10.0,
            "{}",
            heading.to_degrees()
        );
        assert!(length_m > 500.0 && length_m < 540.0, "{length_m}");
    }

    #[test]
    fn a_gap_wider_than_the_disc_is_taken() {
        let hulls = [
            square(DVec2::new(60.0, 17.0), 5.0),
            square(DVec2::new(60.0, -17.0), 5.0),
        ];
        let mut router = Router::default();
        let r = router.route(
            DVec2::ZERO,
            DVec2::new(500.0, 0.0),
            &hulls,
            &[0, 1],
            10.2,
            60.0,
            None,
        );
        assert_eq!(r, Route::Direct);
    }

    #[test]
    fn the_side_kept_is_left_only_for_a_way_shorter_by_more_than_the_toll() {
        // A wall across the bearing, ending 50 m to port and 70 m to starboard.
        let wall = Hull::from_points(&[
            DVec2::new(60.0, -70.0),
            DVec2::new(65.0, -70.0),
            DVec2::new(65.0, 50.0),
            DVec2::new(60.0, 50.0),
        ])
        .unwrap();
        let side_of = |keep| {
            let mut router = Router::default();
            match router.route(
                DVec2::ZERO,
                DVec2::new(300.0, 0.0),
                std::slice::from_ref(&wall),
                &[0],
                10.2,
                60.0,
                keep,
            ) {
                Route::Round { side, .. } => side,
                r => panic!("expected a way round, got {r:?}"),
            }
        };
        // Free to choose: the shorter way, to port.
        assert_eq!(side_of(None), 1.0);
        // Kept to starboard at a toll of 80 m: the other way is not 80 m shorter.
        assert_eq!(side_of(Some((-1.0, 80.0))), -1.0);
        // A toll of a metre does not outweigh the 20 m more to starboard.
        assert_eq!(side_of(Some((-1.0, 1.0))), 1.0);
        // Kept to port: port.
        assert_eq!(side_of(Some((1.0, 80.0))), 1.0);
    }

    #[test]
    fn a_gap_a_little_wider_than_the_disc_is_taken_wherever_the_cells_fall() {
        // 21 m between the blocks for a disc of 10.2 m: 0.3 m to spare on either side, less
        // than a cell; the vehicle's offset moves the cells against the gap.
        let hulls = [
            square(DVec2::new(60.0, 15.5), 5.0),
            square(DVec2::new(60.0, -15.5), 5.0),
        ];
        for k in 0..10 {
            let from = DVec2::new(0.25 * k as f64, 0.0);
            let mut router = Router::default();
            let r = router.route(
                from,
                DVec2::new(500.0, 0.0),
                &hulls,
                &[0, 1],
                10.2,
                60.0,
                None,
            );
            assert_eq!(r, Route::Direct, "from {from}");
        }
    }
}
