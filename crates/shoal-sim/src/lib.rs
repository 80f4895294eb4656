//! shoal-sim: scenario files (RON, parsed then validated), the deterministic tick loop with its
//! comms model and ground-truth checks, the recorder and the paper's metrics. It knows the
//! [`shoal_behavior::Pilot`] seam, never a concrete baseline: whoever builds a run hands it the
//! pilots. It may read files and the clock (it is the harness); nothing below it does.

pub mod algorithm;
pub mod comms;
pub mod decisions;
pub mod metrics;
pub mod navigation;
mod nearby;
pub mod record;
// Nothing read from a user's files may panic: a failure is an error that says where.
#[cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]
pub mod scenario;
pub mod sim;

pub use shoal_behavior;
pub use shoal_geom;
pub use shoal_vehicle;

pub use algorithm::{Algorithms, Built};
pub use decisions::{DecisionDetail, DecisionLog, DecisionSample, PlanSample};
pub use metrics::{Metrics, Provenance, SwitchRecord, VehicleMetrics};
pub use record::{FormationSwitch, Frame, Recorder, Recording, VehicleTrack};
pub use scenario::{
    Override, OverrideError, Role, Scenario, ScenarioError, VehicleModel, VehicleSpec,
};
pub use sim::{
    Contact, MakePerception, MakeVehicle, Observer, Outcome, SimError, Simulation,
    SimulationBuilder, Tick, VehicleFactory, VehicleSample,
};

use shoal_behavior::planner::{LocalPlanner, SectorPlanner};
use shoal_behavior::{
    BehaviorError, FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup, Pilot,
};

/// The proposed method's pilots for a scenario: the leader, then one follower per slot, each
/// with the paper's sector planner; each follower briefed to take the lead if the leader is lost.
pub fn proposed_pilots(scenario: &Scenario) -> Result<Vec<Box<dyn Pilot>>, BehaviorError> {
    let planner = SectorPlanner::new(scenario.behavior.planner)?;
    proposed_pilots_with(scenario, || planner.clone())
}

/// [`proposed_pilots`] with another local planner: `planner` makes one for each vehicle (it is
/// handed the sector ranges of `scenario.behavior.planner`'s fan, see
/// [`LeaderPilot::with_planner`]).
pub fn proposed_pilots_with<P: LocalPlanner + 'static>(
    scenario: &Scenario,
    mut planner: impl FnMut() -> P,
) -> Result<Vec<Box<dyn Pilot>>, BehaviorError> {
    let mut pilots: Vec<Box<dyn Pilot>> = Vec::with_capacity(scenario.vehicles.len());
    for spec in &scenario.vehicles {
        match spec.slot {
            None => pilots.push(Box::new(LeaderPilot::with_planner(
                LeaderSetup {
                    id: spec.id,
                    goal: scenario.goal,
                    original: scenario.formation.clone(),
                    narrow: scenario.narrow.clone(),
                },
                scenario.behavior,
                planner(),
            )?)),
            Some(slot) => {
                // Briefed like the leader, so that it can take the lead if the leader is lost.
                let successor = LeaderPilot::with_planner(
                    LeaderSetup {
                        id: spec.id,
                        goal: scenario.goal,
                        original: scenario.formation.clone(),
                        narrow: scenario.narrow.clone(),
                    },
                    scenario.behavior,
                    planner(),
                )?;
                pilots.push(Box::new(
                    FollowerPilot::with_planner(
                        FollowerSetup {
                            id: spec.id,
                            leader: scenario.leader().id,
                            slot,
                        },
                        scenario.behavior,
                        planner(),
                    )?
                    .with_mission_goal(scenario.goal)
                    .with_successor(successor),
                ))
            }
        }
    }
    Ok(pilots)
}

/// Runs `scenario` with `pilots` to the end and returns its recording.
pub fn run(scenario: &Scenario, pilots: Vec<Box<dyn Pilot>>) -> Result<Recording, SimError> {
    let mut sim = Simulation::new(scenario, pilots)?;
    let mut recorder = Recorder::new(scenario);
    sim.run(&mut recorder);
    Ok(recorder.into_recording())
}

/// [`run`], keeping also what each vehicle knew and chose at the recording rate (for a replay
/// that shows it).
pub fn run_with_decisions(
    scenario: &Scenario,
    pilots: Vec<Box<dyn Pilot>>,
) -> Result<(Recording, DecisionLog), SimError> {
    struct Both<'r, 's> {
        recorder: Recorder<'s>,
        decisions: &'r mut DecisionLog,
    }
    impl Observer for Both<'_, '_> {
        fn on_tick(&mut self, tick: &Tick<'_>) {
            self.recorder.on_tick(tick);
        }
        fn on_decision(&mut self, decision: &DecisionDetail<'_>) {
            self.decisions.note(decision);
        }
        fn on_finish(&mut self, outcome: &Outcome) {
            self.recorder.on_finish(outcome);
        }
    }
    let mut sim = Simulation::new(scenario, pilots)?;
    let mut decisions = DecisionLog::at_record_rate(scenario);
    let mut both = Both {
        recorder: Recorder::new(scenario),
        decisions: &mut decisions,
    };
    sim.run(&mut both);
    Ok((both.recorder.into_recording(), decisions))
}
