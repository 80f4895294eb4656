//! shoal-vehicle: turns a decision (surge speed, heading) into motion — PID autopilot, actuator
//! limits, a 3-DOF Fossen-form AUV model with a REMUS 100 preset, a fast kinematic model, and the
//! ocean current. It depends on no shoal crate but shoal-geom (math types only), does no I/O,
//! reads no clock and owns no random generator: randomness is passed in, seeded.
//!
//! The loop a simulator runs each tick:
//!
//! ```
//! use shoal_geom::{DVec2, Pose};
//! use shoal_vehicle::{Autopilot, AutopilotGains, Fossen3Dof, TimeStep, Vehicle, VehicleState};
//!
//! let dt = TimeStep::new(0.1)?;
//! let mut auv = Fossen3Dof::remus100(VehicleState::cruising(Pose::default(), 1.5))?;
//! let mut autopilot = Autopilot::new(AutopilotGains::remus100())?;
//! for _ in 0..100 {
//!     let cmd = autopilot.update(1.5, 0.5, auv.state(), dt);
//!     auv.step(&cmd, DVec2::ZERO, dt);
//! }
//! assert!((auv.state().nu.u - 1.5).abs() < 0.2);
//! # Ok::<(), shoal_vehicle::ParamError>(())
//! ```
//!
//! Equations, parameter sources and measured validation figures: `docs/vehicle.md`.

mod actuator;
mod autopilot;
mod current;
mod error;
mod fossen;
mod kinematic;
pub mod maneuver;
mod state;
mod vehicle;

pub use actuator::ActuatorLimits;
pub use autopilot::{Autopilot, AutopilotGains, Pid, PidGains};
pub use current::{Current, GaussMarkov};
pub use error::ParamError;
pub use fossen::{Fossen3Dof, Fossen3DofParams, hoerner_crossflow_coefficient};
pub use kinematic::{Kinematic, KinematicParams};
pub use state::{ActuatorCommand, ActuatorState, BodyVelocity, Hull, TimeStep, VehicleState};
pub use vehicle::Vehicle;
