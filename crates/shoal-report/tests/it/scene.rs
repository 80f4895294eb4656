//! The scene and comparison figures.

use shoal_report::{SceneOptions, comparison_svg, scene_svg};

use crate::support::{assert_well_formed, count, group, single, texts};

/// Polylines with at least `min_points` points drawn in `color` (plotters writes `#RRGGBB`).
fn long_polylines(svg: &str, color: &str, min_points: usize) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| {
            let end = p.find("/>").unwrap_or(p.len());
            let el = &p[..end];
            el.contains(&format!("stroke=\"{color}\""))
                && el.split("points=\"").nth(1).map_or(0, |pts| {
                    pts.split('"')
                        .next()
                        .unwrap_or("")
                        .split_whitespace()
                        .count()
                }) >= min_points
        })
        .count()
}

fn options() -> SceneOptions {
    SceneOptions {
        algorithm: "proposed".to_string(),
        ..SceneOptions::default()
    }
}

#[test]
fn group_scene_has_a_track_per_vehicle_legend_axes_and_title() {
    let run = group();
    let svg = scene_svg(&run.scenario, &run.recording, &options());
    assert_well_formed(&svg);
    // One long polyline per vehicle track, in the vehicle's colour.
    for color in ["#1F3A93", "#E67E22", "#27AE60"] {
        assert_eq!(long_polylines(&svg, color, 10), 1, "one track in {color}");
    }
    let texts = texts(&svg);
    for label in [
        "leader",
        "follower 1",
        "follower 2",
        "obstacle",
        "start",
        "goal",
        "x (m)",
        "y (m)",
    ] {
        assert!(
            texts.iter().any(|t| t == label),
            "legend or axis label {label:?}: {texts:?}"
        );
    }
    assert!(texts.iter().any(|t| t == "tiny_group — proposed"), "title");
    assert!(
        texts.iter().any(|t| t.starts_with("formation")),
        "snapshot legend"
    );
    // The obstacle is a filled polygon of 48 points.
    assert!(count(&svg, "<polygon") >= 1);
}

#[test]
fn single_scene_draws_one_track_and_both_obstacles() {
    let run = single();
    let svg = scene_svg(&run.scenario, &run.recording, &SceneOptions::default());
    assert_well_formed(&svg);
    assert_eq!(long_polylines(&svg, "#1F3A93", 10), 1);
    assert_eq!(long_polylines(&svg, "#E67E22", 2), 0, "no follower track");
    // Obstacle fills (plotters writes polygons filled, in the obstacle grey).
    assert_eq!(
        svg.split("<polygon")
            .filter(|p| p.contains("fill=\"#B0B0B0\""))
            .count(),
        2 + 1,
        "two obstacles and the legend patch are grey"
    );
    let texts = texts(&svg);
    assert!(
        texts.iter().any(|t| t == "tiny_single"),
        "title without algorithm"
    );
    assert!(!texts.iter().any(|t| t.starts_with("follower")));
}

#[test]
fn switches_are_labelled_on_the_leader_track() {
    let run = group();
    let mut recording = run.recording.clone();
    let mid = recording.frames[recording.frames.len() / 2].time_s;
    let formation = recording.frames[0]
        .formation
        .expect("group has a formation");
    recording.switches.push(shoal_sim::FormationSwitch {
        time_s: mid,
        from: formation,
        to: formation,
    });
    let svg = scene_svg(&run.scenario, &recording, &options());
    assert_well_formed(&svg);
    let texts = texts(&svg);
    assert!(
        texts.iter().any(|t| t.starts_with("→ ")),
        "switch label: {texts:?}"
    );
    assert!(texts.iter().any(|t| t == "formation switch"));
}

#[test]
fn scene_is_deterministic() {
    let run = group();
    let a = scene_svg(&run.scenario, &run.recording, &options());
    let b = scene_svg(&run.scenario, &run.recording, &options());
    assert_eq!(a, b);
    // The snapshot interval changes the figure.
    let every_10 = SceneOptions {
        snapshot_every_s: 10.0,
        ..options()
    };
    assert_ne!(a, scene_svg(&run.scenario, &run.recording, &every_10));
}

#[test]
fn scene_of_an_empty_recording_is_still_a_figure() {
    let run = group();
    let mut recording = run.recording.clone();
    recording.frames.clear();
    recording.switches.clear();
    let svg = scene_svg(&run.scenario, &recording, &options());
    assert_well_formed(&svg);
    let svg = scene_svg(
        &run.scenario,
        &recording,
        &SceneOptions {
            snapshot_every_s: f64::NAN,
            ..options()
        },
    );
    assert_well_formed(&svg);
}

#[test]
fn comparison_overlays_every_algorithm_with_a_legend() {
    let run = group();
    let mut shifted = run.recording.clone();
    for f in &mut shifted.frames {
        for v in &mut f.vehicles {
            v.pose.position.y += 5.0;
        }
    }
    let runs = vec![
        ("proposed".to_string(), run.recording.clone()),
        ("apf".to_string(), shifted),
    ];
    let svg = comparison_svg(&run.scenario, &runs);
    assert_well_formed(&svg);
    // Each algorithm's leader is one solid polyline in the algorithm's colour.
    assert_eq!(long_polylines(&svg, "#1F77B4", 10), 1);
    assert_eq!(long_polylines(&svg, "#D62728", 10), 1);
    let texts = texts(&svg);
    for label in [
        "leader",
        "followers",
        "obstacle",
        "start",
        "goal",
        "x (m)",
        "y (m)",
    ] {
        assert!(texts.iter().any(|t| t == label), "{label:?}: {texts:?}");
    }
    assert!(texts.iter().any(|t| t.starts_with("proposed")));
    assert!(texts.iter().any(|t| t.starts_with("apf")));
    assert_eq!(svg, comparison_svg(&run.scenario, &runs), "deterministic");
}

/// Two algorithms with the very same tracks both stay visible: the one drawn first is wider,
/// so the one on top leaves it showing round its edges.
#[test]
fn identical_tracks_in_a_comparison_stay_visible() {
    let run = group();
    let runs = vec![
        ("proposed".to_string(), run.recording.clone()),
        ("mine".to_string(), run.recording.clone()),
    ];
    let svg = comparison_svg(&run.scenario, &runs);
    // The leader's track: the longest polyline of the algorithm's colour (a dashed follower
    // track is many short ones).
    let width_of = |color: &str| {
        svg.split("<polyline")
            .skip(1)
            .map(|p| &p[..p.find("/>").unwrap_or(p.len())])
            .filter(|el| el.contains(&format!("stroke=\"{color}\"")))
            .max_by_key(|el| el.matches(',').count())
            .and_then(|el| el.split("stroke-width=\"").nth(1))
            .and_then(|w| w.split('"').next())
            .map(|w| w.parse::<f64>().unwrap())
    };
    let (first, second) = (width_of("#1F77B4").unwrap(), width_of("#D62728").unwrap());
    assert!(first > second, "{first} {second}");
}

#[test]
fn comparison_of_single_vehicle_runs_has_no_follower_legend() {
    let run = single();
    let runs = vec![("proposed".to_string(), run.recording.clone())];
    let svg = comparison_svg(&run.scenario, &runs);
    assert_well_formed(&svg);
    assert!(!texts(&svg).iter().any(|t| t == "followers"));
    let empty = comparison_svg(&run.scenario, &[]);
    assert_well_formed(&empty);
}

#[test]
fn non_finite_samples_do_not_reach_the_svg() {
    let run = group();
    let mut recording = run.recording.clone();
    let k = recording.frames.len() / 3;
    recording.frames[k].vehicles[1].pose.position.x = f64::NAN;
    recording.frames[k].vehicles[2].pose.heading = f64::INFINITY;
    recording.frames[k].delta = Some(f64::NAN);
    let svg = scene_svg(&run.scenario, &recording, &options());
    assert_well_formed(&svg);
    let svg = shoal_report::deviation_svg(&run.scenario, &recording, &Default::default());
    assert_well_formed(&svg);
}

#[test]
fn font_sizes_are_short_numbers() {
    let run = group();
    let scene = scene_svg(&run.scenario, &run.recording, &options());
    let deviation = shoal_report::deviation_svg(&run.scenario, &run.recording, &Default::default());
    let both = scene + &deviation;
    for size in both.split("font-size=\"").skip(1) {
        let value = size.split('"').next().unwrap_or_default();
        assert!(value.len() <= 4, "font-size {value}");
    }
}

/// Obstacles carry their numbers where they are drawn wide enough, snapshots their times, and
/// a run that ended at a vehicle says so where it happened.
#[test]
fn obstacles_snapshots_and_a_bad_end_are_labelled() {
    let run = single();
    let svg = scene_svg(&run.scenario, &run.recording, &options());
    let labels = texts(&svg);
    for id in ["0", "1"] {
        assert!(labels.iter().any(|t| t == id), "obstacle {id} unnumbered");
    }
    assert!(
        labels.iter().any(|t| t == "0 s"),
        "the first snapshot's time"
    );
    assert!(labels.iter().any(|t| t == "30 s"));
    assert!(!labels.iter().any(|t| t.contains("(vehicle")), "it reached");
    // The same run, ended by a contact of vehicle 0 where it last was.
    let mut crashed = run.recording.clone();
    crashed.outcome = Some(shoal_sim::Outcome::Collision {
        time_s: crashed.frames.last().unwrap().time_s,
        vehicle: 0,
        with: shoal_sim::Contact::Obstacle(0),
    });
    let svg = scene_svg(&run.scenario, &crashed, &options());
    assert!(
        texts(&svg).iter().any(|t| t == "collision (vehicle 0)"),
        "{:?}",
        texts(&svg)
    );
    let svg = comparison_svg(&run.scenario, &[("proposed".to_string(), crashed)]);
    assert!(texts(&svg).iter().any(|t| t == "collision (vehicle 0)"));
}

/// The height an SVG declares, pixels.
fn svg_height(svg: &str) -> u32 {
    let at = svg.find("height=\"").expect("a height") + "height=\"".len();
    svg[at..].split('"').next().unwrap().parse().unwrap()
}

/// A recording of `run` with a formation switch half-way through.
fn with_a_switch(run: &crate::support::Run) -> shoal_sim::Recording {
    let mut recording = run.recording.clone();
    let mid = recording.frames[recording.frames.len() / 2].time_s;
    let formation = recording.frames[0].formation.expect("a group");
    recording.switches = vec![shoal_sim::FormationSwitch {
        time_s: mid,
        from: formation,
        to: formation,
    }];
    recording
}

/// A long thin scene gets a zoomed panel at each formation switch below the whole, titled with
/// the switch; a compact one, or a long one without switches, does not.
#[test]
fn a_long_scene_gets_a_panel_per_switch() {
    let long = crate::support::simulate(
        &crate::support::GROUP_RON.replace("goal: (160.0, 0.0)", "goal: (1500.0, 0.0)"),
    );
    let plain = scene_svg(&long.scenario, &long.recording, &options());
    let switched = scene_svg(&long.scenario, &with_a_switch(&long), &options());
    assert_well_formed(&switched);
    let panel_title = |svg: &str| {
        texts(svg)
            .into_iter()
            .any(|t| t.starts_with("→ ") && t.ends_with(" s"))
    };
    assert!(panel_title(&switched), "{:?}", texts(&switched));
    assert!(!panel_title(&plain));
    assert!(svg_height(&switched) > svg_height(&plain));
    // The panel draws the tracks again, clipped to it: more leader polylines than the whole.
    let leader = |svg: &str| long_polylines(svg, "#1F3A93", 2);
    assert!(
        leader(&switched) > leader(&plain),
        "{} {}",
        leader(&switched),
        leader(&plain)
    );

    let compact = group();
    let svg = scene_svg(&compact.scenario, &with_a_switch(compact), &options());
    assert!(!panel_title(&svg));
}
