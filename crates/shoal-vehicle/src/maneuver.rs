//! Standard manoeuvres for checking a model: the turning circle and step-response figures. Used
//! by the tests, the `turning_circle` example and anyone tuning a new preset.

use std::f64::consts::TAU;

use shoal_geom::{DVec2, angle_diff};

use crate::state::{ActuatorCommand, TimeStep};
use crate::vehicle::Vehicle;

/// The steady turning circle a vehicle settles into under a fixed command.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TurningCircle {
    /// Steady turning diameter, m: the mean of the east-west and north-south extents of one full
    /// steady turn.
    pub diameter: f64,
    /// Mean speed over ground during the measured turn, m/s.
    pub speed: f64,
    /// Mean yaw rate during the measured turn, rad/s.
    pub yaw_rate: f64,
    /// Time from the start of the manoeuvre to the end of the measured turn, s.
    pub duration: f64,
}

/// Holds `cmd` without current, lets the vehicle turn one full circle to settle, then measures
/// the next full circle. `None` if two full turns do not fit in `max_time` seconds.
pub fn turning_circle<V: Vehicle + ?Sized>(
    vehicle: &mut V,
    cmd: &ActuatorCommand,
    dt: TimeStep,
    max_time: f64,
) -> Option<TurningCircle> {
    let mut t = 0.0;
    let mut turned: f64 = 0.0;
    let mut heading = vehicle.state().pose.heading;
    while turned.abs() < TAU {
        if t > max_time {
            return None;
        }
        vehicle.step(cmd, DVec2::ZERO, dt);
        t += dt.seconds();
        let h = vehicle.state().pose.heading;
        turned += angle_diff(h, heading);
        heading = h;
    }
    let start = vehicle.state().pose.position;
    let (mut min, mut max) = (start, start);
    let (mut sum_speed, mut sum_r, mut count) = (0.0, 0.0, 0u32);
    turned = 0.0;
    while turned.abs() < TAU {
        if t > max_time {
            return None;
        }
        vehicle.step(cmd, DVec2::ZERO, dt);
        t += dt.seconds();
        let st = *vehicle.state();
        turned += angle_diff(st.pose.heading, heading);
        heading = st.pose.heading;
        min = min.min(st.pose.position);
        max = max.max(st.pose.position);
        sum_speed += st.nu.speed();
        sum_r += st.nu.r;
        count += 1;
    }
    let extent = max - min;
    let n = f64::from(count);
    Some(TurningCircle {
        diameter: 0.5 * (extent.x + extent.y),
        speed: sum_speed / n,
        yaw_rate: sum_r / n,
        duration: t,
    })
}

/// Figures of a step response.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepResponse {
    /// First time after which the error stays within the band, s; `None` if it ends outside.
    pub settling_time: Option<f64>,
    /// Largest excursion past the target, in the output's unit (>= 0).
    pub overshoot: f64,
    /// Error at the last sample.
    pub final_error: f64,
}

impl StepResponse {
    /// From `(time, output - target)` samples of a step whose target lies in direction
    /// `step_sign` (+1 or -1) from the start, with a settling band of `band` either side.
    pub fn from_errors(
        samples: impl IntoIterator<Item = (f64, f64)>,
        step_sign: f64,
        band: f64,
    ) -> Self {
        let mut settling_time = Some(0.0);
        let mut overshoot: f64 = 0.0;
        let mut final_error = 0.0;
        for (t, e) in samples {
            if e.abs() > band || !e.is_finite() {
                settling_time = None;
            } else if settling_time.is_none() {
                settling_time = Some(t);
            }
            overshoot = overshoot.max(e * step_sign.signum());
            final_error = e;
        }
        Self {
            settling_time,
            overshoot,
            final_error,
        }
    }
}
