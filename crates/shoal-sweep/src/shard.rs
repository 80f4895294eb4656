//! Shards: a deterministic 1/N of a sweep's runs (run k goes to shard k mod N), chosen by
//! `--shard I/N` or read from the array-job conventions of the engines users already have. A
//! run's id and seed never depend on its shard, so N shards merged equal one unsharded sweep.

use std::fmt;

/// Shard `index` (0-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 0-based.
    pub index: u64,
    /// How many shards the sweep is split into.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` (0-based) of `count`, checked.
    pub fn new(index: u64, count: u64) -> Result<Self, String> {
        if count == 0 {
            return Err("the shard count must be >= 1".to_string());
        }
        if index >= count {
            return Err(format!(
                "shard {} of {count} does not exist (shards are 1..={count})",
                index + 1
            ));
        }
        Ok(Self { index, count })
    }

    /// Whether the run at plan position `k` belongs to this shard.
    pub fn owns(&self, k: usize) -> bool {
        k as u64 % self.count == self.index
    }

    /// The records file of this shard: `runs.jsonl` for the whole sweep,
    /// `runs.shard-I-of-N.jsonl` (1-based I) otherwise, so shards can share one folder.
    pub fn records_file(&self) -> String {
        if self.count == 1 {
            "runs.jsonl".to_string()
        } else {
            format!("runs.shard-{}-of-{}.jsonl", self.index + 1, self.count)
        }
    }

    /// Parses `--shard I/N` (1-based I).
    pub fn parse_flag(flag: &str) -> Result<Self, String> {
        let (i, n) = flag
            .split_once('/')
            .ok_or_else(|| format!("--shard {flag}: expected I/N, e.g. 2/8"))?;
        let i: u64 = i
            .trim()
            .parse()
            .map_err(|_| format!("--shard {flag}: `{i}` is not a whole number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| format!("--shard {flag}: `{n}` is not a whole number"))?;
        if i == 0 {
            return Err(format!("--shard {flag}: shards are numbered from 1"));
        }
        Self::new(i - 1, n).map_err(|e| format!("--shard {flag}: {e}"))
    }

    /// The shard an array job's environment names, if any: Slurm's `SLURM_ARRAY_TASK_ID` with
    /// `SLURM_ARRAY_TASK_COUNT` or `_MIN`/`_MAX` (and `_STEP`), Kubernetes Indexed Jobs'
    /// `JOB_COMPLETION_INDEX`, AWS Batch's `AWS_BATCH_JOB_ARRAY_INDEX`. The last two carry no
    /// count: it comes from `count` (`--shard-count`) or `SHOAL_SHARD_COUNT`.
    pub fn from_env(
        var: impl Fn(&str) -> Option<String>,
        count: Option<u64>,
    ) -> Result<Option<(Self, &'static str)>, String> {
        let number = |name: &str| -> Result<Option<u64>, String> {
            match var(name) {
                None => Ok(None),
                Some(v) if v.trim().is_empty() => Ok(None),
                Some(v) => v
                    .trim()
                    .parse()
                    .map(Some)
                    .map_err(|_| format!("{name}={v}: not a whole number")),
            }
        };
        let count = match count {
            Some(c) => Some(c),
            None => number("SHOAL_SHARD_COUNT")?,
        };
        if let Some(id) = number("SLURM_ARRAY_TASK_ID")? {
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let step = number("SLURM_ARRAY_TASK_STEP")?.unwrap_or(1).max(1);
            let n = match (
                count,
                number("SLURM_ARRAY_TASK_COUNT")?,
                number("SLURM_ARRAY_TASK_MAX")?,
            ) {
                (Some(c), _, _) | (None, Some(c), _) => c,
                (None, None, Some(max)) if max >= min => (max - min) / step + 1,
                _ => {
                    return Err("SLURM_ARRAY_TASK_ID is set without SLURM_ARRAY_TASK_COUNT or SLURM_ARRAY_TASK_MAX; give --shard-count".to_string());
                }
            };
            if id < min || (id - min) % step != 0 {
                return Err(format!(
                    "SLURM_ARRAY_TASK_ID={id} is not in the array (min {min}, step {step})"
                ));
            }
            let shard = Self::new((id - min) / step, n)
                .map_err(|e| format!("SLURM_ARRAY_TASK_ID={id}: {e}"))?;
            return Ok(Some((shard, "SLURM_ARRAY_TASK_ID")));
        }
        for name in ["JOB_COMPLETION_INDEX", "AWS_BATCH_JOB_ARRAY_INDEX"] {
            if let Some(index) = number(name)? {
                let n = count.ok_or_else(|| {
                    format!("{name}={index} is set but the shard count is not: give --shard-count N or SHOAL_SHARD_COUNT")
                })?;
                let shard = Self::new(index, n).map_err(|e| format!("{name}={index}: {e}"))?;
                return Ok(Some((
                    shard,
                    if name.starts_with("JOB") {
                        "JOB_COMPLETION_INDEX"
                    } else {
                        "AWS_BATCH_JOB_ARRAY_INDEX"
                    },
                )));
            }
        }
        Ok(None)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn flags_are_one_based() {
        assert_eq!(
            Shard::parse_flag("2/4").unwrap(),
            Shard { index: 1, count: 4 }
        );
        assert!(Shard::parse_flag("0/4").is_err());
        assert!(Shard::parse_flag("5/4").is_err());
        assert!(Shard::parse_flag("1/0").is_err());
        assert!(Shard::parse_flag("x").is_err());
        assert_eq!(Shard::WHOLE.records_file(), "runs.jsonl");
        assert_eq!(
            Shard::new(1, 4).unwrap().records_file(),
            "runs.shard-2-of-4.jsonl"
        );
    }

    #[test]
    fn slurm_arrays_from_zero_one_or_with_steps() {
        let s = |pairs: &[(&str, &str)]| Shard::from_env(env(pairs), None).unwrap().unwrap().0;
        assert_eq!(
            s(&[
                ("SLURM_ARRAY_TASK_ID", "3"),
                ("SLURM_ARRAY_TASK_COUNT", "4")
            ]),
            Shard { index: 3, count: 4 }
        );
        assert_eq!(
            s(&[
                ("SLURM_ARRAY_TASK_ID", "1"),
                ("SLURM_ARRAY_TASK_MIN", "1"),
                ("SLURM_ARRAY_TASK_MAX", "8")
            ]),
            Shard { index: 0, count: 8 }
        );
        assert_eq!(
            s(&[
                ("SLURM_ARRAY_TASK_ID", "8"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
                ("SLURM_ARRAY_TASK_MAX", "12"),
                ("SLURM_ARRAY_TASK_STEP", "4")
            ]),
            Shard { index: 2, count: 4 }
        );
        assert!(Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "1")]), None).is_err());
        assert!(
            Shard::from_env(
                env(&[
                    ("SLURM_ARRAY_TASK_ID", "4"),
                    ("SLURM_ARRAY_TASK_COUNT", "4")
                ]),
                None
            )
            .is_err()
        );
    }

    #[test]
    fn indexed_jobs_need_a_count() {
        let e = env(&[("JOB_COMPLETION_INDEX", "2")]);
        assert!(Shard::from_env(&e, None).is_err());
        assert_eq!(
            Shard::from_env(&e, Some(5)).unwrap().unwrap().0,
            Shard { index: 2, count: 5 }
        );
        let e = env(&[
            ("AWS_BATCH_JOB_ARRAY_INDEX", "0"),
            ("SHOAL_SHARD_COUNT", "3"),
        ]);
        assert_eq!(
            Shard::from_env(&e, None).unwrap().unwrap().0,
            Shard { index: 0, count: 3 }
        );
        assert_eq!(Shard::from_env(env(&[]), None).unwrap(), None);
    }

    #[test]
    fn shards_partition_the_runs() {
        let shards: Vec<Shard> = (0..4).map(|i| Shard::new(i, 4).unwrap()).collect();
        for k in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.owns(k)).count(), 1);
        }
    }
}
