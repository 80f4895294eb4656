//! Integration tests of shoal-behavior.
//!
//! Scenario-style tests of the paper's leader (§2.3) and follower (§2.4) behaviours, driven
//! without a simulator: a [`ScriptedScan`] pings a handful of obstacles, a [`ScriptedLeader`] (or
//! a hand-written broadcast) stands in for the leader, and multi-step scenarios move the vehicles
//! with the tiny kinematic model in [`step`].

mod config;
mod faults;
mod follower;
mod leader;
mod pilot_conformance;
mod planner_seam;
mod properties;

use shoal_behavior::formation::Formation;
use shoal_behavior::testing::ScriptedScan;
use shoal_behavior::{
    BehaviorParams, Command, Decision, FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup,
    MemberState, Message, MessageBody, Observation, Pilot,
};
use shoal_geom::{DVec2, Pose, Scan, angle_diff, heading_vector, wrap_angle};

/// Sectors of the test sonar: the planner's default N.
pub(crate) const SECTORS: usize = 64;
/// Range of the test sonar, m (the simulated sonar's default D1).
pub(crate) const SONAR_RANGE: f64 = 60.0;
/// Decision period of the multi-step scenarios, s.
pub(crate) const DT: f64 = 0.5;
/// Turn-rate limit of the kinematic model, rad/s (about 17 deg/s).
pub(crate) const TURN_RATE: f64 = 0.3;

/// The default parameters (the planner's N must match [`SECTORS`]).
pub(crate) fn params() -> BehaviorParams {
    let params = BehaviorParams::default();
    assert_eq!(params.planner.sectors, SECTORS);
    params
}

/// The triangle of the narrow-waterway experiment: l = 25 m, phi = ±143 deg.
pub(crate) fn triangle() -> Formation {
    Formation::triangle(25.0, 143f64.to_radians()).expect("valid triangle")
}

/// A leader with the default parameters flying `triangle()`, switching to the paper's inline.
pub(crate) fn leader_to(goal: DVec2) -> LeaderPilot {
    LeaderPilot::new(
        LeaderSetup {
            id: 0,
            goal,
            original: triangle(),
            narrow: Formation::paper_inline(),
        },
        params(),
    )
    .expect("valid leader")
}

/// Follower 1 (slot 0) of leader 0 with the default parameters.
pub(crate) fn follower() -> FollowerPilot {
    follower_in_slot(1, 0)
}

/// Follower `id` in slot `slot` of leader 0 with the default parameters.
pub(crate) fn follower_in_slot(id: usize, slot: usize) -> FollowerPilot {
    FollowerPilot::new(
        FollowerSetup {
            id,
            leader: 0,
            slot,
        },
        params(),
    )
    .expect("valid follower")
}

/// A state report from vehicle `from`.
pub(crate) fn member(from: usize, t: f64, pose: Pose, speed: f64) -> Message {
    Message {
        from,
        sent_at_s: t,
        body: MessageBody::Member(MemberState { pose, speed }),
    }
}

/// One decision tick's inputs and outputs.
pub(crate) struct Tick {
    pub(crate) decision: Decision,
    pub(crate) outbox: Vec<Message>,
    pub(crate) scan: Scan,
}

/// Pings `sonar` from `pose` (the `others` as vehicle hulls) and asks `pilot` to decide.
pub(crate) fn tick(
    pilot: &mut impl Pilot,
    sonar: &mut ScriptedScan,
    t: f64,
    pose: Pose,
    speed: f64,
    others: &[Pose],
    inbox: &[Message],
) -> Tick {
    let (scan, hulls) = sonar.ping(t, &pose, others);
    let observation = Observation {
        time_s: t,
        pose,
        speed,
        course: pose.heading,
        current: DVec2::ZERO,
        scan: &scan,
        hulls: &hulls,
        inbox,
    };
    let mut outbox = Vec::new();
    let decision = pilot.decide(&observation, &mut outbox);
    Tick {
        decision,
        outbox,
        scan,
    }
}

/// The kinematic model: turn toward the commanded heading at no more than [`TURN_RATE`], then
/// move `speed * dt` along the new heading.
pub(crate) fn step(pose: &Pose, command: &Command, dt: f64) -> Pose {
    let max_turn = TURN_RATE * dt;
    let turn = angle_diff(command.heading, pose.heading).clamp(-max_turn, max_turn);
    let heading = wrap_angle(pose.heading + turn);
    Pose::new(
        pose.position + heading_vector(heading) * command.speed * dt,
        heading,
    )
}

/// Checks the invariants every command must keep (finite, speed in [0, max], heading wrapped).
pub(crate) fn assert_sane(command: &Command, params: &BehaviorParams) {
    assert!(
        command.speed.is_finite() && command.heading.is_finite(),
        "{command:?}"
    );
    assert!(
        (0.0..=params.max_speed).contains(&command.speed),
        "speed out of range: {command:?}"
    );
    assert!(
        command.heading > -std::f64::consts::PI && command.heading <= std::f64::consts::PI,
        "heading not in (-pi, pi]: {command:?}"
    );
}

/// The body-frame bearing of the first sector heading to port of dead ahead, rad: the test
/// sonar (an odd number of beams per sector) has a beam along it.
pub(crate) fn first_port_sector_bearing() -> f64 {
    let layout = shoal_geom::SectorLayout::new(130f64.to_radians(), SECTORS).expect("layout");
    layout.sector_bearing(SECTORS / 2 - 1)
}

/// Whether the ray from `origin` along `heading` passes within `radius` of `center` (ahead of
/// the origin).
pub(crate) fn ray_hits_disc(origin: DVec2, heading: f64, center: DVec2, radius: f64) -> bool {
    let dir = heading_vector(heading);
    let offset = center - origin;
    let along = offset.dot(dir);
    let across = offset.perp_dot(dir).abs();
    if along < 0.0 {
        return offset.length() <= radius;
    }
    across <= radius
}
