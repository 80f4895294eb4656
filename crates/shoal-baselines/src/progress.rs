//! Failure detection for the potential-field pilots: no progress toward a fixed goal over a time
//! window (oscillation in a local minimum), or a force that stays near zero away from the goal.

use std::collections::VecDeque;

/// Watches the distance to the goal over time.
#[derive(Debug, Clone, Default)]
pub(crate) struct ProgressMonitor {
    samples: VecDeque<(f64, f64)>,
    stalled_since: Option<f64>,
}

/// The thresholds of [`ProgressMonitor::update`].
#[derive(Debug, Clone, Copy)]
pub(crate) struct ProgressLimits {
    /// Window length, s; infinite disables the progress test.
    pub(crate) window_s: f64,
    /// Least decrease of the distance to the goal over the window, m.
    pub(crate) min_progress: f64,
    /// How long a vanishing force may last, s.
    pub(crate) stall_s: f64,
}

impl ProgressMonitor {
    /// Records the distance to the goal at `now_s` and whether the force vanished; says whether
    /// the vehicle is stuck.
    pub(crate) fn update(
        &mut self,
        now_s: f64,
        distance: f64,
        stalled: bool,
        limits: ProgressLimits,
    ) -> bool {
        if !(now_s.is_finite() && distance.is_finite()) {
            return false;
        }
        // Time going backwards (a reset simulation): start over.
        if self.samples.back().is_some_and(|(t, _)| *t > now_s) {
            self.samples.clear();
            self.stalled_since = None;
        }
        // An infinite window disables the progress test (a follower's slot moves).
        if limits.window_s.is_finite() {
            self.samples.push_back((now_s, distance));
        }
        let horizon = now_s - limits.window_s;
        while self.samples.len() >= 2 && self.samples[1].0 <= horizon {
            self.samples.pop_front();
        }
        let no_progress = self
            .samples
            .front()
            .is_some_and(|(t, d)| *t <= horizon && d - distance < limits.min_progress);
        if stalled {
            self.stalled_since.get_or_insert(now_s);
        } else {
            self.stalled_since = None;
        }
        let stalled_long = self
            .stalled_since
            .is_some_and(|t0| now_s - t0 >= limits.stall_s);
        no_progress || stalled_long
    }
}
