//! Every rejected input names its field, value and reason.

use shoal_formation::{
    Formation, FormationError, FormationKind, IntersectionRule, RecoveryTracker, Slot,
    avoidance_target, avoidance_target_with, deviation,
};
use shoal_geom::DVec2;

fn slot_field(err: FormationError) -> (usize, &'static str) {
    match err {
        FormationError::InvalidSlot { index, field, .. } => (index, field),
        other => panic!("expected InvalidSlot, got {other:?}"),
    }
}

fn parameter_field(err: FormationError) -> &'static str {
    match err {
        FormationError::InvalidParameter { field, .. } => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

fn custom(slots: &[(f64, f64)]) -> Result<Formation, FormationError> {
    Formation::new(
        FormationKind::Custom,
        slots.iter().map(|&(l, phi)| Slot::new(l, phi)).collect(),
    )
}

#[test]
fn slot_distance_must_be_finite_and_positive() {
    for bad in [f64::NAN, f64::INFINITY, 0.0, -5.0, 1e-9] {
        let err = custom(&[(10.0, 2.0), (bad, 1.0)]).unwrap_err();
        assert_eq!(slot_field(err.clone()), (1, "distance"), "{bad}");
        assert!(err.to_string().starts_with("slots[1].distance = "), "{err}");
    }
}

#[test]
fn slot_angle_must_be_finite() {
    let err = custom(&[(10.0, f64::NEG_INFINITY)]).unwrap_err();
    assert_eq!(slot_field(err.clone()), (0, "angle"));
    assert_eq!(err.to_string(), "slots[0].angle = -inf: must be finite");
}

#[test]
fn coincident_slots_are_rejected_naming_both() {
    let err = custom(&[(10.0, 2.0), (20.0, 1.0), (10.0, 2.0 + 1e-9)]).unwrap_err();
    assert!(
        matches!(
            err,
            FormationError::SlotsCoincide {
                first: 0,
                second: 2,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("slots[0] and slots[2]"), "{err}");
    // A triangle with phi = 0 stacks both followers ahead of the leader.
    assert!(matches!(
        Formation::triangle(20.0, 0.0),
        Err(FormationError::SlotsCoincide { .. })
    ));
}

#[test]
fn preset_parameters_are_validated() {
    assert_eq!(
        parameter_field(Formation::inline(0.0, 2).unwrap_err()),
        "spacing"
    );
    assert_eq!(
        parameter_field(Formation::inline(f64::NAN, 2).unwrap_err()),
        "spacing"
    );
    assert_eq!(
        slot_field(Formation::triangle(-1.0, 2.0).unwrap_err()),
        (0, "distance")
    );
}

#[test]
fn width_parameters_are_validated() {
    let f = Formation::paper_triangle();
    assert_eq!(
        parameter_field(f.width(-1.0).unwrap_err()),
        "safety_distance"
    );
    assert_eq!(
        parameter_field(f.min_compressible_width(0.0, 10.0).unwrap_err()),
        "min_separation"
    );
    assert_eq!(
        parameter_field(f.min_compressible_width(10.0, f64::INFINITY).unwrap_err()),
        "safety_distance"
    );
    assert_eq!(
        parameter_field(f.lateral_compression(f64::NAN).unwrap_err()),
        "min_separation"
    );
    let err = f.width(0.0).unwrap_err();
    assert_eq!(err.to_string(), "safety_distance = 0: must be > 0");
}

#[test]
fn deviation_checks_the_positions() {
    let f = Formation::paper_triangle();
    let err = deviation(&[DVec2::ZERO, DVec2::X], &f).unwrap_err();
    assert_eq!(
        err,
        FormationError::PositionCount {
            expected: 3,
            got: 2
        }
    );
    let err = deviation(&[DVec2::ZERO, DVec2::X, DVec2::new(1.0, f64::NAN)], &f).unwrap_err();
    assert!(
        matches!(err, FormationError::NonFinitePosition { index: 2, .. }),
        "{err:?}"
    );
}

#[test]
fn avoidance_target_rejects_non_finite_inputs_without_panicking() {
    let ok = DVec2::new(1.0, 2.0);
    let nan = DVec2::new(f64::NAN, 0.0);
    let field = |r| parameter_field(r);
    assert_eq!(
        field(avoidance_target(nan, ok, 0.0, 10.0).unwrap_err()),
        "leader.x"
    );
    assert_eq!(
        field(avoidance_target(ok, DVec2::new(0.0, f64::INFINITY), 0.0, 10.0).unwrap_err()),
        "follower.y"
    );
    assert_eq!(
        field(avoidance_target(ok, ok, f64::NAN, 10.0).unwrap_err()),
        "decision_heading"
    );
    assert_eq!(
        field(avoidance_target(ok, ok, 0.0, -1.0).unwrap_err()),
        "radius"
    );
    assert_eq!(
        field(avoidance_target(ok, ok, 0.0, f64::NAN).unwrap_err()),
        "radius"
    );
    // Finite but huge: the result would overflow, so it is an error, not a NaN.
    let huge = DVec2::splat(f64::MAX);
    assert!(avoidance_target(-huge, huge, 0.3, 10.0).is_err());
}

#[test]
fn an_avoidance_target_is_never_returned_with_an_overflowed_field() {
    // The follower is f64::MAX from the leader in x and in y, heading 45 deg: the foot of the
    // perpendicular is the follower itself (finite, along = 0), but the line's distance from the
    // leader, the grown radius, overflows. That is an error, not a target of infinite radius.
    let half = f64::MAX / 2.0;
    let leader = DVec2::new(-half, half);
    let follower = DVec2::new(half, -half);
    for rule in [IntersectionRule::Ahead, IntersectionRule::WholeLine] {
        let err = avoidance_target_with(leader, follower, std::f64::consts::FRAC_PI_4, 10.0, rule)
            .unwrap_err();
        assert_eq!(parameter_field(err), "follower");
    }
    // Every target returned has finite fields, also at extreme but representable inputs.
    for (leader, follower, heading, radius) in [
        (DVec2::ZERO, DVec2::new(f64::MAX, 0.0), 0.0, 10.0),
        (DVec2::new(f64::MAX, 0.0), DVec2::ZERO, 0.0, 1e154),
        (DVec2::new(-half, half), DVec2::new(half, -half), 0.0, 10.0),
        (
            DVec2::new(1e300, -1e300),
            DVec2::new(-1e300, 1e300),
            2.0,
            1e300,
        ),
    ] {
        for rule in [IntersectionRule::Ahead, IntersectionRule::WholeLine] {
            if let Ok(t) = avoidance_target_with(leader, follower, heading, radius, rule) {
                assert!(
                    t.point.is_finite() && t.radius.is_finite() && t.along.is_finite(),
                    "{t:?}"
                );
            }
        }
    }
}

#[test]
fn recovery_threshold_is_validated() {
    for bad in [0.0, -7.5, f64::NAN] {
        assert_eq!(
            parameter_field(RecoveryTracker::new(bad).unwrap_err()),
            "threshold"
        );
    }
}
