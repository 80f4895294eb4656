//! The checks one fuzzed input must pass, shared by the stable harness (`fuzz.rs`, proptest)
//! and the coverage-guided target (`fuzz/fuzz_targets/scenario.rs`, which includes this file by
//! path). Every failure is a panic, so both harnesses report it the same way.
//!
//! For any text: parsing either refuses it with a located, non-empty error, or gives a
//! `RawScenario` whose canonical text parses back to the same canonical text. Validation either
//! refuses it with an error naming a field, a value and a reason, or gives a `Scenario` whose
//! canonical text parses and validates to the same scenario (compared through its `Debug` form,
//! which shows every field, the generated world's obstacles included). A validated scenario
//! then runs for a short stretch of simulated time (at most `sim_s`) with the proposed method's
//! pilots and ends with an outcome no later than its duration, with metrics made from it.
//! [`check_text_timed`] also says how long the stages took, for the harnesses' time limits.

use shoal_sim::scenario::overrides::canonical_ron;
use shoal_sim::{Metrics, Recorder, Scenario, ScenarioError, Simulation, proposed_pilots};

/// The name inputs are given in errors.
pub(crate) const ORIGIN: &str = "fuzz.ron";

/// The simulated time a validated input is run for, s (shorter if its `duration_s` is).
pub(crate) const SIM_S: f64 = 2.0;

/// How long an input's stages took: parsing and validation (what `shoal validate` does; the
/// round trip's second pass is not counted), and the short run, with the vehicle-pings it took
/// (each vehicle's sensing, perception and decision at each ping): the work of a run grows with
/// the vehicles and the beams a scenario may legitimately ask for, so its time is judged per
/// vehicle-ping.
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct Timing {
    /// Parsing and validation.
    pub(crate) checks: std::time::Duration,
    /// The short run.
    pub(crate) run: std::time::Duration,
    /// Vehicles times pings of the short run (0 without a run).
    pub(crate) vehicle_pings: u64,
}

impl Timing {
    /// The short run's time per vehicle-ping.
    pub(crate) fn per_vehicle_ping(&self) -> std::time::Duration {
        self.run / u32::try_from(self.vehicle_pings.max(1)).unwrap_or(u32::MAX)
    }
}

/// Where an input got to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    /// Refused by the parser.
    ParseError,
    /// Parsed, refused by validation.
    Invalid,
    /// Validated and ran: the outcome's name.
    Ran(&'static str),
}

/// Checks that `e` is a usable message: it names the input and says where (a line and column
/// for the parser) or which field, with which value, and why.
pub(crate) fn check_error(e: &ScenarioError) {
    let message = e.to_string();
    assert!(
        message.starts_with(ORIGIN),
        "an error does not name the input: {message}"
    );
    match e {
        ScenarioError::Parse {
            line,
            column,
            message: what,
            ..
        } => {
            assert!(*line >= 1 && *column >= 1, "unlocated: {message}");
            assert!(!what.trim().is_empty(), "empty parse message: {message}");
        }
        ScenarioError::Invalid {
            field,
            value,
            reason,
            ..
        } => {
            assert!(!field.trim().is_empty(), "no field: {message}");
            assert!(!value.trim().is_empty(), "no value: {message}");
            assert!(!reason.trim().is_empty(), "no reason: {message}");
        }
        ScenarioError::Io { .. } | ScenarioError::Override { .. } => {
            panic!("text without overrides gave a file or override error: {message}")
        }
    }
    // A message shows values in the file's words, not dumps of what was parsed (a polygon by
    // its vertex count, a long formation by its size): it stays readable.
    assert!(
        message.len() <= 1000,
        "a message of {} bytes: {}...",
        message.len(),
        &message[..message.floor_char_boundary(300)]
    );
}

/// Parses, validates and (when valid) runs `text` for at most `sim_s` simulated seconds.
pub(crate) fn check_text(text: &str, sim_s: f64) -> Verdict {
    check_text_timed(text, sim_s).0
}

/// [`check_text`], with how long its stages took.
pub(crate) fn check_text_timed(text: &str, sim_s: f64) -> (Verdict, Timing) {
    let mut timing = Timing::default();
    let scenario = match checks(text, &mut timing.checks) {
        Ok(scenario) => scenario,
        Err(verdict) => return (verdict, timing),
    };
    let started = std::time::Instant::now();
    let (verdict, vehicle_pings) = check_run(&scenario, sim_s);
    timing.run = started.elapsed();
    timing.vehicle_pings = vehicle_pings;
    (verdict, timing)
}

/// Parsing, validation and the round trip: the validated scenario, or where it was refused;
/// the time parsing and validation took in `took`.
fn checks(text: &str, took: &mut std::time::Duration) -> Result<Scenario, Verdict> {
    let started = std::time::Instant::now();
    let parsed = Scenario::parse(text, ORIGIN);
    *took = started.elapsed();
    let raw = match parsed {
        Ok(raw) => raw,
        Err(e) => {
            check_error(&e);
            return Err(Verdict::ParseError);
        }
    };
    // What was parsed writes out to a text that reads back as itself (NaN included, which is
    // why the texts are compared rather than the values): overrides and hashes rely on it.
    let canonical = canonical_ron(&raw);
    let back = Scenario::parse(&canonical, ORIGIN)
        .unwrap_or_else(|e| panic!("the canonical text does not parse: {e}\n{canonical}"));
    assert_eq!(
        canonical_ron(&back),
        canonical,
        "the canonical text reads back differently"
    );

    let started = std::time::Instant::now();
    let validated = Scenario::validate(raw, ORIGIN);
    *took += started.elapsed();
    let scenario = match validated {
        Ok(s) => s,
        Err(e) => {
            check_error(&e);
            return Err(Verdict::Invalid);
        }
    };
    check_round_trip(&scenario);
    Ok(scenario)
}

/// The decisions, pings and dynamics steps a short run takes at most: enough to exercise every
/// stage of the tick loop, with work that stays bounded whatever the rates.
pub(crate) const SIM_DECISIONS: f64 = 4.0;
/// See [`SIM_DECISIONS`].
pub(crate) const SIM_PINGS: f64 = 4.0;
/// See [`SIM_DECISIONS`].
pub(crate) const SIM_STEPS: f64 = 200.0;

/// `scenario` cut to a short stretch: at most `sim_s` simulated seconds, [`SIM_DECISIONS`]
/// decisions, [`SIM_PINGS`] pings and [`SIM_STEPS`] dynamics steps.
pub(crate) fn short_run(scenario: &Scenario, sim_s: f64) -> Scenario {
    let dt = scenario.dt.seconds();
    let mut short = scenario.clone();
    short.duration_s = scenario
        .duration_s
        .min(sim_s)
        .min(SIM_DECISIONS * dt * f64::from(scenario.steps_per_decision))
        .min(SIM_PINGS * dt * f64::from(scenario.steps_per_ping))
        .min(SIM_STEPS * dt);
    short
}

/// A validated scenario written back to RON parses and validates to the same scenario.
fn check_round_trip(scenario: &Scenario) {
    let written = scenario.canonical_ron();
    let again = Scenario::from_ron(&written, ORIGIN).unwrap_or_else(|e| {
        panic!("a validated scenario written back to RON is refused: {e}\n{written}")
    });
    assert_eq!(again.canonical_ron(), written);
    assert!(
        format!("{again:?}") == format!("{scenario:?}"),
        "a validated scenario written back to RON validates to a different scenario"
    );
}

/// The short run of a validated scenario, and its vehicle-pings.
fn check_run(scenario: &Scenario, sim_s: f64) -> (Verdict, u64) {
    let short = short_run(scenario, sim_s);
    let pilots = proposed_pilots(&short)
        .unwrap_or_else(|e| panic!("a validated scenario's pilots are refused: {e}"));
    let mut sim = Simulation::new(&short, pilots)
        .unwrap_or_else(|e| panic!("a validated scenario cannot be simulated: {e}"));
    let mut recorder = Recorder::new(&short);
    let outcome = sim.run(&mut recorder);
    let end = outcome.time_s();
    assert!(
        end.is_finite() && end >= 0.0 && end <= short.duration_s + short.dt.seconds(),
        "the run ended at {end} s, its duration is {} s: {outcome:?}",
        short.duration_s
    );
    let recording = recorder.into_recording();
    // By name and time: a numerical failure's value may be NaN, which equals nothing.
    let recorded = recording.outcome.map(|o| (o.name(), o.time_s().to_bits()));
    assert_eq!(recorded, Some((outcome.name(), end.to_bits())));
    let metrics = Metrics::new(&short, "proposed", &recording, None);
    assert_eq!(metrics.outcome, outcome.name());
    let steps = (end / short.dt.seconds()).round() as u64 + 1;
    let pings = steps.div_ceil(u64::from(short.steps_per_ping));
    (
        Verdict::Ran(outcome.name()),
        pings * short.vehicles.len() as u64,
    )
}
