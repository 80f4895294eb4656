//! Open-loop checks of the models against published figures.

use shoal_geom::{DVec2, Pose};
use shoal_vehicle::maneuver::turning_circle;
use shoal_vehicle::{ActuatorCommand, Fossen3Dof, TimeStep, Vehicle, VehicleState};

use crate::{dt, kinematic_cruising, remus_cruising};

/// Runs `cmd` from rest for `seconds` without current; returns the final state.
fn from_rest(cmd: ActuatorCommand, seconds: f64) -> VehicleState {
    let mut auv = Fossen3Dof::remus100(VehicleState::at_rest(Pose::default())).expect("valid");
    let dt = dt();
    for _ in 0..(seconds / dt.seconds()) as usize {
        auv.step(&cmd, DVec2::ZERO, dt);
    }
    *auv.state()
}

#[test]
fn straight_run_at_full_propeller_settles_near_the_published_2_5_m_s() {
    // Fossen's REMUS 100: "maximum speed of 2.5 m/s is obtained when the propeller runs at
    // 1525 rpm in zero currents".
    let a = from_rest(ActuatorCommand::new(1.0, 0.0), 60.0);
    let b = from_rest(ActuatorCommand::new(1.0, 0.0), 90.0);
    eprintln!("straight run at 1525 rpm: u = {:.4} m/s", b.nu.u);
    assert!(
        (a.nu.u - b.nu.u).abs() < 1e-6,
        "not settled: {} vs {}",
        a.nu.u,
        b.nu.u
    );
    assert!(
        (b.nu.u - 2.5).abs() < 0.125,
        "steady speed {} m/s, expected 2.5 +- 5 %",
        b.nu.u
    );
    // Rudder centred, no current: it goes straight.
    assert!(b.nu.v.abs() < 1e-12 && b.nu.r.abs() < 1e-12 && b.pose.heading.abs() < 1e-12);
    assert!(b.pose.position.y.abs() < 1e-9);
}

#[test]
fn straight_run_at_the_cruise_throttle_settles_at_1_5_m_s() {
    let throttle = shoal_vehicle::Fossen3DofParams::remus100()
        .throttle_for_speed(1.5)
        .unwrap();
    let s = from_rest(ActuatorCommand::new(throttle, 0.0), 60.0);
    eprintln!(
        "cruise throttle {throttle:.4} ({:.0} rpm): u = {:.4} m/s",
        throttle * 1525.0,
        s.nu.u
    );
    assert!((s.nu.u - 1.5).abs() < 1e-3);
}

#[test]
fn rudder_centred_is_open_loop_yaw_stable() {
    // A yaw-rate disturbance at cruise dies out by itself (the coefficient set is yaw-stable,
    // unlike Prestero's as commonly copied).
    let mut auv = remus_cruising(1.5);
    let mut st = *auv.state();
    st.nu.r = 0.2;
    auv.set_state(st).unwrap();
    let throttle = auv.actuators().throttle;
    let dt = dt();
    for _ in 0..300 {
        auv.step(&ActuatorCommand::new(throttle, 0.0), DVec2::ZERO, dt);
    }
    assert!(
        auv.state().nu.r.abs() < 1e-4,
        "yaw rate {}",
        auv.state().nu.r
    );
}

#[test]
fn turning_circle_at_15_deg_is_within_25_percent_of_41_m_and_shrinks_with_rudder() {
    let dt = TimeStep::new(0.05).unwrap();
    let mut last = 0.0;
    for deg in [15.0, 10.0, 5.0] {
        let mut auv = remus_cruising(1.5);
        let throttle = auv.actuators().throttle;
        let cmd = ActuatorCommand::new(throttle, f64::to_radians(deg));
        let c = turning_circle(&mut auv, &cmd, dt, 2000.0).expect("completes two turns");
        eprintln!(
            "remus turning circle at {deg} deg: {:.2} m at {:.3} m/s",
            c.diameter, c.speed
        );
        if deg == 15.0 {
            assert!(
                (c.diameter - 41.0).abs() <= 0.25 * 41.0,
                "diameter {} m",
                c.diameter
            );
            // Positive rudder turns to port: counter-clockwise.
            assert!(c.yaw_rate > 0.0);
        } else {
            assert!(
                c.diameter > last,
                "{deg} deg gives {} m, not larger than {last} m",
                c.diameter
            );
        }
        last = c.diameter;
    }
}

#[test]
fn starboard_rudder_mirrors_port_rudder() {
    let dt = TimeStep::new(0.05).unwrap();
    let mut port = remus_cruising(1.5);
    let mut stbd = remus_cruising(1.5);
    let throttle = port.actuators().throttle;
    let r = f64::to_radians(10.0);
    let p = turning_circle(&mut port, &ActuatorCommand::new(throttle, r), dt, 2000.0).unwrap();
    let s = turning_circle(&mut stbd, &ActuatorCommand::new(throttle, -r), dt, 2000.0).unwrap();
    assert!((p.diameter - s.diameter).abs() < 1e-6 * p.diameter);
    assert!((p.yaw_rate + s.yaw_rate).abs() < 1e-9);
}

#[test]
fn kinematic_preset_turns_like_the_3dof_preset() {
    let dt = TimeStep::new(0.05).unwrap();
    let mut k = kinematic_cruising(1.5);
    let throttle = k.actuators().throttle;
    let c = turning_circle(
        &mut k,
        &ActuatorCommand::new(throttle, f64::to_radians(15.0)),
        dt,
        2000.0,
    )
    .unwrap();
    eprintln!("kinematic turning circle at 15 deg: {:.2} m", c.diameter);
    assert!(
        (c.diameter - 41.0).abs() <= 0.25 * 41.0,
        "diameter {} m",
        c.diameter
    );
}

#[test]
fn commands_beyond_the_limits_are_saturated() {
    let mut a = remus_cruising(1.5);
    let mut b = remus_cruising(1.5);
    let dt = dt();
    for _ in 0..200 {
        a.step(&ActuatorCommand::new(7.0, 3.0), DVec2::ZERO, dt);
        b.step(
            &ActuatorCommand::new(1.0, f64::to_radians(15.0)),
            DVec2::ZERO,
            dt,
        );
    }
    assert_eq!(a.state(), b.state());
    assert!(a.actuators().rudder <= f64::to_radians(15.0));
    assert!(a.actuators().throttle <= 1.0);
}

#[test]
fn rudder_moves_no_faster_than_its_rate_limit() {
    let mut auv = remus_cruising(1.5);
    let limits = auv.params().actuators;
    let dt = dt();
    let mut last = auv.actuators().rudder;
    for _ in 0..150 {
        auv.step(&ActuatorCommand::new(0.6, -1.0), DVec2::ZERO, dt);
        let now = auv.actuators().rudder;
        assert!((now - last).abs() <= limits.rudder_rate_max * dt.seconds() + 1e-12);
        last = now;
    }
    assert!(
        (last + limits.rudder_max).abs() < 1e-3,
        "reaches the limit: {last}"
    );
}

#[test]
fn a_current_carries_the_vehicle_with_the_water() {
    // At rest, propeller stopped, in a 0.5 m/s current toward +y: the AUV ends up drifting with
    // the water (zero relative velocity).
    let mut auv = Fossen3Dof::remus100(VehicleState::at_rest(Pose::default())).unwrap();
    let dt = dt();
    for _ in 0..1200 {
        auv.step(&ActuatorCommand::default(), DVec2::new(0.0, 0.5), dt);
    }
    let v = auv.state().velocity_in_world();
    assert!((v - DVec2::new(0.0, 0.5)).length() < 0.05, "velocity {v:?}");
}

/// The heading vector follows the heading however it is set: from the start, by `set_state`
/// (both given unwrapped), and by stepping.
#[test]
fn the_heading_vector_is_the_headings_unit_vector() {
    let exact = |v: &Fossen3Dof| {
        v.heading_vector().to_array().map(f64::to_bits)
            == DVec2::from_angle(v.state().pose.heading)
                .to_array()
                .map(f64::to_bits)
    };
    let mut auv =
        Fossen3Dof::remus100(VehicleState::cruising(Pose::new(DVec2::ZERO, 7.0), 1.5)).unwrap();
    assert!(exact(&auv));
    let mut st = *auv.state();
    st.pose.heading = -4.0;
    auv.set_state(st).unwrap();
    assert!(exact(&auv));
    for _ in 0..20 {
        auv.step(&ActuatorCommand::new(0.8, 0.2), DVec2::new(0.3, -0.2), dt());
        assert!(exact(&auv));
    }
}
