//! Messages, their wire format, signing and the receiver's checks.
//!
//! Every message is an [`Envelope`]: the sender's id, a per-sender sequence
//! number, the [`Body`] and an ed25519 signature over
//! `"trustcov/1" || team || sender || seq || body`. The wire format is
//! postcard (varints, little-endian floats): a state message is about 100
//! bytes including the 64-byte signature.

use crate::keys::Team;
use ed25519_dalek::{Signature, Signer, SigningKey, Verifier as _, VerifyingKey};
use serde::{Deserialize, Serialize};

/// One reading with the edge it was taken on, `(value, [x0, y0, x1, y1])`,
/// or `None` for no shared edge.
pub type EdgeReading = Option<(f64, [f64; 4])>;

/// What a robot says.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Body {
    /// Robot `id`'s state at the start of `step`.
    State {
        /// The step index k.
        step: u64,
        /// Time t_k, seconds.
        t: f64,
        /// Position p_i.
        position: [f64; 2],
        /// Trust weight w_i.
        weight: f64,
    },
    /// Robot `id`'s readings at `step`, one entry per addressee: `gamma_id`
    /// at the midpoint of their shared edge (point law, eq. 14) or integrated
    /// along it (boundary law, eq. 9), with the edge `[x0, y0, x1, y1]` as
    /// `id` computed it; `None` when `id`'s cell has no edge with that robot
    /// although it nearly has (so the addressee, which may see an edge there,
    /// drops it at once instead of waiting for the round timeout). Signed
    /// once, the same bytes are delivered to each addressee, which reads its
    /// own entry.
    Readings {
        /// The step index k.
        step: u64,
        /// (addressee, reading and edge or `None`), by addressee.
        entries: Vec<(u32, EdgeReading)>,
    },
}

/// A signed message.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelope {
    /// The sender's robot id.
    pub sender: u32,
    /// The sender's sequence number (strictly increasing per sender).
    pub seq: u64,
    /// The content.
    pub body: Body,
    /// ed25519 signature of [`signed_bytes`].
    pub signature: Vec<u8>,
}

/// The bytes a signature covers.
pub fn signed_bytes(team: &str, sender: u32, seq: u64, body: &Body) -> Vec<u8> {
    let mut out = b"trustcov/1".to_vec();
    out.extend_from_slice(&(team.len() as u32).to_le_bytes());
    out.extend_from_slice(team.as_bytes());
    out.extend_from_slice(&sender.to_le_bytes());
    out.extend_from_slice(&seq.to_le_bytes());
    out.extend(postcard::to_stdvec(body).unwrap_or_default());
    out
}

/// Signs messages for one robot with increasing sequence numbers.
pub struct Sealer {
    team: String,
    sender: u32,
    key: SigningKey,
    next_seq: u64,
}

impl std::fmt::Debug for Sealer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // Never print the key.
        f.debug_struct("Sealer")
            .field("team", &self.team)
            .field("sender", &self.sender)
            .field("next_seq", &self.next_seq)
            .finish_non_exhaustive()
    }
}

impl Sealer {
    /// A sealer for robot `sender` of `team`. `first_seq` lets a restarted
    /// robot start above every number it used before (e.g. from the clock).
    pub fn new(team: &str, sender: u32, key: SigningKey, first_seq: u64) -> Self {
        Sealer {
            team: team.to_string(),
            sender,
            key,
            next_seq: first_seq,
        }
    }

    /// Signs `body` with the next sequence number and encodes the envelope.
    pub fn seal(&mut self, body: Body) -> Vec<u8> {
        let seq = self.next_seq;
        self.next_seq += 1;
        let signature = self
            .key
            .sign(&signed_bytes(&self.team, self.sender, seq, &body));
        encode(&Envelope {
            sender: self.sender,
            seq,
            body,
            signature: signature.to_bytes().to_vec(),
        })
    }
}

/// The envelope's signature (its length is checked first).
fn signature_of(e: &Envelope) -> Signature {
    let mut sig = [0u8; 64];
    sig.copy_from_slice(&e.signature);
    Signature::from_bytes(&sig)
}

/// Encodes an envelope (postcard).
pub fn encode(e: &Envelope) -> Vec<u8> {
    postcard::to_stdvec(e).unwrap_or_default()
}

/// Why a message was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rejection {
    /// Not a decodable envelope.
    Malformed,
    /// The sender is not in the team file.
    UnknownSender,
    /// The signature does not verify with the sender's public key.
    BadSignature,
    /// A sequence number already seen or too old (replay).
    Replay,
}

/// Counters of dropped messages, as written to `summary.json`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct RejectCounts {
    /// Messages that did not decode.
    pub rejected_malformed: u64,
    /// Messages from a sender not in the team file.
    pub rejected_unknown_sender: u64,
    /// Messages whose signature did not verify.
    pub rejected_bad_signature: u64,
    /// Replayed (old or repeated) sequence numbers.
    pub rejected_replay: u64,
    /// Messages accepted.
    pub accepted: u64,
}

impl RejectCounts {
    /// Adds another robot's counters.
    pub fn add(&mut self, o: &RejectCounts) {
        self.rejected_malformed += o.rejected_malformed;
        self.rejected_unknown_sender += o.rejected_unknown_sender;
        self.rejected_bad_signature += o.rejected_bad_signature;
        self.rejected_replay += o.rejected_replay;
        self.accepted += o.accepted;
    }
}

/// How many sequence numbers below the highest seen are still accepted once
/// (messages on different keys or with jitter can arrive out of order).
pub const REPLAY_WINDOW: u64 = 64;

/// The anti-replay window of one sender: the highest sequence number seen and
/// a bitmap of the [`REPLAY_WINDOW`] numbers below it.
#[derive(Clone, Copy, Debug, Default)]
struct ReplayWindow {
    highest: Option<u64>,
    seen: u64,
}

impl ReplayWindow {
    /// Accepts `seq` once; false for a repeat or a number below the window.
    fn accept(&mut self, seq: u64) -> bool {
        let Some(top) = self.highest else {
            self.highest = Some(seq);
            self.seen = 1;
            return true;
        };
        if seq > top {
            let shift = seq - top;
            self.seen = if shift >= 64 { 0 } else { self.seen << shift };
            self.seen |= 1;
            self.highest = Some(seq);
            true
        } else {
            let back = top - seq;
            if back >= REPLAY_WINDOW {
                return false;
            }
            let bit = 1u64 << back;
            if self.seen & bit != 0 {
                false
            } else {
                self.seen |= bit;
                true
            }
        }
    }
}

/// Checks incoming messages against the team file: decode, known sender,
/// signature, replay window, in that order; counts every drop.
#[derive(Debug)]
pub struct Verifier {
    team: Team,
    windows: Vec<ReplayWindow>,
    /// The counters so far.
    pub counts: RejectCounts,
}

impl Verifier {
    /// A verifier for `team`.
    pub fn new(team: Team) -> Self {
        let n = team.members.len();
        Verifier {
            team,
            windows: vec![ReplayWindow::default(); n],
            counts: RejectCounts::default(),
        }
    }

    /// The envelope if it passes every check.
    pub fn check(&mut self, bytes: &[u8]) -> Result<Envelope, Rejection> {
        let r = self.check_inner(bytes);
        self.count(&r);
        r
    }

    /// Checks a batch of messages, with the same result and counters as
    /// [`Verifier::check`] on each in order. The signatures that pass the
    /// first checks are verified together (`ed25519_dalek::verify_batch`,
    /// about twice as fast per signature as one by one); if the batch fails,
    /// each is verified alone so that exactly the bad ones are dropped.
    pub fn check_batch(&mut self, batch: &[Vec<u8>]) -> Vec<Result<Envelope, Rejection>> {
        let mut out: Vec<Result<Envelope, Rejection>> = batch
            .iter()
            .map(|bytes| {
                let e: Envelope = postcard::from_bytes(bytes).map_err(|_| Rejection::Malformed)?;
                if e.sender as usize >= self.team.members.len() {
                    return Err(Rejection::UnknownSender);
                }
                if e.signature.len() != 64 {
                    return Err(Rejection::BadSignature);
                }
                Ok(e)
            })
            .collect();
        let mut messages = Vec::new();
        let mut signatures = Vec::new();
        let mut keys: Vec<VerifyingKey> = Vec::new();
        let mut at = Vec::new();
        for (k, r) in out.iter().enumerate() {
            if let Ok(e) = r {
                messages.push(signed_bytes(&self.team.name, e.sender, e.seq, &e.body));
                signatures.push(signature_of(e));
                keys.push(self.team.members[e.sender as usize]);
                at.push(k);
            }
        }
        let refs: Vec<&[u8]> = messages.iter().map(Vec::as_slice).collect();
        let all_good = match at.len() {
            0 => true,
            1 => keys[0].verify(refs[0], &signatures[0]).is_ok(),
            _ => ed25519_dalek::verify_batch(&refs, &signatures, &keys).is_ok(),
        };
        if !all_good {
            for (m, &k) in at.iter().enumerate() {
                if keys[m].verify(refs[m], &signatures[m]).is_err() {
                    out[k] = Err(Rejection::BadSignature);
                }
            }
        }
        for r in &mut out {
            if let Ok(e) = r {
                if !self.windows[e.sender as usize].accept(e.seq) {
                    *r = Err(Rejection::Replay);
                }
            }
            self.count(r);
        }
        out
    }

    fn count(&mut self, r: &Result<Envelope, Rejection>) {
        match r {
            Ok(_) => self.counts.accepted += 1,
            Err(Rejection::Malformed) => self.counts.rejected_malformed += 1,
            Err(Rejection::UnknownSender) => self.counts.rejected_unknown_sender += 1,
            Err(Rejection::BadSignature) => self.counts.rejected_bad_signature += 1,
            Err(Rejection::Replay) => self.counts.rejected_replay += 1,
        }
    }

    fn check_inner(&mut self, bytes: &[u8]) -> Result<Envelope, Rejection> {
        let e: Envelope = postcard::from_bytes(bytes).map_err(|_| Rejection::Malformed)?;
        let key = self
            .team
            .members
            .get(e.sender as usize)
            .ok_or(Rejection::UnknownSender)?;
        let sig: [u8; 64] = e
            .signature
            .as_slice()
            .try_into()
            .map_err(|_| Rejection::BadSignature)?;
        key.verify(
            &signed_bytes(&self.team.name, e.sender, e.seq, &e.body),
            &Signature::from_bytes(&sig),
        )
        .map_err(|_| Rejection::BadSignature)?;
        if !self.windows[e.sender as usize].accept(e.seq) {
            return Err(Rejection::Replay);
        }
        Ok(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::keys::generate_team;

    #[test]
    fn good_forged_replayed_and_unknown_messages() {
        let (team, keys) = generate_team("t", 3, 7);
        let mut v = Verifier::new(team.clone());
        let mut s = Sealer::new("t", 1, keys[1].clone(), 0);
        let body = Body::State {
            step: 0,
            t: 0.0,
            position: [1.0, 2.0],
            weight: 1.0,
        };
        let m = s.seal(body.clone());
        assert!(v.check(&m).is_ok());
        assert_eq!(v.check(&m), Err(Rejection::Replay));
        // Robot 2's key claiming to be robot 1.
        let mut liar = Sealer::new("t", 1, keys[2].clone(), 100);
        assert_eq!(
            v.check(&liar.seal(body.clone())),
            Err(Rejection::BadSignature)
        );
        // A sender id past the team.
        let mut stranger = Sealer::new("t", 9, keys[0].clone(), 0);
        assert_eq!(
            v.check(&stranger.seal(body.clone())),
            Err(Rejection::UnknownSender)
        );
        // Another team's signature does not verify here.
        let mut other = Sealer::new("u", 1, keys[1].clone(), 50);
        assert_eq!(
            v.check(&other.seal(body.clone())),
            Err(Rejection::BadSignature)
        );
        // A flipped bit anywhere breaks the signature or the decoding.
        let mut bad = s.seal(body);
        let k = bad.len() / 2;
        bad[k] ^= 1;
        assert!(v.check(&bad).is_err());
        assert_eq!(v.counts.accepted, 1);
    }

    /// A batch with good, forged, unknown, malformed and replayed messages
    /// gives exactly the results and counters of checking one by one.
    #[test]
    fn batch_check_equals_one_by_one() {
        let (team, keys) = generate_team("t", 3, 7);
        let body = |k: u64| Body::State {
            step: k,
            t: 0.0,
            position: [1.0, 2.0],
            weight: 1.0,
        };
        let mut s0 = Sealer::new("t", 0, keys[0].clone(), 0);
        let mut s1 = Sealer::new("t", 1, keys[1].clone(), 0);
        let mut liar = Sealer::new("t", 1, keys[2].clone(), 100);
        let mut stranger = Sealer::new("t", 9, keys[0].clone(), 0);
        let first = s0.seal(body(0));
        let batches: Vec<Vec<Vec<u8>>> = vec![
            // All good: the batch path.
            vec![s0.seal(body(1)), s1.seal(body(1)), s1.seal(body(2))],
            // Mixed: the batch fails and each is checked alone.
            vec![
                first.clone(),
                liar.seal(body(3)),
                stranger.seal(body(3)),
                vec![1, 2, 3],
                first,
                s1.seal(body(4)),
            ],
            vec![],
        ];
        let mut one = Verifier::new(team.clone());
        let mut many = Verifier::new(team);
        for b in &batches {
            let want: Vec<_> = b.iter().map(|m| one.check(m)).collect();
            assert_eq!(many.check_batch(b), want);
        }
        assert_eq!(many.counts, one.counts);
        assert_eq!(one.counts.accepted, 5);
        assert_eq!(one.counts.rejected_replay, 1);
        assert_eq!(one.counts.rejected_bad_signature, 1);
    }

    /// A message of robot `sender` whose signature is made with another
    /// key (`Forgery::WrongKey`) or is a valid one with a flipped bit
    /// (`Forgery::FlippedBit`): both must fail the signature check.
    #[derive(Clone, Copy, Debug)]
    enum Forgery {
        WrongKey,
        FlippedBit,
    }

    fn forged(kind: Forgery, keys: &[SigningKey], sender: u32, seq: u64, body: Body) -> Vec<u8> {
        match kind {
            Forgery::WrongKey => {
                let other = keys[(sender as usize + 1) % keys.len()].clone();
                Sealer::new("t", sender, other, seq).seal(body)
            }
            Forgery::FlippedBit => {
                let good = Sealer::new("t", sender, keys[sender as usize].clone(), seq).seal(body);
                let mut e: Envelope = postcard::from_bytes(&good).unwrap();
                e.signature[17] ^= 0x10;
                encode(&e)
            }
        }
    }

    /// Batches of 1, 2 and 7 messages with exactly one forged message, at
    /// every position and of both kinds: that message and only that one is
    /// rejected as a bad signature, and every other one comes back as sent.
    #[test]
    fn batch_check_rejects_exactly_the_one_forged_message_at_any_position() {
        let (team, keys) = generate_team("t", 4, 11);
        let body = |k: u64| Body::State {
            step: k,
            t: 0.1 * k as f64,
            position: [k as f64, 2.0],
            weight: 1.0,
        };
        for len in [1usize, 2, 7] {
            for bad in 0..len {
                for kind in [Forgery::WrongKey, Forgery::FlippedBit] {
                    // Distinct senders and sequence numbers: no replay in play.
                    let mut sent = Vec::new();
                    let batch: Vec<Vec<u8>> = (0..len)
                        .map(|k| {
                            let sender = (k % 4) as u32;
                            let seq = 1000 + k as u64;
                            if k == bad {
                                forged(kind, &keys, sender, seq, body(k as u64))
                            } else {
                                let m =
                                    Sealer::new("t", sender, keys[sender as usize].clone(), seq)
                                        .seal(body(k as u64));
                                sent.push((k, postcard::from_bytes::<Envelope>(&m).unwrap()));
                                m
                            }
                        })
                        .collect();
                    let mut v = Verifier::new(team.clone());
                    let got = v.check_batch(&batch);
                    let case = format!("batch of {len}, forged ({kind:?}) at {bad}");
                    assert_eq!(got.len(), len, "{case}");
                    assert_eq!(got[bad], Err(Rejection::BadSignature), "{case}");
                    for (k, e) in &sent {
                        assert_eq!(got[*k].as_ref(), Ok(e), "{case}: message {k}");
                    }
                    assert_eq!(v.counts.rejected_bad_signature, 1, "{case}");
                    assert_eq!(v.counts.accepted, len as u64 - 1, "{case}");
                }
            }
        }
        // And a batch of one good message passes.
        let mut v = Verifier::new(team);
        let m = Sealer::new("t", 2, keys[2].clone(), 5).seal(body(0));
        assert!(v.check_batch(&[m])[0].is_ok());
    }

    /// A replay filter written the obvious way: every number seen is kept,
    /// and a number is fresh when it was never seen and lies less than
    /// [`REPLAY_WINDOW`] below the highest one seen.
    #[derive(Default)]
    struct ReferenceWindow {
        seen: std::collections::BTreeSet<u64>,
        highest: Option<u64>,
    }

    impl ReferenceWindow {
        fn accept(&mut self, seq: u64) -> bool {
            let in_window = self.highest.map_or(true, |h| seq + REPLAY_WINDOW > h);
            let fresh = in_window && !self.seen.contains(&seq);
            if fresh {
                self.seen.insert(seq);
                self.highest = Some(self.highest.map_or(seq, |h| h.max(seq)));
            }
            fresh
        }
    }

    /// A jump of exactly the window's width forgets every earlier bit: the
    /// numbers just below the new top were never seen and are accepted, the
    /// one a whole window below is not.
    #[test]
    fn window_jump_of_exactly_its_width_clears_the_old_bits() {
        let mut w = ReplayWindow::default();
        for seq in [100, 99, 98] {
            assert!(w.accept(seq));
        }
        assert!(w.accept(100 + REPLAY_WINDOW));
        assert!(w.accept(99 + REPLAY_WINDOW), "fresh, one below the top");
        assert!(w.accept(98 + REPLAY_WINDOW), "fresh, two below the top");
        assert!(!w.accept(100), "a whole window below the top");
        assert!(w.accept(101), "fresh, 63 below the top");
        assert!(!w.accept(99 + REPLAY_WINDOW), "now a repeat");
    }

    /// For every jump from 1 to past twice the window, after a history with
    /// gaps, the window decides every nearby number as the reference does.
    #[test]
    fn window_agrees_with_a_set_of_every_number_seen_for_every_jump() {
        for jump in 1..=2 * REPLAY_WINDOW + 3 {
            let mut w = ReplayWindow::default();
            let mut r = ReferenceWindow::default();
            let history = [500u64, 498, 497, 470, 440, 437];
            for s in history {
                assert_eq!(w.accept(s), r.accept(s), "history {s}");
            }
            let top = 500 + jump;
            assert!(w.accept(top) && r.accept(top));
            for s in (top - REPLAY_WINDOW - 3..=top + 1).rev() {
                assert_eq!(w.accept(s), r.accept(s), "jump {jump}, then {s}");
            }
        }
    }

    #[test]
    fn window_accepts_reordered_but_not_repeated() {
        let mut w = ReplayWindow::default();
        assert!(w.accept(10));
        assert!(w.accept(12));
        assert!(w.accept(11));
        assert!(!w.accept(11));
        assert!(!w.accept(12));
        assert!(w.accept(200));
        assert!(!w.accept(200 - REPLAY_WINDOW));
        assert!(w.accept(199));
    }
}
