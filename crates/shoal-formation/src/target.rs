//! Where a follower steers: its virtual target in formation (paper §2.1) and its avoidance
//! target while it avoids an obstacle (paper §2.4-2, Fig. 5).

use shoal_geom::{DVec2, Pose, heading_vector};

use crate::error::{FormationError, finite};
use crate::shape::Slot;

/// A follower's desired pose for a leader at `leader` (paper §2.1):
/// `(x_L + l cos(psi_L + phi), y_L + l sin(psi_L + phi), psi_L)`.
///
/// Plain arithmetic: non-finite inputs give a non-finite pose, never a panic. Slots from a
/// [`Formation`](crate::Formation) are finite.
pub fn virtual_target(leader: &Pose, slot: &Slot) -> Pose {
    let position = leader.position + slot.distance * heading_vector(leader.heading + slot.angle);
    Pose::new(position, leader.heading)
}

/// Which intersections of the decision line with the circle count (paper §2.4-2 says "the
/// line"; see [`avoidance_target_with`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum IntersectionRule {
    /// Only points ahead of the follower along its decision heading (t >= 0) count; the nearer of
    /// those is the target. If both intersections lie behind, the target is the tangent point.
    /// The default: a vehicle cannot use a target behind it.
    #[default]
    Ahead,
    /// The whole line counts (the paper's literal wording): the intersection nearer to the
    /// follower, ahead or behind.
    WholeLine,
}

/// A follower's avoidance target (paper Fig. 5).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AvoidanceTarget {
    /// The target point in the world frame, m.
    pub point: DVec2,
    /// The radius of the circle about the leader the point lies on, m: the requested radius l_i
    /// when `on_circle`, else the distance from the leader to the decision line (the circle grown,
    /// or in the [`IntersectionRule::Ahead`] fallback shrunk, until tangent).
    pub radius: f64,
    /// Whether the point is an intersection with the circle of the requested radius.
    pub on_circle: bool,
    /// The signed distance from the follower to the point along the decision heading, m
    /// (negative = behind the follower). Lets the caller see a target that lies behind.
    pub along: f64,
}

/// The avoidance target with the default [`IntersectionRule::Ahead`]; see
/// [`avoidance_target_with`].
pub fn avoidance_target(
    leader: DVec2,
    follower: DVec2,
    decision_heading: f64,
    radius: f64,
) -> Result<AvoidanceTarget, FormationError> {
    avoidance_target_with(
        leader,
        follower,
        decision_heading,
        radius,
        IntersectionRule::Ahead,
    )
}

/// A follower's avoidance target (paper §2.4-2, Fig. 5): intersect the circle of `radius` m
/// (l_i) centred on the `leader` with the line through the `follower` along `decision_heading`
/// (rad, the local planner's choice).
///
/// - The line meets the circle: the intersection nearer to the follower that `rule` admits is
///   the target (`on_circle`, `radius` as given).
/// - It does not: the circle is grown until tangent; the tangent point, the foot of the
///   perpendicular from the leader onto the line, is the target and `radius` is the line's
///   distance from the leader.
/// - [`IntersectionRule::Ahead`] and both intersections behind the follower: the tangent point
///   too (the foot of the perpendicular, itself behind; `along < 0` says so).
///
/// Errors: a non-finite coordinate or heading, a negative or non-finite radius, or inputs so
/// large that the result overflows. A radius of 0 is accepted (the circle is the leader's point).
pub fn avoidance_target_with(
    leader: DVec2,
    follower: DVec2,
    decision_heading: f64,
    radius: f64,
    rule: IntersectionRule,
) -> Result<AvoidanceTarget, FormationError> {
    finite("leader.x", leader.x)?;
    finite("leader.y", leader.y)?;
    finite("follower.x", follower.x)?;
    finite("follower.y", follower.y)?;
    finite("decision_heading", decision_heading)?;
    finite("radius", radius)?;
    if radius < 0.0 {
        return Err(FormationError::InvalidParameter {
            field: "radius",
            value: radius,
            reason: "must be >= 0",
        });
    }

    // Line: p(t) = follower + t u. With w = follower - leader, |w + t u|² = r² gives
    // t = -b ± sqrt(r² − h²), b = w·u, h = |w × u| the line's distance from the leader.
    let u = heading_vector(decision_heading);
    let w = follower - leader;
    let b = w.dot(u);
    let h = w.perp_dot(u).abs();
    let tangent = AvoidanceTarget {
        point: follower - b * u,
        radius: h,
        on_circle: false,
        along: -b,
    };

    let target = if radius < h {
        tangent
    } else {
        let half = ((radius - h) * (radius + h)).sqrt();
        let (near, far) = (-b - half, -b + half);
        let chosen = match rule {
            IntersectionRule::WholeLine => Some(if near.abs() < far.abs() { near } else { far }),
            IntersectionRule::Ahead if near >= 0.0 => Some(near),
            IntersectionRule::Ahead if far >= 0.0 => Some(far),
            IntersectionRule::Ahead => None,
        };
        match chosen {
            Some(t) => AvoidanceTarget {
                point: follower + t * u,
                radius,
                on_circle: true,
                along: t,
            },
            None => tangent,
        }
    };

    if target.point.is_finite() && target.radius.is_finite() && target.along.is_finite() {
        Ok(target)
    } else {
        Err(FormationError::InvalidParameter {
            field: "follower",
            value: w.length(),
            reason: "is so far from the leader that the avoidance target overflows",
        })
    }
}
