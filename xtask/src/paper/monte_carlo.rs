//! The results page's Monte-Carlo section: `shoal sweep scenarios/sweeps/monte-carlo.ron` (the
//! proposed method, the formation APF and formation-split over 200 random fields per group
//! size), summarised by `shoal summarize`, read back from its `summary.json`, and judged by
//! fixed rules: a claim holds when the paired test over the same fields says so at the 5 %
//! level (the exact sign test for success, the Wilcoxon signed-rank test for a metric), not
//! when one mean is smaller than another.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;

use serde::Deserialize;

use super::verdict::{Claim, Verdict};

/// The sweep file of the section.
pub(crate) const SWEEP: &str = "scenarios/sweeps/monte-carlo.ron";

/// The group sizes, by base scene.
pub(crate) const SIZES: &[(&str, &str)] = &[
    ("mc-field-single", "one vehicle"),
    ("mc-field-triangle", "three vehicles (triangle)"),
    ("mc-field-five", "five vehicles (wedge)"),
];

#[derive(Debug, Deserialize)]
pub(crate) struct Proportion {
    k: u64,
    n: u64,
    rate: f64,
    lo: f64,
    hi: f64,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Describe {
    n: usize,
    mean: f64,
    median: f64,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Group {
    scenario: String,
    algorithm: String,
    n: usize,
    success: Proportion,
    outcomes: BTreeMap<String, usize>,
    collisions_with_obstacles: usize,
    collisions_with_vehicles: usize,
    below_obstacle_safety: usize,
    below_vehicle_spacing: usize,
    metrics: BTreeMap<String, Describe>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct SignTest {
    first_only: u64,
    second_only: u64,
    p: f64,
}

#[derive(Debug, Deserialize)]
pub(crate) struct SignedRank {
    n: usize,
    p: f64,
    median_difference: f64,
}

#[derive(Debug, Deserialize)]
pub(crate) struct MetricComparison {
    test: SignedRank,
    better: Option<String>,
}

#[derive(Debug, Deserialize)]
pub(crate) struct Comparison {
    scenario: String,
    first: String,
    second: String,
    pairs: usize,
    success: SignTest,
    more_successful: Option<String>,
    metrics: BTreeMap<String, MetricComparison>,
}

/// What the section reads from `summary.json`.
#[derive(Debug, Deserialize)]
pub(crate) struct Summary {
    runs: usize,
    groups: Vec<Group>,
    comparisons: Vec<Comparison>,
}

impl Summary {
    pub(crate) fn read(path: &Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    fn comparison(&self, scenario: &str, other: &str) -> Result<&Comparison, String> {
        self.comparisons
            .iter()
            .find(|c| c.scenario == scenario && c.first == "proposed" && c.second == other)
            .ok_or_else(|| format!("summary.json: no proposed vs {other} comparison in {scenario}"))
    }
}

/// A p-value as a sentence prints it.
fn p_value(p: f64) -> String {
    if p < 0.001 {
        "p < 0.001".to_string()
    } else {
        format!("p = {p:.3}")
    }
}

fn pct(p: &Proportion) -> String {
    format!(
        "{:.1} % [{:.1}, {:.1}]",
        100.0 * p.rate,
        100.0 * p.lo,
        100.0 * p.hi
    )
}

fn median(g: &Group, metric: &str) -> String {
    g.metrics.get(metric).map_or("—".to_string(), |d| {
        format!("{:.2} (n = {})", d.median, d.n)
    })
}

/// Proposed is more successful than `other` in `scenario`, by the sign test.
fn more_successful(c: &Comparison) -> (bool, String) {
    let holds = c.more_successful.as_deref() == Some("proposed");
    let direction = match c.more_successful.as_deref() {
        Some("proposed") => "proposed more successful",
        Some(_) => "the other more successful",
        None => "no difference shown",
    };
    (
        holds,
        format!(
            "{}: over {} fields, only proposed reached in {}, only {} in {}; {} ({direction})",
            c.scenario,
            c.pairs,
            c.success.first_only,
            c.second,
            c.success.second_only,
            p_value(c.success.p)
        ),
    )
}

/// Proposed is better than `other` on `metric`, by the signed-rank test.
fn better_on(c: &Comparison, metric: &str, what: &str) -> (bool, String) {
    match c.metrics.get(metric) {
        Some(m) => {
            let direction = match m.better.as_deref() {
                Some("proposed") => "proposed better",
                Some(_) => "the other better",
                None => "no difference shown",
            };
            (
                m.better.as_deref() == Some("proposed"),
                format!(
                    "{}: {what}, median difference (proposed − {}) {:+.2} over {} fields both reached, {} ({direction})",
                    c.scenario,
                    c.second,
                    m.test.median_difference,
                    m.test.n,
                    p_value(m.test.p)
                ),
            )
        }
        None => (
            false,
            format!("{}: {what}: no field where both reached", c.scenario),
        ),
    }
}

fn claim(claim: &'static str, checks: Vec<(bool, String)>) -> Claim {
    let verdict = Verdict::of_checks(&checks.iter().map(|(h, _)| *h).collect::<Vec<_>>());
    Claim {
        claim,
        verdict,
        finding: checks
            .into_iter()
            .map(|(_, f)| f)
            .collect::<Vec<_>>()
            .join("; ")
            + ".",
    }
}

/// The section's body and claims.
pub(crate) fn section(summary: &Summary) -> Result<(String, Vec<Claim>), String> {
    let mut s = String::from(
        "Every claim above rests on one run per scene. Here the same comparisons are made over \
         200 random fields per group size: 18 cylinders of 5–9 m radius at least 45 m apart in a \
         500 m × 260 m box (`scenarios/mc-field-{single,triangle,five}.ron`), one field per seed, \
         every algorithm on the same 200 fields (`scenarios/sweeps/monte-carlo.ron`). Success is \
         every vehicle at its goal without contact, with Wilson's 95 % interval. A claim holds \
         when the paired test over the same fields says so at the 5 % level: the exact sign test \
         on success, the Wilcoxon signed-rank test on a metric (over the fields where both \
         reached). Medians are over the runs that reached.\n\n",
    );
    let _ = writeln!(
        s,
        "{} runs; the full summary with every metric and test is \
         [results/monte-carlo/summary.md](results/monte-carlo/summary.md).\n",
        summary.runs
    );
    s += "| group | algorithm | runs | success (95 % CI) | outcomes | collisions: obstacle / vehicle | runs below D_min / d_min | median mean δ (m) | median max inter-vehicle distance (m) | median smoothness (deg) |\n";
    s += "| --- | --- | ---: | --- | --- | ---: | ---: | ---: | ---: | ---: |\n";
    for (scene, label) in SIZES {
        for g in summary.groups.iter().filter(|g| g.scenario == *scene) {
            let outcomes = g
                .outcomes
                .iter()
                .map(|(o, n)| format!("{o} {n}"))
                .collect::<Vec<_>>()
                .join(", ");
            let _ = writeln!(
                s,
                "| {label} | {} | {} | {} | {outcomes} | {} / {} | {} / {} | {} | {} | {} |",
                g.algorithm,
                g.n,
                pct(&g.success),
                g.collisions_with_obstacles,
                g.collisions_with_vehicles,
                g.below_obstacle_safety,
                g.below_vehicle_spacing,
                median(g, "mean_formation_deviation_m"),
                median(g, "max_inter_vehicle_distance_m"),
                median(g, "smoothness_deg"),
            );
            let _ = (g.success.k, g.success.n);
            let _ = g.metrics.get("smoothness_deg").map(|d| d.mean);
        }
    }
    s.push('\n');
    for (scene, label) in SIZES {
        let slug = scene.replace("mc-field-", "");
        let _ = writeln!(
            s,
            "![{label}: minimum obstacle clearance per run](results/monte-carlo/cdf-mc-field-{slug}-min-obstacle-clearance-m.svg)\n"
        );
    }
    let groups = &SIZES[1..];
    let claims = vec![
        claim(
            "the proposed method reaches the goal more often than APF, at every group size",
            SIZES
                .iter()
                .map(|(scene, _)| summary.comparison(scene, "apf").map(more_successful))
                .collect::<Result<_, _>>()?,
        ),
        claim(
            "the proposed method reaches the goal more often than formation-split, at every group size",
            SIZES
                .iter()
                .map(|(scene, _)| summary.comparison(scene, "split").map(more_successful))
                .collect::<Result<_, _>>()?,
        ),
        claim(
            "one vehicle: the proposed planner's path is smoother than APF's (Table 2)",
            vec![better_on(
                summary.comparison(SIZES[0].0, "apf")?,
                "smoothness_deg",
                "heading change while avoiding",
            )],
        ),
        claim(
            "groups: the proposed method keeps a smaller mean formation deviation than the formation APF (Table 6)",
            groups
                .iter()
                .map(|(scene, _)| {
                    summary
                        .comparison(scene, "apf")
                        .map(|c| better_on(c, "mean_formation_deviation_m", "mean δ"))
                })
                .collect::<Result<_, _>>()?,
        ),
        claim(
            "groups: the proposed method keeps the vehicles closer together than formation-split (Table 7)",
            groups
                .iter()
                .map(|(scene, _)| {
                    summary.comparison(scene, "split").map(|c| {
                        better_on(
                            c,
                            "max_inter_vehicle_distance_m",
                            "max inter-vehicle distance",
                        )
                    })
                })
                .collect::<Result<_, _>>()?,
        ),
    ];
    Ok((s, claims))
}
