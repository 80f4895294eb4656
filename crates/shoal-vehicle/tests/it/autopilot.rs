//! Closed-loop behaviour of the autopilot on both models.

use std::f64::consts::FRAC_PI_2;

use shoal_geom::{DVec2, angle_diff, heading_of};
use shoal_vehicle::{AutopilotGains, Vehicle};

use crate::{closed_loop, heading_response, kinematic_cruising, remus_cruising, speed_response};

const TWO_DEG: f64 = 2.0 * std::f64::consts::PI / 180.0;

#[test]
fn remus_heading_step_of_90_deg_settles_within_2_deg() {
    let mut auv = remus_cruising(1.5);
    let samples = closed_loop(
        &mut auv,
        AutopilotGains::remus100(),
        1.5,
        FRAC_PI_2,
        DVec2::ZERO,
        120.0,
    );
    // The error starts at -90 deg and goes toward 0: overshoot is a positive error.
    let r = heading_response(&samples, 1.0, TWO_DEG);
    eprintln!(
        "remus heading step: settling {:?} s, overshoot {:.2} deg",
        r.settling_time,
        r.overshoot.to_degrees()
    );
    let settle = r.settling_time.expect("settles");
    assert!(settle < 40.0, "settling time {settle} s");
    assert!(
        r.overshoot < 5f64.to_radians(),
        "overshoot {} deg",
        r.overshoot.to_degrees()
    );
}

#[test]
fn kinematic_heading_step_of_90_deg_settles_within_2_deg() {
    let mut k = kinematic_cruising(1.5);
    let samples = closed_loop(
        &mut k,
        AutopilotGains::kinematic(),
        1.5,
        FRAC_PI_2,
        DVec2::ZERO,
        120.0,
    );
    let r = heading_response(&samples, 1.0, TWO_DEG);
    eprintln!(
        "kinematic heading step: settling {:?} s, overshoot {:.2} deg",
        r.settling_time,
        r.overshoot.to_degrees()
    );
    let settle = r.settling_time.expect("settles");
    assert!(settle < 40.0, "settling time {settle} s");
    assert!(
        r.overshoot < 5f64.to_radians(),
        "overshoot {} deg",
        r.overshoot.to_degrees()
    );
}

#[test]
fn remus_speed_steps_settle() {
    for (from, to) in [(1.5, 2.0), (1.5, 1.0)] {
        let mut auv = remus_cruising(from);
        let samples = closed_loop(
            &mut auv,
            AutopilotGains::remus100(),
            to,
            0.0,
            DVec2::ZERO,
            60.0,
        );
        let sign = (to - from).signum();
        let r = speed_response(&samples, sign, 0.02 * to);
        eprintln!(
            "remus speed step {from} -> {to}: settling {:?} s, overshoot {:.3} m/s",
            r.settling_time, r.overshoot
        );
        let settle = r.settling_time.expect("settles");
        assert!(settle < 10.0, "settling time {settle} s");
        assert!(
            r.overshoot < 0.05 * (to - from).abs(),
            "overshoot {} m/s",
            r.overshoot
        );
    }
}

#[test]
fn kinematic_speed_steps_settle() {
    for (from, to) in [(1.5, 2.0), (1.5, 1.0)] {
        let mut k = kinematic_cruising(from);
        let samples = closed_loop(
            &mut k,
            AutopilotGains::kinematic(),
            to,
            0.0,
            DVec2::ZERO,
            60.0,
        );
        let r = speed_response(&samples, (to - from).signum(), 0.02 * to);
        eprintln!(
            "kinematic speed step {from} -> {to}: settling {:?} s, overshoot {:.3} m/s",
            r.settling_time, r.overshoot
        );
        assert!(r.settling_time.expect("settles") < 10.0);
        assert!(r.overshoot < 0.05 * (to - from).abs());
    }
}

#[test]
fn heading_is_held_in_a_cross_current_while_the_course_drifts() {
    // 0.3 m/s current toward +y (north) while the AUV holds heading 0 (east).
    let current = DVec2::new(0.0, 0.3);
    for (name, samples, course) in [
        {
            let mut auv = remus_cruising(1.5);
            let s = closed_loop(
                &mut auv,
                AutopilotGains::remus100(),
                1.5,
                0.0,
                current,
                120.0,
            );
            ("remus", s, auv.state().course())
        },
        {
            let mut k = kinematic_cruising(1.5);
            let s = closed_loop(
                &mut k,
                AutopilotGains::kinematic(),
                1.5,
                0.0,
                current,
                120.0,
            );
            ("kinematic", s, k.state().course())
        },
    ] {
        let tail = &samples[samples.len() / 2..];
        let worst = tail.iter().map(|s| s.1.abs()).fold(0.0, f64::max);
        eprintln!(
            "{name} in 0.3 m/s cross current: worst heading error {:.3} deg, course {:.2} deg",
            worst.to_degrees(),
            course.to_degrees()
        );
        assert!(
            worst < 1f64.to_radians(),
            "{name}: heading error {} deg",
            worst.to_degrees()
        );
        // Course over ground is set toward the current by roughly atan(0.3 / 1.5) = 11 deg.
        let expected = heading_of(DVec2::new(1.5, 0.3));
        assert!(
            angle_diff(course, expected).abs() < 3f64.to_radians(),
            "{name}: course {course}"
        );
    }
}

mod pid {
    use shoal_geom::{DVec2, Pose};
    use shoal_vehicle::{Autopilot, AutopilotGains, Pid, PidGains, TimeStep, VehicleState};

    fn gains() -> PidGains {
        PidGains {
            kp: 1.0,
            ki: 0.5,
            kd: 2.0,
            output_min: -1.0,
            output_max: 1.0,
        }
    }

    #[test]
    fn integrator_does_not_wind_up_while_saturated() {
        let dt = TimeStep::new(0.1).unwrap();
        let mut pid = Pid::new(gains()).unwrap();
        // A large error for a long time: saturated high, the integral stays put.
        for _ in 0..1000 {
            assert_eq!(pid.update(10.0, 0.0, 0.0, dt), 1.0);
        }
        assert!(
            pid.integral() < 1e-12,
            "integral wound up to {}",
            pid.integral()
        );
        // The error reverses: the output leaves saturation at once (no wound-up integral to
        // unwind).
        let out = pid.update(-0.5, 0.0, 0.0, dt);
        assert!(out < 0.0, "output {out}");
    }

    #[test]
    fn derivative_acts_on_the_measurement_not_the_error() {
        let dt = TimeStep::new(0.1).unwrap();
        let g = PidGains { ki: 0.0, ..gains() };
        let mut pid = Pid::new(g).unwrap();
        // A setpoint step (error jumps 0 -> 0.3) with a still measurement: no derivative kick.
        assert_eq!(pid.update(0.0, 0.0, 0.0, dt), 0.0);
        assert!((pid.update(0.3, 0.0, 0.0, dt) - 0.3).abs() < 1e-12);
        // A moving measurement is damped.
        assert!((pid.update(0.3, 0.1, 0.0, dt) - (0.3 - 0.2)).abs() < 1e-12);
    }

    #[test]
    fn output_is_saturated_and_nan_inputs_are_neutral() {
        let dt = TimeStep::new(0.1).unwrap();
        let mut pid = Pid::new(gains()).unwrap();
        assert_eq!(pid.update(-1e9, 0.0, 0.0, dt), -1.0);
        pid.reset();
        assert_eq!(pid.update(f64::NAN, f64::INFINITY, f64::NAN, dt), 0.0);
    }

    #[test]
    fn heading_error_takes_the_short_way_round() {
        let dt = TimeStep::new(0.1).unwrap();
        let mut ap = Autopilot::new(AutopilotGains::remus100()).unwrap();
        // Heading -179 deg, setpoint +179 deg: 2 deg clockwise, not 358 deg counter-clockwise.
        let state = VehicleState::cruising(Pose::new(DVec2::ZERO, (-179f64).to_radians()), 1.5);
        let cmd = ap.update(1.5, 179f64.to_radians(), &state, dt);
        assert!(
            cmd.rudder < 0.0 && cmd.rudder > -5f64.to_radians(),
            "rudder {}",
            cmd.rudder
        );
    }

    #[test]
    fn non_finite_setpoints_stop_and_hold_heading() {
        let dt = TimeStep::new(0.1).unwrap();
        let mut ap = Autopilot::new(AutopilotGains::remus100()).unwrap();
        let state = VehicleState::cruising(Pose::new(DVec2::ZERO, 0.7), 1.5);
        let cmd = ap.update(f64::NAN, f64::INFINITY, &state, dt);
        assert_eq!(cmd.throttle, 0.0);
        assert_eq!(cmd.rudder, 0.0);
    }
}
