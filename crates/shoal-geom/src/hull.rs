//! A perceived obstacle: the minimum convex polygon of a cluster of sonar returns (paper §1), and
//! the geometric questions the planners ask of it.

use parry2d_f64::math::Pose as Iso;
use parry2d_f64::query::{self, Ray};
use parry2d_f64::shape::{Ball, ConvexPolygon, Segment, Shape};

use crate::math::{DVec2, angle_diff, heading_of};

#[derive(Debug, Clone)]
enum HullShape {
    /// A single return: a disc of [`Hull::POINT_RADIUS`] around the vertex.
    Point(Ball, Iso, [DVec2; 1]),
    /// Returns on a line: the segment between the two vertices.
    Segment(Segment, [DVec2; 2]),
    /// The general case; the polygon holds the vertices.
    Polygon(ConvexPolygon),
}

/// A convex hull in the world frame, counter-clockwise. One or two vertices are allowed: a single
/// return or returns along a line are obstacles too.
#[derive(Debug, Clone)]
pub struct Hull {
    shape: HullShape,
    /// A circle containing the hull (centre, radius), for cheap rejection.
    bound: (DVec2, f64),
    /// A box containing the hull (lower and upper corners), for cheap rejection.
    aabb: (DVec2, DVec2),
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
        Self::from_points_with(points, &mut HullScratch::default())
    }

    /// [`Hull::from_points`] with reused buffers.
    pub(crate) fn from_points_with(points: &[DVec2], scratch: &mut HullScratch) -> Option<Self> {
        let kind = outline(points, scratch)?;
        Some(Self::from_outline(kind, &scratch.outline))
    }

    /// The hull of an outline [`outline`] found.
    fn from_outline(kind: Outline, vertices: &[DVec2]) -> Self {
        let shape = match kind {
            Outline::Polygon => HullShape::Polygon(
                ConvexPolygon::from_convex_polyline_unmodified(vertices.to_vec())
                    .expect("outline checked every edge"),
            ),
            Outline::Segment => HullShape::Segment(
                Segment::new(vertices[0], vertices[1]),
                [vertices[0], vertices[1]],
            ),
            Outline::Point => HullShape::Point(
                Ball::new(Self::POINT_RADIUS),
                Iso::from_translation(vertices[0]),
                [vertices[0]],
            ),
        };
        Self::with_bound(shape)
    }

    fn with_bound(shape: HullShape) -> Self {
        let vertices = match &shape {
            HullShape::Point(.., v) => &v[..],
            HullShape::Segment(_, v) => &v[..],
            HullShape::Polygon(p) => p.points(),
        };
        let center = vertices.iter().copied().sum::<DVec2>() / vertices.len() as f64;
        let radius = vertices
            .iter()
            .map(|v| v.distance(center))
            .fold(Self::POINT_RADIUS, f64::max);
        let (lo, hi) = vertices
            .iter()
            .fold((vertices[0], vertices[0]), |(lo, hi), v| {
                (lo.min(*v), hi.max(*v))
            });
        let pad = DVec2::splat(Self::POINT_RADIUS);
        Self {
            shape,
            bound: (center, radius),
            aabb: (lo - pad, hi + pad),
        }
    }

    /// A circle containing the hull: `(centre, radius)`.
    pub fn bounding_circle(&self) -> (DVec2, f64) {
        self.bound
    }

    /// The vertices, counter-clockwise.
    pub fn vertices(&self) -> &[DVec2] {
        match &self.shape {
            HullShape::Point(.., v) => v,
            HullShape::Segment(_, v) => v,
            HullShape::Polygon(p) => p.points(),
        }
    }

    /// The mean of the vertices.
    pub fn centroid(&self) -> DVec2 {
        self.vertices().iter().copied().sum::<DVec2>() / self.vertices().len() as f64
    }

    fn parts(&self) -> (&dyn Shape, Iso) {
        match &self.shape {
            HullShape::Point(ball, iso, _) => (ball, *iso),
            HullShape::Segment(s, _) => (s, Iso::identity()),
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
                .vertices()
                .iter()
                .flat_map(|p| other.vertices().iter().map(move |q| p.distance(*q)))
                .fold(f64::INFINITY, f64::min),
        }
    }

    /// Whether the gap to `other` is at most `distance`: the same answer as
    /// `self.gap(other) <= distance`, without the iterative distance query when the hulls are
    /// clearly farther apart (their boxes are) or clearly closer (a vertex of one is), as for the
    /// two walls of a channel, or two sightings of one wall. "Clearly" leaves a margin far wider
    /// than that query's relative precision (its stopping rule, about 1.5e-7), so the answers
    /// never part.
    pub fn gap_at_most(&self, other: &Hull, distance: f64) -> bool {
        const MARGIN: f64 = 1e-6;
        let margin = MARGIN * (1.0 + distance.abs());
        let ((alo, ahi), (blo, bhi)) = (self.aabb, other.aabb);
        if (blo - ahi).max(alo - bhi).max(DVec2::ZERO).length() > distance + margin {
            return false;
        }
        let clearly = distance - margin;
        if clearly >= 0.0
            && (other
                .vertices()
                .iter()
                .any(|v| self.outline_distance(*v) <= clearly)
                || self
                    .vertices()
                    .iter()
                    .any(|v| other.outline_distance(*v) <= clearly))
        {
            return true;
        }
        self.gap(other) <= distance
    }

    /// Whether the hull comes within `distance` of `point` (or either is NaN): the same answer as
    /// comparing [`Hull::distance_to_point`], without the iterative distance query when
    /// the hull is clearly farther (its box is) or clearly nearer (a vertex is), with the margin
    /// of [`Hull::gap_at_most`].
    pub fn within(&self, point: DVec2, distance: f64) -> bool {
        const MARGIN: f64 = 1e-6;
        let margin = MARGIN * (1.0 + distance.abs());
        let (lo, hi) = self.aabb;
        if (lo - point).max(point - hi).max(DVec2::ZERO).length() > distance + margin {
            return false;
        }
        let clearly = distance - margin;
        if self.vertices().iter().any(|v| v.distance(point) <= clearly) {
            return true;
        }
        self.distance_to_point(point).partial_cmp(&distance) != Some(std::cmp::Ordering::Greater)
    }

    /// Distance from the point to the polygon, segment or point of the vertices (without the
    /// radius of a one-return hull, so never less than [`Hull::distance_to_point`]).
    fn outline_distance(&self, p: DVec2) -> f64 {
        let v = self.vertices();
        let n = v.len();
        if n == 1 {
            return p.distance(v[0]);
        }
        let edges = if n == 2 { 1 } else { n };
        let mut inside = n >= 3;
        let mut best = f64::INFINITY;
        for i in 0..edges {
            let (a, b) = (v[i], v[(i + 1) % n]);
            let ab = b - a;
            inside &= ab.perp_dot(p - a) >= 0.0;
            best = best.min(crate::point_segment_distance(p, a, b));
        }
        if inside { 0.0 } else { best }
    }

    /// The tangent headings from `from` to this hull; `None` when `from` is inside it.
    pub fn tangents(&self, from: DVec2) -> Option<Tangents> {
        if self.contains(from) {
            return None;
        }
        let reference = heading_of(self.centroid() - from);
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for v in self.vertices() {
            let rel = angle_diff(heading_of(*v - from), reference);
            lo = lo.min(rel);
            hi = hi.max(rel);
        }
        if let HullShape::Point(..) = self.shape {
            let d = self.vertices()[0].distance(from);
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
        self.merged_with(other, &mut HullScratch::default())
    }

    /// [`Hull::merged`] with reused buffers.
    pub(crate) fn merged_with(&self, other: &Hull, scratch: &mut HullScratch) -> Hull {
        let mut points = std::mem::take(&mut scratch.points);
        points.clear();
        points.extend_from_slice(self.vertices());
        points.extend_from_slice(other.vertices());
        let kind = outline(&points, scratch);
        scratch.points = points;
        let Some(kind) = kind else {
            return self.clone();
        };
        // Only a polygon of more than three vertices is simplified (and then rebuilt); the
        // intermediate hull itself is never needed.
        if kind != Outline::Polygon || scratch.outline.len() <= 3 {
            return Self::from_outline(kind, &scratch.outline);
        }
        std::mem::swap(&mut scratch.points, &mut scratch.outline);
        simplify(
            &mut scratch.points,
            &mut scratch.simplify,
            Self::SIMPLIFY_TOLERANCE,
            usize::MAX,
        );
        let points = std::mem::take(&mut scratch.points);
        let hull = Hull::from_points_with(&points, scratch)
            .unwrap_or_else(|| Hull::from_points(&points[..1]).expect("one finite point"));
        scratch.points = points;
        hull
    }

    /// How far inside a merged hull a remembered return may end up, m.
    pub const SIMPLIFY_TOLERANCE: f64 = 0.2;

    /// The exact convex hull of this hull's and `other`'s vertices; `None` when any is not
    /// finite. The memory gathers a fresh hull's merges in one of these and simplifies once, so
    /// no return is simplified away twice; [`Hull::simplified`] of it is [`Hull::merged`].
    pub(crate) fn union_with(&self, other: &Hull, scratch: &mut HullScratch) -> Option<Hull> {
        let mut points = std::mem::take(&mut scratch.points);
        points.clear();
        points.extend_from_slice(self.vertices());
        points.extend_from_slice(other.vertices());
        let kind = outline(&points, scratch);
        scratch.points = points;
        Some(Self::from_outline(kind?, &scratch.outline))
    }

    /// This hull simplified as [`Hull::merged`] simplifies (a polygon of more than three vertices
    /// loses those whose removal cuts less than [`Hull::SIMPLIFY_TOLERANCE`] off), or `None` when
    /// there is nothing to simplify.
    pub(crate) fn simplified(&self, scratch: &mut HullScratch) -> Option<Hull> {
        if !matches!(self.shape, HullShape::Polygon(_)) || self.vertices().len() <= 3 {
            return None;
        }
        let mut points = std::mem::take(&mut scratch.points);
        points.clear();
        points.extend_from_slice(self.vertices());
        simplify(
            &mut points,
            &mut scratch.simplify,
            Self::SIMPLIFY_TOLERANCE,
            usize::MAX,
        );
        let hull = Hull::from_points_with(&points, scratch);
        scratch.points = points;
        hull
    }

    /// When this hull has more than `max_vertices` vertices (at least three), the hull left after
    /// dropping, one at a time, the vertex whose removal cuts least off; `None` otherwise. A bound
    /// on the size of any hull, whatever the tolerance would keep; dropping vertices only shrinks
    /// a hull.
    pub(crate) fn with_at_most(
        &self,
        max_vertices: usize,
        scratch: &mut HullScratch,
    ) -> Option<Hull> {
        let max_vertices = max_vertices.max(3);
        if self.vertices().len() <= max_vertices {
            return None;
        }
        let mut points = std::mem::take(&mut scratch.points);
        points.clear();
        points.extend_from_slice(self.vertices());
        simplify(&mut points, &mut scratch.simplify, 0.0, max_vertices);
        let hull = Hull::from_points_with(&points, scratch);
        scratch.points = points;
        hull
    }
}

/// Drops, one at a time, the vertex whose removal cuts least off the polygon while that cut is
/// below `tolerance` or more than `max_len` vertices are left (never below three vertices). The cut of dropping a vertex is the farthest
/// any vertex between its two neighbours (itself and those dropped before) stands off the
/// neighbours' chord, so however many are dropped, every original vertex stays within
/// `tolerance` of the result. Only the two neighbours of a dropped vertex change their cut, so
/// only theirs are recomputed.
fn simplify(v: &mut Vec<DVec2>, scratch: &mut SimplifyScratch, tolerance: f64, max_len: usize) {
    let SimplifyScratch {
        sags,
        original,
        index,
    } = scratch;
    original.clear();
    original.extend_from_slice(v);
    index.clear();
    index.extend(0..v.len());
    let total = original.len();
    // The farthest the original vertices strictly between kept vertices `i - 1` and `i + 1`
    // stand off the segment joining those two (not the infinite line: on a sliver hull the end
    // vertices lie on that line's extension).
    let cut = |v: &[DVec2], index: &[usize], i: usize| {
        let n = v.len();
        let (before, after) = ((i + n - 1) % n, (i + 1) % n);
        let (a, b) = (v[before], v[after]);
        let mut j = (index[before] + 1) % total;
        let mut worst = 0.0f64;
        while j != index[after] {
            worst = worst.max(crate::point_segment_distance(original[j], a, b));
            j = (j + 1) % total;
        }
        worst
    };
    sags.clear();
    sags.extend((0..v.len()).map(|i| cut(v, index, i)));
    while v.len() > 3 {
        // The first of the smallest, as a scan in order finds it.
        let (i, d) =
            sags.iter().enumerate().fold(
                (0, f64::INFINITY),
                |b, (i, &d)| if d < b.1 { (i, d) } else { b },
            );
        if d >= tolerance && v.len() <= max_len {
            break;
        }
        v.remove(i);
        sags.remove(i);
        index.remove(i);
        let n = v.len();
        let before = (i + n - 1) % n;
        let after = i % n;
        sags[before] = cut(v, index, before);
        sags[after] = cut(v, index, after);
    }
}

/// Buffers of [`simplify`].
#[derive(Debug, Clone, Default)]
pub(crate) struct SimplifyScratch {
    sags: Vec<f64>,
    original: Vec<DVec2>,
    index: Vec<usize>,
}

/// Which shape an outline is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outline {
    Polygon,
    Segment,
    Point,
}

/// Buffers for building hulls, kept between calls so that building one allocates only the hull.
#[derive(Debug, Clone, Default)]
pub(crate) struct HullScratch {
    /// The outline found by [`outline`].
    outline: Vec<DVec2>,
    /// Input points assembled by the caller (merging, clustering).
    pub(crate) points: Vec<DVec2>,
    simplify: SimplifyScratch,
    quickhull: QuickHull,
}

/// The vertices of the convex hull of `points` into `scratch.outline`, and what they form;
/// `None` when there are no points or any is not finite.
///
/// Same result as running parry's quickhull on the points and falling back to the two extreme
/// inputs when that gives no polygon, but in fewer passes: the first pass finds the quickhull's
/// first two extremes; the second asks whether any point stands off the line between them, and
/// when none does (returns along a wall) the quickhull stops there, with the point farthest
/// from the first found on the way; only otherwise are the points sorted to the quickhull's
/// first two edges. The extremes along the line are only looked for when no polygon came out.
fn outline(points: &[DVec2], scratch: &mut HullScratch) -> Option<Outline> {
    let &origin = points.first()?;
    // The first point of greatest and of least x (the quickhull's support points along +x and
    // -x).
    let mut finite = true;
    let (mut east, mut east_dot, mut west, mut west_dot) = (0, -f64::MAX, 0, -f64::MAX);
    for (i, p) in points.iter().enumerate() {
        finite &= p.is_finite();
        // The support along +-x is compared by `dot(+-X, p)`, which equals +-x but for the sign
        // of a zero, and zeros compare equal.
        if p.x > east_dot {
            (east, east_dot) = (i, p.x);
        }
        if -p.x > west_dot {
            (west, west_dot) = (i, -p.x);
        }
    }
    if !finite {
        return None;
    }
    let vertices = &mut scratch.outline;
    vertices.clear();
    // parry's hull routine refuses a cloud of coincident points (as a ping from inside a hull
    // gives): only hand it points that span something, one farther than 1e-6 from the first.
    let spread = || points.iter().any(|p| p.distance_squared(origin) > 1e-12);
    // The point farthest from the first, when the quickhull's seeding found it on the way.
    let mut far = None;
    if points.len() >= 3 && spread() {
        let quickhull = &mut scratch.quickhull;
        let seeded = quickhull.seed(points, east, west);
        if let Seed::OnLine { far: line_far } = seeded {
            far = Some(line_far);
        }
        if seeded == Seed::Edges && quickhull.finish(points, vertices) {
            vertices.dedup();
            // Keep nearly collinear vertices: dropping one would leave a return outside the hull.
            let mut area2 = crate::shape::twice_signed_area(vertices);
            if area2 < 0.0 {
                vertices.reverse();
                area2 = -area2;
            }
            let n = vertices.len();
            // As `ConvexPolygon::from_convex_polyline_unmodified` checks: every edge has a normal
            // (normalising succeeds exactly when the squared length is positive and finite).
            if n >= 3
                && area2 > 0.0
                && (0..n).all(|i| {
                    let ab = vertices[(i + 1) % n] - vertices[i];
                    let len2 = DVec2::new(ab.y, -ab.x).length_squared();
                    len2 > 0.0 && len2.is_finite()
                })
            {
                return Some(Outline::Polygon);
            }
            vertices.clear();
        }
    }
    // Collinear (or one or two points): the segment between the two extreme inputs. They are
    // found among the inputs themselves, since a convex hull routine may return any two of a set
    // of collinear points.
    let far = far.unwrap_or_else(|| farthest(points, origin));
    let mut ends = Ends::new(origin, far);
    for p in &points[1..] {
        ends.add(*p);
    }
    if ends.lo.1 == ends.hi.1 {
        vertices.push(ends.lo.1);
        Some(Outline::Point)
    } else {
        vertices.extend([ends.lo.1, ends.hi.1]);
        Some(Outline::Segment)
    }
}

/// The point farthest from `origin` (the last of equals, as `max_by` keeps). A sum of squares is
/// never NaN nor -0 for finite points: `<=` orders it as `total_cmp`.
fn farthest(points: &[DVec2], origin: DVec2) -> DVec2 {
    let (mut far, mut far_d2) = (origin, 0.0f64);
    for p in points {
        let d2 = p.distance_squared(origin);
        if far_d2 <= d2 {
            (far, far_d2) = (*p, d2);
        }
    }
    far
}

/// The extremes of a point set along the line from its first point to its farthest one: the
/// first of the least and the last of the greatest, as `min_by` and `max_by` pick them.
struct Ends {
    origin: DVec2,
    dir: DVec2,
    lo: (f64, DVec2),
    hi: (f64, DVec2),
}

impl Ends {
    /// Starts with the first point, `origin`.
    fn new(origin: DVec2, far: DVec2) -> Self {
        let dir = far - origin;
        // `(origin - origin)` is +0 in both coordinates.
        let along = DVec2::ZERO.dot(dir);
        Self {
            origin,
            dir,
            lo: (along, origin),
            hi: (along, origin),
        }
    }

    /// The next point, in input order.
    fn add(&mut self, p: DVec2) {
        let along = (p - self.origin).dot(self.dir);
        if total_gt(self.lo.0, along) {
            self.lo = (along, p);
        }
        if !total_gt(self.hi.0, along) {
            self.hi = (along, p);
        }
    }
}

/// `a.total_cmp(&b).is_gt()`, with plain comparisons where they agree (all but equal values,
/// signed zeros and NaN).
fn total_gt(a: f64, b: f64) -> bool {
    if a > b {
        true
    } else if a < b {
        false
    } else {
        a.total_cmp(&b).is_gt()
    }
}

/// One edge of the hull under construction in [`QuickHull`], with the points beyond it.
#[derive(Debug, Clone, Copy)]
struct Facet {
    valid: bool,
    normal: DVec2,
    prev: usize,
    next: usize,
    pts: [usize; 2],
    /// Its points beyond, `QuickHull::visible[start..start + len]`.
    start: usize,
    len: usize,
}

impl Facet {
    fn new(p1: usize, p2: usize, prev: usize, next: usize, points: &[DVec2]) -> Self {
        let p1p2 = points[p2] - points[p1];
        let normal = DVec2::new(p1p2.y, -p1p2.x);
        let norm = normal.length();
        let normalized = if norm > 0.0 {
            normal / norm
        } else {
            DVec2::ZERO
        };
        Self {
            valid: norm != 0.0,
            normal: normalized,
            prev,
            next,
            pts: [p1, p2],
            start: 0,
            len: 0,
        }
    }

    fn sees(&self, point: usize, points: &[DVec2]) -> bool {
        (points[point] - points[self.pts[0]]).dot(self.normal) > f64::EPSILON * 100.0
    }
}

/// What seeding the quickhull came to.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Seed {
    /// The first two edges, with points beyond them: the quickhull goes on.
    Edges,
    /// The points are coincident (parry's routine refuses them).
    Refused,
    /// No point stands off the line: the quickhull would give just its two ends. `far` is the
    /// point farthest from the first, as [`farthest`] finds it.
    OnLine { far: DVec2 },
}

/// parry's 2-D quickhull (`transformation::convex_hull`), step for step and with the same
/// arithmetic, so its output is the same to the bit; the lists of points beyond each edge live
/// in one buffer instead of a vector per edge, and the buffers are kept between calls.
#[derive(Debug, Clone, Default)]
struct QuickHull {
    facets: Vec<Facet>,
    visible: Vec<usize>,
    /// The second new facet's points while the first one's are being appended to `visible`.
    pending: Vec<usize>,
    undecidable: Vec<usize>,
}

impl QuickHull {
    /// The first two edges (between the first points of greatest and least x, `east` and
    /// `west`), with every point sorted to the one it lies beyond; or, when there is nothing
    /// more to do, why not (see [`Seed`]).
    fn seed(&mut self, points: &[DVec2], east: usize, west: usize) -> Seed {
        fn support(direction: DVec2, points: &[DVec2]) -> usize {
            let mut argmax = 0;
            let mut max = -f64::MAX;
            for (id, pt) in points.iter().enumerate() {
                let dot = direction.dot(*pt);
                if dot > max {
                    argmax = id;
                    max = dot;
                }
            }
            argmax
        }
        self.facets.clear();
        self.visible.clear();
        self.pending.clear();
        self.undecidable.clear();
        let p1 = east;
        let mut p2 = west;
        if (points[p2] - points[p1]).length_squared() == 0.0 {
            for dir in [-DVec2::Y, DVec2::Y] {
                p2 = support(dir, points);
                if (points[p2] - points[p1]).length_squared() != 0.0 {
                    break;
                }
            }
        }
        let mut f1 = Facet::new(p1, p2, 1, 1, points);
        let mut f2 = Facet::new(p2, p1, 0, 0, points);
        if p1 == p2 {
            return Seed::Refused;
        }
        // Returns along a wall often all lie on the line: find that out before sorting anything,
        // and the farthest point from the first on the way, which the two ends are then found
        // from.
        let origin = points[0];
        let (mut far, mut far_d2) = (origin, 0.0f64);
        let mut off_line = false;
        for (i, p) in points.iter().enumerate() {
            let d2 = p.distance_squared(origin);
            if far_d2 <= d2 {
                (far, far_d2) = (*p, d2);
            }
            if i != p1 && i != p2 && (f1.sees(i, points) || f2.sees(i, points)) {
                off_line = true;
                break;
            }
        }
        if !off_line {
            return Seed::OnLine { far };
        }
        for i in 0..points.len() {
            if i == p1 || i == p2 {
                continue;
            }
            if f1.sees(i, points) {
                self.visible.push(i);
            } else if f2.sees(i, points) {
                self.pending.push(i);
            } else {
                // Collinear.
                self.undecidable.push(i);
            }
        }
        f1.len = self.visible.len();
        f2.start = self.visible.len();
        f2.len = self.pending.len();
        self.visible.append(&mut self.pending);
        self.facets.extend([f1, f2]);
        Seed::Edges
    }

    /// Grows the seeded edges into the hull; its vertices, counter-clockwise, into `out`.
    /// `false` on a broken ring (never seen).
    fn finish(&mut self, points: &[DVec2], out: &mut Vec<DVec2>) -> bool {
        out.clear();
        let mut i = 0;
        while i != self.facets.len() {
            let facet = self.facets[i];
            if facet.valid {
                let mut argmax = None;
                let mut max = -f64::MAX;
                for &id in &self.visible[facet.start..facet.start + facet.len] {
                    let dot = facet.normal.dot(points[id]);
                    if dot > max {
                        argmax = Some(id);
                        max = dot;
                    }
                }
                if let Some(point) = argmax {
                    self.facets[i].valid = false;
                    self.attach(facet, point, points);
                }
            }
            i += 1;
        }

        let Some(first) = self.facets.iter().position(|f| f.valid) else {
            return false;
        };
        let mut curr = first;
        // parry follows the ring until it closes; the bound only guards against a broken ring.
        for _ in 0..self.facets.len() {
            let facet = &self.facets[curr];
            if facet.valid {
                out.push(points[facet.pts[0]]);
            }
            curr = facet.next;
            if curr == first {
                return true;
            }
        }
        false
    }

    /// Replaces `removed` by the two edges through `point`, handing them its points beyond.
    fn attach(&mut self, removed: Facet, point: usize, points: &[DVec2]) {
        let (prev, next) = (removed.prev, removed.next);
        let id1 = self.facets.len();
        let id2 = id1 + 1;
        let prev_pt = self.facets[prev].pts[1];
        let next_pt = self.facets[next].pts[0];
        let mut f1 = Facet::new(prev_pt, point, prev, id2, points);
        let mut f2 = Facet::new(point, next_pt, id1, next, points);
        self.facets[prev].next = id1;
        self.facets[next].prev = id2;

        f1.start = self.visible.len();
        self.pending.clear();
        for k in removed.start..removed.start + removed.len {
            let p = self.visible[k];
            if p == point {
                continue;
            }
            if f1.sees(p, points) {
                self.visible.push(p);
            } else if f2.sees(p, points) {
                self.pending.push(p);
            }
            // A point beyond neither is inside: dropped.
        }
        let mut j = 0;
        while j != self.undecidable.len() {
            let p = self.undecidable[j];
            if f1.sees(p, points) {
                self.visible.push(p);
                self.undecidable.swap_remove(j);
            } else if f2.sees(p, points) {
                self.pending.push(p);
                self.undecidable.swap_remove(j);
            } else {
                j += 1;
            }
        }
        f1.len = self.visible.len() - f1.start;
        f2.start = self.visible.len();
        f2.len = self.pending.len();
        self.visible.append(&mut self.pending);
        self.facets.extend([f1, f2]);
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

#[cfg(test)]
mod tests {
    use super::*;

    fn circle(n: usize, radius: f64) -> Vec<DVec2> {
        (0..n)
            .map(|i| DVec2::from_angle(std::f64::consts::TAU * i as f64 / n as f64) * radius)
            .collect()
    }

    #[test]
    fn simplified_drops_what_lies_within_the_tolerance_and_nothing_else() {
        let mut scratch = HullScratch::default();
        // 100 points on a 50 m circle: each sags 2.5 cm off its neighbours' chord.
        let hull = Hull::from_points(&circle(100, 50.0)).unwrap();
        assert_eq!(hull.vertices().len(), 100);
        let simple = hull.simplified(&mut scratch).unwrap();
        let n = simple.vertices().len();
        assert!((3..100).contains(&n), "{n} vertices");
        for v in hull.vertices() {
            assert!(simple.distance_to_point(*v) <= Hull::SIMPLIFY_TOLERANCE + 1e-9);
        }
        // Nothing to simplify: a triangle, a segment, a single return.
        let triangle = [DVec2::ZERO, DVec2::new(10.0, 0.0), DVec2::new(0.0, 10.0)];
        for points in [&triangle[..], &triangle[..2], &triangle[..1]] {
            let hull = Hull::from_points(points).unwrap();
            assert!(hull.simplified(&mut scratch).is_none(), "{points:?}");
        }
    }

    #[test]
    fn with_at_most_bounds_the_vertex_count_by_shrinking() {
        let mut scratch = HullScratch::default();
        let hull = Hull::from_points(&circle(200, 1000.0)).unwrap();
        assert_eq!(hull.vertices().len(), 200);
        let bounded = hull.with_at_most(64, &mut scratch).unwrap();
        assert_eq!(bounded.vertices().len(), 64);
        for v in bounded.vertices() {
            assert!(
                hull.vertices().contains(v),
                "{v} is not one of the hull's vertices"
            );
        }
        for max in [200, 300] {
            assert!(hull.with_at_most(max, &mut scratch).is_none());
        }
        // Never below three vertices.
        let square = Hull::from_points(&circle(4, 1.0)).unwrap();
        let triangle = square.with_at_most(1, &mut scratch).unwrap();
        assert_eq!(triangle.vertices().len(), 3);
        assert!(triangle.with_at_most(1, &mut scratch).is_none());
    }
}
