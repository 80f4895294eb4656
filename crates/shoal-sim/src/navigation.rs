//! What a vehicle's navigation tells its pilot of its own pose: the truth plus an error made of
//! a drift (a random walk, as dead reckoning accumulates between fixes), a fresh noise on every
//! fix and a constant compass error. Deterministic for a seed: the simulator draws every
//! vehicle's error from one stream, in vehicle order.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use shoal_geom::{DVec2, Pose, wrap_angle};

/// A vehicle's navigation error, validated (see the scenario's `navigation`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Navigation {
    /// Noise of each position fix, m (one standard deviation along each axis).
    pub position_sigma: f64,
    /// Intensity of the position's random walk, m/sqrt(s).
    pub drift: f64,
    /// Noise of each heading fix, rad (one standard deviation).
    pub heading_sigma: f64,
    /// The believed heading minus the true one, rad.
    pub heading_bias: f64,
}

impl Navigation {
    /// Whether it tells the true pose (no draws are made then).
    pub fn is_perfect(&self) -> bool {
        self.position_sigma == 0.0
            && self.drift == 0.0
            && self.heading_sigma == 0.0
            && self.heading_bias == 0.0
    }
}

/// One vehicle's navigation error as it evolves.
#[derive(Debug, Clone, Default)]
pub(crate) struct NavigationError {
    /// The random walk's displacement so far, m.
    drift: DVec2,
    /// When the walk was last advanced, s.
    walked_to_s: f64,
    /// The latest fix's time and its error (position, heading), so that every question at one
    /// time gets one answer.
    fix: Option<(f64, DVec2, f64)>,
}

impl NavigationError {
    /// The pose `nav` tells at `t` when the vehicle is at `truth`.
    pub(crate) fn believed<R: Rng + ?Sized>(
        &mut self,
        nav: &Navigation,
        t: f64,
        truth: &Pose,
        rng: &mut R,
    ) -> Pose {
        if nav.is_perfect() {
            return *truth;
        }
        let (offset, heading_error) = match self.fix {
            Some((at, offset, heading)) if at == t => (offset, heading),
            _ => {
                let mut normal = || -> f64 { StandardNormal.sample(rng) };
                let dt = (t - self.walked_to_s).max(0.0);
                if nav.drift > 0.0 && dt > 0.0 {
                    self.drift += DVec2::new(normal(), normal()) * (nav.drift * dt.sqrt());
                }
                self.walked_to_s = t;
                let noise = if nav.position_sigma > 0.0 {
                    DVec2::new(normal(), normal()) * nav.position_sigma
                } else {
                    DVec2::ZERO
                };
                let heading_noise = if nav.heading_sigma > 0.0 {
                    normal() * nav.heading_sigma
                } else {
                    0.0
                };
                let fix = (self.drift + noise, nav.heading_bias + heading_noise);
                self.fix = Some((t, fix.0, fix.1));
                fix
            }
        };
        Pose::new(
            truth.position + offset,
            wrap_angle(truth.heading + heading_error),
        )
    }

    /// The latest fix's heading error, rad (believed minus true): what the autopilot, steering
    /// by that compass, is off by.
    pub(crate) fn heading_error(&self) -> f64 {
        self.fix.map_or(0.0, |(_, _, h)| h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn a_perfect_navigation_tells_the_truth_and_draws_nothing() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let before = rng.clone();
        let truth = Pose::new(DVec2::new(3.0, 4.0), 1.0);
        let pose =
            NavigationError::default().believed(&Navigation::default(), 5.0, &truth, &mut rng);
        assert_eq!(pose, truth);
        assert_eq!(rng, before);
    }

    #[test]
    fn one_fix_per_time_and_a_drift_that_spreads_with_the_square_root_of_time() {
        let nav = Navigation {
            drift: 0.5,
            heading_bias: 0.1,
            ..Navigation::default()
        };
        let truth = Pose::new(DVec2::ZERO, 0.0);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut spread = 0.0;
        let runs = 400;
        for _ in 0..runs {
            let mut error = NavigationError::default();
            let mut pose = truth;
            for k in 1..=100 {
                let t = k as f64;
                pose = error.believed(&nav, t, &truth, &mut rng);
                assert_eq!(error.believed(&nav, t, &truth, &mut rng), pose);
            }
            assert!((pose.heading - 0.1).abs() < 1e-12);
            assert_eq!(error.heading_error(), 0.1);
            spread += pose.position.length_squared();
        }
        // Two axes of variance 0.25 × 100 s each: a mean square of 50 m².
        let mean_square = spread / runs as f64;
        assert!((40.0..60.0).contains(&mean_square), "{mean_square}");
    }
}
