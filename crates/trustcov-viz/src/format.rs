//! Numbers as text in tables and legends.

/// A table value: four decimals in the ordinary range, scientific notation
/// outside it.
pub(crate) fn fmt(v: f64) -> String {
    if v == 0.0 || (v.abs() >= 1e-3 && v.abs() < 1e5) {
        format!("{v:.4}")
    } else {
        format!("{v:.4e}")
    }
}

/// A legend value: two decimals, never "-0.00".
pub(crate) fn fmt_short(v: f64) -> String {
    let s = format!("{v:.2}");
    if s == "-0.00" {
        "0.00".into()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_are_readable_at_every_scale() {
        assert_eq!(fmt(0.0), "0.0000");
        assert_eq!(fmt(35.542263), "35.5423");
        assert_eq!(fmt(7.88e-4), "7.8800e-4");
        assert_eq!(fmt(-2.5e7), "-2.5000e7");
        assert_eq!(fmt_short(-0.001), "0.00");
        assert_eq!(fmt_short(0.2), "0.20");
    }
}
