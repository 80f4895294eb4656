//! Scans a bundled world (a few discrete obstacles between a vehicle and its goal), builds the
//! perceived hulls and prints the sector planner's decision, sector by sector.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use shoal_geom::{
    DVec2, HullMemory, Obstacle, PerceptionConfig, Pose, Sonar, SonarConfig, World, heading_of,
};
use shoal_planner::{LocalPlanner, PlanRequest, SectorPlanner, SectorPlannerConfig};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let world = World::new(vec![
        Obstacle::circle(DVec2::new(40.0, 2.0), 6.0)?,
        Obstacle::rect(DVec2::new(55.0, -18.0), DVec2::new(5.0, 8.0), 0.3)?,
        Obstacle::polygon(&[
            DVec2::new(60.0, 12.0),
            DVec2::new(75.0, 10.0),
            DVec2::new(78.0, 22.0),
            DVec2::new(66.0, 30.0),
            DVec2::new(68.0, 20.0),
        ])?,
    ]);
    let pose = Pose::new(DVec2::ZERO, 0.0);
    let goal = DVec2::new(200.0, 0.0);
    let sonar = Sonar::new(SonarConfig {
        max_range: 60.0,
        sectors: 13,
        ..SonarConfig::default()
    })?;
    let scan = sonar.scan(&world, &[], &pose, &mut ChaCha8Rng::seed_from_u64(0));
    let mut memory = HullMemory::new(PerceptionConfig::default())?;
    memory.update(0.0, &scan);

    let mut planner = SectorPlanner::new(SectorPlannerConfig {
        sectors: 13,
        risk_distance: 45.0,
        ..Default::default()
    })?;
    let request = PlanRequest {
        heading: pose.heading,
        goal_heading: heading_of(goal - pose.position),
        sector_ranges: &scan.sector_ranges,
        safety_distance: 10.0,
    };
    let decision = planner.plan(&request);

    println!(
        "{} returns, {} perceived hulls",
        scan.hits.len(),
        memory.hulls().len()
    );
    for (i, hull) in memory.hulls().iter().enumerate() {
        let c = hull.centroid();
        println!(
            "  hull {i}: {} vertices around ({:.1}, {:.1})",
            hull.vertices().len(),
            c.x,
            c.y
        );
    }
    println!("sector  heading_deg  range_m   goal    dist   score  admissible");
    for (i, t) in planner.sector_terms().iter().enumerate() {
        println!(
            "{i:>6}  {:>11.1}  {:>7.1}  {:>6.1}  {:>5.2}  {:>6.3}  {}",
            t.heading.to_degrees(),
            t.range,
            t.goal,
            t.dist,
            t.score,
            t.admissible
        );
    }
    match decision {
        Ok(choice) => println!(
            "decision: heading {:.1} deg (sector {:?})",
            choice.heading.to_degrees(),
            choice.sector
        ),
        Err(failure) => println!("decision: {failure}"),
    }
    Ok(())
}
