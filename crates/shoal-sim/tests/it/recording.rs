//! A streaming recorder hands every frame to its sink and keeps a thinned copy of bounded size,
//! with the same running figures as a recorder that keeps everything.

use std::sync::OnceLock;

use proptest::prelude::*;
use shoal_sim::record::FrameSink;
use shoal_sim::{
    Frame, Metrics, Observer, Outcome, Recorder, Recording, Scenario, Simulation, Tick,
    proposed_pilots,
};

use crate::scenario_path;

/// Keeps what it is handed, without the wall-clock decision times (the only part of a frame
/// that differs between two runs).
#[derive(Default)]
struct Kept(Vec<Frame>);

impl FrameSink for Kept {
    fn frame(&mut self, frame: &Frame) {
        self.0.push(untimed(frame));
    }
}

fn untimed(frame: &Frame) -> Frame {
    let mut frame = frame.clone();
    for v in &mut frame.vehicles {
        v.decide_ns = 0;
    }
    frame
}

fn untimed_all(frames: &[Frame]) -> Vec<Frame> {
    frames.iter().map(untimed).collect()
}

fn scenario() -> &'static Scenario {
    static SCENARIO: OnceLock<Scenario> = OnceLock::new();
    SCENARIO.get_or_init(|| {
        let mut raw = Scenario::load(&scenario_path("formation-discrete"))
            .unwrap()
            .raw;
        raw.duration_s = 60.0;
        Scenario::validate(raw, "short").unwrap()
    })
}

/// A run recorded whole, and its outcome.
fn whole() -> &'static (Recording, Outcome) {
    static WHOLE: OnceLock<(Recording, Outcome)> = OnceLock::new();
    WHOLE.get_or_init(|| {
        let scenario = scenario();
        let mut sim = Simulation::new(scenario, proposed_pilots(scenario).unwrap()).unwrap();
        let mut recorder = Recorder::new(scenario);
        let outcome = sim.run(&mut recorder);
        (recorder.into_recording(), outcome)
    })
}

/// The figures a run's metrics are made of, as text (every float to the bit).
fn figures(recording: &Recording) -> String {
    let metrics = Metrics::new(scenario(), "proposed", recording, None);
    serde_json::to_string(&metrics).unwrap()
}

#[test]
fn a_streamed_run_hands_over_every_frame_and_keeps_the_same_figures() {
    let scenario = scenario();
    let (whole, outcome) = whole();
    for at_most in [2, 3, 7, 50, 100_000] {
        let mut sink = Kept::default();
        let mut sim = Simulation::new(scenario, proposed_pilots(scenario).unwrap()).unwrap();
        let recording = {
            let mut recorder = Recorder::streaming(scenario, &mut sink).keeping_at_most(at_most);
            assert_eq!(sim.run(&mut recorder), *outcome);
            recorder.into_recording()
        };
        let (all, kept) = (untimed_all(&whole.frames), untimed_all(&recording.frames));
        assert!(
            sink.0 == all,
            "keeping at most {at_most}: the sink missed frames"
        );
        assert!(kept.len() <= at_most.max(2));
        assert!(kept.first() == all.first() && kept.last() == all.last());
        assert_eq!(figures(&recording), figures(whole));
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Fed the first `n` frames of a run as ticks, a recorder keeping at most `at_most` keeps
    /// the recorded frames 0, s, 2s, ... (s a power of two) and the last one, no more than
    /// `at_most` and no fewer than half of them, while its sink gets every one.
    #[test]
    fn thinning_keeps_evenly_spaced_frames_and_the_last(
        n in 1usize..600,
        at_most in 2usize..40,
    ) {
        let (whole, outcome) = whole();
        let source = &whole.frames[..n.min(whole.frames.len())];
        let mut sink = Kept::default();
        let recording = {
            let mut recorder = Recorder::streaming(scenario(), &mut sink).keeping_at_most(at_most);
            for (step, frame) in source.iter().enumerate() {
                recorder.on_tick(&Tick {
                    step: step as u64,
                    time_s: frame.time_s,
                    on_record_rate: true,
                    decided: true,
                    vehicles: &frame.vehicles,
                    leader: 0,
                });
            }
            recorder.on_finish(outcome);
            recorder.into_recording()
        };
        let source = untimed_all(source);
        prop_assert!(sink.0 == source, "the sink missed frames");
        let kept = untimed_all(&recording.frames);
        prop_assert!(kept.len() <= at_most);
        prop_assert!(kept.len() >= source.len().min(at_most / 2));
        prop_assert!(kept.last() == source.last());
        let body = &kept[..kept.len() - 1];
        if body.len() > 1 {
            let stride = source.iter().position(|f| f == &body[1]);
            prop_assert!(stride.is_some_and(usize::is_power_of_two), "stride {stride:?}");
            let stride = stride.unwrap_or(1);
            for (i, frame) in body.iter().enumerate() {
                prop_assert!(frame == &source[i * stride], "kept frame {i} is not frame {}", i * stride);
            }
        }
    }
}

/// Keeping the decisions watches the run and changes nothing in it; the log holds each
/// vehicle's first decision in every recording period, the same on every run, with a hull that
/// stayed unchanged between two samples kept once.
#[test]
fn the_decision_log_samples_and_shares() {
    let scenario = scenario();
    let (recording, log) =
        shoal_sim::run_with_decisions(scenario, proposed_pilots(scenario).unwrap()).unwrap();
    let (whole, _) = whole();
    assert_eq!(untimed_all(&recording.frames), untimed_all(&whole.frames));
    let period = scenario.dt.seconds() * f64::from(scenario.steps_per_record);
    let n = scenario.vehicles.len();
    for v in 0..n {
        let times: Vec<f64> = log
            .samples
            .iter()
            .filter(|s| s.vehicle == v)
            .map(|s| s.time_s)
            .collect();
        assert_eq!(times.first(), Some(&0.0), "vehicle {v}");
        for w in times.windows(2) {
            // Due a period after the last, taken at the first decision from then on.
            let decision = scenario.dt.seconds() * f64::from(scenario.steps_per_decision);
            assert!(w[1] - w[0] >= period - 1e-6, "{w:?}");
            assert!(w[1] - w[0] < period + decision + 1e-6, "{w:?}");
        }
        assert!(times.len() as f64 >= 0.9 * recording.frames.len() as f64);
    }
    let references: usize = log.samples.iter().map(|s| s.hulls.len()).sum();
    assert!(!log.hulls.is_empty());
    assert!(
        log.hulls.len() < references,
        "{} of {references}",
        log.hulls.len()
    );
    for s in &log.samples {
        assert!(s.hulls.iter().all(|&k| (k as usize) < log.hulls.len()));
        assert_eq!(
            s.sector_ranges.len(),
            scenario.vehicles[s.vehicle].sonar.sectors
        );
    }
    assert!(log.full_at_s.is_none());
    let (_, again) =
        shoal_sim::run_with_decisions(scenario, proposed_pilots(scenario).unwrap()).unwrap();
    assert_eq!(again.samples, log.samples);
    assert_eq!(again.hulls, log.hulls);
}
