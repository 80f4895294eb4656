//! `sweep` and `summarize`: the flags, the progress bar, the per-run folders and the plots; the
//! sweep itself (plan, shards, records, statistics) is shoal-sweep's.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use shoal_sim::{Algorithms, Metrics, Recording, Scenario};
use shoal_sweep::spec::RawAxis;
use shoal_sweep::summary::{self, METRICS, Rows, Summary};
use shoal_sweep::{Plan, RawSweep, Shard};

use crate::{Exit, Failure, ScenarioFlags, commands, output};

/// The grid, from flags (on top of, or instead of, a sweep file's).
#[derive(Debug, Args, Clone, Default)]
pub(crate) struct GridFlags {
    /// The algorithms, comma-separated [default: the sweep file's, else proposed].
    #[arg(long, value_delimiter = ',')]
    algorithms: Vec<String>,
    /// An axis: `PATH=[V1, V2, ...]` (RON values) or `PATH=(from: A, to: B, step: S)`.
    /// Repeatable; added after the sweep file's axes.
    #[arg(long = "axis", value_name = "PATH=VALUES")]
    axes: Vec<String>,
    /// Runs per cell and algorithm; repetition r runs with seed `--seed + r`
    /// [default: the sweep file's, else 1].
    #[arg(long)]
    repetitions: Option<u64>,
}

/// `shoal sweep`.
#[derive(Debug, Args)]
pub(crate) struct SweepArgs {
    /// A sweep file (RON, with `scenarios: [..]`), or a scenario file whose grid the flags give.
    file: PathBuf,
    /// Output folder [default: runs/sweeps/<sweep name>/].
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    grid: GridFlags,
    /// An override applied to every run, before the axes (`--set sonar.range_sigma=0.5`).
    /// Repeatable.
    #[arg(long = "set", value_name = "PATH=VALUE")]
    set: Vec<String>,
    /// The first repetition's seed [default: the sweep file's, else 0]. Seeds depend on the
    /// repetition only: every algorithm and cell runs the same seeds, so they can be compared
    /// run by run.
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads [default: every core].
    #[arg(long)]
    jobs: Option<usize>,
    /// Run shard I of N (1-based): every N-th run of the plan. Without it the shard is read
    /// from SLURM_ARRAY_TASK_ID (with SLURM_ARRAY_TASK_COUNT, or _MIN/_MAX/_STEP),
    /// JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs) or AWS_BATCH_JOB_ARRAY_INDEX, if set.
    #[arg(long, value_name = "I/N")]
    shard: Option<String>,
    /// The shard count for JOB_COMPLETION_INDEX and AWS_BATCH_JOB_ARRAY_INDEX, which carry
    /// none (or set SHOAL_SHARD_COUNT).
    #[arg(long, value_name = "N")]
    shard_count: Option<u64>,
    /// Also write every run's own files (trajectory.csv, metrics.json, figures) under
    /// <out>/runs/.
    #[arg(long)]
    keep_runs: bool,
    /// Resume a folder whose runs another build of shoal made (by default refused: the
    /// records would mix two versions of the algorithms).
    #[arg(long)]
    allow_other_build: bool,
}

/// `sha256:` of this program's executable: what tells one build from another.
fn build_id() -> Option<String> {
    use sha2::Digest as _;
    let bytes = std::fs::read(std::env::current_exe().ok()?).ok()?;
    let digest = sha2::Sha256::digest(&bytes);
    Some(format!(
        "sha256:{}",
        digest
            .iter()
            .map(|b| format!("{b:02x}"))
            .collect::<String>()
    ))
}

/// `shoal summarize`.
#[derive(Debug, Args)]
pub(crate) struct SummarizeArgs {
    /// Sweep folders (shards of one sweep, or several sweeps), merged by run id.
    #[arg(required = true)]
    dirs: Vec<PathBuf>,
    /// Where to write the summary [default: the first folder].
    #[arg(long)]
    out: Option<PathBuf>,
    /// The metric whose distribution is plotted per algorithm.
    #[arg(long, default_value = "min_obstacle_clearance_m")]
    metric: String,
}

/// The file as a sweep, or `None` when it is a scenario file.
pub(crate) fn read_sweep_file(path: &Path) -> Result<Option<RawSweep>, Failure> {
    let text = Scenario::read_text(path).map_err(|e| Failure::input(e.to_string()))?;
    let origin = path.display().to_string();
    match RawSweep::parse(&text, &origin) {
        Ok(_) if text.len() as u64 > shoal_sweep::MAX_FILE_BYTES => Err(Failure::input(format!(
            "{origin}: a sweep file is at most {} bytes (1 MiB); this one has {}",
            shoal_sweep::MAX_FILE_BYTES,
            text.len()
        ))),
        Ok(raw) => Ok(Some(raw)),
        Err(sweep_error) => match Scenario::parse(&text, &origin) {
            Ok(_) => Ok(None),
            // Neither: report the error of what the file looks like.
            Err(scenario_error) => Err(Failure::input(if text.contains("scenarios") {
                sweep_error.to_string()
            } else {
                scenario_error.to_string()
            })),
        },
    }
}

/// The plan of a sweep file (or of a scenario file, `raw` then being its one-scenario sweep)
/// with the flags' additions.
pub(crate) fn plan(
    algorithms: &dyn Algorithms,
    mut raw: RawSweep,
    path: &Path,
    grid: &GridFlags,
    flags: &ScenarioFlags,
) -> Result<Plan, Failure> {
    if !grid.algorithms.is_empty() {
        raw.algorithms = grid.algorithms.clone();
    }
    if let Some(r) = grid.repetitions {
        raw.repetitions = r;
    }
    if let Some(seed) = flags.seed {
        raw.seed = seed;
    }
    raw.set.extend(flags.set.iter().cloned());
    for a in &grid.axes {
        raw.axes
            .push(RawAxis::from_flag(a).map_err(Failure::input)?);
    }
    if raw.name.is_empty() {
        raw.name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| "sweep".to_string());
    }
    let origin = path.display().to_string();
    let base_dir = path.parent().unwrap_or(Path::new("."));
    let sweep = raw
        .validate(&origin, base_dir)
        .map_err(|e| Failure::input(e.to_string()))?;
    Plan::new(sweep, algorithms).map_err(|e| Failure::input(e.to_string()))
}

/// Writes a kept run's files.
struct KeepRuns {
    dir: PathBuf,
}

impl shoal_sweep::RunSink for KeepRuns {
    fn begin(&self, folder: &str) -> Result<Box<dyn shoal_sweep::KeptRun>, String> {
        let dir = self.dir.join(folder);
        let stream = output::TrajectoryStream::create(&dir)?;
        Ok(Box::new(KeptFiles { dir, stream }))
    }
}

/// One kept run's folder while it runs: its trajectory written as it goes.
struct KeptFiles {
    dir: PathBuf,
    stream: output::TrajectoryStream,
}

impl shoal_sim::record::FrameSink for KeptFiles {
    fn frame(&mut self, frame: &shoal_sim::Frame) {
        self.stream.frame(frame);
    }
}

impl shoal_sweep::KeptRun for KeptFiles {
    fn finish(
        self: Box<Self>,
        scenario: &Scenario,
        recording: &Recording,
        metrics: &Metrics,
    ) -> Result<(), String> {
        let Self { dir, stream } = *self;
        let trajectory = stream.finish()?;
        // A sweep keeps no decisions: its replays show the tracks only.
        let replay = shoal_report::ReplayRun {
            algorithm: &metrics.algorithm,
            recording,
            detail: &metrics.outcome_detail,
            decisions: None,
        };
        commands::write_run(&dir, scenario, replay, metrics, trajectory)
    }
}

/// The sweep's progress bar (drawn only when stderr is a terminal).
struct Bar {
    bar: ProgressBar,
    counts: Mutex<(usize, usize)>,
}

impl shoal_sweep::Progress for Bar {
    fn begin(&self, to_run: usize, _done_before: usize) {
        self.bar.set_length(to_run as u64);
    }

    fn finished(&self, _id: &str, outcome: Result<&str, &str>) {
        let mut c = self.counts.lock().unwrap_or_else(|p| p.into_inner());
        match outcome {
            Ok("reached") => {}
            Ok(_) => c.0 += 1,
            Err(_) => c.1 += 1,
        }
        self.bar
            .set_message(format!("{} not reached, {} errors", c.0, c.1));
        self.bar.inc(1);
    }
}

pub(crate) fn sweep(algorithms: &dyn Algorithms, args: &SweepArgs) -> Result<Exit, Failure> {
    let raw = match read_sweep_file(&args.file)? {
        Some(raw) => raw,
        None => RawSweep::of_scenario(Path::new(
            args.file.file_name().unwrap_or(args.file.as_os_str()),
        )),
    };
    let flags = ScenarioFlags {
        set: args.set.clone(),
        seed: args.seed,
    };
    let plan = plan(algorithms, raw, &args.file, &args.grid, &flags)?;
    let shard = match &args.shard {
        Some(flag) => Shard::parse_flag(flag).map_err(Failure::input)?,
        None => match Shard::from_env(|k| std::env::var(k).ok(), args.shard_count)
            .map_err(Failure::input)?
        {
            Some((shard, from)) => {
                eprintln!("shard {shard} (from {from})");
                shard
            }
            None => Shard::WHOLE,
        },
    };
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| Path::new("runs").join("sweeps").join(&plan.sweep.name));
    commands::check_out_dir(&dir)?;
    let jobs = args.jobs.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    if jobs == 0 {
        return Err(Failure::input("--jobs: at least 1"));
    }
    let keep = KeepRuns {
        dir: dir.join("runs"),
    };
    let options = shoal_sweep::Options {
        jobs,
        shard,
        keep: args.keep_runs.then_some(&keep as &dyn shoal_sweep::RunSink),
        build: build_id(),
        allow_other_build: args.allow_other_build,
    };
    let bar = ProgressBar::new(0);
    bar.set_style(
        ProgressStyle::with_template(
            "{bar:30} {pos}/{len} runs · {msg} · {elapsed_precise} elapsed, ETA {eta}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let progress = Bar {
        bar,
        counts: Mutex::new((0, 0)),
    };
    let report = shoal_sweep::execute(&plan, &dir, algorithms, &options, &progress).map_err(
        |e| match e {
            shoal_sweep::SweepError::Io { .. } | shoal_sweep::SweepError::Threads(_) => {
                Failure::failed(e.to_string())
            }
            _ => Failure::input(e.to_string()),
        },
    )?;
    progress.bar.finish_and_clear();
    let wall = report.wall.as_secs_f64();
    let simulate = report.simulate.as_secs_f64();
    let overhead = (report.setup + report.write).as_secs_f64();
    let not_reached: Vec<String> = report
        .not_reached
        .iter()
        .map(|(o, n)| format!("{o} {n}"))
        .collect();
    say!(
        "sweep {}: {} runs planned{}; {} were done before; ran {} in {:.1} s ({:.2} runs/s on {} threads){}",
        plan.sweep.name,
        report.planned,
        if shard.count > 1 {
            format!(", {} in shard {shard}", report.in_shard)
        } else {
            String::new()
        },
        report.done_before,
        report.ran,
        wall,
        if wall > 0.0 {
            report.ran as f64 / wall
        } else {
            0.0
        },
        jobs,
        if not_reached.is_empty() {
            String::new()
        } else {
            format!("; not reached: {}", not_reached.join(", "))
        }
    );
    if report.ran > 0 && simulate > 0.0 {
        say!(
            "per run: {:.1} ms simulating, {:.2} ms setting up and writing ({:.1} % of the simulation); \
             the {jobs} workers were busy {:.1} % of the time",
            1e3 * simulate / report.ran as f64,
            1e3 * overhead / report.ran as f64,
            100.0 * overhead / simulate,
            100.0 * (simulate + overhead) / (wall * jobs.min(report.ran) as f64)
        );
    }
    say!("records: {}", report.records.display());
    if report.errors.is_empty() {
        Ok(Exit::Done)
    } else {
        for e in &report.errors {
            eprintln!("error: {}: {}", e.id, e.message);
        }
        Err(Failure::failed(format!(
            "{} of {} runs could not be made (listed above); re-run the same command to retry them",
            report.errors.len(),
            report.errors.len() + report.ran
        )))
    }
}

/// A file name part made of `text`'s letters and digits.
fn slug(text: &str) -> String {
    let s: String = text
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c } else { '-' })
        .collect();
    s.trim_matches('-').to_string()
}

pub(crate) fn summarize(args: &SummarizeArgs) -> Result<Exit, Failure> {
    let metric = summary::metric(&args.metric).ok_or_else(|| {
        Failure::input(format!(
            "--metric {}: unknown; choose one of: {}",
            args.metric,
            METRICS
                .iter()
                .map(|m| m.name)
                .collect::<Vec<_>>()
                .join(", ")
        ))
    })?;
    let rows = Rows::load(&args.dirs).map_err(|e| Failure::input(e.to_string()))?;
    let out = args.out.clone().unwrap_or_else(|| args.dirs[0].clone());
    commands::check_out_dir(&out)?;
    let summary = Summary::of(&rows);
    // Named after the sweeps, not their folders, so the same runs give the same page.
    let title = format!("Sweep summary: {}", rows.names.join(", "));
    summary::write(&out, &summary, &title).map_err(|e| Failure::failed(e.to_string()))?;
    let mut written = vec!["summary.md".to_string(), "summary.json".to_string()];
    for scenario in rows.scenarios() {
        for (axis, values) in &rows.axes {
            let by = rows.success_by(&scenario, axis);
            if by.is_empty() {
                continue;
            }
            let numeric: Option<Vec<f64>> = values.iter().map(|v| v.parse::<f64>().ok()).collect();
            let x_of = |v: &str| match &numeric {
                Some(_) => v.parse::<f64>().unwrap_or(0.0),
                None => values.iter().position(|x| x == v).unwrap_or(0) as f64,
            };
            let series: Vec<shoal_report::IntervalSeries> = by
                .iter()
                .map(|(a, points)| shoal_report::IntervalSeries {
                    name: a.clone(),
                    points: points
                        .iter()
                        .map(|(v, p)| (x_of(v), p.rate, p.lo, p.hi))
                        .collect(),
                })
                .collect();
            let svg = shoal_report::interval_plot_svg(
                &format!("{scenario}: success rate against {axis} (Wilson 95 % interval)"),
                axis,
                "success rate",
                numeric.is_none().then_some(values.as_slice()),
                &series,
            );
            let name = format!("success-{}-{}.svg", slug(&scenario), slug(axis));
            crate::output::write_atomic(&out.join(&name), svg.as_bytes())
                .map_err(Failure::failed)?;
            written.push(name);
        }
        let series: Vec<shoal_report::CdfSeries> = rows
            .algorithms
            .iter()
            .map(|a| shoal_report::CdfSeries {
                name: a.clone(),
                values: rows.values(&scenario, a, metric),
            })
            .filter(|s| !s.values.is_empty())
            .collect();
        if !series.is_empty() {
            let svg = shoal_report::cdf_plot_svg(
                &format!("{scenario}: {} per run", metric.what),
                metric.what,
                &series,
            );
            let name = format!("cdf-{}-{}.svg", slug(&scenario), slug(metric.name));
            crate::output::write_atomic(&out.join(&name), svg.as_bytes())
                .map_err(Failure::failed)?;
            written.push(name);
        }
    }
    say!("{} runs summarised", summary.runs);
    say!("wrote {}/{{{}}}", out.display(), written.join(", "));
    Ok(Exit::Done)
}
