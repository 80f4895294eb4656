//! `shoal summarize`: one or more sweep folders (shards of one sweep, or sweeps to pool) merged
//! by run id, grouped by scenario, cell and algorithm, and summarised: success rates with
//! Wilson intervals, outcomes and collisions by kind, safety-distance violations, descriptive
//! figures of every metric, and paired comparisons between algorithms over the same seeds.
//! Everything here is computed from the records alone, so the summary of the same runs is the
//! same byte for byte, however many shards or threads made them.

use std::collections::{BTreeMap, BTreeSet, HashMap};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::SweepError;
use crate::runner::read_records;
use crate::stats::{Describe, Proportion, SignTest, SignedRank};

/// A vehicle's figures in a record (the parts the summary uses).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct RowVehicle {
    /// `leader` or `follower`.
    pub role: String,
    /// Distance travelled, m.
    pub path_length_m: f64,
    /// Heading change while avoiding, degrees.
    pub heading_change_deg: f64,
    /// Smallest ground-truth clearance, m.
    pub min_obstacle_clearance_m: Option<f64>,
}

/// One record of `runs.jsonl` (the parts the summary uses).
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct Row {
    /// The run id.
    pub id: String,
    /// The scenario's name.
    pub scenario: String,
    /// The algorithm.
    pub algorithm: String,
    /// The run's seed.
    pub seed: u64,
    /// The repetition.
    pub rep: u64,
    /// The cell, by axis path.
    pub cell: BTreeMap<String, String>,
    /// How it ended.
    pub outcome: String,
    /// Contacts.
    pub collisions: u32,
    /// `obstacle` or `vehicle`.
    pub collision_with: Option<String>,
    /// Simulated time, s.
    pub sim_time_s: f64,
    /// Smallest clearance of any vehicle, m.
    pub min_obstacle_clearance_m: Option<f64>,
    /// Smallest inter-vehicle distance, m.
    pub min_inter_vehicle_distance_m: Option<f64>,
    /// Largest inter-vehicle distance, m.
    pub max_inter_vehicle_distance_m: Option<f64>,
    /// Mean formation deviation, m.
    pub mean_formation_deviation_m: Option<f64>,
    /// Largest formation deviation, m.
    pub peak_formation_deviation_m: Option<f64>,
    /// Time with δ at or above the threshold, s.
    pub time_deviation_at_threshold_s: Option<f64>,
    /// D_min of the run, m.
    pub obstacle_safety_m: f64,
    /// d_min of the run, m.
    pub vehicle_spacing_m: f64,
    /// Per-vehicle figures, leader first.
    pub vehicles: Vec<RowVehicle>,
}

impl Row {
    /// Every vehicle reached its goal and nothing touched anything.
    pub fn reached(&self) -> bool {
        self.outcome == "reached" && self.collisions == 0
    }

    fn cell_key(&self) -> String {
        if self.cell.is_empty() {
            "-".to_string()
        } else {
            self.cell
                .iter()
                .map(|(p, v)| format!("{p}={v}"))
                .collect::<Vec<_>>()
                .join(",")
        }
    }
}

/// A metric the summary describes and compares.
#[derive(Debug, Clone, Copy)]
pub struct MetricSpec {
    /// Its key in the summary.
    pub name: &'static str,
    /// What it is, with its unit.
    pub what: &'static str,
    /// Whether smaller is better.
    pub lower_is_better: bool,
    /// Whether it counts only for runs that reached: the quality of a run (its formation
    /// deviation, time, path, smoothness) is compared over runs that reached, the safety
    /// figures (clearances) over every run; success itself is compared on its own.
    pub only_reached: bool,
    /// Its value in a record.
    pub get: fn(&Row) -> Option<f64>,
}

/// The metrics of the summary, in their order.
pub const METRICS: &[MetricSpec] = &[
    MetricSpec {
        name: "mean_formation_deviation_m",
        what: "mean δ (m)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.mean_formation_deviation_m,
    },
    MetricSpec {
        name: "peak_formation_deviation_m",
        what: "peak δ (m)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.peak_formation_deviation_m,
    },
    MetricSpec {
        name: "time_deviation_at_threshold_s",
        what: "time with δ ≥ 7.5 m (s)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.time_deviation_at_threshold_s,
    },
    MetricSpec {
        name: "min_obstacle_clearance_m",
        what: "min obstacle clearance (m)",
        lower_is_better: false,
        only_reached: false,
        get: |r| r.min_obstacle_clearance_m,
    },
    MetricSpec {
        name: "min_inter_vehicle_distance_m",
        what: "min inter-vehicle distance (m)",
        lower_is_better: false,
        only_reached: false,
        get: |r| r.min_inter_vehicle_distance_m,
    },
    MetricSpec {
        name: "max_inter_vehicle_distance_m",
        what: "max inter-vehicle distance (m)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.max_inter_vehicle_distance_m,
    },
    MetricSpec {
        name: "time_to_goal_s",
        what: "time to goal (s)",
        lower_is_better: true,
        only_reached: true,
        get: |r| Some(r.sim_time_s),
    },
    MetricSpec {
        name: "path_length_m",
        what: "leader's path length (m)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.vehicles.first().map(|v| v.path_length_m),
    },
    MetricSpec {
        name: "smoothness_deg",
        what: "leader's heading change while avoiding (deg)",
        lower_is_better: true,
        only_reached: true,
        get: |r| r.vehicles.first().map(|v| v.heading_change_deg),
    },
];

/// The metric of that name.
pub fn metric(name: &str) -> Option<&'static MetricSpec> {
    METRICS.iter().find(|m| m.name == name)
}

/// Every run of one algorithm in one cell of one scenario.
#[derive(Debug, Clone, Serialize)]
pub struct Group {
    /// The scenario.
    pub scenario: String,
    /// The cell, by axis path.
    pub cell: BTreeMap<String, String>,
    /// The algorithm.
    pub algorithm: String,
    /// Runs.
    pub n: usize,
    /// Runs that reached, with the Wilson 95 % interval.
    pub success: Proportion,
    /// Runs by outcome.
    pub outcomes: BTreeMap<String, usize>,
    /// Runs that ended touching an obstacle.
    pub collisions_with_obstacles: usize,
    /// Runs that ended with two vehicles touching.
    pub collisions_with_vehicles: usize,
    /// Runs in which some vehicle came nearer an obstacle than D_min.
    pub below_obstacle_safety: usize,
    /// Runs in which the leader came nearer an obstacle than D_min − 1 m.
    pub leader_below_safety_minus_1m: usize,
    /// Runs in which two vehicles came nearer than d_min.
    pub below_vehicle_spacing: usize,
    /// Descriptive figures of each metric over the runs that have it.
    pub metrics: BTreeMap<&'static str, Describe>,
}

/// One metric compared between two algorithms over the seeds they share.
#[derive(Debug, Clone, Serialize)]
pub struct MetricComparison {
    /// The Wilcoxon signed-rank test of first − second.
    pub test: SignedRank,
    /// The algorithm the test finds better at the 5 % level, if either.
    pub better: Option<String>,
}

/// Two algorithms compared run by run over the same scenario, cell and seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The scenario.
    pub scenario: String,
    /// The cell.
    pub cell: BTreeMap<String, String>,
    /// The reference (the sweep's first algorithm).
    pub first: String,
    /// The other.
    pub second: String,
    /// Seeds both ran.
    pub pairs: usize,
    /// Outcomes compared: the exact sign test on reached / not reached.
    pub success: SignTest,
    /// The algorithm the sign test finds more successful at the 5 % level, if either.
    pub more_successful: Option<String>,
    /// Metrics compared (pairs where both have the metric; for time, path and smoothness,
    /// pairs where both reached).
    pub metrics: BTreeMap<&'static str, MetricComparison>,
}

/// A merged sweep's summary.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Runs merged.
    pub runs: usize,
    /// Per scenario, cell and algorithm.
    pub groups: Vec<Group>,
    /// The first algorithm against each other one, per scenario and cell.
    pub comparisons: Vec<Comparison>,
    /// The significance level of the verdicts (two-sided).
    pub alpha: f64,
}

/// The significance level of the summary's verdicts.
pub const ALPHA: f64 = 0.05;

/// The records of one or more sweep folders, merged by id and sorted.
#[derive(Debug, Clone)]
pub struct Rows {
    /// The records, sorted by scenario, cell, algorithm and seed in the sweeps' order.
    pub rows: Vec<Row>,
    /// Algorithms in the sweeps' order.
    pub algorithms: Vec<String>,
    /// Axes in the sweeps' order, each with its values in order.
    pub axes: Vec<(String, Vec<String>)>,
    /// The sweeps' names, as their `sweep.json` gives them.
    pub names: Vec<String>,
}

#[derive(Deserialize)]
struct SweepJson {
    name: String,
    algorithms: Vec<String>,
    axes: Vec<AxisJson>,
}

#[derive(Deserialize)]
struct AxisJson {
    path: String,
    values: Vec<String>,
}

impl Rows {
    /// Reads every records file of every folder. The same run found twice must carry the same
    /// record (shards of one sweep never overlap; a re-run writes nothing new).
    pub fn load(dirs: &[PathBuf]) -> Result<Self, SweepError> {
        let mut by_id: HashMap<String, (Row, serde_json::Value, PathBuf)> = HashMap::new();
        let mut algorithms: Vec<String> = Vec::new();
        let mut axes: Vec<(String, Vec<String>)> = Vec::new();
        let mut names: Vec<String> = Vec::new();
        for dir in dirs {
            let spec = dir.join("sweep.json");
            if let Ok(text) = std::fs::read_to_string(&spec) {
                let s: SweepJson =
                    serde_json::from_str(&text).map_err(|e| SweepError::Records {
                        path: spec.clone(),
                        line: e.line(),
                        reason: e.to_string(),
                    })?;
                if !names.contains(&s.name) {
                    names.push(s.name);
                }
                for a in s.algorithms {
                    if !algorithms.contains(&a) {
                        algorithms.push(a);
                    }
                }
                for a in s.axes {
                    match axes.iter_mut().find(|(p, _)| *p == a.path) {
                        Some((_, values)) => {
                            for v in a.values {
                                if !values.contains(&v) {
                                    values.push(v);
                                }
                            }
                        }
                        None => axes.push((a.path, a.values)),
                    }
                }
            }
            let files = read_records(dir)?;
            if files.is_empty() && !spec.exists() {
                return Err(SweepError::Io {
                    origin: dir.display().to_string(),
                    source: std::io::Error::new(
                        std::io::ErrorKind::NotFound,
                        "no sweep here (no runs*.jsonl, no sweep.json)",
                    ),
                });
            }
            for (path, lines) in files {
                for (n, value) in lines {
                    let row: Row =
                        serde_json::from_value(value.clone()).map_err(|e| SweepError::Records {
                            path: path.clone(),
                            line: n,
                            reason: format!("not a run record: {e}"),
                        })?;
                    if let Some((_, earlier, where_)) = by_id.get(&row.id) {
                        if *earlier != value {
                            return Err(SweepError::Records {
                                path: path.clone(),
                                line: n,
                                reason: format!(
                                    "run {} is also in {} with a different record",
                                    row.id,
                                    where_.display()
                                ),
                            });
                        }
                        continue;
                    }
                    by_id.insert(row.id.clone(), (row, value, path.clone()));
                }
            }
        }
        let mut rows: Vec<Row> = by_id.into_values().map(|(r, _, _)| r).collect();
        for r in &rows {
            if !algorithms.contains(&r.algorithm) {
                algorithms.push(r.algorithm.clone());
            }
        }
        let algo_rank = |a: &str| algorithms.iter().position(|x| x == a).unwrap_or(usize::MAX);
        let cell_rank = |r: &Row| -> Vec<(usize, String)> {
            r.cell
                .iter()
                .map(|(p, v)| {
                    let rank = axes
                        .iter()
                        .find(|(ap, _)| ap == p)
                        .and_then(|(_, vs)| vs.iter().position(|x| x == v))
                        .unwrap_or(usize::MAX);
                    (rank, v.clone())
                })
                .collect()
        };
        rows.sort_by(|a, b| {
            a.scenario
                .cmp(&b.scenario)
                .then_with(|| cell_rank(a).cmp(&cell_rank(b)))
                .then_with(|| algo_rank(&a.algorithm).cmp(&algo_rank(&b.algorithm)))
                .then_with(|| a.seed.cmp(&b.seed))
                .then_with(|| a.id.cmp(&b.id))
        });
        Ok(Self {
            rows,
            algorithms,
            axes,
            names,
        })
    }

    /// The values of `metric` over the runs of `algorithm` in `scenario` (every cell).
    pub fn values(&self, scenario: &str, algorithm: &str, metric: &MetricSpec) -> Vec<f64> {
        self.rows
            .iter()
            .filter(|r| r.scenario == scenario && r.algorithm == algorithm)
            .filter(|r| !metric.only_reached || r.reached())
            .filter_map(|r| (metric.get)(r))
            .filter(|v| v.is_finite())
            .collect()
    }

    /// The scenarios, in order.
    pub fn scenarios(&self) -> Vec<String> {
        let set: BTreeSet<&str> = self.rows.iter().map(|r| r.scenario.as_str()).collect();
        set.into_iter().map(str::to_string).collect()
    }

    /// Success per value of `axis`, pooled over the other axes, per algorithm, in `scenario`:
    /// `(algorithm, [(value, proportion)])`.
    pub fn success_by(
        &self,
        scenario: &str,
        axis: &str,
    ) -> Vec<(String, Vec<(String, Proportion)>)> {
        let values: Vec<String> = self
            .axes
            .iter()
            .find(|(p, _)| p == axis)
            .map(|(_, v)| v.clone())
            .unwrap_or_default();
        self.algorithms
            .iter()
            .map(|a| {
                let points = values
                    .iter()
                    .filter_map(|v| {
                        let runs: Vec<&Row> = self
                            .rows
                            .iter()
                            .filter(|r| {
                                r.scenario == scenario
                                    && &r.algorithm == a
                                    && r.cell.get(axis) == Some(v)
                            })
                            .collect();
                        (!runs.is_empty()).then(|| {
                            let k = runs.iter().filter(|r| r.reached()).count() as u64;
                            (v.clone(), Proportion::wilson(k, runs.len() as u64))
                        })
                    })
                    .collect();
                (a.clone(), points)
            })
            .filter(|(_, p): &(String, Vec<_>)| !p.is_empty())
            .collect()
    }
}

impl Summary {
    /// The summary of `rows`.
    pub fn of(rows: &Rows) -> Self {
        // Groups, in the rows' order.
        let mut keys: Vec<(String, String, String)> = Vec::new();
        let mut members: HashMap<(String, String, String), Vec<&Row>> = HashMap::new();
        for r in &rows.rows {
            let key = (r.scenario.clone(), r.cell_key(), r.algorithm.clone());
            members
                .entry(key.clone())
                .or_insert_with(|| {
                    keys.push(key.clone());
                    Vec::new()
                })
                .push(r);
        }
        let groups: Vec<Group> = keys.iter().map(|key| group(&members[key])).collect();
        let mut comparisons = Vec::new();
        let mut cells_seen: Vec<(String, String)> = Vec::new();
        for (scenario, cell, _) in &keys {
            let sc = (scenario.clone(), cell.clone());
            if cells_seen.contains(&sc) {
                continue;
            }
            cells_seen.push(sc);
            let of = |a: &str| members.get(&(scenario.clone(), cell.clone(), a.to_string()));
            let Some(first_name) = rows.algorithms.iter().find(|a| of(a).is_some()) else {
                continue;
            };
            let first = of(first_name).map(Vec::as_slice).unwrap_or(&[]);
            for second_name in rows.algorithms.iter().filter(|a| *a != first_name) {
                if let Some(second) = of(second_name) {
                    comparisons.push(compare(first, second));
                }
            }
        }
        Self {
            runs: rows.rows.len(),
            groups,
            comparisons,
            alpha: ALPHA,
        }
    }

    /// The summary as a Markdown page.
    pub fn markdown(&self, title: &str) -> String {
        let mut out = format!("# {title}\n\n");
        let _ = writeln!(
            out,
            "{} runs. Success: every vehicle reached its goal without contact; the interval is \
             Wilson's 95 % score interval. Comparisons pair runs of the same scenario, cell and \
             seed; a verdict names the better algorithm when the two-sided test gives p < {} \
             (exact sign test on success, Wilcoxon signed-rank on each metric), and says \
             \"no difference shown\" otherwise.\n",
            self.runs, self.alpha
        );
        let mut scenario_cells: Vec<(String, BTreeMap<String, String>)> = Vec::new();
        for g in &self.groups {
            let sc = (g.scenario.clone(), g.cell.clone());
            if !scenario_cells.contains(&sc) {
                scenario_cells.push(sc);
            }
        }
        for (scenario, cell) in &scenario_cells {
            let cell_text = if cell.is_empty() {
                String::new()
            } else {
                format!(
                    " — {}",
                    cell.iter()
                        .map(|(p, v)| format!("`{p}` = `{v}`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            };
            let _ = writeln!(out, "## {scenario}{cell_text}\n");
            let groups: Vec<&Group> = self
                .groups
                .iter()
                .filter(|g| &g.scenario == scenario && &g.cell == cell)
                .collect();
            out.push_str(
                "| algorithm | runs | success (95 % CI) | outcomes | collisions: obstacle / vehicle | runs below D_min | leader below D_min − 1 m | runs below d_min |\n\
                 | --- | ---: | --- | --- | ---: | ---: | ---: | ---: |\n",
            );
            for g in &groups {
                let outcomes = g
                    .outcomes
                    .iter()
                    .map(|(o, n)| format!("{o} {n}"))
                    .collect::<Vec<_>>()
                    .join(", ");
                let _ = writeln!(
                    out,
                    "| {} | {} | {:.1} % [{:.1}, {:.1}] | {} | {} / {} | {} | {} | {} |",
                    g.algorithm,
                    g.n,
                    100.0 * g.success.rate,
                    100.0 * g.success.lo,
                    100.0 * g.success.hi,
                    outcomes,
                    g.collisions_with_obstacles,
                    g.collisions_with_vehicles,
                    g.below_obstacle_safety,
                    g.leader_below_safety_minus_1m,
                    g.below_vehicle_spacing
                );
            }
            out.push('\n');
            out.push_str("| metric | algorithm | n | mean ± sd | min | 5 % | median | 95 % | max |\n| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n");
            for m in METRICS {
                for g in &groups {
                    if let Some(d) = g.metrics.get(m.name) {
                        let _ = writeln!(
                            out,
                            "| {} | {} | {} | {:.2} ± {:.2} | {:.2} | {:.2} | {:.2} | {:.2} | {:.2} |",
                            m.what,
                            g.algorithm,
                            d.n,
                            d.mean,
                            d.sd,
                            d.min,
                            d.q05,
                            d.median,
                            d.q95,
                            d.max
                        );
                    }
                }
            }
            out.push('\n');
            for c in self
                .comparisons
                .iter()
                .filter(|c| &c.scenario == scenario && &c.cell == cell)
            {
                let _ = writeln!(
                    out,
                    "**{} vs {}** over {} paired seeds:\n",
                    c.first, c.second, c.pairs
                );
                out.push_str("| measure | pairs | median difference (first − second) | effect | p | verdict |\n| --- | ---: | ---: | ---: | ---: | --- |\n");
                let verdict = |better: &Option<String>| {
                    better
                        .as_ref()
                        .map_or("no difference shown".to_string(), |b| format!("{b} better"))
                };
                let _ = writeln!(
                    out,
                    "| success | {} | {} only {} / {} only {} | {:+.3} (rate difference) | {} | {} |",
                    c.success.n,
                    c.first,
                    c.success.first_only,
                    c.second,
                    c.success.second_only,
                    c.success.effect,
                    p_text(c.success.p),
                    verdict(&c.more_successful)
                );
                for m in METRICS {
                    if let Some(mc) = c.metrics.get(m.name) {
                        let _ = writeln!(
                            out,
                            "| {} | {} | {:+.3} | {:+.3} (rank-biserial) | {} | {} |",
                            m.what,
                            mc.test.n,
                            mc.test.median_difference,
                            mc.test.rank_biserial,
                            p_text(mc.test.p),
                            verdict(&mc.better)
                        );
                    }
                }
                out.push('\n');
            }
        }
        out
    }
}

/// A p-value in a table: three decimals, or "< 0.001".
fn p_text(p: f64) -> String {
    if p < 0.001 {
        "< 0.001".to_string()
    } else {
        format!("{p:.3}")
    }
}

fn group(runs: &[&Row]) -> Group {
    let first = runs[0];
    let reached = runs.iter().filter(|r| r.reached()).count() as u64;
    let mut outcomes = BTreeMap::new();
    for r in runs {
        *outcomes.entry(r.outcome.clone()).or_insert(0) += 1;
    }
    let with = |kind: &str| {
        runs.iter()
            .filter(|r| r.collisions > 0 && r.collision_with.as_deref() == Some(kind))
            .count()
    };
    let metrics = METRICS
        .iter()
        .filter_map(|m| {
            let values: Vec<f64> = runs
                .iter()
                .filter(|r| !m.only_reached || r.reached())
                .filter_map(|r| (m.get)(r))
                .collect();
            Describe::of(&values).map(|d| (m.name, d))
        })
        .collect();
    Group {
        scenario: first.scenario.clone(),
        cell: first.cell.clone(),
        algorithm: first.algorithm.clone(),
        n: runs.len(),
        success: Proportion::wilson(reached, runs.len() as u64),
        outcomes,
        collisions_with_obstacles: with("obstacle"),
        collisions_with_vehicles: with("vehicle"),
        below_obstacle_safety: runs
            .iter()
            .filter(|r| {
                r.min_obstacle_clearance_m
                    .is_some_and(|c| c < r.obstacle_safety_m)
            })
            .count(),
        leader_below_safety_minus_1m: runs
            .iter()
            .filter(|r| {
                r.vehicles
                    .first()
                    .and_then(|v| v.min_obstacle_clearance_m)
                    .is_some_and(|c| c < r.obstacle_safety_m - 1.0)
            })
            .count(),
        below_vehicle_spacing: runs
            .iter()
            .filter(|r| {
                r.min_inter_vehicle_distance_m
                    .is_some_and(|d| d < r.vehicle_spacing_m)
            })
            .count(),
        metrics,
    }
}

fn compare(first: &[&Row], second: &[&Row]) -> Comparison {
    let by_seed: HashMap<u64, &Row> = second.iter().map(|r| (r.seed, *r)).collect();
    let pairs: Vec<(&Row, &Row)> = first
        .iter()
        .filter_map(|a| by_seed.get(&a.seed).map(|b| (*a, *b)))
        .collect();
    let (a0, b0) = (first[0], second[0]);
    let success = SignTest::of(
        &pairs
            .iter()
            .map(|(a, b)| (a.reached(), b.reached()))
            .collect::<Vec<_>>(),
    );
    let more_successful = (success.p < ALPHA).then(|| {
        if success.first_only > success.second_only {
            a0.algorithm.clone()
        } else {
            b0.algorithm.clone()
        }
    });
    let metrics = METRICS
        .iter()
        .filter_map(|m| {
            let values: Vec<(f64, f64)> = pairs
                .iter()
                .filter(|(a, b)| !m.only_reached || (a.reached() && b.reached()))
                .filter_map(|(a, b)| Some(((m.get)(a)?, (m.get)(b)?)))
                .collect();
            if values.is_empty() {
                return None;
            }
            let test = SignedRank::of(&values);
            let better = (test.p < ALPHA && test.rank_biserial != 0.0).then(|| {
                let first_lower = test.rank_biserial < 0.0;
                if first_lower == m.lower_is_better {
                    a0.algorithm.clone()
                } else {
                    b0.algorithm.clone()
                }
            });
            Some((m.name, MetricComparison { test, better }))
        })
        .collect();
    Comparison {
        scenario: a0.scenario.clone(),
        cell: a0.cell.clone(),
        first: a0.algorithm.clone(),
        second: b0.algorithm.clone(),
        pairs: pairs.len(),
        success,
        more_successful,
        metrics,
    }
}

/// Writes `summary.json` and `summary.md` into `dir`.
pub fn write(dir: &Path, summary: &Summary, title: &str) -> Result<(), SweepError> {
    let mut json = serde_json::to_vec_pretty(summary).unwrap_or_default();
    json.push(b'\n');
    crate::write_atomic(&dir.join("summary.json"), &json)?;
    crate::write_atomic(&dir.join("summary.md"), summary.markdown(title).as_bytes())
}
