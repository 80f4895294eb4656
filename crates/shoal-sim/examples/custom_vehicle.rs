//! A vehicle model of one's own under the proposed method:
//!
//! ```text
//! cargo run --release -p shoal-sim --example custom_vehicle -- scenarios/narrow-waterway.ron
//! ```
//!
//! The model is a unicycle (the speed follows the throttle with a lag, the yaw rate is the
//! rudder times the speed over a turning length, the water carries it). It passes the vehicle
//! conformance kit, which the program runs first; then it takes the scenario's place of the
//! bundled model through `Simulation::with_vehicles`, steered by the kinematic model's autopilot
//! gains, and the run is summed up beside the bundled model's.

use std::path::Path;
use std::process::ExitCode;

use shoal_sim::shoal_geom::{DVec2, Pose, wrap_angle};
use shoal_sim::shoal_vehicle::conformance::{Bounds, check};
use shoal_sim::shoal_vehicle::{
    ActuatorCommand, ActuatorState, AutopilotGains, BodyVelocity, Hull, TimeStep, Vehicle,
    VehicleState,
};
use shoal_sim::{Recorder, Scenario, Simulation, VehicleFactory, proposed_pilots};

/// The unicycle.
#[derive(Debug, Clone)]
struct Unicycle {
    state: VehicleState,
    throttle: f64,
    rudder: f64,
}

impl Unicycle {
    /// Full throttle's speed through the water, m/s.
    const TOP_SPEED: f64 = 2.5;
    /// The speed's time constant, s.
    const LAG_S: f64 = 2.0;
    /// The yaw rate is rudder × speed / this, 1/m.
    const TURN_LENGTH_M: f64 = 6.0;
    /// The rudder's limit, rad.
    const RUDDER_MAX: f64 = 0.4;

    fn new(state: VehicleState) -> Self {
        Self {
            state,
            throttle: state.nu.u / Self::TOP_SPEED,
            rudder: 0.0,
        }
    }
}

impl Vehicle for Unicycle {
    fn step(&mut self, cmd: &ActuatorCommand, current_in_world: DVec2, dt: TimeStep) {
        // The trait's rules: NaN commands and non-finite currents count as 0.
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let dt = dt.seconds();
        self.throttle = finite(cmd.throttle).clamp(-1.0, 1.0);
        self.rudder = finite(cmd.rudder).clamp(-Self::RUDDER_MAX, Self::RUDDER_MAX);
        let current = DVec2::new(finite(current_in_world.x), finite(current_in_world.y));
        let target = self.throttle.max(0.0) * Self::TOP_SPEED;
        let through_water =
            (self.state.nu.u - current.dot(DVec2::from_angle(self.state.pose.heading))).max(0.0);
        let u = (through_water + (target - through_water) * (dt / Self::LAG_S).min(1.0))
            .clamp(0.0, Self::TOP_SPEED);
        let r = self.rudder * u / Self::TURN_LENGTH_M;
        let heading = wrap_angle(self.state.pose.heading + r * dt);
        let ahead = DVec2::from_angle(heading);
        let position = self.state.pose.position + (ahead * u + current) * dt;
        // Over ground, in the body frame: its own way plus the water's.
        let port = DVec2::new(-ahead.y, ahead.x);
        self.state = VehicleState {
            pose: Pose::new(position, heading),
            nu: BodyVelocity {
                u: u + current.dot(ahead),
                v: current.dot(port),
                r,
            },
        };
    }

    fn state(&self) -> &VehicleState {
        &self.state
    }

    fn actuators(&self) -> ActuatorState {
        ActuatorState {
            throttle: self.throttle,
            rudder: self.rudder,
        }
    }

    fn hull(&self) -> Hull {
        Hull {
            length: 1.6,
            beam: 0.19,
        }
    }
}

fn main() -> ExitCode {
    let path = std::env::args()
        .nth(1)
        .unwrap_or_else(|| "scenarios/narrow-waterway.ron".to_string());
    if let Err(e) = check(Bounds::default(), Unicycle::new) {
        eprintln!("the unicycle breaks the vehicle conformance kit: {e}");
        return ExitCode::FAILURE;
    }
    let scenario = match Scenario::load(Path::new(&path)) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::FAILURE;
        }
    };
    let mut reached = true;
    for model in ["bundled", "unicycle"] {
        let pilots = match proposed_pilots(&scenario) {
            Ok(p) => p,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        };
        let sim = if model == "bundled" {
            Simulation::new(&scenario, pilots)
        } else {
            let factory = VehicleFactory {
                make: Box::new(|_, start| Ok(Box::new(Unicycle::new(start)) as Box<dyn Vehicle>)),
                gains: AutopilotGains::kinematic(),
            };
            Simulation::with_vehicles(&scenario, pilots, factory)
        };
        let mut sim = match sim {
            Ok(sim) => sim,
            Err(e) => {
                eprintln!("{e}");
                return ExitCode::FAILURE;
            }
        };
        let mut recorder = Recorder::new(&scenario);
        let outcome = sim.run(&mut recorder);
        let recording = recorder.into_recording();
        let path_m: f64 = recording.tracks.iter().map(|t| t.path_length_m).sum();
        println!(
            "{}, {model}: {} at {:.1} s, {:.0} m sailed",
            scenario.name,
            outcome.name(),
            outcome.time_s(),
            path_m
        );
        reached &= outcome.name() == "reached";
    }
    if reached {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(3)
    }
}
