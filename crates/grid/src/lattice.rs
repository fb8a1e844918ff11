//! The shared ENU lattice: integer cell offsets, overlaps, snapping, map size.
//!
//! All grids of one run share one resolution `r`, and their origins are whole
//! multiples of `r` (the lattice lines are `x = k·r`, `y = k·r`, `k ∈ ℤ`). A
//! grid's origin is then an integer cell offset `(round(x0/r), round(y0/r))`,
//! and two grids overlap by an integer window: fusing them never resamples.
//! An origin more than [`LATTICE_TOLERANCE`] cells off a lattice line, or two
//! different resolutions, is a [`GridError::LatticeMismatch`].

use crate::{CellRect, Extent, GeometryFault, GridError, GridGeometry, Window};

/// How far (in cells) an origin may sit from a lattice line and still count as
/// on it: absorbs floating-point noise such as `0.1 · 3 ≠ 0.3`.
pub const LATTICE_TOLERANCE: f64 = 1e-6;

/// Relative tolerance for two resolutions to count as equal.
pub const RESOLUTION_TOLERANCE: f64 = 1e-9;

/// The lattice of one run: cells of side `resolution` metres aligned on ENU
/// multiples of it.
///
/// ```
/// use cogrid_grid::{Extent, Lattice};
/// let lat = Lattice::new(0.5).unwrap();
/// let e = Extent { min_x: -1.2, min_y: 0.1, max_x: 2.1, max_y: 0.9 };
/// // Map size deduction: snap outwards to the lattice.
/// let g = lat.covering(&e).unwrap();
/// assert_eq!((g.origin_x, g.origin_y, g.width, g.height), (-1.5, 0.0, 8, 2));
/// assert_eq!(lat.cell_offset(&g).unwrap(), (-3, 0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lattice {
    resolution: f64,
}

impl Lattice {
    /// A lattice of cell side `resolution` metres.
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] unless `resolution` is finite and > 0.
    pub fn new(resolution: f64) -> Result<Self, GridError> {
        if resolution.is_finite() && resolution > 0.0 {
            Ok(Lattice { resolution })
        } else {
            Err(GridError::BadGeometry(GeometryFault::Resolution(
                resolution,
            )))
        }
    }

    /// Cell side (m).
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// `true` if `resolution` equals this lattice's within [`RESOLUTION_TOLERANCE`].
    pub fn same_resolution(&self, resolution: f64) -> bool {
        (resolution - self.resolution).abs() <= RESOLUTION_TOLERANCE * self.resolution
    }

    /// The integer index `k` of the lattice line at `coord = k·r`.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if `coord` is not finite, more than
    /// [`LATTICE_TOLERANCE`] cells off every line, or too far from the origin
    /// for an `i64` index with room to add sizes.
    pub fn index_of(&self, coord: f64) -> Result<i64, GridError> {
        let q = coord / self.resolution;
        let k = q.round();
        if !q.is_finite() || (q - k).abs() > LATTICE_TOLERANCE || k.abs() > i64::MAX as f64 / 4.0 {
            return Err(GridError::LatticeMismatch(format!(
                "coordinate {coord} m is not a multiple of the resolution {} m (off by {:.3e} cells)",
                self.resolution,
                q - k
            )));
        }
        Ok(k as i64)
    }

    /// The lattice line at or below `coord` (tolerant: a coordinate within
    /// [`LATTICE_TOLERANCE`] cells above a line snaps down to it).
    pub fn floor_index(&self, coord: f64) -> i64 {
        (coord / self.resolution + LATTICE_TOLERANCE).floor() as i64
    }

    /// The lattice line at or above `coord` (tolerant, like [`Lattice::floor_index`]).
    pub fn ceil_index(&self, coord: f64) -> i64 {
        (coord / self.resolution - LATTICE_TOLERANCE).ceil() as i64
    }

    /// The smallest lattice-aligned extent holding `e` (snapped outwards).
    pub fn snap(&self, e: &Extent) -> Extent {
        let r = self.resolution;
        Extent {
            min_x: self.floor_index(e.min_x) as f64 * r,
            min_y: self.floor_index(e.min_y) as f64 * r,
            max_x: self.ceil_index(e.max_x) as f64 * r,
            max_y: self.ceil_index(e.max_y) as f64 * r,
        }
    }

    /// The geometry whose lower-left cell has lattice index `(col0, row0)`.
    pub fn geometry(&self, col0: i64, row0: i64, width: usize, height: usize) -> GridGeometry {
        GridGeometry {
            origin_x: col0 as f64 * self.resolution,
            origin_y: row0 as f64 * self.resolution,
            resolution: self.resolution,
            width,
            height,
        }
    }

    /// The geometry of the cells of `rect` (an empty rectangle gives a
    /// geometry with zero width or height at its corner).
    pub fn geometry_of(&self, rect: &CellRect) -> GridGeometry {
        self.geometry(
            rect.col0,
            rect.row0,
            rect.width.max(0) as usize,
            rect.height.max(0) as usize,
        )
    }

    /// The lattice geometry covering `e` (its extent snapped outwards).
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] on a non-finite extent or one with `min > max`.
    pub fn covering(&self, e: &Extent) -> Result<GridGeometry, GridError> {
        Ok(self.geometry_of(&self.covering_rect(e)?))
    }

    /// The cells covering `e` (snapped outwards), as lattice indices; see
    /// [`Lattice::covering`].
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] on a non-finite extent or one with `min > max`.
    pub fn covering_rect(&self, e: &Extent) -> Result<CellRect, GridError> {
        let finite = [e.min_x, e.min_y, e.max_x, e.max_y]
            .iter()
            .all(|v| v.is_finite());
        if !finite || e.min_x > e.max_x || e.min_y > e.max_y {
            return Err(GridError::BadGeometry(GeometryFault::Extent(*e)));
        }
        let (c0, r0) = (self.floor_index(e.min_x), self.floor_index(e.min_y));
        let (c1, r1) = (
            self.ceil_index(e.max_x).max(c0),
            self.ceil_index(e.max_y).max(r0),
        );
        Ok(CellRect {
            col0: c0,
            row0: r0,
            width: c1 - c0,
            height: r1 - r0,
        })
    }

    /// Where `g` sits on this lattice, in cells: its origin's
    /// [cell offset](Lattice::cell_offset) and its size.
    ///
    /// # Errors
    ///
    /// As [`Lattice::cell_offset`].
    ///
    /// ```
    /// use cogrid_grid::{CellRect, GridGeometry, Lattice};
    /// let lat = Lattice::new(0.5).unwrap();
    /// let g = GridGeometry::new(-1.0, 2.5, 0.5, 4, 3).unwrap();
    /// let rect = lat.rect_of(&g).unwrap();
    /// assert_eq!(rect, CellRect { col0: -2, row0: 5, width: 4, height: 3 });
    /// assert_eq!(lat.geometry_of(&rect), g);
    /// ```
    pub fn rect_of(&self, g: &GridGeometry) -> Result<CellRect, GridError> {
        let (col0, row0) = self.cell_offset(g)?;
        Ok(CellRect {
            col0,
            row0,
            width: g.width as i64,
            height: g.height as i64,
        })
    }

    /// The integer cell offset `(round(x0/r), round(y0/r))` of `g`'s origin.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if `g` has another resolution (beyond
    /// [`RESOLUTION_TOLERANCE`]) or its origin is off the lattice
    /// ([`Lattice::index_of`]).
    pub fn cell_offset(&self, g: &GridGeometry) -> Result<(i64, i64), GridError> {
        if !self.same_resolution(g.resolution) {
            return Err(GridError::LatticeMismatch(format!(
                "resolution {} m differs from the lattice's {} m",
                g.resolution, self.resolution
            )));
        }
        Ok((self.index_of(g.origin_x)?, self.index_of(g.origin_y)?))
    }

    /// Map size deduction: the lattice geometry covering the union of all
    /// extents of `geometries` (each must be on this lattice). `None` if there
    /// is none.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if a geometry is not on this lattice.
    pub fn map_size<'a>(
        &self,
        geometries: impl IntoIterator<Item = &'a GridGeometry>,
    ) -> Result<Option<GridGeometry>, GridError> {
        let mut bounds: Option<(i64, i64, i64, i64)> = None;
        for g in geometries {
            let (c, r) = self.cell_offset(g)?;
            let (c1, r1) = (c + g.width as i64, r + g.height as i64);
            bounds = Some(match bounds {
                None => (c, r, c1, r1),
                Some((a, b, x, y)) => (a.min(c), b.min(r), x.max(c1), y.max(r1)),
            });
        }
        Ok(bounds.map(|(c, r, c1, r1)| self.geometry(c, r, (c1 - c) as usize, (r1 - r) as usize)))
    }

    /// Where `a` and `b` overlap, as one window in each (equal sizes, possibly
    /// empty). Both must be on this lattice.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if `a` or `b` is not on this lattice.
    pub fn overlap(&self, a: &GridGeometry, b: &GridGeometry) -> Result<Overlap, GridError> {
        let (ac, ar) = self.cell_offset(a)?;
        let (bc, br) = self.cell_offset(b)?;
        let c0 = ac.max(bc);
        let r0 = ar.max(br);
        let c1 = (ac + a.width as i64).min(bc + b.width as i64);
        let r1 = (ar + a.height as i64).min(br + b.height as i64);
        let (w, h) = ((c1 - c0).max(0) as usize, (r1 - r0).max(0) as usize);
        let (w, h) = if w == 0 || h == 0 { (0, 0) } else { (w, h) };
        let win = |oc: i64, or: i64| {
            if w == 0 {
                Window::new(0, 0, 0, 0)
            } else {
                Window::new((c0 - oc) as usize, (r0 - or) as usize, w, h)
            }
        };
        Ok(Overlap {
            in_a: win(ac, ar),
            in_b: win(bc, br),
        })
    }
}

/// The common cells of two grids on one lattice: the same cells seen as a
/// window of `a` and as a window of `b` (both of the same size).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Overlap {
    /// The overlap in `a`'s cell coordinates.
    pub in_a: Window,
    /// The overlap in `b`'s cell coordinates.
    pub in_b: Window,
}

impl Overlap {
    /// `true` if the grids share no cell.
    pub fn is_empty(&self) -> bool {
        self.in_a.is_empty()
    }
}

impl GridGeometry {
    /// This geometry's lattice (its resolution).
    pub fn lattice(&self) -> Lattice {
        Lattice {
            resolution: self.resolution,
        }
    }

    /// The integer cell offset of the origin on this geometry's own lattice.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if the origin is not a multiple of the
    /// resolution.
    pub fn cell_offset(&self) -> Result<(i64, i64), GridError> {
        self.lattice().cell_offset(self)
    }

    /// Where `self` and `other` overlap.
    ///
    /// # Errors
    ///
    /// [`GridError::LatticeMismatch`] if they are not on one lattice.
    ///
    /// ```
    /// use cogrid_grid::{GridGeometry, Window};
    /// let a = GridGeometry::new(0.0, 0.0, 0.5, 10, 10).unwrap();
    /// let b = GridGeometry::new(3.0, -1.0, 0.5, 10, 10).unwrap();
    /// let o = a.overlap(&b).unwrap();
    /// assert_eq!(o.in_a, Window::new(6, 0, 4, 8));
    /// assert_eq!(o.in_b, Window::new(0, 2, 4, 8));
    /// assert!(a.overlap(&GridGeometry::new(0.2, 0.0, 0.5, 4, 4).unwrap()).is_err());
    /// ```
    pub fn overlap(&self, other: &GridGeometry) -> Result<Overlap, GridError> {
        self.lattice().overlap(self, other)
    }

    /// The lattice geometry of resolution `resolution` covering `extent`
    /// (snapped outwards); see [`Lattice::covering`].
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] on a bad resolution or extent.
    pub fn covering(extent: &Extent, resolution: f64) -> Result<GridGeometry, GridError> {
        Lattice::new(resolution)?.covering(extent)
    }
}
