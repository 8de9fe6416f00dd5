//! Numbers in messages and files: short, exact, without float noise.

/// `v` for a message: the shortest representation that reads back to `v`,
/// in scientific notation when it would otherwise need more than about 16
/// digits (`1e300`, not three hundred digits; `1.5e-9`, not `0.0000000015`).
pub fn fmt_number(v: f64) -> String {
    fmt_plain_within(v, 1e-5..1e16)
}

/// `v` in the shortest form that reads back to `v`: plain when `|v|` lies in
/// `plain` (or `v` is zero or not finite), scientific otherwise.
pub(crate) fn fmt_plain_within(v: f64, plain: std::ops::Range<f64>) -> String {
    if v == 0.0 || !v.is_finite() || plain.contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `t` rounded to 12 significant digits, so that a time computed as
/// `step * dt` is written as `2.3` and not `2.3000000000000003`.
pub fn round_time(t: f64) -> f64 {
    if t == 0.0 || !t.is_finite() {
        return t;
    }
    format!("{t:.11e}").parse().unwrap_or(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_and_tiny_numbers_are_short() {
        assert_eq!(fmt_number(1e300), "1e300");
        assert_eq!(fmt_number(-2.5e-9), "-2.5e-9");
        assert_eq!(fmt_number(0.25), "0.25");
        assert_eq!(fmt_number(123456.0), "123456");
        assert_eq!(fmt_number(f64::INFINITY), "inf");
        for v in [1e300, 1e-300, 3.0f64.sqrt() * 1e200, -7.0e-12] {
            assert_eq!(fmt_number(v).parse::<f64>().unwrap(), v);
            assert!(fmt_number(v).len() < 26);
        }
    }

    #[test]
    fn times_lose_their_float_noise() {
        assert_eq!(23.0 * 0.1, 2.3000000000000003);
        assert_eq!(round_time(23.0 * 0.1).to_string(), "2.3");
        for k in 0..100_000u64 {
            let t = round_time(k as f64 * 0.01);
            let text = t.to_string();
            let decimals = text.split('.').nth(1).map_or(0, str::len);
            assert!(decimals <= 2, "{k}: {text}");
        }
    }
}
