//! What vehicles tell each other (paper §2.2: the leader transmits its pose and the formation
//! parameters; followers report their state so that everyone can keep apart).

use std::sync::Arc;

use shoal_formation::Formation;
use shoal_geom::{DVec2, Pose};

use crate::separation::Neighbour;

/// A vehicle's index in its group: 0 is the leader in the proposed method.
pub type VehicleId = usize;

/// One message on the acoustic link.
#[derive(Debug, Clone, PartialEq)]
pub struct Message {
    /// Who sent it.
    pub from: VehicleId,
    /// When it was sent, s (simulation time).
    pub sent_at_s: f64,
    /// What it says.
    pub body: MessageBody,
}

/// The kinds of message.
#[derive(Debug, Clone, PartialEq)]
pub enum MessageBody {
    /// The leader's broadcast.
    Leader(LeaderBroadcast),
    /// Any other vehicle's state report.
    Member(MemberState),
}

/// The leader's broadcast: its pose and speed, the commanded formation, and whether it arrived.
/// Followers keep the positions as the leader's trajectory points (§2.4-4).
#[derive(Debug, Clone, PartialEq)]
pub struct LeaderBroadcast {
    /// The leader's pose when sent.
    pub pose: Pose,
    /// The leader's surge speed, m/s.
    pub speed: f64,
    /// The direction the leader makes good over ground, rad (its heading in still water): the
    /// formation's direction of travel, which its slots are laid out along.
    pub course: f64,
    /// The commanded formation (shared, cheap to clone).
    pub formation: Arc<Formation>,
    /// Increments at every formation-change command, so a follower knows a command is new.
    pub formation_seq: u32,
    /// Whether the leader has reached the goal and stopped.
    pub arrived: bool,
}

/// A vehicle's state report.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MemberState {
    /// Its pose when sent.
    pub pose: Pose,
    /// Its surge speed, m/s.
    pub speed: f64,
}

impl LeaderBroadcast {
    /// The leader's position and direction of travel (its course over ground): the pose the
    /// formation's slots are laid out from.
    pub fn track_pose(&self) -> Pose {
        Pose {
            position: self.pose.position,
            heading: self.course,
        }
    }
}

/// How old a report may be and still say where a vehicle is, s: dead reckoning is carried no
/// further ([`extrapolate`]), and an older report no longer masks the sonar's returns near it
/// (the vehicle may be anywhere near; its returns are better seen as an obstacle).
pub const FRESH_REPORT_S: f64 = 10.0;

/// Where a vehicle that reported `pose` and `speed` `age_s` seconds ago is now, by dead
/// reckoning along its heading (capped at [`FRESH_REPORT_S`], beyond which the report is too
/// old to push).
pub fn extrapolate(pose: &Pose, speed: f64, age_s: f64) -> Pose {
    extrapolate_along(pose, shoal_geom::heading_vector(pose.heading), speed, age_s)
}

/// [`extrapolate`] with the heading's unit vector `along` already known.
fn extrapolate_along(pose: &Pose, along: DVec2, speed: f64, age_s: f64) -> Pose {
    let age = if age_s.is_finite() {
        age_s.clamp(0.0, FRESH_REPORT_S)
    } else {
        0.0
    };
    Pose {
        position: pose.position + along * (speed * age),
        heading: pose.heading,
    }
}

/// A report kept in the roster: when it was sent, the state, and the unit vector of its heading
/// (worked out once per report, not at every decision for every member).
#[derive(Debug, Clone, Copy)]
struct Report {
    sent_at_s: f64,
    state: MemberState,
    along: DVec2,
}

impl Report {
    fn new(sent_at_s: f64, state: MemberState) -> Self {
        Self {
            sent_at_s,
            state,
            along: shoal_geom::heading_vector(state.pose.heading),
        }
    }

    fn at(&self, now_s: f64) -> Pose {
        extrapolate_along(
            &self.state.pose,
            self.along,
            self.state.speed,
            now_s - self.sent_at_s,
        )
    }
}

/// The latest report of each other vehicle, by sender; a vehicle not heard from for
/// `forget_after_s` is presumed lost and left out of every answer until it is heard again.
#[derive(Debug, Clone)]
pub(crate) struct Roster {
    /// In the order the senders were first heard from.
    latest: Vec<(VehicleId, Report)>,
    /// How long a silent vehicle is still counted, s.
    forget_after_s: f64,
    /// Each sender's place in `latest` plus one (0: not heard from), by id, for ids below
    /// [`Roster::INDEXED_IDS`]: a report is filed in constant time, not by a search through
    /// everyone heard from (which made each decision linear, and a step quadratic, in the size
    /// of the group). Larger ids, which no simulation gives, are searched for.
    place: Vec<u32>,
}

impl Default for Roster {
    fn default() -> Self {
        Self::forgetting_after(f64::INFINITY)
    }
}

impl Roster {
    /// Ids indexed directly (a simulation numbers its vehicles from 0, at most 1000).
    const INDEXED_IDS: usize = 1 << 16;

    /// A roster that presumes a vehicle lost after `forget_after_s` of silence.
    pub(crate) fn forgetting_after(forget_after_s: f64) -> Self {
        Self {
            latest: Vec::new(),
            forget_after_s,
            place: Vec::new(),
        }
    }

    /// The reports of the vehicles heard from within `forget_after_s` of `now_s`.
    fn heard(&self, now_s: f64) -> impl Iterator<Item = &(VehicleId, Report)> + '_ {
        let forget = self.forget_after_s;
        self.latest
            .iter()
            .filter(move |(_, r)| now_s - r.sent_at_s <= forget)
    }

    /// Keeps `state` if it is newer than what we have from `from`.
    pub(crate) fn absorb(&mut self, from: VehicleId, sent_at_s: f64, state: MemberState) {
        let known = if from < Self::INDEXED_IDS {
            self.place
                .get(from)
                .and_then(|&k| k.checked_sub(1))
                .map(|k| k as usize)
        } else {
            self.latest.iter().position(|(id, _)| *id == from)
        };
        match known {
            Some(k) => {
                let entry = &mut self.latest[k];
                if entry.1.sent_at_s <= sent_at_s {
                    *entry = (from, Report::new(sent_at_s, state));
                }
            }
            None => {
                if from < Self::INDEXED_IDS {
                    if self.place.len() <= from {
                        self.place.resize(from + 1, 0);
                    }
                    self.place[from] = self.latest.len() as u32 + 1;
                }
                self.latest.push((from, Report::new(sent_at_s, state)));
            }
        }
    }

    /// The dead-reckoned position at `now_s` of everyone but `me` whose report is fresh
    /// ([`FRESH_REPORT_S`]), into `out`: the vehicles whose returns are masked from the sonar.
    pub(crate) fn positions(&self, now_s: f64, me: VehicleId, out: &mut Vec<shoal_geom::DVec2>) {
        out.extend(
            self.heard(now_s)
                .filter(|(id, r)| *id != me && now_s - r.sent_at_s <= FRESH_REPORT_S)
                .map(|(_, r)| r.at(now_s).position),
        );
    }

    /// Each other vehicle's id and dead-reckoned position at `now_s`.
    pub(crate) fn members(
        &self,
        now_s: f64,
    ) -> impl Iterator<Item = (VehicleId, shoal_geom::DVec2)> + '_ {
        self.heard(now_s)
            .map(move |(id, r)| (*id, r.at(now_s).position))
    }

    /// Everyone's dead-reckoned position and reported velocity at `now_s`, except `me`, into
    /// `out`.
    pub(crate) fn neighbours(&self, now_s: f64, me: VehicleId, out: &mut Vec<Neighbour>) {
        out.extend(
            self.heard(now_s)
                .filter(|(id, _)| *id != me)
                .map(|(_, r)| Neighbour {
                    position: r.at(now_s).position,
                    velocity: r.along * r.state.speed,
                    keeps_course: false,
                }),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn state(x: f64) -> MemberState {
        MemberState {
            pose: Pose::new(shoal_geom::DVec2::new(x, 0.0), 0.0),
            speed: 0.0,
        }
    }

    /// A vehicle silent for `forget_after_s` is left out of every answer (presumed lost); one
    /// silent for longer than a fresh report is kept apart from but no longer masked.
    #[test]
    fn the_roster_forgets_the_silent_and_masks_only_the_fresh() {
        let mut roster = Roster::forgetting_after(60.0);
        roster.absorb(1, 0.0, state(1.0));
        roster.absorb(2, 30.0, state(2.0));
        let count = |roster: &Roster, now: f64| {
            let (mut positions, mut neighbours) = (Vec::new(), Vec::new());
            roster.positions(now, 9, &mut positions);
            roster.neighbours(now, 9, &mut neighbours);
            (
                positions.len(),
                neighbours.len(),
                roster.members(now).count(),
            )
        };
        assert_eq!(count(&roster, 5.0), (2, 2, 2));
        assert_eq!(count(&roster, 35.0), (1, 2, 2));
        assert_eq!(count(&roster, 60.0), (0, 2, 2));
        assert_eq!(count(&roster, 60.5), (0, 1, 1));
        assert_eq!(count(&roster, 91.0), (0, 0, 0));
        // Heard again, counted again.
        roster.absorb(1, 95.0, state(1.0));
        assert_eq!(count(&roster, 96.0), (1, 1, 1));
    }

    proptest! {
        /// The roster holds, for each sender, its newest report, in the order senders were
        /// first heard: the same as a search through a plain list, for small ids (indexed)
        /// and for ids beyond the index.
        #[test]
        fn the_roster_keeps_each_sender_s_newest_report(
            reports in prop::collection::vec(
                (prop_oneof![0usize..8, (Roster::INDEXED_IDS - 2)..(Roster::INDEXED_IDS + 2)], 0.0..100.0f64),
                0..60,
            ),
        ) {
            let mut roster = Roster::default();
            let mut plain: Vec<(VehicleId, f64, f64)> = Vec::new();
            for (k, &(from, sent)) in reports.iter().enumerate() {
                roster.absorb(from, sent, state(k as f64));
                match plain.iter_mut().find(|(id, _, _)| *id == from) {
                    Some(e) if e.1 <= sent => *e = (from, sent, k as f64),
                    Some(_) => {}
                    None => plain.push((from, sent, k as f64)),
                }
            }
            let held: Vec<(VehicleId, f64, f64)> = roster
                .latest
                .iter()
                .map(|(id, r)| (*id, r.sent_at_s, r.state.pose.position.x))
                .collect();
            prop_assert_eq!(held, plain);
        }
    }
}
