//! The simulator runs any vehicle model and any perception: the bundled ones boxed give the same
//! run to the bit as the scenario's own, a vehicle model written here, which passes the vehicle
//! conformance kit, runs the proposed method to its goal, and a perception handed in is fed
//! every ping with the vehicles its pilot knows of.

use std::cell::RefCell;
use std::rc::Rc;

use shoal_sim::shoal_geom::{
    DVec2, Hull as Obstacle, HullMemory, Perception, Pose, Scan, wrap_angle,
};
use shoal_sim::shoal_vehicle::conformance::{Bounds, check};
use shoal_sim::shoal_vehicle::{
    ActuatorCommand, ActuatorState, AutopilotGains, BodyVelocity, Fossen3Dof, Hull, TimeStep,
    Vehicle, VehicleState,
};
use shoal_sim::{
    Frame, Outcome, Recorder, Scenario, SimError, Simulation, VehicleFactory, VehicleModel,
    proposed_pilots,
};

use crate::scenario_path;

fn short(name: &str, seconds: f64) -> Scenario {
    let mut raw = Scenario::load(&scenario_path(name)).unwrap().raw;
    raw.duration_s = seconds;
    Scenario::validate(raw, name).unwrap()
}

fn untimed(frames: &[Frame]) -> Vec<Frame> {
    frames
        .iter()
        .map(|f| {
            let mut f = f.clone();
            f.vehicles.iter_mut().for_each(|v| v.decide_ns = 0);
            f
        })
        .collect()
}

/// The scenario's REMUS model, boxed and handed in from outside, is the same run to the bit as
/// the simulator's own batched fleet of it.
#[test]
fn the_bundled_model_boxed_is_the_same_run() {
    let scenario = short("formation-discrete", 80.0);
    let VehicleModel::Remus100(params) = scenario.model else {
        panic!("formation-discrete runs the REMUS model");
    };
    let mut own = Simulation::new(&scenario, proposed_pilots(&scenario).unwrap()).unwrap();
    let mut recorder = Recorder::new(&scenario);
    let a = own.run(&mut recorder);
    let own_frames = untimed(&recorder.into_recording().frames);

    let factory = VehicleFactory {
        make: Box::new(move |_, start| {
            Fossen3Dof::new(params, start)
                .map(|v| Box::new(v) as Box<dyn Vehicle>)
                .map_err(|e| e.to_string())
        }),
        gains: AutopilotGains::remus100(),
    };
    let mut boxed =
        Simulation::with_vehicles(&scenario, proposed_pilots(&scenario).unwrap(), factory).unwrap();
    let mut recorder = Recorder::new(&scenario);
    let b = boxed.run(&mut recorder);
    assert_eq!(a, b);
    assert_eq!(own_frames, untimed(&recorder.into_recording().frames));
}

/// A unicycle: the speed follows the throttle with a lag, the yaw rate is the rudder times the
/// speed over a length, and the water carries it. Not a good model of an AUV, but a model.
#[derive(Debug, Clone)]
struct Unicycle {
    state: VehicleState,
    throttle: f64,
    rudder: f64,
}

impl Unicycle {
    const TOP_SPEED: f64 = 2.5;
    const LAG_S: f64 = 2.0;
    const TURN_LENGTH_M: f64 = 6.0;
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
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let dt = dt.seconds();
        self.throttle = finite(cmd.throttle).clamp(-1.0, 1.0);
        self.rudder = finite(cmd.rudder).clamp(-Self::RUDDER_MAX, Self::RUDDER_MAX);
        let current = DVec2::new(finite(current_in_world.x), finite(current_in_world.y));
        let target = self.throttle.max(0.0) * Self::TOP_SPEED;
        let mut u = self.state.nu.u + (target - self.state.nu.u) * (dt / Self::LAG_S).min(1.0);
        u = u.clamp(0.0, Self::TOP_SPEED);
        let r = self.rudder * u / Self::TURN_LENGTH_M;
        let heading = wrap_angle(self.state.pose.heading + r * dt);
        let ahead = DVec2::from_angle(heading);
        let position = self.state.pose.position + (ahead * u + current) * dt;
        // Body velocity over ground: the water's velocity seen from the hull.
        let water = DVec2::new(
            current.dot(ahead),
            current.dot(DVec2::new(-ahead.y, ahead.x)),
        );
        self.state = VehicleState {
            pose: Pose::new(position, heading),
            nu: BodyVelocity {
                u: u + water.x,
                v: water.y,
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

/// The unicycle keeps what the simulator relies on, and the proposed method drives it past the
/// obstacles of a paper scene to the goal.
#[test]
fn a_model_written_elsewhere_runs_the_method() {
    check(Bounds::default(), Unicycle::new).unwrap();
    let scenario = short("single-discrete", 600.0);
    let factory = VehicleFactory {
        make: Box::new(|_, start| Ok(Box::new(Unicycle::new(start)) as Box<dyn Vehicle>)),
        gains: AutopilotGains::kinematic(),
    };
    let mut sim =
        Simulation::with_vehicles(&scenario, proposed_pilots(&scenario).unwrap(), factory).unwrap();
    let mut recorder = Recorder::new(&scenario);
    let outcome = sim.run(&mut recorder);
    assert!(matches!(outcome, Outcome::Reached { .. }), "{outcome:?}");
    let recording = recorder.into_recording();
    assert!(recording.tracks[0].path_length_m > 400.0);
}

/// A model that cannot be made, or whose vehicles differ in hull, is refused with the vehicle.
#[test]
fn a_fleet_that_does_not_fit_is_refused() {
    let scenario = short("formation-simple", 10.0);
    let failing = VehicleFactory {
        make: Box::new(|spec, start| {
            if spec.id == 2 {
                Err("no such vehicle in stock".to_string())
            } else {
                Ok(Box::new(Unicycle::new(start)) as Box<dyn Vehicle>)
            }
        }),
        gains: AutopilotGains::kinematic(),
    };
    let e = Simulation::with_vehicles(&scenario, proposed_pilots(&scenario).unwrap(), failing)
        .err()
        .unwrap();
    assert!(matches!(e, SimError::Vehicle { vehicle: 2, .. }), "{e}");
    assert!(e.to_string().contains("no such vehicle in stock"), "{e}");

    /// A unicycle twice as long.
    struct Long(Unicycle);
    impl Vehicle for Long {
        fn step(&mut self, cmd: &ActuatorCommand, current: DVec2, dt: TimeStep) {
            self.0.step(cmd, current, dt);
        }
        fn state(&self) -> &VehicleState {
            self.0.state()
        }
        fn actuators(&self) -> ActuatorState {
            self.0.actuators()
        }
        fn hull(&self) -> Hull {
            Hull {
                length: 3.2,
                beam: 0.19,
            }
        }
    }
    let mixed = VehicleFactory {
        make: Box::new(|spec, start| {
            Ok(if spec.id == 1 {
                Box::new(Long(Unicycle::new(start))) as Box<dyn Vehicle>
            } else {
                Box::new(Unicycle::new(start))
            })
        }),
        gains: AutopilotGains::kinematic(),
    };
    let e = Simulation::with_vehicles(&scenario, proposed_pilots(&scenario).unwrap(), mixed)
        .err()
        .unwrap();
    assert!(matches!(e, SimError::Vehicle { vehicle: 1, .. }), "{e}");
    assert!(e.to_string().contains("hull"), "{e}");
}

/// The method's own perception, handed in through the builder, is the same run to the bit as
/// the simulator's default.
#[test]
fn the_method_s_perception_handed_in_is_the_same_run() {
    let scenario = short("formation-discrete", 80.0);
    let mut recorder = Recorder::new(&scenario);
    let a = Simulation::new(&scenario, proposed_pilots(&scenario).unwrap())
        .unwrap()
        .run(&mut recorder);
    let own = untimed(&recorder.into_recording().frames);
    let config = scenario.perception;
    let mut sim = Simulation::builder(&scenario)
        .pilots(proposed_pilots(&scenario).unwrap())
        .perception(move |_| {
            HullMemory::new(config)
                .map(|m| Box::new(m) as Box<dyn Perception>)
                .map_err(|e| e.to_string())
        })
        .build()
        .unwrap();
    let mut recorder = Recorder::new(&scenario);
    assert_eq!(a, sim.run(&mut recorder));
    assert_eq!(own, untimed(&recorder.into_recording().frames));
}

/// What a perception was told, per vehicle: pings folded in and the largest number of known
/// vehicles handed with one.
type Told = Rc<RefCell<Vec<(usize, usize)>>>;

/// The method's memory, noting what it is told.
struct Noting {
    inner: HullMemory,
    id: usize,
    told: Told,
}

impl Perception for Noting {
    fn update(&mut self, now_s: f64, scan: &Scan, known: &[DVec2], mask_radius: f64) {
        let mut told = self.told.borrow_mut();
        told[self.id].0 += 1;
        told[self.id].1 = told[self.id].1.max(known.len());
        assert!(mask_radius > 0.0);
        self.inner.update_excluding(now_s, scan, known, mask_radius);
    }

    fn hulls(&self) -> &[Obstacle] {
        self.inner.hulls()
    }
}

/// A perception handed in gets every ping of its vehicle and the other vehicles its pilot knows
/// of (to keep their returns out of the obstacles), and its hulls are what the pilot plans on.
#[test]
fn a_perception_handed_in_is_fed_every_ping() {
    let scenario = short("formation-discrete", 60.0);
    let n = scenario.vehicles.len();
    let told: Told = Rc::new(RefCell::new(vec![(0, 0); n]));
    let config = scenario.perception;
    let noted = told.clone();
    let mut sim = Simulation::builder(&scenario)
        .pilots(proposed_pilots(&scenario).unwrap())
        .perception(move |spec| {
            Ok(Box::new(Noting {
                inner: HullMemory::new(config).map_err(|e| e.to_string())?,
                id: spec.id,
                told: noted.clone(),
            }) as Box<dyn Perception>)
        })
        .build()
        .unwrap();
    sim.run(&mut ());
    let pings = (60.0 / (scenario.dt.seconds() * f64::from(scenario.steps_per_ping))) as usize;
    for (id, &(updates, known)) in told.borrow().iter().enumerate() {
        assert!(
            updates + 1 >= pings,
            "vehicle {id}: {updates} of {pings} pings"
        );
        // Each knows of every other vehicle, from their messages.
        assert_eq!(known, n - 1, "vehicle {id}");
    }
}

/// A run without pilots, or whose perception cannot be made, is refused with the reason.
#[test]
fn a_run_that_cannot_be_put_together_says_why() {
    let scenario = short("formation-simple", 10.0);
    let e = Simulation::builder(&scenario).build().err().unwrap();
    assert!(matches!(e, SimError::NoPilots), "{e}");
    let e = Simulation::builder(&scenario)
        .pilots(proposed_pilots(&scenario).unwrap())
        .perception(|spec| {
            if spec.id == 1 {
                Err("no memory left".to_string())
            } else {
                Ok(Box::new(HullMemory::default()) as Box<dyn Perception>)
            }
        })
        .build()
        .err()
        .unwrap();
    assert!(matches!(e, SimError::Perception { vehicle: 1, .. }), "{e}");
    assert!(e.to_string().contains("no memory left"), "{e}");
}
