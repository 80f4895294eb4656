//! The workspace's math vocabulary: one scalar (`f64`), glam's `DVec2` (which is parry's vector
//! type too), angle helpers, and a planar pose.
//!
//! Angles are radians measured from +x (east) counter-clockwise. Headings are kept wrapped to
//! (-pi, pi].

use std::f64::consts::{FRAC_PI_2, PI, TAU};

pub use glam::DVec2;

/// Wraps an angle to (-pi, pi].
///
/// Non-finite input is returned unchanged so that the caller's validation, not this helper,
/// decides what to do with it.
#[inline]
pub fn wrap_angle(angle: f64) -> f64 {
    if !angle.is_finite() {
        return angle;
    }
    if angle > -PI && angle <= PI {
        return angle;
    }
    // One turn off, the common case after adding two wrapped angles: no division needed.
    if angle > PI && angle <= 3.0 * PI {
        let wrapped = angle - TAU;
        return if wrapped <= -PI { PI } else { wrapped };
    }
    if angle <= -PI && angle > -3.0 * PI {
        return (angle + TAU).min(PI);
    }
    let wrapped = angle.rem_euclid(TAU); // [0, 2pi)
    if wrapped > PI { wrapped - TAU } else { wrapped }
}

/// The signed smallest rotation from `from` to `to`, in (-pi, pi].
#[inline]
pub fn angle_diff(to: f64, from: f64) -> f64 {
    wrap_angle(to - from)
}

/// Degrees to radians (for the edges of the system: scenario files, reports).
#[inline]
pub fn deg(degrees: f64) -> f64 {
    degrees.to_radians()
}

/// The unit vector of a heading.
#[inline]
pub fn heading_vector(heading: f64) -> DVec2 {
    let (s, c) = heading.sin_cos();
    DVec2::new(c, s)
}

/// Where along the segment `a`-`b` the point nearest `p` lies, as a fraction of the way from
/// `a` to `b` in [0, 1] (0 for a segment of no length).
#[inline]
pub fn segment_fraction(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 > 0.0 {
        ((p - a).dot(ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    }
}

/// Distance from `p` to the segment `a`-`b`: the one formula every crate uses, so that two
/// checks of the same geometry agree to the bit.
#[inline]
pub fn point_segment_distance(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    p.distance(a + (b - a) * segment_fraction(p, a, b))
}

/// The heading of a vector (`atan2`), in (-pi, pi]; 0 for the zero vector.
#[inline]
pub fn heading_of(v: DVec2) -> f64 {
    // atan2 returns [-pi, pi]; -pi is folded to pi to keep the (-pi, pi] convention.
    wrap_angle(v.y.atan2(v.x))
}

/// A vehicle's position and heading in the world frame.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose {
    /// Position in the world frame, metres.
    pub position: DVec2,
    /// Heading from +x, counter-clockwise, radians in (-pi, pi].
    pub heading: f64,
}

impl Pose {
    /// A pose from a position and a heading (wrapped on the way in).
    pub fn new(position: DVec2, heading: f64) -> Self {
        Self {
            position,
            heading: wrap_angle(heading),
        }
    }

    /// Maps a point from this pose's body frame (x forward, y to port) to the world frame.
    pub fn world_from_body(&self, point_in_body: DVec2) -> DVec2 {
        self.position + DVec2::from_angle(self.heading).rotate(point_in_body)
    }

    /// Maps a world point into this pose's body frame.
    pub fn body_from_world(&self, point_in_world: DVec2) -> DVec2 {
        DVec2::from_angle(-self.heading).rotate(point_in_world - self.position)
    }
}

/// The most [`approx_atan2`] is off by, rad.
pub const APPROX_ATAN2_ERROR: f64 = 2e-5;

/// `atan2(y, x)` to within [`APPROX_ATAN2_ERROR`] (Abramowitz and Stegun 4.4.47, error 1e-5 on
/// [0, 1]), without a libm call and with a short dependency chain: for culling intervals (which
/// beams, which sectors), widened by more than the error, where an exact angle is not needed.
///
/// Written with selects rather than branches: the octant of a culling query is as good as random,
/// and a mispredicted branch costs more than the arithmetic of both sides.
#[inline]
pub fn approx_atan2(y: f64, x: f64) -> f64 {
    let (ax, ay) = (x.abs(), y.abs());
    let steep = ay > ax;
    let (num, den) = if steep { (ax, ay) } else { (ay, ax) };
    // NaN for the zero vector, whose angle is taken to be 0 at the end.
    let z = num / den;
    let z2 = z * z;
    let poly = 0.999_866_0
        + z2 * (-0.330_299_5 + z2 * (0.180_141_0 + z2 * (-0.085_133_0 + z2 * 0.020_835_1)));
    let a = z * poly;
    let a = if steep { FRAC_PI_2 - a } else { a };
    let a = if x < 0.0 { PI - a } else { a };
    let a = if y < 0.0 { -a } else { a };
    if den == 0.0 { 0.0 } else { a }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_keeps_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert_eq!(wrap_angle(-PI), PI);
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-3.5 * PI) - 0.5 * PI).abs() < 1e-12);
        assert_eq!(wrap_angle(0.25), 0.25);
    }

    #[test]
    fn body_world_round_trip() {
        let pose = Pose::new(DVec2::new(3.0, -2.0), 1.0);
        let p = DVec2::new(10.0, 4.0);
        let back = pose.world_from_body(pose.body_from_world(p));
        assert!((back - p).length() < 1e-12);
        // x forward: a point 1 m ahead in body is along the heading in world.
        let ahead = pose.world_from_body(DVec2::X);
        assert!((ahead - pose.position - heading_vector(1.0)).length() < 1e-12);
    }
}
