//! The method's answer to faults (beyond the paper): a follower takes the lead from a lost
//! leader, gives it back to one heard again, follows a new leader; a silent vehicle is presumed
//! lost; a vehicle with a blind sonar halts.

use shoal_behavior::formation::Formation;
use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, FRESH_REPORT_S, FollowerPilot, LeaderPilot, LeaderSetup, Message, MessageBody,
    Observation, Pilot, PilotStatus,
};
use shoal_geom::{DVec2, Pose};

use crate::{SECTORS, SONAR_RANGE, follower_in_slot, member, params, tick, triangle};

/// The goal of the mission every vehicle was briefed on.
const GOAL: DVec2 = DVec2::new(1000.0, 0.0);

/// Follower `id` in slot `id - 1`, briefed to take the lead.
fn briefed(id: usize) -> FollowerPilot {
    let leader = LeaderPilot::new(
        LeaderSetup {
            id,
            goal: GOAL,
            original: triangle(),
            narrow: Formation::paper_inline(),
        },
        params(),
    )
    .unwrap();
    follower_in_slot(id, id - 1)
        .with_mission_goal(GOAL)
        .with_successor(leader)
}

fn leads(outbox: &[Message], id: usize) -> bool {
    outbox
        .iter()
        .any(|m| m.from == id && matches!(m.body, MessageBody::Leader(_)))
}

/// Decisions once a second from 0 to `until` s for follower 1 beside follower 2, with the
/// leader heard until `leader_until` s (and again from `leader_again`, if given); returns what
/// follower 1 sent at each second.
fn run(
    pilot: &mut FollowerPilot,
    others_id: usize,
    leader_until: f64,
    leader_again: Option<f64>,
    until: usize,
) -> Vec<(f64, Vec<Message>)> {
    let leader = ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 1.5, triangle());
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let mut sent = Vec::new();
    for k in 0..=until {
        let t = k as f64;
        let mut inbox = vec![member(others_id, t, Pose::new(p(60.0, -30.0), 0.0), 1.5)];
        if t <= leader_until || leader_again.is_some_and(|again| t >= again) {
            inbox.push(leader.broadcast(t));
        }
        let pose = Pose::new(p(60.0 + 1.5 * t, 20.0), 0.0);
        let out = tick(pilot, &mut sonar, t, pose, 1.5, &[], &inbox);
        sent.push((t, out.outbox));
    }
    sent
}

#[test]
fn the_lowest_id_follower_still_heard_takes_the_lead_after_lost_link_s_of_silence() {
    let lost_link_s = params().lost_link_s;
    let mut first = briefed(1);
    let sent = run(&mut first, 2, 10.0, None, 80);
    let took = sent
        .iter()
        .find(|(_, out)| leads(out, 1))
        .map(|(t, _)| *t)
        .expect("follower 1 takes the lead");
    assert_eq!(took, 10.0 + lost_link_s + 1.0);
    assert!(first.is_leading());
    // From then on it sends as the leader, never as a member.
    assert!(
        sent.iter()
            .filter(|(t, _)| *t >= took)
            .all(|(_, out)| leads(out, 1) && out.len() == 1)
    );

    // Follower 2 hears follower 1, a lower id: it does not take the lead.
    let mut second = briefed(2);
    let sent = run(&mut second, 1, 10.0, None, 80);
    assert!(sent.iter().all(|(_, out)| !leads(out, 2)));
    assert!(!second.is_leading());

    // Without a successor, or without any other follower heard (the link, not the leader, may
    // be down), nobody takes the lead.
    let mut plain = follower_in_slot(1, 0).with_mission_goal(GOAL);
    assert!(
        run(&mut plain, 2, 10.0, None, 80)
            .iter()
            .all(|(_, out)| !leads(out, 1))
    );
    let mut alone = briefed(1);
    let leader = ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 1.5, triangle());
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    for k in 0..=80 {
        let t = k as f64;
        let inbox: Vec<Message> = (t <= 10.0)
            .then(|| leader.broadcast(t))
            .into_iter()
            .collect();
        let pose = Pose::new(p(60.0 + 1.5 * t, 20.0), 0.0);
        let out = tick(&mut alone, &mut sonar, t, pose, 1.5, &[], &inbox);
        assert!(!leads(&out.outbox, 1), "{t} s");
    }
}

#[test]
fn a_follower_that_led_gives_the_lead_back_to_its_leader_heard_again() {
    let mut first = briefed(1);
    let sent = run(&mut first, 2, 10.0, Some(100.0), 120);
    assert!(sent.iter().any(|(t, out)| *t < 100.0 && leads(out, 1)));
    let after: Vec<_> = sent.iter().filter(|(t, _)| *t >= 100.0).collect();
    assert!(after.iter().all(|(_, out)| !leads(out, 1)));
    assert!(after.iter().all(|(_, out)| matches!(
        out[..],
        [Message {
            body: MessageBody::Member(_),
            ..
        }]
    )));
    assert!(!first.is_leading());
}

#[test]
fn a_follower_whose_leader_fell_silent_follows_the_one_that_took_the_lead() {
    let lost_link_s = params().lost_link_s;
    let mut second = follower_in_slot(2, 1).with_mission_goal(GOAL);
    let old = ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 1.5, triangle());
    let mut new = ScriptedLeader::new(Pose::new(p(100.0, 40.0), 0.0), 1.5, triangle());
    new.id = 1;
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let mut last = None;
    for k in 0..=90 {
        let t = k as f64;
        let mut inbox = Vec::new();
        if t <= 10.0 {
            inbox.push(old.broadcast(t));
        }
        // Follower 1 leads from when the old leader has been silent for lost_link_s.
        if t > 10.0 + lost_link_s {
            inbox.push(new.broadcast(t));
        }
        let pose = Pose::new(p(40.0 + 1.5 * t, -20.0), 0.0);
        last = Some(tick(&mut second, &mut sonar, t, pose, 1.5, &[], &inbox).decision);
    }
    // It keeps its own slot (the triangle's second), now behind the new leader: under way
    // toward it, not on its own toward the goal.
    let d = last.unwrap();
    assert_eq!(d.status, PilotStatus::Underway);
    assert!(d.formation.is_some(), "{d:?}");
    assert_ne!(d.behavior, BehaviorKind::Hold);
}

#[test]
fn a_leader_masks_a_follower_only_while_its_report_is_fresh() {
    let lost_link_s = params().lost_link_s;
    let mut leader = crate::leader_to(GOAL);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let follower_at = Pose::new(p(-20.0, 15.0), 0.0);
    let mut known = Vec::new();
    for k in 0..=80 {
        let t = k as f64;
        let inbox: Vec<Message> = (t <= 5.0)
            .then(|| member(1, t, follower_at, 0.0))
            .into_iter()
            .collect();
        tick(
            &mut leader,
            &mut sonar,
            t,
            Pose::new(p(1.5 * t, 0.0), 0.0),
            1.5,
            &[],
            &inbox,
        );
        known.push((t, leader.known_vehicles().len()));
    }
    // Masked from the sonar only while a fresh report places it; kept apart from (and so
    // counted) until presumed lost.
    for (t, n) in known {
        assert_eq!(n, usize::from(t <= 5.0 + FRESH_REPORT_S), "{t} s");
    }
    assert!(FRESH_REPORT_S < lost_link_s);
}

#[test]
fn a_follower_masks_only_the_vehicles_a_fresh_report_places() {
    let mut second = follower_in_slot(2, 1).with_mission_goal(GOAL);
    let leader = ScriptedLeader::new(Pose::new(p(100.0, 0.0), 0.0), 1.5, triangle());
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    for k in 0..=40 {
        let t = k as f64;
        let mut inbox = vec![leader.broadcast(t)];
        if t <= 5.0 {
            inbox.push(member(1, t, Pose::new(p(60.0, 20.0), 0.0), 0.0));
        }
        let pose = Pose::new(p(60.0 + 1.5 * t, -20.0), 0.0);
        tick(&mut second, &mut sonar, t, pose, 1.5, &[], &inbox);
        let expected = 1 + usize::from(t <= 5.0 + FRESH_REPORT_S);
        assert_eq!(second.known_vehicles().len(), expected, "{t} s");
    }
}

#[test]
fn a_vehicle_whose_sonar_is_blind_halts_and_goes_on_when_it_sees_again() {
    let mut leader = crate::leader_to(GOAL);
    let mut sonar = ScriptedScan::open_water(SONAR_RANGE, SECTORS);
    let pose = Pose::new(p(0.0, 0.0), 0.0);
    for k in 0..20 {
        let t = k as f64;
        let (mut scan, hulls) = sonar.ping(t, &pose, &[]);
        let blind = (5..15).contains(&k);
        if blind {
            scan.blank();
        }
        let observation = Observation {
            time_s: t,
            pose,
            speed: 1.5,
            course: 0.0,
            current: DVec2::ZERO,
            scan: &scan,
            hulls: &hulls,
            inbox: &[],
        };
        let mut outbox = Vec::new();
        let d = leader.decide(&observation, &mut outbox);
        if blind {
            assert_eq!(d.command.speed, 0.0, "{t} s");
            assert_eq!(d.behavior, BehaviorKind::Hold);
            assert_eq!(d.status, PilotStatus::Waiting);
        } else {
            assert!(d.command.speed > 1.0, "{t} s: {:?}", d.command);
        }
        // It still tells the followers where it is.
        assert!(leads(&outbox, 0));
    }
}
