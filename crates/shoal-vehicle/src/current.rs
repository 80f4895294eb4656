//! Ocean current: constant, or varying as a bounded first-order Gauss-Markov process
//! (Fossen 2021, Section 10.3), drawn from a seeded generator passed in by the caller.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use shoal_geom::{DVec2, heading_vector, wrap_angle};

use crate::error::{ParamError, finite, non_negative, positive};
use crate::state::TimeStep;

/// Gauss-Markov variation of the current's speed and direction around their means:
/// `x' = -mu x + w`, `w` white noise of intensity `sigma^2`, integrated exactly over each step
/// and then clamped to the bounds (so the current stays bounded however long the run).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussMarkov {
    /// Inverse correlation time of the speed deviation, 1/s (> 0). Typical: 0.01 (100 s).
    pub speed_mu: f64,
    /// Noise intensity of the speed deviation, (m/s)/sqrt(s) (>= 0). Typical: 0.01.
    pub speed_sigma: f64,
    /// Lowest current speed, m/s (>= 0). Typical: 0.
    pub speed_min: f64,
    /// Highest current speed, m/s (>= `speed_min`). Typical: mean + 0.3.
    pub speed_max: f64,
    /// Inverse correlation time of the direction deviation, 1/s (> 0). Typical: 0.01.
    pub direction_mu: f64,
    /// Noise intensity of the direction deviation, rad/sqrt(s) (>= 0). Typical: 0.01.
    pub direction_sigma: f64,
    /// Largest deviation of the direction from its mean either way, rad (>= 0). Typical: 0.5.
    pub direction_max_deviation: f64,
}

impl GaussMarkov {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("speed_mu", self.speed_mu)?;
        non_negative("speed_sigma", self.speed_sigma)?;
        non_negative("speed_min", self.speed_min)?;
        non_negative("speed_max", self.speed_max)?;
        if self.speed_max < self.speed_min {
            return Err(ParamError::OutOfRange {
                field: "speed_max",
                value: self.speed_max,
                reason: "must be >= speed_min",
            });
        }
        positive("direction_mu", self.direction_mu)?;
        non_negative("direction_sigma", self.direction_sigma)?;
        non_negative("direction_max_deviation", self.direction_max_deviation)?;
        Ok(())
    }
}

/// The ocean current: a mean speed and direction (the direction the water flows *to*, from +x
/// counter-clockwise), optionally varying.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Current {
    mean_speed: f64,
    mean_direction: f64,
    variation: Option<GaussMarkov>,
    speed_deviation: f64,
    direction_deviation: f64,
}

impl Current {
    /// No current.
    pub fn none() -> Self {
        Self {
            mean_speed: 0.0,
            mean_direction: 0.0,
            variation: None,
            speed_deviation: 0.0,
            direction_deviation: 0.0,
        }
    }

    /// A constant current of `speed` m/s (>= 0) flowing toward `direction` rad.
    pub fn constant(speed: f64, direction: f64) -> Result<Self, ParamError> {
        non_negative("speed", speed)?;
        finite("direction", direction)?;
        Ok(Self {
            mean_speed: speed,
            mean_direction: wrap_angle(direction),
            ..Self::none()
        })
    }

    /// A current varying around `speed` and `direction` as `variation` says; the mean speed
    /// must lie within `[speed_min, speed_max]`.
    pub fn gauss_markov(
        speed: f64,
        direction: f64,
        variation: GaussMarkov,
    ) -> Result<Self, ParamError> {
        let mut current = Self::constant(speed, direction)?;
        variation.validate()?;
        if speed < variation.speed_min || speed > variation.speed_max {
            return Err(ParamError::OutOfRange {
                field: "speed",
                value: speed,
                reason: "the mean speed must lie within [speed_min, speed_max]",
            });
        }
        current.variation = Some(variation);
        Ok(current)
    }

    /// Current speed now, m/s.
    pub fn speed(&self) -> f64 {
        self.mean_speed + self.speed_deviation
    }

    /// Direction the water flows toward now, rad in (-pi, pi].
    pub fn direction(&self) -> f64 {
        wrap_angle(self.mean_direction + self.direction_deviation)
    }

    /// The current's velocity in the world frame, m/s: what [`crate::Vehicle::step`] takes.
    pub fn velocity(&self) -> DVec2 {
        self.speed() * heading_vector(self.direction())
    }

    /// Advances the variation by `dt`, drawing from `rng`. A constant current ignores the call
    /// (and draws nothing).
    pub fn step<R: Rng + ?Sized>(&mut self, rng: &mut R, dt: TimeStep) {
        let Some(gm) = self.variation else { return };
        let h = dt.seconds();
        let speed = ou_step(self.speed_deviation, gm.speed_mu, gm.speed_sigma, h, rng);
        self.speed_deviation =
            (self.mean_speed + speed).clamp(gm.speed_min, gm.speed_max) - self.mean_speed;
        let dir = ou_step(
            self.direction_deviation,
            gm.direction_mu,
            gm.direction_sigma,
            h,
            rng,
        );
        self.direction_deviation =
            dir.clamp(-gm.direction_max_deviation, gm.direction_max_deviation);
    }
}

/// Exact discretisation of `x' = -mu x + w` over `h`.
fn ou_step<R: Rng + ?Sized>(x: f64, mu: f64, sigma: f64, h: f64, rng: &mut R) -> f64 {
    let decay = (-mu * h).exp();
    let std = sigma * ((1.0 - decay * decay) / (2.0 * mu)).sqrt();
    let w: f64 = StandardNormal.sample(rng);
    decay * x + std * w
}
