//! A row-major raster generic over its cell type, with its geometry.

use dst::{FocalSet, MapSet, Mass};
#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::GridGeometry;

/// A row-major 2-D array of cells on a [`GridGeometry`]. Row 0 is south.
///
/// ```
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// use cogrid_dst_core::FocalSet;
/// let g = GridGeometry::new(0.0, 0.0, 1.0, 3, 2).unwrap();
/// let mut grid = CategoricalGrid::filled(g, FocalSet::THETA);
/// grid[(1, 0)] = FocalSet::F;
/// assert_eq!(grid.get(1, 0), Some(&FocalSet::F));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Raster<T> {
    geometry: GridGeometry,
    cells: Vec<T>,
}

/// Binary masses: one focal-set byte per cell (the paper's default).
pub type CategoricalGrid = Raster<FocalSet>;
/// Dense masses: one [`Mass`] per cell.
pub type MassGrid = Raster<Mass>;
/// Categorical map grid on Θ_M = {P, I, S}: one [`MapSet`] per cell (the
/// background map's classes; refine it with [`crate::convert::refine_map`]).
pub type MapGrid = Raster<MapSet>;

impl<T: Clone> Raster<T> {
    /// A raster with every cell set to `value`.
    pub fn filled(geometry: GridGeometry, value: T) -> Self {
        Raster {
            cells: vec![value; geometry.len()],
            geometry,
        }
    }
}

impl<T> Raster<T> {
    /// Wraps cells (row-major, `width × height`); `None` if the length differs.
    pub fn from_vec(geometry: GridGeometry, cells: Vec<T>) -> Option<Self> {
        (cells.len() == geometry.len()).then_some(Raster { geometry, cells })
    }

    /// The geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// Columns.
    pub fn width(&self) -> usize {
        self.geometry.width
    }

    /// Rows.
    pub fn height(&self) -> usize {
        self.geometry.height
    }

    /// Cell (col, row), if inside.
    pub fn get(&self, col: usize, row: usize) -> Option<&T> {
        (col < self.width() && row < self.height()).then(|| &self.cells[row * self.width() + col])
    }

    /// Mutable cell (col, row), if inside.
    pub fn get_mut(&mut self, col: usize, row: usize) -> Option<&mut T> {
        let w = self.width();
        (col < w && row < self.height()).then(move || &mut self.cells[row * w + col])
    }

    /// All cells, row-major.
    pub fn cells(&self) -> &[T] {
        &self.cells
    }

    /// All cells, row-major, mutable.
    pub fn cells_mut(&mut self) -> &mut [T] {
        &mut self.cells
    }

    /// Row `row` (south to north), as a slice of `width` cells.
    pub fn row(&self, row: usize) -> &[T] {
        let w = self.width();
        &self.cells[row * w..(row + 1) * w]
    }

    /// Rows, south to north.
    pub fn rows(&self) -> impl Iterator<Item = &[T]> {
        self.cells.chunks(self.width().max(1))
    }

    /// Replaces the geometry by one of the same size (crate-internal).
    pub(crate) fn set_geometry(&mut self, g: GridGeometry) {
        debug_assert_eq!((g.width, g.height), (self.width(), self.height()));
        self.geometry = g;
    }

    /// A raster of the same geometry with `f` applied to every cell (in
    /// parallel over rows for large rasters).
    ///
    /// ```
    /// use cogrid_grid::{GridGeometry, Raster};
    /// let r = Raster::filled(GridGeometry::new(0.0, 0.0, 1.0, 2, 2).unwrap(), 3u8);
    /// assert_eq!(r.map(|v| u16::from(*v) * 2).cells(), &[6, 6, 6, 6]);
    /// ```
    pub fn map<U: Send, F: Fn(&T) -> U + Sync + Send>(&self, f: F) -> Raster<U>
    where
        T: Sync,
    {
        #[cfg(feature = "parallel")]
        let cells = if self.cells.len() < crate::combine::PARALLEL_MIN_CELLS {
            self.cells.iter().map(f).collect()
        } else {
            self.cells.par_iter().with_min_len(4096).map(f).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let cells = self.cells.iter().map(f).collect();
        Raster {
            geometry: self.geometry,
            cells,
        }
    }

    /// The `(col, row)` of the cells `select` picks, row-major.
    ///
    /// Rows are scanned 64 cells at a time with a branch-free test first,
    /// so the frame-sized grids of the pipeline (millions of cells, few of
    /// them picked) go at memory speed; only blocks with a pick are scanned
    /// cell by cell.
    ///
    /// ```
    /// use cogrid_grid::{GridGeometry, Raster};
    /// let mut r = Raster::filled(GridGeometry::new(0.0, 0.0, 1.0, 100, 2).unwrap(), 0u8);
    /// r[(70, 1)] = 5;
    /// r[(3, 0)] = 7;
    /// assert_eq!(r.cells_where(|&v| v > 0), vec![(3, 0), (70, 1)]);
    /// ```
    pub fn cells_where(&self, mut select: impl FnMut(&T) -> bool) -> Vec<(usize, usize)> {
        const BLOCK: usize = 64;
        let mut cells = Vec::new();
        for (row, values) in self.rows().enumerate() {
            for (k, block) in values.chunks(BLOCK).enumerate() {
                if !block.iter().fold(false, |any, v| any | select(v)) {
                    continue;
                }
                for (i, v) in block.iter().enumerate() {
                    if select(v) {
                        cells.push((k * BLOCK + i, row));
                    }
                }
            }
        }
        cells
    }

    /// Consumes the raster into its cells.
    pub fn into_vec(self) -> Vec<T> {
        self.cells
    }
}

impl<T> core::ops::Index<(usize, usize)> for Raster<T> {
    type Output = T;
    fn index(&self, (col, row): (usize, usize)) -> &T {
        &self.cells[row * self.geometry.width + col]
    }
}

impl<T> core::ops::IndexMut<(usize, usize)> for Raster<T> {
    fn index_mut(&mut self, (col, row): (usize, usize)) -> &mut T {
        &mut self.cells[row * self.geometry.width + col]
    }
}
