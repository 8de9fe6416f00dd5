//! The resilient trust law: eq. (14) with W-MSR trimming (Weighted-Mean
//! Subsequence Reduced, LeBlanc, Zhang, Koutsoukos and Sundaram, IEEE JSAC
//! 2013).
//!
//! With the quadratic sensor, robot i's term for neighbor j in eq. (14) is
//! `d_ij = gamma_i(q_c) - gamma_j(q_c) = alpha (x_j - x_i)`, `x = w - h`: a
//! positive `d_ij` is a neighbor whose value is above robot i's own. W-MSR
//! drops the `F` largest values above one's own (all of them if there are
//! fewer than `F`) and the `F` smallest below it, and sums the rest. A single
//! neighbor can then move robot i only as far as an honest neighbor on the
//! same side does: if at most `F` neighbors of every honest robot lie
//! (F-local adversaries) and the graph of honest robots is
//! `(2F + 1)`-robust, the honest values reach a consensus inside the range of
//! their initial values (LeBlanc et al., Theorem 2 for F-total / F-local
//! models). See docs/robustness.md for what this costs when nobody lies.

/// The differences that survive trimming: their sum and their count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kept {
    /// Sum of the kept differences.
    pub sum: f64,
    /// How many were kept (the limiter's stencil).
    pub count: usize,
}

/// W-MSR on the neighbor differences `d_ij` (robot i's own value is the
/// reference 0): drops the `f` largest positive and the `f` most negative
/// differences (all of a sign when fewer than `f` have it), and sums the rest
/// in a fixed order (sorted, so the result does not depend on the order of
/// the neighbors). Zeros are always kept.
pub fn wmsr_sum(mut diffs: Vec<f64>, f: usize) -> Kept {
    diffs.sort_by(f64::total_cmp);
    let negatives = diffs.iter().take_while(|&&d| d < 0.0).count();
    let positives = diffs.iter().rev().take_while(|&&d| d > 0.0).count();
    let lo = negatives.min(f);
    let hi = diffs.len() - positives.min(f);
    let kept = &diffs[lo..hi];
    Kept {
        sum: kept.iter().sum(),
        count: kept.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn drops_f_per_side_only_among_values_of_that_side() {
        // two above, three below, one equal
        let k = wmsr_sum(vec![3.0, -1.0, 0.0, -5.0, 2.0, -2.0], 1);
        assert_eq!(k.count, 4);
        assert_eq!(k.sum, 2.0 + 0.0 - 1.0 - 2.0);
        // fewer positives than F: all positives dropped
        let k = wmsr_sum(vec![1.0, -1.0, -2.0, -3.0], 2);
        assert_eq!(k.count, 1);
        assert_eq!(k.sum, -1.0);
        // F = 0 keeps everything
        let k = wmsr_sum(vec![1.0, -1.0, 4.0], 0);
        assert_eq!((k.sum, k.count), (4.0, 3));
    }

    /// A zero (a neighbor that agrees) is on neither side: it is kept
    /// whatever `f`, also when a side has fewer values than `f` (the count,
    /// unlike the sum, sees the difference: it sizes the mass floor).
    #[test]
    fn zeros_are_always_kept() {
        assert_eq!(wmsr_sum(vec![0.0], 1).count, 1);
        assert_eq!(wmsr_sum(vec![0.0, 0.0, 0.0], 5).count, 3);
        // one negative, dropped; both zeros kept
        let k = wmsr_sum(vec![0.0, -1.0, 0.0], 2);
        assert_eq!((k.sum, k.count), (0.0, 2));
        // one positive, dropped; the zero kept
        let k = wmsr_sum(vec![3.0, 0.0], 3);
        assert_eq!((k.sum, k.count), (0.0, 1));
        // a negative zero is a zero too
        let k = wmsr_sum(vec![-0.0, 0.0, 2.0, -3.0], 1);
        assert_eq!((k.sum, k.count), (0.0, 2));
    }

    /// W-MSR written out by sides: the negatives without their `f` smallest,
    /// the positives without their `f` largest, and every zero.
    fn by_sides(diffs: &[f64], f: usize) -> (f64, usize) {
        let mut neg: Vec<f64> = diffs.iter().copied().filter(|&d| d < 0.0).collect();
        let mut pos: Vec<f64> = diffs.iter().copied().filter(|&d| d > 0.0).collect();
        let zeros = diffs.iter().filter(|&&d| d == 0.0).count();
        neg.sort_by(f64::total_cmp);
        pos.sort_by(|a, b| b.total_cmp(a));
        let neg = &neg[f.min(neg.len())..];
        let pos = &pos[f.min(pos.len())..];
        (neg.iter().chain(pos).sum(), neg.len() + pos.len() + zeros)
    }

    /// Every vector of up to 4 values from {-2, -1, 0, 1, 2}, with `f` from
    /// 0 to 3: the sum and the count agree with the side-by-side trimming
    /// (small integers: every sum is exact in any order).
    #[test]
    fn trimming_agrees_with_trimming_each_side_on_every_small_vector() {
        let values = [-2.0, -1.0, 0.0, 1.0, 2.0];
        for len in 0..=4u32 {
            for code in 0..5usize.pow(len) {
                let diffs: Vec<f64> = (0..len).map(|k| values[code / 5usize.pow(k) % 5]).collect();
                for f in 0..=3 {
                    let k = wmsr_sum(diffs.clone(), f);
                    assert_eq!((k.sum, k.count), by_sides(&diffs, f), "{diffs:?}, f = {f}");
                }
            }
        }
    }
}
