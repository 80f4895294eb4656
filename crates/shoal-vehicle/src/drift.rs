//! Drift compensation: the current triangle that turns a commanded course over ground into a
//! heading, and the current estimate it is solved with, taken from the vehicle's own navigation
//! data — its velocity over ground (a DVL's bottom track) and through the water (its water
//! track) — never from the true current.
//!
//! Equations, the choice of filter and bound, and sources: `docs/vehicle.md`, "Drift
//! compensation".

use shoal_geom::{DVec2, wrap_angle};

use crate::error::{ParamError, in_range, positive};
use crate::state::{TimeStep, VehicleState};

/// What a Doppler velocity log measures in its two modes, in the body frame (x forward, y to
/// port), m/s. Their difference is the water's velocity over ground.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DvlReading {
    /// Bottom track: the velocity over ground.
    pub over_ground_in_body: DVec2,
    /// Water track: the velocity through the water.
    pub through_water_in_body: DVec2,
}

impl DvlReading {
    /// A noiseless reading for a vehicle in `state` whose heading's unit vector is
    /// `heading_vector` ((cos, sin), as [`crate::Vehicle::heading_vector`] gives it), in water
    /// moving at `current_in_world` (m/s): bottom track is the state's velocity over ground,
    /// water track that velocity minus the current seen in the body frame.
    #[inline]
    pub fn perfect(state: &VehicleState, heading_vector: DVec2, current_in_world: DVec2) -> Self {
        let over_ground = state.nu.linear_in_body();
        // Rotate world -> body: by minus the heading.
        let body_from_world = DVec2::new(heading_vector.x, -heading_vector.y);
        let current_in_body = body_from_world.rotate(current_in_world);
        Self {
            over_ground_in_body: over_ground,
            through_water_in_body: over_ground - current_in_body,
        }
    }

    /// The current the two modes disagree by, body frame, m/s: over ground minus through water.
    #[inline]
    pub fn current_in_body(&self) -> DVec2 {
        self.over_ground_in_body - self.through_water_in_body
    }
}

/// What the heading loop needs to solve the current triangle.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct DriftEstimate {
    /// The estimated current (velocity of the water over ground), world frame, m/s.
    pub current_in_world: DVec2,
    /// Surge speed through the water, m/s (the latest water-track reading).
    pub speed_through_water: f64,
}

impl DriftEstimate {
    /// Still water: no current, so a course is steered as a heading.
    pub const STILL: Self = Self {
        current_in_world: DVec2::ZERO,
        speed_through_water: 0.0,
    };
}

/// The current estimate's low-pass filter: `c_hat' = (c_meas - c_hat) / T`, discretised
/// exactly for the step (`c_hat += (1 - exp(-dt/T)) (c_meas - c_hat)`), so its response does
/// not depend on the tick. It filters in the world frame, where the current is steady: in the
/// body frame the measurement rotates with every turn.
///
/// The first reading is taken as it is, so the estimate has no start-up transient; a reading
/// with a non-finite component is skipped (the estimate holds).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentEstimator {
    time_constant_s: f64,
    estimate: Option<DriftEstimate>,
    /// The step the filter's gain was last worked out for, s, and that gain.
    gain_for: (f64, f64),
}

impl CurrentEstimator {
    /// The filter's time constant in [`CurrentEstimator::default`], s. Long enough to average
    /// out a DVL's water-track noise (of the order of 1 cm/s a ping; 10 s of pings at 1-5 Hz
    /// bring it under 0.3 cm/s, a tenth of a degree of crab at cruise), short enough to follow a
    /// current that changes over minutes (Gauss-Markov correlation times of 100 s and more).
    pub const DEFAULT_TIME_CONSTANT_S: f64 = 10.0;

    /// A filter with time constant `time_constant_s` (> 0), holding no estimate yet.
    pub fn new(time_constant_s: f64) -> Result<Self, ParamError> {
        positive("time_constant_s", time_constant_s)?;
        Ok(Self {
            time_constant_s,
            estimate: None,
            gain_for: (f64::NAN, 0.0),
        })
    }

    /// The time constant, s.
    pub fn time_constant_s(&self) -> f64 {
        self.time_constant_s
    }

    /// The latest estimate; still water before the first reading.
    pub fn estimate(&self) -> DriftEstimate {
        self.estimate.unwrap_or(DriftEstimate::STILL)
    }

    /// Forgets the estimate.
    pub fn reset(&mut self) {
        self.estimate = None;
    }

    /// Takes in one reading made at heading `heading_vector` ((cos, sin)), `dt` after the
    /// previous one, and returns the new estimate.
    #[inline]
    pub fn update(
        &mut self,
        heading_vector: DVec2,
        reading: &DvlReading,
        dt: TimeStep,
    ) -> DriftEstimate {
        let measured = heading_vector.rotate(reading.current_in_body());
        let speed = reading.through_water_in_body.x;
        if !(measured.is_finite() && speed.is_finite()) {
            return self.estimate();
        }
        let current_in_world = match self.estimate {
            None => measured,
            Some(previous) => {
                let gain = self.gain(dt);
                previous.current_in_world + (measured - previous.current_in_world) * gain
            }
        };
        let estimate = DriftEstimate {
            current_in_world,
            speed_through_water: speed,
        };
        self.estimate = Some(estimate);
        estimate
    }

    /// `1 - exp(-dt/T)`, worked out again only when the step changes.
    #[inline]
    fn gain(&mut self, dt: TimeStep) -> f64 {
        let h = dt.seconds();
        if self.gain_for.0 != h {
            self.gain_for = (h, -(-h / self.time_constant_s).exp_m1());
        }
        self.gain_for.1
    }
}

impl Default for CurrentEstimator {
    /// Time constant [`CurrentEstimator::DEFAULT_TIME_CONSTANT_S`].
    fn default() -> Self {
        Self {
            time_constant_s: Self::DEFAULT_TIME_CONSTANT_S,
            estimate: None,
            gain_for: (f64::NAN, 0.0),
        }
    }
}

/// Bounds of the current triangle's solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CrabLimits {
    /// Largest crab angle |course - heading| the compensation steers, rad, in [0, pi/2] (0
    /// steers every course as a heading). Typical: 30 deg, well inside the forward sonar's
    /// 65 deg half-opening, so the course made good stays in view; it is a full compensation up
    /// to a cross current of half the speed through water.
    pub max_angle: f64,
    /// The triangle is solved with at least this speed through water, m/s (> 0), so that a
    /// vehicle starting, stopping or drifting astern gets a bounded, steady correction instead
    /// of one that swings with the sign of a near-zero speed. Typical: 0.5 (below it a
    /// REMUS-class rudder has little authority anyway).
    pub min_speed_through_water: f64,
}

impl CrabLimits {
    /// 30 deg, 0.5 m/s: for REMUS-class vehicles.
    pub fn remus100() -> Self {
        Self {
            max_angle: 30f64.to_radians(),
            min_speed_through_water: 0.5,
        }
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<(), ParamError> {
        in_range(
            "max_angle",
            self.max_angle,
            0.0,
            std::f64::consts::FRAC_PI_2,
            "must be in [0, pi/2]",
        )?;
        positive("min_speed_through_water", self.min_speed_through_water)?;
        Ok(())
    }
}

/// The current triangle (course = heading + crab angle, in Fossen's notation
/// `chi = psi + beta_c`): the heading whose velocity through the water, added to the current,
/// points along a desired course. With the course's unit vector `d`, the current's component
/// to port of it `c_perp = d x c`, and the speed through water `U_w`, the water velocity must
/// cancel `c_perp`: `U_w sin(psi - chi) = -c_perp`, so `psi = chi - asin(c_perp / U_w)`. The
/// crab angle `beta = asin(c_perp / U_w)` is bounded by [`CrabLimits::max_angle`]; a cross
/// current stronger than that (or than the vehicle) is compensated up to the bound and the
/// rest drifts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentTriangle {
    limits: CrabLimits,
    /// `sin(max_angle)`: the bound on `c_perp / U_w`.
    max_sin: f64,
}

impl CurrentTriangle {
    /// A triangle solver with validated `limits`.
    pub fn new(limits: CrabLimits) -> Result<Self, ParamError> {
        limits.validate()?;
        Ok(Self {
            limits,
            max_sin: limits.max_angle.sin(),
        })
    }

    /// The limits.
    pub fn limits(&self) -> &CrabLimits {
        &self.limits
    }

    /// The crab angle `course - heading`, rad, within ±`max_angle`: positive when the current
    /// sets the vehicle to port of its heading. 0 for a non-finite input.
    #[inline]
    pub fn crab_angle(
        &self,
        course: f64,
        current_in_world: DVec2,
        speed_through_water: f64,
    ) -> f64 {
        let (sin, cos) = course.sin_cos();
        let across = cos * current_in_world.y - sin * current_in_world.x;
        // `max` also replaces a NaN speed by the floor.
        let speed = speed_through_water.max(self.limits.min_speed_through_water);
        let ratio = across / speed;
        if ratio.is_nan() {
            return 0.0;
        }
        ratio.clamp(-self.max_sin, self.max_sin).asin()
    }

    /// The heading, rad in (-pi, pi], that makes good `course` (rad) in `current_in_world`
    /// (m/s) at `speed_through_water` (m/s). A non-finite course comes back non-finite (the
    /// autopilot then holds its heading).
    #[inline]
    pub fn heading_for_course(
        &self,
        course: f64,
        current_in_world: DVec2,
        speed_through_water: f64,
    ) -> f64 {
        wrap_angle(course - self.crab_angle(course, current_in_world, speed_through_water))
    }
}
