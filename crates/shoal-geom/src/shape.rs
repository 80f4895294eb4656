//! Obstacles as the paper's simulator has them: cylinders (circles at the operating depth), cuboids
//! (rotated rectangles) and irregular polygons, possibly non-convex (a seamount's contour).
//!
//! Each obstacle keeps its parry collider next to the user-facing description, so the sonar and the
//! ground-truth checks share one exact geometry.

use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::math::{Pose as Iso, Rotation as Rot};
use parry2d_f64::query::{PointQuery, Ray, RayCast};
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Polyline};
use parry2d_f64::utils::point_in_poly2d;

use crate::math::DVec2;

/// Why an obstacle description was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShapeError {
    /// A coordinate or size is NaN or infinite.
    #[error("{field} must be finite, got {value}")]
    NonFinite {
        /// The offending field.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A radius or half-extent is zero or negative.
    #[error("{field} must be positive, got {value} m")]
    NonPositive {
        /// The offending field.
        field: &'static str,
        /// Its value in metres.
        value: f64,
    },
    /// A polygon needs at least three distinct vertices.
    #[error("polygon needs at least 3 distinct vertices, got {count}")]
    TooFewVertices {
        /// How many distinct vertices were given.
        count: usize,
    },
    /// More vertices than [`MAX_POLYGON_VERTICES`].
    #[error("polygon has {count} vertices; at most {limit} are allowed")]
    TooManyVertices {
        /// How many were given.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// The polygon encloses no area (all vertices on a line).
    #[error("polygon has zero area (its vertices are collinear)")]
    ZeroArea,
    /// Two non-adjacent edges cross, so the polygon has no well-defined inside.
    #[error("polygon edges {first} and {second} cross; the outline must be simple")]
    SelfIntersecting {
        /// Index of the first edge (from vertex `first` to `first + 1`).
        first: usize,
        /// Index of the second edge.
        second: usize,
    },
}

/// What an obstacle is, as a user describes it.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A vertical cylinder, seen at the operating depth as a circle.
    Circle {
        /// Centre in the world frame, m.
        center: DVec2,
        /// Radius, m.
        radius: f64,
    },
    /// A cuboid, seen at the operating depth as a rotated rectangle.
    Rect {
        /// Centre in the world frame, m.
        center: DVec2,
        /// Half of the side lengths along the rectangle's own axes, m.
        half_extents: DVec2,
        /// Rotation of the rectangle's x axis from world +x, rad.
        rotation: f64,
    },
    /// An irregular obstacle: a simple polygon, counter-clockwise, convex or not.
    Polygon {
        /// Vertices in the world frame, counter-clockwise, without repeating the first.
        vertices: Vec<DVec2>,
    },
}

#[derive(Debug, Clone)]
enum Collider {
    Ball(Ball, Iso),
    Cuboid(Cuboid, Iso),
    Convex(ConvexPolygon),
    /// A non-convex outline: rays and distances use the closed polyline, inside tests use the
    /// vertex loop.
    Concave(Polyline),
}

/// A validated obstacle with its exact geometry and bounds.
#[derive(Debug, Clone)]
pub struct Obstacle {
    shape: ObstacleShape,
    collider: Collider,
    aabb: Aabb,
    bounding_center: DVec2,
    bounding_radius: f64,
    /// The corners of a rectangle or convex polygon (empty for other shapes): from outside, the
    /// obstacle lies between the bearings of these.
    convex_corners: Vec<DVec2>,
}

fn finite(field: &'static str, value: f64) -> Result<f64, ShapeError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ShapeError::NonFinite { field, value })
    }
}

fn positive(field: &'static str, value: f64) -> Result<f64, ShapeError> {
    finite(field, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ShapeError::NonPositive { field, value })
    }
}

/// Twice the signed area of a vertex loop (positive when counter-clockwise).
pub(crate) fn twice_signed_area(vertices: &[DVec2]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|i| vertices[i].perp_dot(vertices[(i + 1) % n]))
        .sum()
}

fn segments_cross(a0: DVec2, a1: DVec2, b0: DVec2, b1: DVec2) -> bool {
    let d1 = (a1 - a0).perp_dot(b0 - a0);
    let d2 = (a1 - a0).perp_dot(b1 - a0);
    let d3 = (b1 - b0).perp_dot(a0 - b0);
    let d4 = (b1 - b0).perp_dot(a1 - b0);
    if ((d1 > 0.0 && d2 < 0.0) || (d1 < 0.0 && d2 > 0.0))
        && ((d3 > 0.0 && d4 < 0.0) || (d3 < 0.0 && d4 > 0.0))
    {
        return true;
    }
    // Touching or collinear overlap also makes the outline non-simple.
    let on = |p: DVec2, q0: DVec2, q1: DVec2, d: f64| {
        d == 0.0
            && p.x >= q0.x.min(q1.x)
            && p.x <= q0.x.max(q1.x)
            && p.y >= q0.y.min(q1.y)
            && p.y <= q0.y.max(q1.y)
    };
    on(b0, a0, a1, d1) || on(b1, a0, a1, d2) || on(a0, b0, b1, d3) || on(a1, b0, b1, d4)
}

/// The first two non-adjacent edges of the closed outline `vertices` that cross or touch, by
/// the index of their first vertex.
fn first_crossing(vertices: &[DVec2]) -> Option<(usize, usize)> {
    let n = vertices.len();
    (0..n).find_map(|i| {
        ((i + 1)..n)
            .filter(|&j| !(j == i + 1 || (i == 0 && j == n - 1)))
            .find(|&j| {
                segments_cross(
                    vertices[i],
                    vertices[(i + 1) % n],
                    vertices[j],
                    vertices[(j + 1) % n],
                )
            })
            .map(|j| (i, j))
    })
}

fn is_convex_ccw(vertices: &[DVec2]) -> bool {
    let n = vertices.len();
    (0..n).all(|i| {
        let a = vertices[i];
        let b = vertices[(i + 1) % n];
        let c = vertices[(i + 2) % n];
        (b - a).perp_dot(c - b) >= 0.0
    })
}

/// The most vertices a polygon obstacle has: the check that its outline is simple compares
/// every pair of edges (8 million pairs at the limit, a fraction of a second), and a coastline
/// this detailed is finer than the sonar resolves at any range it sees it from.
pub const MAX_POLYGON_VERTICES: usize = 4096;

impl Obstacle {
    /// A cylinder of `radius` metres centred at `center`.
    pub fn circle(center: DVec2, radius: f64) -> Result<Self, ShapeError> {
        finite("center.x", center.x)?;
        finite("center.y", center.y)?;
        positive("radius", radius)?;
        let iso = Iso::from_translation(center);
        let ball = Ball::new(radius);
        let aabb = ball.aabb(&iso);
        Ok(Self {
            shape: ObstacleShape::Circle { center, radius },
            collider: Collider::Ball(ball, iso),
            aabb,
            bounding_center: center,
            bounding_radius: radius,
            convex_corners: Vec::new(),
        })
    }

    /// A rectangle with the given centre, half extents and rotation (rad).
    pub fn rect(center: DVec2, half_extents: DVec2, rotation: f64) -> Result<Self, ShapeError> {
        finite("center.x", center.x)?;
        finite("center.y", center.y)?;
        positive("half_extents.x", half_extents.x)?;
        positive("half_extents.y", half_extents.y)?;
        finite("rotation", rotation)?;
        let iso = Iso::new(center, rotation);
        let cuboid = Cuboid::new(half_extents);
        let aabb = cuboid.aabb(&iso);
        Ok(Self {
            shape: ObstacleShape::Rect {
                center,
                half_extents,
                rotation,
            },
            collider: Collider::Cuboid(cuboid, iso),
            aabb,
            bounding_center: center,
            bounding_radius: half_extents.length(),
            convex_corners: [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                .map(|(sx, sy)| iso.transform_point(DVec2::new(sx, sy) * half_extents))
                .to_vec(),
        })
    }

    /// A simple polygon (convex or not). Clockwise input is reversed to counter-clockwise;
    /// repeated consecutive vertices and a closing repeat of the first vertex are dropped.
    pub fn polygon(vertices: &[DVec2]) -> Result<Self, ShapeError> {
        if vertices.len() > MAX_POLYGON_VERTICES {
            return Err(ShapeError::TooManyVertices {
                count: vertices.len(),
                limit: MAX_POLYGON_VERTICES,
            });
        }
        for v in vertices {
            finite("vertex.x", v.x)?;
            finite("vertex.y", v.y)?;
        }
        let mut loop_: Vec<DVec2> = Vec::with_capacity(vertices.len());
        for &v in vertices {
            if loop_.last() != Some(&v) {
                loop_.push(v);
            }
        }
        while loop_.len() > 1 && loop_.first() == loop_.last() {
            loop_.pop();
        }
        if loop_.len() < 3 {
            return Err(ShapeError::TooFewVertices { count: loop_.len() });
        }
        let area2 = twice_signed_area(&loop_);
        if area2 == 0.0 || !area2.is_finite() {
            // A symmetric bow tie has no net area either: it is reported as crossing itself,
            // which is what is wrong with it.
            let far = loop_.iter().fold(loop_[0], |f, &v| {
                if v.distance_squared(loop_[0]) > f.distance_squared(loop_[0]) {
                    v
                } else {
                    f
                }
            });
            let collinear = loop_
                .iter()
                .all(|&v| (v - loop_[0]).perp_dot(far - loop_[0]) == 0.0);
            return Err(match first_crossing(&loop_).filter(|_| !collinear) {
                Some((first, second)) => ShapeError::SelfIntersecting { first, second },
                None => ShapeError::ZeroArea,
            });
        }
        if area2 < 0.0 {
            loop_.reverse();
        }
        let n = loop_.len();
        if let Some((first, second)) = first_crossing(&loop_) {
            return Err(ShapeError::SelfIntersecting { first, second });
        }
        let (mins, maxs) = loop_.iter().fold(
            (DVec2::splat(f64::INFINITY), DVec2::splat(f64::NEG_INFINITY)),
            |(lo, hi), &v| (lo.min(v), hi.max(v)),
        );
        let aabb = Aabb::new(mins, maxs);
        let bounding_center = (mins + maxs) * 0.5;
        let bounding_radius = loop_
            .iter()
            .map(|v| v.distance(bounding_center))
            .fold(0.0, f64::max);
        let collider = if is_convex_ccw(&loop_) {
            match ConvexPolygon::from_convex_polyline_unmodified(loop_.clone()) {
                Some(poly) => Collider::Convex(poly),
                None => return Err(ShapeError::ZeroArea),
            }
        } else {
            let indices = (0..n as u32).map(|i| [i, (i + 1) % n as u32]).collect();
            Collider::Concave(Polyline::new(loop_.clone(), Some(indices)))
        };
        let convex_corners = match collider {
            Collider::Convex(_) => loop_.clone(),
            _ => Vec::new(),
        };
        Ok(Self {
            shape: ObstacleShape::Polygon { vertices: loop_ },
            collider,
            aabb,
            bounding_center,
            bounding_radius,
            convex_corners,
        })
    }

    /// The description this obstacle was built from (normalised for polygons).
    pub fn shape(&self) -> &ObstacleShape {
        &self.shape
    }

    /// World-frame axis-aligned bounds: `(mins, maxs)`.
    pub fn bounds(&self) -> (DVec2, DVec2) {
        (self.aabb.mins, self.aabb.maxs)
    }

    pub(crate) fn aabb(&self) -> Aabb {
        self.aabb
    }

    /// A circle containing the whole obstacle: `(centre, radius)`. Used for angular culling.
    pub fn bounding_circle(&self) -> (DVec2, f64) {
        (self.bounding_center, self.bounding_radius)
    }

    /// The corners of a rectangle or convex polygon, world frame; `None` for other shapes.
    pub(crate) fn convex_corners(&self) -> Option<&[DVec2]> {
        (!self.convex_corners.is_empty()).then_some(&self.convex_corners[..])
    }

    /// Whether the point is inside or on the obstacle.
    pub fn contains(&self, point: DVec2) -> bool {
        match &self.collider {
            Collider::Ball(s, iso) => s.contains_point(iso, point),
            Collider::Cuboid(s, iso) => s.contains_point(iso, point),
            Collider::Convex(s) => s.contains_local_point(point),
            Collider::Concave(_) => match &self.shape {
                ObstacleShape::Polygon { vertices } => point_in_poly2d(point, vertices),
                _ => false,
            },
        }
    }

    /// Distance from the point to the obstacle; 0 when the point is inside.
    pub fn distance_to_point(&self, point: DVec2) -> f64 {
        match &self.collider {
            Collider::Ball(s, iso) => s.distance_to_point(iso, point, true),
            Collider::Cuboid(s, iso) => s.distance_to_point(iso, point, true),
            Collider::Convex(s) => s.distance_to_local_point(point, true),
            Collider::Concave(s) => {
                if self.contains(point) {
                    0.0
                } else {
                    s.distance_to_local_point(point, false)
                }
            }
        }
    }

    /// [`Obstacle::distance_to_point`] for each of several points, the same to the bit: the
    /// obstacle's kind is looked up once, and the points' arithmetic runs side by side.
    pub fn distances_to_points<const N: usize>(&self, points: &[DVec2; N]) -> [f64; N] {
        match &self.collider {
            Collider::Ball(s, iso) => points.map(|p| s.distance_to_point(iso, p, true)),
            Collider::Cuboid(s, iso) => points.map(|p| s.distance_to_point(iso, p, true)),
            Collider::Convex(s) => points.map(|p| s.distance_to_local_point(p, true)),
            Collider::Concave(_) => points.map(|p| self.distance_to_point(p)),
        }
    }

    /// Range along the unit direction `dir` from `origin` to the obstacle's surface, if it is hit
    /// within `max_range`. A ray starting inside the obstacle hits at range 0 (it is solid).
    pub fn cast_ray(&self, origin: DVec2, dir: DVec2, max_range: f64) -> Option<f64> {
        let ray = Ray::new(origin, dir);
        match &self.collider {
            Collider::Ball(s, iso) => {
                s.cast_local_ray(&Ray::new(origin - iso.translation, dir), max_range, true)
            }
            Collider::Cuboid(s, iso) => s.cast_ray(iso, &ray, max_range, true),
            Collider::Convex(s) => s.cast_local_ray(&ray, max_range, true),
            Collider::Concave(s) => {
                if self.contains(origin) {
                    Some(0.0)
                } else {
                    s.cast_local_ray(&ray, max_range, false)
                }
            }
        }
    }

    /// This obstacle readied for many rays from one `origin` (a sonar ping): what depends only on
    /// the origin is worked out once. Each [`RaysFrom::cast`] returns exactly what
    /// [`Obstacle::cast_ray`] returns from that origin.
    pub fn rays_from(&self, origin: DVec2) -> RaysFrom<'_> {
        let kind = match &self.collider {
            Collider::Ball(s, iso) => {
                let rel = origin - iso.translation;
                RaysKind::Circle {
                    rel,
                    c: rel.length_squared() - s.radius * s.radius,
                }
            }
            Collider::Cuboid(s, iso) => RaysKind::Cuboid {
                half: s.half_extents,
                inverse: iso.rotation.inverse(),
                local_origin: iso.inverse_transform_point(origin),
            },
            Collider::Convex(s) => RaysKind::Convex { poly: s, origin },
            Collider::Concave(s) => RaysKind::Concave {
                poly: s,
                origin,
                inside: self.contains(origin),
            },
        };
        RaysFrom { kind }
    }

    /// A closed outline for drawing: the polygon itself, or a circle sampled at `segments` points.
    pub fn outline(&self, segments: usize) -> Vec<DVec2> {
        match &self.shape {
            ObstacleShape::Circle { center, radius } => {
                let n = segments.max(8);
                (0..n)
                    .map(|i| {
                        let a = std::f64::consts::TAU * i as f64 / n as f64;
                        *center + DVec2::from_angle(a) * *radius
                    })
                    .collect()
            }
            ObstacleShape::Rect {
                center,
                half_extents,
                rotation,
            } => {
                let rot = DVec2::from_angle(*rotation);
                [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .iter()
                    .map(|&(sx, sy)| {
                        *center + rot.rotate(DVec2::new(sx * half_extents.x, sy * half_extents.y))
                    })
                    .collect()
            }
            ObstacleShape::Polygon { vertices } => vertices.clone(),
        }
    }
}

/// An obstacle readied for rays from one origin; see [`Obstacle::rays_from`].
#[derive(Debug, Clone, Copy)]
pub struct RaysFrom<'a> {
    kind: RaysKind<'a>,
}

#[derive(Debug, Clone, Copy)]
enum RaysKind<'a> {
    /// `rel` = origin - centre, `c` = |rel|^2 - r^2: parry's ball cast, with its per-ray
    /// constants hoisted.
    Circle { rel: DVec2, c: f64 },
    /// The ray in the box's frame: parry's solid cuboid cast (`Aabb::cast_local_ray`), with the
    /// inverse rotation hoisted.
    Cuboid {
        half: DVec2,
        inverse: Rot,
        local_origin: DVec2,
    },
    Convex {
        poly: &'a ConvexPolygon,
        origin: DVec2,
    },
    Concave {
        poly: &'a Polyline,
        origin: DVec2,
        inside: bool,
    },
}

impl RaysFrom<'_> {
    /// Range along the unit `dir` to the surface if hit within `max_range`; 0 from inside.
    #[inline]
    pub fn cast(&self, dir: DVec2, max_range: f64) -> Option<f64> {
        match self.kind {
            RaysKind::Circle { rel, c } => circle_toi(rel, c, dir).filter(|&t| t <= max_range),
            RaysKind::Cuboid {
                half,
                inverse,
                local_origin,
            } => box_toi(local_origin, half, inverse * dir, max_range),
            RaysKind::Convex { poly, origin } => {
                poly.cast_local_ray(&Ray::new(origin, dir), max_range, true)
            }
            RaysKind::Concave {
                poly,
                origin,
                inside,
            } => {
                if inside {
                    Some(0.0)
                } else {
                    poly.cast_local_ray(&Ray::new(origin, dir), max_range, false)
                }
            }
        }
    }
}

impl RaysFrom<'_> {
    /// For each beam `k`, casts along `world_from_body.rotate(dirs_in_body[k])` limited by
    /// `ranges[k]`, lowering it and setting `hits[k]` on a hit: [`RaysFrom::cast`] per beam, with
    /// the shape dispatched once for the whole span.
    pub(crate) fn cast_beams(
        &self,
        world_from_body: DVec2,
        dirs_in_body: &[DVec2],
        ranges: &mut [f64],
        hits: &mut [bool],
    ) {
        let beams = dirs_in_body.iter().zip(ranges).zip(hits);
        if let RaysKind::Circle { rel, c } = self.kind {
            // circle_toi without branches, so the span's beams run side by side.
            for ((&dir, range), hit) in beams {
                let dir = world_from_body.rotate(dir);
                let a = dir.length_squared();
                let b = rel.dot(dir);
                let delta = b * b - a * c;
                let t = (-b - delta.sqrt()) / a;
                let meets = if a == 0.0 {
                    c <= 0.0 || c.is_nan()
                } else {
                    !((c > 0.0 && b > 0.0) || delta < 0.0)
                };
                let toi = if a == 0.0 || t <= 0.0 { 0.0 } else { t };
                let take = meets && toi <= *range;
                *range = if take { toi.min(*range) } else { *range };
                *hit |= take;
            }
        } else if let RaysKind::Cuboid {
            half,
            inverse,
            local_origin,
        } = self.kind
        {
            for ((&dir, range), hit) in beams {
                let dir = inverse * world_from_body.rotate(dir);
                if let Some(t) = box_toi(local_origin, half, dir, *range) {
                    *range = t.min(*range);
                    *hit = true;
                }
            }
        } else {
            for ((&dir, range), hit) in beams {
                if let Some(t) = self.cast(world_from_body.rotate(dir), *range) {
                    *range = t.min(*range);
                    *hit = true;
                }
            }
        }
    }
}

/// parry's solid ray-box time of impact (`Aabb::cast_local_ray` on the box `-half..half`, with
/// `solid`), operation for operation, so the result is the same to the last bit; the two slabs are
/// worked out side by side and the early returns folded into one test at the end.
#[inline(always)]
fn box_toi(origin: DVec2, half: DVec2, dir: DVec2, max_range: f64) -> Option<f64> {
    // `f64::max` and `f64::min`, as parry uses them, leave the other operand for a NaN: written
    // as comparisons below, with a NaN limit read as the infinity it then acts as.
    let limit = if max_range.is_nan() {
        f64::INFINITY
    } else {
        max_range
    };
    let (mut tmin, mut tmax, mut meets) = (0.0f64, limit, true);
    for (o, h, d) in [(origin.x, half.x, dir.x), (origin.y, half.y, dir.y)] {
        if d == 0.0 {
            // Parallel to the slab: inside it or never.
            meets &= !(o < -h || o > h);
        } else {
            let denom = 1.0 / d;
            let (a, b) = ((-h - o) * denom, (h - o) * denom);
            let (near, far) = if a > b { (b, a) } else { (a, b) };
            if near > tmin {
                tmin = near;
            }
            if far < tmax {
                tmax = far;
            }
            // Once out, parry returns: whatever follows cannot bring the ray back.
            meets &= tmin <= tmax;
        }
    }
    meets.then_some(tmin)
}

/// parry's solid ray-ball time of impact (`ray_toi_with_ball`), operation for operation, so the
/// result is the same to the last bit.
#[inline]
fn circle_toi(rel: DVec2, c: f64, dir: DVec2) -> Option<f64> {
    let a = dir.length_squared();
    let b = rel.dot(dir);
    if a == 0.0 {
        return if c > 0.0 { None } else { Some(0.0) };
    }
    if c > 0.0 && b > 0.0 {
        return None;
    }
    let delta = b * b - a * c;
    if delta < 0.0 {
        return None;
    }
    let t = (-b - delta.sqrt()) / a;
    Some(if t <= 0.0 { 0.0 } else { t })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn regular(n: usize, radius: f64) -> Vec<DVec2> {
        (0..n)
            .map(|i| DVec2::from_angle(std::f64::consts::TAU * i as f64 / n as f64) * radius)
            .collect()
    }

    #[test]
    fn convex_outlines_are_told_from_the_others() {
        for n in 3..=12 {
            let polygon = regular(n, 5.0);
            assert!(is_convex_ccw(&polygon), "{n}-gon");
            let obstacle = Obstacle::polygon(&polygon).unwrap();
            assert_eq!(obstacle.convex_corners().map(<[DVec2]>::len), Some(n));
        }
        // A star (every other vertex pulled in) and an L are not convex.
        for n in [8, 10, 12] {
            let star: Vec<DVec2> = regular(n, 5.0)
                .into_iter()
                .enumerate()
                .map(|(i, v)| if i % 2 == 1 { v * 0.4 } else { v })
                .collect();
            assert!(!is_convex_ccw(&star), "{n}-point star");
            assert!(Obstacle::polygon(&star).unwrap().convex_corners().is_none());
        }
        let l_shape = [
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 1.0),
            (1.0, 1.0),
            (1.0, 4.0),
            (0.0, 4.0),
        ]
        .map(|(x, y)| DVec2::new(x, y));
        assert!(!is_convex_ccw(&l_shape));
    }
}
