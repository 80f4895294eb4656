//! Other vehicles as the sonar sees them: a capsule along the hull (a circle when the length is 0).

use parry2d_f64::math::Pose as Iso;
use parry2d_f64::query::{Ray, RayCast};
use parry2d_f64::shape::Capsule;

use crate::math::{DVec2, Pose};

/// A vehicle's hull in the world frame, for sonar returns and ground-truth contact checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleHull {
    /// Stern end of the hull's centre line, world frame, m.
    pub stern: DVec2,
    /// Bow end of the hull's centre line, world frame, m.
    pub bow: DVec2,
    /// Hull radius, m.
    pub radius: f64,
}

impl VehicleHull {
    /// The hull of a vehicle of `length` and `radius` (m) at `pose`, centred on the pose.
    pub fn at(pose: &Pose, length: f64, radius: f64) -> Self {
        Self::facing(
            pose.position,
            DVec2::from_angle(pose.heading),
            length,
            radius,
        )
    }

    /// [`VehicleHull::at`] with the heading given as its unit vector, `DVec2::from_angle` of it
    /// (the same hull to the bit), for a caller that has it at hand.
    pub fn facing(position: DVec2, heading: DVec2, length: f64, radius: f64) -> Self {
        let half = (0.5 * length - radius).max(0.0);
        Self {
            stern: position + heading.rotate(DVec2::new(-half, 0.0)),
            bow: position + heading.rotate(DVec2::new(half, 0.0)),
            radius,
        }
    }

    /// A circle containing the hull: `(centre, radius)`.
    pub fn bounding_circle(&self) -> (DVec2, f64) {
        let center = (self.stern + self.bow) * 0.5;
        (center, 0.5 * self.stern.distance(self.bow) + self.radius)
    }

    /// Distance from a point to the hull's surface; 0 inside.
    pub fn distance_to_point(&self, point: DVec2) -> f64 {
        (crate::point_segment_distance(point, self.stern, self.bow) - self.radius).max(0.0)
    }

    /// Range from `origin` along the unit `dir` to the hull, if hit within `max_range`.
    pub fn cast_ray(&self, origin: DVec2, dir: DVec2, max_range: f64) -> Option<f64> {
        let capsule = Capsule::new(self.stern, self.bow, self.radius);
        capsule.cast_ray(&Iso::identity(), &Ray::new(origin, dir), max_range, true)
    }
}
