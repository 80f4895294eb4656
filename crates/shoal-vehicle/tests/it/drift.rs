//! Drift compensation: the current triangle, the current estimate, and course keeping in a cross
//! current on both models.

use std::f64::consts::PI;

use proptest::prelude::*;
use shoal_geom::{DVec2, Pose, angle_diff, heading_of, heading_vector, wrap_angle};
use shoal_vehicle::{
    Autopilot, AutopilotGains, BodyVelocity, CrabLimits, CurrentEstimator, CurrentTriangle,
    DriftEstimate, DvlReading, TimeStep, Vehicle, VehicleState,
};

use crate::{dt, kinematic_cruising, remus_cruising};

fn triangle() -> CurrentTriangle {
    CurrentTriangle::new(CrabLimits::remus100()).expect("valid limits")
}

/// The velocity over ground of a vehicle moving through the water at `speed` along `heading`,
/// in `current`.
fn over_ground(heading: f64, speed: f64, current: DVec2) -> DVec2 {
    heading_vector(heading) * speed + current
}

#[test]
fn the_heading_closes_a_known_current_triangle() {
    let t = triangle();
    // 0.3 m/s toward +y across an eastward course at 1.5 m/s: crab asin(0.2) = 11.54 deg, the
    // bow turned to starboard, into the current.
    let heading = t.heading_for_course(0.0, DVec2::new(0.0, 0.3), 1.5);
    assert!((heading + 0.2f64.asin()).abs() < 1e-15, "{heading}");
    assert!((heading.to_degrees() + 11.537).abs() < 1e-3);
    let ground = over_ground(heading, 1.5, DVec2::new(0.0, 0.3));
    assert!(ground.y.abs() < 1e-15 && ground.x > 0.0, "{ground}");

    // Any course, a current with along- and across-course parts: the ground velocity points
    // along the course.
    for (course_deg, current, speed) in [
        (60.0, 0.4 * heading_vector(150f64.to_radians()), 1.2),
        (30.0, DVec2::new(0.2, -0.25), 1.5),
        (-135.0, DVec2::new(-0.3, 0.1), 1.0),
        (179.0, DVec2::new(0.0, -0.5), 2.0),
    ] {
        let course = f64::to_radians(course_deg);
        let heading = t.heading_for_course(course, current, speed);
        let ground = over_ground(heading, speed, current);
        let made_good = heading_of(ground);
        assert!(
            angle_diff(made_good, course).abs() < 1e-12,
            "course {course_deg} deg: made good {} deg",
            made_good.to_degrees()
        );
        assert!(heading > -PI && heading <= PI);
    }
}

#[test]
fn still_water_gives_exactly_the_course() {
    let t = triangle();
    for course in [0.0, 1.0, -1.0, PI, -3.0, 2.5, 0.1234567] {
        for speed in [1.5, 0.0, -1.0, f64::NAN] {
            assert_eq!(t.crab_angle(course, DVec2::ZERO, speed), 0.0);
            assert_eq!(
                t.heading_for_course(course, DVec2::ZERO, speed).to_bits(),
                course.to_bits(),
                "course {course}, speed {speed}"
            );
        }
    }
    // The estimate in still water is zero, exactly, whatever the vehicle does.
    let mut estimator = CurrentEstimator::default();
    for i in 0..100 {
        let heading = wrap_angle(0.37 * i as f64);
        let state = VehicleState {
            pose: Pose::new(DVec2::new(i as f64, -2.0 * i as f64), heading),
            nu: BodyVelocity {
                u: 1.5 - 0.01 * i as f64,
                v: 0.1 * (i as f64).sin(),
                r: 0.02,
            },
        };
        let reading = DvlReading::perfect(&state, heading_vector(heading), DVec2::ZERO);
        let estimate = estimator.update(heading_vector(heading), &reading, dt());
        assert_eq!(estimate.current_in_world, DVec2::ZERO);
    }
}

#[test]
fn a_current_stronger_than_the_bound_is_compensated_up_to_the_bound() {
    let t = triangle();
    let max = CrabLimits::remus100().max_angle;
    // 3 m/s across at 1.5 m/s through water: no heading makes the course good.
    for (current, sign) in [(DVec2::new(0.0, 3.0), 1.0), (DVec2::new(0.0, -3.0), -1.0)] {
        let crab = t.crab_angle(0.0, current, 1.5);
        assert!((crab - sign * max).abs() < 1e-12, "{}", crab.to_degrees());
    }
    // At rest, astern, or with no speed reading, the floor speed is used: bounded and finite.
    for speed in [0.0, -2.0, 1e-300, f64::NAN, f64::NEG_INFINITY] {
        let crab = t.crab_angle(0.0, DVec2::new(0.0, 0.3), speed);
        assert!(
            crab.is_finite() && crab.abs() <= max + 1e-15,
            "{speed}: {crab}"
        );
        // 0.3 / 0.5 > sin(30 deg): the bound.
        assert!((crab - max).abs() < 1e-12, "{speed}: {}", crab.to_degrees());
    }
    // A fast vehicle in the same current: no saturation.
    let crab = t.crab_angle(0.0, DVec2::new(0.0, 0.3), f64::INFINITY);
    assert_eq!(crab, 0.0);
    // Non-finite currents give no correction.
    for c in [DVec2::new(f64::NAN, 0.0), DVec2::new(0.0, f64::INFINITY)] {
        let crab = t.crab_angle(0.3, c, 1.5);
        assert!(crab.is_finite() && crab.abs() <= max, "{c}: {crab}");
    }
}

#[test]
fn crab_limits_are_validated() {
    for (limits, field) in [
        (
            CrabLimits {
                max_angle: -0.1,
                ..CrabLimits::remus100()
            },
            "max_angle",
        ),
        (
            CrabLimits {
                max_angle: 2.0,
                ..CrabLimits::remus100()
            },
            "max_angle",
        ),
        (
            CrabLimits {
                min_speed_through_water: 0.0,
                ..CrabLimits::remus100()
            },
            "min_speed_through_water",
        ),
    ] {
        let err = CurrentTriangle::new(limits).expect_err("must be rejected");
        assert!(err.to_string().starts_with(field), "{err}");
        let gains = AutopilotGains {
            crab: limits,
            ..AutopilotGains::remus100()
        };
        assert!(Autopilot::new(gains).is_err());
    }
    assert!(CurrentEstimator::new(0.0).is_err());
    assert!(CurrentEstimator::new(f64::NAN).is_err());
}

fn finite_f64() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO
}

proptest! {
    #[test]
    fn the_heading_is_finite_wrapped_and_bounded_for_any_finite_input(
        course in finite_f64(),
        cx in finite_f64(),
        cy in finite_f64(),
        speed in finite_f64(),
    ) {
        let t = triangle();
        let current = DVec2::new(cx, cy);
        let crab = t.crab_angle(course, current, speed);
        prop_assert!(crab.is_finite());
        prop_assert!(crab.abs() <= CrabLimits::remus100().max_angle + 1e-15, "crab {}", crab);
        let heading = t.heading_for_course(course, current, speed);
        prop_assert!(heading.is_finite(), "{}", heading);
        prop_assert!(heading > -PI && heading <= PI, "not wrapped: {}", heading);
    }

    /// The estimate is zero in still water, so course control is heading control to the bit:
    /// every command of a closed-loop run is the same.
    #[test]
    fn with_no_current_estimated_a_course_is_steered_as_the_same_heading(
        setpoints in proptest::collection::vec((-1.0f64..3.0, -10.0f64..10.0), 1..30),
        heading in -PI..PI,
        surge in -0.5f64..2.5,
    ) {
        let mut a = Autopilot::new(AutopilotGains::remus100()).unwrap();
        let mut b = a;
        let mut auv = shoal_vehicle::Fossen3Dof::remus100(VehicleState::cruising(
            Pose::new(DVec2::ZERO, heading),
            surge,
        ))
        .unwrap();
        let mut estimator = CurrentEstimator::default();
        for &(speed, direction) in &setpoints {
            for _ in 0..5 {
                let state = *auv.state();
                let h = auv.heading_vector();
                let drift = estimator.update(h, &DvlReading::perfect(&state, h, DVec2::ZERO), dt());
                let by_heading = a.update(speed, direction, &state, dt());
                let by_course = b.update_course(speed, direction, &state, &drift, dt());
                prop_assert_eq!(by_heading.throttle.to_bits(), by_course.throttle.to_bits());
                prop_assert_eq!(by_heading.rudder.to_bits(), by_course.rudder.to_bits());
                auv.step(&by_course, DVec2::ZERO, dt());
            }
        }
    }
}

#[test]
fn a_perfect_log_measures_the_current() {
    let current = DVec2::new(0.12, -0.31);
    for heading in [0.0, 0.7, -2.0, PI] {
        let state = VehicleState {
            pose: Pose::new(DVec2::ZERO, heading),
            nu: BodyVelocity {
                u: 1.4,
                v: -0.2,
                r: 0.01,
            },
        };
        let h = heading_vector(heading);
        let reading = DvlReading::perfect(&state, h, current);
        assert_eq!(reading.over_ground_in_body, DVec2::new(1.4, -0.2));
        let back = h.rotate(reading.current_in_body());
        assert!((back - current).length() < 1e-15, "{heading}: {back}");
    }
}

#[test]
fn the_estimate_is_a_first_order_low_pass_in_the_world_frame() {
    let tau = CurrentEstimator::DEFAULT_TIME_CONSTANT_S;
    let step = TimeStep::new(0.05).unwrap();
    let mut estimator = CurrentEstimator::default();
    assert_eq!(estimator.time_constant_s(), tau);
    assert_eq!(estimator.estimate(), DriftEstimate::STILL);
    let reading_at = |heading: f64, current: DVec2| {
        let state = VehicleState {
            pose: Pose::new(DVec2::ZERO, heading),
            nu: BodyVelocity {
                u: 1.5,
                v: 0.0,
                r: 0.0,
            },
        };
        (
            heading_vector(heading),
            DvlReading::perfect(&state, heading_vector(heading), current),
        )
    };
    // The first reading is taken as it is.
    let first = DVec2::new(0.0, 0.3);
    let (h, r) = reading_at(0.0, first);
    let e = estimator.update(h, &r, step);
    assert!((e.current_in_world - first).length() < 1e-15);
    assert!((e.speed_through_water - 1.5).abs() < 1e-15);
    // A constant current read while the vehicle turns stays where it is.
    for i in 0..200 {
        let (h, r) = reading_at(0.05 * i as f64, first);
        let e = estimator.update(h, &r, step);
        assert!((e.current_in_world - first).length() < 1e-14, "{i}: {e:?}");
    }
    // A step in the current: after one time constant, 1 - 1/e of the way there.
    let next = DVec2::new(0.2, -0.1);
    let steps = (tau / step.seconds()).round() as usize;
    let mut e = DriftEstimate::STILL;
    for _ in 0..steps {
        let (h, r) = reading_at(1.0, next);
        e = estimator.update(h, &r, step);
    }
    let expected = first + (next - first) * (1.0 - (-1f64).exp());
    assert!(
        (e.current_in_world - expected).length() < 1e-12,
        "{e:?} vs {expected}"
    );
    // The filter's response does not depend on the tick: ten times coarser, same point.
    let mut coarse = CurrentEstimator::default();
    let (h, r) = reading_at(0.0, first);
    coarse.update(h, &r, step);
    let big = TimeStep::new(0.5).unwrap();
    let mut c = DriftEstimate::STILL;
    for _ in 0..steps / 10 {
        let (h, r) = reading_at(1.0, next);
        c = coarse.update(h, &r, big);
    }
    assert!((c.current_in_world - e.current_in_world).length() < 1e-12);
    // A broken reading is skipped.
    let held = estimator.estimate();
    let broken = DvlReading {
        over_ground_in_body: DVec2::new(f64::NAN, 0.0),
        through_water_in_body: DVec2::ZERO,
    };
    assert_eq!(estimator.update(h, &broken, step), held);
    estimator.reset();
    assert_eq!(estimator.estimate(), DriftEstimate::STILL);
}

/// How a direction is steered.
#[derive(Clone, Copy, Debug)]
enum Steer {
    /// As a course over ground, through the current estimate (`update_course`).
    Course,
    /// As a heading (`update`).
    Heading,
}

/// A straight run in a current.
struct StraightRun {
    /// Surge setpoint, m/s.
    speed: f64,
    /// Direction setpoint, rad.
    course: f64,
    /// World frame, m/s.
    current: DVec2,
    /// Length of the run, s.
    seconds: f64,
    /// The last part of it over which the course made good is measured, s.
    window_s: f64,
}

/// Runs `vehicle` through `run`, steering as `steer` says, and returns the course made good over
/// the run's window, from the positions (rad).
fn track_made_good<V: Vehicle>(
    vehicle: &mut V,
    gains: AutopilotGains,
    run: &StraightRun,
    steer: Steer,
) -> f64 {
    let mut autopilot = Autopilot::new(gains).expect("valid gains");
    let mut estimator = CurrentEstimator::default();
    let dt = dt();
    let steps = (run.seconds / dt.seconds()).round() as usize;
    let window_start = steps - (run.window_s / dt.seconds()).round() as usize;
    let mut start = DVec2::ZERO;
    for i in 0..steps {
        if i == window_start {
            start = vehicle.pose().position;
        }
        let state = *vehicle.state();
        let h = vehicle.heading_vector();
        let drift = estimator.update(h, &DvlReading::perfect(&state, h, run.current), dt);
        let cmd = match steer {
            Steer::Course => autopilot.update_course(run.speed, run.course, &state, &drift, dt),
            Steer::Heading => autopilot.update(run.speed, run.course, &state, dt),
        };
        vehicle.step(&cmd, run.current, dt);
    }
    heading_of(vehicle.pose().position - start)
}

/// Tolerance on the steady course made good with compensation.
const TRACK_TOLERANCE_DEG: f64 = 0.05;

#[test]
fn in_a_cross_current_the_compensated_track_follows_the_course() {
    // 0.3 m/s across the track (toward +y and toward -y), course 0 (east) at 1.5 m/s; and a
    // course of 40 deg with the same current, partly against it. Steady state: the second half
    // of a 600 s run.
    for (current, course_deg) in [
        (DVec2::new(0.0, 0.3), 0.0),
        (DVec2::new(0.0, -0.3), 0.0),
        (DVec2::new(0.0, 0.3), 40.0),
    ] {
        let run = StraightRun {
            speed: 1.5,
            course: f64::to_radians(course_deg),
            current,
            seconds: 600.0,
            window_s: 300.0,
        };
        for name in ["remus", "kinematic"] {
            let made_good = |steer: Steer| {
                let track = if name == "remus" {
                    track_made_good(
                        &mut remus_cruising(1.5),
                        AutopilotGains::remus100(),
                        &run,
                        steer,
                    )
                } else {
                    track_made_good(
                        &mut kinematic_cruising(1.5),
                        AutopilotGains::kinematic(),
                        &run,
                        steer,
                    )
                };
                angle_diff(track, run.course).to_degrees()
            };
            let with = made_good(Steer::Course);
            let without = made_good(Steer::Heading);
            eprintln!(
                "{name}, current {current}, course {course_deg} deg: course error {with:.4} deg \
                 compensated, {without:.2} deg steering the heading"
            );
            assert!(
                with.abs() < TRACK_TOLERANCE_DEG,
                "{name}: compensated error {with} deg"
            );
            // Steering the heading, the track is set off by roughly the crab angle.
            assert!(
                without.abs() > 8.0,
                "{name}: uncompensated error only {without} deg"
            );
        }
    }
}

#[test]
fn a_stop_is_not_crabbed() {
    let mut a = Autopilot::new(AutopilotGains::remus100()).unwrap();
    let mut b = a;
    let state = VehicleState::cruising(Pose::new(DVec2::ZERO, 0.3), 0.4);
    let drift = DriftEstimate {
        current_in_world: DVec2::new(0.0, 0.3),
        speed_through_water: 0.4,
    };
    for speed in [0.0, -1.0, f64::NAN] {
        let by_course = a.update_course(speed, 0.3, &state, &drift, dt());
        assert_eq!(a.crab_angle(), 0.0);
        let by_heading = b.update(speed, 0.3, &state, dt());
        assert_eq!(by_course, by_heading);
    }
    let under_way = a.update_course(1.0, 0.3, &state, &drift, dt());
    assert!(a.crab_angle() > 0.0);
    assert!(
        under_way.rudder < 0.0,
        "turns to starboard, into the current"
    );
}
