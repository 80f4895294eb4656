//! Checks that any [`Pilot`] can run from its own tests with one call, so that a pilot written
//! elsewhere keeps the rules every algorithm in shoal must:
//!
//! ```
//! use shoal_behavior::conformance::check;
//! use shoal_behavior::formation::Formation;
//! use shoal_behavior::{BehaviorParams, LeaderPilot, LeaderSetup, Pilot};
//! use shoal_geom::DVec2;
//!
//! let make = || -> Box<dyn Pilot> {
//!     let setup = LeaderSetup {
//!         id: 0,
//!         goal: DVec2::new(400.0, 0.0),
//!         original: Formation::paper_triangle(),
//!         narrow: Formation::paper_inline(),
//!     };
//!     Box::new(LeaderPilot::new(setup, BehaviorParams::default()).unwrap())
//! };
//! check(make, 10.0).unwrap();
//! ```
//!
//! A pilot is flown for a minute of decisions (a simple unicycle moves it as commanded) through
//! each of a few dozen fields of cylinders drawn from a fixed seed, with its sonar pings and
//! perceived hulls (as [`crate::testing::ScriptedScan`] makes them), a leader's broadcasts and
//! other vehicles' reports in its inbox (some of them garbage: non-finite poses, unknown ids).
//! The rules:
//! - **no panic** on any of it;
//! - **sane command**: speed finite and at least 0, heading finite and in (-π, π];
//! - **safety**: while it commands way on (speed above 0), the line along its commanded heading
//!   meets no hull it perceives nearer than `safety` metres, unless every heading does (it is
//!   boxed in, and no command keeps the rule).

use std::f64::consts::{PI, TAU};
use std::fmt;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Arc;

use shoal_formation::Formation;
use shoal_geom::seeded::SplitMix64;
use shoal_geom::{DVec2, Obstacle, Pose, heading_vector, range_along, wrap_angle};

use crate::message::{LeaderBroadcast, MemberState, Message, MessageBody};
use crate::testing::ScriptedScan;
use crate::{Observation, Pilot};

/// Fields flown through.
const FIELDS: usize = 40;
/// Decisions per field (0.5 s apart).
const DECISIONS: usize = 120;
/// Decision period, s.
const DT: f64 = 0.5;
/// The sonar's range, m, and sectors.
const RANGE: f64 = 60.0;
const SECTORS: usize = 64;

/// A rule a pilot broke, and where.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Which rule (see the module's description).
    pub rule: &'static str,
    /// What happened, with the field, the decision and the pose.
    pub detail: String,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "rule `{}`: {}", self.rule, self.detail)
    }
}

impl std::error::Error for Violation {}

/// Flies pilots `make` builds (one per field, the leader's id 0 or a follower of leader 0)
/// through the drawn fields and checks every decision against the rules, `safety` the distance
/// in metres the pilot must keep its heading clear of a perceived hull.
pub fn check(mut make: impl FnMut() -> Box<dyn Pilot>, safety: f64) -> Result<(), Violation> {
    let mut rng = SplitMix64::new(0x9170_7001);
    for field in 0..FIELDS {
        let obstacles = field_of(&mut rng, field);
        let mut scan = ScriptedScan::new(obstacles, RANGE, SECTORS);
        let mut pilot = make();
        let mut pose = Pose::new(DVec2::ZERO, PI * (0.5 * rng.unit() - 0.25));
        let mut speed = 1.5 * rng.unit();
        let leader_start = DVec2::new(30.0, 20.0 * (rng.unit() - 0.5));
        let mut outbox = Vec::new();
        for k in 0..DECISIONS {
            let t = k as f64 * DT;
            let leader = Pose::new(leader_start + DVec2::new(1.5 * t, 0.0), 0.0);
            let (ping, hulls) = scan.ping(t, &pose, &[leader]);
            let inbox = inbox(&mut rng, t, leader);
            let observation = Observation {
                time_s: t,
                pose,
                speed,
                course: pose.heading,
                current: DVec2::ZERO,
                scan: &ping,
                hulls: &hulls,
                inbox: &inbox,
            };
            outbox.clear();
            let at = |detail: String| {
                format!("field {field}, decision {k} (t = {t} s), pose {pose:?}: {detail}")
            };
            let decision =
                catch_unwind(AssertUnwindSafe(|| pilot.decide(&observation, &mut outbox)))
                    .map_err(|_| fail("no panic", at("panicked".to_string())))?;
            let c = decision.command;
            let sane = c.speed.is_finite()
                && c.speed >= 0.0
                && c.heading.is_finite()
                && c.heading > -PI
                && c.heading <= PI;
            if !sane {
                return Err(fail("sane command", at(format!("{c:?}"))));
            }
            if c.speed > 0.0 {
                let blocked = |h: f64| range_along(pose.position, h, &hulls, safety).is_some();
                if blocked(c.heading) && !(0..72).all(|i| blocked(TAU * i as f64 / 72.0)) {
                    let r = range_along(pose.position, c.heading, &hulls, safety);
                    return Err(fail(
                        "safety",
                        at(format!(
                            "commanded {c:?} toward a hull {r:?} m away, nearer than {safety} m, \
                             with clear headings elsewhere"
                        )),
                    ));
                }
            }
            // A unicycle: turns at most 0.3 rad/s, reaches the commanded speed at 0.2 m/s².
            let turn = shoal_geom::angle_diff(c.heading, pose.heading).clamp(-0.3 * DT, 0.3 * DT);
            let heading = wrap_angle(pose.heading + turn);
            speed += (c.speed - speed).clamp(-0.2 * DT, 0.2 * DT);
            pose = Pose::new(
                pose.position + heading_vector(heading) * speed * DT,
                heading,
            );
        }
    }
    Ok(())
}

fn fail(rule: &'static str, detail: String) -> Violation {
    Violation { rule, detail }
}

/// Cylinders of 1–8 m ahead of the start (none within 15 m of it), some fields dense.
fn field_of(rng: &mut SplitMix64, field: usize) -> Vec<Obstacle> {
    let count = 3 + (rng.unit() * if field.is_multiple_of(4) { 40.0 } else { 12.0 }) as usize;
    (0..count)
        .filter_map(|_| {
            let center = DVec2::new(20.0 + 150.0 * rng.unit(), 120.0 * (rng.unit() - 0.5));
            let radius = 1.0 + 7.0 * rng.unit();
            (center.length() > radius + 15.0)
                .then(|| Obstacle::circle(center, radius).ok())
                .flatten()
        })
        .collect()
}

/// The leader's broadcast and a follower's report, now and then garbage.
fn inbox(rng: &mut SplitMix64, t: f64, leader: Pose) -> Vec<Message> {
    let mut messages = vec![Message {
        from: 0,
        sent_at_s: t,
        body: MessageBody::Leader(LeaderBroadcast {
            pose: leader,
            speed: 1.5,
            course: leader.heading,
            formation: Arc::new(Formation::paper_triangle()),
            formation_seq: 0,
            arrived: false,
        }),
    }];
    let odd = rng.unit();
    let report = |pose: Pose, from: usize, sent_at_s: f64| Message {
        from,
        sent_at_s,
        body: MessageBody::Member(MemberState { pose, speed: 1.0 }),
    };
    if odd < 0.05 {
        messages.push(report(Pose::new(DVec2::new(f64::NAN, 0.0), 0.0), 2, t));
    } else if odd < 0.1 {
        messages.push(report(
            Pose::new(DVec2::splat(1e9), f64::INFINITY),
            7_000_000,
            t,
        ));
    } else if odd < 0.15 {
        messages.push(report(leader, 3, f64::NAN));
    } else {
        let p = leader.position + DVec2::new(-20.0, -15.0);
        messages.push(report(Pose::new(p, 0.0), 2, t));
    }
    messages
}
