//! The true world: the obstacles, with a bounding-volume hierarchy as broad phase so that every
//! query costs what lies near the query, not what the world holds.
//!
//! Only the sonar model and the simulator's ground-truth checks read a `World`; pilots never do.

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query::Ray;

use crate::math::DVec2;
use crate::shape::Obstacle;

/// The ground-truth obstacles of a scenario.
#[derive(Debug, Clone)]
pub struct World {
    obstacles: Vec<Obstacle>,
    bvh: Bvh,
}

impl Default for World {
    fn default() -> Self {
        Self::new(Vec::new())
    }
}

impl World {
    /// A world of these obstacles (indices into the vector are the obstacles' ids).
    pub fn new(obstacles: Vec<Obstacle>) -> Self {
        let leaves: Vec<Aabb> = obstacles.iter().map(Obstacle::aabb).collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &leaves);
        Self { obstacles, bvh }
    }

    /// All obstacles, indexed by id.
    pub fn obstacles(&self) -> &[Obstacle] {
        &self.obstacles
    }

    /// Calls `f(id, obstacle)` for every obstacle whose bounds meet the square of half-side
    /// `radius` around `center` (a superset of those within `radius`).
    pub fn for_each_near(&self, center: DVec2, radius: f64, f: impl FnMut(usize, &Obstacle)) {
        self.for_each_in_box(
            center - DVec2::splat(radius),
            center + DVec2::splat(radius),
            f,
        );
    }

    /// Calls `f(id, obstacle)` for every obstacle whose bounds meet the box `[mins, maxs]`.
    pub fn for_each_in_box(&self, mins: DVec2, maxs: DVec2, mut f: impl FnMut(usize, &Obstacle)) {
        if self.obstacles.is_empty() {
            return;
        }
        let query = Aabb::new(mins, maxs);
        for id in self.bvh.intersect_aabb(&query) {
            let id = id as usize;
            f(id, &self.obstacles[id]);
        }
    }

    /// The nearest obstacle within `max_distance` of the point: `(id, distance)`; 0 inside.
    pub fn nearest(&self, point: DVec2, max_distance: f64) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        self.for_each_near(point, max_distance, |id, obstacle| {
            let d = obstacle.distance_to_point(point);
            if d <= max_distance && best.is_none_or(|(_, b)| d < b) {
                best = Some((id, d));
            }
        });
        best
    }

    /// The first obstacle that contains the point, if any.
    pub fn obstacle_at(&self, point: DVec2) -> Option<usize> {
        let mut found = None;
        self.for_each_near(point, 0.0, |id, obstacle| {
            if found.is_none() && obstacle.contains(point) {
                found = Some(id);
            }
        });
        found
    }

    /// The first obstacle hit along the unit `dir` from `origin` within `max_range`, using parry's
    /// BVH ray cast: `(id, range)`.
    pub fn cast_ray(&self, origin: DVec2, dir: DVec2, max_range: f64) -> Option<(usize, f64)> {
        if self.obstacles.is_empty() {
            return None;
        }
        let ray = Ray::new(origin, dir);
        self.bvh
            .cast_ray(&ray, max_range, |id, best| {
                self.obstacles[id as usize].cast_ray(origin, dir, best)
            })
            .map(|(id, range)| (id as usize, range))
    }

    /// The same answer as [`World::cast_ray`] by testing every obstacle: the oracle for tests and
    /// the baseline for benches.
    pub fn cast_ray_brute_force(
        &self,
        origin: DVec2,
        dir: DVec2,
        max_range: f64,
    ) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (id, obstacle) in self.obstacles.iter().enumerate() {
            let limit = best.map_or(max_range, |(_, b)| b);
            if let Some(range) = obstacle.cast_ray(origin, dir, limit)
                && best.is_none_or(|(_, b)| range < b)
            {
                best = Some((id, range));
            }
        }
        best
    }
}
