//! Running a plan: the runs of one shard, in parallel, each appended to the shard's records
//! file as one whole JSON line the moment it finishes. Runs already in the folder's records
//! are skipped, so a sweep killed at any point resumes where it stopped; a line cut short by
//! the kill is dropped first.

use std::collections::{BTreeMap, HashMap};
use std::fs::{self, File, OpenOptions};
use std::io::{Read as _, Write as _};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use rayon::prelude::*;
use serde::Serialize;
use shoal_sim::record::FrameSink;
use shoal_sim::{Algorithms, Metrics, Recorder, Recording, Scenario, Simulation};

use crate::SweepError;
use crate::plan::{Plan, PlannedRun, folder_name};
use crate::shard::Shard;

/// One line of `runs.jsonl`: the run's id, its place in the grid, and every figure of its
/// `metrics.json` (provenance included), flattened. No wall-clock value is in it, so a line is
/// the same whatever machine, thread count or shard produced it.
#[derive(Debug, Serialize)]
pub struct RunRecord<'a> {
    /// The run's stable id.
    pub id: &'a str,
    /// The cell: the axes' values by path (RON text).
    pub cell: BTreeMap<&'a str, &'a str>,
    /// The repetition, 0-based.
    pub rep: u64,
    /// The follower–obstacle safety distance D_min the run used, m.
    pub obstacle_safety_m: f64,
    /// The minimum inter-vehicle distance d_min the run used, m.
    pub vehicle_spacing_m: f64,
    /// Everything `metrics.json` holds.
    #[serde(flatten)]
    pub metrics: &'a Metrics,
}

/// Keeps every run's files when the user asked for them (`--keep-runs`).
pub trait RunSink: Sync {
    /// Starts keeping the run whose files go under `folder` (a name made from its id, unique in
    /// the sweep): its frames are handed over as the run goes.
    fn begin(&self, folder: &str) -> Result<Box<dyn KeptRun>, String>;
}

/// A kept run being written: it takes the frames as they are recorded (so that a long run's
/// memory does not grow with its duration), then the rest of the run's files.
pub trait KeptRun: FrameSink {
    /// Writes the rest of the run's files. `recording` holds a thinned copy of the frames
    /// (enough for figures); every frame went to [`FrameSink::frame`].
    fn finish(
        self: Box<Self>,
        scenario: &Scenario,
        recording: &Recording,
        metrics: &Metrics,
    ) -> Result<(), String>;
}

/// Hears about progress (a progress bar).
pub trait Progress: Sync {
    /// Before the first run: how many will run now, and how many were done before.
    fn begin(&self, to_run: usize, done_before: usize) {
        let _ = (to_run, done_before);
    }
    /// After each run: its id and outcome (`reached`, `collision`, ...), or the error that kept
    /// it from running.
    fn finished(&self, id: &str, outcome: Result<&str, &str>) {
        let _ = (id, outcome);
    }
}

/// A progress listener that ignores everything.
impl Progress for () {}

/// How to run.
pub struct Options<'a> {
    /// Worker threads (>= 1).
    pub jobs: usize,
    /// Which share of the plan.
    pub shard: Shard,
    /// Where each run's own files go, if they are kept.
    pub keep: Option<&'a dyn RunSink>,
    /// What identifies the program making the runs (the CLI gives a hash of its executable).
    /// A folder whose runs were made by another build is not resumed: its records would mix
    /// two versions of the algorithms. `None` skips the check.
    pub build: Option<String>,
    /// Resume a folder made by another build all the same.
    pub allow_other_build: bool,
}

/// What `sweep.json` holds: the sweep and the build that ran it.
#[derive(Serialize)]
struct SweepJson<'a> {
    #[serde(flatten)]
    sweep: &'a crate::spec::Sweep,
    build: Option<&'a str>,
}

/// A run that could not be made.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RunError {
    /// Its id.
    pub id: String,
    /// Why.
    pub message: String,
}

/// What a sweep did.
#[derive(Debug, Clone, Default)]
pub struct Report {
    /// Runs in the whole plan.
    pub planned: usize,
    /// Runs of this shard.
    pub in_shard: usize,
    /// Runs of this shard found done in the folder.
    pub done_before: usize,
    /// Runs made now.
    pub ran: usize,
    /// Runs made now whose outcome was not `reached`, by outcome.
    pub not_reached: BTreeMap<String, usize>,
    /// Runs that could not be made (setup failed, the simulation panicked, writing failed).
    pub errors: Vec<RunError>,
    /// Wall-clock time of the whole sweep.
    pub wall: Duration,
    /// Summed over runs: building the scenario and pilots.
    pub setup: Duration,
    /// Summed over runs: simulating.
    pub simulate: Duration,
    /// Summed over runs: metrics, the record line, kept files.
    pub write: Duration,
    /// The records file written.
    pub records: PathBuf,
}

/// Every run id found in the folder's records files (`runs*.jsonl`), with its scenario hash.
pub fn completed(dir: &Path) -> Result<HashMap<String, String>, SweepError> {
    let mut done = HashMap::new();
    for (path, lines) in read_records(dir)? {
        for (n, line) in lines {
            let id = line.get("id").and_then(|v| v.as_str());
            let hash = line
                .get("provenance")
                .and_then(|p| p.get("scenario_hash"))
                .and_then(|v| v.as_str());
            match (id, hash) {
                (Some(id), Some(hash)) => {
                    done.insert(id.to_string(), hash.to_string());
                }
                _ => {
                    return Err(SweepError::Records {
                        path: path.clone(),
                        line: n,
                        reason: "not a run record (no id or scenario hash)".to_string(),
                    });
                }
            }
        }
    }
    Ok(done)
}

/// A records file and its complete lines, parsed, with their 1-based line numbers.
pub type RecordsFile = (PathBuf, Vec<(usize, serde_json::Value)>);

/// The records files of a folder (`runs.jsonl`, `runs.shard-I-of-N.jsonl`), in name order,
/// each with its complete lines parsed. A last line without its newline is a write cut short
/// by a kill: it is not a record and is left out.
pub fn read_records(dir: &Path) -> Result<Vec<RecordsFile>, SweepError> {
    let io = |path: &Path, e: std::io::Error| SweepError::Io {
        origin: path.display().to_string(),
        source: e,
    };
    let mut files: Vec<PathBuf> = match fs::read_dir(dir) {
        Ok(entries) => entries
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| {
                p.file_name()
                    .and_then(|n| n.to_str())
                    .is_some_and(|n| n.starts_with("runs") && n.ends_with(".jsonl"))
            })
            .collect(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Vec::new(),
        Err(e) => return Err(io(dir, e)),
    };
    files.sort();
    let mut out = Vec::with_capacity(files.len());
    for path in files {
        let mut text = String::new();
        File::open(&path)
            .and_then(|mut f| f.read_to_string(&mut text))
            .map_err(|e| io(&path, e))?;
        let complete = match text.rfind('\n') {
            Some(end) => &text[..=end],
            None => "",
        };
        let mut lines = Vec::new();
        for (i, line) in complete.lines().enumerate() {
            if line.trim().is_empty() {
                continue;
            }
            let value: serde_json::Value =
                serde_json::from_str(line).map_err(|e| SweepError::Records {
                    path: path.clone(),
                    line: i + 1,
                    reason: format!("not JSON: {e}"),
                })?;
            lines.push((i + 1, value));
        }
        out.push((path, lines));
    }
    Ok(out)
}

/// Opens a shard's records file for appending, first cutting off a last line a kill left
/// without its newline.
fn open_records(path: &Path) -> Result<File, SweepError> {
    let io = |e: std::io::Error| SweepError::Io {
        origin: path.display().to_string(),
        source: e,
    };
    if let Ok(mut file) = OpenOptions::new().read(true).write(true).open(path) {
        let mut bytes = Vec::new();
        file.read_to_end(&mut bytes).map_err(io)?;
        let keep = bytes.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
        if keep < bytes.len() {
            file.set_len(keep as u64).map_err(io)?;
        }
    }
    OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .map_err(io)
}

/// Runs this shard's part of `plan` that `dir` does not hold yet, appending each run's record
/// to the shard's records file in `dir`.
pub fn execute(
    plan: &Plan,
    dir: &Path,
    algorithms: &dyn Algorithms,
    options: &Options<'_>,
    progress: &dyn Progress,
) -> Result<Report, SweepError> {
    let started = Instant::now();
    fs::create_dir_all(dir).map_err(|e| SweepError::Io {
        origin: dir.display().to_string(),
        source: e,
    })?;
    let done = completed(dir)?;
    let spec_path = dir.join("sweep.json");
    if let (Some(build), false, false) =
        (&options.build, options.allow_other_build, done.is_empty())
    {
        let earlier: Option<String> = std::fs::read_to_string(&spec_path)
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v.get("build").and_then(|b| b.as_str()).map(str::to_string));
        if let Some(earlier) = earlier
            && earlier != *build
        {
            return Err(SweepError::OtherBuild {
                dir: dir.to_path_buf(),
                earlier,
                now: build.clone(),
            });
        }
    }
    let spec = SweepJson {
        sweep: &plan.sweep,
        build: options.build.as_deref(),
    };
    let mut json = serde_json::to_vec_pretty(&spec).unwrap_or_default();
    json.push(b'\n');
    crate::write_atomic(&spec_path, &json)?;
    let mine: Vec<&PlannedRun> = plan
        .runs
        .iter()
        .filter(|r| options.shard.owns(r.index))
        .collect();
    let mut todo = Vec::with_capacity(mine.len());
    for run in &mine {
        match done.get(&run.id) {
            None => todo.push(*run),
            Some(hash) => {
                let now = plan.scenario_of(run)?.hash();
                if *hash != now {
                    return Err(SweepError::Changed {
                        id: run.id.clone(),
                        recorded: hash.clone(),
                        now,
                    });
                }
            }
        }
    }
    let records = dir.join(options.shard.records_file());
    let file = Mutex::new(open_records(&records)?);
    let report = Mutex::new(Report {
        planned: plan.runs.len(),
        in_shard: mine.len(),
        done_before: mine.len() - todo.len(),
        records: records.clone(),
        ..Report::default()
    });
    progress.begin(todo.len(), mine.len() - todo.len());
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(options.jobs.max(1))
        .build()
        .map_err(|e| SweepError::Threads(e.to_string()))?;
    pool.install(|| {
        todo.par_iter().with_max_len(1).for_each(|run| {
            let result = catch_unwind(AssertUnwindSafe(|| {
                one_run(plan, run, algorithms, options.keep, &file)
            }))
            .unwrap_or_else(|panic| {
                let what = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_else(|| "a panic".to_string());
                Err(format!("the run panicked: {what}"))
            });
            let mut r = report.lock().unwrap_or_else(|p| p.into_inner());
            match &result {
                Ok(done) => {
                    r.ran += 1;
                    r.setup += done.setup;
                    r.simulate += done.simulate;
                    r.write += done.write;
                    if done.outcome != "reached" {
                        *r.not_reached.entry(done.outcome.to_string()).or_default() += 1;
                    }
                }
                Err(message) => r.errors.push(RunError {
                    id: run.id.clone(),
                    message: message.clone(),
                }),
            }
            drop(r);
            progress.finished(
                &run.id,
                result.as_ref().map(|d| d.outcome).map_err(|e| e.as_str()),
            );
        });
    });
    let file = file.into_inner().unwrap_or_else(|p| p.into_inner());
    file.sync_data().map_err(|e| SweepError::Io {
        origin: records.display().to_string(),
        source: e,
    })?;
    let mut report = report.into_inner().unwrap_or_else(|p| p.into_inner());
    report.errors.sort_by(|a, b| a.id.cmp(&b.id));
    report.wall = started.elapsed();
    Ok(report)
}

/// What one run took.
struct Done {
    outcome: &'static str,
    setup: Duration,
    simulate: Duration,
    write: Duration,
}

fn one_run(
    plan: &Plan,
    run: &PlannedRun,
    algorithms: &dyn Algorithms,
    keep: Option<&dyn RunSink>,
    file: &Mutex<File>,
) -> Result<Done, String> {
    let t0 = Instant::now();
    let scenario = plan.scenario_of(run).map_err(|e| e.to_string())?;
    let name = plan.algorithm_of(run);
    let built = algorithms.build(name, &scenario)?;
    let mut sim = Simulation::new(&scenario, built.pilots).map_err(|e| e.to_string())?;
    let mut kept = keep.map(|k| k.begin(&folder_name(&run.id))).transpose()?;
    let mut recorder = match kept.as_deref_mut() {
        Some(files) => Recorder::streaming(&scenario, files),
        None => Recorder::without_frames(&scenario),
    };
    let t1 = Instant::now();
    sim.run(&mut recorder);
    let recording = recorder.into_recording();
    let t2 = Instant::now();
    let mut metrics = Metrics::new(&scenario, name, &recording, None);
    metrics.provenance.parameters = built.parameters;
    let cell = &plan.cells[run.cell];
    let record = RunRecord {
        id: &run.id,
        cell: cell
            .values
            .iter()
            .map(|(p, v)| (p.as_str(), v.as_str()))
            .collect(),
        rep: run.rep,
        obstacle_safety_m: scenario.behavior.obstacle_safety,
        vehicle_spacing_m: scenario.behavior.vehicle_spacing,
        metrics: &metrics,
    };
    let mut line = serde_json::to_vec(&record).map_err(|e| e.to_string())?;
    line.push(b'\n');
    if let Some(files) = kept {
        files.finish(&scenario, &recording, &metrics)?;
    }
    {
        let mut f = file.lock().unwrap_or_else(|p| p.into_inner());
        f.write_all(&line)
            .map_err(|e| format!("cannot append to the records file: {e}"))?;
    }
    let outcome = recording.outcome.map_or("timeout", |o| o.name());
    Ok(Done {
        outcome,
        setup: t1 - t0,
        simulate: t2 - t1,
        write: t2.elapsed(),
    })
}
