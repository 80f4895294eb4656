//! `replay.html`: a run to watch in a browser. One self-contained file (no network, no other
//! file): the run's data as a compact JSON object, and a small script that draws it on a canvas
//! with a time slider, play and pause, speed, steps, pan and zoom, and δ against time below.

use serde::Serialize;
use serde_json::Value;
use shoal_sim::shoal_behavior::BehaviorKind;
use shoal_sim::{DecisionLog, DecisionSample, Recording, Scenario};

use shoal_geom::ObstacleShape;

/// The page around the data: markup, style and script (`replay.js`), data spliced in at
/// `/*DATA*/`.
const PAGE: &str = include_str!("replay.html");
const SCRIPT: &str = include_str!("replay.js");

/// The name of the behaviour numbered [`BehaviorKind::ALL`]`.len()`: a vehicle lost.
const LOST: &str = "lost";

/// The replay page of one run on `scenario`. Positions are written to the centimetre, headings
/// to the milliradian (a fraction of a pixel at any zoom a browser allows over a scene), sonar
/// ranges and perceived hulls to the decimetre.
pub fn replay_html(scenario: &Scenario, run: &ReplayRun<'_>) -> String {
    comparison_html(scenario, std::slice::from_ref(run))
}

/// One run of a replay page: the algorithm's name, its recording, its outcome's sentence and,
/// if they were kept, its vehicles' decisions (what each knew and chose).
#[derive(Debug, Clone, Copy)]
pub struct ReplayRun<'a> {
    /// The algorithm, as the command line names it.
    pub algorithm: &'a str,
    /// What it did.
    pub recording: &'a Recording,
    /// How it ended (metrics.json `outcome_detail`).
    pub detail: &'a str,
    /// What each vehicle knew and chose, if kept: the page then draws the selected vehicle's
    /// sonar fan, its planner's sectors, its command and the hulls it perceives.
    pub decisions: Option<&'a DecisionLog>,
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

/// The data of a page, as `replay.js` reads it (field by field in docs/outputs.md).
#[derive(Serialize)]
struct Page<'a> {
    name: &'a str,
    goal: [f64; 2],
    hull: [f64; 2],
    /// Behaviour names by number: [`BehaviorKind::ALL`]'s, then [`LOST`].
    behaviors: Vec<&'static str>,
    vehicles: Vec<PageVehicle>,
    /// The original formation, then the narrow one where it differs: what the leader can
    /// command, each follower's slot in the leader's body frame.
    formations: Vec<PageFormation>,
    obstacles: Vec<PageObstacle>,
    runs: Vec<PageRun<'a>>,
}

/// A formation by name (as `switches` name it), with `[vehicle, x, y]` for each follower's slot
/// in the leader's body frame (x ahead, y to port), m.
#[derive(Serialize)]
struct PageFormation {
    name: String,
    slots: Vec<(usize, f64, f64)>,
}

#[derive(Serialize)]
struct PageVehicle {
    id: usize,
    role: &'static str,
}

/// A cylinder as its centre and radius, any other obstacle as its outline (`[x0, y0, x1, ...]`).
#[derive(Serialize)]
#[serde(untagged)]
enum PageObstacle {
    Circle { id: usize, c: [f64; 2], r: f64 },
    Outline { id: usize, p: Vec<f64> },
}

#[derive(Serialize)]
struct PageRun<'a> {
    algorithm: &'a str,
    detail: &'a str,
    /// Per frame: time, δ (or null), then x, y, heading and behaviour number per vehicle.
    frames: Vec<Vec<Value>>,
    /// `[t, formation]` at each formation change the leader commanded.
    switches: Vec<(f64, String)>,
    outcome: Option<PageOutcome>,
    #[serde(skip_serializing_if = "Option::is_none")]
    minds: Option<PageMinds>,
}

/// What the vehicles knew and chose (a [`DecisionLog`]).
#[derive(Serialize)]
struct PageMinds {
    /// Every distinct perceived hull, as `[x0, y0, x1, ...]`.
    hulls: Vec<Vec<f64>>,
    samples: Vec<PageMind>,
    /// When the log ran out of room, if it did, s.
    #[serde(skip_serializing_if = "Option::is_none")]
    full_at: Option<f64>,
}

/// One vehicle's decision.
#[derive(Serialize)]
struct PageMind {
    t: f64,
    v: usize,
    /// The sonar's believed pose: x, y, heading.
    p: [f64; 3],
    /// The fan's opening, rad, and maximum range, m.
    o: f64,
    m: f64,
    /// Per-sector ranges of the ping, port to starboard, in decimetres; 0 where nothing
    /// returned (the range is then `m`).
    r: Vec<u32>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    blind: bool,
    /// The command: heading, speed.
    c: [f64; 2],
    /// The hulls it remembers, as indices into `hulls`.
    k: Vec<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    plan: Option<PagePlan>,
}

/// The planner's sectors: headings (the first and the step when evenly spaced, else each),
/// free ranges in decimetres, and admissibility as a string of `1` and `0`.
#[derive(Serialize)]
struct PagePlan {
    #[serde(skip_serializing_if = "Option::is_none")]
    h0: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dh: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    hs: Option<Vec<f64>>,
    r: Vec<u32>,
    a: String,
}

/// How a run ended: its name, when, and for a run that ended at a vehicle (a contact, a trap, a
/// failure) which one, so the replay marks where it happened.
#[derive(Serialize)]
struct PageOutcome {
    kind: &'static str,
    time: Option<f64>,
    vehicle: Option<usize>,
}

/// The runs as the replay reads them.
fn replay_json(scenario: &Scenario, runs: &[ReplayRun<'_>]) -> String {
    let hull = scenario.model.hull();
    let page = Page {
        name: &scenario.name,
        goal: [m(scenario.goal.x), m(scenario.goal.y)],
        hull: [m(hull.length), m(hull.beam)],
        behaviors: BehaviorKind::ALL
            .iter()
            .map(|b| b.name())
            .chain(std::iter::once(LOST))
            .collect(),
        vehicles: scenario
            .vehicles
            .iter()
            .map(|v| PageVehicle {
                id: v.id,
                role: v.role.name(),
            })
            .collect(),
        formations: std::iter::once(&scenario.formation)
            .chain(
                (scenario.narrow.kind() != scenario.formation.kind()).then_some(&scenario.narrow),
            )
            .map(|formation| {
                let shape = formation.shape_in_body();
                PageFormation {
                    name: format!("{:?}", formation.kind()).to_lowercase(),
                    slots: scenario
                        .vehicles
                        .iter()
                        .filter_map(|v| {
                            let at = shape.get(v.slot? + 1)?;
                            Some((v.id, m(at.x), m(at.y)))
                        })
                        .collect(),
                }
            })
            .collect(),
        obstacles: scenario
            .world
            .obstacles()
            .iter()
            .enumerate()
            .map(|(id, obstacle)| match obstacle.shape() {
                ObstacleShape::Circle { center, radius } => PageObstacle::Circle {
                    id,
                    c: [m(center.x), m(center.y)],
                    r: m(*radius),
                },
                _ => PageObstacle::Outline {
                    id,
                    p: obstacle
                        .outline(0)
                        .iter()
                        .flat_map(|p| [m(p.x), m(p.y)])
                        .collect(),
                },
            })
            .collect(),
        runs: runs
            .iter()
            .map(|run| PageRun {
                algorithm: run.algorithm,
                detail: run.detail,
                frames: frames(run.recording),
                switches: run
                    .recording
                    .switches
                    .iter()
                    .map(|sw| (m(sw.time_s), format!("{:?}", sw.to).to_lowercase()))
                    .collect(),
                outcome: run.recording.outcome.map(|o| PageOutcome {
                    kind: o.name(),
                    time: o.time_s().is_finite().then(|| m(o.time_s())),
                    vehicle: o.vehicle(),
                }),
                minds: run.decisions.map(minds),
            })
            .collect(),
    };
    // Every number is finite (`m`, `rad`), so the data always serialises.
    serde_json::to_string(&page).unwrap_or_else(|_| "null".to_string())
}

/// A run's frames: time, δ (or null), then x, y, heading and behaviour number per vehicle.
fn frames(recording: &Recording) -> Vec<Vec<Value>> {
    recording
        .frames
        .iter()
        .map(|frame| {
            let mut row = Vec::with_capacity(2 + 4 * frame.vehicles.len());
            row.push(Value::from(m(frame.time_s)));
            row.push(
                frame
                    .delta
                    .filter(|d| d.is_finite())
                    .map_or(Value::Null, |d| m(d).into()),
            );
            for v in &frame.vehicles {
                let behavior = if v.lost {
                    BehaviorKind::ALL.len()
                } else {
                    BehaviorKind::ALL
                        .iter()
                        .position(|&b| b == v.behavior)
                        .unwrap_or(BehaviorKind::ALL.len() - 1)
                };
                row.extend([
                    Value::from(m(v.pose.position.x)),
                    Value::from(m(v.pose.position.y)),
                    Value::from(rad(v.pose.heading)),
                    Value::from(behavior),
                ]);
            }
            row
        })
        .collect()
}

/// The page's form of a decision log.
fn minds(log: &DecisionLog) -> PageMinds {
    PageMinds {
        hulls: log
            .hulls
            .iter()
            .map(|outline| outline.iter().flat_map(|p| [dm(p.x), dm(p.y)]).collect())
            .collect(),
        samples: log.samples.iter().map(mind).collect(),
        full_at: log.full_at_s.map(m),
    }
}

fn mind(sample: &DecisionSample) -> PageMind {
    let plan = sample.plan.as_ref().map(|plan| {
        let hs = &plan.headings;
        let step = match hs.as_slice() {
            [a, b, ..] => shoal_geom::angle_diff(*b, *a),
            _ => 0.0,
        };
        let even = hs
            .windows(2)
            .all(|w| (shoal_geom::angle_diff(w[1], w[0]) - step).abs() < 1e-9);
        PagePlan {
            h0: (even && !hs.is_empty()).then(|| rad(hs[0])),
            dh: (even && !hs.is_empty()).then(|| rounded(step, 1e6)),
            hs: (!even).then(|| hs.iter().map(|&h| rad(h)).collect()),
            r: plan.ranges.iter().map(|&r| decimetres(r)).collect(),
            a: plan
                .admissible
                .iter()
                .map(|&a| if a { '1' } else { '0' })
                .collect(),
        }
    });
    PageMind {
        t: m(sample.time_s),
        v: sample.vehicle,
        p: [
            m(sample.sonar.position.x),
            m(sample.sonar.position.y),
            rad(sample.sonar.heading),
        ],
        o: rounded(sample.opening, 1e6),
        m: dm(sample.max_range),
        r: sample
            .sector_ranges
            .iter()
            .map(|&r| {
                if r < sample.max_range {
                    decimetres(r).max(1)
                } else {
                    0
                }
            })
            .collect(),
        blind: sample.blind,
        c: [rad(sample.heading), m(sample.speed)],
        k: sample.hulls.clone(),
        plan,
    }
}

/// A range in whole decimetres (a negative or non-finite one as 0; `as` saturates).
fn decimetres(range: f64) -> u32 {
    if range.is_finite() {
        (range * 10.0).round().max(0.0) as u32
    } else {
        0
    }
}

/// Metres to the decimetre: perceived outlines, which are no finer.
fn dm(x: f64) -> f64 {
    rounded(x, 10.0)
}

/// Metres to the centimetre (non-finite as 0; no negative zero).
fn m(x: f64) -> f64 {
    rounded(x, 100.0)
}

/// Radians to the milliradian.
fn rad(x: f64) -> f64 {
    rounded(x, 1000.0)
}

/// `x` rounded to `1 / per`, finite, and 0 rather than -0.
fn rounded(x: f64, per: f64) -> f64 {
    let r = (x * per).round() / per;
    if r.is_finite() && r != 0.0 { r } else { 0.0 }
}

/// Text for an HTML element's content.
fn html_text(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
