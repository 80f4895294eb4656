//! `replay.html`: a run to watch in a browser. One self-contained file (no network, no other
//! file): the run's data as a compact JSON object, and a small script that draws it on a canvas
//! with a time slider, play and pause, speed, steps, pan and zoom, and δ against time below.

use std::fmt::Write;

use shoal_sim::{Recording, Scenario};

use shoal_geom::ObstacleShape;

/// The page around the data: markup, style and script (`replay.js`), data spliced in at
/// `/*DATA*/`.
const PAGE: &str = include_str!("replay.html");
const SCRIPT: &str = include_str!("replay.js");

/// Behaviours as the replay numbers them (their index), as trajectory.csv names them.
const BEHAVIORS: [&str; 8] = [
    "move_to_goal",
    "avoid_obstacle",
    "keep",
    "follow",
    "reform",
    "hold",
    "other",
    "lost",
];

/// The replay page of one run of `algorithm` on `scenario`; `detail` is the outcome's sentence
/// (metrics.json `outcome_detail`). Positions are written to the centimetre, headings to the
/// milliradian: a fraction of a pixel at any zoom a browser allows over a scene.
pub fn replay_html(
    scenario: &Scenario,
    recording: &Recording,
    algorithm: &str,
    detail: &str,
) -> String {
    comparison_html(
        scenario,
        &[ReplayRun {
            algorithm,
            recording,
            detail,
        }],
    )
}

/// One run of a replay page: the algorithm's name, its recording and its outcome's sentence.
#[derive(Debug, Clone, Copy)]
pub struct ReplayRun<'a> {
    /// The algorithm, as the command line names it.
    pub algorithm: &'a str,
    /// What it did.
    pub recording: &'a Recording,
    /// How it ended (metrics.json `outcome_detail`).
    pub detail: &'a str,
}

/// The page of several algorithms' runs of `scenario` (`shoal compare`'s `comparison.html`):
/// one shown, chosen with a selector, the others overlaid, dashed, at the same time.
pub fn comparison_html(scenario: &Scenario, runs: &[ReplayRun<'_>]) -> String {
    // `<` occurs only inside the JSON's strings, where `\u003c` reads the same: nothing in a
    // name can end the script element early.
    let data = replay_json(scenario, runs).replace('<', "\\u003c");
    let algorithms: Vec<&str> = runs.iter().map(|r| r.algorithm).collect();
    PAGE.replace(
        "<!--TITLE-->",
        &html_text(&format!("{} — {}", scenario.name, algorithms.join(", "))),
    )
    .replace("/*SCRIPT*/", SCRIPT)
    .replace("/*DATA*/", &data)
}

/// The runs as the replay reads them (see `replay.js` for the field names).
fn replay_json(scenario: &Scenario, runs: &[ReplayRun<'_>]) -> String {
    let frames: usize = runs.iter().map(|r| r.recording.frames.len()).sum();
    let mut s = String::with_capacity(64 * frames * scenario.vehicles.len());
    let hull = scenario.model.hull();
    let _ = write!(
        s,
        "{{\"name\":{},\"goal\":[{},{}],\"hull\":[{},{}],",
        json_text(&scenario.name),
        m(scenario.goal.x),
        m(scenario.goal.y),
        m(hull.length),
        m(hull.beam),
    );
    s.push_str("\"behaviors\":[");
    for (i, b) in BEHAVIORS.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        s.push_str(&json_text(b));
    }
    s.push_str("],\"vehicles\":[");
    for (i, v) in scenario.vehicles.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(
            s,
            "{{\"id\":{},\"role\":{}}}",
            v.id,
            json_text(v.role.name())
        );
    }
    s.push_str("],\"obstacles\":[");
    for (id, obstacle) in scenario.world.obstacles().iter().enumerate() {
        if id > 0 {
            s.push(',');
        }
        match obstacle.shape() {
            ObstacleShape::Circle { center, radius } => {
                let _ = write!(
                    s,
                    "{{\"id\":{id},\"c\":[{},{}],\"r\":{}}}",
                    m(center.x),
                    m(center.y),
                    m(*radius)
                );
            }
            ObstacleShape::Rect { .. } | ObstacleShape::Polygon { .. } => {
                let _ = write!(s, "{{\"id\":{id},\"p\":[");
                for (k, p) in outline(obstacle.shape()).iter().enumerate() {
                    if k > 0 {
                        s.push(',');
                    }
                    let _ = write!(s, "{},{}", m(p.x), m(p.y));
                }
                s.push_str("]}");
            }
        }
    }
    s.push_str("],\"runs\":[");
    for (i, run) in runs.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(
            s,
            "{{\"algorithm\":{},\"detail\":{},",
            json_text(run.algorithm),
            json_text(run.detail)
        );
        run_json(&mut s, run.recording);
        s.push('}');
    }
    s.push_str("]}");
    s
}

/// One run's frames, switches and outcome, as fields of its object.
fn run_json(s: &mut String, recording: &Recording) {
    // Frames: time, δ (or null), then x, y, heading, behaviour per vehicle.
    s.push_str("\"frames\":[");
    for (i, frame) in recording.frames.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(s, "[{},", m(frame.time_s));
        match frame.delta {
            Some(d) if d.is_finite() => s.push_str(&m(d)),
            _ => s.push_str("null"),
        }
        for v in &frame.vehicles {
            let behavior = if v.lost {
                BEHAVIORS.len() - 1
            } else {
                BEHAVIORS
                    .iter()
                    .position(|b| *b == v.behavior.name())
                    .unwrap_or(BEHAVIORS.len() - 2)
            };
            let _ = write!(
                s,
                ",{},{},{},{behavior}",
                m(v.pose.position.x),
                m(v.pose.position.y),
                rad(v.pose.heading)
            );
        }
        s.push(']');
    }
    s.push_str("],\"switches\":[");
    for (i, sw) in recording.switches.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(
            s,
            "[{},{}]",
            m(sw.time_s),
            json_text(&format!("{:?}", sw.to).to_lowercase())
        );
    }
    s.push_str("],\"outcome\":");
    s.push_str(&outcome_json(recording));
}

/// The outcome: its name, when, and for a run that ended at a vehicle (a contact, a trap, a
/// failure) which one, so the replay marks where it happened.
fn outcome_json(recording: &Recording) -> String {
    let Some(outcome) = recording.outcome else {
        return "null".to_string();
    };
    let (time, vehicle) = (outcome.time_s(), outcome.vehicle());
    format!(
        "{{\"kind\":{},\"time\":{},\"vehicle\":{}}}",
        json_text(outcome.name()),
        if time.is_finite() {
            m(time)
        } else {
            "null".into()
        },
        vehicle.map_or("null".to_string(), |v| v.to_string())
    )
}

/// A rectangle's corners or a polygon's vertices.
fn outline(shape: &ObstacleShape) -> Vec<shoal_geom::DVec2> {
    match shape {
        ObstacleShape::Circle { .. } => Vec::new(),
        ObstacleShape::Rect {
            center,
            half_extents,
            rotation,
        } => {
            let (ax, ay) = (
                shoal_geom::heading_vector(*rotation) * half_extents.x,
                shoal_geom::heading_vector(*rotation).perp() * half_extents.y,
            );
            vec![
                *center + ax + ay,
                *center - ax + ay,
                *center - ax - ay,
                *center + ax - ay,
            ]
        }
        ObstacleShape::Polygon { vertices } => vertices.clone(),
    }
}

/// Metres to the centimetre (a number JSON can read; non-finite as 0).
fn m(x: f64) -> String {
    if x.is_finite() {
        let r = (x * 100.0).round() / 100.0;
        // `-0` reads fine, but keep the text canonical.
        if r == 0.0 { "0".into() } else { format!("{r}") }
    } else {
        "0".into()
    }
}

/// Radians to the milliradian.
fn rad(x: f64) -> String {
    if x.is_finite() {
        let r = (x * 1000.0).round() / 1000.0;
        if r == 0.0 { "0".into() } else { format!("{r}") }
    } else {
        "0".into()
    }
}

/// A JSON string literal.
fn json_text(text: &str) -> String {
    let mut s = String::with_capacity(text.len() + 2);
    s.push('"');
    for c in text.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '\n' => s.push_str("\\n"),
            c if (c as u32) < 0x20 => {
                let _ = write!(s, "\\u{:04x}", c as u32);
            }
            c => s.push(c),
        }
    }
    s.push('"');
    s
}

/// Text for an HTML element's content.
fn html_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
