//! Property tests: finiteness, boundedness, wrapped heading, RK4 convergence, determinism.

use std::f64::consts::PI;

use proptest::prelude::*;
use shoal_geom::{DVec2, Pose};
use shoal_vehicle::{
    ActuatorCommand, Fossen3Dof, Fossen3DofParams, Kinematic, TimeStep, Vehicle, VehicleState,
};

use crate::{kinematic_cruising, remus_cruising};

fn command() -> impl Strategy<Value = ActuatorCommand> {
    (-1e6f64..1e6, -1e3f64..1e3)
        .prop_map(|(throttle, rudder)| ActuatorCommand::new(throttle, rudder))
}

fn commands() -> impl Strategy<Value = Vec<(ActuatorCommand, u8)>> {
    // Each command is held for 1..=20 steps.
    proptest::collection::vec((command(), 1u8..=20), 1..20)
}

fn current() -> impl Strategy<Value = DVec2> {
    (-1.0f64..1.0, -1.0f64..1.0).prop_map(|(x, y)| DVec2::new(x, y))
}

fn check_sane(st: &VehicleState) -> Result<(), TestCaseError> {
    let h = st.pose.heading;
    prop_assert!(h > -PI && h <= PI, "heading not wrapped: {h}");
    for x in [
        st.pose.position.x,
        st.pose.position.y,
        st.nu.u,
        st.nu.v,
        st.nu.r,
    ] {
        prop_assert!(x.is_finite(), "non-finite state {st:?}");
    }
    // Bounded: far below anything a REMUS-class vehicle (top speed 2.5 m/s astern or ahead
    // plus a 1.4 m/s current) could reach.
    prop_assert!(
        st.nu.u.abs() < 8.0 && st.nu.v.abs() < 8.0,
        "speed out of bounds {st:?}"
    );
    prop_assert!(st.nu.r.abs() < 3.0, "yaw rate out of bounds {st:?}");
    Ok(())
}

/// A model's heading vector is the unit vector of its heading, to the bit.
fn check_heading_vector<V: Vehicle>(v: &V) -> Result<(), TestCaseError> {
    let expected = DVec2::from_angle(v.state().pose.heading);
    prop_assert_eq!(
        v.heading_vector().to_array().map(f64::to_bits),
        expected.to_array().map(f64::to_bits),
        "heading {}",
        v.state().pose.heading
    );
    Ok(())
}

fn run<V: Vehicle>(
    v: &mut V,
    cmds: &[(ActuatorCommand, u8)],
    current: DVec2,
    dt: TimeStep,
) -> Result<(), TestCaseError> {
    for (cmd, n) in cmds {
        for _ in 0..*n {
            v.step(cmd, current, dt);
            check_sane(v.state())?;
            check_heading_vector(v)?;
            let a = v.actuators();
            prop_assert!(a.throttle.abs() <= 1.0 && a.rudder.abs() <= v.hull().length); // finite
        }
    }
    Ok(())
}

/// A fleet of REMUS 100s at the given poses and speeds, each with its own longest sub-step.
fn fleet(starts: &[(f64, f64, f64, f64, bool)]) -> Vec<Fossen3Dof> {
    starts
        .iter()
        .map(|&(x, y, heading, speed, fine)| {
            let params = Fossen3DofParams {
                max_substep: if fine { 0.02 } else { 0.05 },
                ..Fossen3DofParams::remus100()
            };
            Fossen3Dof::new(
                params,
                VehicleState::cruising(Pose::new(DVec2::new(x, y), heading), speed),
            )
            .expect("valid")
        })
        .collect()
}

/// Each vehicle's state and actuators, as bits.
fn bits(vehicles: &[Fossen3Dof]) -> Vec<[u64; 8]> {
    vehicles
        .iter()
        .map(|v| {
            let (s, a) = (v.state(), v.actuators());
            [
                s.pose.position.x,
                s.pose.position.y,
                s.pose.heading,
                s.nu.u,
                s.nu.v,
                s.nu.r,
                a.throttle,
                a.rudder,
            ]
            .map(f64::to_bits)
        })
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Stepping a fleet together (several at a time, stage by stage) is stepping each vehicle in
    /// turn, to the bit: with fleets longer than one batch, vehicles whose time step splits into
    /// different sub-steps, and fewer commands than vehicles (the rest are left alone).
    #[test]
    fn stepping_a_fleet_together_is_stepping_each_in_turn(
        starts in proptest::collection::vec(
            (-50.0f64..50.0, -50.0f64..50.0, -PI..PI, 0.0f64..2.5, any::<bool>()), 1..10),
        cmds in proptest::collection::vec(command(), 0..10),
        current in current(),
        dt in 0.01f64..0.3,
        steps in 1usize..12,
    ) {
        let dt = TimeStep::new(dt).unwrap();
        let mut together = fleet(&starts);
        let mut in_turn = fleet(&starts);
        for _ in 0..steps {
            Vehicle::step_all(&mut together, &cmds, current, dt);
            for (vehicle, cmd) in in_turn.iter_mut().zip(&cmds) {
                vehicle.step(cmd, current, dt);
            }
        }
        prop_assert_eq!(bits(&together), bits(&in_turn));
        for vehicle in &together {
            check_heading_vector(vehicle)?;
        }
        prop_assert_eq!(&bits(&together)[cmds.len().min(starts.len())..], &bits(&fleet(&starts))[cmds.len().min(starts.len())..]);
    }

    #[test]
    fn fossen_stays_finite_bounded_and_wrapped(
        cmds in commands(), current in current(), dt in 0.01f64..1.0, start in 0.0f64..2.5,
    ) {
        let mut auv = remus_cruising(start);
        run(&mut auv, &cmds, current, TimeStep::new(dt).unwrap())?;
    }

    #[test]
    fn kinematic_stays_finite_bounded_and_wrapped(
        cmds in commands(), current in current(), dt in 0.01f64..1.0, start in 0.0f64..2.5,
    ) {
        let mut k = kinematic_cruising(start);
        run(&mut k, &cmds, current, TimeStep::new(dt).unwrap())?;
    }

    #[test]
    fn identical_inputs_give_bit_identical_trajectories(cmds in commands(), current in current()) {
        let dt = TimeStep::new(0.1).unwrap();
        let trajectory = || {
            let mut auv = remus_cruising(1.2);
            let mut out = Vec::new();
            for (cmd, n) in &cmds {
                for _ in 0..*n {
                    auv.step(cmd, current, dt);
                    let s = auv.state();
                    out.push([s.pose.position.x, s.pose.position.y, s.pose.heading, s.nu.u, s.nu.v, s.nu.r].map(f64::to_bits));
                }
            }
            out
        };
        prop_assert_eq!(trajectory(), trajectory());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(6))]

    #[test]
    fn rk4_converges_as_dt_halves(
        throttle in 0.3f64..1.0, rudder_deg in -15.0f64..15.0, cx in -0.5f64..0.5, cy in -0.5f64..0.5,
    ) {
        // One RK4 step per call (no sub-stepping), so dt is the integration step.
        let params = Fossen3DofParams { max_substep: 10.0, ..Fossen3DofParams::remus100() };
        let cmd = ActuatorCommand::new(throttle, rudder_deg.to_radians());
        let end = |dt: f64| {
            let mut auv = Fossen3Dof::new(params, VehicleState::cruising(Pose::default(), 1.5)).unwrap();
            let step = TimeStep::new(dt).unwrap();
            for _ in 0..(60.0 / dt).round() as usize {
                auv.step(&cmd, DVec2::new(cx, cy), step);
            }
            auv.state().pose.position
        };
        // The change each halving makes; below a micrometre after 60 s it is round-off and the
        // rudder rate limiter's kink, not integration error.
        let ends: Vec<DVec2> = [0.2, 0.1, 0.05, 0.025, 0.0125].iter().map(|&dt| end(dt)).collect();
        let changes: Vec<f64> = ends.windows(2).map(|w| (w[1] - w[0]).length()).collect();
        for w in changes.windows(2) {
            prop_assert!(w[1] < w[0] || w[1] < 1e-6, "changes do not shrink: {changes:?}");
        }
        prop_assert!(changes[0] < 0.01, "0.2 s vs 0.1 s differ by {} m after 60 s", changes[0]);
        prop_assert!(changes[2] < 1e-4, "0.05 s vs 0.025 s differ by {} m", changes[2]);
    }
}

#[test]
fn kinematic_model_also_converges() {
    let cmd = ActuatorCommand::new(0.7, 0.2);
    let end = |dt: f64| {
        let mut params = shoal_vehicle::KinematicParams::remus100_like();
        params.max_substep = 10.0;
        let mut k = Kinematic::new(params, VehicleState::cruising(Pose::default(), 1.0)).unwrap();
        let step = TimeStep::new(dt).unwrap();
        for _ in 0..(60.0 / dt).round() as usize {
            k.step(&cmd, DVec2::new(0.1, 0.2), step);
        }
        k.state().pose.position
    };
    let reference = end(0.0125);
    let e1 = (end(0.1) - reference).length();
    let e2 = (end(0.05) - reference).length();
    assert!(e2 < e1 && e2 < 1e-2, "{e1} {e2}");
}
