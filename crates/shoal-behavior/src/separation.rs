//! Keeping vehicles apart (the paper's concern with "inter-AUV collisions"): a command that would
//! close on a known vehicle inside the guard distance loses its closing component, and inside
//! d_min it is pushed away.

use shoal_geom::{DVec2, heading_of, heading_vector};

use crate::Command;

/// The guard distance as a multiple of d_min: inside it, closing on a vehicle is not allowed.
pub const GUARD_FACTOR: f64 = 1.5;

/// Adjusts `command` so the vehicle at `position` does not close on any of the `others` within
/// `GUARD_FACTOR * spacing`, and moves away from any within `spacing` (at up to `max_speed`).
/// Far from everyone it returns the command unchanged.
pub fn keep_apart(
    position: DVec2,
    command: Command,
    others: &[DVec2],
    spacing: f64,
    max_speed: f64,
) -> Command {
    let guard = GUARD_FACTOR * spacing;
    let mut velocity = heading_vector(command.heading) * command.speed;
    let mut changed = false;
    for &other in others {
        let offset = position - other;
        let distance = offset.length();
        if distance >= guard || distance == 0.0 {
            continue;
        }
        let away = offset / distance;
        let closing = -velocity.dot(away);
        if closing > 0.0 {
            velocity += away * closing;
            changed = true;
        }
        if distance < spacing {
            velocity += away * (max_speed * (spacing - distance) / spacing);
            changed = true;
        }
    }
    if !changed {
        return command;
    }
    let speed = velocity.length().min(max_speed);
    let heading = if speed > 1e-6 {
        heading_of(velocity)
    } else {
        command.heading
    };
    Command { speed, heading }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn far_away_changes_nothing() {
        let c = Command {
            speed: 1.5,
            heading: 0.3,
        };
        assert_eq!(
            keep_apart(DVec2::ZERO, c, &[DVec2::new(100.0, 0.0)], 10.0, 2.5),
            c
        );
    }

    #[test]
    fn no_closing_inside_the_guard() {
        // Heading straight at a vehicle 12 m ahead (guard 15 m): the closing speed is removed.
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 1.5,
                heading: 0.0,
            },
            &[DVec2::new(12.0, 0.0)],
            10.0,
            2.5,
        );
        assert!(c.speed < 1e-9);
        // Obliquely: keeps the sideways part only.
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 2.0,
                heading: 0.5,
            },
            &[DVec2::new(12.0, 0.0)],
            10.0,
            2.5,
        );
        assert!((heading_vector(c.heading) * c.speed).x.abs() < 1e-9);
        assert!(c.speed > 0.0);
    }

    #[test]
    fn inside_d_min_moves_away() {
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 1.0,
                heading: 0.0,
            },
            &[DVec2::new(5.0, 0.0)],
            10.0,
            2.5,
        );
        assert!((heading_vector(c.heading) * c.speed).x < 0.0);
    }
}
