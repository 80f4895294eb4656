//! Fixtures: small scenarios, their runs (simulated once per test binary) and SVG checks.

use std::sync::OnceLock;

use shoal_sim::{Metrics, Recording, Scenario};

/// A triangle of three vehicles with one cylinder on the way.
pub(crate) const GROUP_RON: &str = r#"(
    name: "tiny_group",
    duration_s: 150.0,
    model: Kinematic,
    vehicles: [
        (role: Leader, start: Some((0.0, 0.0, 0.0))),
        (role: Follower, start: None),
        (role: Follower, start: None),
    ],
    formation: Triangle(distance: 20.0, angle_deg: 150.0),
    goal: (160.0, 0.0),
    world: (obstacles: [Circle(center: (70.0, 2.0), radius: 8.0)]),
)"#;

/// One vehicle with one cylinder on the way.
pub(crate) const SINGLE_RON: &str = r#"(
    name: "tiny_single",
    duration_s: 150.0,
    model: Kinematic,
    vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
    formation: Single,
    narrow_formation: Single,
    goal: (120.0, 0.0),
    world: (obstacles: [
        Circle(center: (50.0, 1.0), radius: 6.0),
        Rect(center: (90.0, -10.0), size: (10.0, 4.0), rotation_deg: 30.0),
    ]),
)"#;

/// A scenario, its recording and its metrics.
pub(crate) struct Run {
    pub(crate) scenario: Scenario,
    pub(crate) recording: Recording,
    pub(crate) metrics: Metrics,
    pub(crate) decisions: shoal_sim::DecisionLog,
}

pub(crate) fn simulate(ron: &str) -> Run {
    let scenario = Scenario::from_ron(ron, "<test>").expect("fixture scenario is valid");
    let pilots = shoal_sim::proposed_pilots(&scenario).expect("pilots");
    let (recording, decisions) = shoal_sim::run_with_decisions(&scenario, pilots).expect("run");
    let metrics = Metrics::new(&scenario, "proposed", &recording, Some(0.5));
    Run {
        scenario,
        recording,
        metrics,
        decisions,
    }
}

/// The group run, simulated once.
pub(crate) fn group() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| simulate(GROUP_RON))
}

/// The single-vehicle run, simulated once.
pub(crate) fn single() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| simulate(SINGLE_RON))
}

/// Checks that `svg` is one whole SVG document whose tags balance.
pub(crate) fn assert_well_formed(svg: &str) {
    assert!(
        svg.starts_with("<svg"),
        "starts with <svg: {}",
        &svg[..svg.len().min(80)]
    );
    assert!(svg.trim_end().ends_with("</svg>"), "ends with </svg>");
    assert!(!svg.contains("drawing failed"), "drawing failed");
    assert!(
        !svg.contains("NaN") && !svg.contains("inf"),
        "non-finite coordinates"
    );
    // Tags balance: every opened element is closed or self-closing.
    let mut stack: Vec<String> = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        let end = rest[start..].find('>').expect("tag closes") + start;
        let tag = &rest[start + 1..end];
        if let Some(name) = tag.strip_prefix('/') {
            assert_eq!(
                stack.pop().as_deref(),
                Some(name.trim()),
                "closing tag matches"
            );
        } else if !tag.ends_with('/') && !tag.starts_with('?') && !tag.starts_with('!') {
            let name = tag.split_whitespace().next().unwrap_or_default();
            stack.push(name.to_string());
        }
        rest = &rest[end + 1..];
    }
    assert!(stack.is_empty(), "unclosed elements: {stack:?}");
}

/// How many times `needle` occurs in `haystack`.
pub(crate) fn count(haystack: &str, needle: &str) -> usize {
    haystack.matches(needle).count()
}

/// The text elements' contents, in order.
pub(crate) fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| {
            let open = t.find('>')?;
            let close = t.find("</text>")?;
            Some(t[open + 1..close].trim().to_string())
        })
        .collect()
}
