//! Running plans: the records, resumption after a kill, shards and thread counts that change
//! nothing, and a changed scenario refused.

use std::path::Path;

use shoal_sweep::summary::{self, Rows, Summary};
use shoal_sweep::{Options, Shard, SweepError, execute};

use crate::plans::plan;
use crate::{TwoAlgorithms, scratch};

const BODY: &str = r#"name: "t", algorithms: ["proposed", "cautious"], repetitions: 3,
    set: ["sonar.range_sigma=0.5", "duration_s=120.0"],
    axes: [(path: "behavior.alpha", values: [0.5, 2.0])]"#;

fn options(jobs: usize, shard: Shard, build: &str) -> Options<'static> {
    Options {
        jobs,
        shard,
        keep: None,
        build: Some(build.to_string()),
        allow_other_build: false,
    }
}

fn run(dir: &Path, jobs: usize, shard: Shard) -> shoal_sweep::Report {
    let p = plan(BODY).unwrap();
    execute(&p, dir, &TwoAlgorithms, &options(jobs, shard, "b1"), &()).unwrap()
}

/// Every records line of a folder, sorted.
fn lines(dir: &Path) -> Vec<String> {
    let mut all = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if name.starts_with("runs") && name.ends_with(".jsonl") {
            let text = std::fs::read_to_string(&path).unwrap();
            assert!(
                text.is_empty() || text.ends_with('\n'),
                "{name} ends mid-line"
            );
            all.extend(text.lines().map(str::to_string));
        }
    }
    all.sort();
    all
}

fn summary_bytes(dirs: &[std::path::PathBuf]) -> (String, String) {
    let rows = Rows::load(dirs).unwrap();
    let s = Summary::of(&rows);
    (serde_json::to_string_pretty(&s).unwrap(), s.markdown("t"))
}

#[test]
fn threads_and_shards_change_nothing() {
    let (one, two, sharded) = (scratch("jobs1"), scratch("jobs2"), scratch("shards"));
    let r1 = run(&one, 1, Shard::WHOLE);
    assert_eq!((r1.planned, r1.ran, r1.errors.len()), (12, 12, 0));
    run(&two, 2, Shard::WHOLE);
    for i in 0..4 {
        let r = run(&sharded, 1, Shard::new(i, 4).unwrap());
        assert_eq!(r.ran, 3);
        assert!(
            sharded
                .join(format!("runs.shard-{}-of-4.jsonl", i + 1))
                .exists()
        );
    }
    let reference = lines(&one);
    assert_eq!(reference.len(), 12);
    assert_eq!(lines(&two), reference);
    assert_eq!(lines(&sharded), reference);
    let s1 = summary_bytes(std::slice::from_ref(&one));
    assert_eq!(summary_bytes(std::slice::from_ref(&two)), s1);
    assert_eq!(summary_bytes(std::slice::from_ref(&sharded)), s1);
    // No wall clock in a record.
    assert!(!reference[0].contains("wall_time") && !reference[0].contains("decision_us"));
    // The noise makes the seeds matter.
    let rows = Rows::load(std::slice::from_ref(&one)).unwrap();
    let paths: Vec<String> = rows
        .rows
        .iter()
        .filter(|r| r.algorithm == "proposed" && r.cell["behavior.alpha"] == "0.5")
        .map(|r| format!("{:?}", r.vehicles[0].path_length_m))
        .collect();
    assert_eq!(paths.len(), 3);
    assert!(paths[0] != paths[1] || paths[1] != paths[2], "{paths:?}");
    // Summaries can be written and hold every group and comparison.
    let summary = Summary::of(&rows);
    assert_eq!(summary.groups.len(), 4);
    assert_eq!(summary.comparisons.len(), 2);
    assert!(summary.comparisons.iter().all(|c| c.pairs == 3));
    summary::write(&one, &summary, "t").unwrap();
    assert!(one.join("summary.md").exists() && one.join("summary.json").exists());
    for dir in [one, two, sharded] {
        let _ = std::fs::remove_dir_all(dir);
    }
}

#[test]
fn a_killed_sweep_resumes_where_it_stopped() {
    let dir = scratch("resume");
    let reference = scratch("resume-ref");
    run(&reference, 2, Shard::WHOLE);
    let complete = lines(&reference);
    // A sweep killed after five runs, in the middle of writing the sixth line.
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(reference.join("runs.jsonl")).unwrap();
    let kept: Vec<&str> = text.lines().take(5).collect();
    let sixth = text.lines().nth(5).unwrap();
    let cut = format!("{}\n{}", kept.join("\n"), &sixth[..sixth.len() / 2]);
    std::fs::write(dir.join("runs.jsonl"), cut).unwrap();
    let r = run(&dir, 2, Shard::WHOLE);
    assert_eq!((r.done_before, r.ran), (5, 7));
    assert_eq!(lines(&dir), complete);
    // Once more: nothing is left to do.
    let r = run(&dir, 2, Shard::WHOLE);
    assert_eq!((r.done_before, r.ran), (12, 0));
    assert_eq!(lines(&dir), complete);
    for d in [dir, reference] {
        let _ = std::fs::remove_dir_all(d);
    }
}

#[test]
fn a_changed_scenario_is_not_mixed_with_old_runs() {
    let dir = scratch("changed");
    run(&dir, 2, Shard::new(0, 4).unwrap());
    let other = plan(&BODY.replace("duration_s=120.0", "duration_s=110.0")).unwrap();
    let e = execute(
        &other,
        &dir,
        &TwoAlgorithms,
        &options(1, Shard::new(0, 4).unwrap(), "b1"),
        &(),
    )
    .unwrap_err();
    assert!(matches!(e, SweepError::Changed { .. }), "{e}");
    assert!(e.to_string().contains("new folder"), "{e}");
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn another_build_does_not_resume_a_folder() {
    let dir = scratch("build");
    run(&dir, 2, Shard::new(1, 4).unwrap());
    let p = plan(BODY).unwrap();
    let e = execute(
        &p,
        &dir,
        &TwoAlgorithms,
        &options(2, Shard::WHOLE, "b2"),
        &(),
    )
    .unwrap_err();
    assert!(matches!(e, SweepError::OtherBuild { .. }), "{e}");
    let mut allow = options(2, Shard::WHOLE, "b2");
    allow.allow_other_build = true;
    let r = execute(&p, &dir, &TwoAlgorithms, &allow, &()).unwrap();
    assert_eq!((r.done_before, r.ran), (3, 9));
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_corrupt_record_is_named() {
    let dir = scratch("corrupt");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("runs.jsonl"), "{\"id\": 1}\nnot json\n").unwrap();
    let e = Rows::load(std::slice::from_ref(&dir))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("runs.jsonl:1") || e.contains("runs.jsonl:2"),
        "{e}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
