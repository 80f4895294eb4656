//! Tidy checks: the invariants of docs/ARCHITECTURE.md, stated as absences and checked by reading
//! the manifests and sources. Each returns the problems it found, in words a reviewer can act on.

use std::fs;
use std::path::{Path, PathBuf};

/// The layering of DESIGN.md §1: each crate and the shoal crates it may depend on.
pub(crate) const LAYERS: &[(&str, &[&str])] = &[
    ("shoal-geom", &[]),
    ("shoal-planner", &["shoal-geom"]),
    ("shoal-formation", &["shoal-geom"]),
    ("shoal-vehicle", &["shoal-geom"]),
    (
        "shoal-behavior",
        &["shoal-planner", "shoal-formation", "shoal-geom"],
    ),
    (
        "shoal-sim",
        &["shoal-behavior", "shoal-vehicle", "shoal-geom"],
    ),
    (
        "shoal-baselines",
        &[
            "shoal-behavior",
            "shoal-planner",
            "shoal-formation",
            "shoal-geom",
        ],
    ),
    ("shoal-report", &["shoal-sim", "shoal-geom"]),
    ("shoal-sweep", &["shoal-sim"]),
    (
        "shoal-cli",
        &[
            "shoal-report",
            "shoal-sweep",
            "shoal-sim",
            "shoal-baselines",
        ],
    ),
];

/// Crates that decide or model motion: no I/O, no clock, no global randomness.
pub(crate) const PURE: &[&str] = &[
    "shoal-geom",
    "shoal-planner",
    "shoal-formation",
    "shoal-vehicle",
    "shoal-behavior",
    "shoal-baselines",
];

/// Dependencies that mean I/O, a clock, threads of their own or an OS-seeded generator.
const IMPURE_DEPENDENCIES: &[&str] = &[
    "ron",
    "serde_json",
    "csv",
    "toml",
    "plotters",
    "clap",
    "indicatif",
    "rayon",
    "tokio",
    "async-std",
    "chrono",
    "time",
    "getrandom",
    "rerun",
    "dirs",
    "tempfile",
];

/// Source fragments that mean the same, caught even without a dependency.
const IMPURE_SOURCE: &[&str] = &[
    "std::fs",
    "std::io",
    "std::net",
    "std::time",
    "std::thread",
    "std::env",
    "std::process",
    "SystemTime",
    "Instant::now",
    "thread_rng",
    "rand::rng()",
    "from_os_rng",
    "println!",
    "eprintln!",
];

fn crate_dirs(root: &Path) -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = fs::read_dir(root.join("crates"))
        .map(|entries| {
            entries
                .filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.join("Cargo.toml").exists())
                .collect()
        })
        .unwrap_or_default();
    dirs.sort();
    dirs
}

fn manifest(dir: &Path) -> Result<toml::Table, String> {
    let path = dir.join("Cargo.toml");
    let text = fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    text.parse::<toml::Table>()
        .map_err(|e| format!("{}: {e}", path.display()))
}

fn dependency_names(manifest: &toml::Table, section: &str) -> Vec<String> {
    manifest
        .get(section)
        .and_then(|v| v.as_table())
        .map(|t| t.keys().cloned().collect())
        .unwrap_or_default()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// Every crate is in the layering table and depends only on the shoal crates it allows.
pub(crate) fn layering(root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for dir in crate_dirs(root) {
        let m = match manifest(&dir) {
            Ok(m) => m,
            Err(e) => {
                problems.push(e);
                continue;
            }
        };
        let name = m
            .get("package")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or("?")
            .to_string();
        let Some((_, allowed)) = LAYERS.iter().find(|(n, _)| *n == name) else {
            problems.push(format!(
                "crate `{name}` is not in the layering of DESIGN.md §1 (xtask/src/tidy.rs LAYERS)"
            ));
            continue;
        };
        for section in ["dependencies", "build-dependencies"] {
            for dep in dependency_names(&m, section) {
                if dep.starts_with("shoal-") && !allowed.contains(&dep.as_str()) {
                    problems.push(format!(
                        "`{name}` depends on `{dep}`, which the layering does not allow"
                    ));
                }
            }
        }
        // Dev-dependencies may use test doubles of lower layers, never of higher ones.
        for dep in dependency_names(&m, "dev-dependencies") {
            if dep.starts_with("shoal-") && dep != name && !allowed.contains(&dep.as_str()) {
                problems.push(format!(
                    "`{name}` dev-depends on `{dep}`, which the layering does not allow"
                ));
            }
        }
    }
    problems
}

/// Every `lib.rs` opens with a `//!` line saying what the crate is for.
pub(crate) fn crate_docs(root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    let mut libs: Vec<PathBuf> = crate_dirs(root)
        .into_iter()
        .map(|d| d.join("src/lib.rs"))
        .collect();
    libs.push(root.join("benches/src/lib.rs"));
    for lib in libs.into_iter().filter(|p| p.exists()) {
        let first = fs::read_to_string(&lib)
            .ok()
            .and_then(|t| t.lines().next().map(str::to_string))
            .unwrap_or_default();
        if !first.starts_with("//!") {
            problems.push(format!(
                "{} does not open with a `//!` line stating the crate's job",
                lib.display()
            ));
        }
    }
    problems
}

/// Crates that decide or model motion neither depend on nor call I/O, clocks or OS randomness.
pub(crate) fn purity(root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for dir in crate_dirs(root) {
        let Ok(m) = manifest(&dir) else { continue };
        let name = m
            .get("package")
            .and_then(|p| p.get("name"))
            .and_then(|n| n.as_str())
            .unwrap_or("?")
            .to_string();
        if !PURE.contains(&name.as_str()) {
            continue;
        }
        for dep in dependency_names(&m, "dependencies") {
            if IMPURE_DEPENDENCIES.contains(&dep.as_str()) {
                problems.push(format!("`{name}` depends on `{dep}`: crates below shoal-sim do no I/O and read no clock"));
            }
        }
        let mut files = Vec::new();
        rust_files(&dir.join("src"), &mut files);
        for file in files {
            let Ok(text) = fs::read_to_string(&file) else {
                continue;
            };
            for (line_no, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                for fragment in IMPURE_SOURCE {
                    if code.contains(fragment) {
                        problems.push(format!(
                            "{}:{}: `{fragment}` in `{name}`: crates below shoal-sim do no I/O, read no clock and own no global RNG",
                            file.display(),
                            line_no + 1
                        ));
                    }
                }
            }
        }
    }
    problems
}

/// Crates whose code decides from what a vehicle senses and is told: they never see the true
/// world, only scans, perceived hulls and messages.
const BLIND: &[&str] = &["shoal-planner", "shoal-behavior", "shoal-baselines"];

/// Sources of the blind crates allowed to name the true world, with the reason.
const SIGHTED: &[(&str, &str)] = &[(
    "crates/shoal-behavior/src/testing.rs",
    "the test doubles play the simulator's part: they ping a world to make the scans a pilot is given",
)];

/// No pilot, planner, behaviour or baseline source names the true `World` (the simulator's
/// ground truth): what a pilot decides from must be what its vehicle could know.
pub(crate) fn blindness(root: &Path) -> Vec<String> {
    let mut problems = Vec::new();
    for name in BLIND {
        let dir = root.join("crates").join(name);
        let mut files = Vec::new();
        rust_files(&dir.join("src"), &mut files);
        for file in files {
            let relative = file.strip_prefix(root).unwrap_or(&file);
            if SIGHTED.iter().any(|(path, _)| relative == Path::new(path)) {
                continue;
            }
            let Ok(text) = fs::read_to_string(&file) else {
                continue;
            };
            for (line_no, line) in text.lines().enumerate() {
                let code = line.split("//").next().unwrap_or("");
                if names_the_world(code) {
                    problems.push(format!(
                        "{}:{}: `World` in `{name}`: pilots, planners and baselines decide from \
                         what the vehicle senses, never from the true world",
                        relative.display(),
                        line_no + 1
                    ));
                }
            }
        }
    }
    problems
}

/// Whether a line of code names the type `World` (as a whole word).
fn names_the_world(code: &str) -> bool {
    code.match_indices("World").any(|(at, _)| {
        let before = code[..at].chars().next_back();
        let after = code[at + "World".len()..].chars().next();
        let word = |c: Option<char>| c.is_some_and(|c| c.is_alphanumeric() || c == '_');
        !word(before) && !word(after)
    })
}

/// All tidy checks.
pub(crate) fn check(root: &Path) -> Vec<String> {
    let mut problems = layering(root);
    problems.extend(crate_docs(root));
    problems.extend(purity(root));
    problems.extend(blindness(root));
    problems
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root() -> PathBuf {
        crate::workspace_root()
    }

    #[test]
    fn crates_respect_the_layering() {
        let problems = layering(&root());
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn every_lib_opens_with_its_job() {
        let problems = crate_docs(&root());
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn no_pilot_names_the_true_world() {
        let problems = blindness(&root());
        assert!(problems.is_empty(), "{}", problems.join("\n"));
        assert!(names_the_world("fn f(w: &World) {}"));
        assert!(names_the_world("use shoal_geom::{World, Hull};"));
        assert!(!names_the_world("let world_size = WorldBox::default();"));
        assert!(!names_the_world("struct MyWorldView;"));
    }

    #[test]
    fn nothing_below_the_simulator_does_io_or_reads_a_clock() {
        let problems = purity(&root());
        assert!(problems.is_empty(), "{}", problems.join("\n"));
    }

    #[test]
    fn the_checks_catch_what_they_claim() {
        // A scratch workspace with one crate of each fault.
        let dir = std::env::temp_dir().join(format!("shoal-tidy-{}", std::process::id()));
        let bad = dir.join("crates/shoal-geom");
        fs::create_dir_all(bad.join("src")).unwrap();
        fs::write(
            bad.join("Cargo.toml"),
            "[package]\nname = \"shoal-geom\"\n[dependencies]\nshoal-sim = { path = \"x\" }\nron = \"0.12\"\n",
        )
        .unwrap();
        fs::write(bad.join("src/lib.rs"), "use std::time::Instant;\n").unwrap();
        let stray = dir.join("crates/shoal-extra");
        fs::create_dir_all(stray.join("src")).unwrap();
        fs::write(
            stray.join("Cargo.toml"),
            "[package]\nname = \"shoal-extra\"\n",
        )
        .unwrap();
        assert_eq!(layering(&dir).len(), 2, "{:?}", layering(&dir));
        assert_eq!(crate_docs(&dir).len(), 1);
        assert_eq!(purity(&dir).len(), 2, "{:?}", purity(&dir));
        fs::remove_dir_all(&dir).unwrap();
    }
}
