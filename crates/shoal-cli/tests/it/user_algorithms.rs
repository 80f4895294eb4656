//! A user's own algorithm beside the built-ins, through the command line as a library
//! (`App::algorithm`): the proposed method with a planner of the user's.

use std::ffi::OsString;
use std::path::Path;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use shoal_cli::App;
use shoal_sim::shoal_behavior::planner::{
    HeadingChoice, LocalPlanner, PlanFailure, PlanRequest, SectorPlanner, SectorTerms,
};

use crate::{deterministic_metrics, scenario, scratch};

/// The sector planner, counting the plans asked of it (across every vehicle of every run).
struct CountingPlanner {
    inner: SectorPlanner,
    plans: Arc<AtomicUsize>,
}

impl LocalPlanner for CountingPlanner {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        self.plans.fetch_add(1, Ordering::Relaxed);
        self.inner.plan(request)
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        self.inner.sector_terms()
    }
}

/// The command line with "counted": the proposed method with the counting planner.
fn app_with_counted(plans: &Arc<AtomicUsize>) -> App {
    let plans = plans.clone();
    App::new().algorithm(
        "counted",
        "the proposed method, its planner counting its plans",
        move |scenario| {
            let inner = SectorPlanner::new(scenario.behavior.planner).map_err(|e| e.to_string())?;
            shoal_sim::proposed_pilots_with(scenario, || CountingPlanner {
                inner: inner.clone(),
                plans: plans.clone(),
            })
            .map_err(|e| e.to_string())
        },
    )
}

fn args(words: &[&str], scenario: &Path, out: &Path) -> Vec<OsString> {
    let mut all: Vec<OsString> = vec!["shoal".into()];
    all.extend(words.iter().map(|w| OsString::from(*w)));
    all.push(scenario.into());
    all.push("--out".into());
    all.push(out.into());
    all
}

#[test]
fn a_users_algorithm_runs_beside_the_built_ins_through_the_library() {
    let plans = Arc::new(AtomicUsize::new(0));
    let app = app_with_counted(&plans);
    let (mine, theirs) = (scratch("user-mine"), scratch("user-theirs"));
    let path = scenario("single-discrete");
    let code = app.run_from(args(&["run", "--algorithm", "counted"], &path, &mine));
    assert_eq!(code, ExitCode::SUCCESS);
    assert!(plans.load(Ordering::Relaxed) > 0, "its planner planned");
    let code = app.run_from(args(&["run", "--algorithm", "proposed"], &path, &theirs));
    assert_eq!(code, ExitCode::SUCCESS);
    // The same planner behind the seam: the same run.
    assert_eq!(
        std::fs::read(mine.join("trajectory.csv")).unwrap(),
        std::fs::read(theirs.join("trajectory.csv")).unwrap()
    );
    let metrics = deterministic_metrics(&mine.join("metrics.json"));
    assert_eq!(metrics["algorithm"], "counted");
    // And in a comparison, beside the built-in.
    let both = scratch("user-compare");
    let code = app.run_from(args(
        &["compare", "--algorithms", "proposed,counted"],
        &path,
        &both,
    ));
    assert_eq!(code, ExitCode::SUCCESS);
    assert!(both.join("counted/metrics.json").exists());
    // A name taken twice stops every command before it starts.
    let twice = app_with_counted(&plans).algorithm("proposed", "again", |_| Ok(Vec::new()));
    let refused = scratch("user-twice");
    let code = twice.run_from(args(&["run", "--algorithm", "counted"], &path, &refused));
    assert_eq!(code, ExitCode::from(2));
    assert!(!refused.join("metrics.json").exists());
    for dir in [mine, theirs, both, refused] {
        let _ = std::fs::remove_dir_all(dir);
    }
}
