//! `shoal sweep`, `shoal summarize`, `--set` and the exit codes, as a user meets them.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::{scenario, scratch, shoal};

fn code(cmd: &mut Command) -> (i32, String, String) {
    let out = cmd.output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn sorted_records(dir: &Path) -> Vec<String> {
    let mut lines: Vec<String> = std::fs::read_to_string(dir.join("runs.jsonl"))
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    lines.sort();
    lines
}

#[test]
fn exit_codes_say_how_it_ended() {
    let out = scratch("exit");
    // Reached: 0.
    let (c, _, e) = code(
        shoal()
            .arg("run")
            .arg(scenario("single-discrete"))
            .arg("--out")
            .arg(out.join("a")),
    );
    assert_eq!(c, 0, "{e}");
    // Ran, but the time ran out: 3, and the files are written.
    let (c, _, e) = code(
        shoal()
            .arg("run")
            .arg(scenario("single-discrete"))
            .args(["--set", "duration_s=20.0", "--out"])
            .arg(out.join("b")),
    );
    assert_eq!(c, 3, "{e}");
    assert!(
        e.contains("did not reach") && e.contains("exit code 3"),
        "{e}"
    );
    assert!(out.join("b/metrics.json").exists());
    // A bad override, a bad file, a bad flag: 2.
    let (c, _, e) = code(
        shoal()
            .arg("run")
            .arg(scenario("single-discrete"))
            .args(["--set", "behavior.alph=1"]),
    );
    assert_eq!(c, 2, "{e}");
    assert!(e.starts_with("error: ") && e.contains("alph"), "{e}");
    let (c, _, _) = code(shoal().args(["run", "/no/such.ron"]));
    assert_eq!(c, 2);
    let (c, _, _) = code(shoal().args(["run", "--no-such-flag"]));
    assert_eq!(c, 2);
    // compare: 3 when a run did not reach.
    let (c, _, e) = code(
        shoal()
            .arg("compare")
            .arg(scenario("single-discrete"))
            .args([
                "--algorithms",
                "proposed,apf",
                "--set",
                "duration_s=20.0",
                "--out",
            ])
            .arg(out.join("c")),
    );
    assert_eq!(c, 3, "{e}");
    // An output folder that cannot be written is refused before the run.
    std::fs::write(out.join("file"), "").unwrap();
    let started = Instant::now();
    let (c, _, e) = code(
        shoal()
            .arg("run")
            .arg(scenario("narrow-waterway"))
            .arg("--out")
            .arg(out.join("file/sub")),
    );
    assert_eq!(c, 2, "{e}");
    assert!(e.contains("--out"), "{e}");
    assert!(started.elapsed() < Duration::from_secs(5));
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn set_reaches_every_command_and_is_recorded() {
    let out = scratch("set");
    let (c, o, e) = code(
        shoal()
            .arg("validate")
            .arg(scenario("formation-simple"))
            .args([
                "--set",
                "sonar.sectors=32",
                "--set",
                "current=Constant(speed: 0.1, direction_deg: 90.0)",
            ]),
    );
    assert_eq!(c, 0, "{e}");
    assert!(o.contains("ok"), "{o}");
    let (c, _, e) = code(
        shoal()
            .arg("validate")
            .arg(scenario("formation-simple"))
            .args(["--set", "sonar.sectors=0"]),
    );
    assert_eq!(c, 2);
    assert!(
        e.contains("--set sonar.sectors=0") && e.contains("sectors"),
        "{e}"
    );
    let (c, _, e) = code(
        shoal()
            .arg("run")
            .arg(scenario("single-discrete"))
            .args([
                "--set",
                "behavior.alpha=0.8",
                "--seed",
                "4",
                "--no-timing",
                "--out",
            ])
            .arg(&out),
    );
    assert_eq!(c, 0, "{e}");
    assert!(e.contains("--seed gives the same run"), "{e}");
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(m["seed"], 4);
    assert!(m.get("wall_time_s").is_none());
    let p = &m["provenance"];
    assert_eq!(
        p["overrides"],
        serde_json::json!(["behavior.alpha=0.8", "seed=4"])
    );
    assert_eq!(p["parameters"]["alpha"], 0.8);
    assert!(p["scenario_hash"].as_str().unwrap().starts_with("sha256:"));
    assert_eq!(p["shoal_version"], env!("CARGO_PKG_VERSION"));
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn validate_checks_the_baselines_section() {
    let dir = scratch("validate-baselines");
    std::fs::create_dir_all(&dir).unwrap();
    let check = |table: &str| {
        let path = dir.join("s.ron");
        let text = std::fs::read_to_string(scenario("single-discrete"))
            .unwrap()
            .replacen(
                "    world: (",
                &format!("    baselines: {{{table}}},\n    world: ("),
                1,
            );
        std::fs::write(&path, text).unwrap();
        code(shoal().arg("validate").arg(&path))
    };
    assert_eq!(check(r#""apf": (k_rep: 60000.0)"#).0, 0);
    let (c, _, e) = check(r#""apf": (k_repp: 60000.0)"#);
    assert_eq!(c, 2);
    assert!(e.contains("baselines.apf") && e.contains("k_repp"), "{e}");
    let (c, _, e) = check(r#""apff": (k_rep: 60000.0)"#);
    assert_eq!(c, 2);
    assert!(e.contains("baselines.apff") && e.contains("apf"), "{e}");
    let (c, _, e) = check(r#""rrt": (step: -4.0)"#);
    assert_eq!(c, 2);
    assert!(e.contains("step"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_sweep_runs_summarises_and_exits_0_whatever_the_outcomes() {
    let out = scratch("sweep");
    let (c, o, e) = code(
        shoal()
            .arg("sweep")
            .arg(scenario("single-discrete"))
            .args([
                "--algorithms",
                "proposed,apf",
                "--axis",
                "behavior.alpha=[0.5, 2.0]",
                "--set",
                "sonar.range_sigma=0.5",
                "--set",
                "duration_s=100.0",
                "--repetitions",
                "3",
                "--jobs",
                "2",
                "--keep-runs",
                "--out",
            ])
            .arg(&out),
    );
    assert_eq!(c, 0, "{e}");
    assert!(
        o.contains("12 runs planned") && o.contains("not reached: timeout 12"),
        "{o}"
    );
    // stderr is not a terminal here: no progress bar is drawn into it.
    assert!(!e.contains("runs ·") && !e.contains("ETA"), "{e}");
    let lines = sorted_records(&out);
    assert_eq!(lines.len(), 12);
    let first: serde_json::Value = serde_json::from_str(&lines[0]).unwrap();
    for key in [
        "id",
        "cell",
        "seed",
        "outcome",
        "min_obstacle_clearance_m",
        "provenance",
        "vehicles",
    ] {
        assert!(first.get(key).is_some(), "{key} missing: {first}");
    }
    let kept = std::fs::read_dir(out.join("runs")).unwrap().count();
    assert_eq!(kept, 12);
    let (c, o, e) = code(shoal().arg("summarize").arg(&out));
    assert_eq!(c, 0, "{e}");
    assert!(o.contains("12 runs summarised"), "{o}");
    let md = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(
        md.contains("proposed vs apf") && md.contains("Wilson"),
        "{md}"
    );
    assert!(
        out.join("success-single-discrete-behavior-alpha.svg")
            .exists()
    );
    assert!(
        out.join("cdf-single-discrete-min-obstacle-clearance-m.svg")
            .exists()
    );
    // validate reads a sweep file too.
    let sweep = out.join("s.ron");
    std::fs::write(
        &sweep,
        format!(
            "(scenarios: [{:?}], algorithms: [\"proposed\"], repetitions: 4, axes: [(path: \"sonar.sectors\", range: (from: 16, to: 64, step: 16))])",
            scenario("single-discrete").display().to_string()
        ),
    )
    .unwrap();
    let (c, o, e) = code(shoal().arg("validate").arg(&sweep));
    assert_eq!(c, 0, "{e}");
    assert!(o.contains("= 16 runs"), "{o}");
    let _ = std::fs::remove_dir_all(out);
}

#[test]
fn a_sweep_killed_mid_way_resumes_to_the_same_records() {
    let (killed, whole) = (scratch("kill"), scratch("kill-ref"));
    let args = |dir: &Path| {
        let mut c = shoal();
        c.arg("sweep")
            .arg(scenario("single-discrete"))
            .args([
                "--set",
                "sonar.range_sigma=0.5",
                "--repetitions",
                "60",
                "--jobs",
                "2",
                "--out",
            ])
            .arg(dir);
        c
    };
    let mut child = args(&killed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let records = killed.join("runs.jsonl");
    let started = Instant::now();
    loop {
        let n = std::fs::read_to_string(&records).map_or(0, |t| t.lines().count());
        if n >= 10 || started.elapsed() > Duration::from_secs(60) {
            break;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    let _ = child.wait();
    let before = std::fs::read_to_string(&records).map_or(0, |t| t.lines().count());
    assert!(
        before < 60,
        "the sweep finished before it could be killed ({before} runs)"
    );
    let (c, o, e) = code(&mut args(&killed));
    assert_eq!(c, 0, "{e}");
    assert!(o.contains("were done before"), "{o}");
    let (c, _, e) = code(&mut args(&whole));
    assert_eq!(c, 0, "{e}");
    assert_eq!(sorted_records(&killed), sorted_records(&whole));
    for d in [killed, whole] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn shards_from_flags_and_array_job_variables_merge_to_the_whole() {
    let (whole, parts) = (scratch("whole"), scratch("parts"));
    let base = |dir: &Path| {
        let mut c = shoal();
        c.arg("sweep")
            .arg(scenario("single-discrete"))
            .args([
                "--set",
                "sonar.range_sigma=0.5",
                "--set",
                "duration_s=60.0",
                "--repetitions",
                "8",
                "--jobs",
                "1",
                "--out",
            ])
            .arg(dir)
            .env_remove("SLURM_ARRAY_TASK_ID")
            .env_remove("JOB_COMPLETION_INDEX")
            .env_remove("AWS_BATCH_JOB_ARRAY_INDEX");
        c
    };
    assert_eq!(code(&mut base(&whole)).0, 0);
    assert_eq!(code(base(&parts).args(["--shard", "1/4"])).0, 0);
    assert_eq!(
        code(
            base(&parts)
                .env("SLURM_ARRAY_TASK_ID", "2")
                .env("SLURM_ARRAY_TASK_MIN", "1")
                .env("SLURM_ARRAY_TASK_MAX", "4")
        )
        .0,
        0
    );
    assert_eq!(
        code(
            base(&parts)
                .env("JOB_COMPLETION_INDEX", "2")
                .args(["--shard-count", "4"])
        )
        .0,
        0
    );
    let (c, _, e) = code(base(&parts).env("AWS_BATCH_JOB_ARRAY_INDEX", "3"));
    assert_eq!(c, 2, "no count: {e}");
    assert!(e.contains("SHOAL_SHARD_COUNT"), "{e}");
    assert_eq!(
        code(
            base(&parts)
                .env("AWS_BATCH_JOB_ARRAY_INDEX", "3")
                .env("SHOAL_SHARD_COUNT", "4")
        )
        .0,
        0
    );
    for i in 1..=4 {
        assert!(parts.join(format!("runs.shard-{i}-of-4.jsonl")).exists());
    }
    let (c, _, e) = code(
        shoal()
            .arg("summarize")
            .arg(&parts)
            .arg("--out")
            .arg(parts.join("s")),
    );
    assert_eq!(c, 0, "{e}");
    let (c, _, e) = code(
        shoal()
            .arg("summarize")
            .arg(&whole)
            .arg("--out")
            .arg(whole.join("s")),
    );
    assert_eq!(c, 0, "{e}");
    for file in [
        "summary.json",
        "summary.md",
        "cdf-single-discrete-min-obstacle-clearance-m.svg",
    ] {
        assert!(
            std::fs::read(parts.join("s").join(file)).unwrap()
                == std::fs::read(whole.join("s").join(file)).unwrap(),
            "{file} differs"
        );
    }
    for d in [whole, parts] {
        let _ = std::fs::remove_dir_all(d);
    }
}

/// A small sweep file for the cluster examples: 8 runs.
fn small_sweep(dir: &Path) -> std::path::PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join("sweep.ron");
    std::fs::write(
        &path,
        format!(
            "(name: \"cluster\", scenarios: [{:?}], set: [\"sonar.range_sigma=0.5\", \"duration_s=60.0\"], repetitions: 8)",
            scenario("single-discrete").display().to_string()
        ),
    )
    .unwrap();
    path
}

fn examples() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/examples")
}

#[cfg(unix)]
#[test]
fn the_slurm_example_runs_one_shard_per_array_task() {
    let dir = scratch("slurm");
    let sweep = small_sweep(&dir);
    let (out, whole) = (dir.join("out"), dir.join("whole"));
    for id in 1..=4 {
        let (c, _, e) = code(
            Command::new("bash")
                .arg(examples().join("slurm-sweep.sh"))
                .arg(&sweep)
                .arg(&out)
                .env("SHOAL", env!("CARGO_BIN_EXE_shoal"))
                .env("SLURM_ARRAY_TASK_ID", id.to_string())
                .env("SLURM_ARRAY_TASK_MIN", "1")
                .env("SLURM_ARRAY_TASK_MAX", "4")
                .env("SLURM_CPUS_PER_TASK", "1"),
        );
        assert_eq!(c, 0, "{e}");
        assert!(out.join(format!("runs.shard-{id}-of-4.jsonl")).exists());
    }
    assert_eq!(
        code(
            shoal()
                .arg("sweep")
                .arg(&sweep)
                .arg("--out")
                .arg(&whole)
                .env_remove("SLURM_ARRAY_TASK_ID")
        )
        .0,
        0
    );
    let merged = |d: &Path| {
        let mut lines: Vec<String> = std::fs::read_dir(d)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
            .flat_map(|p| {
                std::fs::read_to_string(p)
                    .unwrap()
                    .lines()
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .collect();
        lines.sort();
        lines
    };
    assert_eq!(merged(&out), merged(&whole));
    assert_eq!(merged(&out).len(), 8);
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn the_kubernetes_example_runs_one_shard_per_index() {
    let dir = scratch("k8s");
    let sweep = small_sweep(&dir);
    let out = dir.join("out");
    let manifest = std::fs::read_to_string(examples().join("k8s-indexed-job.yaml")).unwrap();
    // The container's command, as the manifest lists it.
    let mut command: Vec<String> = manifest
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("command:"))
        .skip(1)
        .take_while(|l| l.trim_start().starts_with("- "))
        .map(|l| l.trim_start()[2..].trim_matches('"').to_string())
        .collect();
    assert_eq!(command[0], "shoal");
    let completions: u64 = manifest
        .lines()
        .find_map(|l| l.trim().strip_prefix("completions: "))
        .unwrap()
        .parse()
        .unwrap();
    for arg in &mut command {
        if arg == "/data/sweeps/my-sweep.ron" {
            *arg = sweep.display().to_string();
        } else if arg == "/data/sweeps/my-sweep" {
            *arg = out.display().to_string();
        }
    }
    for index in 0..completions {
        let (c, _, e) = code(
            Command::new(env!("CARGO_BIN_EXE_shoal"))
                .args(&command[1..])
                .env("JOB_COMPLETION_INDEX", index.to_string())
                .env_remove("SLURM_ARRAY_TASK_ID"),
        );
        assert_eq!(c, 0, "{e}");
    }
    let (c, o, e) = code(shoal().arg("summarize").arg(&out));
    assert_eq!(c, 0, "{e}");
    assert!(o.contains("8 runs summarised"), "{o}");
    let _ = std::fs::remove_dir_all(dir);
}

/// Every sweep file shipped in scenarios/sweeps/ reads, validates and plans with the built-in
/// algorithms (each cell validated, each algorithm built), so none is broken by a change of the
/// format.
#[test]
fn every_bundled_sweep_file_plans() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let mut planned = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_none_or(|e| e != "ron") {
            continue;
        }
        let raw = shoal_sweep::RawSweep::load(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let sweep = raw
            .validate(&path.display().to_string(), &dir)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let plan = shoal_sweep::Plan::new(sweep, &shoal_cli::Builtin)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(!plan.runs.is_empty(), "{}", path.display());
        planned += 1;
    }
    assert!(planned >= 5, "{planned} sweep files");
}
