//! Points ordered along a Hilbert curve, so that points near each other in
//! the plane are mostly near each other in the order: what a million robots'
//! numbering needs for their data to stay in cache (the neighbors a robot
//! reads, and the cells a warm-started diagram reuses, sit next to its own).

use super::{bounding_box, Vec2};
use rayon::prelude::*;

/// The Hilbert curve's order used by [`hilbert_sort`]: a grid of `2^16 x
/// 2^16` squares over the points' bounding box (points in one square keep
/// their order).
pub const HILBERT_ORDER: u32 = 16;

/// [`hilbert_sort`] computes the keys in pieces of at least this many
/// points, one per thread (the result is the same).
const PARALLEL_MIN_POINTS: usize = 4096;

/// The position of the square `(x, y)` along the Hilbert curve through the
/// `2^order x 2^order` grid (`x, y < 2^order`, `1 <= order <= 31`): the curve
/// starts at `(0, 0)`, ends at `(2^order - 1, 0)`, and each step moves to one
/// of the four squares next to the current one.
pub fn hilbert_index(order: u32, x: u32, y: u32) -> u64 {
    debug_assert!((1..=31).contains(&order));
    let last = (1u32 << order) - 1;
    let (mut x, mut y) = (x & last, y & last);
    let mut index = 0u64;
    let mut half = 1u32 << (order - 1);
    while half > 0 {
        let right = x & half != 0;
        let up = y & half != 0;
        // The quadrants in curve order: lower left, upper left, upper
        // right, lower right.
        let quadrant = match (right, up) {
            (false, false) => 0,
            (false, true) => 1,
            (true, true) => 2,
            (true, false) => 3,
        };
        index += u64::from(half) * u64::from(half) * quadrant;
        // Seen from inside its quadrant, the curve is the whole curve
        // transposed (lower left) or turned over (lower right).
        if !up {
            if right {
                x = last - x;
                y = last - y;
            }
            std::mem::swap(&mut x, &mut y);
        }
        half >>= 1;
    }
    index
}

/// Reorders `points` along the Hilbert curve of [`HILBERT_ORDER`] over their
/// bounding box (a stable sort: points in the same square keep their order)
/// and returns, for each new position, the point's old index. Finite
/// coordinates are expected; the order of non-finite points is unspecified
/// but every point is kept.
pub fn hilbert_sort(points: &mut [Vec2]) -> Vec<usize> {
    if points.is_empty() {
        return Vec::new();
    }
    let (lo, hi) = bounding_box(points);
    let cells = f64::from((1u32 << HILBERT_ORDER) - 1);
    let scale = |extent: f64| {
        if extent > 0.0 && extent.is_finite() {
            cells / extent
        } else {
            0.0
        }
    };
    let (sx, sy) = (scale(hi.x - lo.x), scale(hi.y - lo.y));
    // `as` saturates (and maps NaN to 0), so every key is a valid square.
    let key = |p: &Vec2| {
        hilbert_index(
            HILBERT_ORDER,
            ((p.x - lo.x) * sx) as u32,
            ((p.y - lo.y) * sy) as u32,
        )
    };
    let mut order: Vec<(u64, usize)> = points
        .par_iter()
        .with_min_len(PARALLEL_MIN_POINTS)
        .enumerate()
        .map(|(i, p)| (key(p), i))
        .collect();
    // Keys with their indices are distinct, so an unstable sort gives the
    // stable order (rayon's sort runs sequentially on short slices).
    order.par_sort_unstable();
    let old: Vec<Vec2> = points.to_vec();
    for (p, &(_, i)) in points.iter_mut().zip(&order) {
        *p = old[i];
    }
    order.into_iter().map(|(_, i)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_curve_visits_every_square_once_by_steps_to_a_neighboring_square() {
        for order in 1..=6u32 {
            let side = 1u32 << order;
            let mut at = vec![None; (side * side) as usize];
            for x in 0..side {
                for y in 0..side {
                    let d = hilbert_index(order, x, y) as usize;
                    assert!(at[d].is_none(), "order {order}: index {d} twice");
                    at[d] = Some((x, y));
                }
            }
            let path: Vec<(u32, u32)> = at.into_iter().map(Option::unwrap).collect();
            assert_eq!(path[0], (0, 0));
            assert_eq!(*path.last().unwrap(), (side - 1, 0));
            for w in path.windows(2) {
                let step = w[0].0.abs_diff(w[1].0) + w[0].1.abs_diff(w[1].1);
                assert_eq!(step, 1, "order {order}: {:?} -> {:?}", w[0], w[1]);
            }
        }
    }

    #[test]
    fn order_two_is_the_hand_drawn_curve() {
        // The 4 x 4 Hilbert curve, drawn by hand: rows from y = 3 down.
        let expected = [[5, 6, 9, 10], [4, 7, 8, 11], [3, 2, 13, 12], [0, 1, 14, 15]];
        for (row, line) in expected.iter().enumerate() {
            let y = 3 - row as u32;
            for (x, &d) in line.iter().enumerate() {
                assert_eq!(hilbert_index(2, x as u32, y), d, "square ({x}, {y})");
            }
        }
    }

    /// A deterministic scatter of `n` points in the unit square.
    fn scatter(n: usize) -> Vec<Vec2> {
        (0..n)
            .map(|k| {
                let t = k as f64;
                Vec2::new((t * 0.754_877_666).fract(), (t * 0.569_840_291).fract())
            })
            .collect()
    }

    #[test]
    fn sorting_permutes_the_points_and_reports_where_each_came_from() {
        let before = scatter(5000);
        let mut after = before.clone();
        let old = hilbert_sort(&mut after);
        let mut seen = vec![false; before.len()];
        for (p, &i) in after.iter().zip(&old) {
            assert_eq!(*p, before[i]);
            assert!(!seen[i], "index {i} twice");
            seen[i] = true;
        }
    }

    #[test]
    fn consecutive_points_are_close_after_sorting() {
        // 10,000 points: the mean spacing is 0.01. In the drawn order two
        // consecutive points are about 0.5 apart; along the curve, a few
        // spacings.
        let mut points = scatter(10_000);
        let mean_step = |p: &[Vec2]| {
            p.windows(2).map(|w| w[0].distance(w[1])).sum::<f64>() / (p.len() - 1) as f64
        };
        assert!(mean_step(&points) > 0.3);
        hilbert_sort(&mut points);
        assert!(mean_step(&points) < 0.02, "{}", mean_step(&points));
    }

    #[test]
    fn points_in_one_square_keep_their_order() {
        let mut points = vec![
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 0.0),
        ];
        assert_eq!(hilbert_sort(&mut points), vec![1, 3, 0, 2]);
        let mut same = vec![Vec2::new(2.0, 3.0); 3];
        assert_eq!(hilbert_sort(&mut same), vec![0, 1, 2]);
    }
}
