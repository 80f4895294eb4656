//! Scheduled faults and per-vehicle sensing: each fault strikes when and where the file says,
//! and the proposed method's group goes on without what it lost; a vehicle's own navigation and
//! sonar are the ones it senses with.

use std::cell::RefCell;
use std::rc::Rc;

use shoal_sim::shoal_behavior::{
    BehaviorKind, Command, Decision, Message, Observation, Pilot, PilotStatus,
};
use shoal_sim::{Contact, Outcome, Scenario, Simulation};

use crate::run_bundled_with;

/// The frame nearest `t`, s.
fn frame_at(recording: &shoal_sim::Recording, t: f64) -> &shoal_sim::Frame {
    recording
        .frames
        .iter()
        .min_by(|a, b| (a.time_s - t).abs().total_cmp(&(b.time_s - t).abs()))
        .unwrap()
}

#[test]
fn a_lost_follower_is_left_where_it_stopped_and_the_others_arrive() {
    let (_, recording, metrics) = run_bundled_with(
        "formation-simple",
        &["faults=[VehicleLost(vehicle: 2, at_s: 100.0)]"],
    );
    assert_eq!(metrics.outcome, "reached", "{}", metrics.outcome_detail);
    assert_eq!(recording.tracks[2].lost_at_s, Some(100.0));
    assert_eq!(metrics.vehicles[2].lost_at_s, Some(100.0));
    assert!(recording.tracks[2].arrived_at_s.is_none());
    assert!(
        recording.tracks[..2]
            .iter()
            .all(|t| t.arrived_at_s.is_some())
    );
    // Without thrust it coasts a few metres and stays there while the others go on.
    let at_loss = frame_at(&recording, 100.0).vehicles[2].pose.position;
    let last = recording.frames.last().unwrap();
    assert!(last.vehicles[2].lost);
    assert!(last.vehicles[2].pose.position.distance(at_loss) < 15.0);
    assert!(last.vehicles[0].pose.position.distance(at_loss) > 150.0);
    assert_eq!(metrics.faults.len(), 1);
    assert_eq!(metrics.faults[0].kind, "vehicle_lost");
    assert!(
        metrics
            .outcome_detail
            .contains("vehicle 2 lost at t = 100.0 s"),
        "{}",
        metrics.outcome_detail
    );
}

/// The leader is lost: after `lost_link_s` (60 s) of silence the lowest-id follower takes the
/// lead, the others follow it, and every vehicle left arrives in its place.
#[test]
fn the_lowest_id_follower_takes_the_lead_from_a_lost_leader() {
    for how in ["Stops", "Disappears"] {
        let (scenario, recording, metrics) = run_bundled_with(
            "five-simple",
            &[&format!(
                "faults=[VehicleLost(vehicle: 0, at_s: 100.0, how: {how})]"
            )],
        );
        assert_eq!(
            metrics.outcome, "reached",
            "{how}: {}",
            metrics.outcome_detail
        );
        let lost_link_s = scenario.behavior.lost_link_s;
        let [(t, leader)] = recording.leaders[..] else {
            panic!("{how}: leaders {:?}", recording.leaders)
        };
        assert_eq!(leader, 1, "{how}");
        // Silence counts from the leader's last broadcast, in the second before the loss.
        assert!(
            (99.0 + lost_link_s..100.0 + lost_link_s + 3.0).contains(&t),
            "{how}: took the lead at {t} s"
        );
        assert!(recording.tracks[0].arrived_at_s.is_none());
        assert!(
            recording.tracks[1..]
                .iter()
                .all(|t| t.arrived_at_s.is_some())
        );
        // The new leader went to the mission's goal.
        let last = recording.frames.last().unwrap();
        let new_leader = last.vehicles[1].pose.position;
        assert!(
            new_leader.distance(scenario.goal) < 2.0 * scenario.behavior.arrival_radius,
            "{how}: {new_leader:?}"
        );
        // δ describes the original group only.
        assert!(last.delta.is_none(), "{how}");
        assert!(metrics.final_formation_deviation_m.is_none(), "{how}");
        assert!(metrics.mean_formation_deviation_m.is_some(), "{how}");
        assert_eq!(metrics.leader_changes.len(), 1);
    }
}

#[test]
fn a_blind_leader_halts_rather_than_go_on_into_water_it_cannot_see() {
    // The leader's sonar fails 25 m before it would first see the cuboid it is heading for.
    let (_, recording, metrics) = run_bundled_with(
        "formation-simple",
        &["faults=[SonarBlackout(vehicle: Some(0), from_s: 50.0, to_s: 150.0)]"],
    );
    assert_eq!(metrics.outcome, "reached", "{}", metrics.outcome_detail);
    for frame in recording
        .frames
        .iter()
        .filter(|f| (70.0..150.0).contains(&f.time_s))
    {
        let leader = &frame.vehicles[0];
        assert!(leader.nu.u < 0.3, "{} s: {}", frame.time_s, leader.nu.u);
        assert_eq!(leader.behavior, BehaviorKind::Hold);
    }
    let after = frame_at(&recording, 200.0).vehicles[0];
    assert!(after.nu.u > 1.0, "{}", after.nu.u);
}

#[test]
fn a_vehicle_without_thrust_comes_to_rest_and_one_with_a_stuck_rudder_circles() {
    let (_, recording, metrics) = run_bundled_with(
        "formation-simple",
        &[
            "faults=[ThrustLost(vehicle: 1, at_s: 100.0), RudderStuck(vehicle: 2, at_s: 100.0, \
           angle_deg: 10.0)]",
        ],
    );
    // Neither can reach its place, so the run lasts to its end.
    assert_eq!(metrics.outcome, "timeout");
    let at = |t: f64| &frame_at(&recording, t).vehicles;
    assert!(at(99.0)[1].nu.u > 0.4);
    assert!(at(300.0)[1].nu.u.abs() < 0.05, "{}", at(300.0)[1].nu.u);
    // The rudder held to port turns the vehicle counter-clockwise all the while.
    let turning = recording
        .frames
        .iter()
        .filter(|f| f.time_s > 150.0)
        .all(|f| f.vehicles[2].nu.r > 0.0);
    assert!(turning);
}

#[test]
fn a_link_blackout_loses_every_message_sent_in_it() {
    let count = |faults: &str| {
        let overrides = [
            format!("faults={faults}").parse().unwrap(),
            "duration_s=30.0".parse().unwrap(),
        ];
        let scenario =
            Scenario::load_with(&crate::scenario_path("formation-simple"), &overrides).unwrap();
        let pilots = shoal_sim::proposed_pilots(&scenario).unwrap();
        let mut sim = Simulation::new(&scenario, pilots).unwrap();
        sim.run(&mut ());
        sim.comms_counts()
    };
    let (sent, lost) = count("[]");
    assert_eq!(lost, 0);
    let (sent_b, lost_b) = count("[CommsBlackout(from_s: 10.0, to_s: 20.0)]");
    assert_eq!(sent, sent_b);
    // Three vehicles at 1 Hz, each message to two others: ten periods of six.
    assert!((54..=66).contains(&lost_b), "{lost_b} of {sent_b}");
    // One vehicle's link down: only what it sends and what is sent to it (four of six).
    let (_, lost_c) = count("[CommsBlackout(vehicle: Some(1), from_s: 10.0, to_s: 20.0)]");
    assert!((36..=44).contains(&lost_c), "{lost_c}");
}

/// Holds still (or runs at `speed` along +x) and notes, at each decision, whether its sonar
/// returned anything.
struct Probe {
    speed: f64,
    saw: Rc<RefCell<Vec<(f64, bool)>>>,
}

impl Pilot for Probe {
    fn decide(&mut self, observation: &Observation<'_>, _: &mut Vec<Message>) -> Decision {
        self.saw
            .borrow_mut()
            .push((observation.time_s, observation.scan.sees_anything()));
        Decision {
            command: Command {
                speed: self.speed,
                heading: 0.0,
            },
            behavior: BehaviorKind::MoveToGoal,
            status: PilotStatus::Underway,
            formation: None,
        }
    }
}

/// A vehicle that stops stays in the water, seen and touchable; one that disappears is
/// neither: the vehicle behind it sees nothing from then on and runs through where it was.
#[test]
fn a_vehicle_that_disappears_is_neither_seen_nor_touched() {
    let text = |how: &str| {
        format!(
            r#"(
            name: "t",
            duration_s: 120.0,
            vehicles: [
                (role: Leader, start: Some((0.0, 0.0, 0.0))),
                (role: Follower, start: Some((30.0, 0.0, 0.0))),
            ],
            formation: Inline(spacing: 15.0, followers: 1),
            narrow_formation: Inline(spacing: 15.0, followers: 1),
            goal: (1000.0, 0.0),
            faults: [VehicleLost(vehicle: 1, at_s: 5.0, how: {how})],
        )"#
        )
    };
    let mut outcomes = Vec::new();
    for how in ["Stops", "Disappears"] {
        let scenario = Scenario::from_ron(&text(how), "t.ron").unwrap();
        let saw = Rc::new(RefCell::new(Vec::new()));
        let pilots: Vec<Box<dyn Pilot>> = vec![
            Box::new(Probe {
                speed: 1.0,
                saw: saw.clone(),
            }),
            Box::new(Probe {
                speed: 0.0,
                saw: Rc::new(RefCell::new(Vec::new())),
            }),
        ];
        let mut sim = Simulation::new(&scenario, pilots).unwrap();
        let outcome = sim.run(&mut ());
        let seen_after = saw
            .borrow()
            .iter()
            .filter(|(t, _)| *t > 6.0)
            .any(|(_, seen)| *seen);
        outcomes.push((outcome, seen_after));
    }
    assert!(
        matches!(
            outcomes[0],
            (
                Outcome::Collision {
                    with: Contact::Vehicle(_),
                    ..
                },
                true
            )
        ),
        "{:?}",
        outcomes[0]
    );
    assert!(
        matches!(outcomes[1], (Outcome::Timeout { .. }, false)),
        "{:?}",
        outcomes[1]
    );
}

#[test]
fn a_run_whose_every_vehicle_is_lost_ends_so() {
    let (_, _, metrics) = run_bundled_with(
        "single-discrete",
        &["faults=[VehicleLost(vehicle: 0, at_s: 30.0)]"],
    );
    assert_eq!(metrics.outcome, "all_lost");
    assert!(
        (metrics.sim_time_s - 30.0).abs() < 0.1,
        "{}",
        metrics.sim_time_s
    );
}

/// What a witness was told at each decision: the time, its pose, its sonar's returns.
type Told = Vec<(
    f64,
    shoal_sim::shoal_geom::Pose,
    Vec<shoal_sim::shoal_geom::DVec2>,
)>;

/// Notes the pose it is told and where its sonar's returns are, at every decision.
struct Witness {
    told: Rc<RefCell<Told>>,
}

impl Pilot for Witness {
    fn decide(&mut self, observation: &Observation<'_>, _: &mut Vec<Message>) -> Decision {
        self.told.borrow_mut().push((
            observation.time_s,
            observation.pose,
            observation
                .scan
                .hits
                .iter()
                .map(|h| h.point_in_world)
                .collect(),
        ));
        Decision {
            command: Command {
                speed: 1.0,
                heading: 0.0,
            },
            behavior: BehaviorKind::MoveToGoal,
            status: PilotStatus::Underway,
            formation: None,
        }
    }
}

/// With a navigation error the pilot is told a pose off the truth by the error's statistics,
/// and its sonar's returns are placed from that pose: seen from the truth, they lie on the
/// true obstacle.
#[test]
fn a_navigation_error_moves_the_pose_a_pilot_is_told_and_what_its_sonar_shows() {
    let text = r#"(
        name: "t",
        duration_s: 60.0,
        vehicles: [(role: Leader, start: Some((0.0, 0.0, 0.0)))],
        formation: Single,
        narrow_formation: Single,
        goal: (500.0, 0.0),
        world: (obstacles: [Circle(center: (90.0, 3.0), radius: 8.0)]),
        navigation: (position_sigma_m: 2.0, heading_bias_deg: 10.0),
    )"#;
    let scenario = Scenario::from_ron(text, "t.ron").unwrap();
    let told = Rc::new(RefCell::new(Vec::new()));
    let pilots: Vec<Box<dyn Pilot>> = vec![Box::new(Witness { told: told.clone() })];
    let mut recorder = shoal_sim::Recorder::new(&scenario);
    Simulation::new(&scenario, pilots)
        .unwrap()
        .run(&mut recorder);
    let recording = recorder.into_recording();
    let mut squares = Vec::new();
    let mut hits = 0;
    for (t, pose, returns) in told.borrow().iter() {
        let truth = recording
            .frames
            .iter()
            .find(|f| (f.time_s - t).abs() < 1e-9)
            .map(|f| f.vehicles[0].pose)
            .unwrap();
        squares.push(pose.position.distance_squared(truth.position));
        let heading_error = shoal_sim::shoal_geom::angle_diff(pose.heading, truth.heading);
        assert!(
            (heading_error - 10f64.to_radians()).abs() < 1e-9,
            "{heading_error}"
        );
        for p in returns {
            let seen_from_truth = truth.world_from_body(pose.body_from_world(*p));
            let off = seen_from_truth.distance(shoal_sim::shoal_geom::DVec2::new(90.0, 3.0));
            assert!((off - 8.0).abs() < 1e-6, "{off}");
            hits += 1;
        }
    }
    assert!(hits > 50, "{hits}");
    // Two axes of variance 4 m² each: a mean square of 8 m².
    let mean_square = squares.iter().sum::<f64>() / squares.len() as f64;
    assert!(
        (5.5..11.0).contains(&mean_square),
        "{mean_square} over {}",
        squares.len()
    );
}

/// Notes the range of its sonar and whether it saw anything, at every decision.
struct Ranger {
    saw: Rc<RefCell<Vec<(f64, bool)>>>,
}

impl Pilot for Ranger {
    fn decide(&mut self, observation: &Observation<'_>, _: &mut Vec<Message>) -> Decision {
        self.saw
            .borrow_mut()
            .push((observation.scan.max_range, observation.scan.sees_anything()));
        Decision {
            command: Command {
                speed: 0.0,
                heading: 0.0,
            },
            behavior: BehaviorKind::Hold,
            status: PilotStatus::Underway,
            formation: None,
        }
    }
}

/// A vehicle with its own sonar pings with it: a short-ranged one misses the cylinder that the
/// others, with the scenario's sonar, see 40 m ahead.
#[test]
fn a_vehicle_with_its_own_sonar_senses_with_it() {
    let text = r#"(
        name: "t",
        duration_s: 5.0,
        vehicles: [
            (role: Leader, start: Some((0.0, 0.0, 0.0))),
            (role: Follower, start: Some((0.0, 100.0, 0.0)), sonar: Some((range: 25.0))),
            (role: Follower, start: Some((0.0, -100.0, 0.0))),
        ],
        formation: Inline(spacing: 15.0, followers: 2),
        narrow_formation: Inline(spacing: 15.0, followers: 2),
        goal: (500.0, 0.0),
        world: (obstacles: [
            Circle(center: (45.0, 0.0), radius: 4.0),
            Circle(center: (45.0, 100.0), radius: 4.0),
            Circle(center: (45.0, -100.0), radius: 4.0),
        ]),
    )"#;
    let scenario = Scenario::from_ron(text, "t.ron").unwrap();
    assert_eq!(scenario.vehicles[1].sonar.max_range, 25.0);
    assert_eq!(scenario.vehicles[2].sonar, scenario.sonar);
    let notes: Vec<_> = (0..3).map(|_| Rc::new(RefCell::new(Vec::new()))).collect();
    let pilots: Vec<Box<dyn Pilot>> = notes
        .iter()
        .map(|saw| Box::new(Ranger { saw: saw.clone() }) as Box<dyn Pilot>)
        .collect();
    Simulation::new(&scenario, pilots).unwrap().run(&mut ());
    let seen = |k: usize| notes[k].borrow()[3];
    assert_eq!(seen(0), (scenario.sonar.max_range, true));
    assert_eq!(seen(1), (25.0, false));
    assert_eq!(seen(2), (scenario.sonar.max_range, true));
}

/// A leader whose link is down is heard by nobody: the lowest follower leads while it lasts and
/// gives the lead back when the leader is heard again, and the recording says so; δ, which
/// describes the original group, is not computed meanwhile.
#[test]
fn a_leader_out_of_touch_is_replaced_while_it_lasts_and_the_recording_says_so() {
    let (scenario, recording, metrics) = run_bundled_with(
        "formation-simple",
        &["faults=[CommsBlackout(vehicle: Some(0), from_s: 100.0, to_s: 250.0)]"],
    );
    assert_eq!(metrics.outcome, "reached", "{}", metrics.outcome_detail);
    let lost_link_s = scenario.behavior.lost_link_s;
    let [(took, 1), (back, 0)] = recording.leaders[..] else {
        panic!("{:?}", recording.leaders)
    };
    assert!(
        (99.0 + lost_link_s..103.0 + lost_link_s).contains(&took),
        "{took}"
    );
    assert!((250.0..253.0).contains(&back), "{back}");
    for frame in &recording.frames {
        let t = frame.time_s;
        if t > took && t < back {
            assert!(frame.delta.is_none(), "{t} s");
        } else if t < took - 1.0 || t > back + 1.0 {
            assert!(frame.delta.is_some(), "{t} s");
        }
    }
}

/// With one vehicle left there is no pair to measure δ over; a vehicle gone from the water
/// stays where it left in the recording, while one that stopped is still a hull to keep
/// clear of.
#[test]
fn what_the_recording_says_of_the_lost() {
    let (_, recording, metrics) = run_bundled_with(
        "formation-simple",
        &["faults=[VehicleLost(vehicle: 0, at_s: 100.0), \
           VehicleLost(vehicle: 1, at_s: 120.0, how: Disappears)]"],
    );
    assert_eq!(metrics.outcome, "reached", "{}", metrics.outcome_detail);
    assert!(
        recording
            .frames
            .iter()
            .filter(|f| f.time_s > 121.0)
            .all(|f| f.delta.is_none())
    );
    assert!(metrics.final_formation_deviation_m.is_none());
    let gone = |f: &shoal_sim::Frame| f.vehicles[1];
    let left = gone(frame_at(&recording, 121.0));
    let last = gone(recording.frames.last().unwrap());
    assert!(last.gone && left.gone);
    assert_eq!(last.pose, left.pose);
    assert_eq!(last.nu.u, 0.0);
    assert_eq!(metrics.faults[1].how.as_deref(), Some("disappears"));
    // The stopped leader counts in the nearest approach of two hulls, not in the farthest.
    let nearest_to_wreck = recording
        .frames
        .iter()
        .filter(|f| f.time_s > 101.0)
        .map(|f| {
            f.vehicles[2]
                .pose
                .position
                .distance(f.vehicles[0].pose.position)
        })
        .fold(f64::INFINITY, f64::min);
    assert!(metrics.min_inter_vehicle_distance_m.unwrap() <= nearest_to_wreck + 1e-9);
}

/// A vehicle's own modem: a follower whose modem loses everything is heard by nobody and hears
/// nobody, the others still hear each other; a short-ranged one cuts the links that reach
/// beyond it; one that sends less often sends fewer messages. A modem given the scenario's own
/// settings changes nothing.
#[test]
fn a_vehicle_with_its_own_modem_links_with_it() {
    use shoal_sim::scenario::raw::RawModem;
    let count = |modem: Option<RawModem>| {
        let mut raw = Scenario::load(&crate::scenario_path("formation-simple"))
            .unwrap()
            .raw;
        raw.duration_s = 30.0;
        raw.vehicles[1].comms = modem;
        let scenario = Scenario::validate(raw, "modem").unwrap();
        let pilots = shoal_sim::proposed_pilots(&scenario).unwrap();
        let mut sim = Simulation::new(&scenario, pilots).unwrap();
        sim.run(&mut ());
        sim.comms_counts()
    };
    let (sent, lost) = count(None);
    assert_eq!(lost, 0);
    assert_eq!(
        count(Some(RawModem {
            rate_hz: Some(1.0),
            loss_probability: Some(0.0),
            range_m: None,
        })),
        (sent, 0)
    );
    // Every message to or from vehicle 1 is lost: four of each period's six.
    let (sent_b, lost_b) = count(Some(RawModem {
        loss_probability: Some(1.0),
        ..RawModem::default()
    }));
    assert_eq!(sent_b, sent);
    assert_eq!(3 * lost_b, 2 * sent_b, "{lost_b} of {sent_b}");
    // A range shorter than the formation's spacing (the followers are 20 m and more from the
    // leader and from each other): nothing reaches vehicle 1 or comes from it.
    let (sent_c, lost_c) = count(Some(RawModem {
        range_m: Some(5.0),
        ..RawModem::default()
    }));
    assert_eq!((sent_c, 3 * lost_c), (sent, 2 * sent));
    // Sending once every 5 s instead of every second: vehicle 1 offers a fifth of its share.
    let (sent_d, _) = count(Some(RawModem {
        rate_hz: Some(0.2),
        ..RawModem::default()
    }));
    assert!(sent_d < sent && sent_d * 3 > sent, "{sent_d} of {sent}");
}
