//! The autopilot: a PID on surge speed and a PID on heading, turning (speed, heading) setpoints
//! into actuator commands; given a current estimate, it steers a course over ground instead,
//! turning the course into a heading through the current triangle.

use shoal_geom::{DVec2, angle_diff};

use crate::drift::{CrabLimits, CurrentTriangle, DriftEstimate};
use crate::error::{ParamError, finite, non_negative};
use crate::state::{ActuatorCommand, TimeStep, VehicleState};

/// Gains and output limits of one PID loop. Units depend on the loop; see
/// [`AutopilotGains`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidGains {
    /// Proportional gain, output per unit error (>= 0).
    pub kp: f64,
    /// Integral gain, output per unit error per second (>= 0).
    pub ki: f64,
    /// Derivative gain on the measurement's rate, output per unit of measurement rate times
    /// seconds (>= 0).
    pub kd: f64,
    /// Lowest output.
    pub output_min: f64,
    /// Highest output (> `output_min`).
    pub output_max: f64,
}

impl PidGains {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        non_negative("kp", self.kp)?;
        non_negative("ki", self.ki)?;
        non_negative("kd", self.kd)?;
        finite("output_min", self.output_min)?;
        finite("output_max", self.output_max)?;
        if self.output_max <= self.output_min {
            return Err(ParamError::OutOfRange {
                field: "output_max",
                value: self.output_max,
                reason: "must be > output_min",
            });
        }
        Ok(())
    }
}

/// A PID controller with derivative on measurement, anti-windup by conditional integration
/// (clamping: the integrator freezes while the output is saturated and the error would push it
/// further into saturation) and output saturation.
///
/// `u = ff + kp e + ki integral(e) - kd d(measurement)/dt`, clamped to the output limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pid {
    gains: PidGains,
    integral: f64,
}

impl Pid {
    /// A controller with validated `gains` and an empty integrator.
    pub fn new(gains: PidGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            gains,
            integral: 0.0,
        })
    }

    /// The gains.
    pub fn gains(&self) -> &PidGains {
        &self.gains
    }

    /// The integrator's state (integral of the error, error unit times seconds).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Empties the integrator.
    pub fn reset(&mut self) {
        self.integral = 0.0;
    }

    /// One update: `error` = setpoint - measurement, `measurement_rate` = d(measurement)/dt,
    /// `feedforward` added before saturation. Non-finite inputs are treated as 0.
    pub fn update(
        &mut self,
        error: f64,
        measurement_rate: f64,
        feedforward: f64,
        dt: TimeStep,
    ) -> f64 {
        let clean = |x: f64| if x.is_finite() { x } else { 0.0 };
        let (e, rate, ff) = (clean(error), clean(measurement_rate), clean(feedforward));
        let g = &self.gains;
        let base = ff + g.kp * e - g.kd * rate;
        let candidate = self.integral + e * dt.seconds();
        let unsat = base + g.ki * candidate;
        let winding_up = (unsat > g.output_max && e > 0.0) || (unsat < g.output_min && e < 0.0);
        if !winding_up {
            self.integral = candidate;
        }
        (base + g.ki * self.integral).clamp(g.output_min, g.output_max)
    }
}

/// Gains of both loops.
///
/// - Speed loop: error in m/s, output throttle (fraction of the maximum propeller speed).
///   `kp` in 1/(m/s), `ki` in 1/m, `kd` in s^2/m (derivative of the measured surge).
/// - Heading loop: error in rad (wrapped to (-pi, pi]), output rudder in rad. `kp` in rad/rad,
///   `ki` in 1/s, `kd` in s (multiplies the measured yaw rate).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AutopilotGains {
    /// Surge speed PID (output: throttle).
    pub speed: PidGains,
    /// Throttle per m/s of speed setpoint, added as feed-forward, s/m. Typical: the inverse of
    /// the top speed, 0.4.
    pub speed_feedforward: f64,
    /// Heading PID (output: rudder angle, rad).
    pub heading: PidGains,
    /// Bounds of the drift compensation (course control).
    pub crab: CrabLimits,
}

impl AutopilotGains {
    /// Tuned for [`crate::Fossen3DofParams::remus100`].
    pub fn remus100() -> Self {
        let rudder_max = 15f64.to_radians();
        Self {
            speed: PidGains {
                kp: 0.2,
                ki: 0.01,
                kd: 0.1,
                output_min: 0.0,
                output_max: 1.0,
            },
            speed_feedforward: 0.39,
            heading: PidGains {
                kp: 1.0,
                ki: 0.02,
                kd: 1.0,
                output_min: -rudder_max,
                output_max: rudder_max,
            },
            crab: CrabLimits::remus100(),
        }
    }

    /// Tuned for [`crate::KinematicParams::remus100_like`].
    pub fn kinematic() -> Self {
        let rudder_max = 15f64.to_radians();
        Self {
            speed: PidGains {
                kp: 0.2,
                ki: 0.01,
                kd: 0.1,
                output_min: 0.0,
                output_max: 1.0,
            },
            speed_feedforward: 0.4,
            heading: PidGains {
                kp: 1.0,
                ki: 0.02,
                kd: 1.0,
                output_min: -rudder_max,
                output_max: rudder_max,
            },
            crab: CrabLimits::remus100(),
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.speed.validate()?;
        non_negative("speed_feedforward", self.speed_feedforward)?;
        self.heading.validate()?;
        self.crab.validate()?;
        Ok(())
    }
}

/// Speed and heading autopilot. Holds the two integrators and the last measured speed (for the
/// speed loop's derivative on measurement); the heading loop's derivative is the measured yaw
/// rate.
///
/// [`Autopilot::update`] steers a heading; [`Autopilot::update_course`] steers a course over
/// ground, with the heading from the current triangle and the caller's current estimate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Autopilot {
    speed: Pid,
    heading: Pid,
    speed_feedforward: f64,
    last_speed: Option<f64>,
    triangle: CurrentTriangle,
    /// The crab angle of the latest course update, rad.
    crab_angle: f64,
}

impl Autopilot {
    /// An autopilot with validated `gains`.
    pub fn new(gains: AutopilotGains) -> Result<Self, ParamError> {
        gains.validate()?;
        Ok(Self {
            speed: Pid::new(gains.speed)?,
            heading: Pid::new(gains.heading)?,
            speed_feedforward: gains.speed_feedforward,
            last_speed: None,
            triangle: CurrentTriangle::new(gains.crab)?,
            crab_angle: 0.0,
        })
    }

    /// Empties both integrators.
    pub fn reset(&mut self) {
        self.speed.reset();
        self.heading.reset();
        self.last_speed = None;
        self.crab_angle = 0.0;
    }

    /// The speed loop.
    pub fn speed_pid(&self) -> &Pid {
        &self.speed
    }

    /// The heading loop.
    pub fn heading_pid(&self) -> &Pid {
        &self.heading
    }

    /// The current triangle the course updates are solved with.
    pub fn current_triangle(&self) -> &CurrentTriangle {
        &self.triangle
    }

    /// The crab angle (course minus heading setpoint) of the latest
    /// [`Autopilot::update_course`], rad; 0 in still water.
    pub fn crab_angle(&self) -> f64 {
        self.crab_angle
    }

    /// The actuator command that drives `state` toward surge `speed` (m/s) along `course` over
    /// ground (rad): the heading setpoint is the course less the crab angle that `drift`'s
    /// current calls for (see [`CurrentTriangle`]), bounded. With no current estimated it is the
    /// course itself, unchanged, and the command is [`Autopilot::update`]'s to the bit.
    ///
    /// A course needs way on: with a speed setpoint of 0 or less (or non-finite, "stop") no
    /// heading makes one good, and a crab would only turn a drifting vehicle, so the direction
    /// is steered as a heading. A non-finite course means "hold the current heading", as in
    /// [`Autopilot::update`].
    pub fn update_course(
        &mut self,
        speed: f64,
        course: f64,
        state: &VehicleState,
        drift: &DriftEstimate,
        dt: TimeStep,
    ) -> ActuatorCommand {
        let under_way = speed > 0.0 && course.is_finite();
        let heading = if under_way && drift.current_in_world != DVec2::ZERO {
            let crab =
                self.triangle
                    .crab_angle(course, drift.current_in_world, drift.speed_through_water);
            self.crab_angle = crab;
            shoal_geom::wrap_angle(course - crab)
        } else {
            self.crab_angle = 0.0;
            course
        };
        self.update(speed, heading, state, dt)
    }

    /// The actuator command that drives `state` toward surge `speed` (m/s) and `heading` (rad,
    /// any representation; the error is wrapped to (-pi, pi]). A non-finite speed setpoint
    /// means "stop" (0 m/s), a non-finite heading setpoint means "hold the current heading".
    pub fn update(
        &mut self,
        speed: f64,
        heading: f64,
        state: &VehicleState,
        dt: TimeStep,
    ) -> ActuatorCommand {
        let speed_sp = if speed.is_finite() { speed } else { 0.0 };
        let heading_sp = if heading.is_finite() {
            heading
        } else {
            state.pose.heading
        };

        let measured = state.nu.u;
        let speed_rate = match self.last_speed {
            Some(last) => (measured - last) / dt.seconds(),
            None => 0.0,
        };
        self.last_speed = Some(measured);
        let throttle = self.speed.update(
            speed_sp - measured,
            speed_rate,
            self.speed_feedforward * speed_sp,
            dt,
        );

        let heading_error = angle_diff(heading_sp, state.pose.heading);
        let rudder = self.heading.update(heading_error, state.nu.r, 0.0, dt);
        ActuatorCommand { throttle, rudder }
    }
}
