//! The tick loop (paper Fig. 8, once per vehicle): sense (sonar on the true world, other vehicles
//! included) → perceive (hull memory) → pilot decides → comms → autopilot → vehicle dynamics,
//! each at its own rate, in a fixed order, deterministic for a scenario and seed. A pilot's
//! direction is steered as a course over ground: each vehicle estimates the current from what
//! its Doppler log would read (over ground and through the water) and its autopilot crabs into
//! it. Ground-truth contact is checked after every dynamics step. Observers see every tick;
//! outputs and metrics are observers, not edits to the loop.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_behavior::formation::FormationKind;
use shoal_behavior::{BehaviorKind, Command, Decision, Message, Observation, Pilot, PilotStatus};
use shoal_geom::{DVec2, HullMemory, Perception, Pose, Scan, Sonar, VehicleHull, World};
use shoal_vehicle::{
    ActuatorCommand, Autopilot, AutopilotGains, BodyVelocity, Current, CurrentEstimator,
    DvlReading, Fossen3Dof, Kinematic, TimeStep, Vehicle, VehicleState,
};

use crate::comms::Comms;
use crate::decisions::DecisionDetail;
use crate::navigation::NavigationError;
use crate::nearby::{HullGrid, pairs_within};
use crate::scenario::faults::{Fault, Loss};
use crate::scenario::{Role, Scenario, VehicleModel, VehicleSpec};

/// Why a simulation could not be set up.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// One pilot per vehicle is needed.
    #[error("{pilots} pilots for {vehicles} vehicles: one pilot per vehicle is needed")]
    PilotCount {
        /// Pilots given.
        pilots: usize,
        /// Vehicles in the scenario.
        vehicles: usize,
    },
    /// A model or autopilot parameter was refused.
    #[error("vehicle model: {0}")]
    Model(#[from] shoal_vehicle::ParamError),
    /// A user's vehicle could not be made, or does not fit the run.
    #[error("vehicle {vehicle}: {reason}")]
    Vehicle {
        /// Its id.
        vehicle: usize,
        /// Why.
        reason: String,
    },
    /// The sonar configuration was refused.
    #[error("sonar: {0}")]
    Sonar(#[from] shoal_geom::SonarError),
    /// The perception configuration was refused.
    #[error("perception: {0}")]
    PerceptionConfig(#[from] shoal_geom::PerceptionError),
    /// A user's perception could not be made for a vehicle.
    #[error("vehicle {vehicle}'s perception: {reason}")]
    Perception {
        /// Its id.
        vehicle: usize,
        /// Why.
        reason: String,
    },
    /// A run was built without pilots.
    #[error("no pilots: a run needs one pilot per vehicle (SimulationBuilder::pilots)")]
    NoPilots,
}

/// What a vehicle touched.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Contact {
    /// An obstacle, by index in the world.
    Obstacle(usize),
    /// Another vehicle, by id.
    Vehicle(usize),
}

/// How a run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Outcome {
    /// Every vehicle reached its goal (followers: their slot at the leader's goal).
    Reached {
        /// When the last one arrived, s.
        time_s: f64,
    },
    /// A vehicle touched an obstacle or another vehicle (ground truth); the run stops there.
    Collision {
        /// When, s.
        time_s: f64,
        /// Which vehicle.
        vehicle: usize,
        /// With what.
        with: Contact,
    },
    /// A vehicle found no admissible heading for the scenario's `trapped_after_s`.
    NoAdmissibleHeading {
        /// When the run was ended, s.
        time_s: f64,
        /// Which vehicle.
        vehicle: usize,
    },
    /// A baseline reported its own failure (local minimum, no path) for `trapped_after_s`.
    Stuck {
        /// When the run was ended, s.
        time_s: f64,
        /// Which vehicle.
        vehicle: usize,
        /// The pilot's name for the failure.
        reason: &'static str,
    },
    /// A pilot concluded it cannot reach its goal (a passage too narrow for the group, no
    /// progress, a follower cut off), and said where.
    Failed {
        /// When, s.
        time_s: f64,
        /// Which vehicle.
        vehicle: usize,
        /// Why, and where.
        failure: shoal_behavior::PilotFailure,
    },
    /// A vehicle's state stopped being a number, or grew beyond what any vehicle does (the
    /// integration diverged): the run cannot go on, and says which quantity of whose state.
    NumericalFailure {
        /// When, s.
        time_s: f64,
        /// Which vehicle.
        vehicle: usize,
        /// Which quantity, as trajectory.csv names it (`x`, `y`, `psi`, `u`, `v`, `r`).
        quantity: &'static str,
        /// Its value.
        value: f64,
    },
    /// Every vehicle was lost (scheduled faults): nobody is left to reach the goal.
    AllLost {
        /// When the last one was lost, s.
        time_s: f64,
    },
    /// The scenario's duration passed first.
    Timeout {
        /// The duration, s.
        time_s: f64,
    },
}

impl Outcome {
    /// A short name for tables and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Reached { .. } => "reached",
            Self::Collision { .. } => "collision",
            Self::NoAdmissibleHeading { .. } => "no_admissible_heading",
            Self::Stuck { .. } => "stuck",
            Self::Failed { failure, .. } => failure.kind.name(),
            Self::NumericalFailure { .. } => "numerical_failure",
            Self::AllLost { .. } => "all_lost",
            Self::Timeout { .. } => "timeout",
        }
    }

    /// When the run ended, s.
    pub fn time_s(&self) -> f64 {
        match *self {
            Self::Reached { time_s }
            | Self::Collision { time_s, .. }
            | Self::NoAdmissibleHeading { time_s, .. }
            | Self::Stuck { time_s, .. }
            | Self::Failed { time_s, .. }
            | Self::NumericalFailure { time_s, .. }
            | Self::AllLost { time_s }
            | Self::Timeout { time_s } => time_s,
        }
    }

    /// The vehicle the run ended at (a contact, a trap, a pilot's failure, a diverged state),
    /// if it ended at one.
    pub fn vehicle(&self) -> Option<usize> {
        match *self {
            Self::Collision { vehicle, .. }
            | Self::NoAdmissibleHeading { vehicle, .. }
            | Self::Stuck { vehicle, .. }
            | Self::Failed { vehicle, .. }
            | Self::NumericalFailure { vehicle, .. } => Some(vehicle),
            Self::Reached { .. } | Self::AllLost { .. } | Self::Timeout { .. } => None,
        }
    }
}

/// No vehicle of the workspace goes faster than this through the water or over ground, m/s,
/// nor turns faster than [`DIVERGED_YAW_RATE`]: a state beyond either is a diverged integration.
pub const DIVERGED_SPEED_MPS: f64 = 100.0;
/// See [`DIVERGED_SPEED_MPS`], rad/s (about 57 turns a minute).
pub const DIVERGED_YAW_RATE: f64 = 6.0;

/// The first quantity of `sample`'s state that is not finite or beyond any vehicle's reach,
/// with its value. Positions are bounded too: ten times the working range of the scenario.
fn diverged(sample: &VehicleSample) -> Option<(&'static str, f64)> {
    let p = sample.pose.position;
    let nu = sample.nu;
    let far = 10.0 * crate::scenario::MAX_COORDINATE_M;
    [
        ("x", p.x, far),
        ("y", p.y, far),
        ("psi", sample.pose.heading, 1e6),
        ("u", nu.u, DIVERGED_SPEED_MPS),
        ("v", nu.v, DIVERGED_SPEED_MPS),
        ("r", nu.r, DIVERGED_YAW_RATE),
    ]
    .into_iter()
    .find(|(_, value, limit)| !value.is_finite() || value.abs() > *limit)
    .map(|(quantity, value, _)| (quantity, value))
}

/// One vehicle at one tick, as observers see it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleSample {
    /// Its id (0 = leader).
    pub id: usize,
    /// Its role.
    pub role: Role,
    /// Its pose (ground truth).
    pub pose: Pose,
    /// Its body velocity (surge, sway, yaw rate).
    pub nu: BodyVelocity,
    /// The latest decision's behaviour.
    pub behavior: BehaviorKind,
    /// The latest decision's status.
    pub status: PilotStatus,
    /// The formation it believes is commanded.
    pub formation: Option<FormationKind>,
    /// The latest set-points.
    pub setpoint: Command,
    /// Ground-truth distance from its hull to the nearest obstacle, m (capped at the sonar
    /// range).
    pub clearance_m: f64,
    /// Wall-clock time its latest decision took, ns (not deterministic; reported, never
    /// used in the loop).
    pub decide_ns: u64,
    /// Whether it has been lost (a scheduled fault): it decides and drives no more, and no
    /// longer counts toward the group's arrival.
    pub lost: bool,
    /// Whether it has left the water (lost, and gone): its pose stays where it left, nothing
    /// senses or touches it.
    pub gone: bool,
}

/// What an observer sees after each dynamics step (and once at t = 0).
#[derive(Debug, Clone, Copy)]
pub struct Tick<'a> {
    /// Dynamics steps done.
    pub step: u64,
    /// Simulation time, s.
    pub time_s: f64,
    /// Whether this tick is on the recording rate.
    pub on_record_rate: bool,
    /// Whether decisions were made at the start of this tick.
    pub decided: bool,
    /// Every vehicle, by id.
    pub vehicles: &'a [VehicleSample],
    /// The vehicle leading the group: the lowest id heard broadcasting as leader in the latest
    /// link period (the scenario's leader until then, and while nobody is).
    pub leader: usize,
}

/// Receives every tick of a run: recorders, metrics, progress bars.
pub trait Observer {
    /// Called after every dynamics step, and once at t = 0.
    fn on_tick(&mut self, tick: &Tick<'_>);

    /// Called after each vehicle's decision with what it knew and chose, before the tick's
    /// [`Observer::on_tick`]; ignored unless an observer wants it (a replay's
    /// [`crate::DecisionLog`]).
    fn on_decision(&mut self, _decision: &DecisionDetail<'_>) {}

    /// Called once when the run ends.
    fn on_finish(&mut self, _outcome: &Outcome) {}
}

/// An observer that ignores everything.
impl Observer for () {
    fn on_tick(&mut self, _tick: &Tick<'_>) {}
}

/// Every vehicle of a run; index `i` is agent `i`'s. The bundled models are kept side by side
/// so that they are stepped together ([`Vehicle::step_all`], the fast path); a user's model is
/// stepped one vehicle after the other.
enum Fleet {
    Remus100(Vec<Fossen3Dof>),
    Kinematic(Vec<Kinematic>),
    Any(Vec<Box<dyn Vehicle>>),
}

impl Fleet {
    fn get(&self, i: usize) -> &dyn Vehicle {
        match self {
            Fleet::Remus100(v) => &v[i],
            Fleet::Kinematic(v) => &v[i],
            Fleet::Any(v) => v[i].as_ref(),
        }
    }

    fn step_all(&mut self, cmds: &[ActuatorCommand], current: DVec2, dt: TimeStep) {
        match self {
            Fleet::Remus100(v) => Vehicle::step_all(v, cmds, current, dt),
            Fleet::Kinematic(v) => Vehicle::step_all(v, cmds, current, dt),
            Fleet::Any(v) => {
                for (vehicle, cmd) in v.iter_mut().zip(cmds) {
                    vehicle.step(cmd, current, dt);
                }
            }
        }
    }
}

/// Makes the vehicle of a scenario's vehicle `spec`, in its start state (the start pose,
/// cruising at the leader's speed), or says why it cannot.
pub type MakeVehicle<'f> =
    dyn FnMut(&VehicleSpec, VehicleState) -> Result<Box<dyn Vehicle>, String> + 'f;

/// Makes the perception of a scenario's vehicle `spec` (its obstacle model, fed every ping),
/// or says why it cannot.
pub type MakePerception<'f> = dyn FnMut(&VehicleSpec) -> Result<Box<dyn Perception>, String> + 'f;

/// A run put together part by part ([`Simulation::builder`]): the pilots (required), and in
/// place of the scenario's own a vehicle model ([`SimulationBuilder::vehicles`]) and a
/// perception ([`SimulationBuilder::perception`]). Observers are handed to
/// [`Simulation::run`].
pub struct SimulationBuilder<'s, 'f> {
    scenario: &'s Scenario,
    pilots: Option<Vec<Box<dyn Pilot>>>,
    vehicles: Option<VehicleFactory<'f>>,
    perception: Option<Box<MakePerception<'f>>>,
}

impl<'s, 'f> SimulationBuilder<'s, 'f> {
    /// One pilot per vehicle, in id order (leader first).
    pub fn pilots(mut self, pilots: Vec<Box<dyn Pilot>>) -> Self {
        self.pilots = Some(pilots);
        self
    }

    /// A user's vehicle model in place of the scenario's (see [`Simulation::with_vehicles`]).
    pub fn vehicles<'g>(self, vehicles: VehicleFactory<'g>) -> SimulationBuilder<'s, 'g>
    where
        'f: 'g,
    {
        SimulationBuilder {
            scenario: self.scenario,
            pilots: self.pilots,
            vehicles: Some(vehicles),
            perception: self.perception,
        }
    }

    /// A user's perception in place of the method's [`HullMemory`]: `make` builds each
    /// vehicle's.
    pub fn perception<'g>(
        self,
        make: impl FnMut(&VehicleSpec) -> Result<Box<dyn Perception>, String> + 'g,
    ) -> SimulationBuilder<'s, 'g>
    where
        'f: 'g,
    {
        SimulationBuilder {
            scenario: self.scenario,
            pilots: self.pilots,
            vehicles: self.vehicles,
            perception: Some(Box::new(make)),
        }
    }

    /// The run, or why it cannot be set up.
    pub fn build(self) -> Result<Simulation<'s>, SimError> {
        let pilots = self.pilots.ok_or(SimError::NoPilots)?;
        match self.vehicles {
            Some(vehicles) => Simulation::custom(self.scenario, pilots, vehicles, self.perception),
            None => Simulation::bundled(self.scenario, pilots, self.perception),
        }
    }
}

/// A user's vehicle model for a run (see [`Simulation::with_vehicles`]): what makes each
/// vehicle, and the autopilot gains that steer the model.
pub struct VehicleFactory<'f> {
    /// Makes each vehicle.
    pub make: Box<MakeVehicle<'f>>,
    /// The speed and heading loops' gains for the model.
    pub gains: AutopilotGains,
}

struct Agent {
    pilot: Box<dyn Pilot>,
    autopilot: Autopilot,
    /// The vehicle's own estimate of the current, from its Doppler log's two modes.
    current_estimator: CurrentEstimator,
    memory: Box<dyn Perception>,
    scan: Scan,
    inbox: Vec<Message>,
    outbox: Vec<Message>,
    decision: Decision,
    decide_ns: u64,
    trapped_since_s: Option<f64>,
    /// The obstacles near the vehicle for the ground-truth checks, in broad-phase order, and the
    /// centre they were gathered around (see [`NearCache`]).
    near: NearCache,
    /// Whether, and how, it was lost (a scheduled fault).
    lost: Option<Loss>,
    /// Where it left the water, if it did (its samples stay there).
    left_at: Option<Pose>,
    /// The angle its rudder is stuck at, rad (a scheduled fault).
    rudder_stuck: Option<f64>,
    /// Its propeller has stopped (a scheduled fault).
    thrust_lost: bool,
    /// When it last broadcast as the group's leader, s.
    led_at_s: f64,
    /// Its navigation's error (see [`crate::navigation`]).
    navigation: NavigationError,
}

/// One run of a scenario with the given pilots.
pub struct Simulation<'s> {
    scenario: &'s Scenario,
    /// The sonars of the run, one per distinct configuration.
    sonars: Vec<Sonar>,
    /// Each vehicle's sonar, by index into `sonars`.
    sonar_of: Vec<usize>,
    /// The farthest any sonar reaches, m.
    sonar_reach: f64,
    agents: Vec<Agent>,
    fleet: Fleet,
    /// The autopilots' commands of the current step, by id.
    commands: Vec<ActuatorCommand>,
    comms: Comms,
    current: Current,
    /// The current's velocity over the latest dynamics step, world frame, m/s: the water the
    /// vehicles' states were reached in.
    current_velocity: DVec2,
    sonar_rng: ChaCha8Rng,
    comms_rng: ChaCha8Rng,
    current_rng: ChaCha8Rng,
    navigation_rng: ChaCha8Rng,
    samples: Vec<VehicleSample>,
    hulls_buf: Vec<VehicleHull>,
    positions_buf: Vec<DVec2>,
    /// Every vehicle's hull at the latest observed tick, by id.
    hulls: Vec<VehicleHull>,
    /// The hulls by grid cell, for the pings.
    hull_grid: HullGrid,
    /// The pairs of hulls near enough to touch ([`Simulation::find_close_pairs`]).
    close_pairs: Vec<(usize, usize)>,
    /// Scratch of the sweep that finds them.
    pair_order: Vec<(f64, usize)>,
    /// Every vehicle's nearest obstacle within sonar range plus a hull length from each of its
    /// [`probe_points`], at the latest observed tick, by id: the clearance in the samples and
    /// the obstacle contact check both read it.
    nearest: Vec<[Option<(usize, f64)>; 3]>,
    /// Every vehicle's probe points at the previous observed tick: contact is checked along
    /// the way from there (see [`swept_contact`]).
    probes_before: Vec<[DVec2; 3]>,
    /// The faults that strike for good (losses, actuators), by onset, and how many have struck.
    onsets: Vec<Fault>,
    struck: usize,
    /// The sonar and link blackouts.
    blackouts: Vec<Fault>,
    /// Per vehicle, whether its link is down at the current decision.
    link_down: Vec<bool>,
    /// The vehicle leading the group (see [`Tick::leader`]).
    leader: usize,
    /// Scratch for a lost vehicle's undelivered messages.
    discarded: Vec<Message>,
    step: u64,
    max_steps: u64,
    hull_length: f64,
    hull_radius: f64,
    outcome: Option<Outcome>,
}

fn seeded(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

impl<'s> Simulation<'s> {
    /// Sets up a run of the scenario's vehicle model and perception: one pilot per vehicle, in
    /// id order (leader first). [`Simulation::builder`] puts other parts in.
    pub fn new(scenario: &'s Scenario, pilots: Vec<Box<dyn Pilot>>) -> Result<Self, SimError> {
        Self::builder(scenario).pilots(pilots).build()
    }

    /// A run of `scenario` to put together: its pilots, and optionally a user's vehicle model
    /// and perception in place of the scenario's.
    pub fn builder(scenario: &'s Scenario) -> SimulationBuilder<'s, 'static> {
        SimulationBuilder {
            scenario,
            pilots: None,
            vehicles: None,
            perception: None,
        }
    }

    /// The scenario's own vehicle model.
    fn bundled(
        scenario: &'s Scenario,
        pilots: Vec<Box<dyn Pilot>>,
        perception: Option<Box<MakePerception<'_>>>,
    ) -> Result<Self, SimError> {
        Self::check_pilots(scenario, &pilots)?;
        let speed = scenario.behavior.leader_speed;
        let starts = scenario
            .vehicles
            .iter()
            .map(|spec| VehicleState::cruising(spec.start, speed));
        let (fleet, gains) = match scenario.model {
            VehicleModel::Remus100(params) => (
                Fleet::Remus100(
                    starts
                        .map(|s| Fossen3Dof::new(params, s))
                        .collect::<Result<_, _>>()?,
                ),
                AutopilotGains::remus100(),
            ),
            VehicleModel::Kinematic(params) => (
                Fleet::Kinematic(
                    starts
                        .map(|s| Kinematic::new(params, s))
                        .collect::<Result<_, _>>()?,
                ),
                AutopilotGains::kinematic(),
            ),
        };
        Self::with_fleet(
            scenario,
            pilots,
            fleet,
            gains,
            scenario.model.hull(),
            perception,
        )
    }

    /// Sets up a run of a user's vehicle model instead of the scenario's: `vehicles` makes one
    /// per vehicle of the scenario, at its start. Every vehicle must have the same hull (the
    /// contact checks and the sonar use one).
    pub fn with_vehicles(
        scenario: &'s Scenario,
        pilots: Vec<Box<dyn Pilot>>,
        vehicles: VehicleFactory<'_>,
    ) -> Result<Self, SimError> {
        Self::builder(scenario)
            .pilots(pilots)
            .vehicles(vehicles)
            .build()
    }

    fn custom(
        scenario: &'s Scenario,
        pilots: Vec<Box<dyn Pilot>>,
        mut vehicles: VehicleFactory<'_>,
        perception: Option<Box<MakePerception<'_>>>,
    ) -> Result<Self, SimError> {
        Self::check_pilots(scenario, &pilots)?;
        let speed = scenario.behavior.leader_speed;
        let mut fleet: Vec<Box<dyn Vehicle>> = Vec::with_capacity(scenario.vehicles.len());
        for spec in &scenario.vehicles {
            let vehicle = (vehicles.make)(spec, VehicleState::cruising(spec.start, speed))
                .map_err(|reason| SimError::Vehicle {
                    vehicle: spec.id,
                    reason,
                })?;
            fleet.push(vehicle);
        }
        let hull = fleet.first().map_or(scenario.model.hull(), |v| v.hull());
        if let Some((id, other)) =
            fleet.iter().map(|v| v.hull()).enumerate().find(|(_, h)| {
                *h != hull || !(h.length > 0.0 && h.beam > 0.0 && h.beam <= h.length)
            })
        {
            return Err(SimError::Vehicle {
                vehicle: id,
                reason: format!(
                    "its hull ({} m x {} m) must be finite and positive, no wider than long, and                      the same as vehicle 0's ({} m x {} m)",
                    other.length, other.beam, hull.length, hull.beam
                ),
            });
        }
        Self::with_fleet(
            scenario,
            pilots,
            Fleet::Any(fleet),
            vehicles.gains,
            hull,
            perception,
        )
    }

    fn check_pilots(scenario: &Scenario, pilots: &[Box<dyn Pilot>]) -> Result<(), SimError> {
        if pilots.len() != scenario.vehicles.len() {
            return Err(SimError::PilotCount {
                pilots: pilots.len(),
                vehicles: scenario.vehicles.len(),
            });
        }
        Ok(())
    }

    fn with_fleet(
        scenario: &'s Scenario,
        pilots: Vec<Box<dyn Pilot>>,
        fleet: Fleet,
        gains: AutopilotGains,
        hull: shoal_vehicle::Hull,
        mut perception: Option<Box<MakePerception<'_>>>,
    ) -> Result<Self, SimError> {
        let speed = scenario.behavior.leader_speed;
        let mut agents = Vec::with_capacity(pilots.len());
        for (spec, pilot) in scenario.vehicles.iter().zip(pilots) {
            agents.push(Agent {
                pilot,
                autopilot: Autopilot::new(gains)?,
                current_estimator: CurrentEstimator::default(),
                memory: match perception.as_mut() {
                    Some(make) => make(spec).map_err(|reason| SimError::Perception {
                        vehicle: spec.id,
                        reason,
                    })?,
                    None => Box::new(HullMemory::new(scenario.perception)?),
                },
                scan: Scan::default(),
                inbox: Vec::new(),
                outbox: Vec::new(),
                decision: Decision {
                    command: Command {
                        speed,
                        heading: spec.start.heading,
                    },
                    behavior: BehaviorKind::MoveToGoal,
                    status: PilotStatus::Underway,
                    formation: None,
                },
                decide_ns: 0,
                trapped_since_s: None,
                near: NearCache::default(),
                lost: None,
                left_at: None,
                rudder_stuck: None,
                thrust_lost: false,
                led_at_s: f64::NEG_INFINITY,
                navigation: NavigationError::default(),
            });
        }
        let dt = scenario.dt.seconds();
        let mut configs: Vec<shoal_geom::SonarConfig> = Vec::new();
        let mut sonar_of = Vec::with_capacity(scenario.vehicles.len());
        for spec in &scenario.vehicles {
            let index = configs
                .iter()
                .position(|c| *c == spec.sonar)
                .unwrap_or_else(|| {
                    configs.push(spec.sonar);
                    configs.len() - 1
                });
            sonar_of.push(index);
        }
        let sonars = configs
            .into_iter()
            .map(Sonar::new)
            .collect::<Result<Vec<_>, _>>()?;
        let sonar_reach = sonars.iter().map(Sonar::max_range).fold(0.0, f64::max);
        let (mut onsets, blackouts): (Vec<Fault>, Vec<Fault>) =
            scenario.faults.iter().partition(|f| f.end_s().is_none());
        onsets.sort_by(|a, b| a.start_s().total_cmp(&b.start_s()));
        Ok(Self {
            onsets,
            struck: 0,
            blackouts,
            link_down: vec![false; agents.len()],
            leader: scenario.leader().id,
            discarded: Vec::new(),
            sonars,
            sonar_of,
            sonar_reach,
            comms: Comms::new(
                scenario.comms,
                scenario.vehicles.iter().map(|v| v.modem).collect(),
            ),
            commands: Vec::with_capacity(agents.len()),
            fleet,
            current: scenario.current,
            current_velocity: scenario.current.velocity(),
            sonar_rng: seeded(scenario.seed, 1),
            comms_rng: seeded(scenario.seed, 2),
            current_rng: seeded(scenario.seed, 3),
            navigation_rng: seeded(scenario.seed, 4),
            samples: Vec::with_capacity(agents.len()),
            hulls_buf: Vec::with_capacity(agents.len()),
            positions_buf: Vec::with_capacity(agents.len()),
            hulls: Vec::with_capacity(agents.len()),
            hull_grid: HullGrid::default(),
            close_pairs: Vec::new(),
            pair_order: Vec::with_capacity(agents.len()),
            nearest: Vec::with_capacity(agents.len()),
            probes_before: Vec::with_capacity(agents.len()),
            step: 0,
            max_steps: (scenario.duration_s / dt).ceil() as u64,
            hull_length: hull.length,
            hull_radius: hull.radius(),
            outcome: None,
            agents,
            scenario,
        })
    }

    /// Simulation time now, s.
    pub fn time_s(&self) -> f64 {
        self.step as f64 * self.scenario.dt.seconds()
    }

    /// Runs to the end, telling `observer` every tick.
    pub fn run(&mut self, observer: &mut dyn Observer) -> Outcome {
        loop {
            if let Some(outcome) = self.advance(observer) {
                observer.on_finish(&outcome);
                return outcome;
            }
        }
    }

    /// One dynamics step (with the sensing and decisions due at its start). Returns the outcome
    /// when the run has ended.
    pub fn advance(&mut self, observer: &mut dyn Observer) -> Option<Outcome> {
        if let Some(outcome) = self.outcome {
            return Some(outcome);
        }
        let s = self.scenario;
        let t = self.time_s();
        self.strike(t);
        let sense = self.step.is_multiple_of(s.steps_per_ping as u64);
        let decide = self.step.is_multiple_of(s.steps_per_decision as u64);
        if sense {
            self.sense(t);
        }
        if decide {
            self.decide(t);
            self.show_decisions(observer, t);
        }
        if self.step == 0 {
            self.observe(observer, t, true, decide);
        }
        let dt = s.dt;
        // The water each vehicle's state was reached in is what its log's water track measured
        // the state against.
        let water_in_world = self.current_velocity;
        self.current.step(&mut self.current_rng, dt);
        let current = self.current.velocity();
        self.current_velocity = current;
        self.commands.clear();
        for (i, agent) in self.agents.iter_mut().enumerate() {
            if agent.lost.is_some() {
                self.commands.push(ActuatorCommand::new(0.0, 0.0));
                continue;
            }
            let vehicle = self.fleet.get(i);
            let state = vehicle.state();
            let heading = vehicle.heading_vector();
            let reading = DvlReading::perfect(state, heading, water_in_world);
            let drift = agent.current_estimator.update(heading, &reading, dt);
            // The pilot's heading is in the frame its navigation believes; the autopilot steers
            // by the same compass, so it is off by the same error.
            let mut command = agent.autopilot.update_course(
                agent.decision.command.speed,
                agent.decision.command.heading - agent.navigation.heading_error(),
                state,
                &drift,
                dt,
            );
            if let Some(angle) = agent.rudder_stuck {
                command.rudder = angle;
            }
            if agent.thrust_lost {
                command.throttle = 0.0;
            }
            self.commands.push(command);
        }
        self.fleet.step_all(&self.commands, current, dt);
        self.step += 1;
        let t = self.time_s();
        self.observe(
            observer,
            t,
            self.step.is_multiple_of(s.steps_per_record as u64),
            decide,
        );
        self.find_close_pairs();
        self.outcome = self.check_outcome(t);
        self.outcome
    }

    /// Applies the losses and actuator faults due by `t`.
    fn strike(&mut self, t: f64) {
        while let Some(fault) = self.onsets.get(self.struck).filter(|f| f.start_s() <= t) {
            let id = fault.vehicle().unwrap_or(usize::MAX);
            let pose = (id < self.agents.len()).then(|| self.fleet.get(id).pose());
            let agent = self.agents.get_mut(id);
            match (*fault, agent) {
                (Fault::VehicleLost { how, .. }, Some(agent)) if agent.lost.is_none() => {
                    agent.lost = Some(how);
                    if how == Loss::Disappears {
                        agent.left_at = pose;
                    }
                    agent.trapped_since_s = None;
                }
                (Fault::RudderStuck { angle, .. }, Some(agent)) => agent.rudder_stuck = Some(angle),
                (Fault::ThrustLost { .. }, Some(agent)) => agent.thrust_lost = true,
                _ => {}
            }
            self.struck += 1;
        }
    }

    /// Whether a blackout of the kind `sonar` (else the link) strikes `vehicle` at `t`.
    fn blacked_out(&self, sonar: bool, vehicle: usize, t: f64) -> bool {
        self.blackouts
            .iter()
            .any(|f| matches!(f, Fault::SonarBlackout { .. }) == sonar && f.strikes(vehicle, t))
    }

    /// Whether vehicle `i` has left the water (lost, and gone): nothing senses or touches it.
    fn gone(&self, i: usize) -> bool {
        self.agents[i].lost == Some(Loss::Disappears)
    }

    fn sense(&mut self, t: f64) {
        self.hulls.clear();
        self.hulls.extend((0..self.agents.len()).map(|i| {
            let vehicle = self.fleet.get(i);
            VehicleHull::facing(
                vehicle.pose().position,
                vehicle.heading_vector(),
                self.hull_length,
                self.hull_radius,
            )
        }));
        let agents = &self.agents;
        self.hull_grid.rebuild(&self.hulls, self.sonar_reach, |i| {
            agents[i].lost == Some(Loss::Disappears)
        });
        for i in 0..self.agents.len() {
            if self.agents[i].lost.is_some() {
                continue;
            }
            let blind = self.blacked_out(true, i, t);
            let pose = self.fleet.get(i).pose();
            // Only the hulls the ping can reach: the same scan as past every other one.
            self.hull_grid
                .near_into(&self.hulls, pose.position, i, &mut self.hulls_buf);
            let agent = &mut self.agents[i];
            self.sonars[self.sonar_of[i]].scan_into(
                &self.scenario.world,
                &self.hulls_buf,
                &pose,
                &mut self.sonar_rng,
                &mut agent.scan,
            );
            let navigation = &self.scenario.vehicles[i].navigation;
            if !navigation.is_perfect() {
                let believed =
                    agent
                        .navigation
                        .believed(navigation, t, &pose, &mut self.navigation_rng);
                agent.scan.reframe(&believed);
            }
            if blind {
                // Nothing comes back; what the vehicle remembers stays as it was.
                agent.scan.blank();
                continue;
            }
            let known = agent.pilot.known_vehicles();
            agent
                .memory
                .update(t, &agent.scan, known, shoal_behavior::VEHICLE_MASK_RADIUS);
        }
    }

    fn decide(&mut self, t: f64) {
        self.positions_buf.clear();
        self.positions_buf
            .extend((0..self.agents.len()).map(|i| self.fleet.get(i).pose().position));
        for id in 0..self.agents.len() {
            self.link_down[id] = self.agents[id].lost.is_some() || self.blacked_out(false, id, t);
        }
        for id in 0..self.agents.len() {
            let agent = &mut self.agents[id];
            if agent.lost.is_some() {
                // Its messages still arrive, and are dropped unread.
                self.comms.deliver(t, id, &mut self.discarded);
                continue;
            }
            self.comms.deliver(t, id, &mut agent.inbox);
            let state = *self.fleet.get(id).state();
            let pose = agent.navigation.believed(
                &self.scenario.vehicles[id].navigation,
                t,
                &state.pose,
                &mut self.navigation_rng,
            );
            let observation = Observation {
                time_s: t,
                pose,
                speed: state.nu.u,
                course: shoal_geom::wrap_angle(pose.heading + agent.autopilot.crab_angle()),
                current: agent.current_estimator.estimate().current_in_world,
                scan: &agent.scan,
                hulls: agent.memory.hulls(),
                inbox: &agent.inbox,
            };
            let started = std::time::Instant::now();
            agent.decision = agent.pilot.decide(&observation, &mut agent.outbox);
            agent.decide_ns = started.elapsed().as_nanos() as u64;
            if matches!(
                agent.outbox.last(),
                Some(Message {
                    body: shoal_behavior::MessageBody::Leader(_),
                    ..
                })
            ) && !self.link_down[id]
            {
                // A broadcast into a dead link leads nobody.
                agent.led_at_s = t;
            }
            self.comms.send(
                t,
                &mut agent.outbox,
                &self.positions_buf,
                &self.link_down,
                &mut self.comms_rng,
            );
            let blocked = matches!(
                agent.decision.status,
                PilotStatus::NoAdmissibleHeading | PilotStatus::Stuck(_)
            );
            agent.trapped_since_s = if blocked {
                agent.trapped_since_s.or(Some(t))
            } else {
                None
            };
        }
        // A broadcast every link period at most (the sender's modem's): one missed decision is
        // no change of leader.
        let slack = self.scenario.dt.seconds() * 0.5
            + self.scenario.steps_per_decision as f64 * self.scenario.dt.seconds();
        let vehicles = &self.scenario.vehicles;
        if let Some(leader) = self
            .agents
            .iter()
            .zip(vehicles)
            .position(|(a, v)| a.lost.is_none() && a.led_at_s >= t - v.modem.period_s - slack)
        {
            self.leader = leader;
        }
    }

    /// Shows `observer` what each vehicle still in the run knew and chose at time `t`.
    fn show_decisions(&self, observer: &mut dyn Observer, t: f64) {
        for (id, agent) in self.agents.iter().enumerate() {
            if agent.lost.is_some() {
                continue;
            }
            observer.on_decision(&DecisionDetail {
                vehicle: id,
                time_s: t,
                scan: &agent.scan,
                hulls: agent.memory.hulls(),
                sector_terms: agent.pilot.sector_terms(),
                decision: &agent.decision,
            });
        }
    }

    fn observe(
        &mut self,
        observer: &mut dyn Observer,
        t: f64,
        on_record_rate: bool,
        decided: bool,
    ) {
        self.samples.clear();
        self.hulls.clear();
        self.nearest.clear();
        for (i, (spec, agent)) in self
            .scenario
            .vehicles
            .iter()
            .zip(&mut self.agents)
            .enumerate()
        {
            let vehicle = self.fleet.get(i);
            let state = *vehicle.state();
            let hull = VehicleHull::facing(
                state.pose.position,
                vehicle.heading_vector(),
                self.hull_length,
                self.hull_radius,
            );
            let probes = probe_points(&hull);
            // The clearance is reported up to the vehicle's own sonar range.
            let range = spec.sonar.max_range;
            let reach = range + self.hull_length;
            let mut nearest =
                agent
                    .near
                    .nearest_each(&self.scenario.world, &probes, reach, self.hull_length);
            if let Some(before) = self.probes_before.get(i)
                && let Some(contact) =
                    swept_contact(&self.scenario.world, before, &probes, self.hull_radius)
            {
                nearest = contact;
            }
            if let Some(before) = self.probes_before.get_mut(i) {
                *before = probes;
            } else {
                self.probes_before.push(probes);
            }
            let clearance = nearest
                .iter()
                .flatten()
                .map(|&(_, d)| d)
                .fold(reach, f64::min)
                - self.hull_radius;
            self.hulls.push(hull);
            self.nearest.push(nearest);
            let (pose, nu) = match agent.left_at {
                Some(pose) => (pose, BodyVelocity::default()),
                None => (state.pose, state.nu),
            };
            self.samples.push(VehicleSample {
                id: spec.id,
                role: spec.role,
                pose,
                nu,
                behavior: agent.decision.behavior,
                status: agent.decision.status,
                formation: agent.decision.formation,
                setpoint: agent.decision.command,
                clearance_m: clearance.min(range),
                decide_ns: agent.decide_ns,
                lost: agent.lost.is_some(),
                gone: agent.left_at.is_some(),
            });
        }
        observer.on_tick(&Tick {
            step: self.step,
            time_s: t,
            on_record_rate,
            decided,
            vehicles: &self.samples,
            leader: self.leader,
        });
    }

    /// The pairs of hulls near enough to touch: two whose centres are farther apart than a
    /// hull's length (both half centre lines and both radii) plus a centimetre for rounding
    /// cannot, so the exact segment distance is only computed for pairs nearer than that.
    fn find_close_pairs(&mut self) {
        let half = (0.5 * self.hull_length - self.hull_radius).max(0.0);
        let contact_reach = 2.0 * (half + self.hull_radius) + 0.01;
        pairs_within(
            &self.hulls,
            contact_reach,
            &mut self.pair_order,
            &mut self.close_pairs,
        );
    }

    /// Ground-truth contact, trapped vehicles, arrival and timeout, from the hulls and nearest
    /// obstacles that [`Simulation::observe`] just found for the current poses. An obstacle is
    /// touched when it lies within the hull radius of a probe point: the nearest one within the
    /// larger reach is then also the nearest within the radius.
    fn check_outcome(&self, t: f64) -> Option<Outcome> {
        for (i, sample) in self.samples.iter().enumerate() {
            if let Some((quantity, value)) = diverged(sample) {
                return Some(Outcome::NumericalFailure {
                    time_s: t,
                    vehicle: i,
                    quantity,
                    value,
                });
            }
        }
        let close = &self.close_pairs;
        for (i, (hull, nearest)) in self.hulls.iter().zip(&self.nearest).enumerate() {
            if self.gone(i) {
                continue;
            }
            // A lost vehicle that drifts onto a wall is a wreck, not the group's collision.
            let adrift = self.agents[i].lost.is_some();
            for &(id, d) in nearest.iter().flatten().filter(|_| !adrift) {
                if d <= self.hull_radius {
                    return Some(Outcome::Collision {
                        time_s: t,
                        vehicle: i,
                        with: Contact::Obstacle(id),
                    });
                }
            }
            // The pairs (i, j > i) nearer than the reach, in that order (what comparing every
            // pair in turn would test).
            let from = close.partition_point(|&(a, _)| a < i);
            for &(_, j) in close[from..].iter().take_while(|&&(a, _)| a == i) {
                if self.gone(j) {
                    continue;
                }
                let h2 = &self.hulls[j];
                if segment_distance(hull.stern, hull.bow, h2.stern, h2.bow)
                    <= 2.0 * self.hull_radius
                {
                    return Some(Outcome::Collision {
                        time_s: t,
                        vehicle: i,
                        with: Contact::Vehicle(j),
                    });
                }
            }
        }
        for (i, agent) in self.agents.iter().enumerate() {
            if agent.lost.is_some() {
                continue;
            }
            if let PilotStatus::Failed(failure) = agent.decision.status {
                return Some(Outcome::Failed {
                    time_s: t,
                    vehicle: i,
                    failure,
                });
            }
        }
        let trapped_after = self.scenario.trapped_after_s;
        for (i, agent) in self.agents.iter().enumerate() {
            if let Some(since) = agent.trapped_since_s
                && t - since >= trapped_after
            {
                return Some(match agent.decision.status {
                    PilotStatus::Stuck(reason) => Outcome::Stuck {
                        time_s: t,
                        vehicle: i,
                        reason,
                    },
                    _ => Outcome::NoAdmissibleHeading {
                        time_s: t,
                        vehicle: i,
                    },
                });
            }
        }
        let mut remaining = self.agents.iter().filter(|a| a.lost.is_none()).peekable();
        if remaining.peek().is_none() {
            return Some(Outcome::AllLost { time_s: t });
        }
        if remaining.all(|a| a.decision.status == PilotStatus::Arrived) {
            return Some(Outcome::Reached { time_s: t });
        }
        if self.step >= self.max_steps {
            return Some(Outcome::Timeout { time_s: t });
        }
        None
    }

    /// Messages offered to the link and how many of them were lost.
    pub fn comms_counts(&self) -> (u64, u64) {
        (self.comms.sent(), self.comms.lost())
    }
}

/// Where a hull's ground-truth clearance and contact are checked: stern, middle, bow.
fn probe_points(hull: &VehicleHull) -> [DVec2; 3] {
    [hull.stern, (hull.stern + hull.bow) * 0.5, hull.bow]
}

/// The longest step, in hull radii, checked along its way (see [`swept_contact`]).
const MAX_SWEPT_RADII: f64 = 1000.0;

/// Contact on the way from one tick's probe points to the next: a hull that moves farther
/// than its width in a step could otherwise pass through a thin wall between two checks. The
/// probe points are taken at steps of at most the width (twice the radius) along the straight
/// way between (a wall the way crosses then lies within the radius of one of them), and the
/// first that touches an obstacle is returned as the tick's nearest obstacles. Steps of a
/// normal run (2.5 m/s at 20 Hz: 12.5 cm) are shorter than the width and cost nothing.
fn swept_contact(
    world: &World,
    before: &[DVec2; 3],
    after: &[DVec2; 3],
    radius: f64,
) -> Option<[Option<(usize, f64)>; 3]> {
    let moved = before
        .iter()
        .zip(after)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    // A jump of more than a thousand radii is no motion but a diverged state, which the
    // outcome check names next.
    let width = 2.0 * radius;
    if moved.is_nan() || moved <= width || moved > MAX_SWEPT_RADII * radius {
        return None;
    }
    let n = (moved / width).ceil() as usize;
    (1..n).find_map(|k| {
        let f = k as f64 / n as f64;
        let touched: [Option<(usize, f64)>; 3] =
            std::array::from_fn(|j| world.nearest(before[j].lerp(after[j], f), radius));
        touched.iter().any(Option::is_some).then_some(touched)
    })
}

/// The obstacles within a margin of a vehicle's ground-truth query box, gathered once and reused
/// while the vehicle stays within the margin of where they were gathered: one broad-phase query
/// every few seconds instead of one per dynamics step.
#[derive(Debug, Clone, Default)]
struct NearCache {
    ids: Vec<usize>,
    center: Option<DVec2>,
}

/// How far a vehicle moves (along either axis) before its near obstacles are gathered again, m.
const NEAR_MARGIN: f64 = 20.0;

impl NearCache {
    /// For each point, the nearest obstacle within `max_distance`, `(id, distance)`: the answer
    /// of [`World::nearest`] for each, ties included. The points lie within `hull_length` of
    /// each other. The broad phase visits candidates in the same order whatever the query box,
    /// so the cached ones, taken from a larger box, come in the order the smaller box's query
    /// would give them.
    fn nearest_each(
        &mut self,
        world: &World,
        points: &[DVec2; 3],
        max_distance: f64,
        hull_length: f64,
    ) -> [Option<(usize, f64)>; 3] {
        let lo = points[0].min(points[1]).min(points[2]);
        let hi = points[0].max(points[1]).max(points[2]);
        let center = (lo + hi) * 0.5;
        let stale = self.center.is_none_or(|c| {
            let moved = (center - c).abs();
            !(moved.x <= NEAR_MARGIN && moved.y <= NEAR_MARGIN)
        });
        if stale {
            // A square holding every point's own query square (half-side `max_distance`), for
            // any heading, with the margin and a hair to spare for rounding: extra candidates
            // are farther than `max_distance` and filtered out.
            let half = max_distance + 0.5 * hull_length + NEAR_MARGIN + 1e-6;
            self.ids.clear();
            world.for_each_near(center, half, |id, _| self.ids.push(id));
            self.center = Some(center);
        }
        let mut best = [None; 3];
        for &id in &self.ids {
            let distances = world.obstacles()[id].distances_to_points(points);
            for (&d, b) in distances.iter().zip(&mut best) {
                if d <= max_distance && b.is_none_or(|(_, bd): (usize, f64)| d < bd) {
                    *b = Some((id, d));
                }
            }
        }
        best
    }
}

/// Minimum distance between segments ab and cd.
fn segment_distance(a: DVec2, b: DVec2, c: DVec2, d: DVec2) -> f64 {
    let point_segment = shoal_geom::point_segment_distance;
    let cross = |o: DVec2, p: DVec2, q: DVec2| (p - o).perp_dot(q - o);
    let (d1, d2, d3, d4) = (
        cross(c, d, a),
        cross(c, d, b),
        cross(a, b, c),
        cross(a, b, d),
    );
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return 0.0;
    }
    point_segment(a, c, d)
        .min(point_segment(b, c, d))
        .min(point_segment(c, a, b))
        .min(point_segment(d, a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use shoal_geom::Obstacle;

    /// A hull beside a 5 cm wall, carried 0.5 m across it in one step (sideways, as a strong
    /// current does): the probe points before and after both keep clear of the wall, the way
    /// between them does not.
    #[test]
    fn a_step_across_a_thin_wall_is_a_contact() {
        let world = World::new(vec![
            Obstacle::rect(DVec2::new(0.0, 30.0), DVec2::new(200.0, 0.025), 0.0).unwrap(),
        ]);
        let radius = 0.095;
        let probes = |y: f64| [-0.8, 0.0, 0.8].map(|x| DVec2::new(x, y));
        let (before, after) = (probes(29.75), probes(30.25));
        for p in before.iter().chain(&after) {
            assert!(world.nearest(*p, radius).is_none(), "{p:?} touches already");
        }
        let contact = swept_contact(&world, &before, &after, radius).expect("a contact");
        assert!(
            contact
                .iter()
                .flatten()
                .all(|&(id, d)| id == 0 && d <= radius)
        );
        // Along the wall, or a step shorter than the width: nothing to find, nothing checked.
        assert_eq!(
            swept_contact(&world, &probes(29.0), &probes(29.5), radius),
            None
        );
        assert_eq!(
            swept_contact(&world, &probes(29.75), &probes(29.8), radius),
            None
        );
        // A diverged state's jump is left to the numerical check.
        assert_eq!(
            swept_contact(&world, &probes(0.0), &probes(1e6), radius),
            None
        );
    }

    #[test]
    fn a_state_beyond_any_vehicle_is_diverged() {
        let sample = |u: f64, x: f64| VehicleSample {
            id: 0,
            role: Role::Leader,
            pose: Pose::new(DVec2::new(x, 0.0), 0.0),
            nu: BodyVelocity { u, v: 0.0, r: 0.0 },
            behavior: BehaviorKind::MoveToGoal,
            status: PilotStatus::Underway,
            formation: None,
            setpoint: Command {
                speed: 1.0,
                heading: 0.0,
            },
            clearance_m: 10.0,
            decide_ns: 0,
            lost: false,
            gone: false,
        };
        assert_eq!(diverged(&sample(1.5, 100.0)), None);
        assert_eq!(diverged(&sample(f64::NAN, 100.0)).map(|d| d.0), Some("u"));
        assert_eq!(diverged(&sample(1e3, 100.0)).map(|d| d.0), Some("u"));
        assert_eq!(
            diverged(&sample(1.5, f64::INFINITY)).map(|d| d.0),
            Some("x")
        );
        assert_eq!(diverged(&sample(1.5, 1e110)).map(|d| d.0), Some("x"));
    }
}
