//! The verdict rules of `docs/results.md`: for each claim of the paper's §3, a fixed test on our
//! measured numbers that says "reproduced", "partly" or "not reproduced". The rules were written
//! before looking at the numbers they judge and are not adjusted to them.
//!
//! Common ground:
//! - A run *reached* when every vehicle arrived and nothing touched anything. A run that did not
//!   reach (collision, timeout, stuck, no admissible heading) counts against its algorithm: a
//!   comparison "proposed is better than X" holds against a failed X when the proposed run reached,
//!   and never holds when the proposed run itself failed.
//! - A claim checked over several scenes is *reproduced* when it holds in every scene, *not
//!   reproduced* when it holds in none, *partly* otherwise. A section with several claims is
//!   reproduced when all are, not reproduced when none is even partly, partly otherwise.
//! - Ties do not count as "better": equal recovery times (often both 0 s) do not show "faster".

use super::run::Run;

/// Obstacle safety distance D_min, m: the paper's Table 3 value and our default
/// (`obstacle_safety`, and the leader's `inline_safety` in the narrow waterway).
pub(crate) const SAFETY_DISTANCE_M: f64 = 10.0;
/// Formation deviation below which the formation counts as recovered, m (the paper's 7.5).
pub(crate) const RECOVERY_THRESHOLD_M: f64 = 7.5;
/// Two minimum obstacle clearances are "comparable" when the smaller is at least this fraction
/// of the larger.
pub(crate) const COMPARABLE_CLEARANCE_RATIO: f64 = 0.8;

/// The narrow waterway's geometry along x, m, from `scenarios/narrow-waterway.ron`: the 40 m
/// section starts here...
pub(crate) const WATERWAY_40M_FROM_X: f64 = 150.0;
/// ...the first 28 m section (narrower than the triangle's minimum compressible width) here...
pub(crate) const WATERWAY_28M_FROM_X: f64 = 300.0;
/// ...and the last section ends here.
pub(crate) const WATERWAY_EXIT_X: f64 = 660.0;

/// How well a claim of the paper came out in our runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Verdict {
    Reproduced,
    Partly,
    NotReproduced,
}

impl Verdict {
    /// The word results.md prints.
    pub(crate) fn label(self) -> &'static str {
        match self {
            Verdict::Reproduced => "reproduced",
            Verdict::Partly => "partly",
            Verdict::NotReproduced => "not reproduced",
        }
    }

    /// All checks hold: reproduced; none: not reproduced; some: partly.
    pub(crate) fn of_checks(checks: &[bool]) -> Verdict {
        let holding = checks.iter().filter(|c| **c).count();
        if !checks.is_empty() && holding == checks.len() {
            Verdict::Reproduced
        } else if holding == 0 {
            Verdict::NotReproduced
        } else {
            Verdict::Partly
        }
    }

    /// All reproduced: reproduced; all not reproduced: not reproduced; else partly.
    pub(crate) fn combine(verdicts: &[Verdict]) -> Verdict {
        if !verdicts.is_empty() && verdicts.iter().all(|v| *v == Verdict::Reproduced) {
            Verdict::Reproduced
        } else if verdicts.iter().all(|v| *v == Verdict::NotReproduced) {
            Verdict::NotReproduced
        } else {
            Verdict::Partly
        }
    }
}

/// One claim, its verdict and what we found, in a sentence.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Claim {
    /// The claim, in our words.
    pub(crate) claim: &'static str,
    pub(crate) verdict: Verdict,
    /// What the numbers say.
    pub(crate) finding: String,
}

/// The verdict of a section: the combination of its claims'.
pub(crate) fn overall(claims: &[Claim]) -> Verdict {
    Verdict::combine(&claims.iter().map(|c| c.verdict).collect::<Vec<_>>())
}

fn f(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "none".to_string()
    }
}

fn opt(x: Option<f64>, decimals: usize) -> String {
    x.map_or("none".to_string(), |x| f(x, decimals))
}

/// How a run ended, for a sentence: "reached" or "ended in a collision" etc.
fn ended(run: &Run) -> String {
    if run.reached() {
        "reached the goal".to_string()
    } else {
        format!("did not reach the goal ({})", run.outcome)
    }
}

/// `proposed` is better than `other` on a figure where lower is better: the proposed run
/// reached, and `other` failed or has a strictly larger value.
fn lower_wins(proposed: &Run, p: Option<f64>, other: &Run, o: Option<f64>) -> bool {
    if !proposed.reached() {
        return false;
    }
    if !other.reached() {
        return true;
    }
    match (p, o) {
        (Some(p), Some(o)) => p < o,
        (Some(_), None) => true,
        _ => false,
    }
}

fn leader_heading_change(run: &Run) -> Option<f64> {
    run.leader().map(|v| v.heading_change_deg)
}

/// Table 1: in every single-vehicle scene the vehicle reaches the goal without collision and
/// keeps at least D_min from every obstacle.
pub(crate) fn single_vehicle_safety(runs: &[&Run]) -> Claim {
    let ok = |r: &Run| r.reached() && r.min_obstacle_clearance_m >= SAFETY_DISTANCE_M;
    let checks: Vec<bool> = runs.iter().map(|r| ok(r)).collect();
    let closest = runs.iter().min_by(|a, b| {
        a.min_obstacle_clearance_m
            .total_cmp(&b.min_obstacle_clearance_m)
    });
    let mut finding = format!(
        "{} of {} scenes reached the goal with at least {} m clearance",
        checks.iter().filter(|c| **c).count(),
        runs.len(),
        f(SAFETY_DISTANCE_M, 0)
    );
    if let Some(c) = closest {
        finding += &format!(
            "; the smallest clearance was {} m ({})",
            f(c.min_obstacle_clearance_m, 2),
            c.scenario
        );
    }
    let failed: Vec<String> = runs
        .iter()
        .filter(|r| !ok(r))
        .map(|r| format!("{} {}", r.scenario, ended(r)))
        .collect();
    if !failed.is_empty() {
        finding += &format!("; {}", failed.join(", "));
    }
    finding.push('.');
    Claim {
        claim: "the vehicle crosses every obstacle field, keeping an adequate safety distance",
        verdict: Verdict::of_checks(&checks),
        finding,
    }
}

/// Table 2: proposed vs APF vs RRT in the discrete scene.
pub(crate) fn single_vehicle_comparison(proposed: &Run, apf: &Run, rrt: &Run) -> Vec<Claim> {
    let (cp, ca) = (
        proposed.min_obstacle_clearance_m,
        apf.min_obstacle_clearance_m,
    );
    let comparable = cp.min(ca) >= COMPARABLE_CLEARANCE_RATIO * cp.max(ca);
    let (hp, ha, hr) = (
        leader_heading_change(proposed),
        leader_heading_change(apf),
        leader_heading_change(rrt),
    );
    let smoother = lower_wins(proposed, hp, apf, ha);
    let time = |r: &Run| r.reached().then_some(r.sim_time_s);
    let faster = lower_wins(proposed, time(proposed), apf, time(apf));
    let tortuous = match (hp, hr) {
        (Some(p), Some(r)) => proposed.reached() && r > p,
        _ => false,
    };
    let rrt_note = if rrt.reached() {
        String::new()
    } else {
        format!("; RRT {}", ended(rrt))
    };
    vec![
        Claim {
            claim: "the proposed planner and APF keep comparable safety distances",
            verdict: Verdict::of_checks(&[comparable]),
            finding: format!(
                "smallest obstacle clearance: proposed {} m, APF {} m (comparable means the smaller is at least {:.0} % of the larger).",
                f(cp, 2),
                f(ca, 2),
                COMPARABLE_CLEARANCE_RATIO * 100.0
            ),
        },
        Claim {
            claim: "the proposed planner's path is smoother than APF's",
            verdict: Verdict::of_checks(&[smoother]),
            finding: format!(
                "heading change while avoiding: proposed {} deg, APF {} deg (APF {}).",
                opt(hp, 1),
                opt(ha, 1),
                ended(apf)
            ),
        },
        Claim {
            claim: "the proposed planner's runtime (time to the goal) is shorter than APF's",
            verdict: Verdict::of_checks(&[faster]),
            finding: format!(
                "time to the goal: proposed {} s, APF {} s.",
                opt(time(proposed), 1),
                opt(time(apf), 1)
            ),
        },
        Claim {
            claim: "RRT's path is more tortuous than the proposed planner's",
            verdict: Verdict::of_checks(&[tortuous]),
            finding: format!(
                "heading change while avoiding: RRT {} deg vs proposed {} deg{rrt_note}.",
                opt(hr, 1),
                opt(hp, 1)
            ),
        },
    ]
}

/// Table 5 and the five-vehicle runs: every vehicle reaches the goal without collision, the
/// mean formation deviation stays below the recovery threshold and the formation recovers
/// after the last avoidance (a finite recovery time).
pub(crate) fn formation_keeps_and_recovers(runs: &[&Run], claim: &'static str) -> Claim {
    let ok = |r: &Run| {
        r.reached()
            && r.mean_formation_deviation_m
                .is_some_and(|d| d < RECOVERY_THRESHOLD_M)
            && r.formation_recovery_time_s.is_some()
    };
    let checks: Vec<bool> = runs.iter().map(|r| ok(r)).collect();
    let parts: Vec<String> = runs
        .iter()
        .map(|r| {
            format!(
                "{}: {}, mean deviation {} m, recovery {} s",
                r.scenario,
                if r.reached() { "reached" } else { &r.outcome },
                opt(r.mean_formation_deviation_m, 2),
                opt(r.formation_recovery_time_s, 1)
            )
        })
        .collect();
    Claim {
        claim,
        verdict: Verdict::of_checks(&checks),
        finding: format!(
            "{} of {} scenes pass ({}).",
            checks.iter().filter(|c| **c).count(),
            runs.len(),
            parts.join("; ")
        ),
    }
}

/// The scenes where a check held only because the baseline did not reach, as a clause
/// ("" when there are none).
fn by_default_clause(checks: &[bool], pairs: &[(&Run, &Run)], name: &str) -> String {
    let failed: Vec<String> = checks
        .iter()
        .zip(pairs)
        .filter(|(c, (_, o))| **c && !o.reached())
        .map(|(_, (_, o))| format!("{} ({})", o.scenario, o.outcome))
        .collect();
    if failed.is_empty() {
        String::new()
    } else {
        format!(
            " ({} of them only because {name} did not reach the goal: {})",
            failed.len(),
            failed.join(", ")
        )
    }
}

fn proposed_failures_clause(pairs: &[(&Run, &Run)]) -> String {
    let failed: Vec<String> = pairs
        .iter()
        .filter(|(p, _)| !p.reached())
        .map(|(p, _)| format!("{} ({})", p.scenario, p.outcome))
        .collect();
    if failed.is_empty() {
        String::new()
    } else {
        format!(
            "; the proposed method itself did not reach the goal in {}",
            failed.join(", ")
        )
    }
}

fn count(checks: &[bool]) -> usize {
    checks.iter().filter(|c| **c).count()
}

/// Table 6: proposed vs formation APF, scene by scene.
pub(crate) fn formation_vs_apf(pairs: &[(&Run, &Run)]) -> Vec<Claim> {
    let deviation: Vec<bool> = pairs
        .iter()
        .map(|(p, a)| {
            lower_wins(
                p,
                p.mean_formation_deviation_m,
                a,
                a.mean_formation_deviation_m,
            )
        })
        .collect();
    let recovery: Vec<bool> = pairs
        .iter()
        .map(|(p, a)| {
            p.formation_recovery_time_s.is_some()
                && lower_wins(
                    p,
                    p.formation_recovery_time_s,
                    a,
                    a.formation_recovery_time_s,
                )
        })
        .collect();
    let own = proposed_failures_clause(pairs);
    let ties = pairs
        .iter()
        .filter(|(p, a)| {
            a.reached()
                && p.formation_recovery_time_s.is_some()
                && p.formation_recovery_time_s == a.formation_recovery_time_s
        })
        .count();
    let ties = if ties > 0 {
        format!("; equal recovery times in {ties} (a tie is not faster)")
    } else {
        String::new()
    };
    vec![
        Claim {
            claim: "the proposed method keeps a smaller mean formation deviation than APF",
            verdict: Verdict::of_checks(&deviation),
            finding: format!(
                "smaller in {} of {} scenes{}{own}.",
                count(&deviation),
                pairs.len(),
                by_default_clause(&deviation, pairs, "APF")
            ),
        },
        Claim {
            claim: "the proposed method recovers the formation faster than APF",
            verdict: Verdict::of_checks(&recovery),
            finding: format!(
                "faster in {} of {} scenes{}{ties}{own}.",
                count(&recovery),
                pairs.len(),
                by_default_clause(&recovery, pairs, "APF")
            ),
        },
    ]
}

/// Table 7: proposed vs formation split, scene by scene.
pub(crate) fn formation_vs_split(pairs: &[(&Run, &Run)]) -> Vec<Claim> {
    let spread: Vec<bool> = pairs
        .iter()
        .map(|(p, s)| {
            p.reached()
                && (!s.reached()
                    || matches!(
                        (p.max_inter_vehicle_distance_m, s.max_inter_vehicle_distance_m),
                        (Some(p), Some(s)) if s > p
                    ))
        })
        .collect();
    let recovery: Vec<bool> = pairs
        .iter()
        .map(|(p, s)| {
            p.formation_recovery_time_s.is_some()
                && lower_wins(
                    p,
                    p.formation_recovery_time_s,
                    s,
                    s.formation_recovery_time_s,
                )
        })
        .collect();
    let safe: Vec<bool> = pairs
        .iter()
        .map(|(p, _)| p.reached() && p.min_obstacle_clearance_m >= SAFETY_DISTANCE_M)
        .collect();
    let own = proposed_failures_clause(pairs);
    let spreads: Vec<String> = pairs
        .iter()
        .map(|(p, s)| {
            format!(
                "{}: {} vs {} m",
                p.scenario,
                opt(s.max_inter_vehicle_distance_m, 1),
                opt(p.max_inter_vehicle_distance_m, 1)
            )
        })
        .collect();
    vec![
        Claim {
            claim: "splitting spreads the vehicles further apart than the proposed method",
            verdict: Verdict::of_checks(&spread),
            finding: format!(
                "largest inter-vehicle distance, split vs proposed: {}; larger under split in {} of {} scenes{}{own}.",
                spreads.join(", "),
                count(&spread),
                pairs.len(),
                by_default_clause(&spread, pairs, "split")
            ),
        },
        Claim {
            claim: "the proposed method recovers the formation faster than split",
            verdict: Verdict::of_checks(&recovery),
            finding: format!(
                "faster in {} of {} scenes{} (a tie is not faster){own}; recovery times, split vs proposed: {}.",
                count(&recovery),
                pairs.len(),
                by_default_clause(&recovery, pairs, "split"),
                pairs
                    .iter()
                    .map(|(p, s)| format!(
                        "{}: {} vs {} s",
                        p.scenario,
                        opt(s.formation_recovery_time_s, 1),
                        opt(p.formation_recovery_time_s, 1)
                    ))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        },
        Claim {
            claim: "the proposed method stays safe (goal reached, at least D_min from obstacles)",
            verdict: Verdict::of_checks(&safe),
            finding: format!("safe in {} of {} scenes.", count(&safe), pairs.len()),
        },
    ]
}

/// The narrow waterway, stage by stage (the paper's a-e).
pub(crate) fn narrow_waterway(run: &Run) -> Vec<Claim> {
    let switch_x = |i: usize| {
        run.formation_switches
            .get(i)
            .and_then(|s| run.leader_x_at(s.t))
    };
    let to_inline = run.formation_switches.iter().position(|s| s.to == "inline");
    let inline_x = to_inline.and_then(switch_x);
    let back = to_inline.and_then(|i| {
        run.formation_switches
            .iter()
            .enumerate()
            .skip(i + 1)
            .find(|(_, s)| s.to == "triangle")
            .map(|(j, _)| j)
    });
    let back_x = back.and_then(switch_x);
    let early_switch = run
        .formation_switches
        .iter()
        .enumerate()
        .any(|(i, _)| switch_x(i).is_some_and(|x| x < WATERWAY_40M_FROM_X));
    let followers: Vec<_> = run.followers().collect();
    let all_avoid =
        !followers.is_empty() && followers.iter().all(|v| v.time_in("avoid_obstacle") > 0.0);
    let all_follow = !followers.is_empty() && followers.iter().all(|v| v.time_in("follow") > 0.0);
    let inline_in_40 =
        inline_x.is_some_and(|x| (WATERWAY_40M_FROM_X..WATERWAY_28M_FROM_X).contains(&x));
    let leader_clearance = run
        .leader()
        .map_or(f64::NEG_INFINITY, |v| v.min_obstacle_clearance_m);
    let leader_safe = leader_clearance >= SAFETY_DISTANCE_M;
    let back_after_exit = back_x.is_some_and(|x| x >= WATERWAY_EXIT_X);
    let final_formation = run
        .formation_switches
        .last()
        .map_or("triangle", |s| s.to.as_str());
    let home = run.reached()
        && final_formation == "triangle"
        && run
            .final_formation_deviation_m
            .is_some_and(|d| d < RECOVERY_THRESHOLD_M);
    let follow_s: Vec<String> = followers
        .iter()
        .map(|v| format!("vehicle {} {} s", v.id, f(v.time_in("follow"), 1)))
        .collect();
    vec![
        Claim {
            claim: "(a, b) the triangle passes the 60 m section unchanged; both followers avoid the walls",
            verdict: Verdict::of_checks(&[!early_switch, all_avoid]),
            finding: format!(
                "{}; {}.",
                if early_switch {
                    "the formation changed before the 40 m section"
                } else {
                    "no formation change before the 40 m section"
                },
                if all_avoid {
                    "every follower avoided"
                } else {
                    "not every follower avoided"
                }
            ),
        },
        Claim {
            claim: "(b) the leader commands inline in the 40 m section, before the 28 m one, and keeps 10 m from the walls",
            verdict: Verdict::of_checks(&[inline_in_40, leader_safe]),
            finding: format!(
                "inline commanded with the leader at x = {} m (40 m section: {}..{} m); leader's smallest clearance {} m.",
                opt(inline_x, 1),
                f(WATERWAY_40M_FROM_X, 0),
                f(WATERWAY_28M_FROM_X, 0),
                f(leader_clearance, 2)
            ),
        },
        Claim {
            claim: "(c) in the column the followers follow the leader's trajectory points",
            verdict: Verdict::of_checks(&[all_follow]),
            finding: format!("time in the following behaviour: {}.", follow_s.join(", ")),
        },
        Claim {
            claim: "(d) after the waterway the leader commands the triangle again",
            verdict: Verdict::of_checks(&[back_after_exit]),
            finding: format!(
                "triangle commanded with the leader at x = {} m (the exit is at x = {} m).",
                opt(back_x, 1),
                f(WATERWAY_EXIT_X, 0)
            ),
        },
        Claim {
            claim: "(e) the group reaches the goal in the original formation",
            verdict: Verdict::of_checks(&[home]),
            finding: format!(
                "the run {}; final formation {final_formation}, final deviation {} m.",
                ended(run),
                opt(run.final_formation_deviation_m, 2)
            ),
        },
    ]
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeMap;

    use super::super::run::{Frame, Switch, Vehicle};
    use super::*;

    fn vehicle(id: usize, heading_change_deg: f64) -> Vehicle {
        Vehicle {
            id,
            role: if id == 0 { "leader" } else { "follower" }.to_string(),
            reached_goal: true,
            time_s: Some(100.0),
            path_length_m: 150.0,
            heading_change_deg,
            heading_change_total_deg: heading_change_deg,
            min_obstacle_clearance_m: 12.0,
            mean_decision_us: Some(1.0),
            max_decision_us: Some(2.0),
            behavior_time_s: BTreeMap::new(),
        }
    }

    /// A run that reached, one vehicle, 12 m clearance, 100 s, 50 deg heading change.
    fn run(algorithm: &str) -> Run {
        Run {
            scenario: "scene".to_string(),
            algorithm: algorithm.to_string(),
            seed: 1,
            outcome: "reached".to_string(),
            outcome_detail: String::new(),
            collisions: 0,
            sim_time_s: 100.0,
            wall_time_s: Some(0.1),
            real_time_factor: Some(1000.0),
            min_obstacle_clearance_m: 12.0,
            min_inter_vehicle_distance_m: None,
            max_inter_vehicle_distance_m: None,
            mean_formation_deviation_m: None,
            final_formation_deviation_m: None,
            formation_recovery_time_s: None,
            recovery_episodes_s: Vec::new(),
            formation_switches: Vec::new(),
            vehicles: vec![vehicle(0, 50.0)],
            frames: Vec::new(),
        }
    }

    fn collided(mut r: Run) -> Run {
        r.outcome = "collision".to_string();
        r.collisions = 1;
        r
    }

    /// A formation run: mean deviation `mean`, recovery `recovery`, max spread `spread`.
    fn group(algorithm: &str, mean: f64, recovery: Option<f64>, spread: f64) -> Run {
        let mut r = run(algorithm);
        r.vehicles = vec![vehicle(0, 10.0), vehicle(1, 20.0), vehicle(2, 20.0)];
        r.mean_formation_deviation_m = Some(mean);
        r.final_formation_deviation_m = Some(0.5);
        r.formation_recovery_time_s = recovery;
        r.min_inter_vehicle_distance_m = Some(20.0);
        r.max_inter_vehicle_distance_m = Some(spread);
        r
    }

    #[test]
    fn verdicts_combine_as_documented() {
        use Verdict::*;
        assert_eq!(Verdict::of_checks(&[true, true]), Reproduced);
        assert_eq!(Verdict::of_checks(&[true, false]), Partly);
        assert_eq!(Verdict::of_checks(&[false, false]), NotReproduced);
        assert_eq!(Verdict::of_checks(&[]), NotReproduced);
        assert_eq!(Verdict::combine(&[Reproduced, Reproduced]), Reproduced);
        assert_eq!(Verdict::combine(&[Reproduced, NotReproduced]), Partly);
        assert_eq!(Verdict::combine(&[Partly, Partly]), Partly);
        assert_eq!(
            Verdict::combine(&[NotReproduced, NotReproduced]),
            NotReproduced
        );
    }

    #[test]
    fn table_1_needs_the_goal_and_the_safety_distance_everywhere() {
        let good = run("proposed");
        let mut close = run("proposed");
        close.min_obstacle_clearance_m = 9.0;
        let crashed = collided(run("proposed"));
        let v = |runs: &[&Run]| single_vehicle_safety(runs).verdict;
        assert_eq!(v(&[&good, &good]), Verdict::Reproduced);
        assert_eq!(v(&[&good, &close]), Verdict::Partly);
        assert_eq!(v(&[&close, &crashed]), Verdict::NotReproduced);
    }

    #[test]
    fn table_2_rules() {
        let proposed = run("proposed");
        // APF: same clearance, rougher and slower; RRT rougher still.
        let mut apf = run("apf");
        apf.vehicles[0].heading_change_deg = 80.0;
        apf.sim_time_s = 120.0;
        let mut rrt = run("rrt");
        rrt.vehicles[0].heading_change_deg = 200.0;
        let claims = single_vehicle_comparison(&proposed, &apf, &rrt);
        assert_eq!(overall(&claims), Verdict::Reproduced, "{claims:#?}");

        // APF much closer to obstacles but still rougher and slower: partly.
        apf.min_obstacle_clearance_m = 3.0;
        let claims = single_vehicle_comparison(&proposed, &apf, &rrt);
        assert_eq!(claims[0].verdict, Verdict::NotReproduced);
        assert_eq!(overall(&claims), Verdict::Partly);

        // APF failing counts against APF; RRT's tortuousness is still judged on its path.
        let failed_apf = collided(run("apf"));
        let claims = single_vehicle_comparison(&proposed, &failed_apf, &rrt);
        assert_eq!(claims[1].verdict, Verdict::Reproduced);
        assert_eq!(claims[2].verdict, Verdict::Reproduced);

        // The proposed run failing: nothing is reproduced.
        let failed = collided(run("proposed"));
        let mut smooth_rrt = run("rrt");
        smooth_rrt.vehicles[0].heading_change_deg = 10.0;
        let mut close_apf = apf.clone();
        close_apf.min_obstacle_clearance_m = 3.0;
        let claims = single_vehicle_comparison(&failed, &close_apf, &smooth_rrt);
        assert_eq!(overall(&claims), Verdict::NotReproduced, "{claims:#?}");
    }

    #[test]
    fn table_5_and_five_vehicles_rules() {
        let good = group("proposed", 2.0, Some(5.0), 30.0);
        let loose = group("proposed", 9.0, Some(5.0), 30.0);
        let unrecovered = group("proposed", 2.0, None, 30.0);
        let v = |runs: &[&Run]| formation_keeps_and_recovers(runs, "claim").verdict;
        assert_eq!(v(&[&good, &good, &good]), Verdict::Reproduced);
        assert_eq!(v(&[&good, &loose, &unrecovered]), Verdict::Partly);
        assert_eq!(
            v(&[&loose, &unrecovered, &collided(good.clone())]),
            Verdict::NotReproduced
        );
    }

    #[test]
    fn table_6_rules() {
        let p = group("proposed", 2.0, Some(5.0), 30.0);
        let worse = group("apf", 4.0, Some(20.0), 60.0);
        let better = group("apf", 1.0, Some(1.0), 30.0);
        let same_recovery = group("apf", 4.0, Some(5.0), 30.0);
        let crashed = collided(better.clone());
        let claims = formation_vs_apf(&[(&p, &worse), (&p, &crashed)]);
        assert_eq!(overall(&claims), Verdict::Reproduced, "{claims:#?}");
        let claims = formation_vs_apf(&[(&p, &worse), (&p, &better)]);
        assert_eq!(overall(&claims), Verdict::Partly);
        // A tie in recovery is not faster.
        let claims = formation_vs_apf(&[(&p, &same_recovery)]);
        assert_eq!(claims[0].verdict, Verdict::Reproduced);
        assert_eq!(claims[1].verdict, Verdict::NotReproduced);
        let claims = formation_vs_apf(&[(&p, &better)]);
        assert_eq!(overall(&claims), Verdict::NotReproduced);
    }

    #[test]
    fn table_7_rules() {
        let p = group("proposed", 2.0, Some(5.0), 30.0);
        let spread_slow = group("split", 3.0, Some(30.0), 60.0);
        let tight_same = group("split", 3.0, Some(5.0), 28.0);
        let claims = formation_vs_split(&[(&p, &spread_slow), (&p, &collided(tight_same.clone()))]);
        assert_eq!(overall(&claims), Verdict::Reproduced, "{claims:#?}");
        let claims = formation_vs_split(&[(&p, &tight_same)]);
        assert_eq!(claims[0].verdict, Verdict::NotReproduced);
        assert_eq!(claims[1].verdict, Verdict::NotReproduced);
        assert_eq!(overall(&claims), Verdict::Partly, "safety still holds");
        let crashed = collided(p.clone());
        let claims = formation_vs_split(&[(&crashed, &spread_slow)]);
        assert_eq!(overall(&claims), Verdict::NotReproduced);
    }

    fn waterway(inline_at_x: f64, back_at_x: f64) -> Run {
        let mut r = group("proposed", 1.0, Some(0.0), 30.0);
        for v in &mut r.vehicles[1..] {
            v.behavior_time_s.insert("avoid_obstacle".to_string(), 10.0);
            v.behavior_time_s.insert("follow".to_string(), 100.0);
        }
        // The leader moves 1 m per second from x = -150.
        r.frames = (0..1000)
            .map(|i| Frame {
                t: f64::from(i),
                leader_x: f64::from(i) - 150.0,
                delta: Some(1.0),
            })
            .collect();
        r.formation_switches = vec![
            Switch {
                t: inline_at_x + 150.0,
                from: "triangle".to_string(),
                to: "inline".to_string(),
            },
            Switch {
                t: back_at_x + 150.0,
                from: "inline".to_string(),
                to: "triangle".to_string(),
            },
        ];
        r
    }

    #[test]
    fn narrow_waterway_rules() {
        let good = waterway(240.0, 700.0);
        assert_eq!(overall(&narrow_waterway(&good)), Verdict::Reproduced);
        // Inline only inside the 28 m section and triangle back before the exit: partly.
        let late = waterway(320.0, 600.0);
        let claims = narrow_waterway(&late);
        assert_eq!(claims[1].verdict, Verdict::Partly);
        assert_eq!(claims[3].verdict, Verdict::NotReproduced);
        assert_eq!(overall(&claims), Verdict::Partly);
        // Never switching, never following, never arriving, touching the walls.
        let mut bad = collided(waterway(0.0, 0.0));
        bad.formation_switches.clear();
        bad.vehicles[0].min_obstacle_clearance_m = 0.0;
        for v in &mut bad.vehicles {
            v.behavior_time_s.clear();
        }
        let mut claims = narrow_waterway(&bad);
        // Stage a's "no change before the 40 m section" holds trivially; the rest fail.
        assert_eq!(claims.remove(0).verdict, Verdict::Partly);
        assert_eq!(overall(&claims), Verdict::NotReproduced, "{claims:#?}");
    }
}
