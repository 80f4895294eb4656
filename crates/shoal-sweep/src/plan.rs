//! A sweep expanded into runs: every base scenario × cell of the axes' grid × algorithm ×
//! repetition, each with a stable id and its seed. The order is repetition first, so a sweep
//! stopped early has covered every cell about equally; a shard takes every N-th run of it.

use std::path::PathBuf;

use shoal_sim::scenario::raw::RawScenario;
use shoal_sim::{Algorithms, Override, Scenario};

use crate::SweepError;
use crate::spec::Sweep;

/// A base scenario, read once.
#[derive(Debug, Clone)]
pub struct Base {
    /// Its file.
    pub path: PathBuf,
    /// Its name (the file's `name`).
    pub name: String,
    /// As parsed.
    pub raw: RawScenario,
}

/// One point of the axes' grid: a value for each axis.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Cell {
    /// `(path, value)` per axis, in the axes' order.
    pub values: Vec<(String, String)>,
}

impl Cell {
    /// `path=value,path=value` (or `-` for the grid's one cell when there are no axes).
    pub fn key(&self) -> String {
        if self.values.is_empty() {
            return "-".to_string();
        }
        self.values
            .iter()
            .map(|(p, v)| format!("{p}={v}"))
            .collect::<Vec<_>>()
            .join(",")
    }

    /// The overrides this cell applies.
    pub fn overrides(&self) -> impl Iterator<Item = Override> + '_ {
        self.values.iter().map(|(p, v)| Override::new(p, v))
    }

    /// The seed the cell sets itself (a `seed` axis), if any.
    fn seed(&self) -> Option<&str> {
        self.values
            .iter()
            .find(|(p, _)| p == "seed")
            .map(|(_, v)| v.as_str())
    }
}

/// One run of the plan.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PlannedRun {
    /// Its place in the whole plan (shards split by it).
    pub index: usize,
    /// Its stable id: `scenario/algorithm/cell/seed=N`. It names what the run is, not where
    /// it sits, so adding repetitions or axis values keeps the ids of the runs already done.
    pub id: String,
    /// Index into [`Plan::bases`].
    pub base: usize,
    /// Index into [`Plan::cells`].
    pub cell: usize,
    /// Index into the sweep's algorithms.
    pub algorithm: usize,
    /// The repetition, 0-based.
    pub rep: u64,
    /// The run's seed.
    pub seed: u64,
}

/// A sweep ready to run.
#[derive(Debug, Clone)]
pub struct Plan {
    /// The sweep.
    pub sweep: Sweep,
    /// The base scenarios, in the sweep's order.
    pub bases: Vec<Base>,
    /// The grid's cells, first axis slowest.
    pub cells: Vec<Cell>,
    /// Every run, in plan order.
    pub runs: Vec<PlannedRun>,
}

impl Plan {
    /// Reads the base scenarios and expands the grid. Every cell of every base is validated,
    /// and every algorithm built on it once, so that a mistake stops the sweep before it
    /// starts, not after hours.
    pub fn new(sweep: Sweep, algorithms: &dyn Algorithms) -> Result<Self, SweepError> {
        let mut bases: Vec<Base> = Vec::with_capacity(sweep.scenarios.len());
        for path in &sweep.scenarios {
            let raw = Scenario::read_raw(path)?;
            if let Some(other) = bases.iter().find(|b| b.name == raw.name) {
                return Err(SweepError::Invalid {
                    origin: path.display().to_string(),
                    field: "name".to_string(),
                    value: format!("{:?}", raw.name),
                    reason: format!(
                        "{} has the same name; run ids need distinct scenario names",
                        other.path.display()
                    ),
                });
            }
            bases.push(Base {
                path: path.clone(),
                name: raw.name.clone(),
                raw,
            });
        }
        let mut cells = vec![Cell { values: Vec::new() }];
        for axis in &sweep.axes {
            cells = cells
                .iter()
                .flat_map(|c| {
                    axis.values.iter().map(move |v| {
                        let mut values = c.values.clone();
                        values.push((axis.path.clone(), v.clone()));
                        Cell { values }
                    })
                })
                .collect();
        }
        let mut plan = Self {
            runs: Vec::new(),
            sweep,
            bases,
            cells,
        };
        for base in 0..plan.bases.len() {
            for cell in 0..plan.cells.len() {
                let scenario = plan.scenario(base, cell, plan.cell_seed(cell, 0)?)?;
                for name in &plan.sweep.algorithms {
                    algorithms
                        .build(name, &scenario)
                        .map_err(|reason| SweepError::Algorithm {
                            run: format!(
                                "{}/{name}/{}",
                                plan.bases[base].name,
                                plan.cells[cell].key()
                            ),
                            reason,
                        })?;
                }
            }
        }
        let mut runs = Vec::new();
        for rep in 0..plan.sweep.repetitions {
            for (base, b) in plan.bases.iter().enumerate() {
                for (cell, c) in plan.cells.iter().enumerate() {
                    let seed = plan.cell_seed(cell, rep)?;
                    for (algorithm, name) in plan.sweep.algorithms.iter().enumerate() {
                        runs.push(PlannedRun {
                            index: runs.len(),
                            id: format!("{}/{name}/{}/seed={seed}", b.name, c.key()),
                            base,
                            cell,
                            algorithm,
                            rep,
                            seed,
                        });
                    }
                }
            }
        }
        plan.runs = runs;
        Ok(plan)
    }

    /// The seed of repetition `rep` of `cell`: the cell's own (`seed` axis) or the sweep's
    /// `seed + rep`. It depends on neither the algorithm nor the shard, so algorithms are
    /// compared over the same seeds.
    fn cell_seed(&self, cell: usize, rep: u64) -> Result<u64, SweepError> {
        match self.cells[cell].seed() {
            Some(text) => text.parse::<u64>().map_err(|_| SweepError::Invalid {
                origin: self.sweep.name.clone(),
                field: "axes.seed".to_string(),
                value: text.to_string(),
                reason: "a seed is a whole number >= 0".to_string(),
            }),
            None => Ok(self.sweep.seed.wrapping_add(rep)),
        }
    }

    /// The overrides of one run: the sweep's `set`, the cell's values, then the seed.
    pub fn overrides(&self, cell: usize, seed: u64) -> Vec<Override> {
        self.sweep
            .set
            .iter()
            .cloned()
            .chain(self.cells[cell].overrides().filter(|o| o.path != "seed"))
            .chain([Override::new("seed", seed.to_string())])
            .collect()
    }

    /// The validated scenario of `base` in `cell` with `seed`.
    pub fn scenario(&self, base: usize, cell: usize, seed: u64) -> Result<Scenario, SweepError> {
        let b = &self.bases[base];
        Ok(Scenario::from_raw_with(
            b.raw.clone(),
            &b.path.display().to_string(),
            &self.overrides(cell, seed),
        )?)
    }

    /// The scenario of a planned run.
    pub fn scenario_of(&self, run: &PlannedRun) -> Result<Scenario, SweepError> {
        self.scenario(run.base, run.cell, run.seed)
    }

    /// The algorithm name of a planned run.
    pub fn algorithm_of(&self, run: &PlannedRun) -> &str {
        &self.sweep.algorithms[run.algorithm]
    }
}

/// A file and folder name made from a run id: the id's safe characters, and a hash of the whole
/// id so that two ids never share a name.
pub fn folder_name(id: &str) -> String {
    let mut safe: String = id
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '=' | '_') {
                c
            } else {
                '_'
            }
        })
        .take(96)
        .collect();
    // FNV-1a, 64 bits: stable across platforms and versions.
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in id.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    safe.push_str(&format!("-{:08x}", h >> 32));
    safe
}
