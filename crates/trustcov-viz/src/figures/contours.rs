//! Contour lines of the sampled density (marching squares), drawn over the
//! cells instead of shading under them, so that the cells keep the colour
//! bar's colours.

use super::DensityGrid;
use std::collections::HashMap;
use trustcov::Vec2;

/// `count` levels evenly spaced strictly inside `range` (none when the range
/// is empty): for 4 levels, 20 %, 40 %, 60 % and 80 % of the way up.
pub fn density_levels(range: (f64, f64), count: usize) -> Vec<f64> {
    let (lo, hi) = range;
    if !lo.is_finite() || !hi.is_finite() || hi <= lo {
        return Vec::new();
    }
    (1..=count)
        .map(|k| lo + (hi - lo) * k as f64 / (count + 1) as f64)
        .collect()
}

/// Which edge of the sample lattice a crossing lies on: `(row, col, vertical)`
/// names the edge from node `(row, col)` to its right neighbor (horizontal)
/// or to the node above it (vertical).
type EdgeId = (usize, usize, bool);

/// The contour lines of `grid` at `level`: polylines through the points of
/// the lattice of samples (the grid cells' centres) where the values,
/// interpolated linearly along lattice edges, equal `level`. Closed contours
/// end where they start. Squares with a corner outside Q are skipped, so a
/// line may end at Q's boundary.
pub fn contour_lines(grid: &DensityGrid, level: f64) -> Vec<Vec<Vec2>> {
    let (cols, rows) = grid.dims;
    let value = |r: usize, c: usize| grid.values[r * cols + c];
    let node = |r: usize, c: usize| {
        Vec2::new(
            grid.origin.x + (c as f64 + 0.5) * grid.step.x,
            grid.origin.y + (r as f64 + 0.5) * grid.step.y,
        )
    };
    let mut points: HashMap<EdgeId, Vec2> = HashMap::new();
    let mut segments: Vec<(EdgeId, EdgeId)> = Vec::new();
    for r in 0..rows.saturating_sub(1) {
        for c in 0..cols.saturating_sub(1) {
            // Corners counter-clockwise from the lower left.
            let at = [(r, c), (r, c + 1), (r + 1, c + 1), (r + 1, c)];
            let Some(v) = at
                .iter()
                .map(|&(r, c)| value(r, c))
                .collect::<Option<Vec<f64>>>()
            else {
                continue;
            };
            let above: Vec<bool> = v.iter().map(|&x| x >= level).collect();
            // Edges between corners (a, b) and their lattice names.
            let edges: [(usize, usize, EdgeId); 4] = [
                (0, 1, (r, c, false)),     // bottom
                (1, 2, (r, c + 1, true)),  // right
                (3, 2, (r + 1, c, false)), // top
                (0, 3, (r, c, true)),      // left
            ];
            let mut crossed = Vec::with_capacity(4);
            for (k, &(a, b, id)) in edges.iter().enumerate() {
                if above[a] != above[b] {
                    let t = (level - v[a]) / (v[b] - v[a]);
                    let (pa, pb) = (node(at[a].0, at[a].1), node(at[b].0, at[b].1));
                    points.entry(id).or_insert(pa + (pb - pa) * t);
                    crossed.push(k);
                }
            }
            let id = |k: usize| edges[k].2;
            match crossed.len() {
                2 => segments.push((id(crossed[0]), id(crossed[1]))),
                4 => {
                    // A saddle: the mean of the corners decides whether the
                    // two high corners are joined through the middle.
                    let centre_above = v.iter().sum::<f64>() / 4.0 >= level;
                    let (bottom, right, top, left) = (id(0), id(1), id(2), id(3));
                    // Cutting off the low corners when the middle is high,
                    // the high ones when it is low.
                    let cut_corner_1 = above[0] == centre_above;
                    if cut_corner_1 {
                        segments.push((bottom, right));
                        segments.push((top, left));
                    } else {
                        segments.push((bottom, left));
                        segments.push((right, top));
                    }
                }
                _ => {}
            }
        }
    }
    chain(&segments, &points)
}

/// Joins segments that share an edge crossing into polylines, in the order
/// the segments were found (so the result is deterministic).
fn chain(segments: &[(EdgeId, EdgeId)], points: &HashMap<EdgeId, Vec2>) -> Vec<Vec<Vec2>> {
    let mut at_edge: HashMap<EdgeId, Vec<usize>> = HashMap::new();
    for (k, &(a, b)) in segments.iter().enumerate() {
        at_edge.entry(a).or_default().push(k);
        at_edge.entry(b).or_default().push(k);
    }
    let mut used = vec![false; segments.len()];
    let mut lines = Vec::new();
    for start in 0..segments.len() {
        if used[start] {
            continue;
        }
        used[start] = true;
        let (a, b) = segments[start];
        let mut ids = std::collections::VecDeque::from([a, b]);
        // Grow at the back, then at the front.
        for front in [false, true] {
            loop {
                let end = if front { ids[0] } else { ids[ids.len() - 1] };
                let next = at_edge[&end].iter().copied().find(|&k| !used[k]);
                let Some(k) = next else { break };
                used[k] = true;
                let (p, q) = segments[k];
                let other = if p == end { q } else { p };
                if front {
                    ids.push_front(other);
                } else {
                    ids.push_back(other);
                }
            }
        }
        lines.push(ids.iter().map(|id| points[id]).collect());
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;
    use trustcov::ConvexPolygon;

    fn grid(f: &dyn Fn(Vec2) -> f64, res: usize) -> DensityGrid {
        let env = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
        DensityGrid::sample(&env, f, res)
    }

    #[test]
    fn contours_of_a_linear_field_lie_exactly_on_its_level_sets() {
        // Linear interpolation along edges is exact for a linear field.
        let f = |q: Vec2| q.x + 2.0 * q.y;
        let g = grid(&f, 20);
        for level in [3.3, 10.0, 17.77] {
            let lines = contour_lines(&g, level);
            assert_eq!(lines.len(), 1, "one straight line across the box");
            assert!(lines[0].len() > 5);
            for q in &lines[0] {
                assert!((f(*q) - level).abs() < 1e-9, "{q:?}");
            }
        }
    }

    #[test]
    fn a_single_peak_gives_one_closed_contour_per_level() {
        let f = |q: Vec2| (-0.5 * ((q.x - 5.0).powi(2) + (q.y - 5.0).powi(2)) / 2.0).exp();
        let g = grid(&f, 72);
        for level in density_levels(g.range, 4) {
            let lines = contour_lines(&g, level);
            assert_eq!(lines.len(), 1, "level {level}");
            let line = &lines[0];
            assert_eq!(line.first(), line.last(), "closed");
            // On the circle where the Gaussian equals the level, within the
            // interpolation error of the sampling step.
            let radius = (-4.0 * level.ln()).sqrt();
            for q in line {
                let d = ((q.x - 5.0).powi(2) + (q.y - 5.0).powi(2)).sqrt();
                assert!((d - radius).abs() < 0.05, "level {level}: {d} vs {radius}");
            }
        }
    }

    #[test]
    fn levels_are_strictly_inside_the_range() {
        assert_eq!(density_levels((0.0, 1.0), 4), vec![0.2, 0.4, 0.6, 0.8]);
        assert!(density_levels((1.0, 1.0), 4).is_empty());
        assert!(contour_lines(&grid(&|_| 1.0, 8), 1.5).is_empty());
    }
}
