//! Formation recovery time (paper §3.2.1).

use crate::error::{FormationError, finite, positive};

/// The paper's recovery threshold: the formation has recovered once delta < 7.5 m.
pub const DEFAULT_RECOVERY_THRESHOLD: f64 = 7.5;

/// Measures formation recovery times (paper §3.2.1): the time from the moment the last vehicle
/// ends obstacle avoidance until the formation deviation delta falls below a threshold.
///
/// Fed once per tick with [`RecoveryTracker::update`]. Exactly:
/// - The clock starts at the first tick with `any_vehicle_avoiding == false` that follows a tick
///   with `true` (the falling edge); its `t` is the start time. A run that starts without
///   avoidance has no edge until some vehicle has avoided.
/// - On every tick without avoidance while the clock runs (the falling-edge tick included), if
///   `delta < threshold` the episode completes with recovery time `t − start` (0 when delta is
///   already below the threshold at the edge) and the clock stops.
/// - If avoidance starts again before recovery, the running clock is discarded and restarts at
///   the next falling edge (one episode, measured from the last end of avoidance).
/// - An episode still running when the feed stops has not recovered: [`RecoveryTracker::pending`]
///   says since when.
#[derive(Clone, Debug, PartialEq)]
pub struct RecoveryTracker {
    threshold: f64,
    previous_t: Option<f64>,
    was_avoiding: bool,
    clock_start: Option<f64>,
    times: Vec<f64>,
}

impl Default for RecoveryTracker {
    /// A tracker with the paper's threshold, [`DEFAULT_RECOVERY_THRESHOLD`].
    fn default() -> Self {
        Self::with_valid_threshold(DEFAULT_RECOVERY_THRESHOLD)
    }
}

impl RecoveryTracker {
    /// A tracker that counts the formation as recovered once delta < `threshold` m
    /// (finite, > 0; the paper uses 7.5 m).
    pub fn new(threshold: f64) -> Result<Self, FormationError> {
        positive("threshold", threshold).map(Self::with_valid_threshold)
    }

    fn with_valid_threshold(threshold: f64) -> Self {
        Self {
            threshold,
            previous_t: None,
            was_avoiding: false,
            clock_start: None,
            times: Vec::new(),
        }
    }

    /// The recovery threshold on delta, m.
    pub fn threshold(&self) -> f64 {
        self.threshold
    }

    /// Feeds one tick: the time `t` (s, non-decreasing), whether any vehicle is avoiding an
    /// obstacle now, and the current formation deviation `delta` (m). Returns the recovery time
    /// (s) if an episode completed on this tick.
    ///
    /// Errors (the tracker is left unchanged): non-finite `t` or `delta`, or `t` earlier than the
    /// previous tick's.
    pub fn update(
        &mut self,
        t: f64,
        any_vehicle_avoiding: bool,
        delta: f64,
    ) -> Result<Option<f64>, FormationError> {
        finite("t", t)?;
        finite("delta", delta)?;
        if let Some(previous) = self.previous_t
            && t < previous
        {
            return Err(FormationError::TimeWentBackwards { t, previous });
        }
        self.previous_t = Some(t);

        let falling_edge = self.was_avoiding && !any_vehicle_avoiding;
        self.was_avoiding = any_vehicle_avoiding;
        if any_vehicle_avoiding {
            self.clock_start = None;
            return Ok(None);
        }
        if falling_edge {
            self.clock_start = Some(t);
        }
        match self.clock_start {
            Some(start) if delta < self.threshold => {
                let recovery = t - start;
                self.times.push(recovery);
                self.clock_start = None;
                Ok(Some(recovery))
            }
            _ => Ok(None),
        }
    }

    /// Every completed episode's recovery time, s, in order.
    pub fn recovery_times(&self) -> &[f64] {
        &self.times
    }

    /// The latest completed recovery time, s.
    pub fn last(&self) -> Option<f64> {
        self.times.last().copied()
    }

    /// When the running, not yet recovered episode started (the time of its falling edge), s;
    /// `None` when no clock runs.
    pub fn pending(&self) -> Option<f64> {
        self.clock_start
    }

    /// The mean of the completed recovery times, s; `None` before the first.
    pub fn mean(&self) -> Option<f64> {
        (!self.times.is_empty()).then(|| self.times.iter().sum::<f64>() / self.times.len() as f64)
    }
}
