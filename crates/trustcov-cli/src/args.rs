//! Value parsers for numeric options: negative numbers are taken as values
//! (`--box -2,-1,3,4`), and every refusal says what is expected.

use trustcov::io::fmt_number;

/// A finite or non-finite real number (the scenario's validation judges its
/// range); `-3`, `1e-3` and `-inf` are accepted as written.
pub fn real(text: &str) -> Result<f64, String> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| format!("`{text}` is not a number"))
}

/// A non-negative integer: a seed, a step count.
fn non_negative(text: &str, what: &str) -> Result<u64, String> {
    let t = text.trim();
    if let Ok(v) = t.parse::<u64>() {
        return Ok(v);
    }
    let negative = t.starts_with('-') && t[1..].bytes().all(|b| b.is_ascii_digit());
    if negative {
        return Err(format!("{what} must be a non-negative integer, got {t}"));
    }
    // `1e7` is a convenient way to write a step count: accept exact integers.
    match t.parse::<f64>() {
        Ok(v) if v >= 0.0 && v.fract() == 0.0 && v <= u64::MAX as f64 => Ok(v as u64),
        Ok(v) if v < 0.0 => Err(format!(
            "{what} must be a non-negative integer, got {}",
            fmt_number(v)
        )),
        _ => Err(format!(
            "{what} must be a non-negative integer (0 to {}), got `{t}`",
            u64::MAX
        )),
    }
}

/// `--seed`.
pub fn seed(text: &str) -> Result<u64, String> {
    non_negative(text, "seed")
}

/// `--max-steps`.
pub fn step_count(text: &str) -> Result<u64, String> {
    non_negative(text, "the step limit")
}

/// A robot number as in the figures (from 1), for `--highlight`.
pub fn robot(text: &str) -> Result<usize, String> {
    let t = text.trim();
    match t.parse::<usize>() {
        Ok(0) => Err("robots are numbered from 1, as in the figures".into()),
        Ok(v) => Ok(v),
        Err(_) => Err(format!(
            "`{t}` is not a robot number (robots are numbered from 1, as in the figures)"
        )),
    }
}

/// `--max-frames`.
pub fn frame_count(text: &str) -> Result<usize, String> {
    let v = non_negative(text, "the number of frames")?;
    usize::try_from(v).map_err(|_| format!("{v} frames is too many"))
}

/// The command line as typed, for the records: `trustcov` and the arguments,
/// each quoted for a POSIX shell when it needs it.
pub fn command_line() -> String {
    let mut words = vec!["trustcov".to_string()];
    words.extend(std::env::args_os().skip(1).map(|a| {
        let a = a.to_string_lossy().into_owned();
        let plain = !a.is_empty()
            && a.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b"_-./,:=+@%".contains(&b));
        if plain {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    }));
    words.join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seeds_and_step_counts() {
        assert_eq!(seed("4"), Ok(4));
        assert!(seed("-1")
            .unwrap_err()
            .contains("seed must be a non-negative integer"));
        assert!(seed("abc").is_err());
        assert_eq!(step_count("1e8"), Ok(100_000_000));
        assert!(step_count("1.5").is_err());
        assert!(step_count("-1e3").unwrap_err().contains("non-negative"));
        assert_eq!(real("-2.5"), Ok(-2.5));
        assert!(robot("0").is_err() && robot("-1").is_err());
    }
}
