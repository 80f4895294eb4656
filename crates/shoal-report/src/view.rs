//! The visible window of a scene: data bounds with a margin, equal x and y scales, and polygon
//! clipping so obstacles reaching out of the window do not paint over the axes.

use shoal_geom::{DVec2, World};

/// An axis-aligned rectangle in world metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Bounds {
    pub(crate) min: DVec2,
    pub(crate) max: DVec2,
}

impl Bounds {
    /// The bounds of the finite points, if there are any.
    pub(crate) fn of_points(points: impl IntoIterator<Item = DVec2>) -> Option<Self> {
        let mut out: Option<Self> = None;
        for p in points.into_iter().filter(|p| p.is_finite()) {
            out = Some(match out {
                None => Self { min: p, max: p },
                Some(b) => Self {
                    min: b.min.min(p),
                    max: b.max.max(p),
                },
            });
        }
        out
    }

    pub(crate) fn size(&self) -> DVec2 {
        self.max - self.min
    }

    pub(crate) fn center(&self) -> DVec2 {
        (self.min + self.max) * 0.5
    }

    pub(crate) fn union(&self, other: &Self) -> Self {
        Self {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    pub(crate) fn grown(&self, by: f64) -> Self {
        Self {
            min: self.min - DVec2::splat(by),
            max: self.max + DVec2::splat(by),
        }
    }

    pub(crate) fn intersection(&self, other: &Self) -> Self {
        Self {
            min: self.min.max(other.min),
            max: self.max.min(other.max),
        }
    }

    /// Whether the point is finite and inside (or on the edge).
    pub(crate) fn contains(&self, p: DVec2) -> bool {
        p.is_finite()
            && p.x >= self.min.x
            && p.x <= self.max.x
            && p.y >= self.min.y
            && p.y <= self.max.y
    }

    pub(crate) fn overlaps(&self, other: &Self) -> bool {
        self.min.x <= other.max.x
            && other.min.x <= self.max.x
            && self.min.y <= other.max.y
            && other.min.y <= self.max.y
    }
}

/// The window of a scene: everything the vehicles did (tracks, starts, goal), plus the obstacles
/// near it, plus a margin. Obstacles far from the action do not widen it, and a very long one
/// (a wall, a coastline) widens it by a bounded amount only.
pub(crate) fn scene_bounds(action: impl IntoIterator<Item = DVec2>, world: &World) -> Bounds {
    let action = Bounds::of_points(action).unwrap_or(Bounds {
        min: DVec2::splat(-10.0),
        max: DVec2::splat(10.0),
    });
    let extent = action.size().max_element();
    let near = action.grown((0.1 * extent).max(10.0));
    let limit = action.grown((0.25 * extent).max(20.0));
    let mut bounds = action;
    for obstacle in world.obstacles() {
        let (min, max) = obstacle.bounds();
        let b = Bounds { min, max };
        if b.overlaps(&near) {
            bounds = bounds.union(&b.intersection(&limit));
        }
    }
    let margin = (0.05 * bounds.size().max_element()).max(5.0);
    bounds.grown(margin)
}

/// Plot ranges with equal scales for a plotting area of `pixels` (width, height): the bounds are
/// widened along one axis until metres per pixel agree on both.
pub(crate) fn equal_aspect(bounds: &Bounds, pixels: (u32, u32)) -> Bounds {
    let size = bounds.size().max(DVec2::splat(1e-6));
    let (w, h) = (f64::from(pixels.0.max(1)), f64::from(pixels.1.max(1)));
    let metres_per_px = (size.x / w).max(size.y / h);
    let half = DVec2::new(w, h) * metres_per_px * 0.5;
    let c = bounds.center();
    Bounds {
        min: c - half,
        max: c + half,
    }
}

/// Pixel size of a plotting area that shows `bounds` at equal scales, at most `max` and at
/// least `min` pixels on each side.
pub(crate) fn plot_pixels(bounds: &Bounds, max: (u32, u32), min: (u32, u32)) -> (u32, u32) {
    let size = bounds.size().max(DVec2::splat(1e-6));
    let px_per_m = (f64::from(max.0) / size.x).min(f64::from(max.1) / size.y);
    let w = (size.x * px_per_m)
        .round()
        .clamp(f64::from(min.0), f64::from(max.0));
    let h = (size.y * px_per_m)
        .round()
        .clamp(f64::from(min.1), f64::from(max.1));
    (w as u32, h as u32)
}

/// The part of a polygon inside the window (Sutherland-Hodgman against its four sides). The
/// result may be empty.
pub(crate) fn clip_polygon(points: &[DVec2], window: &Bounds) -> Vec<DVec2> {
    let mut out: Vec<DVec2> = points.iter().copied().filter(|p| p.is_finite()).collect();
    // Each side: (axis, limit, keep values above the limit?).
    let sides = [
        (0, window.min.x, true),
        (0, window.max.x, false),
        (1, window.min.y, true),
        (1, window.max.y, false),
    ];
    for (axis, limit, above) in sides {
        if out.is_empty() {
            break;
        }
        let inside = |p: DVec2| {
            if above {
                p[axis] >= limit
            } else {
                p[axis] <= limit
            }
        };
        let input = std::mem::take(&mut out);
        let mut prev = input[input.len() - 1];
        for &p in &input {
            match (inside(prev), inside(p)) {
                (true, true) => out.push(p),
                (true, false) => out.push(cross(prev, p, axis, limit)),
                (false, true) => {
                    out.push(cross(prev, p, axis, limit));
                    out.push(p);
                }
                (false, false) => {}
            }
            prev = p;
        }
    }
    out
}

/// The pieces of a polyline inside the window (each segment clipped by Liang-Barsky): plotting
/// libraries draw a point outside their range at the range's edge, which would draw a track
/// that leaves a zoomed panel along the panel's border.
pub(crate) fn clip_polyline(points: &[DVec2], window: &Bounds) -> Vec<Vec<DVec2>> {
    let mut pieces: Vec<Vec<DVec2>> = Vec::new();
    let mut open = false;
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let Some((t0, t1)) = segment_inside(a, b, window) else {
            open = false;
            continue;
        };
        let (p, q) = (a + (b - a) * t0, a + (b - a) * t1);
        match pieces.last_mut() {
            Some(piece) if open && t0 == 0.0 => piece.push(q),
            _ => pieces.push(vec![p, q]),
        }
        // The next segment continues this piece only if this one ran to its end.
        open = t1 == 1.0;
    }
    pieces
}

/// The parameter interval of segment `a`-`b` inside the window, if any part of it is.
fn segment_inside(a: DVec2, b: DVec2, window: &Bounds) -> Option<(f64, f64)> {
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    let d = b - a;
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-d.x, a.x - window.min.x),
        (d.x, window.max.x - a.x),
        (-d.y, a.y - window.min.y),
        (d.y, window.max.y - a.y),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let r = q / p;
            if p < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

fn cross(a: DVec2, b: DVec2, axis: usize, limit: f64) -> DVec2 {
    let t = (limit - a[axis]) / (b[axis] - a[axis]);
    a + (b - a) * t
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clip_keeps_inside_and_cuts_outside() {
        let w = Bounds {
            min: DVec2::ZERO,
            max: DVec2::splat(10.0),
        };
        let square = [
            DVec2::new(5.0, 5.0),
            DVec2::new(15.0, 5.0),
            DVec2::new(15.0, 8.0),
            DVec2::new(5.0, 8.0),
        ];
        let clipped = clip_polygon(&square, &w);
        assert!(clipped.iter().all(|p| p.x <= 10.0 && p.x >= 5.0));
        assert_eq!(clipped.len(), 4);
        let far = square.map(|p| p + DVec2::new(100.0, 0.0));
        assert!(clip_polygon(&far, &w).is_empty());
    }

    proptest::proptest! {
        /// The pieces lie inside the window, and every point of the polyline inside the window
        /// lies on a piece.
        #[test]
        fn a_clipped_polyline_is_the_part_inside(
            points in proptest::collection::vec((-30.0..30.0f64, -30.0..30.0f64), 0..12),
            at in 0.0..1.0f64,
        ) {
            let w = Bounds { min: DVec2::new(-10.0, -5.0), max: DVec2::new(10.0, 5.0) };
            let points: Vec<DVec2> = points.into_iter().map(|(x, y)| DVec2::new(x, y)).collect();
            let pieces = clip_polyline(&points, &w);
            for p in pieces.iter().flatten() {
                proptest::prop_assert!(p.x >= w.min.x - 1e-9 && p.x <= w.max.x + 1e-9);
                proptest::prop_assert!(p.y >= w.min.y - 1e-9 && p.y <= w.max.y + 1e-9);
            }
            let on_a_piece = |q: DVec2| pieces.iter().any(|piece| {
                piece.windows(2).any(|s| shoal_geom::point_segment_distance(q, s[0], s[1]) < 1e-7)
            });
            for s in points.windows(2) {
                let q = s[0].lerp(s[1], at);
                let inside = q.x > w.min.x && q.x < w.max.x && q.y > w.min.y && q.y < w.max.y;
                if inside && s[0] != s[1] {
                    proptest::prop_assert!(on_a_piece(q), "{q:?}");
                }
            }
        }
    }

    #[test]
    fn equal_aspect_matches_pixel_ratio() {
        let b = Bounds {
            min: DVec2::ZERO,
            max: DVec2::new(100.0, 10.0),
        };
        let e = equal_aspect(&b, (400, 200));
        let s = e.size();
        assert!((s.x / 400.0 - s.y / 200.0).abs() < 1e-9);
        assert!(s.x >= 100.0 && s.y >= 10.0);
    }
}
