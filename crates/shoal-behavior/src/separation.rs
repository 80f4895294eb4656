//! Keeping vehicles apart (the paper's concern with "inter-AUV collisions"). Inside the guard
//! distance a vehicle may close on another only slowly, and not at all at d_min: the speed is
//! capped, the heading kept, so separation never fights the obstacle avoidance for the helm.
//! Only inside d_min is the vehicle pushed away, which turns it.

use shoal_geom::{DVec2, heading_of, heading_vector, wrap_angle};

use crate::Command;

/// The guard distance as a multiple of d_min: inside it, closing speed is limited.
pub const GUARD_FACTOR: f64 = 1.5;

/// Adjusts `command` for the vehicle at `position` given the `others`' positions: within
/// `GUARD_FACTOR * spacing` of one, the speed toward it is capped at a closing speed that falls
/// linearly from `max_speed` at the guard distance to 0 at `spacing`; within `spacing`, the
/// vehicle is pushed straight away at up to `max_speed`. Far from everyone the command is
/// returned unchanged.
pub fn keep_apart(
    position: DVec2,
    command: Command,
    others: &[DVec2],
    spacing: f64,
    max_speed: f64,
) -> Command {
    let guard = GUARD_FACTOR * spacing;
    // The speed allowed along `heading`: closing on anyone inside the guard is capped.
    let capped = |heading: f64| {
        let dir = heading_vector(heading);
        let mut speed = command.speed;
        for &other in others {
            let offset = position - other;
            let distance = offset.length();
            if distance >= guard || distance == 0.0 {
                continue;
            }
            let closing_per_speed = -dir.dot(offset / distance);
            if closing_per_speed > 0.0 {
                let allowed = (max_speed * (distance - spacing) / (guard - spacing)).max(0.0);
                speed = speed.min(allowed / closing_per_speed);
            }
        }
        speed
    };
    let mut heading = command.heading;
    let mut speed = capped(heading);
    // Nearly stopped by a vehicle ahead: give way to starboard, as the rules of the road have
    // it. Both vehicles of a head-on meeting turn the same way, so they pass instead of waiting
    // for each other forever.
    if speed < 0.5 * command.speed {
        let starboard = wrap_angle(heading - GIVE_WAY_TURN);
        let speed_starboard = capped(starboard);
        if speed_starboard > speed {
            heading = starboard;
            speed = speed_starboard;
        }
    }
    let mut push = DVec2::ZERO;
    for &other in others {
        let offset = position - other;
        let distance = offset.length();
        if distance < spacing && distance > 0.0 {
            push += offset / distance * (max_speed * (spacing - distance) / spacing);
        }
    }
    if push == DVec2::ZERO {
        return Command { speed, heading };
    }
    let velocity = heading_vector(heading) * speed + push;
    let speed = velocity.length().min(max_speed);
    let heading = if speed > 1e-6 {
        heading_of(velocity)
    } else {
        heading
    };
    Command { speed, heading }
}

/// How far a vehicle turns to starboard to give way, rad (30 deg).
pub const GIVE_WAY_TURN: f64 = std::f64::consts::FRAC_PI_6;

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
    fn closing_is_slowed_inside_the_guard_and_stopped_at_d_min() {
        // Straight at a vehicle 12.5 m ahead (guard 15, d_min 10): half of max speed allowed.
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 2.5,
                heading: 0.0,
            },
            &[DVec2::new(12.5, 0.0)],
            10.0,
            2.5,
        );
        assert!((c.speed - 1.25).abs() < 1e-9);
        assert_eq!(c.heading, 0.0);
        // At d_min, no closing at all.
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 2.0,
                heading: 0.0,
            },
            &[DVec2::new(10.0, 0.0)],
            10.0,
            2.5,
        );
        assert!(c.speed < 1e-9);
        // Moving away is never slowed.
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 2.0,
                heading: 3.1,
            },
            &[DVec2::new(11.0, 0.0)],
            10.0,
            2.5,
        );
        assert_eq!(c.speed, 2.0);
    }

    #[test]
    fn head_on_gives_way_to_starboard() {
        let c = keep_apart(
            DVec2::ZERO,
            Command {
                speed: 1.5,
                heading: 0.0,
            },
            &[DVec2::new(10.5, 0.0)],
            10.0,
            2.5,
        );
        assert!((c.heading + GIVE_WAY_TURN).abs() < 1e-12);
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
