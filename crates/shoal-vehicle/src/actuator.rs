//! Actuator limits and dynamics shared by both vehicle models: a rudder with an angle limit, a
//! first-order servo lag and a rate limit; a propeller with a speed limit and a first-order lag.

use crate::error::{ParamError, in_range, positive};
use crate::state::{ActuatorCommand, ActuatorState, saturate};

/// Limits and time constants of the rudder and the propeller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ActuatorLimits {
    /// Largest rudder deflection either way, rad. Typical: 15 deg (0.262 rad). Must be in
    /// (0, pi/2).
    pub rudder_max: f64,
    /// Largest rudder rate, rad/s. Typical: 20 deg/s (0.349 rad/s).
    pub rudder_rate_max: f64,
    /// Rudder servo time constant, s: the rudder approaches its (saturated) command as
    /// `d(delta)/dt = (delta_c - delta) / T`, then rate-limited. Typical: 1 s.
    pub rudder_time_constant: f64,
    /// Propeller time constant, s: `d(n)/dt = (n_c - n) / T`. Typical: 1 s.
    pub propeller_time_constant: f64,
}

impl ActuatorLimits {
    /// The REMUS 100 actuators: +-15 deg rudder, 20 deg/s, 1 s servo and propeller lags.
    pub fn remus100() -> Self {
        Self {
            rudder_max: 15f64.to_radians(),
            rudder_rate_max: 20f64.to_radians(),
            rudder_time_constant: 1.0,
            propeller_time_constant: 1.0,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("rudder_max", self.rudder_max)?;
        in_range(
            "rudder_max",
            self.rudder_max,
            0.0,
            std::f64::consts::FRAC_PI_2 - 1e-9,
            "a rudder deflection must be below 90 deg",
        )?;
        positive("rudder_rate_max", self.rudder_rate_max)?;
        positive("rudder_time_constant", self.rudder_time_constant)?;
        positive("propeller_time_constant", self.propeller_time_constant)?;
        Ok(())
    }

    /// The command after saturation: throttle in [-1, 1], rudder in [-rudder_max, rudder_max],
    /// NaN replaced by 0.
    #[inline]
    pub fn saturate(&self, cmd: &ActuatorCommand) -> ActuatorCommand {
        ActuatorCommand {
            throttle: saturate(cmd.throttle, 1.0),
            rudder: saturate(cmd.rudder, self.rudder_max),
        }
    }

    /// Time derivative of the actuator state under a saturated command.
    #[inline]
    pub(crate) fn derivative(&self, cmd: &ActuatorCommand, actual: ActuatorState) -> ActuatorState {
        let rudder_rate = ((cmd.rudder - actual.rudder) / self.rudder_time_constant)
            .clamp(-self.rudder_rate_max, self.rudder_rate_max);
        let throttle_rate = (cmd.throttle - actual.throttle) / self.propeller_time_constant;
        ActuatorState {
            throttle: throttle_rate,
            rudder: rudder_rate,
        }
    }

    /// Clamps an integrated actuator state, held in place in a state vector, back inside the
    /// limits (RK4 can overshoot by rounding).
    #[inline]
    pub(crate) fn clamp_in_place(&self, rudder: &mut f64, throttle: &mut f64) {
        *throttle = saturate(*throttle, 1.0);
        *rudder = saturate(*rudder, self.rudder_max);
    }
}

/// One classical fourth-order Runge-Kutta step of `x' = f(x)` over `h` (the input is held over
/// the step, so the system is autonomous within it).
#[inline]
pub(crate) fn rk4<const N: usize>(
    x: &[f64; N],
    h: f64,
    f: impl Fn(&[f64; N]) -> [f64; N],
) -> [f64; N] {
    let mut xs = [*x];
    rk4_lanes(&mut xs, 1, h, |_, x, _| f(x));
    xs[0]
}

/// [`rk4`] for the first `lanes` of several independent systems, `f(i, x, first)` being system
/// `i`'s derivative at `x` (`first` when `x` is the step's starting state), taken stage by stage
/// across them. Each system gets the same arithmetic as from [`rk4`], so the same result to the
/// bit; but their chains of operations are independent, so the processor works on several at
/// once instead of waiting on one chain's latencies.
#[inline]
pub(crate) fn rk4_lanes<const N: usize, const L: usize>(
    xs: &mut [[f64; N]; L],
    lanes: usize,
    h: f64,
    f: impl Fn(usize, &[f64; N], bool) -> [f64; N],
) {
    let lanes = lanes.min(L);
    let axpy = |a: &[f64; N], k: &[f64; N], s: f64| -> [f64; N] {
        let mut out = *a;
        for (o, ki) in out.iter_mut().zip(k) {
            *o += s * ki;
        }
        out
    };
    let mut k1 = [[0.0; N]; L];
    let mut k2 = [[0.0; N]; L];
    let mut k3 = [[0.0; N]; L];
    let mut k4 = [[0.0; N]; L];
    for i in 0..lanes {
        k1[i] = f(i, &xs[i], true);
    }
    for i in 0..lanes {
        k2[i] = f(i, &axpy(&xs[i], &k1[i], 0.5 * h), false);
    }
    for i in 0..lanes {
        k3[i] = f(i, &axpy(&xs[i], &k2[i], 0.5 * h), false);
    }
    for i in 0..lanes {
        k4[i] = f(i, &axpy(&xs[i], &k3[i], h), false);
    }
    for i in 0..lanes {
        for j in 0..N {
            xs[i][j] += h / 6.0 * (k1[i][j] + 2.0 * k2[i][j] + 2.0 * k3[i][j] + k4[i][j]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_integrates_exponential_to_high_order() {
        let x = rk4(&[1.0], 0.1, |x| [-x[0]]);
        assert!((x[0] - (-0.1f64).exp()).abs() < 1e-7);
    }

    #[test]
    fn saturation_clamps_and_neutralises_nan() {
        let lim = ActuatorLimits::remus100();
        let c = lim.saturate(&ActuatorCommand::new(f64::NAN, 10.0));
        assert_eq!(c.throttle, 0.0);
        assert_eq!(c.rudder, lim.rudder_max);
        let c = lim.saturate(&ActuatorCommand::new(-5.0, f64::NEG_INFINITY));
        assert_eq!(c.throttle, -1.0);
        assert_eq!(c.rudder, -lim.rudder_max);
    }
}
