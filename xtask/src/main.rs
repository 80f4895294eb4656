//! xtask: project chores run as `cargo xtask <task>`: `ci` (what `.ci/run` checks), `tidy`
//! (the architecture's invariants, also run as ordinary tests), `paper` (re-runs the paper's
//! experiments and regenerates `docs/results.md` with its figures) and `mutants` (mutation
//! testing of the geometry and decision crates, not part of `ci`).

mod builds;
mod mutants;
mod paper;
mod tidy;

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_else(|| PathBuf::from("."))
}

fn run(program: &str, args: &[&str]) -> Result<(), String> {
    eprintln!("$ {program} {}", args.join(" "));
    let status = Command::new(program)
        .args(args)
        .current_dir(workspace_root())
        .status()
        .map_err(|e| format!("could not start {program}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{program} {}` failed ({status})", args.join(" ")))
    }
}

fn ci() -> Result<(), String> {
    run("cargo", &["fmt", "--all", "--", "--check"])?;
    run(
        "cargo",
        &[
            "clippy",
            "--workspace",
            "--all-targets",
            "--",
            "-D",
            "warnings",
        ],
    )?;
    run("cargo", &["test", "--workspace"])
}

const USAGE: &str = "\
usage: cargo xtask <task>

tasks:
  ci     formatting, clippy (warnings are errors) and the workspace's tests
  tidy   the architecture's invariants (layering, crate docs, purity)
  paper  build the release CLI, re-run the paper's experiments from scenarios/ and the
         Monte-Carlo sweep (scenarios/sweeps/monte-carlo.ron), and write docs/results.md,
         docs/results/<scenario>/ and docs/results/monte-carlo/: simulated figures only, so
         they change only when results do; the binary is looked for in
         $CARGO_TARGET_DIR/release, else target/release
  timing re-run the paper's experiments with their wall-clock figures (this machine's) and
         write docs/results/timing.md
  isa-check
         build the CLI for the baseline x86-64 and for x86-64-v3 and check that every bundled
         scenario gives the same files with both (skipped on a CPU without x86-64-v3)
  bench-sweep [RUNS]
         sweep throughput at 1 and 2 jobs (narrow waterway, a random field; RUNS per sweep,
         default 40), parallel efficiency and per-run setup cost
  mutants [--package NAME]
         mutation testing (cargo-mutants, one job, no shuffle) of shoal-geom, shoal-formation,
         shoal-planner and shoal-behavior, or of the one package named; results in
         target/mutants/<package>/mutants.out (see docs/mutants.md); not part of ci";

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "ci" => ci(),
        "tidy" => {
            let problems = tidy::check(&workspace_root());
            if problems.is_empty() {
                eprintln!("tidy: ok");
                Ok(())
            } else {
                Err(problems.join("\n"))
            }
        }
        "paper" => paper::paper(&workspace_root()),
        "timing" => paper::timing(&workspace_root()),
        "isa-check" => builds::isa_check(&workspace_root()),
        "bench-sweep" => match std::env::args().nth(2).map(|n| n.parse::<u64>()) {
            None => builds::bench_sweep(&workspace_root(), 40),
            Some(Ok(n)) if n > 0 => builds::bench_sweep(&workspace_root(), n),
            Some(_) => {
                Err("bench-sweep: the runs per sweep must be a whole number > 0".to_string())
            }
        },
        "mutants" => {
            let args: Vec<String> = std::env::args().skip(2).collect();
            mutants::mutants(&workspace_root(), &args)
        }
        "help" | "--help" | "-h" => {
            eprintln!("{USAGE}");
            Ok(())
        }
        "" => Err(format!("name a task\n\n{USAGE}")),
        _ => Err(format!("unknown task `{task}`\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
