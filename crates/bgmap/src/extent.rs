//! Map size deduction (pass 1) and the placement of observation windows in the
//! map, on the shared lattice of [`cogrid_grid::Lattice`].
//!
//! Every grid of a run lies on one lattice: one resolution, origins on whole
//! multiples of it. An observation is a *window* of that lattice, usually much
//! smaller than the map; its integer cell offset in the map is computed once
//! per observation, so no cell is ever resampled. A grid with another
//! resolution, or an origin off the lattice (beyond
//! [`cogrid_grid::LATTICE_TOLERANCE`] cells), is a
//! [`BgmapError::LatticeMismatch`], never silently snapped.

use cogrid_grid::{GridError, GridGeometry, Lattice};

use crate::BgmapError;

/// Lattice errors of grid keep their own variant here.
pub(crate) fn lattice_error(e: GridError) -> BgmapError {
    match e {
        GridError::LatticeMismatch(s) => BgmapError::LatticeMismatch(s),
        other => BgmapError::Grid(other),
    }
}

/// Pass 1, map size deduction, streamed: feed every observation's geometry,
/// then read the map geometry (the union of all windows, on their lattice).
///
/// The first geometry fixes the resolution; each further one must have it,
/// and every origin must lie on the lattice. Empty geometries (no cell) are
/// checked but do not widen the map.
///
/// ```
/// use cogrid_bgmap::MapExtent;
/// use cogrid_grid::GridGeometry;
/// let mut ext = MapExtent::new();
/// ext.add(&GridGeometry::new(0.0, 0.0, 0.5, 10, 4).unwrap()).unwrap();
/// ext.add(&GridGeometry::new(-2.0, 1.0, 0.5, 4, 10).unwrap()).unwrap();
/// let map = ext.geometry().unwrap();
/// assert_eq!((map.origin_x, map.origin_y, map.width, map.height), (-2.0, 0.0, 14, 12));
/// // Off the lattice: a typed error.
/// assert!(ext.add(&GridGeometry::new(0.1, 0.0, 0.5, 4, 4).unwrap()).is_err());
/// ```
#[derive(Debug, Clone, Default)]
pub struct MapExtent {
    lattice: Option<Lattice>,
    /// Lattice cell bounds `[c0, c1) × [r0, r1)`.
    bounds: Option<(i64, i64, i64, i64)>,
}

impl MapExtent {
    /// No observation yet.
    pub fn new() -> Self {
        MapExtent::default()
    }

    /// Widens the map to hold `g`.
    ///
    /// # Errors
    ///
    /// [`BgmapError::LatticeMismatch`] if `g` is not on the lattice of the
    /// geometries added before (another resolution, or an origin off its cell
    /// lines); [`BgmapError::Grid`] if `g` is the first and its resolution is
    /// not finite and > 0.
    pub fn add(&mut self, g: &GridGeometry) -> Result<(), BgmapError> {
        let lattice = match self.lattice {
            Some(l) => l,
            None => Lattice::new(g.resolution)?,
        };
        let (c, r) = lattice.cell_offset(g).map_err(lattice_error)?;
        self.lattice = Some(lattice);
        if g.width == 0 || g.height == 0 {
            return Ok(());
        }
        let (c1, r1) = (c + g.width as i64, r + g.height as i64);
        self.bounds = Some(match self.bounds {
            None => (c, r, c1, r1),
            Some((a, b, x, y)) => (a.min(c), b.min(r), x.max(c1), y.max(r1)),
        });
        Ok(())
    }

    /// The map geometry: the smallest lattice-aligned grid holding every
    /// window added.
    ///
    /// # Errors
    ///
    /// [`BgmapError::NoObservations`] if no non-empty window was added.
    pub fn geometry(&self) -> Result<GridGeometry, BgmapError> {
        let (Some(lattice), Some((c0, r0, c1, r1))) = (self.lattice, self.bounds) else {
            return Err(BgmapError::NoObservations);
        };
        Ok(lattice.geometry(c0, r0, (c1 - c0) as usize, (r1 - r0) as usize))
    }
}

/// Map size deduction over a whole collection of geometries; see [`MapExtent`].
///
/// # Errors
///
/// As [`MapExtent::add`] for each geometry, then [`BgmapError::NoObservations`]
/// if none has a cell.
///
/// # Examples
///
/// ```
/// use cogrid_bgmap::map_geometry;
/// use cogrid_grid::GridGeometry;
/// let a = GridGeometry::new(0.0, 0.0, 1.0, 3, 3).unwrap();
/// let b = GridGeometry::new(5.0, 5.0, 1.0, 3, 3).unwrap();
/// let m = map_geometry([&a, &b]).unwrap();
/// assert_eq!((m.width, m.height), (8, 8));
/// ```
pub fn map_geometry<'a>(
    geometries: impl IntoIterator<Item = &'a GridGeometry>,
) -> Result<GridGeometry, BgmapError> {
    let mut ext = MapExtent::new();
    for g in geometries {
        ext.add(g)?;
    }
    ext.geometry()
}

/// Where an observation window meets the map: the common cells, as a column
/// and row range in each grid (same size in both).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Placement {
    /// First common column, in map cells.
    pub map_col: usize,
    /// First common row, in map cells.
    pub map_row: usize,
    /// First common column, in observation cells.
    pub obs_col: usize,
    /// First common row, in observation cells.
    pub obs_row: usize,
    /// Common columns.
    pub width: usize,
    /// Common rows.
    pub height: usize,
}

impl Placement {
    /// Places `obs` in `map`; cells of `obs` outside the map are left out
    /// (the placement may be empty). Errors if they are not on one lattice.
    pub fn of(map: &GridGeometry, obs: &GridGeometry) -> Result<Placement, BgmapError> {
        let o = map.overlap(obs).map_err(lattice_error)?;
        Ok(Placement {
            map_col: o.in_a.col,
            map_row: o.in_a.row,
            obs_col: o.in_b.col,
            obs_row: o.in_b.row,
            width: o.in_a.width,
            height: o.in_a.height,
        })
    }

    /// Number of common cells.
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// `true` if the map row `row` holds common cells.
    pub fn covers_row(&self, row: usize) -> bool {
        self.len() > 0 && row >= self.map_row && row < self.map_row + self.height
    }

    /// The observation row seen at map row `row` (which must be covered).
    pub fn obs_row_of(&self, row: usize) -> usize {
        row - self.map_row + self.obs_row
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn g(x: f64, y: f64, w: usize, h: usize) -> GridGeometry {
        GridGeometry::new(x, y, 0.2, w, h).unwrap()
    }

    #[test]
    fn placement_clips_to_the_map() {
        let map = g(0.0, 0.0, 10, 10);
        let p = Placement::of(&map, &g(-0.4, 1.8, 5, 20)).unwrap();
        assert_eq!(
            p,
            Placement {
                map_col: 0,
                map_row: 9,
                obs_col: 2,
                obs_row: 0,
                width: 3,
                height: 1
            }
        );
        let outside = Placement::of(&map, &g(10.0, 0.0, 5, 5)).unwrap();
        assert_eq!(outside.len(), 0);
        assert!(!outside.covers_row(0));
    }

    #[test]
    fn resolution_mismatch_is_an_error() {
        let map = g(0.0, 0.0, 10, 10);
        let other = GridGeometry::new(0.0, 0.0, 0.25, 4, 4).unwrap();
        assert!(matches!(
            Placement::of(&map, &other),
            Err(BgmapError::LatticeMismatch(_))
        ));
        let mut ext = MapExtent::new();
        ext.add(&map).unwrap();
        assert!(matches!(
            ext.add(&other),
            Err(BgmapError::LatticeMismatch(_))
        ));
    }

    #[test]
    fn float_noise_on_origins_is_tolerated() {
        let map = g(0.0, 0.0, 10, 10);
        let obs = g(0.1 * 3.0 - 0.1, 0.6000000001, 2, 2);
        let p = Placement::of(&map, &obs).unwrap();
        assert_eq!((p.map_col, p.map_row), (1, 3));
    }

    #[test]
    fn no_observation_is_an_error() {
        assert!(matches!(
            MapExtent::new().geometry(),
            Err(BgmapError::NoObservations)
        ));
        let mut ext = MapExtent::new();
        ext.add(&g(0.0, 0.0, 0, 5)).unwrap();
        assert!(matches!(ext.geometry(), Err(BgmapError::NoObservations)));
    }
}
