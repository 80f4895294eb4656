//! Invalid parameters are rejected with an error naming the field.

use shoal_geom::Pose;
use shoal_vehicle::{
    Autopilot, AutopilotGains, Current, Fossen3Dof, Fossen3DofParams, GaussMarkov, Kinematic,
    KinematicParams, ParamError, TimeStep, VehicleState,
};

fn field(err: ParamError) -> &'static str {
    match err {
        ParamError::NonFinite { field, .. }
        | ParamError::NotPositive { field, .. }
        | ParamError::Negative { field, .. }
        | ParamError::OutOfRange { field, .. } => field,
    }
}

fn rejects(params: Fossen3DofParams) -> &'static str {
    field(Fossen3Dof::new(params, VehicleState::default()).expect_err("must be rejected"))
}

#[test]
fn fossen_params_reject_non_physical_values_naming_the_field() {
    let base = Fossen3DofParams::remus100();
    assert_eq!(rejects(Fossen3DofParams { mass: 0.0, ..base }), "mass");
    assert_eq!(
        rejects(Fossen3DofParams {
            mass: -31.0,
            ..base
        }),
        "mass"
    );
    assert_eq!(
        rejects(Fossen3DofParams {
            linear_damping_yaw: -1.0,
            ..base
        }),
        "linear_damping_yaw"
    );
    assert_eq!(
        rejects(Fossen3DofParams {
            drag_coefficient: f64::NAN,
            ..base
        }),
        "drag_coefficient"
    );
    assert_eq!(
        rejects(Fossen3DofParams {
            inertia_z: f64::INFINITY,
            ..base
        }),
        "inertia_z"
    );
    assert_eq!(
        rejects(Fossen3DofParams {
            max_substep: 0.0,
            ..base
        }),
        "max_substep"
    );
    assert_eq!(
        rejects(Fossen3DofParams {
            wake_fraction: 1.0,
            ..base
        }),
        "wake_fraction"
    );
    let mut act = base.actuators;
    act.rudder_max = 2.0;
    assert_eq!(
        rejects(Fossen3DofParams {
            actuators: act,
            ..base
        }),
        "rudder_max"
    );
    act = base.actuators;
    act.propeller_time_constant = -1.0;
    assert_eq!(
        rejects(Fossen3DofParams {
            actuators: act,
            ..base
        }),
        "propeller_time_constant"
    );
}

#[test]
fn error_message_names_field_value_and_reason() {
    let err = Fossen3Dof::new(
        Fossen3DofParams {
            mass: -2.0,
            ..Fossen3DofParams::remus100()
        },
        VehicleState::default(),
    )
    .unwrap_err();
    assert_eq!(err.to_string(), "mass = -2: must be > 0");
}

#[test]
fn kinematic_params_and_initial_state_are_checked() {
    let base = KinematicParams::remus100_like();
    let err = Kinematic::new(
        KinematicParams {
            max_speed: -1.0,
            ..base
        },
        VehicleState::default(),
    );
    assert_eq!(field(err.unwrap_err()), "max_speed");
    let mut bad = VehicleState::at_rest(Pose::default());
    bad.nu.r = f64::NAN;
    assert_eq!(field(Kinematic::new(base, bad).unwrap_err()), "state.nu.r");
}

#[test]
fn time_step_must_be_positive_and_finite() {
    assert_eq!(field(TimeStep::new(0.0).unwrap_err()), "dt");
    assert_eq!(field(TimeStep::new(-0.1).unwrap_err()), "dt");
    assert_eq!(field(TimeStep::new(f64::NAN).unwrap_err()), "dt");
    assert_eq!(field(TimeStep::new(f64::INFINITY).unwrap_err()), "dt");
    assert_eq!(TimeStep::new(0.1).unwrap().seconds(), 0.1);
}

#[test]
fn autopilot_gains_are_checked() {
    let mut g = AutopilotGains::remus100();
    g.heading.kp = -1.0;
    assert_eq!(field(Autopilot::new(g).unwrap_err()), "kp");
    let mut g = AutopilotGains::remus100();
    g.speed.output_max = g.speed.output_min;
    assert_eq!(field(Autopilot::new(g).unwrap_err()), "output_max");
}

#[test]
fn current_parameters_are_checked() {
    assert_eq!(field(Current::constant(-0.1, 0.0).unwrap_err()), "speed");
    assert_eq!(
        field(Current::constant(0.1, f64::NAN).unwrap_err()),
        "direction"
    );
    let gm = GaussMarkov {
        speed_mu: 0.0,
        speed_sigma: 0.01,
        speed_min: 0.0,
        speed_max: 1.0,
        direction_mu: 0.01,
        direction_sigma: 0.01,
        direction_max_deviation: 0.5,
    };
    assert_eq!(
        field(Current::gauss_markov(0.3, 0.0, gm).unwrap_err()),
        "speed_mu"
    );
    let gm = GaussMarkov {
        speed_mu: 0.01,
        ..gm
    };
    assert_eq!(
        field(Current::gauss_markov(1.5, 0.0, gm).unwrap_err()),
        "speed"
    );
}
