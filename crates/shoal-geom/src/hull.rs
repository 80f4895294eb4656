//! A perceived obstacle: the minimum convex polygon of a cluster of sonar returns (paper §1), and
//! the geometric questions the planners ask of it.

use parry2d_f64::math::Pose as Iso;
use parry2d_f64::query::{self, Ray};
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment, Shape};
use parry2d_f64::transformation::convex_hull;

use crate::math::{DVec2, angle_diff, heading_of};

#[derive(Debug, Clone)]
enum HullShape {
    /// A single return: a disc of [`Hull::POINT_RADIUS`].
    Point(Ball, Iso),
    /// Returns on a line.
    Segment(Segment),
    /// The general case.
    Polygon(ConvexPolygon),
}

/// A convex hull in the world frame, counter-clockwise. One or two vertices are allowed: a single
/// return or returns along a line are obstacles too.
#[derive(Debug, Clone)]
pub struct Hull {
    vertices: Vec<DVec2>,
    shape: HullShape,
    /// A circle containing the hull (centre, radius), for cheap rejection.
    bound: (DVec2, f64),
}

/// The two tangent headings from a point to a hull.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tangents {
    /// Heading of the clockwise-most (starboard) tangent, rad.
    pub right: f64,
    /// Heading of the counter-clockwise-most (port) tangent, rad.
    pub left: f64,
}

impl Tangents {
    /// Whether `heading` lies inside the angular interval the hull covers.
    pub fn covers(&self, heading: f64) -> bool {
        let width = angle_diff(self.left, self.right).rem_euclid(std::f64::consts::TAU);
        let offset = angle_diff(heading, self.right).rem_euclid(std::f64::consts::TAU);
        offset <= width
    }
}

impl Hull {
    /// Radius given to a one-return hull so that rays and distances can meet it, m.
    pub const POINT_RADIUS: f64 = 0.05;

    /// The convex hull of the points; `None` when there are none or any is not finite.
    pub fn from_points(points: &[DVec2]) -> Option<Self> {
        if points.is_empty() || points.iter().any(|p| !p.is_finite()) {
            return None;
        }
        // parry's hull routine refuses a cloud of coincident points (as a ping from inside a
        // hull gives): only hand it points that span something.
        let spread = points
            .iter()
            .map(|p| p.distance_squared(points[0]))
            .fold(0.0, f64::max);
        if points.len() >= 3 && spread > 1e-12 {
            let mut vertices = convex_hull(points);
            vertices.dedup();
            // Keep nearly collinear vertices: dropping one would leave a return outside the hull.
            let mut area2 = crate::shape::twice_signed_area(&vertices);
            if area2 < 0.0 {
                vertices.reverse();
                area2 = -area2;
            }
            if vertices.len() >= 3
                && area2 > 0.0
                && let Some(poly) = ConvexPolygon::from_convex_polyline_unmodified(vertices)
            {
                let vertices = poly.points().to_vec();
                return Some(Self::with_bound(vertices, HullShape::Polygon(poly)));
            }
        }
        // Collinear (or one or two points): the segment between the two extreme inputs. They are
        // found among the inputs themselves, since a convex hull routine may return any two of
        // a set of collinear points.
        let origin = points[0];
        let far = points.iter().copied().max_by(|a, b| {
            a.distance_squared(origin)
                .total_cmp(&b.distance_squared(origin))
        })?;
        let dir = far - origin;
        let along = |p: &DVec2| (*p - origin).dot(dir);
        let lo = points
            .iter()
            .copied()
            .min_by(|a, b| along(a).total_cmp(&along(b)))?;
        let hi = points
            .iter()
            .copied()
            .max_by(|a, b| along(a).total_cmp(&along(b)))?;
        let vertices = if lo == hi { vec![lo] } else { vec![lo, hi] };
        if vertices.len() == 2 {
            let shape = HullShape::Segment(Segment::new(vertices[0], vertices[1]));
            return Some(Self::with_bound(vertices, shape));
        }
        let p = vertices[0];
        Some(Self::with_bound(
            vec![p],
            HullShape::Point(Ball::new(Self::POINT_RADIUS), Iso::from_translation(p)),
        ))
    }

    fn with_bound(vertices: Vec<DVec2>, shape: HullShape) -> Self {
        let center = vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64;
        let radius = vertices
            .iter()
            .map(|v| v.distance(center))
            .fold(Self::POINT_RADIUS, f64::max);
        Self {
            vertices,
            shape,
            bound: (center, radius),
        }
    }

    /// A circle containing the hull: `(centre, radius)`.
    pub fn bounding_circle(&self) -> (DVec2, f64) {
        self.bound
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The mean of the vertices.
    pub fn centroid(&self) -> DVec2 {
        self.vertices.iter().copied().sum::<DVec2>() / self.vertices.len() as f64
    }

    fn parts(&self) -> (&dyn Shape, Iso) {
        match &self.shape {
            HullShape::Point(ball, iso) => (ball, *iso),
            HullShape::Segment(s) => (s, Iso::identity()),
            HullShape::Polygon(p) => (p, Iso::identity()),
        }
    }

    /// Whether the point is inside or on the hull.
    pub fn contains(&self, point: DVec2) -> bool {
        let (shape, iso) = self.parts();
        shape.contains_point(&iso, point)
    }

    /// Distance from the point to the hull; 0 inside.
    pub fn distance_to_point(&self, point: DVec2) -> f64 {
        let (shape, iso) = self.parts();
        shape.distance_to_point(&iso, point, true)
    }

    /// Range along the unit `dir` from `origin` to the hull within `max_range`; 0 from inside.
    pub fn cast_ray(&self, origin: DVec2, dir: DVec2, max_range: f64) -> Option<f64> {
        let (shape, iso) = self.parts();
        shape.cast_ray(&iso, &Ray::new(origin, dir), max_range, true)
    }

    /// The minimum distance between two hulls (the paper's gap d_min); 0 when they touch or
    /// overlap. Symmetric.
    pub fn gap(&self, other: &Hull) -> f64 {
        let (a, ia) = self.parts();
        let (b, ib) = other.parts();
        match query::distance(&ia, a, &ib, b) {
            Ok(d) => d.distance,
            // Every pair of our shapes is supported; fall back to vertex distances regardless.
            Err(_) => self
                .vertices
                .iter()
                .flat_map(|p| other.vertices.iter().map(move |q| p.distance(*q)))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// The tangent headings from `from` to this hull; `None` when `from` is inside it.
    pub fn tangents(&self, from: DVec2) -> Option<Tangents> {
        if self.contains(from) {
            return None;
        }
        let reference = heading_of(self.centroid() - from);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in &self.vertices {
            let rel = angle_diff(heading_of(*v - from), reference);
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
        if let HullShape::Point(..) = self.shape {
            let d = self.vertices[0].distance(from);
            let half = (Self::POINT_RADIUS / d).min(1.0).asin();
            lo -= half;
            hi += half;
        }
        Some(Tangents {
            right: crate::math::wrap_angle(reference + lo),
            left: crate::math::wrap_angle(reference + hi),
        })
    }

    /// The convex hull of this hull and another one (merging two sightings of one obstacle),
    /// simplified: vertices closer than [`Hull::SIMPLIFY_TOLERANCE`] to the chord of their
    /// neighbours are dropped, so a hull seen a thousand times keeps tens of vertices, not
    /// thousands. Every vertex of both inputs stays within that tolerance of the result.
    pub fn merged(&self, other: &Hull) -> Hull {
        let points: Vec<DVec2> = self
            .vertices
            .iter()
            .chain(&other.vertices)
            .copied()
            .collect();
        let Some(hull) = Hull::from_points(&points) else {
            return self.clone();
        };
        hull.simplified(Self::SIMPLIFY_TOLERANCE)
    }

    /// How far inside a merged hull a remembered return may end up, m.
    pub const SIMPLIFY_TOLERANCE: f64 = 0.2;

    /// Drops, one at a time, the vertex nearest the chord of its two neighbours while that
    /// distance is below `tolerance` (never below three vertices).
    fn simplified(self, tolerance: f64) -> Hull {
        if self.vertices.len() <= 3 {
            return self;
        }
        let mut v = self.vertices;
        // How far a vertex stands off the segment between its neighbours (not the infinite
        // line: on a sliver hull the end vertices lie on that line's extension).
        let sag = |v: &[DVec2], i: usize| {
            let n = v.len();
            let (a, p, b) = (v[(i + n - 1) % n], v[i], v[(i + 1) % n]);
            let chord = b - a;
            let len2 = chord.length_squared();
            let t = if len2 > 0.0 {
                ((p - a).dot(chord) / len2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            p.distance(a + chord * t)
        };
        while v.len() > 3 {
            let (i, d) = (0..v.len())
                .map(|i| (i, sag(&v, i)))
                .fold((0, f64::INFINITY), |b, c| if c.1 < b.1 { c } else { b });
            if d >= tolerance {
                break;
            }
            v.remove(i);
        }
        Hull::from_points(&v)
            .unwrap_or_else(|| Hull::from_points(&v[..1]).expect("one finite point"))
    }
}

/// The range along `heading` from `origin` to the nearest of the hulls within `max_range`.
pub fn range_along(origin: DVec2, heading: f64, hulls: &[Hull], max_range: f64) -> Option<f64> {
    let dir = crate::math::heading_vector(heading);
    let mut best: Option<f64> = None;
    for hull in hulls {
        let limit = best.unwrap_or(max_range);
        if let Some(r) = hull.cast_ray(origin, dir, limit) {
            best = Some(best.map_or(r, |b: f64| b.min(r)));
        }
    }
    best
}

/// Whether a vehicle at `origin` heading `heading` passes between the two hulls (paper §2.3,
/// Fig. 4): the heading lies between the inner tangents, with one hull wholly to port and the
/// other wholly to starboard, and the opening between them narrower than a half turn (so the gap
/// is in front, not behind).
pub fn passes_between(origin: DVec2, heading: f64, a: &Hull, b: &Hull) -> bool {
    let (Some(ta), Some(tb)) = (a.tangents(origin), b.tangents(origin)) else {
        return false;
    };
    if ta.covers(heading) || tb.covers(heading) {
        return false;
    }
    // Port hull: its starboard (inner) tangent is to port of the heading; starboard hull: its
    // port (inner) tangent is to starboard.
    let between = |port: &Tangents, stbd: &Tangents| {
        let port_inner = angle_diff(port.right, heading);
        let stbd_inner = angle_diff(stbd.left, heading);
        port_inner > 0.0 && stbd_inner < 0.0 && port_inner - stbd_inner < std::f64::consts::PI
    };
    between(&ta, &tb) || between(&tb, &ta)
}
