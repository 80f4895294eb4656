//! The vocabulary shared by both vehicle models and the autopilot: state, commands, time step,
//! hull size.

use shoal_geom::{DVec2, Pose};

use crate::error::{ParamError, positive};

/// Body-frame velocity over ground: surge, sway and yaw rate.
///
/// The body frame has x forward and y to port (the workspace's frame, see
/// [`Pose::world_from_body`]); `r` is positive counter-clockwise, so `r` is exactly the rate of
/// change of the heading.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BodyVelocity {
    /// Surge velocity over ground, m/s (forward positive).
    pub u: f64,
    /// Sway velocity over ground, m/s (to port positive).
    pub v: f64,
    /// Yaw rate, rad/s (counter-clockwise positive).
    pub r: f64,
}

impl BodyVelocity {
    /// Speed over ground, m/s.
    pub fn speed(&self) -> f64 {
        self.u.hypot(self.v)
    }

    /// The linear part as a vector in the body frame, m/s.
    pub fn linear_in_body(&self) -> DVec2 {
        DVec2::new(self.u, self.v)
    }
}

/// A vehicle's kinematic state: where it is and how it moves.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct VehicleState {
    /// Position (m) and heading (rad, wrapped to (-pi, pi]) in the world frame.
    pub pose: Pose,
    /// Body-frame velocity over ground.
    pub nu: BodyVelocity,
}

impl VehicleState {
    /// At rest at `pose`.
    pub fn at_rest(pose: Pose) -> Self {
        Self {
            pose,
            nu: BodyVelocity::default(),
        }
    }

    /// Moving straight ahead at `surge` m/s, at `pose`.
    pub fn cruising(pose: Pose, surge: f64) -> Self {
        Self {
            pose,
            nu: BodyVelocity {
                u: surge,
                v: 0.0,
                r: 0.0,
            },
        }
    }

    /// Velocity over ground in the world frame, m/s.
    pub fn velocity_in_world(&self) -> DVec2 {
        DVec2::from_angle(self.pose.heading).rotate(self.nu.linear_in_body())
    }

    /// Course over ground (direction of travel), rad in (-pi, pi]; the heading when at rest.
    pub fn course(&self) -> f64 {
        let v = self.velocity_in_world();
        if v.length_squared() > 0.0 {
            shoal_geom::heading_of(v)
        } else {
            self.pose.heading
        }
    }

    pub(crate) fn validate(&self) -> Result<(), ParamError> {
        use crate::error::finite;
        finite("state.pose.position.x", self.pose.position.x)?;
        finite("state.pose.position.y", self.pose.position.y)?;
        finite("state.pose.heading", self.pose.heading)?;
        finite("state.nu.u", self.nu.u)?;
        finite("state.nu.v", self.nu.v)?;
        finite("state.nu.r", self.nu.r)?;
        Ok(())
    }
}

/// What the autopilot asks of the actuators. Both vehicle models accept it, so the autopilot and
/// the simulator do not care which model runs.
///
/// Commands outside the actuators' limits are saturated by the vehicle, never passed through;
/// a NaN component is treated as neutral (0).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ActuatorCommand {
    /// Propeller command as a fraction of the maximum propeller speed, in [-1, 1]
    /// (negative is astern). For the REMUS 100 preset, 1 is 1525 rpm (about 2.5 m/s).
    pub throttle: f64,
    /// Rudder angle, rad. Positive turns the bow to port (counter-clockwise, heading increases).
    pub rudder: f64,
}

impl ActuatorCommand {
    /// A command from a throttle fraction and a rudder angle (rad).
    pub fn new(throttle: f64, rudder: f64) -> Self {
        Self { throttle, rudder }
    }
}

/// The actuators' actual positions (after limits, rates and lags).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ActuatorState {
    /// Actual propeller speed as a fraction of the maximum, in [-1, 1].
    pub throttle: f64,
    /// Actual rudder angle, rad.
    pub rudder: f64,
}

/// A validated integration time step: finite and strictly positive, seconds.
///
/// Taking this type instead of a bare `f64` moves the `dt > 0` check to the one place a step is
/// chosen, so stepping a vehicle cannot fail.
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd)]
pub struct TimeStep(f64);

impl TimeStep {
    /// `seconds` if it is finite and > 0.
    pub fn new(seconds: f64) -> Result<Self, ParamError> {
        positive("dt", seconds).map(Self)
    }

    /// The step, seconds.
    #[inline]
    pub fn seconds(self) -> f64 {
        self.0
    }
}

/// The hull's size, for collision and sonar: the simulator models it as a capsule (or a circle)
/// of this length and beam.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hull {
    /// Overall length, m.
    pub length: f64,
    /// Beam (hull diameter for a torpedo-shaped AUV), m.
    pub beam: f64,
}

impl Hull {
    /// Radius of the capsule's end caps (half the beam), m.
    pub fn radius(&self) -> f64 {
        0.5 * self.beam
    }

    /// Radius of the smallest circle around the hull (half the length), m.
    pub fn bounding_radius(&self) -> f64 {
        0.5 * self.length.max(self.beam)
    }
}

/// Replaces NaN by 0 and clamps to [-limit, limit].
#[inline]
pub(crate) fn saturate(value: f64, limit: f64) -> f64 {
    if value.is_nan() {
        0.0
    } else {
        value.clamp(-limit, limit)
    }
}

/// A world-frame current with non-finite components replaced by 0.
#[inline]
pub(crate) fn sanitize_current(current: DVec2) -> DVec2 {
    DVec2::new(
        if current.x.is_finite() {
            current.x
        } else {
            0.0
        },
        if current.y.is_finite() {
            current.y
        } else {
            0.0
        },
    )
}
