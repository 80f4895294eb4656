use proptest::prelude::*;
use shoal_geom::{DVec2, Pose, angle_diff, wrap_angle};
use std::f64::consts::{PI, TAU};

proptest! {
    #[test]
    fn wrap_lands_in_half_open_interval(a in -1e4..1e4f64) {
        let w = wrap_angle(a);
        prop_assert!(w > -PI && w <= PI, "{a} -> {w}");
        let turns = (a - w) / TAU;
        prop_assert!((turns - turns.round()).abs() < 1e-9);
    }

    /// A heading already in (-pi, pi] comes back unchanged, to the bit: wrapping is idempotent.
    #[test]
    fn wrapped_angles_are_left_alone(a in -PI..=PI) {
        prop_assume!(a > -PI);
        prop_assert_eq!(wrap_angle(a).to_bits(), a.to_bits());
        prop_assert_eq!(wrap_angle(wrap_angle(a + 5.0)).to_bits(), wrap_angle(a + 5.0).to_bits());
    }

    /// One turn off (the sum of two wrapped angles), the wrap is a single subtraction or
    /// addition of 2 pi, which is exact there: no rounding, so headings summed and wrapped every
    /// tick do not drift.
    #[test]
    fn wrapping_one_turn_off_is_exact(a in PI..3.0 * PI) {
        prop_assume!(a > PI);
        prop_assert_eq!(wrap_angle(a), a - TAU);
        let b = -a;
        if b > -3.0 * PI {
            prop_assert_eq!(wrap_angle(b), b + TAU);
        }
    }

    #[test]
    fn angle_diff_is_the_short_way(a in -10.0..10.0f64, b in -10.0..10.0f64) {
        let d = angle_diff(a, b);
        prop_assert!(d > -PI && d <= PI);
        prop_assert!((wrap_angle(b + d) - wrap_angle(a)).abs() < 1e-9 || (wrap_angle(b + d) - wrap_angle(a)).abs() > TAU - 1e-9);
    }

    #[test]
    fn pose_frames_round_trip(x in -1e3..1e3f64, y in -1e3..1e3f64, h in -4.0..4.0f64, px in -1e3..1e3f64, py in -1e3..1e3f64) {
        let pose = Pose::new(DVec2::new(x, y), h);
        let p = DVec2::new(px, py);
        prop_assert!((pose.world_from_body(pose.body_from_world(p)) - p).length() < 1e-9);
    }
}

#[test]
fn wrap_edges() {
    let next_after_pi = f64::from_bits(PI.to_bits() + 1);
    let w = wrap_angle(next_after_pi);
    assert!(w > -PI && w <= PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert!(wrap_angle(f64::NAN).is_nan());
    // Three half turns either way is pi, never -pi (3.0 * PI - TAU rounds to exactly PI).
    assert_eq!(wrap_angle(3.0 * PI), PI);
    assert_eq!(wrap_angle(-3.0 * PI), PI);
    assert_eq!(wrap_angle(5.0 * PI), PI);
    assert_eq!(wrap_angle(-5.0 * PI), PI);
    for a in [-3.0 * PI, 3.0 * PI, -5.0 * PI, 7.0 * PI, -1e3, 1e3] {
        let w = wrap_angle(a);
        assert!(w > -PI && w <= PI, "{a} -> {w}");
    }
}
