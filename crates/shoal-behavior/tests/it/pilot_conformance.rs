//! The pilot conformance kit on the proposed method's leader and follower.

use shoal_behavior::conformance::check;
use shoal_behavior::formation::Formation;
use shoal_behavior::{FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup, Pilot};
use shoal_geom::DVec2;

use crate::params;

#[test]
fn the_proposed_leader_keeps_the_rules() {
    let make = || -> Box<dyn Pilot> {
        let setup = LeaderSetup {
            id: 0,
            goal: DVec2::new(400.0, 0.0),
            original: Formation::paper_triangle(),
            narrow: Formation::paper_inline(),
        };
        Box::new(LeaderPilot::new(setup, params()).unwrap())
    };
    let result = check(make, params().obstacle_safety);
    assert!(result.is_ok(), "{}", result.unwrap_err());
}

#[test]
fn the_proposed_follower_keeps_the_rules() {
    let make = || -> Box<dyn Pilot> {
        let setup = FollowerSetup {
            id: 1,
            leader: 0,
            slot: 0,
        };
        Box::new(FollowerPilot::new(setup, params()).unwrap())
    };
    let result = check(make, params().obstacle_safety);
    assert!(result.is_ok(), "{}", result.unwrap_err());
}
