//! The kinematic model: a unicycle whose speed through the water and yaw rate follow their
//! targets with first-order lags and rate limits. Fast and easy to reason about; for tests and
//! large sweeps.

use shoal_geom::{DVec2, wrap_angle};

use crate::actuator::{ActuatorLimits, rk4};
use crate::error::{ParamError, positive};
use crate::state::sanitize_current;
use crate::state::{ActuatorCommand, ActuatorState, BodyVelocity, Hull, TimeStep, VehicleState};
use crate::vehicle::{Vehicle, substeps};

/// Parameters of [`Kinematic`].
///
/// The actuator command maps to targets: surge speed through water `u_t = throttle * max_speed`
/// (throttle being the actual, lagged propeller fraction), yaw rate
/// `r_t = yaw_rate_gain * u * rudder` (a turning circle of diameter `2 / (yaw_rate_gain *
/// rudder)` at any speed, like a bicycle model).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KinematicParams {
    /// Hull length, m. Typical: 1.6.
    pub length: f64,
    /// Hull beam, m. Typical: 0.19.
    pub beam: f64,
    /// Speed through water at throttle 1, m/s. Typical: 2.5.
    pub max_speed: f64,
    /// Time constant of the surge lag, s. Typical: 1.5.
    pub speed_time_constant: f64,
    /// Largest surge acceleration, m/s^2. Typical: 0.5.
    pub max_acceleration: f64,
    /// Yaw rate per unit surge speed per radian of rudder, 1/(m rad). Typical: 0.19 (a 40 m
    /// circle at 15 deg).
    pub yaw_rate_gain: f64,
    /// Time constant of the yaw-rate lag, s. Typical: 1.
    pub yaw_time_constant: f64,
    /// Largest yaw acceleration, rad/s^2. Typical: 0.2.
    pub max_yaw_acceleration: f64,
    /// Rudder and propeller limits and lags.
    pub actuators: ActuatorLimits,
    /// Largest RK4 sub-step, s. Typical: 0.1.
    pub max_substep: f64,
}

impl KinematicParams {
    /// Tuned to mimic the [`crate::Fossen3DofParams::remus100`] preset: same hull and actuators,
    /// same top speed and (approximately) the same turning circles and response times.
    pub fn remus100_like() -> Self {
        Self {
            length: 1.6,
            beam: 0.19,
            max_speed: 2.5,
            speed_time_constant: 1.5,
            max_acceleration: 0.5,
            yaw_rate_gain: 0.19,
            yaw_time_constant: 1.0,
            max_yaw_acceleration: 0.2,
            actuators: ActuatorLimits::remus100(),
            max_substep: 0.1,
        }
    }

    /// Checks every field; the error names the first bad one.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("length", self.length)?;
        positive("beam", self.beam)?;
        positive("max_speed", self.max_speed)?;
        positive("speed_time_constant", self.speed_time_constant)?;
        positive("max_acceleration", self.max_acceleration)?;
        positive("yaw_rate_gain", self.yaw_rate_gain)?;
        positive("yaw_time_constant", self.yaw_time_constant)?;
        positive("max_yaw_acceleration", self.max_yaw_acceleration)?;
        self.actuators.validate()?;
        positive("max_substep", self.max_substep)?;
        Ok(())
    }
}

/// The kinematic model. Sway over ground comes only from the current; the vehicle never slips.
#[derive(Clone, Debug, PartialEq)]
pub struct Kinematic {
    params: KinematicParams,
    /// Surge speed through the water, m/s.
    speed_through_water: f64,
    state: VehicleState,
    actuators: ActuatorState,
}

/// State vector: u_water, r, x, y, psi, rudder, throttle.
type X = [f64; 7];

impl Kinematic {
    /// A model with `params` (validated) starting in `initial` (must be finite); the initial
    /// surge `initial.nu.u` is taken as speed through water, `v` is ignored.
    pub fn new(params: KinematicParams, initial: VehicleState) -> Result<Self, ParamError> {
        params.validate()?;
        initial.validate()?;
        let mut state = initial;
        state.pose.heading = wrap_angle(state.pose.heading);
        state.nu.v = 0.0;
        Ok(Self {
            params,
            speed_through_water: initial.nu.u,
            state,
            actuators: ActuatorState::default(),
        })
    }

    /// The REMUS-100-like preset starting in `initial`.
    pub fn remus100_like(initial: VehicleState) -> Result<Self, ParamError> {
        Self::new(KinematicParams::remus100_like(), initial)
    }

    /// The parameters.
    pub fn params(&self) -> &KinematicParams {
        &self.params
    }

    /// Replaces the state (must be finite); `state.nu.u` becomes the speed through water, `v` is
    /// ignored. The actuators keep their positions.
    pub fn set_state(&mut self, state: VehicleState) -> Result<(), ParamError> {
        state.validate()?;
        self.speed_through_water = state.nu.u;
        self.state = state;
        self.state.nu.v = 0.0;
        self.state.pose.heading = wrap_angle(state.pose.heading);
        Ok(())
    }

    /// Sets the actual actuator positions (saturated).
    pub fn set_actuators(&mut self, actual: ActuatorState) {
        let sat = self
            .params
            .actuators
            .saturate(&ActuatorCommand::new(actual.throttle, actual.rudder));
        self.actuators = ActuatorState {
            throttle: sat.throttle,
            rudder: sat.rudder,
        };
    }

    #[inline]
    fn derivative(&self, x: &X, cmd: &ActuatorCommand, current: DVec2) -> X {
        let p = &self.params;
        let [u, r, _, _, psi, rudder, throttle] = *x;
        let u_target = throttle * p.max_speed;
        let u_dot =
            ((u_target - u) / p.speed_time_constant).clamp(-p.max_acceleration, p.max_acceleration);
        let r_target = p.yaw_rate_gain * u * rudder;
        let r_dot = ((r_target - r) / p.yaw_time_constant)
            .clamp(-p.max_yaw_acceleration, p.max_yaw_acceleration);
        let (s, c) = psi.sin_cos();
        let act = p
            .actuators
            .derivative(cmd, ActuatorState { throttle, rudder });
        [
            u_dot,
            r_dot,
            c * u + current.x,
            s * u + current.y,
            r,
            act.rudder,
            act.throttle,
        ]
    }
}

impl Vehicle for Kinematic {
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep) {
        let cmd = self.params.actuators.saturate(cmd);
        let current = sanitize_current(current_in_world);
        let (count, h) = substeps(dt.seconds(), self.params.max_substep);
        let st = &self.state;
        let mut x: X = [
            self.speed_through_water,
            st.nu.r,
            st.pose.position.x,
            st.pose.position.y,
            st.pose.heading,
            self.actuators.rudder,
            self.actuators.throttle,
        ];
        for _ in 0..count {
            x = rk4(&x, h, |x| self.derivative(x, &cmd, current));
            x[4] = wrap_angle(x[4]);
            let [.., rudder, throttle] = &mut x;
            self.params.actuators.clamp_in_place(rudder, throttle);
        }
        self.speed_through_water = x[0];
        let heading = x[4];
        // Over-ground body velocity: the water speed plus the current seen in the body frame.
        let current_in_body = DVec2::from_angle(-heading).rotate(current);
        self.state.nu = BodyVelocity {
            u: x[0] + current_in_body.x,
            v: current_in_body.y,
            r: x[1],
        };
        self.state.pose.position = DVec2::new(x[2], x[3]);
        self.state.pose.heading = heading;
        self.actuators = ActuatorState {
            rudder: x[5],
            throttle: x[6],
        };
    }

    fn state(&self) -> &VehicleState {
        &self.state
    }

    fn actuators(&self) -> ActuatorState {
        self.actuators
    }

    fn hull(&self) -> Hull {
        Hull {
            length: self.params.length,
            beam: self.params.beam,
        }
    }
}
