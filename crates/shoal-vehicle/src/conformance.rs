//! Checks that any [`Vehicle`] model can run from its own tests with one call, so that a model
//! written elsewhere keeps what the simulator relies on:
//!
//! ```
//! use shoal_vehicle::conformance::{Bounds, check};
//! use shoal_vehicle::{Fossen3Dof, Fossen3DofParams};
//!
//! check(Bounds::default(), |start| Fossen3Dof::new(Fossen3DofParams::remus100(), start).unwrap())
//!     .unwrap();
//! ```
//!
//! The rules, over command sequences drawn from a fixed seed (throttle and rudder within and
//! beyond their limits, NaN now and then, currents up to 1 m/s, some with a non-finite
//! component, steps of 0.01–0.1 s), each for 60 s of simulated time from a few starts:
//! - **finite**: every state component stays finite;
//! - **bounded**: the speed over ground stays within `Bounds::max_speed` plus the current's, the
//!   yaw rate within `Bounds::max_yaw_rate`;
//! - **wrapped**: the heading stays in (-π, π];
//! - **hull**: the hull's length and beam are finite and positive, the beam no longer than the
//!   length;
//! - **deterministic**: two vehicles from the same start under the same inputs stay equal to the
//!   bit;
//! - **batch**: [`Vehicle::step_all`] over a fleet is stepping each in turn, to the bit.

use std::f64::consts::PI;
use std::fmt;

use shoal_geom::seeded::SplitMix64;
use shoal_geom::{DVec2, Pose};

use crate::{ActuatorCommand, BodyVelocity, TimeStep, Vehicle, VehicleState};

/// What a model must stay within.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Fastest speed through the water, m/s.
    pub max_speed: f64,
    /// Fastest turn, rad/s.
    pub max_yaw_rate: f64,
}

impl Default for Bounds {
    /// Generous for a REMUS-class vehicle (2.5 m/s, a few degrees a second).
    fn default() -> Self {
        Self {
            max_speed: 5.0,
            max_yaw_rate: 1.0,
        }
    }
}

/// A rule a model broke, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Which rule (see the module's description).
    pub rule: &'static str,
    /// What happened, with the step and the state.
    pub detail: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "rule `{}`: {}", self.rule, self.detail)
    }
}

impl std::error::Error for Violation {}

/// Simulated time per sequence, s.
const SEQUENCE_S: f64 = 60.0;

/// Runs every rule on models `make` builds from a start state.
pub fn check<V: Vehicle>(
    bounds: Bounds,
    mut make: impl FnMut(VehicleState) -> V,
) -> Result<(), Violation> {
    let starts = [
        VehicleState::default(),
        VehicleState {
            pose: Pose::new(DVec2::new(-120.0, 40.0), 3.0),
            nu: BodyVelocity {
                u: 1.5,
                v: 0.0,
                r: 0.0,
            },
        },
        VehicleState {
            pose: Pose::new(DVec2::new(5e3, -2e3), -PI + 1e-3),
            nu: BodyVelocity {
                u: 0.5,
                v: 0.1,
                r: -0.05,
            },
        },
    ];
    for (k, &start) in starts.iter().enumerate() {
        let mut rng = SplitMix64::new(0x0ea5_0000 + k as u64);
        let dt = [0.01, 0.05, 0.1][k % 3];
        let step = TimeStep::new(dt).map_err(|e| fail("finite", format!("dt {dt}: {e}")))?;
        let (mut a, mut b) = (make(start), make(start));
        hull(&a)?;
        let mut inputs = Inputs::new(&mut rng);
        for n in 0..(SEQUENCE_S / dt) as usize {
            let (cmd, current) = inputs.next(n);
            a.step(&cmd, current, step);
            b.step(&cmd, current, step);
            let at = |rule| {
                move |detail: String| {
                    fail(rule, format!("start {k}, step {n} (dt {dt} s): {detail}"))
                }
            };
            let s = *a.state();
            let components = [s.pose.position.x, s.pose.position.y, s.pose.heading];
            if components
                .iter()
                .chain(&[s.nu.u, s.nu.v, s.nu.r])
                .any(|c| !c.is_finite())
            {
                return Err(at("finite")(format!("state {s:?}")));
            }
            let water = if current.is_finite() {
                current.length()
            } else {
                0.0
            };
            if s.nu.speed() > bounds.max_speed + water + 1e-9 {
                return Err(at("bounded")(format!(
                    "speed {} m/s, state {s:?}",
                    s.nu.speed()
                )));
            }
            if s.nu.r.abs() > bounds.max_yaw_rate {
                return Err(at("bounded")(format!("yaw rate {} rad/s", s.nu.r)));
            }
            if !(s.pose.heading > -PI && s.pose.heading <= PI) {
                return Err(at("wrapped")(format!("heading {}", s.pose.heading)));
            }
            if *b.state() != s || b.actuators() != a.actuators() {
                return Err(at("deterministic")(format!(
                    "{s:?} against {:?} from the same start and inputs",
                    b.state()
                )));
            }
        }
    }
    batch(&mut make)
}

/// The rule `hull`.
fn hull<V: Vehicle>(vehicle: &V) -> Result<(), Violation> {
    let h = vehicle.hull();
    if !(h.length.is_finite() && h.beam.is_finite() && h.length > 0.0 && h.beam > 0.0)
        || h.beam > h.length
    {
        return Err(fail("hull", format!("{h:?}")));
    }
    Ok(())
}

/// The rule `batch`: five vehicles from different starts under their own commands.
fn batch<V: Vehicle>(make: &mut impl FnMut(VehicleState) -> V) -> Result<(), Violation> {
    let starts: Vec<VehicleState> = (0..5)
        .map(|i| VehicleState {
            pose: Pose::new(
                DVec2::new(30.0 * i as f64, -10.0 * i as f64),
                0.5 * i as f64,
            ),
            nu: BodyVelocity {
                u: 0.4 * i as f64,
                v: 0.0,
                r: 0.0,
            },
        })
        .collect();
    let mut fleet: Vec<V> = starts.iter().map(|&s| make(s)).collect();
    let mut alone: Vec<V> = starts.iter().map(|&s| make(s)).collect();
    let mut rng = SplitMix64::new(0xba7c);
    let step = TimeStep::new(0.05).map_err(|e| fail("batch", e.to_string()))?;
    let current = DVec2::new(0.2, -0.1);
    for n in 0..1200 {
        let cmds: Vec<ActuatorCommand> = (0..fleet.len())
            .map(|_| ActuatorCommand {
                throttle: 1.2 * rng.unit() - 0.1,
                rudder: 0.6 * (rng.unit() - 0.5),
            })
            .collect();
        V::step_all(&mut fleet, &cmds, current, step);
        for (vehicle, cmd) in alone.iter_mut().zip(&cmds) {
            vehicle.step(cmd, current, step);
        }
        for (i, (f, a)) in fleet.iter().zip(&alone).enumerate() {
            if f.state() != a.state() {
                return Err(fail(
                    "batch",
                    format!(
                        "vehicle {i} at step {n}: {:?} stepped with the fleet, {:?} alone",
                        f.state(),
                        a.state()
                    ),
                ));
            }
        }
    }
    Ok(())
}

fn fail(rule: &'static str, detail: String) -> Violation {
    Violation { rule, detail }
}

/// The drawn commands and currents: a command held for a few seconds, then another.
struct Inputs<'r> {
    rng: &'r mut SplitMix64,
    cmd: ActuatorCommand,
    current: DVec2,
}

impl<'r> Inputs<'r> {
    fn new(rng: &'r mut SplitMix64) -> Self {
        Self {
            rng,
            cmd: ActuatorCommand::default(),
            current: DVec2::ZERO,
        }
    }

    fn next(&mut self, n: usize) -> (ActuatorCommand, DVec2) {
        if n.is_multiple_of(40) {
            let r = &mut *self.rng;
            self.cmd = ActuatorCommand {
                throttle: 3.0 * r.unit() - 1.5,
                rudder: 2.0 * r.unit() - 1.0,
            };
            if r.unit() < 0.05 {
                self.cmd.throttle = f64::NAN;
            }
            if r.unit() < 0.05 {
                self.cmd.rudder = f64::NAN;
            }
            let speed = r.unit();
            self.current = DVec2::from_angle(2.0 * PI * r.unit()) * speed;
            if r.unit() < 0.03 {
                self.current.x = f64::INFINITY;
            }
        }
        (self.cmd, self.current)
    }
}
