//! The acoustic link between vehicles: each sender transmits at most once per period (the
//! paper's control software sends at a fixed frequency), every message reaches each other
//! vehicle after the latency unless it is lost or out of range. Deterministic for a seed.

use std::collections::VecDeque;

use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use shoal_behavior::Message;
use shoal_geom::DVec2;

use crate::scenario::CommsConfig;

#[derive(Debug, Clone)]
struct InFlight {
    deliver_at_s: f64,
    message: Message,
}

/// Messages in flight and each sender's last transmission.
#[derive(Debug, Clone)]
pub struct Comms {
    config: CommsConfig,
    last_sent_s: Vec<f64>,
    /// Per recipient, its messages in the order they were sent. Every message takes the same
    /// latency, so that is also the order they arrive in, and a delivery looks only at the
    /// front of its recipient's queue (with one shared queue, each delivery scanned every
    /// message in flight: cubic in the number of vehicles).
    in_flight: Vec<VecDeque<InFlight>>,
    sent: u64,
    lost: u64,
}

impl Comms {
    /// A link among `vehicles` vehicles.
    pub fn new(config: CommsConfig, vehicles: usize) -> Self {
        Self {
            config,
            last_sent_s: vec![f64::NEG_INFINITY; vehicles],
            in_flight: vec![VecDeque::new(); vehicles],
            sent: 0,
            lost: 0,
        }
    }

    /// Offers the messages a vehicle produced at `now_s`; its latest one goes out if the sender's
    /// period has passed, the rest are superseded.
    pub fn send(
        &mut self,
        now_s: f64,
        messages: &mut Vec<Message>,
        positions: &[DVec2],
        rng: &mut ChaCha8Rng,
    ) {
        let Some(message) = messages.pop() else {
            return;
        };
        messages.clear();
        let from = message.from;
        if from >= self.last_sent_s.len()
            || now_s - self.last_sent_s[from] < self.config.period_s - 1e-9
        {
            return;
        }
        self.last_sent_s[from] = now_s;
        for to in 0..positions.len() {
            if to == from {
                continue;
            }
            self.sent += 1;
            let in_range = self
                .config
                .range_m
                .is_none_or(|r| positions[from].distance(positions[to]) <= r);
            let lost =
                self.config.loss_probability > 0.0 && rng.random_bool(self.config.loss_probability);
            if !in_range || lost {
                self.lost += 1;
                continue;
            }
            if let Some(queue) = self.in_flight.get_mut(to) {
                queue.push_back(InFlight {
                    deliver_at_s: now_s + self.config.latency_s,
                    message: message.clone(),
                });
            }
        }
    }

    /// Moves every message for `to` that has arrived by `now_s` into `inbox`, oldest first.
    pub fn deliver(&mut self, now_s: f64, to: usize, inbox: &mut Vec<Message>) {
        inbox.clear();
        let Some(queue) = self.in_flight.get_mut(to) else {
            return;
        };
        while queue
            .front()
            .is_some_and(|m| m.deliver_at_s <= now_s + 1e-9)
        {
            if let Some(m) = queue.pop_front() {
                inbox.push(m.message);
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
