//! shoal: run, compare and validate scenarios of cooperative obstacle avoidance for groups of
//! AUVs. Library errors become one readable message and a non-zero exit code here, and only here.

mod algorithms;
mod output;

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use shoal_sim::{Metrics, Observer, Outcome, Recorder, Recording, Scenario, Simulation, Tick};

/// Cooperative obstacle avoidance for groups of AUVs in unknown waters.
#[derive(Debug, Parser)]
#[command(name = "shoal", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run a scenario and write trajectory.csv, metrics.json, figure.svg and deviation.svg.
    Run {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Output folder [default: runs/<scenario name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scenario's seed.
        #[arg(long)]
        seed: Option<u64>,
        /// The algorithm to run (see `shoal algorithms`).
        #[arg(long, default_value = "proposed")]
        algorithm: String,
    },
    /// Run several algorithms on the same scenario and seed; write each run's files, then
    /// comparison.json, comparison.md and comparison.svg.
    Compare {
        /// The scenario file (RON).
        scenario: PathBuf,
        /// Comma-separated algorithm names.
        #[arg(long, value_delimiter = ',', default_value = "proposed,apf")]
        algorithms: Vec<String>,
        /// Output folder [default: runs/<scenario name>/compare/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Override the scenario's seed.
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Parse and validate a scenario file without running it.
    Validate {
        /// The scenario file (RON).
        scenario: PathBuf,
    },
    /// List the algorithms `--algorithm` accepts.
    Algorithms,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            scenario,
            out,
            seed,
            algorithm,
        } => run(&scenario, out, seed, &algorithm),
        Command::Compare {
            scenario,
            algorithms,
            out,
            seed,
        } => compare(&scenario, &algorithms, out, seed),
        Command::Validate { scenario } => validate(&scenario),
        Command::Algorithms => {
            for (name, what) in algorithms::ALGORITHMS {
                println!("{name:<12} {what}");
            }
            Ok(())
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}

fn load(path: &Path, seed: Option<u64>) -> Result<Scenario, String> {
    let mut scenario = Scenario::load(path).map_err(|e| e.to_string())?;
    if let Some(seed) = seed {
        scenario.seed = seed;
        scenario.raw.seed = seed;
    }
    Ok(scenario)
}

fn validate(path: &Path) -> Result<(), String> {
    let scenario = load(path, None)?;
    println!(
        "{}: ok ({} vehicles, {} obstacles, {:.0} s)",
        scenario.name,
        scenario.vehicles.len(),
        scenario.world.obstacles().len(),
        scenario.duration_s
    );
    Ok(())
}

/// A recorder that also drives a progress bar (drawn only on a terminal).
struct WithProgress<'r, 's> {
    recorder: &'r mut Recorder<'s>,
    bar: ProgressBar,
}

impl Observer for WithProgress<'_, '_> {
    fn on_tick(&mut self, tick: &Tick<'_>) {
        self.recorder.on_tick(tick);
        if tick.step.is_multiple_of(200) {
            self.bar.set_position(tick.time_s as u64);
        }
    }

    fn on_finish(&mut self, outcome: &Outcome) {
        self.recorder.on_finish(outcome);
        self.bar.finish_and_clear();
    }
}

/// Runs `algorithm` on `scenario`, returning the recording and the wall-clock time.
pub(crate) fn simulate(
    scenario: &Scenario,
    algorithm: &str,
    progress: bool,
) -> Result<(Recording, f64), String> {
    let pilots = algorithms::pilots(algorithm, scenario)?;
    let mut sim =
        Simulation::new(scenario, pilots).map_err(|e| format!("{}: {e}", scenario.name))?;
    let mut recorder = Recorder::new(scenario);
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
    let started = Instant::now();
    {
        let mut observer = WithProgress {
            recorder: &mut recorder,
            bar,
        };
        sim.run(&mut observer);
    }
    let wall = started.elapsed().as_secs_f64();
    Ok((recorder.into_recording(), wall))
}

/// Writes the four files of a run into `dir`.
pub(crate) fn write_run(
    dir: &Path,
    scenario: &Scenario,
    algorithm: &str,
    recording: &Recording,
    metrics: &Metrics,
) -> Result<(), String> {
    output::write_atomic(
        &dir.join("trajectory.csv"),
        &output::trajectory_csv(recording)?,
    )?;
    output::write_atomic(&dir.join("metrics.json"), &output::metrics_json(metrics)?)?;
    let scene = shoal_report::SceneOptions {
        algorithm: algorithm.to_string(),
        ..Default::default()
    };
    output::write_atomic(
        &dir.join("figure.svg"),
        shoal_report::scene_svg(scenario, recording, &scene).as_bytes(),
    )?;
    let dev = shoal_report::DeviationOptions {
        algorithm: algorithm.to_string(),
    };
    output::write_atomic(
        &dir.join("deviation.svg"),
        shoal_report::deviation_svg(scenario, recording, &dev).as_bytes(),
    )?;
    Ok(())
}

fn run(
    path: &Path,
    out: Option<PathBuf>,
    seed: Option<u64>,
    algorithm: &str,
) -> Result<(), String> {
    let scenario = load(path, seed)?;
    let dir = out.unwrap_or_else(|| Path::new("runs").join(&scenario.name));
    let (recording, wall) = simulate(&scenario, algorithm, true)?;
    let metrics = Metrics::new(&scenario, algorithm, &recording, wall);
    write_run(&dir, &scenario, algorithm, &recording, &metrics)?;
    println!("{}", shoal_report::summary_table(&metrics));
    println!(
        "wrote {}/{{trajectory.csv, metrics.json, figure.svg, deviation.svg}}",
        dir.display()
    );
    Ok(())
}

fn compare(
    path: &Path,
    algorithms: &[String],
    out: Option<PathBuf>,
    seed: Option<u64>,
) -> Result<(), String> {
    let scenario = load(path, seed)?;
    if algorithms.is_empty() {
        return Err("--algorithms: name at least one algorithm".to_string());
    }
    // Fail before running anything if a name is wrong or does not fit the scenario.
    for algorithm in algorithms {
        algorithms::pilots(algorithm, &scenario)?;
    }
    let dir = out.unwrap_or_else(|| Path::new("runs").join(&scenario.name).join("compare"));
    // Each run is independent and deterministic, so they can run side by side.
    let results: Vec<Result<(Recording, f64), String>> = std::thread::scope(|scope| {
        let handles: Vec<_> = algorithms
            .iter()
            .map(|a| scope.spawn(|| simulate(&scenario, a, false)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|_| Err("a run panicked".to_string()))
            })
            .collect()
    });
    let mut metrics = Vec::with_capacity(algorithms.len());
    let mut runs = Vec::with_capacity(algorithms.len());
    for (algorithm, result) in algorithms.iter().zip(results) {
        let (recording, wall) = result?;
        let m = Metrics::new(&scenario, algorithm, &recording, wall);
        write_run(&dir.join(algorithm), &scenario, algorithm, &recording, &m)?;
        metrics.push(m);
        runs.push((algorithm.clone(), recording));
    }
    let mut json = serde_json::to_vec_pretty(&metrics).map_err(|e| e.to_string())?;
    json.push(b'\n');
    output::write_atomic(&dir.join("comparison.json"), &json)?;
    let table = shoal_report::comparison_markdown(&metrics);
    output::write_atomic(&dir.join("comparison.md"), table.as_bytes())?;
    output::write_atomic(
        &dir.join("comparison.svg"),
        shoal_report::comparison_svg(&scenario, &runs).as_bytes(),
    )?;
    println!("{table}");
    println!(
        "wrote {}/{{comparison.json, comparison.md, comparison.svg}} and one folder per algorithm",
        dir.display()
    );
    Ok(())
}
