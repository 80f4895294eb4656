//! Scheduled faults, validated: what goes wrong in a run and when (`faults:` in the file). The
//! simulator applies them; pilots learn of them only as a vehicle would (silence on the link, a
//! blind sonar, a vehicle that no longer answers its rudder).

use shoal_geom::deg;

use super::raw::{RawFault, RawLoss};
use super::{Checker, ScenarioError, compact};

/// The most faults a scenario schedules.
pub const MAX_FAULTS: usize = 10_000;

/// The largest stuck rudder angle accepted, degrees: beyond a right angle a rudder is no rudder
/// (each model limits the angle further to its own maximum).
pub const MAX_RUDDER_DEG: f64 = 90.0;

/// What becomes of a lost vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Loss {
    /// It stops where it is and stays in the water, seen and touchable.
    Stops,
    /// It leaves the water: nobody senses or touches it again.
    Disappears,
}

/// One scheduled fault.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Fault {
    /// The vehicle decides, sends and drives no more from `at_s`.
    VehicleLost {
        /// Which vehicle, by id.
        vehicle: usize,
        /// When, s.
        at_s: f64,
        /// What becomes of it.
        how: Loss,
    },
    /// The rudder stays at `angle` (rad) from `at_s`.
    RudderStuck {
        /// Which vehicle, by id.
        vehicle: usize,
        /// When, s.
        at_s: f64,
        /// The angle, rad (positive turns the bow to port).
        angle: f64,
    },
    /// The propeller stops at `at_s`.
    ThrustLost {
        /// Which vehicle, by id.
        vehicle: usize,
        /// When, s.
        at_s: f64,
    },
    /// The sonar returns nothing in `[from_s, to_s)`.
    SonarBlackout {
        /// Which vehicle, by id; `None`: all.
        vehicle: Option<usize>,
        /// Start, s.
        from_s: f64,
        /// End, s.
        to_s: f64,
    },
    /// Nothing the vehicle sends or is sent arrives in `[from_s, to_s)`.
    CommsBlackout {
        /// Which vehicle, by id; `None`: all.
        vehicle: Option<usize>,
        /// Start, s.
        from_s: f64,
        /// End, s.
        to_s: f64,
    },
}

impl Fault {
    /// A short name for tables and JSON.
    pub fn name(&self) -> &'static str {
        match self {
            Self::VehicleLost { .. } => "vehicle_lost",
            Self::RudderStuck { .. } => "rudder_stuck",
            Self::ThrustLost { .. } => "thrust_lost",
            Self::SonarBlackout { .. } => "sonar_blackout",
            Self::CommsBlackout { .. } => "comms_blackout",
        }
    }

    /// The vehicle it strikes (`None`: every vehicle).
    pub fn vehicle(&self) -> Option<usize> {
        match *self {
            Self::VehicleLost { vehicle, .. }
            | Self::RudderStuck { vehicle, .. }
            | Self::ThrustLost { vehicle, .. } => Some(vehicle),
            Self::SonarBlackout { vehicle, .. } | Self::CommsBlackout { vehicle, .. } => vehicle,
        }
    }

    /// When it strikes, s.
    pub fn start_s(&self) -> f64 {
        match *self {
            Self::VehicleLost { at_s, .. }
            | Self::RudderStuck { at_s, .. }
            | Self::ThrustLost { at_s, .. } => at_s,
            Self::SonarBlackout { from_s, .. } | Self::CommsBlackout { from_s, .. } => from_s,
        }
    }

    /// When it ends, s (`None`: it lasts to the end of the run).
    pub fn end_s(&self) -> Option<f64> {
        match *self {
            Self::SonarBlackout { to_s, .. } | Self::CommsBlackout { to_s, .. } => Some(to_s),
            _ => None,
        }
    }

    /// Whether it strikes `vehicle` at time `t`, s.
    pub fn strikes(&self, vehicle: usize, t: f64) -> bool {
        self.vehicle().is_none_or(|v| v == vehicle)
            && t >= self.start_s()
            && self.end_s().is_none_or(|end| t < end)
    }
}

/// The faults of a file, validated against its `vehicles` vehicles and its `duration_s`: a
/// fault that would strike after the run has ended, or a vehicle lost twice, is a mistake in
/// the file, not a fault.
pub(super) fn validate(
    c: &Checker<'_>,
    raw: &[RawFault],
    vehicles: usize,
    duration_s: f64,
) -> Result<Vec<Fault>, ScenarioError> {
    if raw.len() > MAX_FAULTS {
        return Err(c.invalid(
            "faults",
            format!("{} faults", raw.len()),
            format!("at most {MAX_FAULTS} faults"),
        ));
    }
    let mut faults = Vec::with_capacity(raw.len());
    // Which fault, by index, loses each vehicle.
    let mut lost_by: Vec<Option<usize>> = vec![None; vehicles];
    for (i, fault) in raw.iter().enumerate() {
        let field = |name: &str| format!("faults[{i}].{name}");
        let vehicle = |v: usize| {
            if v < vehicles {
                Ok(v)
            } else {
                Err(c.invalid(
                    field("vehicle"),
                    v,
                    if vehicles == 1 {
                        "must be 0, the id of the scenario's one vehicle".to_string()
                    } else {
                        format!(
                            "must be a vehicle's id: 0 (the leader) to {} (the followers in the \
                             order listed)",
                            vehicles - 1
                        )
                    },
                ))
            }
        };
        // A time the fault starts at: within the run.
        let time = |name: &str, t: f64| {
            let t = c.non_negative(&field(name), t)?;
            if t < duration_s {
                Ok(t)
            } else {
                Err(c.invalid(
                    field(name),
                    compact(t),
                    format!(
                        "must be before the run ends (duration_s = {}): the fault would never \
                         happen",
                        compact(duration_s)
                    ),
                ))
            }
        };
        // A blackout's vehicle (or all) and its window.
        let blackout = |v: Option<usize>, from_s: f64, to_s: f64| {
            let v = v.map(vehicle).transpose()?;
            let from_s = time("from_s", from_s)?;
            let to_s = c.non_negative(&field("to_s"), to_s)?;
            if to_s > from_s {
                Ok((v, from_s, to_s))
            } else {
                Err(c.invalid(
                    field("to_s"),
                    compact(to_s),
                    format!("must be later than from_s ({})", compact(from_s)),
                ))
            }
        };
        faults.push(match *fault {
            RawFault::VehicleLost {
                vehicle: v,
                at_s,
                how,
            } => {
                let vehicle = vehicle(v)?;
                if let Some(first) = lost_by[vehicle].replace(i) {
                    return Err(c.invalid(
                        field("vehicle"),
                        vehicle,
                        format!("is lost already, by faults[{first}]: a vehicle is lost once"),
                    ));
                }
                Fault::VehicleLost {
                    vehicle,
                    at_s: time("at_s", at_s)?,
                    how: match how {
                        RawLoss::Stops => Loss::Stops,
                        RawLoss::Disappears => Loss::Disappears,
                    },
                }
            }
            RawFault::RudderStuck {
                vehicle: v,
                at_s,
                angle_deg,
            } => {
                if !angle_deg.is_finite() || angle_deg.abs() > MAX_RUDDER_DEG {
                    return Err(c.invalid(
                        field("angle_deg"),
                        compact(angle_deg),
                        format!("must be within ±{MAX_RUDDER_DEG} degrees"),
                    ));
                }
                Fault::RudderStuck {
                    vehicle: vehicle(v)?,
                    at_s: time("at_s", at_s)?,
                    angle: deg(angle_deg),
                }
            }
            RawFault::ThrustLost { vehicle: v, at_s } => Fault::ThrustLost {
                vehicle: vehicle(v)?,
                at_s: time("at_s", at_s)?,
            },
            RawFault::SonarBlackout {
                vehicle: v,
                from_s,
                to_s,
            } => {
                let (vehicle, from_s, to_s) = blackout(v, from_s, to_s)?;
                Fault::SonarBlackout {
                    vehicle,
                    from_s,
                    to_s,
                }
            }
            RawFault::CommsBlackout {
                vehicle: v,
                from_s,
                to_s,
            } => {
                let (vehicle, from_s, to_s) = blackout(v, from_s, to_s)?;
                Fault::CommsBlackout {
                    vehicle,
                    from_s,
                    to_s,
                }
            }
        });
    }
    Ok(faults)
}
