//! Steady turning circle of the REMUS 100 preset.
//!
//! ```text
//! cargo run -p shoal-vehicle --example turning_circle -- --rudder-deg 15 --speed 1.5
//! ```
//!
//! The vehicle cruises straight at `--speed` m/s (the throttle that gives that speed in still
//! water, held constant), then the rudder is put over to `--rudder-deg` degrees (positive: to
//! port). The last line printed is the steady turning diameter in metres.
#![expect(clippy::print_stdout, reason = "an example reports on stdout")]

use std::process::ExitCode;

use shoal_geom::{DVec2, Pose};
use shoal_vehicle::maneuver::turning_circle;
use shoal_vehicle::{
    ActuatorCommand, ActuatorState, Fossen3Dof, Fossen3DofParams, TimeStep, Vehicle, VehicleState,
};

const USAGE: &str = "usage: turning_circle --rudder-deg D --speed U   (D in degrees, U in m/s)";

fn parse_args() -> Result<(f64, f64), String> {
    let mut rudder_deg = None;
    let mut speed = None;
    let mut args = std::env::args().skip(1);
    while let Some(flag) = args.next() {
        let slot = match flag.as_str() {
            "--rudder-deg" => &mut rudder_deg,
            "--speed" => &mut speed,
            "-h" | "--help" => return Err(USAGE.to_owned()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        };
        let value = args
            .next()
            .ok_or_else(|| format!("{flag} needs a value\n{USAGE}"))?;
        let parsed: f64 = value
            .parse()
            .map_err(|_| format!("{flag}: {value:?} is not a number\n{USAGE}"))?;
        if !parsed.is_finite() {
            return Err(format!("{flag}: {value:?} is not finite"));
        }
        *slot = Some(parsed);
    }
    Ok((
        rudder_deg.ok_or_else(|| format!("missing --rudder-deg\n{USAGE}"))?,
        speed.ok_or_else(|| format!("missing --speed\n{USAGE}"))?,
    ))
}

fn run() -> Result<f64, String> {
    let (rudder_deg, speed) = parse_args()?;
    let params = Fossen3DofParams::remus100();
    let max_deg = params.actuators.rudder_max.to_degrees();
    if rudder_deg == 0.0 || rudder_deg.abs() > max_deg + 1e-9 {
        return Err(format!(
            "--rudder-deg must be non-zero and within +-{max_deg:.1} deg"
        ));
    }
    let throttle = params
        .throttle_for_speed(speed)
        .filter(|_| speed > 0.0)
        .ok_or_else(|| {
            format!("--speed {speed}: must be > 0 and reachable (at most about 2.5 m/s)")
        })?;
    let dt = TimeStep::new(0.05).map_err(|e| e.to_string())?;
    let mut auv = Fossen3Dof::new(params, VehicleState::cruising(Pose::default(), speed))
        .map_err(|e| e.to_string())?;
    auv.set_actuators(ActuatorState {
        throttle,
        rudder: 0.0,
    });
    let straight = ActuatorCommand::new(throttle, 0.0);
    for _ in 0..600 {
        auv.step(&straight, DVec2::ZERO, dt);
    }
    println!(
        "approach: throttle {throttle:.4}, speed {:.3} m/s",
        auv.state().nu.u
    );
    let turn = ActuatorCommand::new(throttle, rudder_deg.to_radians());
    let circle = turning_circle(&mut auv, &turn, dt, 3600.0)
        .ok_or("the vehicle did not complete two turns within an hour")?;
    println!(
        "steady turn: speed {:.3} m/s, yaw rate {:.2} deg/s, measured after {:.0} s",
        circle.speed,
        circle.yaw_rate.to_degrees(),
        circle.duration
    );
    Ok(circle.diameter)
}

fn main() -> ExitCode {
    match run() {
        Ok(diameter) => {
            println!("steady turning diameter (m): {diameter:.2}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
