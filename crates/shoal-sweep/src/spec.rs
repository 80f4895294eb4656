//! The sweep file: which scenarios, which algorithms, which axes (a list of values or a range
//! for any scenario path), how many repetitions and from which seed. Parsed (RON), then
//! validated into a [`Sweep`], like a scenario.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use shoal_sim::Override;

use crate::SweepError;

/// The most runs one sweep may plan (per scenario, cell, algorithm and repetition): a million
/// runs is weeks of machine time; a larger grid is a mistake in the axes.
pub const MAX_RUNS: u64 = 1_000_000;

/// The most values one axis may have.
pub const MAX_AXIS_VALUES: u64 = 100_000;

/// A sweep file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSweep {
    /// A short name (default: the file's stem).
    #[serde(default)]
    pub name: String,
    /// The base scenario files, relative to the sweep file.
    pub scenarios: Vec<String>,
    /// The algorithms to run on every cell (default: `["proposed"]`).
    #[serde(default = "default_algorithms")]
    pub algorithms: Vec<String>,
    /// Overrides applied to every run before the axes (`"sonar.range_sigma=0.5"`).
    #[serde(default)]
    pub set: Vec<String>,
    /// The axes; the grid is their product, the first axis varying slowest.
    #[serde(default)]
    pub axes: Vec<RawAxis>,
    /// Runs per cell and algorithm; repetition r runs with seed `seed + r`.
    #[serde(default = "default_repetitions")]
    pub repetitions: u64,
    /// The first repetition's seed.
    #[serde(default)]
    pub seed: u64,
}

fn default_algorithms() -> Vec<String> {
    vec!["proposed".to_string()]
}

fn default_repetitions() -> u64 {
    1
}

/// One axis as written: a path and either a list of RON values or a numeric range.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawAxis {
    /// The scenario path it varies (`behavior.alpha`, `world.field.seed`, `seed`).
    pub path: String,
    /// The values, as RON (`[0.5, 1.0]`, `[Constant(speed: 0.3, direction_deg: 90.0)]`).
    #[serde(default)]
    pub values: Option<Vec<Box<ron::value::RawValue>>>,
    /// A range of numbers instead of a list.
    #[serde(default)]
    pub range: Option<RawRange>,
}

/// `from`, `from + step`, ... up to `to` inclusive (within a billionth of a step).
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawRange {
    /// The first value.
    pub from: f64,
    /// The last value (included when the steps land on it).
    pub to: f64,
    /// The step, > 0 (default 1).
    #[serde(default = "default_step")]
    pub step: f64,
}

fn default_step() -> f64 {
    1.0
}

/// A validated axis: a path and its values as RON text.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Axis {
    /// The scenario path.
    pub path: String,
    /// Each value's RON text.
    pub values: Vec<String>,
}

/// A validated sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sweep {
    /// Its name.
    pub name: String,
    /// The base scenario files.
    pub scenarios: Vec<PathBuf>,
    /// The algorithms, in the order given (the first is the reference of paired comparisons).
    pub algorithms: Vec<String>,
    /// Overrides applied to every run.
    pub set: Vec<Override>,
    /// The axes.
    pub axes: Vec<Axis>,
    /// Runs per cell and algorithm.
    pub repetitions: u64,
    /// The first repetition's seed.
    pub seed: u64,
}

/// RON options of sweep files: `Some(..)` may be left out (`range: (from: 1, to: 5)`).
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

impl RawAxis {
    /// Parses the right-hand side of `--axis PATH=VALUES`: a RON list of values
    /// (`[0.5, 1.0]`) or a range (`(from: 16, to: 64, step: 16)`).
    pub fn from_flag(flag: &str) -> Result<Self, String> {
        let (path, values) = flag.split_once('=').ok_or_else(|| {
            format!("--axis {flag}: expected PATH=[V1, V2, ...] or PATH=(from: A, to: B, step: S)")
        })?;
        let (path, values) = (path.trim().to_string(), values.trim());
        if values.starts_with('[') {
            let list: Vec<Box<ron::value::RawValue>> = ron_options()
                .from_str(values)
                .map_err(|e| format!("--axis {flag}: {}", e.code))?;
            Ok(Self {
                path,
                values: Some(list),
                range: None,
            })
        } else {
            let range: RawRange = ron_options()
                .from_str(values)
                .map_err(|e| format!("--axis {flag}: {}", e.code))?;
            Ok(Self {
                path,
                values: None,
                range: Some(range),
            })
        }
    }
}

impl RawSweep {
    /// Reads a sweep file.
    pub fn load(path: &Path) -> Result<Self, SweepError> {
        let origin = path.display().to_string();
        let text = crate::read_text(path)?;
        Self::parse(&text, &origin)
    }

    /// Parses sweep RON; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self, SweepError> {
        ron_options().from_str(text).map_err(|e| SweepError::Parse {
            origin: origin.to_string(),
            line: e.span.start.line,
            column: e.span.start.col,
            message: e.code.to_string(),
        })
    }

    /// A sweep of one scenario file, to be filled from flags.
    pub fn of_scenario(path: &Path) -> Self {
        Self {
            name: String::new(),
            scenarios: vec![path.display().to_string()],
            algorithms: default_algorithms(),
            set: Vec::new(),
            axes: Vec::new(),
            repetitions: 1,
            seed: 0,
        }
    }

    /// Validates the file; relative scenario paths are taken from `base_dir` (the sweep file's
    /// folder), and `origin` names the file in errors.
    pub fn validate(self, origin: &str, base_dir: &Path) -> Result<Sweep, SweepError> {
        let invalid =
            |field: &str, value: &dyn std::fmt::Display, reason: &str| SweepError::Invalid {
                origin: origin.to_string(),
                field: field.to_string(),
                value: value.to_string(),
                reason: reason.to_string(),
            };
        if self.scenarios.is_empty() {
            return Err(invalid(
                "scenarios",
                &"[]",
                "name at least one scenario file",
            ));
        }
        if self.algorithms.is_empty() {
            return Err(invalid("algorithms", &"[]", "name at least one algorithm"));
        }
        for (i, a) in self.algorithms.iter().enumerate() {
            if self.algorithms[..i].contains(a) {
                return Err(invalid(&format!("algorithms[{i}]"), a, "listed twice"));
            }
        }
        if self.repetitions == 0 || self.repetitions > MAX_RUNS {
            return Err(invalid(
                "repetitions",
                &self.repetitions,
                &format!("must be between 1 and {MAX_RUNS}"),
            ));
        }
        let mut set = Vec::with_capacity(self.set.len());
        for (i, s) in self.set.iter().enumerate() {
            let o: Override = s.parse().map_err(|e: shoal_sim::OverrideError| {
                invalid(&format!("set[{i}]"), s, &e.reason)
            })?;
            if o.path == "seed" {
                return Err(invalid(
                    &format!("set[{i}]"),
                    s,
                    "the seed of each run comes from the sweep's `seed` and `repetitions` (or a `seed` axis)",
                ));
            }
            set.push(o);
        }
        let mut axes: Vec<Axis> = Vec::with_capacity(self.axes.len());
        for (i, a) in self.axes.iter().enumerate() {
            let field = format!("axes[{i}]");
            // The path must be one an override accepts.
            let probe = format!("{}=0", a.path);
            probe
                .parse::<Override>()
                .map_err(|e| invalid(&format!("{field}.path"), &a.path, &e.reason))?;
            if axes.iter().any(|b| b.path == a.path) {
                return Err(invalid(
                    &format!("{field}.path"),
                    &a.path,
                    "two axes vary the same path",
                ));
            }
            let values = match (&a.values, &a.range) {
                (Some(list), None) => list
                    .iter()
                    .map(|v| v.get_ron().trim().to_string())
                    .collect(),
                (None, Some(range)) => range_values(range).map_err(|reason| {
                    invalid(
                        &format!("{field}.range"),
                        &format!(
                            "(from: {}, to: {}, step: {})",
                            range.from, range.to, range.step
                        ),
                        &reason,
                    )
                })?,
                _ => {
                    return Err(invalid(
                        &field,
                        &a.path,
                        "give either `values: [..]` or `range: (from: .., to: .., step: ..)`",
                    ));
                }
            };
            let values: Vec<String> = values;
            if values.is_empty() {
                return Err(invalid(
                    &format!("{field}.values"),
                    &"[]",
                    "an axis needs at least one value",
                ));
            }
            let mut seen = std::collections::HashSet::with_capacity(values.len());
            for (k, v) in values.iter().enumerate() {
                if !seen.insert(v.as_str()) {
                    return Err(invalid(&format!("{field}.values[{k}]"), v, "listed twice"));
                }
            }
            if a.path == "seed" && self.repetitions != 1 {
                return Err(invalid(
                    &format!("{field}.path"),
                    &a.path,
                    "a `seed` axis gives every run's seed: leave `repetitions` at 1",
                ));
            }
            axes.push(Axis {
                path: a.path.clone(),
                values,
            });
        }
        // The grid's size, checked before anything is planned.
        let mut total: u64 = self.scenarios.len() as u64;
        for factor in axes
            .iter()
            .map(|a| a.values.len() as u64)
            .chain([self.algorithms.len() as u64, self.repetitions])
        {
            total = total.saturating_mul(factor);
        }
        if total > MAX_RUNS {
            return Err(invalid(
                "axes",
                &format!("{total} runs"),
                &format!("a sweep plans at most {MAX_RUNS} runs"),
            ));
        }
        let scenarios = self
            .scenarios
            .iter()
            .map(|s| {
                let p = Path::new(s);
                if p.is_absolute() {
                    p.to_path_buf()
                } else {
                    base_dir.join(p)
                }
            })
            .collect();
        Ok(Sweep {
            name: self.name,
            scenarios,
            algorithms: self.algorithms,
            set,
            axes,
            repetitions: self.repetitions,
            seed: self.seed,
        })
    }
}

/// The values of a range as RON text: integers when the range's ends and step are whole
/// numbers, else floats rounded to twelve significant digits (so that 0.1 + 2 * 0.1 is 0.3).
fn range_values(r: &RawRange) -> Result<Vec<String>, String> {
    if !(r.from.is_finite() && r.to.is_finite() && r.step.is_finite()) {
        return Err("from, to and step must be finite".to_string());
    }
    if r.step <= 0.0 {
        return Err("step must be > 0".to_string());
    }
    if r.to < r.from {
        return Err("to must be >= from".to_string());
    }
    let count = ((r.to - r.from) / r.step + 1e-9).floor() + 1.0;
    if count > MAX_AXIS_VALUES as f64 {
        return Err(format!(
            "{count} values; an axis has at most {MAX_AXIS_VALUES}"
        ));
    }
    let count = count as u64;
    let whole = |x: f64| x.fract() == 0.0 && x.abs() < 9.0e15;
    let integral = whole(r.from) && whole(r.to) && whole(r.step);
    Ok((0..count)
        .map(|k| {
            let v = r.from + k as f64 * r.step;
            if integral {
                format!("{}", v as i64)
            } else {
                let rounded: f64 = format!("{v:.11e}").parse().unwrap_or(v);
                format!("{rounded:?}")
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_are_exact_where_they_can_be() {
        let r = |from, to, step| range_values(&RawRange { from, to, step }).unwrap();
        assert_eq!(r(16.0, 64.0, 16.0), ["16", "32", "48", "64"]);
        assert_eq!(r(0.1, 0.5, 0.1), ["0.1", "0.2", "0.3", "0.4", "0.5"]);
        assert_eq!(r(1.0, 2.0, 0.25), ["1.0", "1.25", "1.5", "1.75", "2.0"]);
        assert_eq!(r(5.0, 5.0, 1.0), ["5"]);
        assert!(
            range_values(&RawRange {
                from: 1.0,
                to: 0.0,
                step: 1.0
            })
            .is_err()
        );
        assert!(
            range_values(&RawRange {
                from: 0.0,
                to: 1.0,
                step: 0.0
            })
            .is_err()
        );
        assert!(
            range_values(&RawRange {
                from: 0.0,
                to: 1e9,
                step: 1.0
            })
            .is_err()
        );
    }
}
