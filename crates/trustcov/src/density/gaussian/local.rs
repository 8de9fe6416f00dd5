//! The local reduction: a 16 x 16 collapsed Gauss–Legendre rule per fan
//! triangle, for small whitened polygons.

use super::whitened::WhiteMoments;
use crate::density::quadrature::triangle_rule;
use crate::geometry::Vec2;

pub(super) fn local_moments(u: &[Vec2], uo: Vec2) -> WhiteMoments {
    let mut acc = [0.0f64; 6];
    let a = u[0];
    for k in 1..u.len() - 1 {
        triangle_rule(a, u[k], u[k + 1], |p, w| {
            let g = w * (-0.5 * p.norm_squared()).exp();
            let d = p - uo;
            acc[0] += g;
            acc[1] += g * d.x;
            acc[2] += g * d.y;
            acc[3] += g * d.x * d.x;
            acc[4] += g * d.x * d.y;
            acc[5] += g * d.y * d.y;
        });
    }
    WhiteMoments {
        mass: acc[0],
        first: Vec2::new(acc[1], acc[2]),
        second: [acc[3], acc[4], acc[5]],
    }
}
