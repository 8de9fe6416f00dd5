//! The whole power diagram: a parallel map of the per-cell clipper over the
//! sites, with candidates from a spatial index and a provable stopping rule.

use rayon::prelude::*;

use super::cell_search::{CellSearch, SearchScratch};
use super::cells::{CellBlock, Span, MAX_CELLS_PER_BLOCK};
use super::neighbors::PackedEdge;
use super::power_cell::clipping_tolerance;
use super::site_grid::{GridSearch, SiteGrid, SITES_PER_BUCKET};
use super::site_tree::TreeSearch;
use super::{CellRef, ConvexPolygon, NeighborEdge, PowerDiagram, Site, Vec2};
use crate::prefetch::prefetch;
use crate::simulation::scenario::limits::{self, fmt_num};

/// The cells of a search in slot order (neighbors sit together in
/// memory): the blocks that store them, and the site and span of the cell
/// of each slot; and what the assembly checks, gathered while each cell
/// was still in cache.
struct SlotCells {
    blocks: Vec<CellBlock>,
    sites: Vec<usize>,
    spans: Vec<Span>,
    /// The edges `(i, j)` of cell i too short to be surely seen from both
    /// sides ([`may_be_one_sided`]), in slot order.
    short_edges: Vec<(usize, usize)>,
    /// Whether some cell met a site at its own position (coincident
    /// sites, the only ones that give an edge to an empty cell).
    met_coincident: bool,
}

/// The cells of a search in slot order, and a value for each.
type Computed<V> = (SlotCells, Vec<V>);

/// The number of sites from which [`power_diagram`] computes cells on
/// several threads.
const PARALLEL_MIN_SITES: usize = 64;

/// Why a set of sites was rejected by [`validate_sites`].
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum SiteError {
    /// A position with a NaN or infinite coordinate.
    #[error("site {index}: position ({x}, {y}) is not finite")]
    NonFinitePosition {
        /// The site's index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A NaN or infinite weight.
    #[error("site {index}: weight {weight} is not finite")]
    NonFiniteWeight {
        /// The site's index.
        index: usize,
        /// Its weight.
        weight: f64,
    },
    /// A site outside the environment.
    #[error("site {index}: position ({x}, {y}) lies outside the environment")]
    OutsideEnvironment {
        /// The site's index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A coordinate beyond the supported range
    /// ([`MAX_COORDINATE`](crate::simulation::scenario::limits::MAX_COORDINATE)).
    #[error(
        "site {index}: position ({}, {}) is outside the supported range: |x| and |y| must be at most {}",
        fmt_num(*x), fmt_num(*y), fmt_num(limits::MAX_COORDINATE)
    )]
    PositionOutOfRange {
        /// The site's index.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },
    /// A weight beyond the supported range
    /// ([`MAX_WEIGHT`](crate::simulation::scenario::limits::MAX_WEIGHT)).
    #[error(
        "site {index}: weight {} is outside the supported range: |w| must be at most {}",
        fmt_num(*weight), fmt_num(limits::MAX_WEIGHT)
    )]
    WeightOutOfRange {
        /// The site's index.
        index: usize,
        /// Its weight.
        weight: f64,
    },
    /// An environment outside the supported range: a vertex beyond
    /// `MAX_COORDINATE`, or a diameter below `MIN_DIAMETER` or below
    /// `MIN_RELATIVE_DIAMETER` times its largest coordinate.
    #[error("the environment is outside the supported range: {reason}")]
    EnvironmentOutOfRange {
        /// What is out of range, with the value.
        reason: String,
    },
}

impl SiteError {
    /// The index of the offending site, or `None` when the environment is at
    /// fault.
    pub fn site(&self) -> Option<usize> {
        match *self {
            SiteError::NonFinitePosition { index, .. }
            | SiteError::NonFiniteWeight { index, .. }
            | SiteError::OutsideEnvironment { index, .. }
            | SiteError::PositionOutOfRange { index, .. }
            | SiteError::WeightOutOfRange { index, .. } => Some(index),
            SiteError::EnvironmentOutOfRange { .. } => None,
        }
    }
}

/// Checks that the environment and the sites lie in the range in which the
/// diagram and the moments are computed to full accuracy (the limits of
/// [`crate::simulation::scenario::limits`]: coordinates at most
/// `MAX_COORDINATE`, weights at most `MAX_WEIGHT`, the environment's diameter
/// at least `MIN_DIAMETER` and `MIN_RELATIVE_DIAMETER` times its largest
/// coordinate), and that every site has a finite position inside
/// `environment` and a finite weight, naming the first offending site.
pub fn validate_sites(sites: &[Site], environment: &ConvexPolygon) -> Result<(), SiteError> {
    validate_environment(environment)?;
    for (index, site) in sites.iter().enumerate() {
        let Vec2 { x, y } = site.position;
        if !site.position.is_finite() {
            return Err(SiteError::NonFinitePosition { index, x, y });
        }
        if !site.weight.is_finite() {
            return Err(SiteError::NonFiniteWeight {
                index,
                weight: site.weight,
            });
        }
        if x.abs() > limits::MAX_COORDINATE || y.abs() > limits::MAX_COORDINATE {
            return Err(SiteError::PositionOutOfRange { index, x, y });
        }
        if site.weight.abs() > limits::MAX_WEIGHT {
            return Err(SiteError::WeightOutOfRange {
                index,
                weight: site.weight,
            });
        }
        if !environment.contains(site.position) {
            return Err(SiteError::OutsideEnvironment { index, x, y });
        }
    }
    Ok(())
}

/// The environment part of [`validate_sites`].
fn validate_environment(environment: &ConvexPolygon) -> Result<(), SiteError> {
    let out = |reason: String| Err(SiteError::EnvironmentOutOfRange { reason });
    let largest = environment
        .vertices()
        .iter()
        .map(|v| v.x.abs().max(v.y.abs()))
        .fold(0.0, f64::max);
    if largest > limits::MAX_COORDINATE {
        return out(format!(
            "a vertex coordinate of {} is beyond {}",
            fmt_num(largest),
            fmt_num(limits::MAX_COORDINATE)
        ));
    }
    let diameter = environment.diameter();
    if diameter < limits::MIN_DIAMETER {
        return out(format!(
            "its diameter {} is below {}",
            fmt_num(diameter),
            fmt_num(limits::MIN_DIAMETER)
        ));
    }
    if largest > 1.0 && diameter < limits::MIN_RELATIVE_DIAMETER * largest {
        return out(format!(
            "its diameter {} is below {} times its largest coordinate {}",
            fmt_num(diameter),
            fmt_num(limits::MIN_RELATIVE_DIAMETER),
            fmt_num(largest)
        ));
    }
    match thin_environment(environment) {
        Some(reason) => out(reason),
        None => Ok(()),
    }
}

/// Why `environment` is too thin for its cells to be exact, or `None`: its
/// width below [`MIN_RELATIVE_WIDTH`](limits::MIN_RELATIVE_WIDTH) times its
/// largest `|coordinate|` (its points' coordinates then no longer tell
/// them apart across it), or its diameter over its width above
/// [`MAX_ASPECT_RATIO`](limits::MAX_ASPECT_RATIO) (the clipping tolerance,
/// `1e-12` of the diameter, then grows towards the width). Used by
/// [`validate_sites`] and by scenario validation.
pub fn thin_environment(environment: &ConvexPolygon) -> Option<String> {
    let width = environment.width();
    let diameter = environment.diameter();
    let largest = environment
        .vertices()
        .iter()
        .map(|v| v.x.abs().max(v.y.abs()))
        .fold(0.0, f64::max);
    if diameter > limits::MAX_ASPECT_RATIO * width {
        return Some(format!(
            "its width {} is below 1/{} of its diameter {} (aspect ratio {}, at most {})",
            fmt_num(width),
            fmt_num(limits::MAX_ASPECT_RATIO),
            fmt_num(diameter),
            fmt_num(diameter / width),
            fmt_num(limits::MAX_ASPECT_RATIO)
        ));
    }
    if width < limits::MIN_RELATIVE_WIDTH * largest {
        return Some(format!(
            "its width {} is below {} times its largest coordinate {}",
            fmt_num(width),
            fmt_num(limits::MIN_RELATIVE_WIDTH),
            fmt_num(largest)
        ));
    }
    None
}

/// Computes the power diagram (eq. 1) of `sites` inside `environment`, one
/// cell per site in parallel (rayon); the result does not depend on the
/// number of threads.
///
/// Each cell is Q clipped by the half-planes of its candidates, nearest
/// first, until a stopping rule proves that no other site can cut it: a site
/// j cuts the cell only if some vertex v of the current cell is nearer to it
/// in power distance, `|v - p_j|^2 - w_j < |v - p_i|^2 - w_i`, so a region
/// whose sites are all at least `D_v` from every vertex v and have weights at
/// most `w_max` is ruled out once `D_v^2 - w_max >= |v - p_i|^2 - w_i` at
/// every vertex. Two indexes supply the candidates and the regions:
///
/// - a uniform bucket grid (`SiteGrid`, rings of buckets around `p_i`, the
///   region being everything beyond the rings searched so far, with the
///   largest weight overall), the fastest for sites spread evenly with
///   weights small next to the squared spacing, as in a running swarm;
/// - a k-d tree (`SiteTree`, whose nodes know their box and their own
///   largest weight), which keeps the search local, O(log n) nodes per cell,
///   for clustered sites and for weights that vary from place to place.
///
/// The grid is used when no bucket holds more than 20 sites (8 times its
/// mean) and the weights span at most 4 squared mean spacings between
/// sites; otherwise the tree. The cells are the
/// same either way (up to round-off); the diagram costs O(n log n) at worst.
///
/// Shared edges shorter than the clipping tolerance (`1e-12` times the
/// diameter of Q) are dropped, and an edge that only one of its two cells
/// found is dropped too, so that the neighbor relation is symmetric.
///
/// Sites are expected to be finite (see [`validate_sites`]); non-finite input
/// gives meaningless cells but never a panic.
pub fn power_diagram(sites: &[Site], environment: &ConvexPolygon) -> PowerDiagram {
    power_diagram_with_stats(sites, environment).0
}

/// How much searching a [`power_diagram`] took: the work counts that show
/// the candidate search stays local (O(log n) per cell), whatever the
/// layout of the sites.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct DiagramStats {
    /// Candidate sites offered to the clippers, over all cells.
    pub candidates_examined: usize,
    /// The most candidate sites offered for one cell.
    pub max_candidates_per_cell: usize,
    /// Index regions (tree nodes, bucket rings) examined, over all cells.
    pub regions_examined: usize,
    /// Cells certified with the relaxed tolerance of an expensive search
    /// (a cut smaller than the uncertainty of its vertex ignored; see
    /// docs/geometry.md, "Degenerate layouts"); 0 means every cell is exact
    /// to the clipping tolerance.
    pub relaxed_cells: usize,
    /// Vertices of the cells examined by the clips and the index's node
    /// tests, over all cells: the work that grows with the size of a cell
    /// (a cell with many neighbors costs more per candidate), which the
    /// candidate counts do not show.
    pub vertices_examined: usize,
}

/// [`power_diagram`] with the work counts of its candidate search.
pub fn power_diagram_with_stats(
    sites: &[Site],
    environment: &ConvexPolygon,
) -> (PowerDiagram, DiagramStats) {
    let (relative, range) = relative_weights(sites, environment);
    let (computed, stats) = match SiteIndex::choose(&relative, range) {
        SiteIndex::Grid(search) => compute_cells(&search, environment, &|_| ()),
        SiteIndex::Tree(search) => compute_cells(&search, environment, &|_| ()),
    };
    (assemble(computed, sites, environment).0, stats)
}

/// [`power_diagram`] and `f(i, vertices of cell i)` for every cell, in
/// index order: `f` runs on the thread that computed the cell, right after
/// it, while its vertices are still in cache (for the masses and centroids
/// of every cell, a second pass over a million cells costs a tenth of the
/// diagram). The diagram is exactly (bit for bit) that of
/// [`power_diagram`], and the vertices `f` sees are those of its cells.
pub fn power_diagram_with_values<T: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    f: impl Fn(usize, &[Vec2]) -> T + Sync,
) -> (PowerDiagram, Vec<T>) {
    power_diagram_with_cells(sites, environment, |cell| f(cell.site, cell.vertices))
}

/// [`power_diagram`] and `f(cell)` for every cell, in index order, each
/// computed right after its cell on the thread that computed it. `f` sees
/// the diagram's final cell, neighbor edges included: the few cells whose
/// edges the passes after the search change (an edge seen from one side
/// only, coincident sites) are given to `f` again once changed, and that
/// value is kept. So the values are those of mapping `f` over
/// `power_diagram(sites, environment).cells()`, bit for bit.
pub fn power_diagram_with_cells<T: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    f: impl Fn(CellRef<'_>) -> T + Sync,
) -> (PowerDiagram, Vec<T>) {
    let (relative, range) = relative_weights(sites, environment);
    let (computed, _) = match SiteIndex::choose(&relative, range) {
        SiteIndex::Grid(search) => compute_cells(&search, environment, &f),
        SiteIndex::Tree(search) => compute_cells(&search, environment, &f),
    };
    assemble_evaluated(computed, sites, environment, &f)
}

/// [`power_diagram_warm`] and `f(cell)` for every cell, as
/// [`power_diagram_with_cells`] gives them for the cold diagram (the
/// values are those of mapping `f` over `power_diagram_warm(sites,
/// environment, previous).cells()`).
pub fn power_diagram_warm_with_cells<T: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    previous: &PowerDiagram,
    f: impl Fn(CellRef<'_>) -> T + Sync,
) -> (PowerDiagram, Vec<T>) {
    let (computed, _) = warm_cells(sites, environment, previous, &f);
    assemble_evaluated(computed, sites, environment, &f)
}

/// [`assemble`], then `f` again on the cells whose edges its passes
/// changed, so that every value is `f` of the finished cell.
fn assemble_evaluated<T: Send>(
    computed: Computed<T>,
    sites: &[Site],
    environment: &ConvexPolygon,
    f: &impl Fn(CellRef<'_>) -> T,
) -> (PowerDiagram, Vec<T>) {
    let (diagram, mut values, changed) = assemble(computed, sites, environment);
    for i in changed {
        values[i] = f(diagram.cell(i));
    }
    (diagram, values)
}

/// The diagram from its cells in slot order, each with a value: each
/// cell's span (and value) put at its site's index, then the edges mended
/// ([`make_neighbors_consistent`], from the short edges and the coincident
/// sites the search saw), which also gives the indices of the cells whose
/// edges changed.
fn assemble<V: Send>(
    (computed, values): Computed<V>,
    sites: &[Site],
    environment: &ConvexPolygon,
) -> (PowerDiagram, Vec<V>, Vec<usize>) {
    let tolerance = clipping_tolerance(environment);
    let positions = IndexPositions::of(&computed.sites, |&site| site);
    let SlotCells {
        blocks,
        spans,
        short_edges,
        met_coincident,
        ..
    } = computed;
    let spans = into_index_order(spans, &positions);
    let values = into_index_order(values, &positions);
    let mut diagram = PowerDiagram::from_parts(blocks, spans);
    let changed =
        make_neighbors_consistent(&mut diagram, sites, tolerance, met_coincident, &short_edges);
    (diagram, values, changed)
}

/// Where the entry of each index is in a vector of one entry for each
/// index `0..n` in any order: a permutation of `0..n`, checked when built,
/// which is what lets [`into_index_order`] move the entries out unchecked.
struct IndexPositions(Vec<usize>);

impl IndexPositions {
    /// The positions in `values` (entry k has index `index_of(&values[k])`),
    /// on several threads from [`PARALLEL_MIN_SITES`] entries on (a million
    /// stores at random indices took a hundredth of a second on one).
    ///
    /// # Panics
    ///
    /// When the indices are not a permutation of `0..n` (a bug of the
    /// search).
    fn of<T: Sync>(values: &[T], index_of: impl Fn(&T) -> usize + Sync) -> Self {
        use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
        let n = values.len();
        let unset = || AtomicUsize::new(usize::MAX);
        let parallel = n >= PARALLEL_MIN_SITES;
        let position_of: Vec<AtomicUsize> = if parallel {
            (0..n).into_par_iter().map(|_| unset()).collect()
        } else {
            (0..n).map(|_| unset()).collect()
        };
        let place = |(k, value): (usize, &T)| {
            let i = index_of(value);
            let Some(slot) = position_of.get(i) else {
                panic!("index {i} out of 0..{n}");
            };
            slot.store(k, Relaxed);
        };
        // n stores into n slots: every slot is set only if no index came
        // twice, so that is all there is to check once they are done.
        let all_set = |slot: &AtomicUsize| slot.load(Relaxed) != usize::MAX;
        let permutation = if parallel {
            values.par_iter().enumerate().for_each(place);
            position_of.par_iter().all(all_set)
        } else {
            values.iter().enumerate().for_each(place);
            position_of.iter().all(all_set)
        };
        assert!(permutation, "some index missing, another twice");
        IndexPositions(
            position_of
                .into_iter()
                .map(AtomicUsize::into_inner)
                .collect(),
        )
    }
}

/// How many entries ahead [`into_index_order`] starts loading the entry it
/// will move.
const REORDER_LOOKAHEAD: usize = 16;

/// `values`, which hold one entry for each index `0..n` in any order
/// (where each index's entry is: `positions`), rearranged into index
/// order; in parallel from [`PARALLEL_MIN_SITES`] entries on (the cells
/// come in the search's bucket order, and moving a million of them into
/// robot order one by one was a serial tenth of the diagram's time).
fn into_index_order<T: Send>(values: Vec<T>, positions: &IndexPositions) -> Vec<T> {
    let n = values.len();
    let position_of = &positions.0;
    assert_eq!(position_of.len(), n, "one position per entry");
    if n < PARALLEL_MIN_SITES {
        let mut slots: Vec<Option<T>> = values.into_iter().map(Some).collect();
        return position_of
            .iter()
            .map(|&k| slots[k].take().expect("a permutation"))
            .collect();
    }
    /// The values' buffer, read from several threads at distinct positions.
    struct Source<T>(*const T);
    // SAFETY: each thread reads (moves out) distinct entries, see below.
    unsafe impl<T: Send> Sync for Source<T> {}
    impl<T> Source<T> {
        /// # Safety
        /// `k` in bounds, and each `k` read at most once.
        unsafe fn take(&self, k: usize) -> T {
            unsafe { std::ptr::read(self.0.add(k)) }
        }
    }
    let mut values = std::mem::ManuallyDrop::new(values);
    let source = Source(values.as_ptr());
    // SAFETY: `position_of` is a permutation of `0..n` (checked when the
    // `IndexPositions` was built; its length checked above), so
    // every entry of the buffer is moved out exactly once; the buffer is
    // then freed without dropping its (moved) entries. Should anything
    // panic in between, the entries not yet moved leak, none is dropped
    // twice.
    // The entries are read at random: each is asked for REORDER_LOOKAHEAD
    // entries ahead, so that the loads overlap (at a million cells the
    // gather of spans and values took 0.016-0.074 s without the hints,
    // 0.012-0.016 s with them).
    let ordered: Vec<T> = position_of
        .par_iter()
        .enumerate()
        .map(|(i, &k)| {
            if let Some(&ahead) = position_of.get(i + REORDER_LOOKAHEAD) {
                prefetch(source.0.wrapping_add(ahead));
            }
            unsafe { source.take(k) }
        })
        .collect();
    unsafe {
        values.set_len(0);
        std::mem::ManuallyDrop::drop(&mut values);
    }
    ordered
}

/// The work counts of the cell just computed in `scratch`.
fn work_of(scratch: &SearchScratch<'_>) -> DiagramStats {
    DiagramStats {
        candidates_examined: scratch.examined,
        max_candidates_per_cell: scratch.examined,
        regions_examined: scratch.regions,
        relaxed_cells: usize::from(scratch.relaxed),
        vertices_examined: scratch.clipper.vertices_examined(),
    }
}

impl DiagramStats {
    /// The counts of two sets of cells together (sums, and the larger
    /// maximum: the same whatever the order of adding).
    fn add(self, other: DiagramStats) -> DiagramStats {
        DiagramStats {
            candidates_examined: self.candidates_examined + other.candidates_examined,
            max_candidates_per_cell: self
                .max_candidates_per_cell
                .max(other.max_candidates_per_cell),
            regions_examined: self.regions_examined + other.regions_examined,
            relaxed_cells: self.relaxed_cells + other.relaxed_cells,
            vertices_examined: self.vertices_examined + other.vertices_examined,
        }
    }
}

/// The [`power_diagram`] of `sites`, warm-started from `previous` (typically
/// the diagram of the same robots one step earlier): each cell is first
/// cut by the sites that were its neighbors in `previous` (by index;
/// `previous` may have fewer or more cells than there are sites, and
/// indices at or past `sites.len()` are ignored): built directly from
/// their bisectors while they still bound it edge by edge in the old
/// counter-clockwise order, else clipped by them nearest first; then
/// completed and certified by the stopping rule of the index (the grid: one
/// block of buckets covering, about every vertex v, the disc that holds
/// every site nearer to v in power distance; the tree: the search from the
/// root), so the cells are those of the cold diagram whatever `previous`
/// holds, a poor hint only costing time (a grid cell whose block is wider
/// than 7 buckets, or without a hint, is searched cold).
///
/// The neighbor sets are those of [`power_diagram`]; the vertices agree to
/// round-off, not bit for bit: a clip computes its new vertices from the
/// polygon it cuts, so clipping by the same sites in another order moves
/// a vertex by a few units in its last place (`1e-15` of Q's diameter).
/// In degenerate layouts (an edge within the clipping tolerance of zero
/// length, four cells meeting at a point) the two can differ as two cold
/// searches in different orders do.
pub fn power_diagram_warm(
    sites: &[Site],
    environment: &ConvexPolygon,
    previous: &PowerDiagram,
) -> PowerDiagram {
    power_diagram_warm_with_stats(sites, environment, previous).0
}

/// [`power_diagram_warm`] with the work counts of its candidate search (a
/// good hint shows as fewer candidates than [`power_diagram_with_stats`]).
pub fn power_diagram_warm_with_stats(
    sites: &[Site],
    environment: &ConvexPolygon,
    previous: &PowerDiagram,
) -> (PowerDiagram, DiagramStats) {
    let (computed, stats) = warm_cells(sites, environment, previous, &|_| ());
    (assemble(computed, sites, environment).0, stats)
}

/// Every cell of the diagram of `sites` warm-started from `previous`, in
/// slot order, each with `value(cell)`, and the work counts.
fn warm_cells<V: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    previous: &PowerDiagram,
    value: &(impl Fn(CellRef<'_>) -> V + Sync),
) -> (Computed<V>, DiagramStats) {
    let (relative, range) = relative_weights(sites, environment);
    let sites = &relative[..];
    match SiteIndex::choose(sites, range) {
        SiteIndex::Grid(search) => compute_blocks(
            search.len(),
            environment,
            |scratch, slot| search.warm_cell(slot, sites, previous, scratch),
            value,
        ),
        SiteIndex::Tree(search) => compute_blocks(
            search.len(),
            environment,
            |scratch, slot| search.warm_cell(slot, sites, previous, scratch),
            value,
        ),
    }
}

/// [`power_cell_values`] with every cell warm-started from `previous` as in
/// [`power_diagram_warm`] (the vertices then agree with the cold ones to
/// round-off, not bit for bit).
pub fn power_cell_values_warm<T: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    previous: &PowerDiagram,
    f: impl Fn(usize, &[Vec2]) -> T + Sync,
) -> Vec<T> {
    let (relative, range) = relative_weights(sites, environment);
    let sites = &relative[..];
    let computed = match SiteIndex::choose(sites, range) {
        SiteIndex::Grid(search) => map_cells(
            search.len(),
            environment,
            |scratch, slot| search.warm_cell(slot, sites, previous, scratch),
            &f,
        ),
        SiteIndex::Tree(search) => map_cells(
            search.len(),
            environment,
            |scratch, slot| search.warm_cell(slot, sites, previous, scratch),
            &f,
        ),
    };
    in_index_order(computed)
}

/// `values[k]` placed at index `indices[k]`.
fn in_index_order<T: Send>((indices, values): (Vec<usize>, Vec<T>)) -> Vec<T> {
    into_index_order(values, &IndexPositions::of(&indices, |&i| i))
}

/// `f(i, vertices of cell i)` for every cell of the [`power_diagram`] of
/// `sites`, in index order, without keeping the diagram: each cell is
/// computed, handed to `f` (in parallel, on the thread that computed it)
/// and dropped, and no neighbor edge is built. The vertices are exactly
/// (bit for bit) those of `power_diagram(sites, environment).cell(i)`:
/// the same search and clips, only the neighbor edges and the passes that
/// adjust them are skipped. For a quantity of every cell that needs only its
/// polygon, such as the cost H of the Voronoi cells.
pub fn power_cell_values<T: Send>(
    sites: &[Site],
    environment: &ConvexPolygon,
    f: impl Fn(usize, &[Vec2]) -> T + Sync,
) -> Vec<T> {
    let (relative, range) = relative_weights(sites, environment);
    let computed = match SiteIndex::choose(&relative, range) {
        SiteIndex::Grid(search) => map_cells(
            search.len(),
            environment,
            |scratch, slot| search.cell(slot, scratch),
            &f,
        ),
        SiteIndex::Tree(search) => map_cells(
            search.len(),
            environment,
            |scratch, slot| search.cell(slot, scratch),
            &f,
        ),
    };
    in_index_order(computed)
}

/// The candidate search [`power_diagram`] uses for a set of sites.
enum SiteIndex<'s> {
    Grid(GridSearch<'s>),
    Tree(TreeSearch<'s>),
}

impl<'s> SiteIndex<'s> {
    /// The bucket grid when no bucket holds more than
    /// [`GRID_MAX_OCCUPANCY`] sites and the weights span at most
    /// [`GRID_MAX_WEIGHT_SPAN`] squared bucket sizes (or there are very few
    /// sites), the k-d tree otherwise; `(w_min, w_max)` is the weight range
    /// of `sites` ([`weight_range`]).
    fn choose(sites: &'s [Site], (w_min, w_max): (f64, f64)) -> Self {
        let positions: Vec<Vec2> = if sites.len() >= PARALLEL_MIN_SITES {
            sites.par_iter().map(|s| s.position).collect()
        } else {
            sites.iter().map(|s| s.position).collect()
        };
        let grid = SiteGrid::new(&positions);
        let even = grid.max_occupancy() <= GRID_MAX_OCCUPANCY
            && w_max - w_min <= GRID_MAX_WEIGHT_SPAN * grid.bucket_size().powi(2);
        if even || sites.len() <= LEAF_ONLY {
            SiteIndex::Grid(GridSearch::new(grid, sites, w_max))
        } else {
            SiteIndex::Tree(TreeSearch::new(sites))
        }
    }
}

/// `sites` with every weight less the common offset of [`weight_offset`]
/// (borrowed as they are when it is 0, as for every ordinary input), and
/// the weight range of the sites returned ([`weight_range`]). A power
/// diagram depends only on the differences of the weights, so the cells
/// are those of `sites`; the shift keeps the power distances that the
/// search compares to their digits when the weights are far larger than
/// any squared distance in Q.
fn relative_weights<'s>(
    sites: &'s [Site],
    environment: &ConvexPolygon,
) -> (std::borrow::Cow<'s, [Site]>, (f64, f64)) {
    let range = weight_range(sites);
    let offset = weight_offset(range, environment);
    if offset == 0.0 {
        return (std::borrow::Cow::Borrowed(sites), range);
    }
    let shift = |s: &Site| Site::new(s.position, s.weight - offset);
    let shifted: Vec<Site> = if sites.len() >= PARALLEL_MIN_SITES {
        sites.par_iter().map(shift).collect()
    } else {
        sites.iter().map(shift).collect()
    };
    let range = weight_range(&shifted);
    (std::borrow::Cow::Owned(shifted), range)
}

/// The common offset subtracted from the weights (range `(w_min, w_max)`)
/// before the cells of `environment` are computed: `w_max` when some `|w|`
/// exceeds the squared diameter of Q, else 0 (the weights are then used as
/// given).
///
/// Why `w_max`: the heaviest site's cell holds its own position, and a site
/// i with a non-empty cell has, at a point q of it, `w_max - w_i <= |q -
/// p_max|^2 - |q - p_i|^2 <= diam(Q)^2`. So every weight that matters lies
/// within `diam(Q)^2` of `w_max`, and `w_i - w_max` is then computed to a
/// relative `2^-53` of that, the round-off of a squared distance; lighter
/// sites have empty cells however their shifted weight is rounded. Without
/// the shift, `|v - p_i|^2 - w_i` at `|w| = 1e18` keeps no digit of a
/// squared distance of 100.
pub(crate) fn weight_offset((w_min, w_max): (f64, f64), environment: &ConvexPolygon) -> f64 {
    let squared_diameter = environment.diameter().powi(2);
    if w_max.is_finite() && w_min.abs().max(w_max.abs()) > squared_diameter {
        w_max
    } else {
        0.0
    }
}

/// The smallest and the largest weight of `sites` (infinite and minus
/// infinite when there is none).
fn weight_range(sites: &[Site]) -> (f64, f64) {
    let range = |(lo, hi): (f64, f64), (a, b): (f64, f64)| (lo.min(a), hi.max(b));
    let none = (f64::INFINITY, f64::NEG_INFINITY);
    if sites.len() >= PARALLEL_MIN_SITES {
        sites
            .par_iter()
            .map(|s| (s.weight, s.weight))
            .reduce(|| none, range)
    } else {
        sites.iter().map(|s| (s.weight, s.weight)).fold(none, range)
    }
}

/// The grid is used only when no bucket holds more sites than this (eight
/// times its mean occupancy, [`SITES_PER_BUCKET`]: of evenly spread sites,
/// fewer than one bucket in 10^11 holds that many) ...
const GRID_MAX_OCCUPANCY: usize = (8.0 * SITES_PER_BUCKET) as usize;

/// ... and the weights span at most this many squared bucket sizes (four
/// squared mean spacings between sites).
const GRID_MAX_WEIGHT_SPAN: f64 = 4.0 / SITES_PER_BUCKET;

/// Below this many sites the choice of index does not matter.
const LEAF_ONLY: usize = 16;

/// Every cell of `search` with its neighbor edges and `value(cell)`, in
/// slot order (neighbors sit together in memory), and the work counts.
fn compute_cells<V: Send>(
    search: &impl CellSearch,
    environment: &ConvexPolygon,
    value: &(impl Fn(CellRef<'_>) -> V + Sync),
) -> (Computed<V>, DiagramStats) {
    compute_blocks(
        search.len(),
        environment,
        |scratch, slot| search.cell(slot, scratch),
        value,
    )
}

/// The number of cells computed into one block for a diagram of `len`
/// cells: up to [`MAX_CELLS_PER_BLOCK`], and at least 64 blocks while
/// blocks keep 16 cells or more (the blocks are what the threads share
/// out). It depends on `len` only, so the diagram does not depend on the
/// number of threads.
fn cells_per_block(len: usize) -> usize {
    (len / 64).clamp(16, MAX_CELLS_PER_BLOCK)
}

/// The cell of every slot `0..len`, which `search(scratch, slot)` leaves
/// in the clipper, with its neighbor edges and `value(cell)`, in slot
/// order, and the work counts. The slots are computed in blocks of
/// [`cells_per_block`], each block's cells stored together
/// ([`CellBlock`]): two allocations per block, not two per cell. Each
/// block writes the sites and spans of its slots in place.
fn compute_blocks<V: Send>(
    len: usize,
    environment: &ConvexPolygon,
    search: impl Fn(&mut SearchScratch<'_>, usize) + Sync,
    value: &(impl Fn(CellRef<'_>) -> V + Sync),
) -> (Computed<V>, DiagramStats) {
    let per_block = cells_per_block(len);
    let sure_squared = sure_two_sided_squared(clipping_tolerance(environment));
    let mut sites = vec![0; len];
    let mut spans = vec![Span::default(); len];
    let one_block =
        |w: &mut Worker<'_, '_>, (b, (sites, spans)): (usize, (&mut [usize], &mut [Span]))| {
            let (vertices, edges) = w.expected_sizes(sites.len());
            let mut block = BlockOut {
                cells: CellBlock::with_capacity(vertices, edges),
                values: Vec::with_capacity(sites.len()),
                short_edges: Vec::new(),
                met_coincident: false,
            };
            for (k, (site_k, span_k)) in sites.iter_mut().zip(spans.iter_mut()).enumerate() {
                search(&mut w.scratch, b * per_block + k);
                w.count_cell();
                let clipper = &mut w.scratch.clipper;
                let site = clipper.index();
                let span = block.cells.push_with(b, |v, e| clipper.finish_into(v, e));
                let cell = block.cells.cell(site, span);
                // The assembly's check, while the edges are in cache.
                block.short_edges.extend(short_edges_of(cell, sure_squared));
                block.values.push(value(cell));
                (*site_k, *span_k) = (site, span);
            }
            block.met_coincident = w.scratch.clipper.met_coincident_site();
            w.observe_block(block.values.len(), block.cells.sizes());
            block
        };
    let (blocks, stats): (Vec<_>, _) = if len >= PARALLEL_MIN_SITES {
        let units = sites
            .par_chunks_mut(per_block)
            .zip(spans.par_chunks_mut(per_block))
            .enumerate();
        with_workers(environment, true, |worker| {
            units.map_init(worker, one_block).collect()
        })
    } else {
        let units = sites
            .chunks_mut(per_block)
            .zip(spans.chunks_mut(per_block))
            .enumerate();
        with_workers(environment, true, |worker| {
            let mut w = worker();
            units.map(|unit| one_block(&mut w, unit)).collect()
        })
    };
    let mut values = Vec::with_capacity(len);
    let mut cells = SlotCells {
        blocks: Vec::with_capacity(blocks.len()),
        sites,
        spans,
        short_edges: Vec::new(),
        met_coincident: false,
    };
    for block in blocks {
        cells.blocks.push(block.cells);
        values.extend(block.values);
        cells.short_edges.extend(block.short_edges);
        cells.met_coincident |= block.met_coincident;
    }
    ((cells, values), stats)
}

/// What [`compute_blocks`] makes of one block of slots: the cells, their
/// values, and what the assembly checks (as in [`SlotCells`]).
struct BlockOut<V> {
    cells: CellBlock,
    values: Vec<V>,
    short_edges: Vec<(usize, usize)>,
    met_coincident: bool,
}

/// `(i, f(i, vertices))` for the cell of every slot `0..len`, which
/// `search(scratch, slot)` leaves in the clipper, in slot order; no
/// neighbor edge is built, and the vertices are built in one buffer per
/// thread. On several threads from [`PARALLEL_MIN_SITES`] sites on (below,
/// handing cells to other threads costs more than computing them); the
/// cells are the same either way.
fn map_cells<T: Send>(
    len: usize,
    environment: &ConvexPolygon,
    search: impl Fn(&mut SearchScratch<'_>, usize) + Sync,
    f: &(impl Fn(usize, &[Vec2]) -> T + Sync),
) -> (Vec<usize>, Vec<T>) {
    let one = |w: &mut Worker<'_, '_>, slot: usize| {
        search(&mut w.scratch, slot);
        w.count_cell();
        let site = w.scratch.clipper.index();
        w.vertices.clear();
        w.edges.clear();
        w.scratch.clipper.finish_into(&mut w.vertices, &mut w.edges);
        (site, f(site, &w.vertices))
    };
    with_workers(environment, false, |worker| {
        if len >= PARALLEL_MIN_SITES {
            (0..len).into_par_iter().map_init(worker, one).collect()
        } else {
            let mut w = worker();
            (0..len).map(|slot| one(&mut w, slot)).collect()
        }
    })
    .0
}

/// `run(worker)`, where `worker()` makes a [`Worker`] (one per thread
/// that `run` uses), and the work counts of all the cells the workers
/// computed (each tallies its own, and the tallies are added when it is
/// dropped: sums and maxima, the same whatever the split).
fn with_workers<'e, R>(
    environment: &'e ConvexPolygon,
    neighbor_edges: bool,
    run: impl for<'t> FnOnce(&(dyn Fn() -> Worker<'e, 't> + Sync + 't)) -> R,
) -> (R, DiagramStats) {
    let total = std::sync::Mutex::new(DiagramStats::default());
    let worker = || {
        let mut scratch = SearchScratch::new(environment);
        scratch.clipper.set_neighbor_edges(neighbor_edges);
        Worker {
            scratch,
            tally: DiagramStats::default(),
            total: &total,
            vertices: Vec::new(),
            edges: Vec::new(),
            per_cell: (8.0, 7.0),
        }
    };
    let result = run(&worker);
    let stats = *total
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner());
    (result, stats)
}

/// One thread's buffers in [`with_workers`] and the work counts of the
/// cells it computed, added to the shared total when it is done.
struct Worker<'e, 't> {
    scratch: SearchScratch<'e>,
    tally: DiagramStats,
    total: &'t std::sync::Mutex<DiagramStats>,
    /// Buffers for the cells of [`map_cells`], one at a time.
    vertices: Vec<Vec2>,
    edges: Vec<PackedEdge>,
    /// Vertices and edges per cell in the last block this thread computed.
    per_cell: (f64, f64),
}

impl Worker<'_, '_> {
    /// Adds the work counts of the cell just computed to the tally.
    fn count_cell(&mut self) {
        self.tally = self.tally.add(work_of(&self.scratch));
    }

    /// Room for the vertices and edges of a block of `cells` cells, from
    /// the last block's (nearby cells have as many edges): a sixteenth
    /// more, so that a block rarely grows its buffers (the vertices of 128
    /// cells of evenly spread sites vary by about 2% from block to block).
    fn expected_sizes(&self, cells: usize) -> (usize, usize) {
        let room = |per_cell: f64| (per_cell * 1.0625 * cells as f64) as usize + 16;
        (room(self.per_cell.0), room(self.per_cell.1))
    }

    /// Remembers the sizes of a block of `cells` cells just computed.
    fn observe_block(&mut self, cells: usize, (vertices, edges): (usize, usize)) {
        if cells > 0 {
            let n = cells as f64;
            self.per_cell = (vertices as f64 / n, edges as f64 / n);
        }
    }
}

impl Drop for Worker<'_, '_> {
    fn drop(&mut self) {
        let mut total = self
            .total
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner());
        *total = total.add(self.tally);
    }
}

/// Makes the neighbor relation consistent: edges to a coincident site that
/// does not own the common cell get the owner's label
/// ([`relabel_coincident`]), and an edge that the cell on its other side did
/// not find is dropped (an edge at the clipping tolerance can be seen
/// from one side only). Only an edge too short to be
/// surely seen from both sides can be one-sided, and the search listed
/// those (`short_edges`, `(i, j)` for an edge of cell i to j), so they are
/// all that is checked; only when the search met coincident sites
/// (`met_coincident`, rare) are the labels changed and the short edges
/// listed again from the relabelled cells.
///
/// `tolerance` is the clipping tolerance. Returns the indices of the cells
/// it changed, in increasing order.
fn make_neighbors_consistent(
    diagram: &mut PowerDiagram,
    sites: &[Site],
    tolerance: f64,
    met_coincident: bool,
    short_edges: &[(usize, usize)],
) -> Vec<usize> {
    let mut changed = Vec::new();
    let relabelled_short_edges;
    let short_edges = if met_coincident {
        changed = relabel_coincident(diagram, sites);
        relabelled_short_edges = all_short_edges(diagram, tolerance);
        &relabelled_short_edges[..]
    } else {
        short_edges
    };
    let d = &*diagram;
    let drops: Vec<(usize, usize)> = short_edges
        .iter()
        .copied()
        .filter(|&(i, j)| !has_edge_to(d.get(j), i))
        .collect();
    // Removing the pairs in any order gives the same cells.
    for &(i, j) in &drops {
        diagram.retain_neighbors(i, |k| k != j);
    }
    changed.extend(drops.iter().map(|&(i, _)| i));
    changed.sort_unstable();
    changed.dedup();
    changed
}

/// The edges `(i, j)` of every cell i of `diagram` that
/// [`may_be_one_sided`] (`tolerance` is the clipping tolerance).
fn all_short_edges(diagram: &PowerDiagram, tolerance: f64) -> Vec<(usize, usize)> {
    let sure_squared = sure_two_sided_squared(tolerance);
    let one = |i: usize| -> Vec<(usize, usize)> {
        short_edges_of(diagram.cell(i), sure_squared).collect()
    };
    let join = |mut x: Vec<_>, y: Vec<_>| {
        x.extend(y);
        x
    };
    if diagram.len() >= PARALLEL_MIN_SITES {
        (0..diagram.len())
            .into_par_iter()
            .map(one)
            .reduce(Vec::new, join)
    } else {
        (0..diagram.len()).map(one).fold(Vec::new(), join)
    }
}

/// Coincident sites with equal weights have the same bisector with every
/// other site, so a cell clipped by one of them before the others carries
/// that one's label on the shared edge, whichever owns the common cell (the
/// lowest index, see [`power_cell`](super::power_cell)); this gives such
/// edges the owner's label. Only such ties make an edge to an empty cell.
/// Returns the indices of the cells with a label changed.
fn relabel_coincident(diagram: &mut PowerDiagram, sites: &[Site]) -> Vec<usize> {
    let key = |s: &Site| {
        (
            s.position.x.to_bits(),
            s.position.y.to_bits(),
            s.weight.to_bits(),
        )
    };
    let mut owner = std::collections::HashMap::new();
    for (i, site) in sites.iter().enumerate() {
        owner.entry(key(site)).or_insert(i);
    }
    let owner_of = |j: usize| sites.get(j).map_or(j, |site| owner[&key(site)]);
    (0..diagram.len())
        .filter(|&i| diagram.relabel_neighbors(i, owner_of))
        .collect()
}

/// Whether `cell` (none: no such cell) has an edge to site `i`.
fn has_edge_to(cell: Option<CellRef<'_>>, i: usize) -> bool {
    cell.is_some_and(|cell| cell.neighbors.sites().any(|j| j == i))
}

/// The squared length from which an edge is surely seen from both sides,
/// for the clipping tolerance `tolerance` (see [`may_be_one_sided`]).
fn sure_two_sided_squared(tolerance: f64) -> f64 {
    (1e4 * tolerance).powi(2)
}

/// The edges `(cell.site, j)` of `cell` that [`may_be_one_sided`].
fn short_edges_of(
    cell: CellRef<'_>,
    sure_squared: f64,
) -> impl Iterator<Item = (usize, usize)> + '_ {
    cell.neighbors
        .iter()
        .filter(move |e| may_be_one_sided(e, sure_squared))
        .map(move |e| (cell.site, e.site))
}

/// Whether `edge` is too short (its squared length below `sure_squared`,
/// from [`sure_two_sided_squared`]) to be surely found by the cell on its
/// other side too. Both cells compute a shared edge from the same bisector
/// and the same neighboring bisectors, so their endpoints agree to within a
/// few clipping tolerances: an edge much longer than that is certainly seen
/// from both sides, and only the short ones need looking up. (Compared
/// squared: only an edge within an ulp of the threshold could be classed
/// otherwise, and such an edge is seen from both sides anyway.)
#[inline]
fn may_be_one_sided(edge: &NeighborEdge, sure_squared: f64) -> bool {
    (edge.end - edge.start).norm_squared() < sure_squared
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PowerCell;

    /// Same cells up to round-off, whatever vertex each polygon starts at
    /// (the two searches clip in different orders).
    fn same_cells(a: &[PowerCell], b: &[PowerCell]) -> bool {
        a.len() == b.len()
            && a.iter().zip(b).all(|(x, y)| {
                let (u, v) = (&x.vertices, &y.vertices);
                x.site == y.site
                    && u.len() == v.len()
                    && (u.is_empty()
                        || (0..v.len()).any(|shift| {
                            (0..u.len()).all(|k| u[k].distance(v[(k + shift) % v.len()]) < 1e-9)
                        }))
            })
    }

    fn by_site(cells: (Computed<()>, DiagramStats)) -> Vec<PowerCell> {
        let cells = cells.0 .0;
        let cell = |k: usize| {
            crate::geometry::cells::cell_at(&cells.blocks, cells.sites[k], cells.spans[k]).to_cell()
        };
        let mut cells: Vec<PowerCell> = (0..cells.spans.len()).map(cell).collect();
        cells.sort_by_key(|c| c.site);
        cells
    }

    #[test]
    fn grid_and_tree_searches_give_the_same_cells() {
        let q = ConvexPolygon::rectangle(0.0, 0.0, 10.0, 10.0).unwrap();
        for (n, spread) in [(50, 0.0), (300, 0.05), (300, 3.0), (1000, 0.01)] {
            let sites: Vec<Site> = (0..n)
                .map(|k| {
                    let t = k as f64;
                    let p = Vec2::new(
                        (t * 0.754_877).fract() * 10.0,
                        (t * 0.569_84).fract() * 10.0,
                    );
                    Site::new(p, spread * (t * 2.3).sin())
                })
                .collect();
            let positions: Vec<Vec2> = sites.iter().map(|s| s.position).collect();
            let grid = by_site(compute_cells(
                &GridSearch::new(SiteGrid::new(&positions), &sites, weight_range(&sites).1),
                &q,
                &|_| (),
            ));
            let tree = by_site(compute_cells(&TreeSearch::new(&sites), &q, &|_| ()));
            assert!(same_cells(&grid, &tree), "n = {n}, spread = {spread}");
        }
    }
}
