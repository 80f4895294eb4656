//! The planner seam: the proposed method's leader and followers plan with whatever
//! [`LocalPlanner`] they are given, handed the sector ranges of their configured fan.

use std::cell::Cell;
use std::rc::Rc;

use shoal_behavior::testing::{ScriptedLeader, ScriptedScan, p};
use shoal_behavior::{
    BehaviorKind, FollowerPilot, FollowerSetup, LeaderPilot, LeaderSetup, PilotStatus,
};
use shoal_geom::{Obstacle, Pose};
use shoal_planner::{
    FixedPlanner, HeadingChoice, LocalPlanner, PlanFailure, PlanRequest, SectorPlanner, SectorTerms,
};

use crate::{DT, SECTORS, SONAR_RANGE, params, step, tick, triangle};

/// The sector planner, counting the plans asked of it and checking every request it gets.
struct Counting {
    inner: SectorPlanner,
    plans: Rc<Cell<usize>>,
}

impl Counting {
    fn new() -> (Self, Rc<Cell<usize>>) {
        let plans = Rc::new(Cell::new(0));
        let planner = Self {
            inner: SectorPlanner::new(params().planner).expect("planner"),
            plans: plans.clone(),
        };
        (planner, plans)
    }
}

impl LocalPlanner for Counting {
    fn plan(&mut self, request: &PlanRequest<'_>) -> Result<HeadingChoice, PlanFailure> {
        assert_eq!(request.sector_ranges.len(), SECTORS, "one range per sector");
        assert!(
            request
                .sector_ranges
                .iter()
                .all(|r| (0.0..=SONAR_RANGE).contains(r))
        );
        self.plans.set(self.plans.get() + 1);
        self.inner.plan(request)
    }

    fn sector_terms(&self) -> &[SectorTerms] {
        self.inner.sector_terms()
    }
}

fn leader_setup() -> LeaderSetup {
    LeaderSetup {
        id: 0,
        goal: p(300.0, 0.0),
        original: triangle(),
        narrow: shoal_behavior::formation::Formation::paper_inline(),
    }
}

fn cylinder_ahead() -> ScriptedScan {
    ScriptedScan::new(
        vec![Obstacle::circle(p(60.0, 3.0), 6.0).expect("circle")],
        SONAR_RANGE,
        SECTORS,
    )
}

#[test]
fn a_leader_plans_with_the_planner_it_is_given() {
    let (planner, plans) = Counting::new();
    let mut given = LeaderPilot::with_planner(leader_setup(), params(), planner).expect("leader");
    let mut built_in = LeaderPilot::new(leader_setup(), params()).expect("leader");
    let (mut sonar_a, mut sonar_b) = (cylinder_ahead(), cylinder_ahead());
    let mut pose = Pose::new(p(0.0, 0.0), 0.0);
    let mut avoided = 0;
    for k in 0..120 {
        let t = k as f64 * DT;
        let a = tick(&mut given, &mut sonar_a, t, pose, 1.5, &[], &[]).decision;
        let b = tick(&mut built_in, &mut sonar_b, t, pose, 1.5, &[], &[]).decision;
        // The same planner behind the seam decides the same.
        assert_eq!(a, b, "at {t} s");
        avoided += usize::from(a.behavior == BehaviorKind::AvoidObstacle);
        pose = step(&pose, &a.command, DT);
    }
    assert!(avoided > 0, "the scene has an avoidance");
    assert!(
        plans.get() >= avoided,
        "{} plans for {avoided} avoiding decisions",
        plans.get()
    );
}

#[test]
fn a_planner_that_finds_no_heading_leaves_the_leader_trapped_where_the_built_in_one_avoids() {
    let nothing = FixedPlanner(Err(PlanFailure::NoAdmissibleHeading {
        safety_distance: 10.0,
        best_range: 0.0,
    }));
    let mut given = LeaderPilot::with_planner(leader_setup(), params(), nothing).expect("leader");
    let mut built_in = LeaderPilot::new(leader_setup(), params()).expect("leader");
    let pose = Pose::new(p(20.0, 0.0), 0.0);
    let a = tick(&mut given, &mut cylinder_ahead(), 0.0, pose, 1.5, &[], &[]).decision;
    let b = tick(
        &mut built_in,
        &mut cylinder_ahead(),
        0.0,
        pose,
        1.5,
        &[],
        &[],
    )
    .decision;
    assert_eq!(b.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(b.status, PilotStatus::Underway);
    assert_eq!(a.behavior, BehaviorKind::AvoidObstacle);
    assert_eq!(a.status, PilotStatus::NoAdmissibleHeading);
}

#[test]
fn a_follower_plans_with_the_planner_it_is_given() {
    let setup = FollowerSetup {
        id: 1,
        leader: 0,
        slot: 0,
    };
    let (planner, plans) = Counting::new();
    let mut given = FollowerPilot::with_planner(setup, params(), planner).expect("follower");
    let mut built_in = FollowerPilot::new(setup, params()).expect("follower");
    let leader = ScriptedLeader::new(Pose::new(p(40.0, 0.0), 0.0), 1.5, triangle());
    let (mut sonar_a, mut sonar_b) = (cylinder_ahead(), cylinder_ahead());
    let mut pose = Pose::new(p(20.0, 15.0), 0.0);
    let mut avoided = 0;
    for k in 0..80 {
        let t = k as f64 * DT;
        let (others, inbox) = ([leader.pose_at(t)], [leader.broadcast(t)]);
        let a = tick(&mut given, &mut sonar_a, t, pose, 1.5, &others, &inbox).decision;
        let b = tick(&mut built_in, &mut sonar_b, t, pose, 1.5, &others, &inbox).decision;
        assert_eq!(a, b, "at {t} s");
        avoided += usize::from(a.behavior == BehaviorKind::AvoidObstacle);
        pose = step(&pose, &a.command, DT);
    }
    assert!(avoided > 0, "the scene has an avoidance");
    assert!(
        plans.get() >= avoided,
        "{} plans for {avoided} avoiding decisions",
        plans.get()
    );
}
