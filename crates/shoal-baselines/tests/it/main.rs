//! Integration tests of shoal-baselines: the baselines driven by the test doubles of
//! shoal-behavior, without a simulator.

mod apf;
mod config;
mod formation;
mod group;
mod robust;
mod rrt;
mod split;

use shoal_behavior::{Decision, Message, Observation, Pilot};
use shoal_geom::{Hull, Pose, Scan, heading_vector};

/// One observation.
pub(crate) fn observe<'a>(
    time_s: f64,
    pose: Pose,
    speed: f64,
    scan: &'a Scan,
    hulls: &'a [Hull],
    inbox: &'a [Message],
) -> Observation<'a> {
    Observation {
        time_s,
        pose,
        speed,
        course: pose.heading,
        current: shoal_geom::DVec2::ZERO,
        scan,
        hulls,
        inbox,
    }
}

/// A pilot driven by an ideal kinematic vehicle (heading and speed follow the command at once)
/// through a scripted world, one decision every `dt` seconds.
pub(crate) struct Drive {
    pub(crate) pose: Pose,
    pub(crate) speed: f64,
    pub(crate) time_s: f64,
    pub(crate) dt: f64,
}

impl Drive {
    pub(crate) fn new(pose: Pose) -> Self {
        Self {
            pose,
            speed: 0.0,
            time_s: 0.0,
            dt: 0.5,
        }
    }

    /// One decision and one step of motion; the decision is returned.
    pub(crate) fn step(
        &mut self,
        pilot: &mut impl Pilot,
        scan: &mut shoal_behavior::testing::ScriptedScan,
        inbox: &[Message],
    ) -> Decision {
        let (ping, hulls) = scan.ping(self.time_s, &self.pose, &[]);
        let mut outbox = Vec::new();
        let decision = pilot.decide(
            &observe(self.time_s, self.pose, self.speed, &ping, &hulls, inbox),
            &mut outbox,
        );
        let c = decision.command;
        assert!(c.speed.is_finite() && c.speed >= 0.0 && c.heading.is_finite());
        self.pose = Pose::new(
            self.pose.position + heading_vector(c.heading) * c.speed * self.dt,
            c.heading,
        );
        self.speed = c.speed;
        self.time_s += self.dt;
        decision
    }
}
