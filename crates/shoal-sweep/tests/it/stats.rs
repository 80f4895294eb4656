//! The statistics against values computed by hand or published.

use proptest::prelude::*;
use shoal_sweep::stats::{Describe, Proportion, SignTest, SignedRank, z95};

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn wilson_intervals_match_the_known_values() {
    assert!(close(z95(), 1.959_963_984_540_054, 1e-9));
    // As SciPy's `binomtest(k, n).proportion_ci(method="wilson")` gives them.
    let p = Proportion::wilson(0, 10);
    assert!(
        close(p.lo, 0.0, 1e-12) && close(p.hi, 0.2775, 1e-4),
        "{p:?}"
    );
    let p = Proportion::wilson(5, 10);
    assert!(
        close(p.lo, 0.2366, 1e-4) && close(p.hi, 0.7634, 1e-4),
        "{p:?}"
    );
    let p = Proportion::wilson(10, 10);
    assert!(
        close(p.lo, 0.7225, 1e-4) && close(p.hi, 1.0, 1e-12),
        "{p:?}"
    );
    let p = Proportion::wilson(81, 263);
    assert!(
        close(p.lo, 0.2553, 1e-4) && close(p.hi, 0.3662, 1e-4),
        "{p:?}"
    );
    // 190 of 200: the lower end a 95 % claim needs.
    let p = Proportion::wilson(190, 200);
    assert!(close(p.lo, 0.910_421_851_861_224, 1e-9), "{p:?}");
    assert_eq!(Proportion::wilson(0, 0).hi, 1.0);
}

#[test]
fn the_sign_test_is_the_exact_binomial() {
    // 8 pairs favour the first, 1 the second, 3 tie: p = 2 (1 + 9) / 2^9.
    let mut pairs = vec![(true, false); 8];
    pairs.push((false, true));
    pairs.extend([(true, true), (false, false), (true, true)]);
    let t = SignTest::of(&pairs);
    assert_eq!((t.first_only, t.second_only, t.n), (8, 1, 12));
    assert!(close(t.p, 20.0 / 512.0, 1e-12), "{t:?}");
    assert!(close(t.effect, 7.0 / 12.0, 1e-12));
    assert_eq!(SignTest::of(&[(true, true); 5]).p, 1.0);
}

#[test]
fn signed_rank_exact_and_approximate() {
    // The example of SciPy's `wilcoxon` documentation (Cureton's data): W- = 24, p = 0.0413.
    let d = [
        6.0, 8.0, 14.0, 16.0, 23.0, 24.0, 28.0, 29.0, 41.0, -48.0, 49.0, 56.0, 60.0, -67.0, 75.0,
    ];
    let pairs: Vec<(f64, f64)> = d.iter().map(|&x| (x, 0.0)).collect();
    let t = SignedRank::of(&pairs);
    assert_eq!(t.nonzero, 15);
    assert_eq!(120.0 - t.w_plus, 24.0);
    assert!(close(t.p, 0.041_259_765_625, 1e-12), "{t:?}");
    // All ten positive: the exact p is 2 / 2^10.
    let pairs: Vec<(f64, f64)> = (1..=10).map(|k| (k as f64, 0.0)).collect();
    let t = SignedRank::of(&pairs);
    assert!(
        close(t.p, 2.0 / 1024.0, 1e-15) && t.rank_biserial == 1.0,
        "{t:?}"
    );
    // Ties: the normal approximation with tie and continuity corrections, by hand.
    // d = [1, 1, 2, 2, 2, -3] -> ranks 1.5, 1.5, 4, 4, 4, 6; W+ = 15, mean 10.5,
    // var = 6*7*13/24 - ((8-2) + (27-3))/48 = 22.75 - 0.625 = 22.125.
    let pairs: Vec<(f64, f64)> = [1.0, 1.0, 2.0, 2.0, 2.0, -3.0]
        .iter()
        .map(|&x| (x, 0.0))
        .collect();
    let t = SignedRank::of(&pairs);
    assert_eq!(t.w_plus, 15.0);
    let z: f64 = (15.0 - 10.5 - 0.5) / 22.125f64.sqrt();
    let expected = 2.0 * (1.0 - statrs_normal_cdf(z));
    assert!(close(t.p, expected, 1e-12), "{} vs {expected}", t.p);
    // SciPy: wilcoxon([1, 1, 2, 2, 2, -3], correction=True, method="approx").
    assert!(close(t.p, 0.395_108_068_590_492_2, 1e-9), "{}", t.p);
    // Zeros are dropped; no difference at all is p = 1.
    assert_eq!(SignedRank::of(&[(1.0, 1.0), (2.0, 2.0)]).p, 1.0);
}

fn statrs_normal_cdf(z: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, Normal};
    Normal::standard().cdf(z)
}

#[test]
fn descriptive_figures() {
    let d = Describe::of(&[4.0, 1.0, 3.0, 2.0, f64::NAN]).unwrap();
    assert_eq!((d.n, d.min, d.max, d.median), (4, 1.0, 4.0, 2.5));
    assert!(close(d.mean, 2.5, 1e-12) && close(d.sd, (5.0f64 / 3.0).sqrt(), 1e-12));
    assert!(Describe::of(&[]).is_none());
}

proptest! {
    /// The interval holds the rate, lies in [0, 1], and narrows as n grows at the same rate.
    #[test]
    fn wilson_brackets_the_rate(k in 0u64..500, extra in 0u64..500) {
        let n = k + extra;
        prop_assume!(n > 0);
        let p = Proportion::wilson(k, n);
        prop_assert!(0.0 <= p.lo && p.lo <= p.rate && p.rate <= p.hi && p.hi <= 1.0);
        let q = Proportion::wilson(4 * k, 4 * n);
        prop_assert!(q.hi - q.lo < p.hi - p.lo);
    }

    /// p-values are probabilities, and swapping the pair flips the effect but not p.
    #[test]
    fn signed_rank_is_symmetric(d in proptest::collection::vec(-100i32..100, 1..40)) {
        let pairs: Vec<(f64, f64)> = d.iter().map(|&x| (x as f64, 0.0)).collect();
        let swapped: Vec<(f64, f64)> = pairs.iter().map(|&(a, b)| (b, a)).collect();
        let (t, s) = (SignedRank::of(&pairs), SignedRank::of(&swapped));
        prop_assert!((0.0..=1.0).contains(&t.p));
        prop_assert!((t.p - s.p).abs() < 1e-12);
        prop_assert!((t.rank_biserial + s.rank_biserial).abs() < 1e-12);
    }
}
