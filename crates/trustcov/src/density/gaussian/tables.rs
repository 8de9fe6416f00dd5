//! Constant tables of the slab reduction: reciprocals, chord-series
//! coefficients and the Gauss–Legendre order table.

use super::slab::SLAB_EPS;
use crate::density::quadrature::GL_MAX;
use std::sync::OnceLock;

/// `1 / k` for `k = 1..128` (entry 0 unused).
pub(super) const INV: [f64; 128] = {
    let mut t = [0.0; 128];
    let mut k = 1;
    while k < 128 {
        t[k] = 1.0 / k as f64;
        k += 1;
    }
    t
};

/// Most terms of `exp(-y^2/2) = sum_k (-1/2)^k y^(2k) / k!` the chord
/// integrals use.
pub(super) const CHORD_TERMS: usize = 40;

/// `(-1/2)^k / (k! (2k + j + 1))` for `j = 0, 1, 2`: the coefficients of
/// `int_0^y s^j exp(-s^2/2) ds = sum_k q_jk y^(2k + j + 1)`.
pub(super) const CHORD_COEF: [[f64; CHORD_TERMS]; 3] = {
    let mut t = [[0.0; CHORD_TERMS]; 3];
    let mut c = 1.0; // (-1/2)^k / k!
    let mut k = 0;
    while k < CHORD_TERMS {
        let mut j = 0;
        while j < 3 {
            t[j][k] = c / (2 * k + j + 1) as f64;
            j += 1;
        }
        c *= -0.5 / (k + 1) as f64;
        k += 1;
    }
    t
};

/// Grid of [`slab_order`]'s table: `a = (i / ORDER_GRID)^2`,
/// `w = (j / ORDER_GRID)^2`.
pub(super) const ORDER_GRID: f64 = 16.0;
pub(super) const ORDER_NA: usize = 56;
pub(super) const ORDER_NW: usize = 32;
/// Series terms kept by the table's bound (the rest is bounded as a tail).
pub(super) const ORDER_TERMS: usize = 100;

/// The smallest order meeting [`slab_order`]'s bound at each grid point, 0
/// when it exceeds `GL_MAX`.
pub(super) type OrderTable = [[[u8; ORDER_NW + 1]; ORDER_NA + 1]; 2];
pub(super) fn order_table() -> &'static OrderTable {
    static TABLE: OnceLock<OrderTable> = OnceLock::new();
    TABLE.get_or_init(|| {
        // gamma(m, n) for n >= 2m: K_m (2m)! binom(n, 2m), capped at 4.
        let mut gamma = vec![[0.0f64; ORDER_TERMS + 1]; GL_MAX + 1];
        for (m, row) in gamma.iter_mut().enumerate().skip(1) {
            // K_m (2m)! = 2^(2m+1) (m!)^4 / ((2m+1) ((2m)!)^2), as a product.
            let mut k = 2.0 / 3.0; // m = 1: 2^3 / (3 * 2^2)
            for i in 2..=m {
                let i = i as f64;
                // ratio of consecutive m: 4 i^4 (2i - 1) / ((2i + 1) (2i (2i - 1))^2)
                k *= 4.0 * i.powi(4) * (2.0 * i - 1.0)
                    / ((2.0 * i + 1.0) * (2.0 * i * (2.0 * i - 1.0)).powi(2));
            }
            let mut binom = 1.0; // binom(n, 2m)
            for (n, slot) in row.iter_mut().enumerate().skip(2 * m) {
                if n > 2 * m {
                    binom *= n as f64 / (n - 2 * m) as f64;
                }
                *slot = (k * binom).min(4.0);
            }
        }
        let mut t = [[[0u8; ORDER_NW + 1]; ORDER_NA + 1]; 2];
        let mut e = [0.0f64; ORDER_TERMS + 1];
        let mut f = [0.0f64; ORDER_TERMS + 1];
        for (bucket, table) in t.iter_mut().enumerate() {
            let d = [0.5, 2.0][bucket];
            for (i, row) in table.iter_mut().enumerate() {
                for (j, slot) in row.iter_mut().enumerate() {
                    let a = (i as f64 / ORDER_GRID).powi(2);
                    let w = (j as f64 / ORDER_GRID).powi(2);
                    // e_n: coefficients of exp(a xi + w xi^2 / 2).
                    e[0] = 1.0;
                    e[1] = a;
                    for n in 1..ORDER_TERMS {
                        e[n + 1] = (a * e[n] + w * e[n - 1]) / (n + 1) as f64;
                    }
                    for n in 0..=ORDER_TERMS {
                        let at = |k: usize| if n >= k { e[n - k] } else { 0.0 };
                        f[n] = at(0) + 3.0 * at(1) + 3.0 * at(2) + at(3);
                    }
                    // Beyond the last term N, e_{n+1} <= (a + w) / (n + 1)
                    // max(e_n, e_{n-1}) halves every two steps, so
                    // sum_{n > N} e_n <= 2 max(e_N, e_{N-1}); the f_n with n > N
                    // involve e_{N-2} on, and gamma <= 4.
                    let last = ORDER_TERMS;
                    let tail = 4.0
                        * 8.0
                        * (e[last - 2] + e[last - 1] + e[last] + 2.0 * e[last].max(e[last - 1]));
                    if a + w > 0.5 * ORDER_TERMS as f64 {
                        continue;
                    }
                    let scale = 0.5 * (a + 0.5 * w + d).exp();
                    for (m, g) in gamma.iter().enumerate().skip(1) {
                        let err: f64 =
                            (2 * m..=ORDER_TERMS).map(|n| f[n] * g[n]).sum::<f64>() + tail;
                        if scale * err <= SLAB_EPS {
                            *slot = m as u8;
                            break;
                        }
                    }
                }
            }
        }
        t
    })
}
