//! `cargo xtask paper`: re-runs the paper's experiments from the bundled scenarios, and the
//! Monte-Carlo sweep over random fields, with the release `shoal` binary, and writes
//! `docs/results.md` with the figures under `docs/results/<scenario>/` and
//! `docs/results/monte-carlo/` (deterministic: simulated quantities only, so the files change
//! only when results do). `cargo xtask timing` writes `docs/results/timing.md` (wall-clock
//! figures of this machine, not deterministic) and nothing else.

mod monte_carlo;
mod run;
mod verdict;

use std::fmt::Write as _;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use run::Run;
use verdict::{
    COMPARABLE_CLEARANCE_RATIO, Claim, RECOVERY_THRESHOLD_M, SAFETY_DISTANCE_M, WATERWAY_EXIT_X,
    overall,
};

/// One `shoal compare` invocation.
struct Experiment {
    scenario: &'static str,
    algorithms: &'static [&'static str],
}

const SINGLE_SCENES: &[&str] = &[
    "single-discrete",
    "single-mixed",
    "single-complex",
    "single-seamount",
];
const FORMATION_SCENES: &[&str] = &[
    "formation-discrete",
    "formation-simple",
    "formation-complex",
];
const FIVE_SCENES: &[&str] = &["five-simple", "five-complex"];
const WATERWAY: &str = "narrow-waterway";

/// Every run the report needs. The formation scenes run the proposed method and both formation
/// baselines in one comparison, so Tables 5, 6 and 7 share their runs and figures.
const EXPERIMENTS: &[Experiment] = &[
    Experiment {
        scenario: "single-discrete",
        algorithms: &["proposed", "apf", "rrt"],
    },
    Experiment {
        scenario: "single-mixed",
        algorithms: &["proposed"],
    },
    Experiment {
        scenario: "single-complex",
        algorithms: &["proposed"],
    },
    Experiment {
        scenario: "single-seamount",
        algorithms: &["proposed"],
    },
    Experiment {
        scenario: "formation-discrete",
        algorithms: &["proposed", "apf", "split"],
    },
    Experiment {
        scenario: "formation-simple",
        algorithms: &["proposed", "apf", "split"],
    },
    Experiment {
        scenario: "formation-complex",
        algorithms: &["proposed", "apf", "split"],
    },
    Experiment {
        scenario: WATERWAY,
        algorithms: &["proposed"],
    },
    Experiment {
        scenario: "five-simple",
        algorithms: &["proposed"],
    },
    Experiment {
        scenario: "five-complex",
        algorithms: &["proposed"],
    },
];

/// The runs of every experiment, by scenario and algorithm.
struct Results {
    runs: Vec<Run>,
}

impl Results {
    fn get(&self, scenario: &str, algorithm: &str) -> Result<&Run, String> {
        self.runs
            .iter()
            .find(|r| r.scenario == scenario && r.algorithm == algorithm)
            .ok_or_else(|| format!("no `{algorithm}` run of `{scenario}` in the comparison files"))
    }

    fn all(&self, scenarios: &[&str], algorithm: &str) -> Result<Vec<&Run>, String> {
        scenarios.iter().map(|s| self.get(s, algorithm)).collect()
    }

    fn pairs(&self, scenarios: &[&str], other: &str) -> Result<Vec<(&Run, &Run)>, String> {
        scenarios
            .iter()
            .map(|s| Ok((self.get(s, "proposed")?, self.get(s, other)?)))
            .collect()
    }
}

/// Where cargo puts the release binary.
fn shoal_binary(root: &Path) -> PathBuf {
    target_dir(root)
        .join("release")
        .join(format!("shoal{}", std::env::consts::EXE_SUFFIX))
}

/// Runs `shoal ARGS` in `root`. Exit code 3 (a run did not reach its goal) is a result, not a
/// failure: the report says so.
fn shoal_command(root: &Path, shoal: &Path, args: &[&str]) -> Result<(), String> {
    eprintln!("$ {} {}", shoal.display(), args.join(" "));
    let output = Command::new(shoal)
        .args(args)
        .current_dir(root)
        .output()
        .map_err(|e| format!("could not start {}: {e}", shoal.display()))?;
    if !(output.status.success() || output.status.code() == Some(3)) {
        return Err(format!(
            "`shoal {}` failed ({}):\n{}",
            args.join(" "),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim_end()
        ));
    }
    Ok(())
}

/// Where cargo puts build products: `$CARGO_TARGET_DIR` (relative to the workspace root) or
/// `<workspace>/target`.
fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .filter(|t| !t.is_empty())
        .map(|t| root.join(t))
        .unwrap_or_else(|| root.join("target"))
}

/// Runs one experiment into `<results>/<scenario>/` (`docs/results` for the page, a folder
/// under `target/` for the timing) and reads its runs back; `timed` keeps the wall-clock
/// figures.
fn run_experiment(
    root: &Path,
    shoal: &Path,
    experiment: &Experiment,
    results: &str,
    timed: bool,
) -> Result<Vec<Run>, String> {
    let scenario = format!("scenarios/{}.ron", experiment.scenario);
    let out = root.join(results).join(experiment.scenario);
    // Start clean, so no file of an earlier set of algorithms lingers.
    if out.exists() {
        fs::remove_dir_all(&out).map_err(|e| format!("cannot clear {}: {e}", out.display()))?;
    }
    let algorithms = experiment.algorithms.join(",");
    let out_arg = format!("{results}/{}", experiment.scenario);
    let mut args = vec![
        "compare",
        scenario.as_str(),
        "--algorithms",
        algorithms.as_str(),
        "--out",
        out_arg.as_str(),
    ];
    if !timed {
        args.push("--no-timing");
    }
    shoal_command(root, shoal, &args)?;
    // The replay pages are not kept either (a few hundred kB a scene); the command writes them.
    let page = out.join("comparison.html");
    fs::remove_file(&page).map_err(|e| format!("cannot remove {}: {e}", page.display()))?;
    let mut runs = run::read_comparison(&out)?;
    for r in &mut runs {
        run::read_frames(&out, r)?;
        // The trajectories (3 MB in all) and the replays are not kept; the command above
        // writes them again.
        for name in ["trajectory.csv", "replay.html"] {
            let file = out.join(&r.algorithm).join(name);
            fs::remove_file(&file).map_err(|e| format!("cannot remove {}: {e}", file.display()))?;
        }
    }
    Ok(runs)
}

/// Builds the release CLI and returns its path.
fn build_shoal(root: &Path) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string());
    crate::run(&cargo, &["build", "--release", "-p", "shoal-cli"])?;
    let shoal = shoal_binary(root);
    if !shoal.exists() {
        return Err(format!(
            "the build finished but {} does not exist (is CARGO_TARGET_DIR set differently for cargo?)",
            shoal.display()
        ));
    }
    Ok(shoal)
}

/// The task: build, run every experiment and the Monte-Carlo sweep, write the report. Only
/// simulated quantities are written, so the files change only when results do.
pub(crate) fn paper(root: &Path) -> Result<(), String> {
    let shoal = build_shoal(root)?;
    let mut runs = Vec::new();
    for experiment in EXPERIMENTS {
        runs.extend(run_experiment(
            root,
            &shoal,
            experiment,
            "docs/results",
            false,
        )?);
    }
    let results = Results { runs };
    // The Monte-Carlo sweep, from scratch (a folder of an earlier build would be refused).
    let sweep_dir = target_dir(root).join("paper/monte-carlo");
    if sweep_dir.exists() {
        fs::remove_dir_all(&sweep_dir)
            .map_err(|e| format!("cannot clear {}: {e}", sweep_dir.display()))?;
    }
    let sweep_arg = sweep_dir.display().to_string();
    shoal_command(
        root,
        &shoal,
        &["sweep", monte_carlo::SWEEP, "--out", &sweep_arg],
    )?;
    let summary_dir = root.join("docs/results/monte-carlo");
    if summary_dir.exists() {
        fs::remove_dir_all(&summary_dir)
            .map_err(|e| format!("cannot clear {}: {e}", summary_dir.display()))?;
    }
    shoal_command(
        root,
        &shoal,
        &["summarize", &sweep_arg, "--out", "docs/results/monte-carlo"],
    )?;
    let summary = monte_carlo::Summary::read(&summary_dir.join("summary.json"))?;
    let report = results_md(&results, &summary)?;
    write(&root.join("docs/results.md"), &report)?;
    eprintln!("wrote docs/results.md, docs/results/<scenario>/ and docs/results/monte-carlo/");
    Ok(())
}

/// `cargo xtask timing`: the wall-clock figures of every experiment on this machine, into
/// docs/results/timing.md (the runs themselves go under target/, not into docs/).
pub(crate) fn timing(root: &Path) -> Result<(), String> {
    let shoal = build_shoal(root)?;
    let out = target_dir(root).join("paper/timing");
    let out_arg = out.strip_prefix(root).unwrap_or(&out).display().to_string();
    let mut runs = Vec::new();
    for experiment in EXPERIMENTS {
        runs.extend(run_experiment(root, &shoal, experiment, &out_arg, true)?);
    }
    write(
        &root.join("docs/results/timing.md"),
        &timing_md(&Results { runs }),
    )?;
    eprintln!("wrote docs/results/timing.md");
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

// ---------------------------------------------------------------------------------------------
// Formatting

fn num(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".to_string()
    }
}

fn opt(x: Option<f64>, decimals: usize) -> String {
    x.map_or("—".to_string(), |x| num(x, decimals))
}

/// A Markdown table; every column but the first `left` is right-aligned.
fn table(headers: &[&str], left: usize, rows: &[Vec<String>]) -> String {
    let mut s = format!("| {} |\n|", headers.join(" | "));
    for i in 0..headers.len() {
        s += if i < left { " --- |" } else { " ---: |" };
    }
    s.push('\n');
    for row in rows {
        let _ = writeln!(s, "| {} |", row.join(" | "));
    }
    s
}

fn outcome(run: &Run) -> String {
    if run.reached() {
        "reached".to_string()
    } else {
        format!("**{}**", run.outcome)
    }
}

fn figure(s: &mut String, alt: &str, path: &str) {
    let _ = writeln!(s, "![{alt}](results/{path})\n");
}

fn verdict_block(s: &mut String, claims: &[Claim]) {
    let verdict = overall(claims);
    let _ = writeln!(s, "**Verdict: {}.**\n", verdict.label());
    for c in claims {
        let _ = writeln!(s, "- *{}* — {}: {}", c.claim, c.verdict.label(), c.finding);
    }
    s.push('\n');
}

fn leader_heading(run: &Run) -> f64 {
    run.leader().map_or(f64::NAN, |v| v.heading_change_deg)
}

fn leader_heading_total(run: &Run) -> f64 {
    run.leader()
        .map_or(f64::NAN, |v| v.heading_change_total_deg)
}

fn leader_path(run: &Run) -> f64 {
    run.leader().map_or(f64::NAN, |v| v.path_length_m)
}

fn single_row(label: &str, r: &Run) -> Vec<String> {
    vec![
        label.to_string(),
        outcome(r),
        num(r.min_obstacle_clearance_m, 2),
        if r.reached() {
            num(r.sim_time_s, 1)
        } else {
            format!("— ({} s run)", num(r.sim_time_s, 1))
        },
        num(leader_path(r), 1),
        num(leader_heading(r), 1),
        num(leader_heading_total(r), 1),
    ]
}

const SINGLE_HEADERS: &[&str] = &[
    "",
    "outcome",
    "min obstacle distance (m)",
    "time to goal (s)",
    "path length (m)",
    "smoothness: heading change while avoiding (deg)",
    "total heading change (deg)",
];

fn formation_row(label: &str, r: &Run) -> Vec<String> {
    vec![
        label.to_string(),
        outcome(r),
        opt(r.mean_formation_deviation_m, 2),
        opt(r.peak_delta(), 2),
        num(r.time_delta_at_least(RECOVERY_THRESHOLD_M), 1),
        opt(r.formation_recovery_time_s, 1),
        format!(
            "{} / {}",
            r.recovery_episodes_s.len(),
            opt(r.recovery_episodes_s.iter().copied().reduce(f64::max), 1)
        ),
        opt(r.final_formation_deviation_m, 2),
        format!(
            "{} / {}",
            opt(r.min_inter_vehicle_distance_m, 1),
            opt(r.max_inter_vehicle_distance_m, 1)
        ),
        num(r.min_obstacle_clearance_m, 2),
    ]
}

const FORMATION_HEADERS: &[&str] = &[
    "",
    "outcome",
    "mean deviation δ (m)",
    "peak δ (m)",
    "time with δ ≥ 7.5 m (s)",
    "recovery time (s)",
    "recovery episodes: count / longest (s)",
    "final δ (m)",
    "min / max inter-vehicle distance (m)",
    "min obstacle distance (m)",
];

// ---------------------------------------------------------------------------------------------
// results.md

const INTRO: &str = "\
# Results: the paper's experiments, re-run

This file is generated by `cargo xtask paper` from the scenarios in `scenarios/`; do not edit it
by hand. For each experiment of the paper's §3 it states the paper's claim in our words, our
numbers, the figures, and a verdict computed from the numbers by fixed rules (written down in
`xtask/src/paper/verdict.rs` and summarised below). Scenarios and baselines are not tuned to make
a claim come out; where a claim does not reproduce, the numbers say so.

Every number here is simulated, so re-running the task gives this file byte for byte.
Wall-clock figures (planner compute time per decision, run time, real-time factor) depend on
the machine and are in [results/timing.md](results/timing.md) instead, written by
`cargo xtask timing` alone. Each experiment's
folder `results/<scenario>/` holds `comparison.json`, `comparison.md`, `comparison.svg` and,
per algorithm, `metrics.json`, `figure.svg` and `deviation.svg`; the per-run
`trajectory.csv` files are not kept and are written again by the command the task runs:
`shoal compare scenarios/<scenario>.ron --algorithms <list> --out docs/results/<scenario>
--no-timing`.

";

fn rules_md() -> String {
    format!(
        "\
## How the verdicts are decided

- A run *reached* when every vehicle arrived at its goal and nothing touched anything. A run
  that did not reach (collision, timeout, stuck) counts against its algorithm: \"the proposed
  method does better than X\" holds against a failed X when the proposed run reached, and never
  holds when the proposed run itself failed.
- A claim checked over several scenes is *reproduced* when it holds in every scene, *not
  reproduced* when it holds in none, *partly* otherwise; a section is reproduced when all its
  claims are, not reproduced when none is even partly, partly otherwise.
- Better means strictly better: a tie (for example two recovery times of 0 s) is not faster.
- Safety distance D_min = {d} m; recovery threshold {t} m; two clearances are comparable when
  the smaller is at least {c:.0} % of the larger.
- Smoothness is the paper's: total heading change while the vehicle was avoiding obstacles (the
  leader's, for a group). The paper's \"runtime\" is read as the time to reach the goal; the
  planner's compute time per decision is in [results/timing.md](results/timing.md).
- Recovery time is the paper's: from the moment the last vehicle ends its avoidance until
  δ < {t} m, for the last avoidance episode (0 s when δ was already below the threshold; none
  when it never recovered). Peak δ and the time spent with δ ≥ {t} m are added because the
  recovery time alone is often 0 s.

",
        d = num(SAFETY_DISTANCE_M, 0),
        t = num(RECOVERY_THRESHOLD_M, 1),
        c = COMPARABLE_CLEARANCE_RATIO * 100.0
    )
}

const TIMING_NOTE: &str = "The planner's compute time per decision is a wall-clock figure: it is in \
                           [results/timing.md](results/timing.md).\n\n";

struct Section {
    title: &'static str,
    anchor: &'static str,
    claims: Vec<Claim>,
    body: String,
}

fn results_md(results: &Results, mc: &monte_carlo::Summary) -> Result<String, String> {
    let (body, claims) = monte_carlo::section(mc)?;
    let sections = vec![
        table_1(results)?,
        table_2(results)?,
        table_5(results)?,
        waterway(results)?,
        table_6(results)?,
        table_7(results)?,
        five(results)?,
        Section {
            title: "Monte-Carlo: 200 random fields per group size",
            anchor: "monte-carlo-200-random-fields-per-group-size",
            claims,
            body,
        },
    ];
    let mut s = INTRO.to_string();
    s += "## Summary\n\n";
    let rows: Vec<Vec<String>> = sections
        .iter()
        .map(|sec| {
            vec![
                format!("[{}](#{})", sec.title, sec.anchor),
                overall(&sec.claims).label().to_string(),
            ]
        })
        .collect();
    s += &table(&["experiment", "verdict"], 2, &rows);
    s.push('\n');
    s += &rules_md();
    for sec in sections {
        let _ = writeln!(s, "## {}\n", sec.title);
        s += &sec.body;
        verdict_block(&mut s, &sec.claims);
    }
    Ok(s)
}

fn table_1(results: &Results) -> Result<Section, String> {
    let runs = results.all(SINGLE_SCENES, "proposed")?;
    let mut s = String::from(
        "The paper (§3.1, Fig. 9, Table 1) runs one AUV at a constant 1.5 m/s with the proposed \
         planner through four scenes (discrete obstacles, obstacles of different types, a \
         complex field, a seamount) and reports that it crosses every one of them while keeping \
         an adequate safety distance from the obstacles.\n\n",
    );
    let rows: Vec<Vec<String>> = runs.iter().map(|r| single_row(&r.scenario, r)).collect();
    let mut headers = SINGLE_HEADERS.to_vec();
    headers[0] = "scene";
    s += &table(&headers, 2, &rows);
    s.push('\n');
    s += TIMING_NOTE;
    for r in &runs {
        figure(
            &mut s,
            &format!("{}: proposed", r.scenario),
            &format!("{}/proposed/figure.svg", r.scenario),
        );
    }
    Ok(Section {
        title: "Table 1: one vehicle, four scenes",
        anchor: "table-1-one-vehicle-four-scenes",
        claims: vec![verdict::single_vehicle_safety(&runs)],
        body: s,
    })
}

fn table_2(results: &Results) -> Result<Section, String> {
    let scene = "single-discrete";
    let p = results.get(scene, "proposed")?;
    let a = results.get(scene, "apf")?;
    let r = results.get(scene, "rrt")?;
    let mut s = String::from(
        "The paper (§3.1, Fig. 10, Table 2) compares the proposed planner with an artificial \
         potential field (APF) and RRT in the discrete-obstacle scene: with comparable safety \
         distances, the proposed planner gives a smoother path and a shorter runtime than APF, \
         and RRT, being random, gives a more tortuous path.\n\n",
    );
    let rows = vec![
        single_row("proposed", p),
        single_row("apf", a),
        single_row("rrt", r),
    ];
    let mut headers = SINGLE_HEADERS.to_vec();
    headers[0] = "algorithm";
    s += &table(&headers, 2, &rows);
    s.push('\n');
    for run in [p, a, r] {
        if !run.reached() {
            let _ = writeln!(s, "{}: {}.\n", run.algorithm, run.outcome_detail);
        }
    }
    s += TIMING_NOTE;
    figure(
        &mut s,
        "single-discrete: proposed vs APF vs RRT",
        "single-discrete/comparison.svg",
    );
    Ok(Section {
        title: "Table 2: proposed vs APF vs RRT, one vehicle",
        anchor: "table-2-proposed-vs-apf-vs-rrt-one-vehicle",
        claims: verdict::single_vehicle_comparison(p, a, r),
        body: s,
    })
}

fn formation_table(s: &mut String, runs: &[&Run], by_scene: bool) {
    let rows: Vec<Vec<String>> = runs
        .iter()
        .map(|r| {
            let label = if by_scene {
                r.scenario.clone()
            } else {
                format!("{} / {}", r.scenario, r.algorithm)
            };
            formation_row(&label, r)
        })
        .collect();
    let mut headers = FORMATION_HEADERS.to_vec();
    headers[0] = if by_scene {
        "scene"
    } else {
        "scene / algorithm"
    };
    *s += &table(&headers, 2, &rows);
    s.push('\n');
    for r in runs.iter().filter(|r| !r.reached()) {
        let _ = writeln!(
            s,
            "{} / {}: {}.\n",
            r.scenario, r.algorithm, r.outcome_detail
        );
    }
}

fn table_5(results: &Results) -> Result<Section, String> {
    let runs = results.all(FORMATION_SCENES, "proposed")?;
    let mut s = String::from(
        "The paper (§3.2.1, Figs. 12-14, Table 5) runs three AUVs in the triangle formation with \
         the proposed method through a discrete field, a simple scene (one large obstacle) and a \
         complex scene, and reports a small mean formation deviation and a short recovery time \
         after the avoidance: the group avoids the obstacles while keeping its formation.\n\n",
    );
    formation_table(&mut s, &runs, true);
    for r in &runs {
        figure(
            &mut s,
            &format!("{}: proposed", r.scenario),
            &format!("{}/proposed/figure.svg", r.scenario),
        );
        figure(
            &mut s,
            &format!("{}: proposed, formation deviation", r.scenario),
            &format!("{}/proposed/deviation.svg", r.scenario),
        );
    }
    Ok(Section {
        title: "Table 5: three vehicles in formation, three scenes",
        anchor: "table-5-three-vehicles-in-formation-three-scenes",
        claims: vec![verdict::formation_keeps_and_recovers(
            &runs,
            "the group reaches the goal without collision, with a mean deviation below 7.5 m and a finite recovery time, in every scene",
        )],
        body: s,
    })
}

/// A section of the waterway, by the leader's x.
fn waterway_section(x: f64) -> &'static str {
    const SECTIONS: &[(f64, &str)] = &[
        (0.0, "open water before the mouth"),
        (150.0, "60 m section"),
        (300.0, "40 m section"),
        (420.0, "first 28 m section"),
        (540.0, "23 m section"),
        (WATERWAY_EXIT_X, "last 28 m section"),
    ];
    SECTIONS
        .iter()
        .find(|(end, _)| x < *end)
        .map_or("past the exit", |(_, name)| name)
}

fn waterway(results: &Results) -> Result<Section, String> {
    let r = results.get(WATERWAY, "proposed")?;
    let mut s = String::from(
        "The paper (§3.2.1, Figs. 15-16) sends the triangle through a waterway of five sections \
         60, 40, 28, 23 and 28 m wide and describes the stages: (a) the triangle passes the 60 m \
         section, the followers starting to avoid when the walls come within their threshold; \
         (b) in the 40 m section both followers avoid and the formation compresses, and the \
         leader, finding the width ahead narrower than the formation's minimum compressible \
         width, commands the inline formation and keeps 10 m from the walls; (c) in the column \
         the followers track the leader's trajectory points; (d) once the leader's sonar is \
         clear it heads for the goal and, after 40 s, commands the triangle again; (e) the group \
         reaches the goal in the original formation.\n\n",
    );
    let exit_t = r.time_leader_passes(WATERWAY_EXIT_X);
    s += "Formation switches (the leader's position when it commanded them):\n\n";
    let rows: Vec<Vec<String>> = r
        .formation_switches
        .iter()
        .map(|sw| {
            let x = r.leader_x_at(sw.t);
            vec![
                num(sw.t, 1),
                format!("{} → {}", sw.from, sw.to),
                opt(x, 1),
                x.map_or("—", waterway_section).to_string(),
                opt(r.time_to_delta_below(sw.t, RECOVERY_THRESHOLD_M), 1),
            ]
        })
        .collect();
    s += &table(
        &[
            "t (s)",
            "switch",
            "leader x (m)",
            "where",
            "then δ < 7.5 m after (s)",
        ],
        2,
        &rows,
    );
    let _ = writeln!(
        s,
        "\nThe leader passed the exit (x = {} m) at t = {} s.\n",
        num(WATERWAY_EXIT_X, 0),
        opt(exit_t, 1)
    );
    s += "Behaviours (seconds in each) and figures per vehicle:\n\n";
    let names = [
        "move_to_goal",
        "avoid_obstacle",
        "keep",
        "follow",
        "reform",
        "hold",
    ];
    let rows: Vec<Vec<String>> = r
        .vehicles
        .iter()
        .map(|v| {
            let mut row = vec![format!("{} ({})", v.id, v.role)];
            row.extend(names.iter().map(|b| num(v.time_in(b), 1)));
            row.push(num(v.path_length_m, 1));
            row.push(num(v.min_obstacle_clearance_m, 2));
            row
        })
        .collect();
    let mut headers = vec!["vehicle"];
    headers.extend(names);
    headers.extend(["path length (m)", "min obstacle distance (m)"]);
    s += &table(&headers, 1, &rows);
    s.push('\n');
    formation_table(&mut s, &[r], true);
    figure(
        &mut s,
        "narrow waterway: proposed",
        "narrow-waterway/proposed/figure.svg",
    );
    figure(
        &mut s,
        "narrow waterway: formation deviation and behaviours",
        "narrow-waterway/proposed/deviation.svg",
    );
    Ok(Section {
        title: "Narrow waterway: formation change and following",
        anchor: "narrow-waterway-formation-change-and-following",
        claims: verdict::narrow_waterway(r),
        body: s,
    })
}

fn comparison_figures(s: &mut String, what: &str) {
    for scene in FORMATION_SCENES {
        figure(
            s,
            &format!("{scene}: {what}"),
            &format!("{scene}/comparison.svg"),
        );
    }
}

fn table_6(results: &Results) -> Result<Section, String> {
    let pairs = results.pairs(FORMATION_SCENES, "apf")?;
    let mut s = String::from(
        "The paper (§3.2.2, Fig. 17, Table 6) compares the proposed method with the formation \
         APF: the proposed method keeps a smaller mean formation deviation and recovers the \
         formation faster after the avoidance.\n\n",
    );
    let runs: Vec<&Run> = pairs.iter().flat_map(|(p, a)| [*p, *a]).collect();
    formation_table(&mut s, &runs, false);
    s += "The figures show the split runs too (Table 7).\n\n";
    comparison_figures(&mut s, "proposed vs APF vs split");
    Ok(Section {
        title: "Table 6: proposed vs formation APF",
        anchor: "table-6-proposed-vs-formation-apf",
        claims: verdict::formation_vs_apf(&pairs),
        body: s,
    })
}

fn table_7(results: &Results) -> Result<Section, String> {
    let pairs = results.pairs(FORMATION_SCENES, "split")?;
    let mut s = String::from(
        "The paper (§3.2.2, Fig. 18, Table 7) compares the proposed method with formation split \
         (each vehicle avoids on its own and the group regroups after), using inter-vehicle \
         distances since split has no formation to deviate from: split lets the vehicles drift \
         far apart (risking the communication links) and needs a long time to regroup, while the \
         proposed method keeps the distances near their formation values, stays safe and \
         recovers quickly. The paper does not say which scene; we run all three formation \
         scenes.\n\n",
    );
    let rows: Vec<Vec<String>> = pairs
        .iter()
        .flat_map(|(p, sp)| [*p, *sp])
        .map(|r| {
            vec![
                format!("{} / {}", r.scenario, r.algorithm),
                outcome(r),
                opt(r.min_inter_vehicle_distance_m, 1),
                opt(r.max_inter_vehicle_distance_m, 1),
                opt(r.formation_recovery_time_s, 1),
                opt(r.peak_delta(), 2),
                opt(r.mean_formation_deviation_m, 2),
                num(r.min_obstacle_clearance_m, 2),
            ]
        })
        .collect();
    s += &table(
        &[
            "scene / algorithm",
            "outcome",
            "min inter-vehicle distance (m)",
            "max inter-vehicle distance (m)",
            "recovery time (s)",
            "peak δ (m)",
            "mean δ (m)",
            "min obstacle distance (m)",
        ],
        2,
        &rows,
    );
    s.push('\n');
    s += "The triangle's desired inter-vehicle distances are 25, 25 and 30 m. The figures are \
          those of Table 6.\n\n";
    Ok(Section {
        title: "Table 7: proposed vs formation split",
        anchor: "table-7-proposed-vs-formation-split",
        claims: verdict::formation_vs_split(&pairs),
        body: s,
    })
}

fn five(results: &Results) -> Result<Section, String> {
    let runs = results.all(FIVE_SCENES, "proposed")?;
    let mut s = String::from(
        "The paper (§3.2.3, Figs. 19-21) grows the group to five AUVs, with the three-AUV \
         parameters unchanged, in the simple and the complex scene, and reports that the method \
         still performs well: it scales.\n\n",
    );
    formation_table(&mut s, &runs, true);
    for r in &runs {
        figure(
            &mut s,
            &format!("{}: proposed", r.scenario),
            &format!("{}/comparison.svg", r.scenario),
        );
        figure(
            &mut s,
            &format!("{}: proposed, formation deviation", r.scenario),
            &format!("{}/proposed/deviation.svg", r.scenario),
        );
    }
    Ok(Section {
        title: "Five vehicles: scalability",
        anchor: "five-vehicles-scalability",
        claims: vec![verdict::formation_keeps_and_recovers(
            &runs,
            "five vehicles reach the goal without collision, with a mean deviation below 7.5 m and a finite recovery time, in both scenes",
        )],
        body: s,
    })
}

// ---------------------------------------------------------------------------------------------
// timing.md

fn timing_md(results: &Results) -> String {
    let mut s = String::from(
        "# Timing (this machine, not deterministic)\n\n\
         Wall-clock figures of the last `cargo xtask timing` run: they change from run to run and \
         machine to machine, so they are kept out of [../results.md](../results.md). Planner \
         compute time is the wall-clock time of one decision of a vehicle's pilot (behaviour \
         selection and planning), averaged over the run; the mean and max columns are over the \
         vehicles of the run.\n\n",
    );
    let rows: Vec<Vec<String>> = results
        .runs
        .iter()
        .map(|r| {
            let n = r.vehicles.len().max(1) as f64;
            let mean = r
                .vehicles
                .iter()
                .map(|v| v.mean_decision_us.unwrap_or(f64::NAN))
                .sum::<f64>()
                / n;
            let slowest = r
                .vehicles
                .iter()
                .map(|v| v.max_decision_us.unwrap_or(f64::NAN))
                .fold(0.0, f64::max);
            vec![
                r.scenario.clone(),
                r.algorithm.clone(),
                num(mean, 1),
                num(slowest, 0),
                opt(r.wall_time_s, 3),
                opt(r.real_time_factor, 0),
            ]
        })
        .collect();
    s += &table(
        &[
            "scene",
            "algorithm",
            "mean decision (µs)",
            "slowest decision (µs)",
            "run wall time (s)",
            "real-time factor",
        ],
        2,
        &rows,
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(unix)]
    #[test]
    fn a_failing_cli_is_an_error_with_its_message() {
        use std::os::unix::fs::PermissionsExt as _;
        let root = std::env::temp_dir().join(format!("shoal-paper-{}", std::process::id()));
        fs::create_dir_all(&root).unwrap();
        let fake = root.join("shoal");
        fs::write(
            &fake,
            "#!/bin/sh\necho 'error: scenario broken' >&2\nexit 1\n",
        )
        .unwrap();
        fs::set_permissions(&fake, fs::Permissions::from_mode(0o755)).unwrap();
        let experiment = Experiment {
            scenario: "single-discrete",
            algorithms: &["proposed"],
        };
        let error = run_experiment(&root, &fake, &experiment, "out", false).unwrap_err();
        assert!(error.contains("failed"), "{error}");
        assert!(error.contains("error: scenario broken"), "{error}");
        let missing =
            run_experiment(&root, &root.join("nowhere"), &experiment, "out", false).unwrap_err();
        assert!(missing.contains("could not start"), "{missing}");
        fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn tables_are_markdown() {
        let t = table(&["a", "b"], 1, &[vec!["x".to_string(), "1".to_string()]]);
        assert_eq!(t, "| a | b |\n| --- | ---: |\n| x | 1 |\n");
        assert_eq!(waterway_section(200.0), "40 m section");
        assert_eq!(waterway_section(700.0), "past the exit");
    }
}
