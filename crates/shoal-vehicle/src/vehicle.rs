//! The seam between the autopilot and the vehicle models.

use shoal_geom::{DVec2, Pose};

use crate::state::{ActuatorCommand, ActuatorState, Hull, TimeStep, VehicleState};

/// A vehicle model: it holds its state and advances it under actuator commands.
///
/// Both models in this crate ([`crate::Kinematic`], [`crate::Fossen3Dof`]) take the same
/// [`ActuatorCommand`], so the autopilot and the simulator do not care which one runs. The trait
/// is object-safe: a simulator may hold `Box<dyn Vehicle>`.
pub trait Vehicle {
    /// Advances the state by `dt` under `cmd`, with the water moving at `current_in_world` (m/s,
    /// world frame, held constant over the step). Out-of-limit commands are saturated, NaN
    /// command components are treated as 0 and non-finite current components as 0, so stepping
    /// never fails.
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep);

    /// Steps each of several vehicles of this model under its own command (`vehicles[i]` under
    /// `cmds[i]`; vehicles or commands without a partner are left alone), all in the same
    /// water: the same, to the bit, as stepping them one after the other. A model may override
    /// it to advance them side by side.
    fn step_all(
        vehicles: &mut [Self],
        cmds: &[ActuatorCommand],
        current_in_world: DVec2,
        dt: TimeStep,
    ) where
        Self: Sized,
    {
        for (vehicle, cmd) in vehicles.iter_mut().zip(cmds) {
            vehicle.step(cmd, current_in_world, dt);
        }
    }

    /// The current state.
    fn state(&self) -> &VehicleState;

    /// The actuators' actual positions (after limits, rates and lags).
    fn actuators(&self) -> ActuatorState;

    /// The hull's length and beam, for collision checks and the sonar.
    fn hull(&self) -> Hull;

    /// The current pose.
    fn pose(&self) -> Pose {
        self.state().pose
    }

    /// Speed over ground, m/s.
    fn speed(&self) -> f64 {
        self.state().nu.speed()
    }

    /// The heading as a unit vector, `(cos, sin)` of it: what `DVec2::from_angle` gives. A model
    /// that has it at hand may return it instead of taking the sine and cosine again.
    fn heading_vector(&self) -> DVec2 {
        DVec2::from_angle(self.state().pose.heading)
    }
}

impl<V: Vehicle + ?Sized> Vehicle for Box<V> {
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep) {
        (**self).step(cmd, current_in_world, dt);
    }

    fn state(&self) -> &VehicleState {
        (**self).state()
    }

    fn actuators(&self) -> ActuatorState {
        (**self).actuators()
    }

    fn hull(&self) -> Hull {
        (**self).hull()
    }

    fn heading_vector(&self) -> DVec2 {
        (**self).heading_vector()
    }
}

/// How many equal sub-steps of at most `max_substep` cover `dt` (at least 1, at most
/// [`MAX_SUBSTEPS`]).
#[inline]
pub(crate) fn substeps(dt: f64, max_substep: f64) -> (u32, f64) {
    let n = (dt / max_substep).ceil();
    let n = if n.is_finite() {
        n.clamp(1.0, MAX_SUBSTEPS as f64) as u32
    } else {
        MAX_SUBSTEPS
    };
    (n, dt / f64::from(n))
}

/// Upper bound on sub-steps per call, so an absurd `dt` cannot hang the caller.
pub(crate) const MAX_SUBSTEPS: u32 = 100_000;
