//! The `attack` subcommand (for the security tests and demos): a process
//! that is not a team member publishing on the team's key expressions.
//!
//! - `forge`: signs state messages with its own key (not in the team file)
//!   claiming to be each robot (bad signature), and as a robot id outside
//!   the team (unknown sender);
//! - `replay`: re-publishes every state and reading it overhears, unchanged,
//!   once, a moment later (valid signatures, old sequence numbers).
//!
//! It runs until it is killed, writing how many messages it sent to its
//! report file after every batch.

use crate::protocol::{Body, Sealer};
use crate::zenoh_transport::{check_endpoint, config, open};
use crate::SwarmError;
use ed25519_dalek::SigningKey;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;
use std::sync::mpsc::channel;
use std::time::{Duration, Instant};
use zenoh::Wait;

/// What an attacker reports.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AttackReport {
    /// `forge` or `replay`.
    pub mode: String,
    /// Messages published.
    pub sent: u64,
}

/// Runs an attacker until killed.
pub fn attack(
    mode: &str,
    team: &str,
    n: usize,
    endpoint: &str,
    report: Option<PathBuf>,
) -> Result<(), SwarmError> {
    check_endpoint(endpoint, false)?;
    let session = open(config("client", &[], &[endpoint.to_string()])?)?;
    let err = |e: zenoh::Error| SwarmError::Runtime(format!("zenoh: {e}"));
    let mut rep = AttackReport {
        mode: mode.to_string(),
        sent: 0,
    };
    let write = |r: &AttackReport| {
        if let Some(p) = &report {
            let tmp = p.with_extension("tmp");
            if std::fs::write(&tmp, serde_json::to_string(r).unwrap_or_default()).is_ok() {
                let _ = std::fs::rename(&tmp, p);
            }
        }
    };
    match mode {
        "forge" => {
            let key = SigningKey::from_bytes(&rand::random::<[u8; 32]>());
            let mut sealers: Vec<(usize, Sealer)> = (0..=n)
                .map(|i| {
                    let claimed = if i == n { n + 7 } else { i };
                    (
                        claimed,
                        Sealer::new(team, claimed as u32, key.clone(), u64::MAX / 2),
                    )
                })
                .collect();
            loop {
                for (claimed, s) in &mut sealers {
                    let body = Body::State {
                        step: 0,
                        t: 0.0,
                        position: [0.5, 0.5],
                        weight: 100.0,
                    };
                    let key = format!("trustcov/{team}/robot/{claimed}/state");
                    session.put(key, s.seal(body)).wait().map_err(err)?;
                    rep.sent += 1;
                }
                write(&rep);
                std::thread::sleep(Duration::from_millis(20));
            }
        }
        "replay" => {
            let (tx, rx) = channel::<(String, Vec<u8>, Instant)>();
            let _sub = session
                .declare_subscriber(format!("trustcov/{team}/robot/**"))
                .callback(move |s| {
                    let _ = tx.send((
                        s.key_expr().as_str().to_string(),
                        s.payload().to_bytes().into_owned(),
                        Instant::now(),
                    ));
                })
                .wait()
                .map_err(err)?;
            // Each overheard message is replayed once (the attacker hears its
            // own replays too).
            let mut replayed = std::collections::HashSet::new();
            loop {
                let Ok((key, bytes, at)) = rx.recv() else {
                    return Ok(());
                };
                if !replayed.insert(bytes.clone()) {
                    continue;
                }
                let due = at + Duration::from_millis(30);
                std::thread::sleep(due.saturating_duration_since(Instant::now()));
                session.put(key, bytes).wait().map_err(err)?;
                rep.sent += 1;
                if rep.sent % 50 == 0 {
                    write(&rep);
                }
            }
        }
        other => Err(crate::input(format!(
            "--mode {other}: expected forge or replay"
        ))),
    }
}
