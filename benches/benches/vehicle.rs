//! The vehicle layer's hot paths: one RK4 step of the 3-DOF REMUS 100 model, three of them one
//! after the other and together (`Vehicle::step_all`), one step of the kinematic model, one
//! autopilot update.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use shoal_geom::{DVec2, Pose};
use shoal_vehicle::{
    ActuatorCommand, Autopilot, AutopilotGains, Fossen3Dof, Fossen3DofParams, Kinematic, TimeStep,
    Vehicle, VehicleState,
};

fn vehicle(c: &mut Criterion) {
    let params = Fossen3DofParams::remus100();
    // dt equal to the preset's largest sub-step: exactly one RK4 step per call.
    let dt = TimeStep::new(params.max_substep).expect("valid step");
    let cmd = ActuatorCommand::new(0.6, 10f64.to_radians());
    let current = DVec2::new(0.1, 0.2);
    let start = VehicleState::cruising(Pose::default(), 1.5);

    let mut auv = Fossen3Dof::new(params, start).expect("valid preset");
    c.bench_function("vehicle/fossen3dof_rk4_step", |b| {
        b.iter(|| {
            auv.step(black_box(&cmd), black_box(current), dt);
            black_box(auv.state().nu.u)
        })
    });

    // Three vehicles, as in the formation scenarios, each under its own rudder command.
    let mut fleet: Vec<Fossen3Dof> = (0..3)
        .map(|i| {
            let pose = Pose::new(DVec2::new(0.0, 20.0 * i as f64), 0.2 * i as f64);
            Fossen3Dof::new(params, VehicleState::cruising(pose, 1.5)).expect("valid preset")
        })
        .collect();
    let cmds: Vec<ActuatorCommand> = (0..3)
        .map(|i| ActuatorCommand::new(0.6, (5.0 * i as f64 - 5.0).to_radians()))
        .collect();
    c.bench_function("vehicle/fossen3dof_three_in_turn", |b| {
        b.iter(|| {
            for (auv, cmd) in fleet.iter_mut().zip(&cmds) {
                auv.step(black_box(cmd), black_box(current), dt);
            }
            black_box(fleet[2].state().nu.u)
        })
    });
    c.bench_function("vehicle/fossen3dof_three_together", |b| {
        b.iter(|| {
            Vehicle::step_all(&mut fleet, black_box(&cmds), black_box(current), dt);
            black_box(fleet[2].state().nu.u)
        })
    });

    let mut kinematic = Kinematic::remus100_like(start).expect("valid preset");
    c.bench_function("vehicle/kinematic_step", |b| {
        b.iter(|| {
            kinematic.step(black_box(&cmd), black_box(current), dt);
            black_box(kinematic.state().nu.u)
        })
    });

    let mut autopilot = Autopilot::new(AutopilotGains::remus100()).expect("valid gains");
    let state = VehicleState::cruising(Pose::new(DVec2::ZERO, 0.3), 1.4);
    c.bench_function("vehicle/autopilot_update", |b| {
        b.iter(|| {
            black_box(autopilot.update(black_box(1.5), black_box(1.2), black_box(&state), dt))
        })
    });
}

criterion_group!(benches, vehicle);
criterion_main!(benches);
