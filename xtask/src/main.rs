//! xtask: project chores run as `cargo xtask <task>`: `ci` (what `.ci/run` checks), `tidy`
//! (the architecture's invariants, also run as ordinary tests) and `paper` (re-runs the paper's
//! experiments and regenerates `docs/results.md` with its figures).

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
  paper  build the release CLI, re-run the paper's experiments from scenarios/ and write
         docs/results.md, docs/results/<scenario>/ (figures) and docs/results/timing.md;
         the binary is looked for in $CARGO_TARGET_DIR/release, else target/release";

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
