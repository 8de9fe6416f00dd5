//! ed25519 key files and the team file.
//!
//! A key file holds one robot's 32-byte secret key as 64 hex digits (and a
//! newline); it is written with mode 0600 and never printed. The team file
//! (TOML) names the team and lists every member's public key, robot i at
//! index i:
//!
//! ```toml
//! team = "alpha"
//! public_keys = ["3b6a27bc...", "..."]
//! ```

use crate::{input, SwarmError};
use ed25519_dalek::{SigningKey, VerifyingKey};
use rand::SeedableRng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The team: its name and its members' public keys (robot i at index i).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Team {
    /// The team name (part of every key expression and every signature).
    pub name: String,
    /// Public keys, robot i at index i.
    pub members: Vec<VerifyingKey>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct TeamFile {
    team: String,
    public_keys: Vec<String>,
}

fn to_hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

fn from_hex32(s: &str) -> Option<[u8; 32]> {
    let s = s.trim();
    if s.len() != 64 || !s.is_ascii() {
        return None;
    }
    let mut out = [0u8; 32];
    for (k, byte) in out.iter_mut().enumerate() {
        *byte = u8::from_str_radix(&s[2 * k..2 * k + 2], 16).ok()?;
    }
    Some(out)
}

/// Checks a team name: 1-64 characters of `[A-Za-z0-9_-]` (it goes into key
/// expressions).
pub fn validate_team_name(name: &str) -> Result<(), SwarmError> {
    if name.is_empty()
        || name.len() > 64
        || !name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
    {
        return Err(input(format!(
            "team name `{name}`: use 1-64 characters among A-Z a-z 0-9 - _"
        )));
    }
    Ok(())
}

impl Team {
    /// Reads a team file.
    pub fn load(path: &Path) -> Result<Team, SwarmError> {
        let text = trustcov::io::read_spec_text(path)
            .map_err(|e| input(format!("team file {}: {e}", path.display())))?;
        let f: TeamFile = toml::from_str(&text)
            .map_err(|e| input(format!("team file {}: {e}", path.display())))?;
        validate_team_name(&f.team)
            .map_err(|e| input(format!("team file {}: {e}", path.display())))?;
        let members = f
            .public_keys
            .iter()
            .enumerate()
            .map(|(i, k)| {
                from_hex32(k)
                    .and_then(|b| VerifyingKey::from_bytes(&b).ok())
                    .ok_or_else(|| {
                        input(format!(
                            "team file {}: public_keys[{i}] is not a valid ed25519 public key (64 hex digits)",
                            path.display()
                        ))
                    })
            })
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Team {
            name: f.team,
            members,
        })
    }

    /// The team file's text.
    pub fn to_toml(&self) -> String {
        toml::to_string(&TeamFile {
            team: self.name.clone(),
            public_keys: self.members.iter().map(|k| to_hex(k.as_bytes())).collect(),
        })
        .unwrap_or_default()
    }
}

/// Reads a key file (64 hex digits). The error never contains the file's
/// content.
pub fn load_key(path: &Path) -> Result<SigningKey, SwarmError> {
    let text = trustcov::io::read_spec_text(path)
        .map_err(|e| input(format!("key file {}: {e}", path.display())))?;
    let bytes = from_hex32(&text).ok_or_else(|| {
        input(format!(
            "key file {}: not an ed25519 secret key (expected 64 hex digits)",
            path.display()
        ))
    })?;
    Ok(SigningKey::from_bytes(&bytes))
}

/// A team of `n` robots with keys from a seeded generator (for tests and
/// reproducible demos; [`keygen`] uses the operating system's generator).
pub fn generate_team(name: &str, n: usize, seed: u64) -> (Team, Vec<SigningKey>) {
    let mut rng = rand_chacha::ChaCha20Rng::seed_from_u64(seed);
    team_from_rng(name, n, &mut rng)
}

fn team_from_rng(
    name: &str,
    n: usize,
    rng: &mut (impl rand::CryptoRng + rand::RngCore),
) -> (Team, Vec<SigningKey>) {
    let keys: Vec<SigningKey> = (0..n).map(|_| SigningKey::generate(rng)).collect();
    let team = Team {
        name: name.to_string(),
        members: keys.iter().map(|k| k.verifying_key()).collect(),
    };
    (team, keys)
}

/// The key file of robot i in a keygen folder.
pub fn key_path(dir: &Path, i: usize) -> PathBuf {
    dir.join(format!("robot-{i}.key"))
}

/// The team file in a keygen folder.
pub fn team_path(dir: &Path) -> PathBuf {
    dir.join("team.toml")
}

/// Writes a secret key file with mode 0600.
pub fn write_key(path: &Path, key: &SigningKey) -> Result<(), SwarmError> {
    use std::io::Write;
    #[cfg(unix)]
    use std::os::unix::fs::OpenOptionsExt;
    let mut opts = std::fs::OpenOptions::new();
    opts.write(true).create(true).truncate(true);
    #[cfg(unix)]
    opts.mode(0o600);
    let mut f = opts
        .open(path)
        .map_err(|e| input(format!("{}: {e}", path.display())))?;
    writeln!(f, "{}", to_hex(key.as_bytes()))
        .map_err(|e| SwarmError::Runtime(format!("{}: {e}", path.display())))
}

/// Writes `n` key files and the team file into `dir` (keys from the
/// operating system's generator, or from `seed` when given).
pub fn keygen(team: &str, n: usize, dir: &Path, seed: Option<u64>) -> Result<Team, SwarmError> {
    validate_team_name(team)?;
    if n == 0 {
        return Err(input("--n must be at least 1"));
    }
    std::fs::create_dir_all(dir).map_err(|e| input(format!("{}: {e}", dir.display())))?;
    let (t, keys) = match seed {
        Some(s) => generate_team(team, n, s),
        None => team_from_rng(team, n, &mut rand::rngs::OsRng),
    };
    for (i, k) in keys.iter().enumerate() {
        write_key(&key_path(dir, i), k)?;
    }
    std::fs::write(team_path(dir), t.to_toml())
        .map_err(|e| SwarmError::Runtime(format!("{}: {e}", team_path(dir).display())))?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keygen_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let t = keygen("alpha", 3, dir.path(), None).unwrap();
        assert_eq!(Team::load(&team_path(dir.path())).unwrap(), t);
        for i in 0..3 {
            let k = load_key(&key_path(dir.path(), i)).unwrap();
            assert_eq!(k.verifying_key(), t.members[i]);
        }
        assert!(matches!(
            keygen("bad name", 1, dir.path(), None),
            Err(SwarmError::Input(_))
        ));
    }
}
