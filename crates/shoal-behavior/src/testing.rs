//! Test doubles, so behaviours can be tested without a simulator: a scripted scan (a sonar ping
//! against a handful of obstacles) and a scripted leader (broadcasts along a straight track).

use std::sync::Arc;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use shoal_formation::Formation;
use shoal_geom::{
    DVec2, HullMemory, Obstacle, PerceptionConfig, Pose, Scan, Sonar, SonarConfig, SonarNoise,
    World,
};

use crate::message::{LeaderBroadcast, Message, MessageBody, VehicleId};

/// A sonar and a world of a few obstacles: `ping` returns the scan and the perceived hulls, as the
/// simulator would hand them to a pilot.
#[derive(Debug, Clone)]
pub struct ScriptedScan {
    sonar: Sonar,
    world: World,
    memory: HullMemory,
    rng: ChaCha8Rng,
}

impl ScriptedScan {
    /// An ideal 130 deg sonar of `range` metres with `sectors` sectors over these obstacles.
    pub fn new(obstacles: Vec<Obstacle>, range: f64, sectors: usize) -> Self {
        Self::noisy(obstacles, range, sectors, SonarNoise::default(), 0)
    }

    /// Open water.
    pub fn open_water(range: f64, sectors: usize) -> Self {
        Self::new(Vec::new(), range, sectors)
    }

    /// The same sonar with these imperfections, drawn from `seed`. Panics on a noise outside
    /// its valid range: a test that asked for noise must not run with an ideal sonar.
    pub fn noisy(
        obstacles: Vec<Obstacle>,
        range: f64,
        sectors: usize,
        noise: SonarNoise,
        seed: u64,
    ) -> Self {
        let config = SonarConfig {
            max_range: range,
            sectors,
            ..SonarConfig::default()
        };
        // A range or sector count the sonar refuses falls back to the default sonar's.
        let base = if Sonar::new(config).is_ok() {
            config
        } else {
            SonarConfig::default()
        };
        Self {
            sonar: Sonar::new(SonarConfig { noise, ..base }).expect("a valid sonar noise"),
            world: World::new(obstacles),
            memory: HullMemory::new(PerceptionConfig::default()).expect("default perception"),
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// A ping from `pose` at time `t` (other vehicles as capsules at `others`), and the hulls.
    pub fn ping(&mut self, t: f64, pose: &Pose, others: &[Pose]) -> (Scan, Vec<shoal_geom::Hull>) {
        let hulls: Vec<_> = others
            .iter()
            .map(|p| shoal_geom::VehicleHull::at(p, 1.6, 0.1))
            .collect();
        let scan = self.sonar.scan(&self.world, &hulls, pose, &mut self.rng);
        self.memory.update(t, &scan);
        (scan, self.memory.hulls().to_vec())
    }
}

/// A leader that moves in a straight line at constant speed and broadcasts like the real one.
#[derive(Debug, Clone)]
pub struct ScriptedLeader {
    /// Its id.
    pub id: VehicleId,
    /// Where it was at t = 0.
    pub start: Pose,
    /// Its speed, m/s.
    pub speed: f64,
    /// The formation it commands.
    pub formation: Arc<Formation>,
    /// The formation-change counter it sends.
    pub formation_seq: u32,
}

impl ScriptedLeader {
    /// A leader at `start` moving at `speed` commanding `formation`.
    pub fn new(start: Pose, speed: f64, formation: Formation) -> Self {
        Self {
            id: 0,
            start,
            speed,
            formation: Arc::new(formation),
            formation_seq: 0,
        }
    }

    /// Its pose at time `t`.
    pub fn pose_at(&self, t: f64) -> Pose {
        Pose::new(
            self.start.position + shoal_geom::heading_vector(self.start.heading) * self.speed * t,
            self.start.heading,
        )
    }

    /// Commands a new formation.
    pub fn command(&mut self, formation: Formation) {
        self.formation = Arc::new(formation);
        self.formation_seq += 1;
    }

    /// Its broadcast at time `t`.
    pub fn broadcast(&self, t: f64) -> Message {
        Message {
            from: self.id,
            sent_at_s: t,
            body: MessageBody::Leader(LeaderBroadcast {
                pose: self.pose_at(t),
                speed: self.speed,
                course: self.start.heading,
                formation: self.formation.clone(),
                formation_seq: self.formation_seq,
                arrived: false,
            }),
        }
    }
}

/// A point helper for tests: `p(x, y)`.
pub fn p(x: f64, y: f64) -> DVec2 {
    DVec2::new(x, y)
}
