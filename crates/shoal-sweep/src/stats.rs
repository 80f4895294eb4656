//! The statistics of a sweep's summary: proportions with Wilson intervals, descriptive figures
//! (mean, standard deviation, quantiles), and paired tests between two algorithms over the
//! same seeds (exact sign test on outcomes, Wilcoxon signed-rank on metrics). Distributions
//! come from statrs.

use serde::Serialize;
use statrs::distribution::{Binomial, ContinuousCDF, DiscreteCDF, Normal};

/// The two-sided 95 % quantile of the standard normal, z_{0.975}.
pub fn z95() -> f64 {
    Normal::standard().inverse_cdf(0.975)
}

/// A proportion with its Wilson score interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    /// Successes.
    pub k: u64,
    /// Trials.
    pub n: u64,
    /// k / n (0 when n = 0).
    pub rate: f64,
    /// Lower end of the 95 % interval.
    pub lo: f64,
    /// Upper end of the 95 % interval.
    pub hi: f64,
}

impl Proportion {
    /// k of n, with the Wilson score interval at 95 % (Wilson 1927): unlike the normal
    /// approximation it stays within [0, 1] and is honest at 0 or n successes.
    pub fn wilson(k: u64, n: u64) -> Self {
        if n == 0 {
            return Self {
                k,
                n,
                rate: 0.0,
                lo: 0.0,
                hi: 1.0,
            };
        }
        let (kf, nf) = (k as f64, n as f64);
        let p = kf / nf;
        let z = z95();
        let z2 = z * z;
        let denom = 1.0 + z2 / nf;
        let centre = (p + z2 / (2.0 * nf)) / denom;
        let half = z / denom * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt();
        Self {
            k,
            n,
            rate: p,
            // The interval always holds p; the clamps only absorb rounding at 0 and n.
            lo: (centre - half).clamp(0.0, p),
            hi: (centre + half).clamp(p, 1.0),
        }
    }
}

/// Descriptive figures of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Describe {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1; 0 for one value).
    pub sd: f64,
    /// Smallest.
    pub min: f64,
    /// 5 % quantile.
    pub q05: f64,
    /// 25 % quantile.
    pub q25: f64,
    /// Median.
    pub median: f64,
    /// 75 % quantile.
    pub q75: f64,
    /// 95 % quantile.
    pub q95: f64,
    /// Largest.
    pub max: f64,
}

impl Describe {
    /// The figures of `values` (none for an empty sample; non-finite values are left out).
    pub fn of(values: &[f64]) -> Option<Self> {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return None;
        }
        v.sort_by(f64::total_cmp);
        let n = v.len();
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Some(Self {
            n,
            mean,
            sd,
            min: v[0],
            q05: quantile(&v, 0.05),
            q25: quantile(&v, 0.25),
            median: quantile(&v, 0.5),
            q75: quantile(&v, 0.75),
            q95: quantile(&v, 0.95),
            max: v[n - 1],
        })
    }
}

/// The `p` quantile of sorted, non-empty `v`, interpolated linearly between order statistics
/// (Hyndman and Fan's type 7, the default of R and NumPy).
pub fn quantile(v: &[f64], p: f64) -> f64 {
    let h = (v.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

/// An exact two-sided sign test on paired successes (McNemar's test in its exact form): of the
/// pairs whose outcomes differ, how many favour each side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignTest {
    /// Pairs.
    pub n: u64,
    /// Pairs where only the first succeeded.
    pub first_only: u64,
    /// Pairs where only the second succeeded.
    pub second_only: u64,
    /// Two-sided p-value.
    pub p: f64,
    /// Difference of the success rates, first − second.
    pub effect: f64,
}

impl SignTest {
    /// The test over pairs `(first succeeded, second succeeded)`.
    pub fn of(pairs: &[(bool, bool)]) -> Self {
        let first_only = pairs.iter().filter(|(a, b)| *a && !*b).count() as u64;
        let second_only = pairs.iter().filter(|(a, b)| !*a && *b).count() as u64;
        let discordant = first_only + second_only;
        let p = if discordant == 0 {
            1.0
        } else {
            let k = first_only.min(second_only);
            Binomial::new(0.5, discordant)
                .map(|b| (2.0 * b.cdf(k)).min(1.0))
                .unwrap_or(1.0)
        };
        let n = pairs.len() as u64;
        Self {
            n,
            first_only,
            second_only,
            p,
            effect: if n > 0 {
                (first_only as f64 - second_only as f64) / n as f64
            } else {
                0.0
            },
        }
    }
}

/// The Wilcoxon signed-rank test on paired differences (first − second).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SignedRank {
    /// Pairs.
    pub n: usize,
    /// Pairs with a non-zero difference (the test's sample).
    pub nonzero: usize,
    /// Sum of the ranks of the positive differences.
    pub w_plus: f64,
    /// Two-sided p-value: exact for up to 50 differences without ties, else the normal
    /// approximation with tie and continuity corrections.
    pub p: f64,
    /// Median of the differences.
    pub median_difference: f64,
    /// Matched-pairs rank-biserial correlation, (W+ − W−)/(W+ + W−), in [−1, 1]: the effect.
    pub rank_biserial: f64,
}

impl SignedRank {
    /// The test over pairs `(first, second)` (pairs with a non-finite value are left out).
    pub fn of(pairs: &[(f64, f64)]) -> Self {
        let d: Vec<f64> = pairs
            .iter()
            .filter(|(a, b)| a.is_finite() && b.is_finite())
            .map(|(a, b)| a - b)
            .collect();
        let n = d.len();
        let median_difference = if n > 0 {
            let mut s = d.clone();
            s.sort_by(f64::total_cmp);
            quantile(&s, 0.5)
        } else {
            0.0
        };
        // Wilcoxon's treatment of zeros: they are dropped.
        let mut nz: Vec<f64> = d.into_iter().filter(|x| *x != 0.0).collect();
        let m = nz.len();
        if m == 0 {
            return Self {
                n,
                nonzero: 0,
                w_plus: 0.0,
                p: 1.0,
                median_difference,
                rank_biserial: 0.0,
            };
        }
        nz.sort_by(|a, b| a.abs().total_cmp(&b.abs()));
        // Average ranks over ties of |d|.
        let mut ranks = vec![0.0; m];
        let mut ties = Vec::new();
        let mut i = 0;
        while i < m {
            let mut j = i + 1;
            while j < m && nz[j].abs() == nz[i].abs() {
                j += 1;
            }
            let rank = (i + 1 + j) as f64 / 2.0;
            for r in &mut ranks[i..j] {
                *r = rank;
            }
            if j - i > 1 {
                ties.push((j - i) as f64);
            }
            i = j;
        }
        let w_plus: f64 = nz
            .iter()
            .zip(&ranks)
            .filter(|(x, _)| **x > 0.0)
            .map(|(_, r)| r)
            .sum();
        let total = (m * (m + 1)) as f64 / 2.0;
        let w_minus = total - w_plus;
        let p = if ties.is_empty() && m <= 50 {
            exact_signed_rank_p(m, w_plus)
        } else {
            let mean = total / 2.0;
            let var = (m * (m + 1) * (2 * m + 1)) as f64 / 24.0
                - ties.iter().map(|t| t * t * t - t).sum::<f64>() / 48.0;
            if var <= 0.0 {
                1.0
            } else {
                let diff = w_plus - mean;
                let corrected = (diff.abs() - 0.5).max(0.0);
                let z = corrected / var.sqrt();
                (2.0 * (1.0 - Normal::standard().cdf(z))).min(1.0)
            }
        };
        Self {
            n,
            nonzero: m,
            w_plus,
            p,
            median_difference,
            rank_biserial: (w_plus - w_minus) / total,
        }
    }
}

/// Exact two-sided p of W+ = `w` for `m` untied non-zero differences: the number of subsets of
/// {1..m} by rank sum, counted by dynamic programming.
fn exact_signed_rank_p(m: usize, w: f64) -> f64 {
    let total = m * (m + 1) / 2;
    let mut counts = vec![0.0f64; total + 1];
    counts[0] = 1.0;
    for r in 1..=m {
        for s in (r..=total).rev() {
            counts[s] += counts[s - r];
        }
    }
    let all: f64 = counts.iter().sum();
    let w = w.round() as usize;
    let lower: f64 = counts[..=w.min(total)].iter().sum::<f64>() / all;
    let upper: f64 = counts[w.min(total)..].iter().sum::<f64>() / all;
    (2.0 * lower.min(upper)).min(1.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_r_and_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(quantile(&v, 0.5), 2.5);
        assert_eq!(quantile(&v, 0.25), 1.75);
        assert_eq!(quantile(&v, 0.0), 1.0);
        assert_eq!(quantile(&v, 1.0), 4.0);
        assert_eq!(quantile(&[7.0], 0.3), 7.0);
    }
}
