//! shoal-vehicle: turns a decision (surge speed, heading or course over ground) into motion — PID
//! autopilot with drift compensation from the vehicle's own current estimate, actuator limits, a
//! 3-DOF Fossen-form AUV model with a REMUS 100 preset, a fast kinematic model, and the ocean
//! current. It depends on no shoal crate but shoal-geom (math types only), does no I/O,
//! reads no clock and owns no random generator: randomness is passed in, seeded.
//!
//! The loop a simulator runs each tick: the vehicle's Doppler log reading gives its current
//! estimate, and the autopilot steers the commanded course over ground through it.
//!
//! ```
//! use shoal_geom::{DVec2, Pose};
//! use shoal_vehicle::{
//!     Autopilot, AutopilotGains, CurrentEstimator, DvlReading, Fossen3Dof, TimeStep, Vehicle,
//!     VehicleState,
//! };
//!
//! let dt = TimeStep::new(0.1)?;
//! let current = DVec2::new(0.0, 0.3); // m/s, world frame
//! let mut auv = Fossen3Dof::remus100(VehicleState::cruising(Pose::default(), 1.5))?;
//! let mut autopilot = Autopilot::new(AutopilotGains::remus100())?;
//! let mut estimator = CurrentEstimator::default();
//! for _ in 0..1200 {
//!     let h = auv.heading_vector();
//!     let drift = estimator.update(h, &DvlReading::perfect(auv.state(), h, current), dt);
//!     let cmd = autopilot.update_course(1.5, 0.5, auv.state(), &drift, dt);
//!     auv.step(&cmd, current, dt);
//! }
//! assert!((auv.state().course() - 0.5).abs() < 0.01);
//! assert!((auv.state().nu.u - 1.5).abs() < 0.01);
//! # Ok::<(), shoal_vehicle::ParamError>(())
//! ```
//!
//! Equations, parameter sources and measured validation figures: `docs/vehicle.md`.

mod actuator;
mod autopilot;
pub mod conformance;
mod current;
mod drift;
mod error;
mod fossen;
mod kinematic;
pub mod maneuver;
mod state;
mod vehicle;

pub use actuator::ActuatorLimits;
pub use autopilot::{Autopilot, AutopilotGains, Pid, PidGains};
pub use current::{Current, GaussMarkov};
pub use drift::{CrabLimits, CurrentEstimator, CurrentTriangle, DriftEstimate, DvlReading};
pub use error::ParamError;
pub use fossen::{Fossen3Dof, Fossen3DofParams, hoerner_crossflow_coefficient};
pub use kinematic::{Kinematic, KinematicParams};
pub use state::{ActuatorCommand, ActuatorState, BodyVelocity, Hull, TimeStep, VehicleState};
pub use vehicle::Vehicle;
