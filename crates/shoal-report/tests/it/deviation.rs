//! The deviation and behaviour-timeline figure.

use shoal_report::{DeviationOptions, deviation_svg};

use crate::support::{assert_well_formed, group, single, texts};

fn options() -> DeviationOptions {
    DeviationOptions {
        algorithm: "proposed".to_string(),
    }
}

#[test]
fn group_deviation_has_delta_threshold_timeline_and_legend() {
    let run = group();
    let svg = deviation_svg(&run.scenario, &run.recording, &options());
    assert_well_formed(&svg);
    let texts = texts(&svg);
    for label in [
        "leader",
        "follower 1",
        "follower 2",
        "time (s)",
        "move_to_goal",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label:?}: {texts:?}");
    }
    assert!(texts.iter().any(|t| t.starts_with("formation deviation δ")));
    assert!(texts.iter().any(|t| t == "recovery threshold 7.5 m"));
    // δ is one line in the leader's colour (no frame lacks it in a group run).
    assert_eq!(svg.matches("stroke=\"#1F3A93\"").count(), 1);
    // The timeline: at least one band per vehicle, in behaviour colours.
    let move_to_goal = svg.matches("fill=\"#4CAF50\"").count();
    assert!(
        move_to_goal > 3,
        "bands and the legend patch: {move_to_goal}"
    );
}

#[test]
fn avoidance_shows_in_the_timeline() {
    let run = group();
    let avoided = run.recording.frames.iter().any(|f| {
        f.vehicles
            .iter()
            .any(|v| v.behavior.name() == "avoid_obstacle")
    });
    assert!(avoided, "the fixture puts an obstacle in the way");
    let svg = deviation_svg(&run.scenario, &run.recording, &options());
    assert!(texts(&svg).iter().any(|t| t == "avoid_obstacle"));
    assert!(svg.contains("fill=\"#E53935\""));
}

#[test]
fn switches_are_vertical_lines_with_labels() {
    let run = group();
    let mut recording = run.recording.clone();
    let formation = recording.frames[0].formation.expect("formation");
    recording.switches.push(shoal_sim::FormationSwitch {
        time_s: 20.0,
        from: formation,
        to: formation,
    });
    let svg = deviation_svg(&run.scenario, &recording, &options());
    assert_well_formed(&svg);
    // One line through δ, one through the timeline, one legend sample.
    assert_eq!(svg.matches("stroke=\"#AD1457\"").count(), 3);
    assert!(texts(&svg).iter().any(|t| t == "→ triangle"));
}

#[test]
fn single_vehicle_has_a_timeline_and_a_note() {
    let run = single();
    let svg = deviation_svg(&run.scenario, &run.recording, &DeviationOptions::default());
    assert_well_formed(&svg);
    let texts = texts(&svg);
    assert!(
        texts
            .iter()
            .any(|t| t == "single vehicle: no formation deviation")
    );
    assert!(texts.iter().any(|t| t == "leader"));
    assert!(!texts.iter().any(|t| t.starts_with("recovery threshold")));
}

#[test]
fn deviation_is_deterministic() {
    let run = group();
    assert_eq!(
        deviation_svg(&run.scenario, &run.recording, &options()),
        deviation_svg(&run.scenario, &run.recording, &options())
    );
    let run = single();
    assert_eq!(
        deviation_svg(&run.scenario, &run.recording, &options()),
        deviation_svg(&run.scenario, &run.recording, &options())
    );
}

#[test]
fn empty_recording_is_still_a_figure() {
    let run = group();
    let mut recording = run.recording.clone();
    recording.frames.clear();
    let svg = deviation_svg(&run.scenario, &recording, &options());
    assert_well_formed(&svg);
    assert!(
        texts(&svg)
            .iter()
            .any(|t| t == "no formation deviation recorded")
    );
}
