//! The acoustic link between vehicles: each sender transmits at most once per period (the
//! paper's control software sends at a fixed frequency), every message reaches each other
//! vehicle after the latency unless it is lost or out of range. Deterministic for a seed.

use std::collections::VecDeque;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use shoal_behavior::Message;
use shoal_geom::DVec2;

use crate::scenario::{CommsConfig, Modem};

/// What decides whether a message is lost on its way to one recipient, and when it arrives:
/// independent losses, or bursts (a two-state Gilbert-Elliott channel per sender and recipient),
/// and a jitter on the latency that keeps the link first in, first out.
#[derive(Debug, Clone)]
struct Channel {
    config: CommsConfig,
    /// Each vehicle's modem, by id: a link is as lossy as its poorer end, as short as its
    /// shorter-ranged one.
    modems: Vec<Modem>,
    /// Whether any link loses messages or has a range (else no draw is made).
    draws: bool,
    /// Per sender and recipient (`from * vehicles + to`), whether the link is in a burst of
    /// losses; empty without bursts.
    in_burst: Vec<bool>,
    vehicles: usize,
    /// The latest delivery time handed out, s: a later message never arrives before it.
    latest_delivery_s: f64,
}

impl Channel {
    fn new(config: CommsConfig, modems: Vec<Modem>) -> Self {
        let vehicles = modems.len();
        Self {
            config,
            draws: modems
                .iter()
                .any(|m| m.loss_probability > 0.0 || m.range_m.is_some()),
            modems,
            in_burst: if config.burst_length.is_some() {
                vec![false; vehicles * vehicles]
            } else {
                Vec::new()
            },
            vehicles,
            latest_delivery_s: f64::NEG_INFINITY,
        }
    }

    /// How long `from` waits between two messages, s.
    fn period_s(&self, from: usize) -> f64 {
        self.modems
            .get(from)
            .map_or(self.config.period_s, |m| m.period_s)
    }

    /// Whether `to` is within reach of `from`'s messages.
    fn reaches(&self, from: usize, to: usize, positions: &[DVec2]) -> bool {
        let range = match (self.modems.get(from), self.modems.get(to)) {
            (Some(a), Some(b)) => a.link(b).1,
            _ => self.config.range_m,
        };
        range.is_none_or(|r| positions[from].distance(positions[to]) <= r)
    }

    /// Whether a message from `from` to `to` is lost to the channel (range and blackouts
    /// aside): one draw, when there are losses at all.
    fn loses(&mut self, from: usize, to: usize, rng: &mut ChaCha8Rng) -> bool {
        let p = match (self.modems.get(from), self.modems.get(to)) {
            (Some(a), Some(b)) => a.link(b).0,
            _ => self.config.loss_probability,
        };
        if p <= 0.0 {
            return false;
        }
        let Some(length) = self.config.burst_length else {
            return rng.random_bool(p);
        };
        // A burst lasts `length` messages on average; bursts start as often as keeps the
        // long-run loss at `p` (validation keeps the rate a probability).
        let Some(state) = self.in_burst.get_mut(from * self.vehicles + to) else {
            return rng.random_bool(p);
        };
        let leave = 1.0 / length;
        let enter = if p < 1.0 {
            (p * leave / (1.0 - p)).min(1.0)
        } else {
            1.0
        };
        *state = if *state {
            !rng.random_bool(leave.clamp(0.0, 1.0)) || p >= 1.0
        } else {
            rng.random_bool(enter)
        };
        *state
    }

    /// When a message sent at `now_s` arrives: after the latency and a jitter drawn for the
    /// transmission, never before the one sent before it.
    fn delivery(&mut self, now_s: f64, rng: &mut ChaCha8Rng) -> f64 {
        let mut at = now_s + self.config.latency_s;
        if self.config.jitter_s > 0.0 {
            at += self.config.jitter_s * rng.random::<f64>();
            at = at.max(self.latest_delivery_s);
        }
        self.latest_delivery_s = at;
        at
    }
}

/// One transmission, heard by every other vehicle but those in `missed`.
#[derive(Debug, Clone)]
struct Broadcast {
    deliver_at_s: f64,
    message: Message,
    /// The vehicles that lost it or were out of range, by id (empty when none did).
    missed: Vec<usize>,
}

/// Messages in flight and each sender's last transmission.
#[derive(Debug, Clone)]
pub struct Comms {
    channel: Channel,
    last_sent_s: Vec<f64>,
    /// Every transmission not yet delivered to every recipient, in the order sent. Every message
    /// takes the same latency, so that is also the order they arrive in. Each is kept once, not
    /// once per recipient: with a thousand vehicles, copying each message for each recipient was
    /// most of a tick.
    in_flight: VecDeque<Broadcast>,
    /// The sequence number of `in_flight`'s front.
    first_seq: u64,
    /// Per recipient, the sequence number of the first transmission it has not been handed yet.
    next_seq: Vec<u64>,
    sent: u64,
    lost: u64,
}

impl Comms {
    /// A link among vehicles with these modems (by id).
    pub fn new(config: CommsConfig, modems: Vec<Modem>) -> Self {
        let vehicles = modems.len();
        Self {
            channel: Channel::new(config, modems),
            last_sent_s: vec![f64::NEG_INFINITY; vehicles],
            in_flight: VecDeque::new(),
            first_seq: 0,
            next_seq: vec![0; vehicles],
            sent: 0,
            lost: 0,
        }
    }

    /// Offers the messages a vehicle produced at `now_s`; its latest one goes out if the sender's
    /// period has passed, the rest are superseded. A vehicle whose entry in `down` is true has
    /// no link (a blackout): what it sends, and what is sent to it, is lost.
    pub fn send(
        &mut self,
        now_s: f64,
        messages: &mut Vec<Message>,
        positions: &[DVec2],
        down: &[bool],
        rng: &mut ChaCha8Rng,
    ) {
        let Some(message) = messages.pop() else {
            return;
        };
        messages.clear();
        let from = message.from;
        if from >= self.last_sent_s.len()
            || now_s - self.last_sent_s[from] < self.channel.period_s(from) - 1e-9
        {
            return;
        }
        self.last_sent_s[from] = now_s;
        let recipients = positions.len().min(self.next_seq.len());
        let mut missed = Vec::new();
        let is_down = |id: usize| down.get(id).copied().unwrap_or(false);
        // One loss draw per recipient, in id order, whether or not it is in range or its link is
        // down (so a blackout leaves the other draws as they were).
        if self.channel.draws || down.iter().any(|&d| d) {
            for to in 0..recipients {
                if to == from {
                    continue;
                }
                let in_range = self.channel.reaches(from, to, positions);
                let lost = self.channel.loses(from, to, rng);
                if !in_range || lost || is_down(from) || is_down(to) {
                    missed.push(to);
                }
            }
        }
        self.sent += recipients.saturating_sub(usize::from(from < recipients)) as u64;
        self.lost += missed.len() as u64;
        self.in_flight.push_back(Broadcast {
            deliver_at_s: self.channel.delivery(now_s, rng),
            message,
            missed,
        });
    }

    /// Moves every message for `to` that has arrived by `now_s` into `inbox`, oldest first.
    pub fn deliver(&mut self, now_s: f64, to: usize, inbox: &mut Vec<Message>) {
        inbox.clear();
        let Some(&next) = self.next_seq.get(to) else {
            return;
        };
        let mut seq = next.max(self.first_seq);
        let start = ((seq - self.first_seq) as usize).min(self.in_flight.len());
        for b in self.in_flight.range(start..) {
            if b.deliver_at_s > now_s + 1e-9 {
                break;
            }
            seq += 1;
            if b.message.from != to && b.missed.binary_search(&to).is_err() {
                inbox.push(b.message.clone());
            }
        }
        self.next_seq[to] = seq;
        // The simulator hands out the mail in id order: after the last vehicle's, what every
        // recipient has been handed is dropped.
        if to + 1 == self.next_seq.len() {
            let done = self.next_seq.iter().copied().min().unwrap_or(seq);
            while self.first_seq < done && self.in_flight.pop_front().is_some() {
                self.first_seq += 1;
            }
        }
    }

    /// Messages offered to the link, per recipient.
    pub fn sent(&self) -> u64 {
        self.sent
    }

    /// Of those, how many were lost or out of range.
    pub fn lost(&self) -> u64 {
        self.lost
    }
}

/// The plain twin of [`Comms`]: one queue per recipient, each message copied into every
/// recipient's queue as it is sent.
#[cfg(test)]
mod plain {
    use super::*;

    #[derive(Debug)]
    pub(super) struct PerRecipient {
        channel: Channel,
        last_sent_s: Vec<f64>,
        in_flight: Vec<VecDeque<(f64, Message)>>,
        pub(super) sent: u64,
        pub(super) lost: u64,
    }

    impl PerRecipient {
        pub(super) fn new(config: CommsConfig, modems: Vec<Modem>) -> Self {
            let vehicles = modems.len();
            Self {
                channel: Channel::new(config, modems),
                last_sent_s: vec![f64::NEG_INFINITY; vehicles],
                in_flight: vec![VecDeque::new(); vehicles],
                sent: 0,
                lost: 0,
            }
        }

        pub(super) fn send(
            &mut self,
            now_s: f64,
            messages: &mut Vec<Message>,
            positions: &[DVec2],
            down: &[bool],
            rng: &mut ChaCha8Rng,
        ) {
            let Some(message) = messages.pop() else {
                return;
            };
            messages.clear();
            let from = message.from;
            if from >= self.last_sent_s.len()
                || now_s - self.last_sent_s[from] < self.channel.period_s(from) - 1e-9
            {
                return;
            }
            self.last_sent_s[from] = now_s;
            let mut arrivals = Vec::new();
            for to in 0..positions.len() {
                if to == from {
                    continue;
                }
                self.sent += 1;
                let in_range = self.channel.reaches(from, to, positions);
                let lost = self.channel.loses(from, to, rng);
                if !in_range || lost || down[from] || down[to] {
                    self.lost += 1;
                    continue;
                }
                arrivals.push(to);
            }
            let at = self.channel.delivery(now_s, rng);
            for to in arrivals {
                self.in_flight[to].push_back((at, message.clone()));
            }
        }

        pub(super) fn deliver(&mut self, now_s: f64, to: usize, inbox: &mut Vec<Message>) {
            inbox.clear();
            let queue = &mut self.in_flight[to];
            while queue.front().is_some_and(|m| m.0 <= now_s + 1e-9) {
                if let Some(m) = queue.pop_front() {
                    inbox.push(m.1);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::plain::PerRecipient;
    use super::*;
    use proptest::prelude::*;
    use rand::SeedableRng;
    use shoal_behavior::{MemberState, MessageBody};
    use shoal_geom::Pose;

    proptest! {
        /// Over decisions in which every vehicle is handed its mail, decides and sends (the
        /// simulator's order), the shared log hands out exactly what one queue per recipient
        /// does, and counts the same.
        #[test]
        fn the_shared_log_delivers_what_one_queue_per_recipient_does(
            positions in prop::collection::vec((-300.0..300.0f64, -300.0..300.0f64), 1..12),
            period_s in 0.0..2.0f64,
            latency_s in 0.0..3.0f64,
            loss_probability in prop::sample::select(vec![0.0, 0.1, 0.5, 1.0]),
            range_m in prop::option::of(10.0..400.0f64),
            decisions in 1usize..30,
            seed in 0u64..1000,
            down_mask in 0u32..4096,
            jitter_s in prop::sample::select(vec![0.0, 0.4, 3.0]),
            burst_length in prop::option::of(1.0..20.0f64),
            own in prop::collection::vec(
                prop::option::of((0.0..3.0f64, prop::sample::select(vec![0.0, 0.3, 1.0]),
                    prop::option::of(10.0..400.0f64))),
                12,
            ),
        ) {
            let config = CommsConfig {
                period_s,
                latency_s,
                loss_probability,
                range_m,
                jitter_s,
                burst_length,
            };
            let n = positions.len();
            let positions: Vec<DVec2> = positions.iter().map(|&(x, y)| DVec2::new(x, y)).collect();
            // Some vehicles with modems of their own.
            let modems: Vec<Modem> = own[..n]
                .iter()
                .map(|o| o.map_or(config.modem(), |(period_s, loss_probability, range_m)| Modem {
                    period_s,
                    loss_probability,
                    range_m,
                }))
                .collect();
            let (mut shared, mut plain) =
                (Comms::new(config, modems.clone()), PerRecipient::new(config, modems));
            let (mut rng_a, mut rng_b) =
                (ChaCha8Rng::seed_from_u64(seed), ChaCha8Rng::seed_from_u64(seed));
            let (mut inbox_a, mut inbox_b) = (Vec::new(), Vec::new());
            // Some links down for the first half of the decisions (a blackout).
            let blackout: Vec<bool> = (0..n).map(|i| down_mask & (1 << i) != 0).collect();
            let up = vec![false; n];
            for k in 0..decisions {
                let down = if 2 * k < decisions { &blackout } else { &up };
                let now_s = 0.5 * k as f64;
                for id in 0..n {
                    shared.deliver(now_s, id, &mut inbox_a);
                    plain.deliver(now_s, id, &mut inbox_b);
                    prop_assert_eq!(&inbox_a, &inbox_b, "vehicle {} at {} s", id, now_s);
                    let message = Message {
                        from: id,
                        sent_at_s: now_s,
                        body: MessageBody::Member(MemberState {
                            pose: Pose { position: positions[id], heading: 0.0 },
                            speed: k as f64,
                        }),
                    };
                    shared.send(now_s, &mut vec![message.clone()], &positions, down, &mut rng_a);
                    plain.send(now_s, &mut vec![message], &positions, down, &mut rng_b);
                }
            }
            prop_assert_eq!((shared.sent(), shared.lost()), (plain.sent, plain.lost));
        }
    }

    fn config(loss_probability: f64, burst_length: Option<f64>, jitter_s: f64) -> CommsConfig {
        CommsConfig {
            period_s: 1.0,
            latency_s: 0.2,
            loss_probability,
            range_m: None,
            jitter_s,
            burst_length,
        }
    }

    /// Bursts of losses last `burst_length` messages on average, and the link loses
    /// `loss_probability` of its messages in the long run; independent losses come in runs of
    /// 1 / (1 - p).
    #[test]
    fn bursts_have_their_mean_length_and_keep_the_loss_rate() {
        for (p, length) in [
            (0.3, Some(5.0)),
            (0.1, Some(1.0)),
            (0.5, Some(20.0)),
            (0.3, None),
        ] {
            let mut channel = Channel::new(
                config(p, length, 0.0),
                vec![config(p, length, 0.0).modem(); 2],
            );
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let n = 400_000;
            let losses: Vec<bool> = (0..n).map(|_| channel.loses(0, 1, &mut rng)).collect();
            let lost = losses.iter().filter(|&&l| l).count() as f64;
            let runs = losses.windows(2).filter(|w| w[1] && !w[0]).count() as f64;
            let rate = lost / n as f64;
            let mean_run = lost / runs;
            let expected = length.unwrap_or(1.0 / (1.0 - p));
            assert!((rate - p).abs() < 0.01, "p {p}: rate {rate}");
            assert!(
                (mean_run / expected - 1.0).abs() < 0.05,
                "p {p}, {length:?}: runs of {mean_run}"
            );
        }
    }

    /// A jitter delays each transmission by up to `jitter_s` past the latency, and a message
    /// never arrives before the one sent before it.
    #[test]
    fn jitter_delays_within_its_bound_and_keeps_the_order() {
        let mut channel = Channel::new(config(0.0, None, 3.0), vec![Modem::default(); 2]);
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut last = f64::NEG_INFINITY;
        let mut spread: f64 = 0.0;
        for k in 0..10_000 {
            let now = k as f64;
            let at = channel.delivery(now, &mut rng);
            assert!(
                at >= last && at >= now + 0.2 && at <= now + 3.2,
                "{now}: {at}"
            );
            spread = spread.max(at - now - 0.2);
            last = at;
        }
        assert!(spread > 2.9, "{spread}");
        let mut plain = Channel::new(config(0.0, None, 0.0), vec![Modem::default(); 2]);
        assert_eq!(plain.delivery(7.0, &mut rng), 7.2);
    }
}
