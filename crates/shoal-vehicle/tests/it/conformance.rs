//! The vehicle conformance kit: both bundled models pass it, and models that break what the
//! simulator relies on are caught by the rule they break.

use shoal_geom::DVec2;
use shoal_vehicle::conformance::{Bounds, check};
use shoal_vehicle::{
    ActuatorCommand, ActuatorState, Fossen3Dof, Fossen3DofParams, Hull, Kinematic, KinematicParams,
    TimeStep, Vehicle, VehicleState,
};

#[test]
fn both_bundled_models_pass() {
    assert_eq!(
        check(Bounds::default(), |start| {
            Fossen3Dof::new(Fossen3DofParams::remus100(), start).unwrap()
        }),
        Ok(())
    );
    assert_eq!(
        check(Bounds::default(), |start| {
            Kinematic::new(KinematicParams::remus100_like(), start).unwrap()
        }),
        Ok(())
    );
}

/// What each broken model gets wrong.
#[derive(Clone, Copy, PartialEq)]
enum Fault {
    /// Reports its heading unwrapped after a turn.
    Unwrapped,
    /// Steps a fleet with half the step.
    HalfStepInBatch,
    /// Lets a NaN throttle through.
    NanThrottle,
    /// Reports a hull wider than it is long.
    Flat,
}

/// The kinematic model with one fault.
struct Broken {
    inner: Kinematic,
    fault: Fault,
    state: VehicleState,
}

impl Vehicle for Broken {
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep) {
        self.inner.step(cmd, current_in_world, dt);
        self.state = *self.inner.state();
        if self.fault == Fault::Unwrapped && self.state.pose.heading < 0.0 {
            self.state.pose.heading += std::f64::consts::TAU;
        }
        if self.fault == Fault::NanThrottle && cmd.throttle.is_nan() {
            self.state.nu.u = f64::NAN;
        }
    }

    fn step_all(vehicles: &mut [Self], cmds: &[ActuatorCommand], current: DVec2, dt: TimeStep) {
        for (v, cmd) in vehicles.iter_mut().zip(cmds) {
            let dt = if v.fault == Fault::HalfStepInBatch {
                TimeStep::new(0.5 * dt.seconds()).unwrap()
            } else {
                dt
            };
            v.step(cmd, current, dt);
        }
    }

    fn state(&self) -> &VehicleState {
        &self.state
    }

    fn actuators(&self) -> ActuatorState {
        self.inner.actuators()
    }

    fn hull(&self) -> Hull {
        match self.fault {
            Fault::Flat => Hull {
                length: 0.1,
                beam: 1.0,
            },
            _ => self.inner.hull(),
        }
    }
}

#[test]
fn a_model_that_breaks_a_rule_is_caught_by_that_rule() {
    for (fault, rule) in [
        (Fault::Unwrapped, "wrapped"),
        (Fault::HalfStepInBatch, "batch"),
        (Fault::NanThrottle, "finite"),
        (Fault::Flat, "hull"),
    ] {
        let violation = check(Bounds::default(), |start| Broken {
            inner: Kinematic::new(KinematicParams::remus100_like(), start).unwrap(),
            fault,
            state: start,
        })
        .expect_err("a broken model must fail");
        assert_eq!(violation.rule, rule, "{violation}");
    }
}
