//! `cargo xtask mutants`: mutation testing with cargo-mutants of the crates whose tests should
//! catch every change of behaviour (geometry, formation, planner, behaviours). Slow (each mutant
//! is a build and a test run), so it is not part of `ci`; docs/mutants.md has the last results
//! and the survivors judged equivalent.

use std::path::Path;
use std::process::Command;

/// The packages mutated, in order.
pub(crate) const PACKAGES: [&str; 4] = [
    "shoal-geom",
    "shoal-formation",
    "shoal-planner",
    "shoal-behavior",
];

/// Seconds a mutant's tests may run before it counts as a timeout (a mutant can loop forever).
const TIMEOUT_S: &str = "120";

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_string())
}

/// The packages named by `args`: every one of [`PACKAGES`], or the one after `--package`.
fn selected(args: &[String]) -> Result<Vec<&'static str>, String> {
    match args {
        [] => Ok(PACKAGES.to_vec()),
        [flag, name] if flag == "--package" || flag == "-p" => PACKAGES
            .iter()
            .find(|p| *p == name)
            .map(|p| vec![*p])
            .ok_or_else(|| {
                format!(
                    "mutants: `{name}` is not one of the mutated packages ({})",
                    PACKAGES.join(", ")
                )
            }),
        _ => Err(format!(
            "mutants: unexpected arguments `{}` (usage: cargo xtask mutants [--package NAME])",
            args.join(" ")
        )),
    }
}

/// Whether `cargo mutants` can be run.
fn installed() -> bool {
    Command::new(cargo())
        .args(["mutants", "--version"])
        .output()
        .is_ok_and(|out| out.status.success())
}

/// Runs cargo-mutants over the selected packages, one after the other, each with its own output
/// directory `target/mutants/<package>` (cargo-mutants writes `mutants.out` inside it).
pub(crate) fn mutants(root: &Path, args: &[String]) -> Result<(), String> {
    let packages = selected(args)?;
    if !installed() {
        return Err("mutants: cargo-mutants is not installed; install it with \
             `cargo install cargo-mutants --locked`"
            .to_string());
    }
    let mut failed = Vec::new();
    for package in packages {
        let output = root.join("target").join("mutants").join(package);
        // cargo-mutants creates `mutants.out` inside the folder, not the folder's parents.
        std::fs::create_dir_all(&output)
            .map_err(|e| format!("mutants: cannot create {}: {e}", output.display()))?;
        let output = output.to_string_lossy();
        let args = [
            "mutants",
            "--package",
            package,
            "--no-shuffle",
            "-j",
            "1",
            "--timeout",
            TIMEOUT_S,
            "--output",
            &output,
        ];
        eprintln!("$ cargo {}", args.join(" "));
        let status = Command::new(cargo())
            .args(args)
            .current_dir(root)
            .status()
            .map_err(|e| format!("could not start cargo mutants: {e}"))?;
        // cargo-mutants exits 2 when mutants were missed, 3 on timeouts: go on with the next
        // package and report at the end.
        if !status.success() {
            failed.push(format!("{package} ({status})"));
        }
    }
    if failed.is_empty() {
        eprintln!("mutants: every mutant was caught or unviable");
        Ok(())
    } else {
        Err(format!(
            "mutants: missed or timed-out mutants in {}; see target/mutants/<package>/mutants.out/\
             missed.txt and timeout.txt, and docs/mutants.md for the survivors judged equivalent",
            failed.join(", ")
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn strings(args: &[&str]) -> Vec<String> {
        args.iter().map(|a| a.to_string()).collect()
    }

    #[test]
    fn no_argument_selects_every_package() {
        assert_eq!(selected(&[]).unwrap(), PACKAGES);
    }

    #[test]
    fn one_package_can_be_chosen() {
        assert_eq!(
            selected(&strings(&["--package", "shoal-formation"])).unwrap(),
            ["shoal-formation"]
        );
        assert!(selected(&strings(&["--package", "shoal-sim"])).is_err());
        assert!(selected(&strings(&["--package"])).is_err());
        assert!(selected(&strings(&["shoal-geom"])).is_err());
    }
}
