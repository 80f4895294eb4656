//! Tasks about builds of the `shoal` binary: `isa-check` (the baseline x86-64 build and the
//! x86-64-v3 opt-in give the same files for every bundled scenario) and `bench-sweep` (sweep
//! throughput at one and two jobs, parallel efficiency and per-run setup cost).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

/// Where cargo puts build products.
fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .filter(|t| !t.is_empty())
        .map(|t| root.join(t))
        .unwrap_or_else(|| root.join("target"))
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}

/// Builds the release CLI with `rustflags` into `target` and returns the binary.
fn build(root: &Path, target: &Path, rustflags: Option<&str>) -> Result<PathBuf, String> {
    let mut cmd = Command::new(cargo());
    cmd.args(["build", "--release", "--locked", "-p", "shoal-cli"])
        .env("CARGO_TARGET_DIR", target)
        .current_dir(root);
    match rustflags {
        Some(flags) => cmd.env("RUSTFLAGS", flags),
        None => cmd.env_remove("RUSTFLAGS"),
    };
    eprintln!(
        "$ {}cargo build --release -p shoal-cli (target {})",
        rustflags.map_or(String::new(), |f| format!("RUSTFLAGS=\"{f}\" ")),
        target.display()
    );
    let status = cmd
        .status()
        .map_err(|e| format!("could not start cargo: {e}"))?;
    if !status.success() {
        return Err(format!("the build failed ({status})"));
    }
    Ok(target
        .join("release")
        .join(format!("shoal{}", std::env::consts::EXE_SUFFIX)))
}

/// Runs `shoal ARGS`; exit codes 0 and 3 (a run that did not reach) are results.
fn shoal(root: &Path, binary: &Path, args: &[&str]) -> Result<String, String> {
    let out = Command::new(binary)
        .args(args)
        .current_dir(root)
        .output()
        .map_err(|e| format!("could not start {}: {e}", binary.display()))?;
    if !(out.status.success() || out.status.code() == Some(3)) {
        return Err(format!(
            "`shoal {}` failed ({}): {}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr).trim_end()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Whether this machine runs x86-64-v3 code (AVX2, FMA, BMI2), as Linux reports it.
fn cpu_has_v3() -> bool {
    cfg!(all(target_arch = "x86_64", target_os = "linux"))
        && fs::read_to_string("/proc/cpuinfo").is_ok_and(|info| {
            info.lines()
                .find(|l| l.starts_with("flags"))
                .is_some_and(|flags| {
                    ["avx2", "fma", "bmi2", "movbe"]
                        .iter()
                        .all(|f| flags.split_whitespace().any(|w| w == *f))
                })
        })
}

/// The bundled scenarios and the algorithms that fit each (one vehicle: every single-vehicle
/// algorithm; a group: the group ones).
fn bundled(root: &Path) -> Result<Vec<(String, Vec<&'static str>)>, String> {
    let mut out = Vec::new();
    let dir = root.join("scenarios");
    let mut paths: Vec<PathBuf> = fs::read_dir(&dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    paths.sort();
    for path in paths {
        let text = fs::read_to_string(&path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let single = text.matches("role: Follower").count() == 0;
        let algorithms = if single {
            vec!["proposed", "apf", "rrt", "split"]
        } else {
            vec!["proposed", "apf", "split"]
        };
        out.push((
            format!(
                "scenarios/{}",
                path.file_name().unwrap_or_default().to_string_lossy()
            ),
            algorithms,
        ));
    }
    Ok(out)
}

/// `cargo xtask isa-check`.
pub(crate) fn isa_check(root: &Path) -> Result<(), String> {
    if !cpu_has_v3() {
        eprintln!("isa-check: this machine cannot run x86-64-v3 code; nothing to compare");
        return Ok(());
    }
    let target = target_dir(root);
    let baseline = build(root, &target, None)?;
    let v3 = build(
        root,
        &target.join("isa-v3"),
        Some("-C target-cpu=x86-64-v3"),
    )?;
    let out = target.join("isa-check");
    let _ = fs::remove_dir_all(&out);
    let mut compared = 0;
    let mut differences = Vec::new();
    for (scenario, algorithms) in bundled(root)? {
        for algorithm in algorithms {
            let mut dirs = Vec::new();
            for (name, binary) in [("baseline", &baseline), ("v3", &v3)] {
                let dir = out
                    .join(name)
                    .join(Path::new(&scenario).file_stem().unwrap_or_default())
                    .join(algorithm);
                let dir_arg = dir.display().to_string();
                shoal(
                    root,
                    binary,
                    &[
                        "run",
                        &scenario,
                        "--algorithm",
                        algorithm,
                        "--no-timing",
                        "--out",
                        &dir_arg,
                    ],
                )?;
                dirs.push(dir);
            }
            for file in [
                "trajectory.csv",
                "metrics.json",
                "figure.svg",
                "deviation.svg",
            ] {
                let a = fs::read(dirs[0].join(file)).map_err(|e| format!("{file}: {e}"))?;
                let b = fs::read(dirs[1].join(file)).map_err(|e| format!("{file}: {e}"))?;
                compared += 1;
                if a != b {
                    differences.push(format!("{scenario} --algorithm {algorithm}: {file}"));
                }
            }
        }
    }
    if differences.is_empty() {
        eprintln!("isa-check: {compared} files, the same to the byte from both builds");
        Ok(())
    } else {
        Err(format!(
            "isa-check: the x86-64-v3 build differs from the baseline in:\n  {}",
            differences.join("\n  ")
        ))
    }
}

/// What a sweep prints about itself.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SweepFigures {
    /// Runs made.
    runs: f64,
    /// The sweep's wall time, s.
    secs: f64,
    /// Setup and writing as a share of simulating, %.
    setup: f64,
    /// How much of the wall time the workers spent on runs, %.
    busy: f64,
}

/// Parses the sweep's summary lines.
fn sweep_figures(stdout: &str) -> Option<SweepFigures> {
    let line = stdout.lines().find(|l| l.starts_with("sweep "))?;
    let ran = line.split("; ran ").nth(1)?;
    let runs: f64 = ran.split_whitespace().next()?.parse().ok()?;
    let secs: f64 = ran.split(" in ").nth(1)?.split(" s").next()?.parse().ok()?;
    let per = stdout.lines().find(|l| l.starts_with("per run: "))?;
    let setup: f64 = per.split('(').nth(1)?.split(" %").next()?.parse().ok()?;
    let busy: f64 = per
        .split(" busy ")
        .nth(1)?
        .split(" %")
        .next()?
        .parse()
        .ok()?;
    Some(SweepFigures {
        runs,
        secs,
        setup,
        busy,
    })
}

/// `cargo xtask bench-sweep [RUNS]`: the throughput of `shoal sweep` at one and two jobs, in
/// rounds of A B B A so that neither order is favoured, for the narrow waterway and a random
/// field; the parallel efficiency (runs/s at two jobs over twice runs/s at one); and the per-run
/// setup cost (scenario, pilots, record line) as a share of the simulation.
pub(crate) fn bench_sweep(root: &Path, runs: u64) -> Result<(), String> {
    let target = target_dir(root);
    let binary = build(root, &target, None)?;
    let out = target.join("bench-sweep");
    let reps = runs.to_string();
    let mut rows = Vec::new();
    for scene in [
        "scenarios/narrow-waterway.ron",
        "scenarios/mc-field-triangle.ron",
    ] {
        let mut rate = [Vec::new(), Vec::new()];
        let mut whole = [Vec::new(), Vec::new()];
        let mut share = Vec::new();
        let mut busy = Vec::new();
        for (round, jobs) in [1usize, 2, 2, 1, 1, 2, 2, 1].iter().enumerate() {
            let dir = out.join(format!("r{round}"));
            let _ = fs::remove_dir_all(&dir);
            let dir_arg = dir.display().to_string();
            let jobs_arg = jobs.to_string();
            let started = Instant::now();
            let stdout = shoal(
                root,
                &binary,
                &[
                    "sweep",
                    scene,
                    "--repetitions",
                    &reps,
                    "--jobs",
                    &jobs_arg,
                    "--out",
                    &dir_arg,
                ],
            )?;
            let command_s = started.elapsed().as_secs_f64();
            let f = sweep_figures(&stdout)
                .ok_or_else(|| format!("cannot read the sweep's figures in:\n{stdout}"))?;
            rate[jobs - 1].push(f.runs / f.secs);
            whole[jobs - 1].push(f.runs / command_s);
            share.push(f.setup);
            if *jobs == 2 {
                busy.push(f.busy);
            }
            let _ = fs::remove_dir_all(&dir);
        }
        let median = |v: &mut Vec<f64>| {
            v.sort_by(f64::total_cmp);
            let n = v.len();
            (v[(n - 1) / 2] + v[n / 2]) / 2.0
        };
        let (r1, r2) = (median(&mut rate[0]), median(&mut rate[1]));
        let (w1, w2) = (median(&mut whole[0]), median(&mut whole[1]));
        rows.push(format!(
            "| {scene} | {runs} | {r1:.2} | {r2:.2} | {:.1} % | {:.1} % | {w1:.2} | {w2:.2} | {:.2} % |",
            100.0 * r2 / (2.0 * r1),
            median(&mut busy),
            median(&mut share)
        ));
    }
    println!(
        "| scene | runs per sweep | runs/s, 1 job | runs/s, 2 jobs | parallel efficiency | workers busy, 2 jobs | runs/s, 1 job, whole command | runs/s, 2 jobs, whole command | setup and writing, % of simulating |\n\
         | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n{}",
        rows.join("\n")
    );
    println!(
        "(medians of four sweeps each, alternated A B B A; the whole command includes planning the sweep and starting the process)"
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sweep_summary_is_read() {
        let out = "sweep x: 40 runs planned; 0 were done before; ran 40 in 2.8 s (14.37 runs/s on 1 threads)\n\
                   per run: 69.1 ms simulating, 0.38 ms setting up and writing (0.5 % of the simulation); the 2 workers were busy 98.5 % of the time\n";
        assert_eq!(
            sweep_figures(out),
            Some(SweepFigures {
                runs: 40.0,
                secs: 2.8,
                setup: 0.5,
                busy: 98.5
            })
        );
        assert_eq!(sweep_figures("nothing"), None);
    }
}
