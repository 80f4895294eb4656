//! Integration tests of the `shoal` binary: what a user sees.

mod sweeps;
mod user_algorithms;

use std::path::{Path, PathBuf};
use std::process::Command;

pub(crate) fn shoal() -> Command {
    Command::new(env!("CARGO_BIN_EXE_shoal"))
}

pub(crate) fn scenario(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("{name}.ron"))
}

pub(crate) fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shoal-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// `metrics.json` without its wall-clock figures, which are the only values that vary.
pub(crate) fn deterministic_metrics(path: &Path) -> serde_json::Value {
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let obj = v.as_object_mut().unwrap();
    obj.remove("wall_time_s");
    obj.remove("real_time_factor");
    for vehicle in obj["vehicles"].as_array_mut().unwrap() {
        let vehicle = vehicle.as_object_mut().unwrap();
        vehicle.remove("mean_decision_us");
        vehicle.remove("max_decision_us");
    }
    v
}

#[test]
fn run_writes_the_five_files_with_the_promised_keys() {
    let out = scratch("run");
    let status = shoal()
        .args(["run"])
        .arg(scenario("single-discrete"))
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let stdout = String::from_utf8_lossy(&status.stdout);
    assert!(stdout.contains("reached"), "{stdout}");
    for file in [
        "trajectory.csv",
        "metrics.json",
        "world.json",
        "figure.svg",
        "deviation.svg",
        "replay.html",
    ] {
        assert!(out.join(file).exists(), "{file} missing");
    }
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    assert_eq!(
        csv.lines().next().unwrap(),
        "t,id,role,x,y,psi,u,v,r,behaviour,formation,delta"
    );
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    // Written as the run went, it holds every recorded frame (2 Hz, one vehicle) and ends with
    // the state at the outcome.
    let times: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|row| row.split(',').next().unwrap().parse().unwrap())
        .collect();
    let sim_time = metrics["sim_time_s"].as_f64().unwrap();
    assert_eq!(
        times.len(),
        (sim_time * 2.0).floor() as usize + 1 + usize::from(sim_time * 2.0 % 1.0 != 0.0)
    );
    assert_eq!(
        format!("{:.2}", times[times.len() - 1]),
        format!("{sim_time:.2}")
    );
    for key in [
        "scenario",
        "algorithm",
        "seed",
        "outcome",
        "collisions",
        "sim_time_s",
        "wall_time_s",
        "real_time_factor",
        "min_obstacle_clearance_m",
        "min_inter_vehicle_distance_m",
        "max_inter_vehicle_distance_m",
        "mean_formation_deviation_m",
        "final_formation_deviation_m",
        "formation_recovery_time_s",
        "formation_switches",
        "vehicles",
    ] {
        assert!(metrics.get(key).is_some(), "metrics.json lacks {key}");
    }
    for key in [
        "id",
        "role",
        "reached_goal",
        "path_length_m",
        "heading_change_deg",
        "min_obstacle_clearance_m",
    ] {
        assert!(
            metrics["vehicles"][0].get(key).is_some(),
            "vehicles[0] lacks {key}"
        );
    }
    assert!(
        std::fs::read_to_string(out.join("figure.svg"))
            .unwrap()
            .trim_end()
            .ends_with("</svg>")
    );
    // No temporary files are left behind by the atomic writes.
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with('.'))
        .collect();
    assert!(leftovers.is_empty());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn the_same_scenario_and_seed_give_identical_outputs() {
    let (a, b) = (scratch("det-a"), scratch("det-b"));
    for dir in [&a, &b] {
        let s = shoal()
            .arg("run")
            .arg(scenario("formation-discrete"))
            .arg("--out")
            .arg(dir)
            .output()
            .unwrap();
        assert!(s.status.success());
    }
    for file in [
        "trajectory.csv",
        "world.json",
        "figure.svg",
        "deviation.svg",
        "replay.html",
    ] {
        assert_eq!(
            std::fs::read(a.join(file)).unwrap(),
            std::fs::read(b.join(file)).unwrap(),
            "{file} differs"
        );
    }
    assert_eq!(
        deterministic_metrics(&a.join("metrics.json")),
        deterministic_metrics(&b.join("metrics.json"))
    );
    // --seed changes the seed recorded.
    let c = scratch("det-c");
    let s = shoal()
        .arg("run")
        .arg(scenario("single-discrete"))
        .args(["--seed", "9", "--out"])
        .arg(&c)
        .output()
        .unwrap();
    assert!(s.status.success());
    assert_eq!(deterministic_metrics(&c.join("metrics.json"))["seed"], 9);
    for dir in [a, b, c] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn validate_accepts_every_bundled_scenario() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut count = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "ron") {
            let s = shoal().arg("validate").arg(&path).output().unwrap();
            assert!(
                s.status.success(),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&s.stderr)
            );
            count += 1;
        }
    }
    assert!(count >= 10);
}

#[test]
fn bad_input_is_one_clear_message_and_a_failing_exit_code() {
    let dir = scratch("bad");
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, "(\n  name: \"x\",\n  duration_s: -5.0,\n  vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],\n  formation: Single,\n  narrow_formation: Single,\n  goal: (10.0, 0.0),\n)\n").unwrap();
    let s = shoal().arg("validate").arg(&bad).output().unwrap();
    assert!(!s.status.success());
    let stderr = String::from_utf8_lossy(&s.stderr);
    assert!(
        stderr.starts_with("error: ") && stderr.contains("duration_s") && stderr.contains("-5"),
        "{stderr}"
    );
    assert!(!stderr.contains("panicked"), "{stderr}");
    let s = shoal().args(["run", "/no/such.ron"]).output().unwrap();
    assert!(!s.status.success());
    let s = shoal()
        .arg("run")
        .arg(scenario("single-discrete"))
        .args(["--algorithm", "nope"])
        .output()
        .unwrap();
    assert!(!s.status.success());
    assert!(String::from_utf8_lossy(&s.stderr).contains("unknown algorithm `nope`"));
    let s = shoal()
        .arg("run")
        .arg(scenario("formation-discrete"))
        .args(["--algorithm", "rrt"])
        .output()
        .unwrap();
    assert!(!s.status.success(), "rrt drives a single vehicle");
    let _ = std::fs::remove_dir_all(dir);
}

#[cfg(unix)]
#[test]
fn an_endless_input_is_refused_at_the_size_limit() {
    // Every command that reads a scenario or a sweep file stops at 16 MiB; before, `validate`
    // and `sweep` read /dev/zero until memory ran out.
    for command in ["validate", "run", "sweep"] {
        let mut shoal = shoal();
        shoal.args([command, "/dev/zero"]);
        if command != "validate" {
            shoal.arg("--out").arg(scratch(&format!("zero-{command}")));
        }
        let s = shoal.output().unwrap();
        assert_eq!(s.status.code(), Some(2), "{command}");
        let stderr = String::from_utf8_lossy(&s.stderr);
        assert!(stderr.contains("at most 16 MiB"), "{command}: {stderr}");
    }
}

#[test]
fn compare_writes_tables_with_every_algorithm() {
    let out = scratch("compare");
    // A scene every algorithm passes (RRT is stuck in single-discrete, APF in single-seamount),
    // so that the exit code says the comparison was written, not who lost.
    let s = shoal()
        .arg("compare")
        .arg(scenario("single-mixed"))
        .args(["--algorithms", "proposed,apf,rrt", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    let rows: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(out.join("comparison.json")).unwrap())
            .unwrap();
    let names: Vec<&str> = rows
        .iter()
        .map(|r| r["algorithm"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["proposed", "apf", "rrt"]);
    for row in &rows {
        for key in ["min_obstacle_clearance_m", "sim_time_s"] {
            assert!(
                row[key].as_f64().is_some_and(f64::is_finite),
                "{key}: {row}"
            );
        }
        for v in row["vehicles"].as_array().unwrap() {
            for key in ["path_length_m", "heading_change_deg", "mean_decision_us"] {
                assert!(v[key].as_f64().is_some_and(f64::is_finite), "{key}: {v}");
            }
        }
    }
    let md = std::fs::read_to_string(out.join("comparison.md")).unwrap();
    for name in ["proposed", "apf", "rrt"] {
        assert!(md.contains(name), "{md}");
    }
    assert!(out.join("comparison.svg").exists() && out.join("apf/figure.svg").exists());
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn baseline_parameters_come_from_the_scenario_and_are_validated() {
    let dir = scratch("baselines");
    std::fs::create_dir_all(&dir).unwrap();
    // A scene both baselines cross with these parameters (RRT is stuck in single-discrete).
    let text = std::fs::read_to_string(scenario("single-mixed")).unwrap();
    let with = |table: &str| {
        text.replacen(
            "    world: (",
            &format!("    baselines: {{{table}}},\n    world: ("),
            1,
        )
    };
    let good = dir.join("good.ron");
    std::fs::write(
        &good,
        with(r#""apf": (k_rep: 60000.0), "rrt": (step: 4.0)"#),
    )
    .unwrap();
    for algorithm in ["apf", "rrt"] {
        let s = shoal().arg("validate").arg(&good).output().unwrap();
        assert!(s.status.success());
        let s = shoal()
            .arg("run")
            .arg(&good)
            .args(["--algorithm", algorithm, "--out"])
            .arg(dir.join(algorithm))
            .output()
            .unwrap();
        assert!(
            s.status.success(),
            "{algorithm}: {}",
            String::from_utf8_lossy(&s.stderr)
        );
    }
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, with(r#""apf": (k_rep: -1.0)"#)).unwrap();
    let s = shoal()
        .arg("run")
        .arg(&bad)
        .args(["--algorithm", "apf", "--out"])
        .arg(dir.join("bad"))
        .output()
        .unwrap();
    assert!(!s.status.success());
    assert!(
        String::from_utf8_lossy(&s.stderr).contains("k_rep"),
        "{}",
        String::from_utf8_lossy(&s.stderr)
    );
    let _ = std::fs::remove_dir_all(dir);
}

/// The id of a process that has ended.
#[cfg(target_os = "linux")]
fn ended_pid() -> u32 {
    let mut child = Command::new("true").spawn().unwrap();
    let pid = child.id();
    child.wait().unwrap();
    pid
}

#[cfg(target_os = "linux")]
#[test]
fn an_output_folder_is_written_by_one_run_at_a_time_and_left_clean() {
    let dir = scratch("locked");
    std::fs::create_dir_all(&dir).unwrap();
    let lock = dir.join(".shoal-lock");
    // Held by a running process (this test): refused before simulating, the lock left alone.
    std::fs::write(&lock, std::process::id().to_string()).unwrap();
    let s = shoal()
        .arg("run")
        .arg(scenario("single-discrete"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(s.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&s.stderr);
    assert!(stderr.contains("another shoal"), "{stderr}");
    assert!(!dir.join("metrics.json").exists());
    assert!(lock.exists());
    // Left by a run that was killed: taken over, and the killed run's temporaries removed.
    let dead = ended_pid();
    std::fs::write(&lock, dead.to_string()).unwrap();
    let stale = dir.join(format!(".figure.svg.tmp-{dead}"));
    std::fs::write(&stale, "half a figure").unwrap();
    let s = shoal()
        .arg("run")
        .arg(scenario("single-discrete"))
        .arg("--out")
        .arg(&dir)
        .output()
        .unwrap();
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    assert!(dir.join("figure.svg").exists());
    assert!(!stale.exists(), "the stale temporary is removed");
    assert!(!lock.exists(), "the lock is released");
    let _ = std::fs::remove_dir_all(dir);
}

/// `world.json` holds the world as run: a generated field's obstacles (which exist nowhere else
/// in a file), numbered as the messages number them, each with its shape and a closed outline,
/// and the goal and starts of the scenario.
#[test]
fn run_writes_the_world_as_run_with_generated_obstacles() {
    let out = scratch("world");
    let status = shoal()
        .args(["run"])
        .arg(scenario("mc-field-single"))
        .args(["--seed", "3", "--no-timing", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.code() == Some(0) || status.status.code() == Some(3),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let world: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("world.json")).unwrap()).unwrap();
    assert_eq!(world["scenario"], "mc-field-single");
    let obstacles = world["obstacles"].as_array().unwrap();
    assert!(!obstacles.is_empty(), "the generated field is written");
    for (i, o) in obstacles.iter().enumerate() {
        assert_eq!(o["id"].as_u64(), Some(i as u64));
        let shape = o["shape"].as_str().unwrap();
        assert!(["circle", "rect", "polygon"].contains(&shape), "{shape}");
        let outline = o["outline"].as_array().unwrap();
        assert!(outline.len() >= 3, "{o}");
        if shape == "circle" {
            // Every outline point lies on the circle.
            let c = &o["center"];
            let r = o["radius"].as_f64().unwrap();
            for q in outline {
                let dx = q[0].as_f64().unwrap() - c[0].as_f64().unwrap();
                let dy = q[1].as_f64().unwrap() - c[1].as_f64().unwrap();
                assert!(((dx * dx + dy * dy).sqrt() - r).abs() < 1e-9);
            }
        }
    }
    assert_eq!(world["goal"].as_array().unwrap().len(), 2);
    assert_eq!(world["vehicles"][0]["role"], "leader");
    // Another seed draws another field.
    let other = scratch("world-other");
    shoal()
        .args(["run"])
        .arg(scenario("mc-field-single"))
        .args(["--seed", "4", "--no-timing", "--out"])
        .arg(&other)
        .output()
        .unwrap();
    assert_ne!(
        std::fs::read(out.join("world.json")).unwrap(),
        std::fs::read(other.join("world.json")).unwrap()
    );
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_dir_all(&other);
}

/// docs/outputs.md names every column of `trajectory.csv` and every key of `metrics.json` and
/// `world.json` that a run writes (the algorithm's own parameters and the behaviour names are
/// documented where the file format and the behaviours are), so it cannot fall behind them.
#[test]
fn docs_outputs_names_every_column_and_key() {
    let doc = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/outputs.md"),
    )
    .unwrap();
    let out = scratch("outputs-doc");
    // With a fault, so that the keys written only then are there too.
    let status = shoal()
        .args(["run"])
        .arg(scenario("formation-simple"))
        .args(["--set", "faults=[VehicleLost(vehicle: 0, at_s: 100.0)]"])
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(status.status.success());
    let csv = std::fs::read_to_string(out.join("trajectory.csv")).unwrap();
    // The lost leader's rows say so.
    assert!(
        csv.lines()
            .any(|l| l.starts_with("100.50,0,leader,") && l.contains(",lost,"))
    );
    let mut missing = Vec::new();
    for column in csv.lines().next().unwrap().split(',') {
        if !doc.contains(&format!("| `{column}` |")) {
            missing.push(format!("trajectory.csv {column}"));
        }
    }
    fn keys(value: &serde_json::Value, skip: &[&str], out: &mut Vec<String>) {
        match value {
            serde_json::Value::Object(map) => {
                for (k, v) in map {
                    out.push(k.clone());
                    if !skip.contains(&k.as_str()) {
                        keys(v, skip, out);
                    }
                }
            }
            serde_json::Value::Array(items) => {
                for item in items {
                    keys(item, skip, out);
                }
            }
            _ => {}
        }
    }
    for (file, skip) in [
        ("metrics.json", &["parameters", "behavior_time_s"][..]),
        ("world.json", &[][..]),
    ] {
        let value: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(file)).unwrap()).unwrap();
        let mut found = Vec::new();
        keys(&value, skip, &mut found);
        for key in found {
            if !doc.contains(&format!("`{key}`")) {
                missing.push(format!("{file} {key}"));
            }
        }
    }
    assert!(
        missing.is_empty(),
        "docs/outputs.md does not name: {missing:?}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
