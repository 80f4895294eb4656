//! shoal-formation's integration tests: one binary, one module per concept.

mod deviation;
mod presets;
mod recovery;
mod targets;
mod validation;
mod width;

use shoal_formation::{Formation, FormationKind, Slot};

/// Asserts `|a - b| <= tol`, with a message naming both.
#[track_caller]
fn assert_close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} != {b} (tolerance {tol})");
}

/// A proptest strategy for valid-looking custom formations of 0..=5 followers.
fn formations() -> impl proptest::strategy::Strategy<Value = Formation> {
    use proptest::prelude::*;
    prop::collection::vec((1.0..100.0_f64, -3.2..3.2_f64), 0..=5).prop_filter_map(
        "slots must not coincide",
        |pairs| {
            let slots = pairs
                .into_iter()
                .map(|(l, phi)| Slot::new(l, phi))
                .collect();
            Formation::new(FormationKind::Custom, slots).ok()
        },
    )
}
