//! `run`, `compare` and `validate`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressStyle};
use shoal_sim::{
    Algorithms, DecisionDetail, DecisionLog, Metrics, Observer, Outcome, Recorder, Recording,
    Scenario, Simulation, Tick,
};

use crate::{Exit, Failure, ScenarioFlags, output, sweeping};

/// Reads and validates a scenario with the command line's overrides.
pub(crate) fn load(path: &Path, flags: &ScenarioFlags) -> Result<Scenario, Failure> {
    let overrides = flags.overrides()?;
    Scenario::load_with(path, &overrides).map_err(|e| Failure::input(e.to_string()))
}

/// Says so when `--seed` was given but nothing the run does draws from it.
fn note_idle_seed(scenario: &Scenario, flags: &ScenarioFlags, algorithms: &[&str]) {
    if flags.seed.is_some() && scenario.seeded_parts().is_empty() && !algorithms.contains(&"rrt") {
        eprintln!(
            "note: nothing in {} draws from the seed (no sonar noise, comms loss, varying current \
             or world with seed_from_run), so --seed gives the same run as any other seed",
            scenario.origin
        );
    }
}

/// Makes sure `dir` can be written before hours are spent simulating into it.
pub(crate) fn check_out_dir(dir: &Path) -> Result<(), Failure> {
    std::fs::create_dir_all(dir)
        .map_err(|e| Failure::input(format!("--out {}: cannot create: {e}", dir.display())))?;
    let probe = dir.join(format!(".shoal-probe-{}", std::process::id()));
    std::fs::write(&probe, b"")
        .map_err(|e| Failure::input(format!("--out {}: cannot write there: {e}", dir.display())))?;
    let _ = std::fs::remove_file(probe);
    Ok(())
}

/// A recorder that also keeps the decisions for the replay and drives a progress bar (drawn
/// only on a terminal).
struct WithProgress<'r, 's> {
    recorder: &'r mut Recorder<'s>,
    decisions: &'r mut DecisionLog,
    bar: ProgressBar,
}

impl Observer for WithProgress<'_, '_> {
    fn on_tick(&mut self, tick: &Tick<'_>) {
        self.recorder.on_tick(tick);
        if tick.step.is_multiple_of(200) {
            self.bar.set_position(tick.time_s as u64);
        }
    }

    fn on_decision(&mut self, decision: &DecisionDetail<'_>) {
        self.decisions.note(decision);
    }

    fn on_finish(&mut self, outcome: &Outcome) {
        self.recorder.on_finish(outcome);
        self.bar.finish_and_clear();
    }
}

/// One finished run.
pub(crate) struct Finished {
    /// Its figures, with a thinned copy of the frames.
    pub(crate) recording: Recording,
    pub(crate) metrics: Metrics,
    /// What each vehicle knew and chose, at the recording rate, for the replay.
    pub(crate) decisions: DecisionLog,
    /// Its `trajectory.csv`, written as it ran, waiting to be moved into place.
    pub(crate) trajectory: output::Staged,
}

/// Runs `algorithm` on `scenario`, writing its trajectory into `dir` as it goes; `timed` keeps
/// the wall-clock figures in its metrics.
pub(crate) fn simulate(
    algorithms: &dyn Algorithms,
    scenario: &Scenario,
    algorithm: &str,
    progress: bool,
    timed: bool,
    dir: &Path,
) -> Result<Finished, Failure> {
    let built = algorithms
        .build(algorithm, scenario)
        .map_err(Failure::input)?;
    let mut sim = Simulation::new(scenario, built.pilots)
        .map_err(|e| Failure::input(format!("{}: {e}", scenario.name)))?;
    let mut stream = output::TrajectoryStream::create(dir).map_err(Failure::failed)?;
    let mut recorder = Recorder::streaming(scenario, &mut stream);
    let bar = if progress {
        ProgressBar::new(scenario.duration_s as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} s simulated")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_message(format!("{} ({algorithm})", scenario.name));
    let mut decisions = DecisionLog::at_record_rate(scenario);
    let started = Instant::now();
    {
        let mut observer = WithProgress {
            recorder: &mut recorder,
            decisions: &mut decisions,
            bar,
        };
        sim.run(&mut observer);
    }
    let wall = started.elapsed().as_secs_f64();
    let recording = recorder.into_recording();
    let trajectory = stream.finish().map_err(Failure::failed)?;
    let mut metrics = Metrics::new(scenario, algorithm, &recording, timed.then_some(wall));
    metrics.provenance.parameters = built.parameters;
    Ok(Finished {
        recording,
        metrics,
        decisions,
        trajectory,
    })
}

/// Writes the six files of a run into `dir`, as one set (see [`output::FileSet`]):
/// `trajectory` already written as the run went; the replay shows what the vehicles knew when
/// `decisions` were kept.
pub(crate) fn write_run(
    dir: &Path,
    scenario: &Scenario,
    run: shoal_report::ReplayRun<'_>,
    metrics: &Metrics,
    trajectory: output::Staged,
) -> Result<(), String> {
    let (algorithm, recording) = (run.algorithm, run.recording);
    let mut files = output::FileSet::default();
    files.add_staged(trajectory);
    files.add("metrics.json", output::metrics_json(metrics)?);
    files.add("world.json", output::world_json(scenario)?);
    let scene = shoal_report::SceneOptions {
        algorithm: algorithm.to_string(),
        ..Default::default()
    };
    files.add(
        "figure.svg",
        shoal_report::scene_svg(scenario, recording, &scene).into_bytes(),
    );
    let dev = shoal_report::DeviationOptions {
        algorithm: algorithm.to_string(),
    };
    files.add(
        "deviation.svg",
        shoal_report::deviation_svg(scenario, recording, &dev).into_bytes(),
    );
    files.add(
        "replay.html",
        shoal_report::comparison_html(scenario, &[run]).into_bytes(),
    );
    files.commit(dir)
}

/// Makes sure `dir` can be written, and locks it against a second run writing into it.
fn claim_out_dir(dir: &Path) -> Result<output::OutLock, Failure> {
    check_out_dir(dir)?;
    output::OutLock::acquire(dir)
        .map_err(|e| Failure::input(format!("--out {}: {e}", dir.display())))
}

pub(crate) fn run(
    algorithms: &dyn Algorithms,
    path: &Path,
    out: Option<PathBuf>,
    algorithm: &str,
    flags: &ScenarioFlags,
    timed: bool,
) -> Result<Exit, Failure> {
    let scenario = load(path, flags)?;
    note_idle_seed(&scenario, flags, &[algorithm]);
    // A wrong name fails now, before the output folder is touched.
    algorithms
        .build(algorithm, &scenario)
        .map_err(Failure::input)?;
    let dir = out.unwrap_or_else(|| Path::new("runs").join(&scenario.name));
    let _lock = claim_out_dir(&dir)?;
    let run = simulate(algorithms, &scenario, algorithm, true, timed, &dir)?;
    let replay = shoal_report::ReplayRun {
        algorithm,
        recording: &run.recording,
        detail: &run.metrics.outcome_detail,
        decisions: Some(&run.decisions),
    };
    write_run(&dir, &scenario, replay, &run.metrics, run.trajectory).map_err(Failure::failed)?;
    say!("{}", shoal_report::summary_table(&run.metrics));
    say!(
        "wrote {}/{{trajectory.csv, metrics.json, world.json, figure.svg, deviation.svg, replay.html}}",
        dir.display()
    );
    if run.metrics.outcome == "reached" {
        Ok(Exit::Done)
    } else {
        eprintln!(
            "the run did not reach its goal: {} (exit code 3)",
            run.metrics.outcome_detail
        );
        Ok(Exit::NotReached)
    }
}

pub(crate) fn compare(
    algorithms: &dyn Algorithms,
    path: &Path,
    names: &[String],
    out: Option<PathBuf>,
    flags: &ScenarioFlags,
    timed: bool,
) -> Result<Exit, Failure> {
    let scenario = load(path, flags)?;
    if names.is_empty() {
        return Err(Failure::input("--algorithms: name at least one algorithm"));
    }
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    note_idle_seed(&scenario, flags, &refs);
    // Fail before running anything if a name is wrong or does not fit the scenario.
    for (i, algorithm) in names.iter().enumerate() {
        if names[..i].contains(algorithm) {
            return Err(Failure::input(format!(
                "--algorithms: `{algorithm}` is listed twice"
            )));
        }
        algorithms
            .build(algorithm, &scenario)
            .map_err(Failure::input)?;
    }
    let dir = out.unwrap_or_else(|| Path::new("runs").join(&scenario.name).join("compare"));
    let _lock = claim_out_dir(&dir)?;
    // Each run is independent and deterministic, so they can run side by side.
    let results: Vec<Result<Finished, Failure>> = std::thread::scope(|scope| {
        let handles: Vec<_> = names
            .iter()
            .map(|a| {
                let (scenario, folder) = (&scenario, dir.join(a));
                scope.spawn(move || simulate(algorithms, scenario, a, false, timed, &folder))
            })
            .collect();
        handles
            .into_iter()
            .zip(names)
            .map(|(h, a)| {
                h.join().unwrap_or_else(|_| {
                    Err(Failure::failed(format!(
                        "{}: the `{a}` run panicked",
                        scenario.name
                    )))
                })
            })
            .collect()
    });
    let mut metrics = Vec::with_capacity(names.len());
    let mut runs = Vec::with_capacity(names.len());
    // Every run must have finished before anything is written: a failed one leaves no part of
    // the comparison.
    let finished: Vec<Finished> = results.into_iter().collect::<Result<_, _>>()?;
    let mut decisions = Vec::with_capacity(names.len());
    for (algorithm, run) in names.iter().zip(finished) {
        let replay = shoal_report::ReplayRun {
            algorithm,
            recording: &run.recording,
            detail: &run.metrics.outcome_detail,
            decisions: Some(&run.decisions),
        };
        write_run(
            &dir.join(algorithm),
            &scenario,
            replay,
            &run.metrics,
            run.trajectory,
        )
        .map_err(Failure::failed)?;
        metrics.push(run.metrics);
        runs.push((algorithm.clone(), run.recording));
        decisions.push(run.decisions);
    }
    let mut json =
        serde_json::to_vec_pretty(&metrics).map_err(|e| Failure::failed(e.to_string()))?;
    json.push(b'\n');
    let table = shoal_report::comparison_markdown(&metrics);
    let mut files = output::FileSet::default();
    files.add("comparison.json", json);
    files.add("comparison.md", table.clone().into_bytes());
    files.add(
        "comparison.svg",
        shoal_report::comparison_svg(&scenario, &runs).into_bytes(),
    );
    let replays: Vec<shoal_report::ReplayRun<'_>> = runs
        .iter()
        .zip(&metrics)
        .zip(&decisions)
        .map(|(((algorithm, recording), m), d)| shoal_report::ReplayRun {
            algorithm,
            recording,
            detail: &m.outcome_detail,
            decisions: Some(d),
        })
        .collect();
    files.add(
        "comparison.html",
        shoal_report::comparison_html(&scenario, &replays).into_bytes(),
    );
    files.commit(&dir).map_err(Failure::failed)?;
    say!("{table}");
    say!(
        "wrote {}/{{comparison.json, comparison.md, comparison.svg, comparison.html}} and one folder \
         per algorithm",
        dir.display()
    );
    let failed: Vec<String> = metrics
        .iter()
        .filter(|m| m.outcome != "reached")
        .map(|m| format!("{} ({})", m.algorithm, m.outcome))
        .collect();
    if failed.is_empty() {
        Ok(Exit::Done)
    } else {
        eprintln!(
            "not every run reached its goal: {} (exit code 3)",
            failed.join(", ")
        );
        Ok(Exit::NotReached)
    }
}

pub(crate) fn validate(
    algorithms: &dyn Algorithms,
    path: &Path,
    flags: &ScenarioFlags,
) -> Result<Exit, Failure> {
    if let Some(raw) = sweeping::read_sweep_file(path)? {
        let plan = sweeping::plan(
            algorithms,
            raw,
            path,
            &sweeping::GridFlags::default(),
            flags,
        )?;
        say!(
            "{}: ok (sweep: {} scenarios × {} cells × {} algorithms × {} repetitions = {} runs)",
            path.display(),
            plan.bases.len(),
            plan.cells.len(),
            plan.sweep.algorithms.len(),
            plan.sweep.repetitions,
            plan.runs.len()
        );
        return Ok(Exit::Done);
    }
    let scenario = load(path, flags)?;
    for name in scenario.raw.baselines.keys() {
        if !algorithms.list().iter().any(|(n, _)| n == name) {
            return Err(Failure::input(format!(
                "{}: baselines.{name}: no algorithm is called `{name}`; known: {}",
                scenario.origin,
                algorithms
                    .list()
                    .iter()
                    .map(|(n, _)| n.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )));
        }
        algorithms.check(name, &scenario).map_err(Failure::input)?;
    }
    say!(
        "{}: ok ({} vehicles, {} obstacles, {:.0} s)",
        scenario.name,
        scenario.vehicles.len(),
        scenario.world.obstacles().len(),
        scenario.duration_s
    );
    Ok(Exit::Done)
}
