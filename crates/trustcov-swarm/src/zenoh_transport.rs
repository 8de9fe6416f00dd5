//! The Zenoh transport: key expressions, loopback-only configuration,
//! liveliness tokens, and injected loss and delay.
//!
//! Key expressions of team T:
//! - `trustcov/T/robot/<i>/state`: robot i's state messages;
//! - `trustcov/T/robot/<i>/readings/<j>`: robot i's readings for robot j
//!   (only j subscribes);
//! - `trustcov/T/alive/<i>`: robot i's liveliness token (Zenoh removes it
//!   when the robot's session dies, e.g. when its process is killed).
//!
//! Every session has multicast and gossip scouting off and talks only to the
//! explicit endpoints given, which must be loopback (`tcp/127.0.0.1:PORT`,
//! `tcp/localhost:PORT`, `tcp/[::1]:PORT`) unless remote endpoints are
//! explicitly allowed.

use crate::config::FaultsSpec;
use crate::transport::Transport;
use crate::{input, SwarmError};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::VecDeque;
use std::sync::mpsc::{channel, Receiver, RecvTimeoutError};
use std::time::{Duration, Instant};
use zenoh::sample::SampleKind;
use zenoh::Wait;

/// Checks that `endpoint` is `tcp/HOST:PORT` and, unless `allow_remote`,
/// that HOST is a loopback address.
pub fn check_endpoint(endpoint: &str, allow_remote: bool) -> Result<(), SwarmError> {
    let rest = endpoint.strip_prefix("tcp/").ok_or_else(|| {
        input(format!(
            "endpoint `{endpoint}`: expected tcp/HOST:PORT, e.g. tcp/127.0.0.1:7447"
        ))
    })?;
    let (host, port) = rest
        .rsplit_once(':')
        .ok_or_else(|| input(format!("endpoint `{endpoint}`: missing :PORT")))?;
    port.parse::<u16>().map_err(|_| {
        input(format!(
            "endpoint `{endpoint}`: port `{port}` is not a number in 0-65535"
        ))
    })?;
    let host = host.trim_start_matches('[').trim_end_matches(']');
    let loopback = host == "localhost"
        || host
            .parse::<std::net::IpAddr>()
            .is_ok_and(|ip| ip.is_loopback());
    if !loopback && !allow_remote {
        return Err(input(format!(
            "endpoint `{endpoint}`: `{host}` is not a loopback address; pass --allow-remote to use it"
        )));
    }
    Ok(())
}

/// A Zenoh configuration: `mode` ("router", "peer" or "client"), listening
/// on `listen` and connecting to `connect`, with every kind of scouting off.
pub fn config(
    mode: &str,
    listen: &[String],
    connect: &[String],
) -> Result<zenoh::Config, SwarmError> {
    let mut c = zenoh::Config::default();
    let set = |c: &mut zenoh::Config, k: &str, v: String| {
        c.insert_json5(k, &v)
            .map_err(|e| SwarmError::Runtime(format!("zenoh config {k} = {v}: {e}")))
    };
    set(&mut c, "mode", format!("\"{mode}\""))?;
    set(&mut c, "scouting/multicast/enabled", "false".into())?;
    set(&mut c, "scouting/gossip/enabled", "false".into())?;
    set(
        &mut c,
        "listen/endpoints",
        serde_json::to_string(listen).unwrap_or_default(),
    )?;
    set(
        &mut c,
        "connect/endpoints",
        serde_json::to_string(connect).unwrap_or_default(),
    )?;
    set(&mut c, "metadata", "{ name: \"trustcov-swarm\" }".into()).ok();
    Ok(c)
}

/// Opens a session.
pub fn open(config: zenoh::Config) -> Result<zenoh::Session, SwarmError> {
    zenoh::open(config)
        .wait()
        .map_err(|e| SwarmError::Runtime(format!("cannot open the Zenoh session: {e}")))
}

/// A client session connected to the router at `endpoint`.
pub fn connect_client(endpoint: &str) -> Result<zenoh::Session, SwarmError> {
    open(config("client", &[], &[endpoint.to_string()])?)
}

/// What a robot's subscriptions deliver.
#[derive(Debug)]
enum Incoming {
    Message(Vec<u8>),
    Alive(u32, bool),
}

fn robot_id_after(key: &str, prefix: &str) -> Option<u32> {
    key.strip_prefix(prefix)?.split('/').next()?.parse().ok()
}

/// Robot `id`'s Zenoh transport (a client of the launcher's router).
pub struct ZenohTransport {
    session: zenoh::Session,
    prefix: String,
    rx: Receiver<Incoming>,
    _subscribers: Vec<zenoh::pubsub::Subscriber<()>>,
    _token: zenoh::liveliness::LivelinessToken,
    alive_events: VecDeque<(u32, bool)>,
    loss: f64,
    delay: Duration,
    jitter_ms: f64,
    rng: ChaCha8Rng,
    outbox: VecDeque<(Instant, String, Vec<u8>)>,
    /// Messages published (after loss).
    pub sent: u64,
    /// Messages dropped by the injected loss.
    pub lost: u64,
}

impl std::fmt::Debug for ZenohTransport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ZenohTransport")
            .field("prefix", &self.prefix)
            .finish_non_exhaustive()
    }
}

impl ZenohTransport {
    /// Connects robot `id` of `team` to `endpoint` with a session of its
    /// own (see [`ZenohTransport::attach`]).
    pub fn connect(
        team: &str,
        id: u32,
        endpoint: &str,
        faults: &FaultsSpec,
    ) -> Result<ZenohTransport, SwarmError> {
        let session = connect_client(endpoint)?;
        Self::attach(&session, team, id, faults)
    }

    /// Robot `id` of `team` on `session` (which several robots of one
    /// process may share: each has its own subscriptions, inbox and
    /// liveliness token): subscribes to the team's states, its own readings
    /// and the team's liveliness, and declares its liveliness token.
    /// `faults` injects loss and delay on sending.
    pub fn attach(
        session: &zenoh::Session,
        team: &str,
        id: u32,
        faults: &FaultsSpec,
    ) -> Result<ZenohTransport, SwarmError> {
        let session = session.clone();
        let prefix = format!("trustcov/{team}");
        let (tx, rx) = channel();
        let mut subs = Vec::new();
        let err = |e: zenoh::Error| SwarmError::Runtime(format!("zenoh: {e}"));
        for key in [
            format!("{prefix}/robot/*/state"),
            format!("{prefix}/robot/*/readings/{id}"),
        ] {
            let tx = tx.clone();
            subs.push(
                session
                    .declare_subscriber(key)
                    .callback(move |s| {
                        let _ = tx.send(Incoming::Message(s.payload().to_bytes().into_owned()));
                    })
                    .wait()
                    .map_err(err)?,
            );
        }
        let alive_prefix = format!("{prefix}/alive/");
        let tx2 = tx.clone();
        subs.push(
            session
                .liveliness()
                .declare_subscriber(format!("{prefix}/alive/*"))
                .history(true)
                .callback(move |s| {
                    if let Some(j) = robot_id_after(s.key_expr().as_str(), &alive_prefix) {
                        let _ = tx2.send(Incoming::Alive(j, s.kind() == SampleKind::Put));
                    }
                })
                .wait()
                .map_err(err)?,
        );
        let token = session
            .liveliness()
            .declare_token(format!("{prefix}/alive/{id}"))
            .wait()
            .map_err(err)?;
        Ok(ZenohTransport {
            session,
            prefix: format!("{prefix}/robot/{id}"),
            rx,
            _subscribers: subs,
            _token: token,
            alive_events: VecDeque::new(),
            loss: faults.loss,
            delay: Duration::from_secs_f64(faults.delay_ms / 1000.0),
            jitter_ms: faults.jitter_ms,
            rng: ChaCha8Rng::seed_from_u64(faults.seed ^ (u64::from(id) << 32)),
            outbox: VecDeque::new(),
            sent: 0,
            lost: 0,
        })
    }

    /// Liveliness changes seen so far: (robot, alive).
    pub fn take_alive_events(&mut self) -> Vec<(u32, bool)> {
        self.alive_events.drain(..).collect()
    }

    fn send(&mut self, key: String, bytes: Vec<u8>) {
        if self.loss > 0.0 && self.rng.gen::<f64>() < self.loss {
            self.lost += 1;
            return;
        }
        let jitter = if self.jitter_ms > 0.0 {
            Duration::from_secs_f64(self.rng.gen::<f64>() * self.jitter_ms / 1000.0)
        } else {
            Duration::ZERO
        };
        let delay = self.delay + jitter;
        if delay.is_zero() {
            self.put(&key, bytes);
        } else {
            self.outbox.push_back((Instant::now() + delay, key, bytes));
        }
    }

    fn put(&mut self, key: &str, bytes: Vec<u8>) {
        self.sent += 1;
        if let Err(e) = self.session.put(key, bytes).wait() {
            eprintln!("warning: zenoh put on {key} failed: {e}");
        }
    }

    /// Publishes the delayed messages that are due; the time of the next one.
    fn flush_due(&mut self) -> Option<Instant> {
        let now = Instant::now();
        let mut k = 0;
        while k < self.outbox.len() {
            if self.outbox[k].0 <= now {
                if let Some((_, key, bytes)) = self.outbox.remove(k) {
                    self.put(&key, bytes);
                }
            } else {
                k += 1;
            }
        }
        self.outbox.iter().map(|m| m.0).min()
    }

    /// Waits until every delayed message is out (at most `limit`).
    pub fn flush_all(&mut self, limit: Duration) {
        let end = Instant::now() + limit;
        while let Some(next) = self.flush_due() {
            if next > end {
                break;
            }
            std::thread::sleep(next.saturating_duration_since(Instant::now()));
        }
    }

    /// Closes the session (the liveliness token goes with it; with a shared
    /// session, the other robots' too).
    pub fn close(self) {
        let _ = self.session.close().wait();
    }

    /// Withdraws this robot's subscriptions and liveliness token, leaving a
    /// shared session open.
    pub fn detach(self) {
        let ZenohTransport {
            _subscribers,
            _token,
            ..
        } = self;
        for s in _subscribers {
            let _ = s.undeclare().wait();
        }
        let _ = _token.undeclare().wait();
    }
}

impl Transport for ZenohTransport {
    fn publish_state(&mut self, bytes: Vec<u8>) {
        let key = format!("{}/state", self.prefix);
        self.send(key, bytes);
    }

    fn publish_reading(&mut self, to: u32, bytes: Vec<u8>) {
        let key = format!("{}/readings/{to}", self.prefix);
        self.send(key, bytes);
    }

    fn receive(&mut self, deadline: Option<Instant>) -> Option<Vec<u8>> {
        loop {
            let next_out = self.flush_due();
            // Without a deadline, never block.
            let wake = deadline.map(|d| next_out.map_or(d, |o| d.min(o)));
            let got = match wake {
                None => self.rx.try_recv().map_err(|_| RecvTimeoutError::Timeout),
                Some(w) => self
                    .rx
                    .recv_timeout(w.saturating_duration_since(Instant::now())),
            };
            match got {
                Ok(Incoming::Message(m)) => return Some(m),
                Ok(Incoming::Alive(j, up)) => self.alive_events.push_back((j, up)),
                Err(RecvTimeoutError::Disconnected) => return None,
                Err(RecvTimeoutError::Timeout) => {
                    let now = Instant::now();
                    if deadline.map_or(true, |d| now >= d) {
                        // Deliver anything due before giving up.
                        self.flush_due();
                        return None;
                    }
                }
            }
        }
    }
}
