//! How robots exchange bytes: the [`Transport`] trait and the deterministic
//! in-memory bus.

use rand::Rng;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::cell::RefCell;
use std::collections::VecDeque;
use std::rc::Rc;
use std::time::Instant;

/// One robot's link to the team. Messages are opaque signed envelopes; a
/// transport neither signs nor checks them.
pub trait Transport {
    /// Publishes this robot's state (every team member may hear it).
    fn publish_state(&mut self, bytes: Vec<u8>);
    /// Publishes a reading addressed to robot `to`.
    fn publish_reading(&mut self, to: u32, bytes: Vec<u8>);
    /// The next received message; waits until `deadline` at most (a
    /// transport without real time, like the in-memory bus, never waits).
    fn receive(&mut self, deadline: Option<Instant>) -> Option<Vec<u8>>;
}

/// A message in flight on the bus.
#[derive(Debug)]
struct InFlight {
    due: u64,
    to: usize,
    bytes: Vec<u8>,
}

#[derive(Debug)]
struct Bus {
    round: u64,
    loss: f64,
    delay_rounds: u64,
    rng: ChaCha8Rng,
    in_flight: VecDeque<InFlight>,
    inboxes: Vec<VecDeque<Vec<u8>>>,
    sent: u64,
    lost: u64,
    tap: Option<Vec<(usize, Vec<u8>)>>,
}

impl Bus {
    fn send(&mut self, to: usize, bytes: Vec<u8>) {
        self.sent += 1;
        if self.loss > 0.0 && self.rng.gen::<f64>() < self.loss {
            self.lost += 1;
            return;
        }
        let due = self.round + 1 + self.delay_rounds;
        self.in_flight.push_back(InFlight { due, to, bytes });
    }
}

/// The deterministic in-memory bus: a message published in round r is
/// delivered at the end of round `r + delay_rounds` (a round is one message
/// exchange of sync mode), or lost with probability `loss`, drawn from a
/// seeded generator in publication order, so a faulty run is reproducible.
#[derive(Clone, Debug)]
pub struct MemoryBus {
    inner: Rc<RefCell<Bus>>,
}

impl MemoryBus {
    /// A bus for `n` robots.
    pub fn new(n: usize, loss: f64, delay_rounds: u64, seed: u64) -> Self {
        MemoryBus {
            inner: Rc::new(RefCell::new(Bus {
                round: 0,
                loss,
                delay_rounds,
                rng: ChaCha8Rng::seed_from_u64(seed),
                in_flight: VecDeque::new(),
                inboxes: vec![VecDeque::new(); n],
                sent: 0,
                lost: 0,
                tap: None,
            })),
        }
    }

    /// Robot `id`'s endpoint.
    pub fn endpoint(&self, id: usize) -> MemoryEndpoint {
        MemoryEndpoint {
            bus: self.clone(),
            id,
        }
    }

    /// Ends a round: delivers every message that is due.
    pub fn end_round(&self) {
        let mut b = self.inner.borrow_mut();
        b.round += 1;
        let round = b.round;
        let mut keep = VecDeque::with_capacity(b.in_flight.len());
        while let Some(m) = b.in_flight.pop_front() {
            if m.due <= round {
                if let Some(tap) = b.tap.as_mut() {
                    tap.push((m.to, m.bytes.clone()));
                }
                b.inboxes[m.to].push_back(m.bytes);
            } else {
                keep.push_back(m);
            }
        }
        b.in_flight = keep;
    }

    /// Puts raw bytes straight into robot `to`'s inbox (an attacker on the bus).
    pub fn inject(&self, to: usize, bytes: Vec<u8>) {
        self.inner.borrow_mut().inboxes[to].push_back(bytes);
    }

    /// Starts recording every delivered message (an eavesdropper's view).
    pub fn start_tap(&self) {
        self.inner.borrow_mut().tap = Some(Vec::new());
    }

    /// The messages delivered since the last call: (recipient, bytes).
    pub fn take_tapped(&self) -> Vec<(usize, Vec<u8>)> {
        self.inner
            .borrow_mut()
            .tap
            .as_mut()
            .map(std::mem::take)
            .unwrap_or_default()
    }

    /// Messages sent and lost so far (one per receiver).
    pub fn traffic(&self) -> (u64, u64) {
        let b = self.inner.borrow();
        (b.sent, b.lost)
    }
}

/// One robot's end of a [`MemoryBus`].
#[derive(Debug)]
pub struct MemoryEndpoint {
    bus: MemoryBus,
    id: usize,
}

impl Transport for MemoryEndpoint {
    fn publish_state(&mut self, bytes: Vec<u8>) {
        let mut b = self.bus.inner.borrow_mut();
        let n = b.inboxes.len();
        for to in (0..n).filter(|&j| j != self.id) {
            b.send(to, bytes.clone());
        }
    }

    fn publish_reading(&mut self, to: u32, bytes: Vec<u8>) {
        let mut b = self.bus.inner.borrow_mut();
        if (to as usize) < b.inboxes.len() {
            b.send(to as usize, bytes);
        }
    }

    fn receive(&mut self, _deadline: Option<Instant>) -> Option<Vec<u8>> {
        self.bus.inner.borrow_mut().inboxes[self.id].pop_front()
    }
}
