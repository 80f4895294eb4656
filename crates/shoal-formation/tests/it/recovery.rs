//! Formation recovery time (paper §3.2.1).

use shoal_formation::{DEFAULT_RECOVERY_THRESHOLD, FormationError, RecoveryTracker};

/// Feeds `(t, avoiding, delta)` ticks, returning what each tick reported.
fn feed(tracker: &mut RecoveryTracker, ticks: &[(f64, bool, f64)]) -> Vec<Option<f64>> {
    ticks
        .iter()
        .map(|&(t, avoiding, delta)| tracker.update(t, avoiding, delta).unwrap())
        .collect()
}

/// One tick per second from `from` to `to` inclusive.
fn seconds(from: u32, to: u32, avoiding: bool, delta: f64) -> Vec<(f64, bool, f64)> {
    (from..=to)
        .map(|t| (f64::from(t), avoiding, delta))
        .collect()
}

#[test]
fn recovery_runs_from_the_end_of_avoidance_until_delta_drops_below_the_threshold() {
    let mut r = RecoveryTracker::default();
    assert_eq!(r.threshold(), DEFAULT_RECOVERY_THRESHOLD);
    feed(&mut r, &seconds(0, 9, true, 12.0));
    assert_eq!(r.pending(), None);
    let reports = feed(&mut r, &seconds(10, 17, false, 9.0));
    assert!(reports.iter().all(Option::is_none));
    assert_eq!(r.pending(), Some(10.0));
    assert_eq!(r.update(18.0, false, 7.0).unwrap(), Some(8.0));
    assert_eq!(r.recovery_times(), [8.0]);
    assert_eq!(r.last(), Some(8.0));
    assert_eq!(r.pending(), None);
    // Once recovered, later low deviation reports nothing more.
    feed(&mut r, &seconds(19, 30, false, 1.0));
    assert_eq!(r.recovery_times(), [8.0]);
}

#[test]
fn avoidance_before_recovery_restarts_the_clock_at_the_next_falling_edge() {
    let mut r = RecoveryTracker::default();
    feed(&mut r, &seconds(0, 9, true, 12.0));
    feed(&mut r, &seconds(10, 13, false, 10.0));
    assert_eq!(r.pending(), Some(10.0));
    feed(&mut r, &seconds(14, 19, true, 10.0));
    assert_eq!(r.pending(), None, "the clock stops while a vehicle avoids");
    feed(&mut r, &seconds(20, 24, false, 8.0));
    assert_eq!(r.pending(), Some(20.0));
    assert_eq!(r.update(25.0, false, 5.0).unwrap(), Some(5.0));
    assert_eq!(
        r.recovery_times(),
        [5.0],
        "one episode, measured from the last end"
    );
}

#[test]
fn episodes_are_recorded_in_order_and_averaged() {
    let mut r = RecoveryTracker::default();
    let mut ticks = seconds(0, 4, true, 9.0);
    ticks.extend(seconds(5, 7, false, 9.0));
    ticks.push((8.0, false, 2.0)); // 3 s
    ticks.extend(seconds(9, 12, true, 9.0));
    ticks.push((13.0, false, 1.0)); // already recovered at the edge: 0 s
    feed(&mut r, &ticks);
    assert_eq!(r.recovery_times(), [3.0, 0.0]);
    assert_eq!(r.last(), Some(0.0));
    assert_eq!(r.mean(), Some(1.5));
}

#[test]
fn no_avoidance_means_no_episode() {
    let mut r = RecoveryTracker::default();
    feed(&mut r, &seconds(0, 20, false, 30.0));
    feed(&mut r, &seconds(21, 30, false, 0.0));
    assert!(r.recovery_times().is_empty());
    assert_eq!((r.last(), r.pending(), r.mean()), (None, None, None));
}

#[test]
fn threshold_is_strict_and_configurable() {
    let mut r = RecoveryTracker::new(2.0).unwrap();
    feed(&mut r, &[(0.0, true, 5.0), (1.0, false, 2.0)]);
    assert_eq!(
        r.pending(),
        Some(1.0),
        "delta == threshold is not recovered"
    );
    assert_eq!(r.update(1.5, false, 1.999).unwrap(), Some(0.5));
}

#[test]
fn an_unrecovered_episode_stays_pending() {
    let mut r = RecoveryTracker::default();
    feed(
        &mut r,
        &[(0.0, true, 20.0), (0.1, false, 20.0), (60.0, false, 8.0)],
    );
    assert_eq!(r.pending(), Some(0.1));
    assert!(r.recovery_times().is_empty());
}

#[test]
fn bad_ticks_are_errors_and_leave_the_tracker_unchanged() {
    let mut r = RecoveryTracker::default();
    feed(&mut r, &[(0.0, true, 20.0), (5.0, false, 20.0)]);
    let before = r.clone();
    assert_eq!(
        r.update(4.0, false, 1.0).unwrap_err(),
        FormationError::TimeWentBackwards {
            t: 4.0,
            previous: 5.0
        }
    );
    assert!(matches!(
        r.update(f64::NAN, false, 1.0),
        Err(FormationError::InvalidParameter { field: "t", .. })
    ));
    assert!(matches!(
        r.update(6.0, false, f64::INFINITY),
        Err(FormationError::InvalidParameter { field: "delta", .. })
    ));
    assert_eq!(r, before);
    // Equal times are allowed (two reports in one tick).
    assert_eq!(r.update(5.0, false, 1.0).unwrap(), Some(0.0));
}
