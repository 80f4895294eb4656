//! shoal-vehicle's integration tests (one binary, one module per concern).

mod autopilot;
mod conformance;
mod current;
mod drift;
mod dynamics;
mod params;
mod properties;

use shoal_geom::{DVec2, Pose, angle_diff};
use shoal_vehicle::maneuver::StepResponse;
use shoal_vehicle::{
    ActuatorState, Autopilot, AutopilotGains, Fossen3Dof, Fossen3DofParams, Kinematic, TimeStep,
    Vehicle, VehicleState,
};

/// The tick the simulator is expected to run at.
pub(crate) fn dt() -> TimeStep {
    TimeStep::new(0.1).expect("0.1 s is a valid step")
}

/// REMUS 100 cruising at `speed` along +x, propeller already at the matching throttle.
pub(crate) fn remus_cruising(speed: f64) -> Fossen3Dof {
    let params = Fossen3DofParams::remus100();
    let throttle = params.throttle_for_speed(speed).expect("reachable speed");
    let mut auv =
        Fossen3Dof::new(params, VehicleState::cruising(Pose::default(), speed)).expect("valid");
    auv.set_actuators(ActuatorState {
        throttle,
        rudder: 0.0,
    });
    auv
}

/// The kinematic preset cruising at `speed` along +x.
pub(crate) fn kinematic_cruising(speed: f64) -> Kinematic {
    let mut k =
        Kinematic::remus100_like(VehicleState::cruising(Pose::default(), speed)).expect("valid");
    let throttle = speed / k.params().max_speed;
    k.set_actuators(ActuatorState {
        throttle,
        rudder: 0.0,
    });
    k
}

/// Closed-loop run toward constant setpoints; returns (time, heading error, speed error)
/// samples.
pub(crate) fn closed_loop<V: Vehicle>(
    vehicle: &mut V,
    gains: AutopilotGains,
    speed: f64,
    heading: f64,
    current: DVec2,
    seconds: f64,
) -> Vec<(f64, f64, f64)> {
    let mut autopilot = Autopilot::new(gains).expect("valid gains");
    let dt = dt();
    let steps = (seconds / dt.seconds()).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for i in 0..steps {
        let cmd = autopilot.update(speed, heading, vehicle.state(), dt);
        vehicle.step(&cmd, current, dt);
        let st = vehicle.state();
        out.push((
            (i + 1) as f64 * dt.seconds(),
            angle_diff(st.pose.heading, heading),
            st.nu.u - speed,
        ));
    }
    out
}

pub(crate) fn heading_response(
    samples: &[(f64, f64, f64)],
    step_sign: f64,
    band: f64,
) -> StepResponse {
    StepResponse::from_errors(samples.iter().map(|s| (s.0, s.1)), step_sign, band)
}

pub(crate) fn speed_response(
    samples: &[(f64, f64, f64)],
    step_sign: f64,
    band: f64,
) -> StepResponse {
    StepResponse::from_errors(samples.iter().map(|s| (s.0, s.2)), step_sign, band)
}
