//! The latest state report of every other vehicle, and the leader's latest broadcast.
//! (shoal-behavior keeps its own roster private, so the baselines keep theirs.)

use shoal_behavior::{
    LeaderBroadcast, MemberState, Message, MessageBody, Neighbour, VehicleId, extrapolate,
};
use shoal_geom::{DVec2, Pose};

/// What a vehicle has heard from the others.
#[derive(Debug, Clone, Default)]
pub(crate) struct Roster {
    members: Vec<(VehicleId, f64, MemberState)>,
    leader: Option<(f64, LeaderBroadcast)>,
}

impl Roster {
    /// Absorbs one message; older news than what is kept is dropped. Only broadcasts from
    /// `leader` count as the leader's.
    pub(crate) fn absorb(&mut self, message: &Message, leader: Option<VehicleId>) {
        match &message.body {
            MessageBody::Member(state) => {
                let t = message.sent_at_s;
                match self
                    .members
                    .iter_mut()
                    .find(|(id, _, _)| *id == message.from)
                {
                    Some(entry) if entry.1 <= t => *entry = (message.from, t, *state),
                    Some(_) => {}
                    None => self.members.push((message.from, t, *state)),
                }
            }
            MessageBody::Leader(broadcast) if Some(message.from) == leader => {
                if self
                    .leader
                    .as_ref()
                    .is_none_or(|(t, _)| *t <= message.sent_at_s)
                {
                    self.leader = Some((message.sent_at_s, broadcast.clone()));
                }
            }
            MessageBody::Leader(_) => {}
        }
    }

    /// The leader's pose dead-reckoned to `now_s` (a stopped leader stays put), with its
    /// broadcast.
    pub(crate) fn leader_now(&self, now_s: f64) -> Option<(Pose, &LeaderBroadcast)> {
        let (sent, broadcast) = self.leader.as_ref()?;
        let speed = if broadcast.arrived {
            0.0
        } else {
            broadcast.speed
        };
        Some((
            extrapolate(&broadcast.track_pose(), speed, now_s - sent),
            broadcast,
        ))
    }

    /// Every other member's dead-reckoned position at `now_s`, except those in `skip`, appended
    /// to `out`.
    pub(crate) fn member_positions(&self, now_s: f64, skip: &[VehicleId], out: &mut Vec<DVec2>) {
        out.extend(
            self.members
                .iter()
                .filter(|(id, _, _)| !skip.contains(id))
                .map(|(_, t, s)| extrapolate(&s.pose, s.speed, now_s - t).position),
        );
    }

    /// Every other member's dead-reckoned position and reported velocity at `now_s`, except
    /// those in `skip`, appended to `out`.
    pub(crate) fn member_neighbours(
        &self,
        now_s: f64,
        skip: &[VehicleId],
        out: &mut Vec<Neighbour>,
    ) {
        out.extend(
            self.members
                .iter()
                .filter(|(id, _, _)| !skip.contains(id))
                .map(|(_, t, s)| {
                    Neighbour::moving(&extrapolate(&s.pose, s.speed, now_s - t), s.speed)
                }),
        );
    }
}
