//! Fixed-precision number formatting: tables and figures print the same text for the same
//! value on every machine, and a missing or non-finite value prints as a dash.

/// What a missing value prints as.
pub(crate) const NONE: &str = "—";

/// `value` with `decimals` decimals, or [`NONE`] when it is not finite.
pub(crate) fn fixed(value: f64, decimals: usize) -> String {
    if value.is_finite() {
        // -0.0 would print as "-0.00".
        let v = if value == 0.0 { 0.0 } else { value };
        let s = format!("{v:.decimals$}");
        if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') {
            s[1..].to_string()
        } else {
            s
        }
    } else {
        NONE.to_string()
    }
}

/// Like [`fixed`], for an optional value.
pub(crate) fn opt(value: Option<f64>, decimals: usize) -> String {
    value.map_or_else(|| NONE.to_string(), |v| fixed(v, decimals))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_is_stable_and_dashes_non_finite() {
        assert_eq!(fixed(1.0 / 3.0, 2), "0.33");
        assert_eq!(fixed(-0.0001, 2), "0.00");
        assert_eq!(fixed(f64::INFINITY, 2), NONE);
        assert_eq!(fixed(f64::NAN, 1), NONE);
        assert_eq!(opt(None, 1), NONE);
        assert_eq!(opt(Some(-2.25), 1), "-2.2");
    }
}
