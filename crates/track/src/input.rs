//! What the tracker reads of one frame: the decided final grid, the evidence
//! behind its occupied cells, and the objects whose boxes are known.

use cogrid_grid::{CategoricalGrid, GridGeometry};

use crate::OrientedBox;

/// A cell on the global lattice of resolution `r`: `[⌊x / r⌋, ⌊y / r⌋]`
/// (ENU metres; the cell spans `[i·r, (i+1)·r) × [j·r, (j+1)·r)`).
pub type LatticeCell = [i64; 2];

/// The lattice cell of column `col`, row `row` of `geometry` (whose origin lies on the lattice).
///
/// ```
/// use cogrid_grid::GridGeometry;
/// use cogrid_track::lattice_cell;
/// let g = GridGeometry::new(-10.0, 4.0, 0.2, 100, 100).unwrap();
/// assert_eq!(lattice_cell(&g, 0, 0), [-50, 20]);
/// assert_eq!(lattice_cell(&g, 3, 1), [-47, 21]);
/// ```
pub fn lattice_cell(geometry: &GridGeometry, col: usize, row: usize) -> LatticeCell {
    let r = geometry.resolution;
    [
        (geometry.origin_x / r).round() as i64 + col as i64,
        (geometry.origin_y / r).round() as i64 + row as i64,
    ]
}

/// What the sources saw of one occupied cell in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellEvidence {
    /// The cell on the global lattice (see [`LatticeCell`]).
    pub cell: LatticeCell,
    /// Bit `s` set: source `s` observed the cell occupied (sources ≥ 32 share bit 31).
    pub sources: u32,
    /// Occupied observations of the cell summed over sources (one per source that hit it).
    pub hits: u32,
}

/// An object whose box is known at this frame: an equipped vehicle, from its
/// GNSS/INS pose and its body. It is ground truth about itself.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KnownObject {
    /// A key stable over the sequence (for example the source's index).
    pub key: u64,
    /// Its box (ENU m; heading = the vehicle's yaw).
    pub obox: OrientedBox,
}

/// One frame as the tracker reads it.
#[derive(Debug, Clone, Copy)]
pub struct FrameInput<'a> {
    /// Frame index (increasing from call to call).
    pub frame: usize,
    /// Frame time (s, increasing).
    pub time: f64,
    /// The frame's decided final grid: D cells are the dynamic evidence,
    /// F cells the free space that shows which faces of an object were seen.
    pub grid: &'a CategoricalGrid,
    /// Evidence of the occupied cells, sorted by `cell` (`[x, y]`
    /// lexicographic); may be empty (then objects report no sources or hits).
    pub evidence: &'a [CellEvidence],
    /// Objects whose boxes are known (equipped vehicles).
    pub known: &'a [KnownObject],
}

impl FrameInput<'_> {
    /// The evidence of one lattice cell, if any.
    pub(crate) fn evidence_at(&self, cell: LatticeCell) -> Option<&CellEvidence> {
        self.evidence
            .binary_search_by(|e| e.cell.cmp(&cell))
            .ok()
            .map(|i| &self.evidence[i])
    }
}

/// The evidence of one frame from each source's decided observation grid:
/// a cell counts for a source when its focal set is non-empty and inside
/// O = {I, S, D} (occupied, whatever the class). Sorted by cell, as
/// [`FrameInput::evidence`] wants it.
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// use cogrid_track::collect_evidence;
/// let a = {
///     let mut g = CategoricalGrid::filled(GridGeometry::new(0.0, 0.0, 0.5, 4, 4).unwrap(), FocalSet::F);
///     g[(1, 1)] = FocalSet::O;
///     g
/// };
/// let b = {
///     let mut g = CategoricalGrid::filled(GridGeometry::new(0.5, 0.0, 0.5, 4, 4).unwrap(), FocalSet::THETA);
///     g[(0, 1)] = FocalSet::D; // the same place as a's (1, 1)
///     g
/// };
/// let e = collect_evidence([(0, &a), (1, &b)]);
/// assert_eq!(e.len(), 1);
/// assert_eq!((e[0].cell, e[0].sources, e[0].hits), ([1, 1], 0b11, 2));
/// ```
pub fn collect_evidence<'g>(
    grids: impl IntoIterator<Item = (usize, &'g CategoricalGrid)>,
) -> Vec<CellEvidence> {
    use cogrid_dst_core::FocalSet;
    let mut all: Vec<CellEvidence> = Vec::new();
    for (source, grid) in grids {
        let bit = 1u32 << source.min(31);
        let g = grid.geometry();
        // Occupied: a non-empty subset of O = {I, S, D}, i.e. without F.
        let occupied = grid.cells_where(|&s| !s.is_empty() && !s.contains(FocalSet::F));
        all.extend(occupied.into_iter().map(|(col, row)| CellEvidence {
            cell: lattice_cell(g, col, row),
            sources: bit,
            hits: 1,
        }));
    }
    all.sort_unstable_by_key(|e| e.cell);
    let mut out: Vec<CellEvidence> = Vec::with_capacity(all.len());
    for e in all {
        match out.last_mut() {
            Some(l) if l.cell == e.cell => {
                l.sources |= e.sources;
                l.hits += e.hits;
            }
            _ => out.push(e),
        }
    }
    out
}
