//! DBSCAN on grid cells, with the neighbour search done on the lattice.
//!
//! The points are cell centres of one [`GridGeometry`]. Two cells are
//! neighbours when their centres are at most `eps` metres apart (inclusive,
//! `d ≤ eps`). On a lattice this is `dc² + dr² ≤ (eps / resolution)²` in cells;
//! to keep exact lattice distances (for example `eps = 1.0` at a 0.1 m
//! resolution, where `10 × 0.1` is not exactly `1.0` in floating point) on the
//! inclusive side, the comparison uses `eps · (1 + EPS_RELATIVE_TOLERANCE)`.
//!
//! A cell is a *core* cell when at least `min_points` cells (itself included,
//! as in the usual implementations) lie within `eps`. Core cells within `eps`
//! of each other form one cluster; a non-core cell within `eps` of a core cell
//! is a *border* cell of a cluster; the others are *noise*.
//!
//! Order independence: the input cells are taken as a set (duplicates count
//! once) and processed in row-major order (row 0 first, then by column).
//! Clusters are numbered by their first core cell in that order, and a border
//! cell within reach of several clusters joins the one with the smallest
//! number. This is exactly what the classic sequential algorithm gives when it
//! is fed the cells in row-major order, so the result does not depend on the
//! order the caller lists the cells in.
//!
//! Reference: the tests compare with `petal-clustering` (ball-tree DBSCAN) on
//! random cell sets, exactly on every cell. One difference is documented
//! there: petal discards a cluster left with fewer than `min_points` cells
//! (possible when its border cells were claimed by an earlier cluster); the
//! classic algorithm, and this one, keep it.
//!
//! The search never builds a neighbour list. Cells get a row-major key in
//! their bounding box padded by `r = ⌊eps / resolution⌋` cells, and are
//! sorted by it; for each row offset of the disk of radius `eps` the
//! neighbours of a cell are one contiguous run of the sorted keys. The run is
//! found in O(1) with a rank table over the padded box (`rank[x]` = number of
//! keys below `x`; the same table sorts the keys, by counting) when the box is
//! at most 64 cells per input cell, else with forward-only pointers into the
//! sorted keys (memory O(n) however spread the cells are). Core cells of one
//! row within `eps` of their predecessor are chained into segments; a
//! segment reaches, in each row offset, the union of its cores' runs (one
//! interval unless it has gaps wider than the run), and segments are joined
//! across rows with a union–find. Time `O(n · (2r + 1))` at worst, about
//! `O(n + segments · r)` for solid blobs, plus the box size on the dense path.
//!
//! Cells so far apart that the padded box holds more than `i64::MAX` keys
//! (the two ends of a lattice as wide as `usize`) are squeezed first: on each
//! axis, gaps wider than `r + 1` between distinct coordinates shrink to
//! `r + 1`. That keeps every difference within `r` and every difference
//! beyond `r` beyond it, and the row-major order, so the clustering is the
//! same; the result names the original cells. Only an input of billions of
//! cells could still not fit, and gets an error.

use cogrid_grid::{GridGeometry, Raster};

use crate::EvalError;

/// Relative tolerance on `eps`: cells at distance `≤ eps · (1 + 1e-9)` are neighbours.
pub const EPS_RELATIVE_TOLERANCE: f64 = 1e-9;

/// Largest `eps / resolution` accepted (the disk has `2r + 1` rows).
pub const MAX_RADIUS_CELLS: f64 = 4096.0;

/// Label value of noise cells in the dense label array.
const NOISE: u32 = u32::MAX;

/// DBSCAN parameters: `eps` in metres (inclusive) and `min_points` (the cell itself counts).
///
/// ```
/// use cogrid_eval::Dbscan;
/// use cogrid_grid::GridGeometry;
/// let g = GridGeometry::new(0.0, 0.0, 0.5, 20, 20).unwrap();
/// // two blobs of 4 cells, far apart, and one lonely cell
/// let cells = [(1, 1), (2, 1), (1, 2), (2, 2), (10, 10), (11, 10), (10, 11), (11, 11), (18, 2)];
/// let c = Dbscan { eps: 0.5, min_points: 3 }.cluster(&g, &cells).unwrap();
/// assert_eq!(c.cluster_count(), 2);
/// assert_eq!(c.noise().count(), 1);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Dbscan {
    /// Neighbourhood radius in metres (`d ≤ eps`), finite and `> 0`.
    pub eps: f64,
    /// Cells needed within `eps` (the cell itself included) for a core cell, `≥ 1`.
    pub min_points: usize,
}

/// What DBSCAN made of one cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CellLabel {
    /// A core cell of the given cluster.
    Core(usize),
    /// A border cell of the given cluster.
    Border(usize),
    /// Noise: within `eps` of no core cell.
    Noise,
}

impl CellLabel {
    /// The cluster, if any.
    pub fn cluster(self) -> Option<usize> {
        match self {
            CellLabel::Core(c) | CellLabel::Border(c) => Some(c),
            CellLabel::Noise => None,
        }
    }
}

/// The result of [`Dbscan::cluster`]: the unique input cells in row-major order and their labels.
#[derive(Debug, Clone, PartialEq)]
pub struct Clustering {
    geometry: GridGeometry,
    cells: Vec<(usize, usize)>,
    labels: Vec<u32>,
    core: Vec<bool>,
    clusters: usize,
}

impl Clustering {
    /// The geometry the cells live on.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The unique cells `(col, row)`, in row-major order (row 0, the southernmost, first).
    pub fn cells(&self) -> &[(usize, usize)] {
        &self.cells
    }

    /// Number of unique cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// `true` if there is no cell.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// Number of clusters (numbered `0..cluster_count()`).
    pub fn cluster_count(&self) -> usize {
        self.clusters
    }

    /// The label of the `i`-th cell of [`Clustering::cells`].
    pub fn label(&self, i: usize) -> CellLabel {
        match (self.labels[i], self.core[i]) {
            (NOISE, _) => CellLabel::Noise,
            (c, true) => CellLabel::Core(c as usize),
            (c, false) => CellLabel::Border(c as usize),
        }
    }

    /// Labels of all cells, in the order of [`Clustering::cells`].
    pub fn labels(&self) -> impl Iterator<Item = CellLabel> + '_ {
        (0..self.len()).map(|i| self.label(i))
    }

    /// Indices (into [`Clustering::cells`]) of the noise cells.
    pub fn noise(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.len()).filter(|&i| self.labels[i] == NOISE)
    }

    /// For each cluster, the indices (into [`Clustering::cells`]) of its cells, core and border.
    pub fn members(&self) -> Vec<Vec<usize>> {
        let mut out = vec![Vec::new(); self.clusters];
        for (i, &l) in self.labels.iter().enumerate() {
            if l != NOISE {
                out[l as usize].push(i);
            }
        }
        out
    }
}

/// The disk of lattice offsets within `eps`: the half width `h(dr)` of each row offset.
struct Disk {
    /// Largest row (and column) offset.
    r: usize,
    /// `half[dr + r]` = largest `dc` with `dc² + dr² ≤ (eps / res)²`, with tolerance.
    half: Vec<u64>,
}

impl Disk {
    fn new(eps: f64, resolution: f64) -> Disk {
        let radius = eps * (1.0 + EPS_RELATIVE_TOLERANCE) / resolution;
        let limit = radius * radius;
        let r = radius.floor() as usize;
        let half = (0..=2 * r)
            .map(|k| {
                let dr = k as f64 - r as f64;
                let rest = limit - dr * dr;
                let mut h = rest.max(0.0).sqrt().floor() as u64;
                // guard the square root's rounding on both sides
                while ((h + 1) as f64).powi(2) <= rest {
                    h += 1;
                }
                while h > 0 && (h as f64).powi(2) > rest {
                    h -= 1;
                }
                h
            })
            .collect();
        Disk { r, half }
    }
}

/// Pointers into a sorted key array: for each row offset, the run of keys in range.
struct Window {
    lo: Vec<usize>,
    hi: Vec<usize>,
}

impl Window {
    fn new(rows: usize) -> Window {
        Window {
            lo: vec![0; rows],
            hi: vec![0; rows],
        }
    }

    /// Advances row `k`'s pointers to the keys in `[from, to]`; returns the run.
    #[inline]
    fn run(&mut self, keys: &[u64], k: usize, from: u64, to: u64) -> (usize, usize) {
        let mut lo = self.lo[k];
        while lo < keys.len() && keys[lo] < from {
            lo += 1;
        }
        let mut hi = self.hi[k].max(lo);
        while hi < keys.len() && keys[hi] <= to {
            hi += 1;
        }
        self.lo[k] = lo;
        self.hi[k] = hi;
        (lo, hi)
    }
}

/// Finds the run of sorted keys in `[from, to]`.
///
/// Dense: a rank table over the padded bounding box (`rank[x]` = keys `< x`),
/// O(1) and branch-free, used when the box is at most [`DENSE_CELLS_PER_POINT`]
/// times the number of cells. Scan: forward-only pointers, O(1) amortised,
/// memory O(n) whatever the spread of the cells.
enum Ranker {
    Dense(Vec<u32>),
    Scan(Window),
}

/// The dense rank table is used when the padded bounding box holds at most
/// this many cells per input cell (plus a fixed 64 Ki cells).
const DENSE_CELLS_PER_POINT: u64 = 64;

impl Ranker {
    /// Rebuilds for a new sorted key set.
    fn reset(&mut self, keys: &[u64], rows: usize) {
        match self {
            Ranker::Dense(rank) => {
                // rank[x] = j for keys[j - 1] < x ≤ keys[j]: one fill per gap
                let mut from = 0usize;
                for (j, &k) in keys.iter().enumerate() {
                    let to = k as usize + 1;
                    rank[from..to].fill(j as u32);
                    from = to;
                }
                rank[from..].fill(keys.len() as u32);
            }
            Ranker::Scan(w) => *w = Window::new(rows),
        }
    }

    /// Restarts a scan from the first key (a new pass over the cells).
    fn rewind(&mut self, rows: usize) {
        if let Ranker::Scan(w) = self {
            *w = Window::new(rows);
        }
    }

    #[inline]
    fn range(&mut self, keys: &[u64], k: usize, from: u64, to: u64) -> (usize, usize) {
        match self {
            Ranker::Dense(rank) => (rank[from as usize] as usize, rank[to as usize + 1] as usize),
            Ranker::Scan(w) => w.run(keys, k, from, to),
        }
    }
}

fn find(parent: &mut [u32], mut x: u32) -> u32 {
    while parent[x as usize] != x {
        let p = parent[x as usize];
        parent[x as usize] = parent[p as usize];
        x = p;
    }
    x
}

fn union(parent: &mut [u32], a: u32, b: u32) {
    let (ra, rb) = (find(parent, a), find(parent, b));
    if ra != rb {
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        parent[hi as usize] = lo;
    }
}

/// Keys of cells in the padded bounding box: `(row − r0 + r) · wp + (col − c0 + r)`.
struct Frame {
    c0: usize,
    r0: usize,
    r: usize,
    wp: u64,
    area: u64,
}

impl Frame {
    /// The frame of `cells`, or `None` when its padded box holds more than
    /// `i64::MAX` keys (the keys and their row offsets are `i64` arithmetic).
    fn new(cells: &[(usize, usize)], r: usize) -> Option<Frame> {
        let (mut c0, mut r0, mut c1, mut r1) = (usize::MAX, usize::MAX, 0, 0);
        for &(c, row) in cells {
            c0 = c0.min(c);
            r0 = r0.min(row);
            c1 = c1.max(c);
            r1 = r1.max(row);
        }
        if cells.is_empty() {
            (c0, r0) = (0, 0);
        }
        // padded sides in u128: c1 − c0 + 1 + 2r overflows u64 at the lattice's ends
        let side = |lo: usize, hi: usize| (hi - lo) as u128 + 1 + 2 * r as u128;
        let (wp, hp) = (side(c0, c1), side(r0, r1));
        let area = wp.checked_mul(hp).filter(|&a| a <= i64::MAX as u128)?;
        Some(Frame {
            c0,
            r0,
            r,
            wp: wp as u64,
            area: area as u64,
        })
    }

    #[inline]
    fn key(&self, (c, row): (usize, usize)) -> u64 {
        (row - self.r0 + self.r) as u64 * self.wp + (c - self.c0 + self.r) as u64
    }

    #[inline]
    fn cell(&self, key: u64) -> (usize, usize) {
        let r = self.r as u64;
        (
            (key % self.wp - r) as usize + self.c0,
            (key / self.wp - r) as usize + self.r0,
        )
    }
}

/// One axis squeezed: gaps wider than `r + 1` between the distinct
/// coordinates shrink to `r + 1`. Pairs within `r` keep their difference,
/// pairs beyond `r` stay beyond it (never neighbours either way), and the
/// order is kept, so DBSCAN on the squeezed cells is DBSCAN on the cells.
struct Squeeze {
    /// The distinct coordinates, increasing.
    from: Vec<usize>,
    /// Their squeezed values, increasing.
    to: Vec<usize>,
}

impl Squeeze {
    fn new(mut values: Vec<usize>, r: usize) -> Squeeze {
        values.sort_unstable();
        values.dedup();
        let step = r.saturating_add(1);
        let mut to = Vec::with_capacity(values.len());
        for (i, &v) in values.iter().enumerate() {
            to.push(match i {
                0 => 0,
                _ => to[i - 1] + (v - values[i - 1]).min(step),
            });
        }
        Squeeze { from: values, to }
    }

    fn forward(&self, v: usize) -> usize {
        self.to[self
            .from
            .binary_search(&v)
            .expect("a coordinate of the cells")]
    }

    fn back(&self, v: usize) -> usize {
        self.from[self.to.binary_search(&v).expect("a squeezed coordinate")]
    }
}

impl Dbscan {
    /// Checks the parameters: `eps` finite and `> 0`, `min_points ≥ 1`.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] naming the first bad parameter.
    pub fn validate(&self) -> Result<(), EvalError> {
        if !(self.eps.is_finite() && self.eps > 0.0) {
            return Err(EvalError::param(
                "eps",
                format!("{} (must be finite and > 0 metres)", self.eps),
            ));
        }
        if self.min_points == 0 {
            return Err(EvalError::param("min_points", "0 (must be ≥ 1)"));
        }
        Ok(())
    }

    /// Clusters a set of cells `(col, row)` of `geometry`.
    ///
    /// Duplicated cells count once.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] on bad parameters,
    /// [`EvalError::CellOutsideGrid`] on a cell outside `geometry`.
    pub fn cluster(
        &self,
        geometry: &GridGeometry,
        cells: &[(usize, usize)],
    ) -> Result<Clustering, EvalError> {
        self.validate()?;
        self.check_lattice(geometry)?;
        if let Some(&(col, row)) = cells
            .iter()
            .find(|&&(c, r)| c >= geometry.width || r >= geometry.height)
        {
            return Err(EvalError::CellOutsideGrid {
                col,
                row,
                width: geometry.width,
                height: geometry.height,
            });
        }
        self.run(*geometry, cells)
    }

    /// Clusters the cells of `raster` whose value satisfies `select`.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] on bad parameters.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_eval::Dbscan;
    /// use cogrid_dst_core::FocalSet;
    /// use cogrid_grid::{CategoricalGrid, GridGeometry};
    /// let g = GridGeometry::new(0.0, 0.0, 1.0, 8, 8).unwrap();
    /// let mut grid = CategoricalGrid::filled(g, FocalSet::F);
    /// for (c, r) in [(2, 2), (3, 2), (2, 3)] {
    ///     grid[(c, r)] = FocalSet::D;
    /// }
    /// let c = Dbscan { eps: 1.0, min_points: 2 }
    ///     .cluster_where(&grid, |s| *s == FocalSet::D)
    ///     .unwrap();
    /// assert_eq!(c.cluster_count(), 1);
    /// ```
    pub fn cluster_where<T>(
        &self,
        raster: &Raster<T>,
        select: impl FnMut(&T) -> bool,
    ) -> Result<Clustering, EvalError> {
        self.validate()?;
        self.check_lattice(raster.geometry())?;
        let cells = raster.cells_where(select);
        self.run(*raster.geometry(), &cells)
    }

    /// Checks that the disk of radius `eps` on this lattice is of a usable size.
    fn check_lattice(&self, geometry: &GridGeometry) -> Result<(), EvalError> {
        let res = geometry.resolution;
        if !(res.is_finite() && res > 0.0) {
            return Err(EvalError::param(
                "resolution",
                format!("{res} (must be finite and > 0 metres)"),
            ));
        }
        if self.eps / res > MAX_RADIUS_CELLS {
            return Err(EvalError::param(
                "eps",
                format!(
                    "{} m is {} cells of {res} m (at most {MAX_RADIUS_CELLS})",
                    self.eps,
                    self.eps / res
                ),
            ));
        }
        Ok(())
    }

    /// The algorithm on cells known to be inside the grid. Cells spread
    /// beyond 64-bit keys (the lattice's far ends) are squeezed first.
    fn run(
        &self,
        geometry: GridGeometry,
        cells: &[(usize, usize)],
    ) -> Result<Clustering, EvalError> {
        let r = Disk::new(self.eps, geometry.resolution).r;
        if let Some(frame) = Frame::new(cells, r) {
            return Ok(self.run_in(geometry, cells, frame));
        }
        let cols = Squeeze::new(cells.iter().map(|c| c.0).collect(), r);
        let rows = Squeeze::new(cells.iter().map(|c| c.1).collect(), r);
        let squeezed: Vec<(usize, usize)> = cells
            .iter()
            .map(|&(c, row)| (cols.forward(c), rows.forward(row)))
            .collect();
        let frame = Frame::new(&squeezed, r).ok_or_else(|| {
            EvalError::param(
                "cells",
                format!(
                    "{} cells at eps {} m are too many and too spread out for 63-bit keys",
                    cells.len(),
                    self.eps
                ),
            )
        })?;
        let mut out = self.run_in(geometry, &squeezed, frame);
        for cell in &mut out.cells {
            *cell = (cols.back(cell.0), rows.back(cell.1));
        }
        Ok(out)
    }

    /// The algorithm proper, on cells whose padded box `frame` holds.
    fn run_in(&self, geometry: GridGeometry, cells: &[(usize, usize)], frame: Frame) -> Clustering {
        let disk = Disk::new(self.eps, geometry.resolution);
        let r = disk.r;
        let rows = 2 * r + 1;
        let wp = frame.wp;
        let dense = frame.area <= DENSE_CELLS_PER_POINT * cells.len() as u64 + (1 << 16);

        // sorted unique keys, and the ranker over them
        let (keys, mut ranker) = if dense {
            let mut rank = vec![0u32; frame.area as usize + 1];
            let mut unique = Vec::with_capacity(cells.len());
            for &cell in cells {
                let k = frame.key(cell);
                if rank[k as usize + 1] == 0 {
                    rank[k as usize + 1] = 1;
                    unique.push(k);
                }
            }
            let mut acc = 0u32;
            for v in rank.iter_mut() {
                acc += *v;
                *v = acc;
            }
            // counting sort: a key's rank is its position
            let mut keys = vec![0u64; unique.len()];
            for k in unique {
                keys[rank[k as usize] as usize] = k;
            }
            (keys, Ranker::Dense(rank))
        } else {
            let mut keys: Vec<u64> = cells.iter().map(|&c| frame.key(c)).collect();
            if !keys.is_sorted() {
                keys.sort_unstable();
            }
            keys.dedup();
            (keys, Ranker::Scan(Window::new(rows)))
        };
        let n = keys.len();
        let off = |k: usize| (k as i64 - r as i64) * wp as i64;

        // 1. core cells: count neighbours, run by run
        let mut core = vec![false; n];
        for i in 0..n {
            let key = keys[i] as i64;
            let mut count = 0usize;
            // widest rows first: the centre row, then outwards
            for k in (0..rows).map(|m| {
                if m % 2 == 0 {
                    r + m / 2
                } else {
                    r - m.div_ceil(2)
                }
            }) {
                let base = (key + off(k)) as u64;
                let h = disk.half[k];
                let (lo, hi) = ranker.range(&keys, k, base - h, base + h);
                count += hi - lo;
                if count >= self.min_points {
                    break;
                }
            }
            core[i] = count >= self.min_points;
        }

        // 2. segments: core cells of a row chained by gaps ≤ h(0); per segment
        // its first core (index into core_keys) and its largest inner gap
        let core_keys: Vec<u64> = (0..n).filter(|&i| core[i]).map(|i| keys[i]).collect();
        ranker.reset(&core_keys, rows);
        let gap = disk.half[r];
        let mut seg = Vec::with_capacity(core_keys.len());
        let mut seg_start: Vec<usize> = Vec::new();
        let mut seg_gap: Vec<u64> = Vec::new();
        for (j, &key) in core_keys.iter().enumerate() {
            let step = (j > 0).then(|| key - core_keys[j - 1]);
            match step {
                Some(d) if core_keys[j - 1] / wp == key / wp && d <= gap => {
                    let g = seg_gap.last_mut().expect("a segment is open");
                    *g = (*g).max(d);
                }
                _ => {
                    seg_start.push(j);
                    seg_gap.push(0);
                }
            }
            seg.push(seg_start.len() as u32 - 1);
        }
        let nseg = seg_start.len() as u32;
        seg_start.push(core_keys.len());

        // 3. join segments across rows (row offsets dr > 0 suffice by symmetry).
        // The cells a segment reaches in row offset dr are the union of its
        // cores' runs [c − h, c + h]: one interval when no inner gap exceeds
        // 2h + 1 (always, in a solid blob), else merged core by core. Queries
        // stay in increasing key order, as the scan ranker needs.
        let mut parent: Vec<u32> = (0..nseg).collect();
        for s in 0..nseg as usize {
            let (first, end) = (seg_start[s], seg_start[s + 1]);
            for k in r + 1..rows {
                let h = disk.half[k];
                let o = off(k);
                let shift = |key: u64| (key as i64 + o) as u64;
                let mut i = first;
                while i < end {
                    let from = shift(core_keys[i]) - h;
                    let mut to = shift(core_keys[i]) + h;
                    i += 1;
                    if seg_gap[s] <= 2 * h + 1 {
                        to = shift(core_keys[end - 1]) + h;
                        i = end;
                    } else {
                        while i < end && shift(core_keys[i]) - h <= to + 1 {
                            to = shift(core_keys[i]) + h;
                            i += 1;
                        }
                    }
                    let (lo, hi) = ranker.range(&core_keys, k, from, to);
                    if lo < hi {
                        for t in seg[lo]..=seg[hi - 1] {
                            union(&mut parent, s as u32, t);
                        }
                    }
                }
            }
        }

        // 4. number clusters by their first segment in row-major order
        let mut cluster_of_root = vec![NOISE; nseg as usize];
        let mut seg_cluster = vec![NOISE; nseg as usize];
        let mut clusters = 0u32;
        for s in 0..nseg {
            let root = find(&mut parent, s) as usize;
            if cluster_of_root[root] == NOISE {
                cluster_of_root[root] = clusters;
                clusters += 1;
            }
            seg_cluster[s as usize] = cluster_of_root[root];
        }

        // 5. labels: cores by segment; others join the smallest adjacent cluster
        ranker.rewind(rows);
        let mut labels = vec![NOISE; n];
        let mut j = 0usize;
        for i in 0..n {
            if core[i] {
                labels[i] = seg_cluster[seg[j] as usize];
                j += 1;
                continue;
            }
            let key = keys[i] as i64;
            let mut best = NOISE;
            for k in 0..rows {
                let base = (key + off(k)) as u64;
                let h = disk.half[k];
                let (lo, hi) = ranker.range(&core_keys, k, base - h, base + h);
                if lo < hi {
                    for s in seg[lo]..=seg[hi - 1] {
                        best = best.min(seg_cluster[s as usize]);
                    }
                }
            }
            labels[i] = best;
        }

        Clustering {
            geometry,
            cells: keys.iter().map(|&k| frame.cell(k)).collect(),
            labels,
            core,
            clusters: clusters as usize,
        }
    }
}
