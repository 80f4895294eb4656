//! Whole groups: a leader and two followers of one baseline, exchanging their messages (delivered
//! at the next decision), each with its own sonar, through a field of discrete obstacles.

use shoal_baselines::{ApfFormationPilot, ApfParams, Role, SplitPilot};
use shoal_behavior::testing::{ScriptedScan, p};
use shoal_behavior::{BehaviorParams, FollowerSetup, LeaderSetup, Message, Pilot, PilotStatus};
use shoal_formation::{Formation, virtual_target};
use shoal_geom::{Obstacle, Pose, heading_vector};

use crate::observe;

fn obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::circle(p(150.0, 25.0), 8.0).expect("circle"),
        Obstacle::circle(p(260.0, -20.0), 10.0).expect("circle"),
    ]
}

fn roles() -> Vec<Role> {
    let leader = LeaderSetup {
        id: 0,
        goal: p(400.0, 0.0),
        original: Formation::paper_triangle(),
        narrow: Formation::paper_inline(),
    };
    let follower = |id| {
        Role::Follower(FollowerSetup {
            id,
            leader: 0,
            slot: id - 1,
        })
    };
    vec![Role::Leader(leader), follower(1), follower(2)]
}

struct Outcome {
    statuses: Vec<PilotStatus>,
    min_vehicle_distance: f64,
    min_obstacle_distance: f64,
    final_poses: Vec<Pose>,
}

fn run(pilots: &mut [Box<dyn Pilot>], steps: usize) -> Outcome {
    let start = Pose::new(p(0.0, 0.0), 0.0);
    let triangle = Formation::paper_triangle();
    let mut poses: Vec<Pose> = std::iter::once(start)
        .chain(triangle.slots().iter().map(|s| virtual_target(&start, s)))
        .collect();
    let mut speeds = vec![0.0; poses.len()];
    let mut scans: Vec<_> = (0..poses.len())
        .map(|_| ScriptedScan::new(obstacles(), 60.0, 64))
        .collect();
    let truth = obstacles();
    let mut inbox: Vec<Message> = Vec::new();
    let mut statuses = vec![PilotStatus::Underway; poses.len()];
    let (mut min_vehicle, mut min_obstacle) = (f64::INFINITY, f64::INFINITY);
    let dt = 0.5;
    for k in 0..steps {
        let t = k as f64 * dt;
        let mut outbox = Vec::new();
        let mut commands = Vec::new();
        for (i, pilot) in pilots.iter_mut().enumerate() {
            let others: Vec<Pose> = (0..poses.len())
                .filter(|&j| j != i)
                .map(|j| poses[j])
                .collect();
            let (ping, hulls) = scans[i].ping(t, &poses[i], &others);
            let mine: Vec<Message> = inbox.iter().filter(|m| m.from != i).cloned().collect();
            let d = pilot.decide(
                &observe(t, poses[i], speeds[i], &ping, &hulls, &mine),
                &mut outbox,
            );
            statuses[i] = d.status;
            commands.push(d.command);
        }
        for (i, c) in commands.iter().enumerate() {
            assert!(c.speed.is_finite() && c.heading.is_finite());
            poses[i] = Pose::new(
                poses[i].position + heading_vector(c.heading) * c.speed * dt,
                c.heading,
            );
            speeds[i] = c.speed;
        }
        for i in 0..poses.len() {
            for j in i + 1..poses.len() {
                min_vehicle = min_vehicle.min(poses[i].position.distance(poses[j].position));
            }
            for o in &truth {
                min_obstacle = min_obstacle.min(o.distance_to_point(poses[i].position));
            }
        }
        inbox = outbox;
        if statuses.iter().all(|s| *s == PilotStatus::Arrived) {
            break;
        }
    }
    Outcome {
        statuses,
        min_vehicle_distance: min_vehicle,
        min_obstacle_distance: min_obstacle,
        final_poses: poses,
    }
}

#[test]
fn an_apf_formation_crosses_a_discrete_field_and_arrives() {
    let mut pilots: Vec<Box<dyn Pilot>> = roles()
        .into_iter()
        .map(|r| {
            Box::new(ApfFormationPilot::new(r, ApfParams::default()).expect("ok")) as Box<dyn Pilot>
        })
        .collect();
    let outcome = run(&mut pilots, 2400);
    assert_eq!(outcome.statuses, vec![PilotStatus::Arrived; 3]);
    assert!(
        outcome.min_vehicle_distance > 5.0,
        "{}",
        outcome.min_vehicle_distance
    );
    assert!(
        outcome.min_obstacle_distance > 5.0,
        "{}",
        outcome.min_obstacle_distance
    );
    assert!(outcome.final_poses[0].position.distance(p(400.0, 0.0)) <= 5.0);
}

#[test]
fn a_split_formation_crosses_a_discrete_field_and_arrives() {
    let mut pilots: Vec<Box<dyn Pilot>> = roles()
        .into_iter()
        .map(|r| {
            Box::new(SplitPilot::new(r, BehaviorParams::default()).expect("ok")) as Box<dyn Pilot>
        })
        .collect();
    let outcome = run(&mut pilots, 2400);
    assert_eq!(outcome.statuses, vec![PilotStatus::Arrived; 3]);
    assert!(
        outcome.min_vehicle_distance > 5.0,
        "{}",
        outcome.min_vehicle_distance
    );
    assert!(
        outcome.min_obstacle_distance > 5.0,
        "{}",
        outcome.min_obstacle_distance
    );
}
