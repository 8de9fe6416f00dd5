//! The polar reduction: the signed triangle fan from the Gaussian's centre,
//! radial integrals in closed form and adaptive quadrature over the angle.

use super::tables::INV;
use super::whitened::WhiteMoments;
use crate::density::quadrature::integrate_adaptive;
use crate::geometry::Vec2;

pub(super) const SQRT_PI_2: f64 = 1.253_314_137_315_500_3; // sqrt(pi / 2)

/// `[R_0, R_1, R_2](r)` with `R_k(r) = int_0^r s^(k+1) exp(-s^2/2) ds`.
pub(super) fn radial(r: f64) -> [f64; 3] {
    if r <= 2.0 {
        // R_k = r^(k+2) sum_n (-x)^n / n! / (2n + k + 2), x = r^2/2.
        let x = 0.5 * r * r;
        let mut s = [0.0f64; 3];
        let mut term = 1.0; // (-x)^n / n!
        for n in 0..60 {
            s[0] += term * INV[2 * n + 2];
            s[1] += term * INV[2 * n + 3];
            s[2] += term * INV[2 * n + 4];
            term *= -x * INV[n + 1];
            if term.abs() < 1e-18 * s[2] {
                break;
            }
        }
        let r2 = r * r;
        [s[0] * r2, s[1] * r2 * r, s[2] * r2 * r2]
    } else {
        let e = (-0.5 * r * r).exp();
        [
            1.0 - e,
            SQRT_PI_2 * libm::erf(r / std::f64::consts::SQRT_2) - r * e,
            2.0 - (r * r + 2.0) * e,
        ]
    }
}

/// `[T_0, T_1, T_2](r)` with `T_k(r) = int_r^inf s^(k+1) exp(-s^2/2) ds`.
pub(super) fn radial_tail(r: f64) -> [f64; 3] {
    let e = (-0.5 * r * r).exp();
    [
        e,
        r * e + SQRT_PI_2 * libm::erfc(r / std::f64::consts::SQRT_2),
        (r * r + 2.0) * e,
    ]
}

/// Moments of `exp(-|u|^2/2)` over the polygon about the centre (the origin),
/// by the signed triangle fan from the centre in polar coordinates.
pub(super) fn polar_moments(u: &[Vec2], tails: bool) -> WhiteMoments {
    let n = u.len();
    let mut acc = [0.0f64; 6];
    for k in 0..n {
        let a = u[k];
        let b = u[(k + 1) % n];
        let c = a.cross(b);
        let ab = b - a;
        let len = ab.norm();
        if c == 0.0 || len == 0.0 {
            continue;
        }
        let dhat = ab / len;
        let sa = a.dot(dhat);
        let sb = b.dot(dhat);
        let foot = a - dhat * sa;
        let h = foot.norm();
        if h == 0.0 {
            continue;
        }
        let sign = if c > 0.0 { 1.0 } else { -1.0 };
        // Pieces from the point nearest the centre outwards.
        let mut pieces: [(Vec2, f64, Vec2); 2] = [(foot, 0.0, foot); 2];
        let mut count = 0;
        if sa < 0.0 && sb > 0.0 {
            pieces[0] = (foot, 0.0, a);
            pieces[1] = (foot, 0.0, b);
            count = 2;
        } else if sb <= 0.0 {
            pieces[0] = (b, sb.abs(), a);
            count = 1;
        } else if sa >= 0.0 {
            pieces[0] = (a, sa.abs(), b);
            count = 1;
        }
        for &(p, sp, q) in &pieces[..count] {
            let piece = polar_piece(p, sp, q, h, tails);
            for i in 0..6 {
                acc[i] += sign * piece[i];
            }
        }
    }
    if tails {
        for v in &mut acc {
            *v = -*v;
        }
    }
    WhiteMoments {
        mass: acc[0],
        first: Vec2::new(acc[1], acc[2]),
        second: [acc[3], acc[4], acc[5]],
    }
}

/// The unsigned polar integral over the wedge from the centre to the segment
/// `p -> q` of a line at distance `h` from the centre, `p` being the segment's
/// point nearest the centre and `sp` its distance from the foot of the
/// perpendicular. Returns `int dtheta [R_0, R_1 e, R_2 e e^T]` (or the tails).
pub(super) fn polar_piece(p: Vec2, sp: f64, q: Vec2, h: f64, tails: bool) -> [f64; 6] {
    let rho_p = p.norm();
    let cr = p.cross(q);
    let span = cr.abs().atan2(p.dot(q));
    if span.is_nan() || span <= 0.0 {
        return [0.0; 6];
    }
    let ep = p / rho_p;
    let np = if cr > 0.0 { ep.perp() } else { -ep.perp() };
    let f = |alpha: f64| -> [f64; 6] {
        let (s, c) = alpha.sin_cos();
        let denom = h * c - sp * s;
        let rho = if denom > 0.0 {
            h * rho_p / denom
        } else {
            f64::INFINITY
        };
        let e = ep * c + np * s;
        let r = if tails {
            if rho.is_finite() {
                radial_tail(rho)
            } else {
                [0.0; 3]
            }
        } else if rho.is_finite() {
            radial(rho)
        } else {
            [1.0, SQRT_PI_2, 2.0]
        };
        [
            r[0],
            r[1] * e.x,
            r[1] * e.y,
            r[2] * e.x * e.x,
            r[2] * e.x * e.y,
            r[2] * e.y * e.y,
        ]
    };
    integrate_adaptive(&f, 0.0, span, 1e-14)
}
