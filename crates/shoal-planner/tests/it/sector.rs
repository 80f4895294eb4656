use proptest::prelude::*;
use shoal_geom::{SectorLayout, angle_diff, deg, wrap_angle};
use shoal_planner::{
    LocalPlanner, Normalization, PlanFailure, PlanRequest, PlannerError, SectorPlanner,
    SectorPlannerConfig, SectorTerms,
};

fn planner(sectors: usize, alpha: f64, beta: f64, ds: f64) -> SectorPlanner {
    planner_with(sectors, alpha, beta, ds, Normalization::Sum)
}

fn planner_with(
    sectors: usize,
    alpha: f64,
    beta: f64,
    ds: f64,
    normalization: Normalization,
) -> SectorPlanner {
    SectorPlanner::new(SectorPlannerConfig {
        sectors,
        alpha,
        beta,
        risk_distance: ds,
        normalization,
        ..SectorPlannerConfig::default()
    })
    .unwrap()
}

/// A scene: N, weights, Ds, heading, goal heading, ranges, safety distance.
#[derive(Debug, Clone)]
struct Scene {
    sectors: usize,
    alpha: f64,
    beta: f64,
    ds: f64,
    heading: f64,
    goal: f64,
    ranges: Vec<f64>,
    safety: f64,
    normalization: Normalization,
}

fn scene() -> impl Strategy<Value = Scene> {
    (
        1usize..80,
        0.0..5.0f64,
        0.0..5.0f64,
        1.0..60.0f64,
        -4.0..4.0f64,
        -4.0..4.0f64,
        0.0..30.0f64,
        prop_oneof![Just(Normalization::Sum), Just(Normalization::Max)],
    )
        .prop_flat_map(
            |(n, alpha, beta, ds, heading, goal, safety, normalization)| {
                prop::collection::vec(prop_oneof![Just(60.0), 0.0..60.0f64], n).prop_map(
                    move |ranges| Scene {
                        sectors: n,
                        alpha,
                        beta,
                        ds,
                        heading,
                        goal,
                        ranges,
                        safety,
                        normalization,
                    },
                )
            },
        )
}

fn plan(
    s: &Scene,
) -> (
    SectorPlanner,
    Result<shoal_planner::HeadingChoice, PlanFailure>,
) {
    let mut p = planner_with(s.sectors, s.alpha, s.beta, s.ds, s.normalization);
    let r = p.plan(&PlanRequest {
        heading: s.heading,
        goal_heading: s.goal,
        sector_ranges: &s.ranges,
        safety_distance: s.safety,
    });
    (p, r)
}

#[test]
fn formulas_on_a_hand_computed_case() {
    // N = 3 over 130 deg: headings +43.33, 0, -43.33 deg. Goal straight ahead, Ds = 20.
    let mut p = planner(3, 1.0, 1.0, 20.0);
    let ranges = [60.0, 10.0, 15.0];
    let choice = p
        .plan(&PlanRequest {
            heading: 0.0,
            goal_heading: 0.0,
            sector_ranges: &ranges,
            safety_distance: 5.0,
        })
        .unwrap();
    let t = p.sector_terms();
    let w = 130.0 / 3.0;
    assert!((t[0].goal - (180.0 - w)).abs() < 1e-9);
    assert!((t[1].goal - 180.0).abs() < 1e-9);
    assert_eq!(t[0].dist, 0.0);
    assert!((t[1].dist - 0.5).abs() < 1e-12);
    assert!((t[2].dist - 0.25).abs() < 1e-12);
    let goal_sum = 2.0 * (180.0 - w) + 180.0;
    assert!((t[1].goal_norm - 180.0 / goal_sum).abs() < 1e-12);
    assert!((t[1].dist_norm - 0.5 / 0.75).abs() < 1e-12);
    for x in t {
        assert!((x.score - (x.goal_norm - x.dist_norm)).abs() < 1e-15);
    }
    // Straight ahead is risky (10 m of 20), port is clear: port wins.
    assert_eq!(choice.sector, Some(0));
    assert!((choice.heading - deg(w)).abs() < 1e-12);
}

#[test]
fn invalid_configurations_are_refused() {
    let ok = SectorPlannerConfig::default();
    assert!(matches!(
        SectorPlanner::new(SectorPlannerConfig { sectors: 0, ..ok }),
        Err(PlannerError::Layout(_))
    ));
    assert!(matches!(
        SectorPlanner::new(SectorPlannerConfig {
            opening: deg(400.0),
            ..ok
        }),
        Err(PlannerError::Layout(_))
    ));
    assert_eq!(
        SectorPlanner::new(SectorPlannerConfig {
            alpha: f64::NAN,
            ..ok
        })
        .map(|_| ())
        .unwrap_err()
        .to_string(),
        "alpha must be a finite weight >= 0, got NaN"
    );
    assert!(matches!(
        SectorPlanner::new(SectorPlannerConfig { beta: -1.0, ..ok }),
        Err(PlannerError::Weight { field: "beta", .. })
    ));
    assert!(matches!(
        SectorPlanner::new(SectorPlannerConfig {
            risk_distance: -3.0,
            ..ok
        }),
        Err(PlannerError::Distance {
            field: "risk_distance",
            ..
        })
    ));
    assert!(matches!(
        SectorPlanner::new(SectorPlannerConfig {
            beta: f64::INFINITY,
            ..ok
        }),
        Err(PlannerError::Weight { field: "beta", .. })
    ));
}

#[test]
fn bad_requests_are_named_failures() {
    let mut p = planner(4, 1.0, 1.0, 20.0);
    let r = p.plan(&PlanRequest {
        heading: 0.0,
        goal_heading: 0.0,
        sector_ranges: &[1.0; 3],
        safety_distance: 1.0,
    });
    assert_eq!(
        r,
        Err(PlanFailure::SectorCount {
            expected: 4,
            got: 3
        })
    );
    let r = p.plan(&PlanRequest {
        heading: 0.0,
        goal_heading: f64::NAN,
        sector_ranges: &[1.0; 4],
        safety_distance: 1.0,
    });
    assert!(matches!(
        r,
        Err(PlanFailure::NonFinite {
            field: "goal_heading",
            ..
        })
    ));
}

#[test]
fn all_blocked_is_no_admissible_heading() {
    let mut p = planner(8, 1.0, 1.0, 20.0);
    let r = p.plan(&PlanRequest {
        heading: 1.0,
        goal_heading: -2.0,
        sector_ranges: &[3.0; 8],
        safety_distance: 5.0,
    });
    assert_eq!(
        r,
        Err(PlanFailure::NoAdmissibleHeading {
            safety_distance: 5.0,
            best_range: 3.0
        })
    );
}

proptest! {
    #[test]
    fn choice_is_a_sector_heading_inside_the_fan(s in scene()) {
        let (p, r) = plan(&s);
        for t in p.sector_terms() {
            prop_assert!(t.score.is_finite() && t.goal_norm.is_finite() && t.dist_norm.is_finite());
            prop_assert!((0.0..=180.0).contains(&t.goal) && (0.0..=1.0).contains(&t.dist));
        }
        if let Ok(c) = r {
            let i = c.sector.unwrap();
            prop_assert_eq!(c.heading, p.sector_terms()[i].heading);
            prop_assert!(c.heading.is_finite());
            let off = angle_diff(c.heading, s.heading).abs();
            prop_assert!(off <= deg(65.0) + 1e-9, "{off}");
        }
    }

    #[test]
    fn clear_water_steers_nearest_the_goal(s in scene()) {
        let clear = Scene { ranges: vec![s.ds.max(s.safety) + 1.0; s.sectors], ..s };
        let (p, r) = plan(&clear);
        let c = r.unwrap();
        let deviation = |h: f64| angle_diff(clear.goal, h).abs();
        let best = p.sector_terms().iter().map(|t| deviation(t.heading)).fold(f64::INFINITY, f64::min);
        prop_assert!((deviation(c.heading) - best).abs() < 1e-9);
    }

    #[test]
    fn never_inadmissible_while_one_is_admissible(s in scene()) {
        let (p, r) = plan(&s);
        let any_admissible = s.ranges.iter().any(|&d| d >= s.safety);
        match r {
            Ok(c) => {
                prop_assert!(s.ranges[c.sector.unwrap()] >= s.safety);
                // And it is the best admissible score.
                let best = p.sector_terms().iter().filter(|t| t.admissible).map(|t| t.score).fold(f64::NEG_INFINITY, f64::max);
                prop_assert_eq!(c.score, best);
            }
            Err(PlanFailure::NoAdmissibleHeading { .. }) => prop_assert!(!any_admissible),
            Err(e) => prop_assert!(false, "unexpected {e}"),
        }
    }

    /// Mirroring the scene about the heading mirrors the decision (when the best is unique).
    #[test]
    fn mirrored_scene_mirrors_the_decision(s in scene()) {
        let mirrored = Scene {
            goal: wrap_angle(2.0 * s.heading - s.goal),
            ranges: s.ranges.iter().rev().copied().collect(),
            ..s.clone()
        };
        let (p, r) = plan(&s);
        let (_, rm) = plan(&mirrored);
        match (r, rm) {
            (Ok(a), Ok(b)) => {
                prop_assert!((a.score - b.score).abs() < 1e-9);
                let i = a.sector.unwrap();
                let runner_up = p.sector_terms().iter().enumerate()
                    .filter(|(j, t)| *j != i && t.admissible)
                    .map(|(_, t)| t.score).fold(f64::NEG_INFINITY, f64::max);
                if a.score - runner_up > 1e-9 {
                    prop_assert_eq!(b.sector.unwrap(), s.sectors - 1 - i);
                    prop_assert!(angle_diff(b.heading, s.heading) + angle_diff(a.heading, s.heading) < 1e-9);
                }
            }
            (Err(_), Err(_)) => {}
            other => prop_assert!(false, "mirror disagrees: {other:?}"),
        }
    }

    #[test]
    fn nearer_obstacle_never_raises_its_sector_score(s in scene(), k in any::<prop::sample::Index>(), f in 0.0..1.0f64) {
        let k = k.index(s.sectors);
        let (p, _) = plan(&s);
        let before = p.sector_terms()[k].score;
        let mut closer = s.clone();
        closer.ranges[k] *= f;
        let (q, _) = plan(&closer);
        prop_assert!(q.sector_terms()[k].score <= before + 1e-12);
    }

    #[test]
    fn goal_behind_and_single_sector_are_fine(heading in -4.0..4.0f64, range in 0.0..60.0f64) {
        let mut p = planner(1, 1.0, 1.0, 30.0);
        let behind = wrap_angle(heading + std::f64::consts::PI);
        let r = p.plan(&PlanRequest { heading, goal_heading: behind, sector_ranges: &[range], safety_distance: 10.0 });
        match r {
            Ok(c) => { prop_assert!(range >= 10.0); prop_assert!((angle_diff(c.heading, heading)).abs() < 1e-12); }
            Err(PlanFailure::NoAdmissibleHeading { .. }) => prop_assert!(range < 10.0),
            Err(e) => prop_assert!(false, "{e}"),
        }
        prop_assert!(p.sector_terms()[0].goal.abs() < 1e-9);
    }
}

/// The §3.2 evaluation written plainly, every term eagerly, for comparison bit for bit.
fn reference(
    s: &Scene,
) -> (
    Vec<SectorTerms>,
    Result<shoal_planner::HeadingChoice, PlanFailure>,
) {
    let layout = SectorLayout::new(SectorPlannerConfig::default().opening, s.sectors).unwrap();
    let goal_in_body = angle_diff(s.goal, s.heading);
    let mut terms: Vec<SectorTerms> = (0..s.sectors)
        .map(|i| {
            let bearing = layout.sector_bearing(i);
            let range = s.ranges[i];
            SectorTerms {
                heading: wrap_angle(s.heading + bearing),
                range,
                goal: 180.0 - angle_diff(goal_in_body, bearing).abs().to_degrees(),
                dist: if range < s.ds {
                    (s.ds - range.max(0.0)) / s.ds
                } else {
                    0.0
                },
                admissible: range >= s.safety,
                ..SectorTerms::default()
            }
        })
        .collect();
    let goal_sum: f64 = terms.iter().fold(0.0, |a, t| a + t.goal);
    let dist_sum: f64 = terms.iter().fold(0.0, |a, t| a + t.dist);
    let per = |w: f64, sum: f64| if sum > 0.0 { w / sum } else { 0.0 };
    // Normalised by the sums, or by the largest values (180 and 1).
    let (goal_by, dist_by) = match s.normalization {
        Normalization::Sum => (goal_sum, dist_sum),
        Normalization::Max => (180.0, 1.0),
    };
    let mut best: Option<usize> = None;
    for i in 0..terms.len() {
        let t = &mut terms[i];
        t.goal_norm = t.goal * per(1.0, goal_by);
        t.dist_norm = t.dist * per(1.0, dist_by);
        t.score = match s.normalization {
            Normalization::Sum => t.goal * per(s.alpha, goal_by) - t.dist * per(s.beta, dist_by),
            Normalization::Max => t.goal * (s.alpha * (1.0 / 180.0)) - t.dist * s.beta,
        };
        let prefer = |b: usize| {
            let (ta, tb) = (&terms[i], &terms[b]);
            if ta.score != tb.score {
                return ta.score > tb.score;
            }
            if ta.goal != tb.goal {
                return ta.goal > tb.goal;
            }
            layout.sector_bearing(i).abs() < layout.sector_bearing(b).abs()
        };
        if terms[i].admissible && best.is_none_or(prefer) {
            best = Some(i);
        }
    }
    let choice = match best {
        Some(i) => Ok(shoal_planner::HeadingChoice {
            heading: terms[i].heading,
            sector: Some(i),
            score: terms[i].score,
        }),
        None => Err(PlanFailure::NoAdmissibleHeading {
            safety_distance: s.safety,
            best_range: s.ranges.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        }),
    };
    (terms, choice)
}

fn same_bits(a: &SectorTerms, b: &SectorTerms) -> bool {
    let f = |t: &SectorTerms| {
        [
            t.heading,
            t.range,
            t.goal,
            t.dist,
            t.goal_norm,
            t.dist_norm,
            t.score,
        ]
        .map(f64::to_bits)
    };
    f(a) == f(b) && a.admissible == b.admissible
}

/// Scenes with ties (equal ranges, goal dead ahead), negative ranges and weights large enough
/// to overflow the scores.
fn edge_scene() -> impl Strategy<Value = Scene> {
    (
        scene(),
        prop_oneof![Just(1.0), Just(0.0), Just(1e300), Just(f64::MAX)],
        prop_oneof![Just(1.0), Just(0.0), Just(1e300), Just(f64::MAX)],
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(s, alpha, beta, ahead, negative)| Scene {
            alpha: if alpha == 1.0 { s.alpha } else { alpha },
            beta: if beta == 1.0 { s.beta } else { beta },
            goal: if ahead { s.heading } else { s.goal },
            ranges: s
                .ranges
                .iter()
                .map(|&d| {
                    if negative {
                        (d - 30.0).round()
                    } else {
                        d.round()
                    }
                })
                .collect(),
            ..s
        })
}

proptest! {
    /// The planner's choice and terms equal the plain eager evaluation bit for bit.
    #[test]
    fn equals_the_plain_evaluation_bit_for_bit(s in prop_oneof![scene(), edge_scene()]) {
        let (p, r) = plan(&s);
        let (terms, choice) = reference(&s);
        match (r, choice) {
            (Ok(a), Ok(b)) => {
                prop_assert_eq!(a.sector, b.sector);
                prop_assert_eq!(a.heading.to_bits(), b.heading.to_bits());
                prop_assert_eq!(a.score.to_bits(), b.score.to_bits());
            }
            (a, b) => prop_assert_eq!(a, b),
        }
        prop_assert_eq!(p.sector_terms().len(), terms.len());
        for (a, b) in p.sector_terms().iter().zip(&terms) {
            prop_assert!(same_bits(a, b), "{a:?} != {b:?}");
        }
    }
}

#[test]
fn terms_follow_the_latest_plan_and_survive_a_clone_and_a_bad_request() {
    let mut p = planner(4, 1.0, 1.0, 20.0);
    assert_eq!(p.sector_terms(), &[SectorTerms::default(); 4]);
    let request = |ranges: &'static [f64]| PlanRequest {
        heading: 0.5,
        goal_heading: -1.0,
        sector_ranges: ranges,
        safety_distance: 5.0,
    };
    p.plan(&request(&[60.0, 3.0, 15.0, 60.0])).unwrap();
    let first = p.sector_terms().to_vec();
    assert_eq!(first[1].range, 3.0);
    assert!(!first[1].admissible);
    // A second plan before anyone reads the terms, then a clone: both see the second.
    p.plan(&request(&[10.0, 60.0, 60.0, 2.0])).unwrap();
    let q = p.clone();
    for t in [p.sector_terms(), q.sector_terms()] {
        assert_eq!(
            t.iter().map(|t| t.range).collect::<Vec<_>>(),
            [10.0, 60.0, 60.0, 2.0]
        );
        assert_ne!(t, first.as_slice());
    }
    // A refused request leaves the latest terms as they were.
    let before = p.sector_terms().to_vec();
    let r = p.plan(&request(&[10.0, f64::INFINITY, 60.0, 2.0]));
    assert!(
        matches!(r, Err(PlanFailure::NonFinite { field: "sector_ranges", value }) if value == f64::INFINITY)
    );
    assert_eq!(p.sector_terms(), before.as_slice());
}

/// A scene with a real choice: the sectors round the goal heading see an obstacle `range` m
/// away (`risky` of them on each side of the goal), the rest see nothing. Nearer the goal but
/// risky, or farther but clear: which wins depends on alpha / beta alone, and the ratio where
/// the choice changes follows from the terms (see docs/algorithm.md, "The weights").
fn choice_scene(risky: usize, range: f64) -> Vec<f64> {
    let n = 64;
    (0..n)
        .map(|i| {
            let from_centre = (i as f64 + 0.5 - n as f64 / 2.0).abs();
            if from_centre < risky as f64 {
                range
            } else {
                60.0
            }
        })
        .collect()
}

/// The alpha / beta above which the best risky sector beats the best clear one, from the
/// terms of a plan (the terms do not depend on the weights).
fn switching_ratio(terms: &[SectorTerms], normalization: Normalization) -> f64 {
    let best = |risky: bool| {
        terms
            .iter()
            .filter(|t| t.admissible && (t.dist > 0.0) == risky)
            .max_by(|a, b| a.goal.total_cmp(&b.goal))
            .copied()
            .unwrap()
    };
    let (a, b) = (best(true), best(false));
    // alpha (Ga - Gb) g - beta (Da - Db) d > 0, with g, d the scales of the normalisation.
    let (g, d) = match normalization {
        Normalization::Sum => (
            1.0 / terms.iter().map(|t| t.goal).sum::<f64>(),
            1.0 / terms.iter().map(|t| t.dist).sum::<f64>(),
        ),
        Normalization::Max => (1.0 / 180.0, 1.0),
    };
    (a.dist - b.dist) * d / ((a.goal - b.goal) * g)
}

proptest! {
    /// Raising alpha / beta past the computed ratio changes the choice from the clear sector to
    /// the risky one nearer the goal, with either normalisation.
    #[test]
    fn the_weights_decide_past_a_computable_ratio(
        risky in 1usize..12,
        range in 12.0..44.0f64,
        max in any::<bool>(),
    ) {
        let normalization = if max { Normalization::Max } else { Normalization::Sum };
        let ranges = choice_scene(risky, range);
        let request = PlanRequest {
            heading: 0.0,
            goal_heading: 0.0,
            sector_ranges: &ranges,
            safety_distance: 10.0,
        };
        let mut probe = planner_with(64, 1.0, 1.0, 45.0, normalization);
        let _ = probe.plan(&request);
        let ratio = switching_ratio(probe.sector_terms(), normalization);
        prop_assert!(ratio.is_finite() && ratio > 0.0);
        let chosen = |alpha: f64| {
            let mut p = planner_with(64, alpha, 1.0, 45.0, normalization);
            let c = p.plan(&request).unwrap();
            p.sector_terms()[c.sector.unwrap()].dist > 0.0
        };
        prop_assert!(!chosen(ratio * 0.99), "below {ratio}: the clear sector");
        prop_assert!(chosen(ratio * 1.01), "above {ratio}: the risky sector");
    }
}

#[test]
fn with_the_paper_s_sums_the_goal_term_needs_a_large_alpha() {
    // Why a sweep of alpha from 0.1 to 1.0 changed nothing: with the sums, the goal term's
    // differences between sectors are about 1/(50 N), so the ratio where a slightly risky
    // sector ahead (an obstacle 40 m off, Ds = 45 m) beats going round 8 deg off is in the tens;
    // with the largest values it is a few units, within the range of weights one would try.
    let ranges = choice_scene(4, 40.0);
    let request = PlanRequest {
        heading: 0.0,
        goal_heading: 0.0,
        sector_ranges: &ranges,
        safety_distance: 10.0,
    };
    let ratio = |normalization| {
        let mut p = planner_with(64, 1.0, 1.0, 45.0, normalization);
        let _ = p.plan(&request);
        switching_ratio(p.sector_terms(), normalization)
    };
    let (sum, max) = (ratio(Normalization::Sum), ratio(Normalization::Max));
    assert!(sum > 10.0 * max, "sum {sum}, max {max}");
    assert!((0.5..5.0).contains(&max), "max {max}");
}

/// A planner that evaluates no sectors reports no sector terms (the trait's default), so a
/// caller that takes alternatives from them takes none.
#[test]
fn a_planner_without_sectors_reports_no_terms() {
    let planner = shoal_planner::FixedPlanner(Ok(shoal_planner::HeadingChoice {
        heading: 0.0,
        sector: None,
        score: 0.0,
    }));
    assert!(shoal_planner::LocalPlanner::sector_terms(&planner).is_empty());
}
