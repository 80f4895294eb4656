//! The leader's way out of a local minimum (not in the paper): a purely local planner meets
//! obstacles it cannot get round by heading for the goal (a long barrier with its opening off
//! to one side, a zig-zag harbour entrance, a bay). When the leader has made no progress for a
//! while, it follows the boundary of what it perceives, keeping it on one side, until the way
//! to the goal is clear and it is nearer the goal than when it began (the leave rule of the
//! Bug family of planners, Lumelsky and Stepanov 1987). A loop back to where it began, or a
//! boundary longer than its budget, sends it round the other side; when both sides fail it
//! gives up, saying so.

use shoal_geom::{DVec2, Pose, heading_of};

/// The correction toward (or away from) the boundary per metre off the desired distance, rad.
const DISTANCE_GAIN: f64 = 2.0 * std::f64::consts::PI / 180.0;
/// The largest correction, rad (45 deg).
const MAX_CORRECTION: f64 = std::f64::consts::FRAC_PI_4;
/// With no boundary point in reach, the heading turns this far toward the boundary's side, rad
/// (round a corner, to find it again).
const SEARCH_TURN: f64 = 25.0 * std::f64::consts::PI / 180.0;
/// Back within this distance of where the escape began, m...
const LOOP_RADIUS: f64 = 25.0;
/// ... after at least this much travel, the leader has gone round in a loop, m.
const LOOP_MIN_TRAVEL: f64 = 150.0;

/// An escape in progress.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Escape {
    /// Which side the boundary is kept on: +1 port, -1 starboard.
    pub(crate) boundary_side: f64,
    /// Where it began.
    start: DVec2,
    /// The distance to the goal when it began, m.
    pub(crate) start_goal_m: f64,
    /// Distance travelled since, m.
    travelled_m: f64,
    last: DVec2,
    /// Whether this is the second side tried.
    pub(crate) second_side: bool,
}

impl Escape {
    /// An escape from `position`, `goal_m` from the goal, keeping the boundary on `side`.
    pub(crate) fn new(boundary_side: f64, position: DVec2, goal_m: f64, second_side: bool) -> Self {
        Self {
            boundary_side,
            start: position,
            start_goal_m: goal_m,
            travelled_m: 0.0,
            last: position,
            second_side,
        }
    }

    /// Adds the travel to `position`.
    pub(crate) fn advance(&mut self, position: DVec2) {
        self.travelled_m += self.last.distance(position);
        self.last = position;
    }

    /// Whether the escape has failed: a loop back to its start, or more travel than `budget_m`.
    pub(crate) fn failed(&self, position: DVec2, budget_m: f64) -> bool {
        self.travelled_m > budget_m
            || (self.travelled_m > LOOP_MIN_TRAVEL && position.distance(self.start) < LOOP_RADIUS)
    }

    /// The heading along the boundary: tangent to the nearest of `points` within `reach`,
    /// keeping it on the escape's side at `desired` distance (turning toward it when farther,
    /// away when nearer); with none in reach, a turn toward the boundary's side.
    pub(crate) fn heading(&self, pose: &Pose, points: &[DVec2], desired: f64, reach: f64) -> f64 {
        let nearest = points
            .iter()
            .map(|q| (q.distance_squared(pose.position), *q))
            .filter(|(d2, _)| *d2 <= reach * reach)
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let s = self.boundary_side;
        match nearest {
            None => shoal_geom::wrap_angle(pose.heading + s * SEARCH_TURN),
            Some((d2, q)) => {
                let toward = heading_of(q - pose.position);
                // Boundary to port: move with it on the left, i.e. 90 deg clockwise of it.
                let tangent = toward - s * std::f64::consts::FRAC_PI_2;
                let correction =
                    (DISTANCE_GAIN * (d2.sqrt() - desired)).clamp(-MAX_CORRECTION, MAX_CORRECTION);
                shoal_geom::wrap_angle(tangent + s * correction)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_boundary_stays_on_its_side() {
        // A wall to the east, the vehicle heading north: keeping it to starboard means north.
        let wall: Vec<DVec2> = (0..20)
            .map(|k| DVec2::new(20.0, k as f64 * 2.0 - 20.0))
            .collect();
        let pose = Pose::new(DVec2::new(0.0, 0.0), std::f64::consts::FRAC_PI_2);
        let starboard = Escape::new(-1.0, pose.position, 100.0, false);
        let h = starboard.heading(&pose, &wall, 20.0, 60.0);
        assert!((h - std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{h}");
        // Too far from it: turn toward it (east of north); too near: away.
        let far = starboard.heading(&pose, &wall, 10.0, 60.0);
        assert!(far < std::f64::consts::FRAC_PI_2, "{far}");
        let near = starboard.heading(&pose, &wall, 30.0, 60.0);
        assert!(near > std::f64::consts::FRAC_PI_2, "{near}");
        // Kept to port instead, it goes south.
        let port = Escape::new(1.0, pose.position, 100.0, false);
        let h = port.heading(&pose, &wall, 20.0, 60.0);
        assert!((h + std::f64::consts::FRAC_PI_2).abs() < 1e-9, "{h}");
        // Nothing in reach: turn toward the side.
        let lost = starboard.heading(&pose, &[], 20.0, 60.0);
        assert!(lost < pose.heading);
    }

    #[test]
    fn loops_and_budgets_fail() {
        let mut e = Escape::new(1.0, DVec2::ZERO, 100.0, false);
        for k in 0..=100 {
            let a = k as f64 / 100.0 * std::f64::consts::TAU;
            e.advance(DVec2::new(40.0 * a.sin(), 40.0 - 40.0 * a.cos()));
        }
        assert!(e.failed(DVec2::new(0.5, 0.0), 10_000.0));
        let mut straight = Escape::new(1.0, DVec2::ZERO, 100.0, false);
        straight.advance(DVec2::new(300.0, 0.0));
        assert!(!straight.failed(DVec2::new(300.0, 0.0), 1000.0));
        assert!(straight.failed(DVec2::new(300.0, 0.0), 200.0));
    }
}
