//! The run's lattice as the observation step sees it: resolution, optional
//! fixed map bounds, and the placement of each scan's window on it.
//!
//! All observation grids of one run share one lattice: cells of side `r`
//! metres whose edges lie on ENU multiples of `r` (`x = k·r`, `y = k·r`,
//! `k ∈ ℤ`). A grid's origin is therefore an integer cell index, and two
//! observation grids overlap by an integer offset: fusing never resamples.
//!
//! A scan's *window* is the square of half-side `max_range` around the
//! sensor's ENU position, snapped outwards to the lattice (and clipped to the
//! fixed map bounds when the lattice has them). The observation's *extent* is
//! the smaller box of cells the scan actually touched (see
//! [`crate::observe::Observation::extent`]).
//!
//! The lattice itself — resolution, snapping, cell indices, the on-lattice
//! tolerance — is the grid crate's [`cogrid_grid::Lattice`]; this type adds
//! only what is particular to observations (the window around a sensor and
//! the optional bounds) and delegates every snapping and index computation.

use cogrid_grid::{Extent, GridError, GridGeometry, Lattice};

pub(crate) use cogrid_grid::CellRect;

use crate::observe::ObserveError;

/// Largest window the projector allocates (cells); larger ones are a
/// configuration error (a typo such as a 1 mm resolution), not an OOM.
pub const MAX_WINDOW_CELLS: usize = 1 << 26;

/// Largest lattice index of a window corner; farther is a configuration error.
const MAX_WINDOW_INDEX: u64 = 1_000_000_000_000_000;

/// The lattice of a run (a [`cogrid_grid::Lattice`]) and, optionally, fixed
/// map bounds that every window is clipped to.
///
/// ```
/// use cogrid_lidar::observe::ObservationLattice;
/// let lat = ObservationLattice::new(0.2).unwrap();
/// // A 10 m reach around (3.05, -1.0) snapped outwards to 0.2 m lines.
/// let w = lat.window(3.05, -1.0, 10.0).unwrap();
/// assert_eq!((w.width, w.height), (101, 100));
/// assert!((w.origin_x - (-7.0)).abs() < 1e-9 && (w.origin_y - (-11.0)).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObservationLattice {
    lattice: Lattice,
    /// The bounds and their cells on `lattice` (checked at construction).
    bounds: Option<(GridGeometry, CellRect)>,
}

/// A grid-crate lattice error as this step's: a mismatch stays a
/// [`ObserveError::LatticeMismatch`], a bad extent or resolution is a
/// [`ObserveError::BadConfig`].
fn from_grid(e: GridError) -> ObserveError {
    match e {
        GridError::LatticeMismatch(m) => ObserveError::LatticeMismatch(m),
        GridError::BadGeometry(f) => ObserveError::BadConfig(format!("bad {f}")),
        e => ObserveError::Grid(e),
    }
}

impl ObservationLattice {
    /// A lattice of cell side `resolution` metres, unbounded.
    ///
    /// # Errors
    ///
    /// [`ObserveError::BadConfig`] unless the resolution is finite and > 0.
    pub fn new(resolution: f64) -> Result<Self, ObserveError> {
        let lattice = Lattice::new(resolution).map_err(|_| {
            ObserveError::BadConfig(format!(
                "lattice resolution {resolution} m must be finite and > 0"
            ))
        })?;
        Ok(ObservationLattice {
            lattice,
            bounds: None,
        })
    }

    /// A lattice fixed to a map geometry: its resolution, and windows clipped
    /// to it.
    ///
    /// # Errors
    ///
    /// [`ObserveError::LatticeMismatch`] if the geometry's origin is not a
    /// whole multiple of its resolution; [`ObserveError::BadConfig`] if the
    /// resolution is not finite and > 0.
    ///
    /// ```
    /// use cogrid_grid::GridGeometry;
    /// use cogrid_lidar::observe::ObservationLattice;
    /// let map = GridGeometry::new(-20.0, -20.0, 0.5, 80, 80).unwrap();
    /// let lat = ObservationLattice::with_bounds(map).unwrap();
    /// let w = lat.window(15.0, 0.0, 10.0).unwrap(); // clipped at x = 20
    /// assert_eq!(w.width, 30);
    /// let off = GridGeometry::new(0.1, 0.0, 0.5, 10, 10).unwrap();
    /// assert!(ObservationLattice::with_bounds(off).is_err());
    /// ```
    pub fn with_bounds(map: GridGeometry) -> Result<Self, ObserveError> {
        let mut lat = ObservationLattice::new(map.resolution)?;
        let rect = lat.rect_of(&map)?;
        lat.bounds = Some((map, rect));
        Ok(lat)
    }

    /// The grid crate's [`cogrid_grid::Lattice`] this lattice is built on (for
    /// map size deduction, overlaps and fusion there); the bounds are not
    /// carried.
    ///
    /// ```
    /// use cogrid_lidar::observe::ObservationLattice;
    /// let lat = ObservationLattice::new(0.2).unwrap();
    /// let w = lat.window(10.0, 5.0, 20.0).unwrap();
    /// assert!(lat.grid_lattice().cell_offset(&w).is_ok());
    /// ```
    pub fn grid_lattice(&self) -> Lattice {
        self.lattice
    }

    /// Cell side (m).
    pub fn resolution(&self) -> f64 {
        self.lattice.resolution()
    }

    /// The fixed map bounds, if any.
    pub fn bounds(&self) -> Option<&GridGeometry> {
        self.bounds.as_ref().map(|(g, _)| g)
    }

    /// Checks that `g` is on this lattice (same resolution, origin on a line).
    ///
    /// # Errors
    ///
    /// [`ObserveError::LatticeMismatch`] if it is not.
    pub fn check(&self, g: &GridGeometry) -> Result<(), ObserveError> {
        self.rect_of(g).map(|_| ())
    }

    pub(crate) fn rect_of(&self, g: &GridGeometry) -> Result<CellRect, ObserveError> {
        self.lattice.rect_of(g).map_err(from_grid)
    }

    pub(crate) fn geometry_of(&self, rect: &CellRect) -> GridGeometry {
        self.lattice.geometry_of(rect)
    }

    /// `rect` clipped to the bounds, if any.
    fn clip(&self, rect: CellRect) -> CellRect {
        match &self.bounds {
            Some((_, b)) => rect.intersect(b),
            None => rect,
        }
    }

    /// Cells covering `[cx − reach, cx + reach] × [cy − reach, cy + reach]`,
    /// snapped outwards (at least one cell), clipped to the bounds.
    pub(crate) fn reach_rect(
        &self,
        cx: f64,
        cy: f64,
        reach: f64,
    ) -> Result<CellRect, ObserveError> {
        if !(cx.is_finite() && cy.is_finite() && reach.is_finite() && reach >= 0.0) {
            return Err(ObserveError::BadConfig(format!(
                "window centre ({cx}, {cy}) m and reach {reach} m must be finite, reach ≥ 0"
            )));
        }
        let lat = &self.lattice;
        let (c0, r0) = (lat.floor_index(cx - reach), lat.floor_index(cy - reach));
        if c0.unsigned_abs() > MAX_WINDOW_INDEX || r0.unsigned_abs() > MAX_WINDOW_INDEX {
            return Err(ObserveError::BadConfig(format!(
                "window centre ({cx}, {cy}) m is too far from the ENU origin"
            )));
        }
        let c1 = lat.ceil_index(cx + reach).max(c0 + 1);
        let r1 = lat.ceil_index(cy + reach).max(r0 + 1);
        let (w, h) = (c1.abs_diff(c0), r1.abs_diff(r0));
        if w.saturating_mul(h) > MAX_WINDOW_CELLS as u64 {
            return Err(ObserveError::BadConfig(format!(
                "a reach of {reach} m at {} m per cell makes a {w}×{h} window, over {MAX_WINDOW_CELLS} cells",
                self.resolution()
            )));
        }
        Ok(self.clip(CellRect {
            col0: c0,
            row0: r0,
            width: w as i64,
            height: h as i64,
        }))
    }

    /// The window of a scan: `reach` metres around ENU `(cx, cy)`, snapped
    /// outwards to the lattice and clipped to the map bounds (possibly 0×0 if
    /// the reach misses the bounds).
    ///
    /// # Errors
    ///
    /// [`ObserveError::BadConfig`] on non-finite input, a negative reach, a
    /// centre too far from the ENU origin, or a window over
    /// [`MAX_WINDOW_CELLS`].
    pub fn window(&self, cx: f64, cy: f64, reach: f64) -> Result<GridGeometry, ObserveError> {
        Ok(self.geometry_of(&self.reach_rect(cx, cy, reach)?))
    }

    /// The lattice geometry covering `extent`, snapped outwards (and clipped
    /// to the bounds); [`cogrid_grid::Lattice::covering`] plus the bounds.
    ///
    /// # Errors
    ///
    /// [`ObserveError::BadConfig`] on a non-finite extent or `min > max`.
    pub fn covering(&self, extent: &Extent) -> Result<GridGeometry, ObserveError> {
        let rect = self.lattice.covering_rect(extent).map_err(from_grid)?;
        Ok(self.geometry_of(&self.clip(rect)))
    }

    /// The smallest lattice geometry holding all `grids` (each checked to be
    /// on this lattice); `None` if there is none or all are empty.
    ///
    /// # Errors
    ///
    /// [`ObserveError::LatticeMismatch`] if a grid is not on this lattice.
    pub fn union_of<'a>(
        &self,
        grids: impl IntoIterator<Item = &'a GridGeometry>,
    ) -> Result<Option<GridGeometry>, ObserveError> {
        let mut acc: Option<CellRect> = None;
        for g in grids {
            let r = self.rect_of(g)?;
            if r.is_empty() {
                continue;
            }
            acc = Some(match acc {
                Some(a) => a.union(&r),
                None => r,
            });
        }
        Ok(acc.map(|r| self.geometry_of(&r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn window_is_snapped_outwards_and_on_lattice() {
        let lat = ObservationLattice::new(0.2).unwrap();
        let w = lat.window(1234.57, -987.61, 50.0).unwrap();
        lat.check(&w).unwrap();
        let e = w.extent();
        assert!(e.min_x <= 1234.57 - 50.0 && e.max_x >= 1234.57 + 50.0);
        assert!(e.min_y <= -987.61 - 50.0 && e.max_y >= -987.61 + 50.0);
        assert!(e.max_x - e.min_x < 100.0 + 2.0 * 0.2 + 1e-9);
    }

    #[test]
    fn window_clipped_to_bounds_can_be_empty() {
        let map = GridGeometry::new(0.0, 0.0, 1.0, 10, 10).unwrap();
        let lat = ObservationLattice::with_bounds(map).unwrap();
        let w = lat.window(100.0, 100.0, 5.0).unwrap();
        assert!(w.is_empty());
        let w = lat.window(9.5, 5.0, 2.0).unwrap();
        assert_eq!((w.origin_x, w.width), (7.0, 3));
    }

    #[test]
    fn mismatched_grids_are_typed_errors() {
        let lat = ObservationLattice::new(0.5).unwrap();
        let other_res = GridGeometry::new(0.0, 0.0, 0.25, 4, 4).unwrap();
        let off = GridGeometry::new(0.1, 0.0, 0.5, 4, 4).unwrap();
        assert!(matches!(
            lat.check(&other_res),
            Err(ObserveError::LatticeMismatch(_))
        ));
        assert!(matches!(
            lat.check(&off),
            Err(ObserveError::LatticeMismatch(_))
        ));
        assert!(lat.window(f64::NAN, 0.0, 1.0).is_err());
        let tiny = ObservationLattice::new(1e-4).unwrap();
        assert!(matches!(
            tiny.window(0.0, 0.0, 100.0),
            Err(ObserveError::BadConfig(_))
        ));
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(128))]
        /// Snapping agrees with the grid crate's lattice.
        #[test]
        fn covering_agrees_with_the_grid_crate(
            x in -1e4f64..1e4, y in -1e4f64..1e4, w in 0.0f64..300.0, h in 0.0f64..300.0,
            r in proptest::sample::select(vec![0.1f64, 0.2, 0.25, 0.5, 1.0]),
        ) {
            let lat = ObservationLattice::new(r).unwrap();
            let e = Extent { min_x: x, min_y: y, max_x: x + w, max_y: y + h };
            let mine = lat.covering(&e).unwrap();
            let theirs = lat.grid_lattice().covering(&e).unwrap();
            proptest::prop_assert_eq!(lat.rect_of(&mine).unwrap(), lat.rect_of(&theirs).unwrap());
            let win = lat.window(x, y, w).unwrap();
            proptest::prop_assert!(lat.grid_lattice().cell_offset(&win).is_ok());
        }
    }

    #[test]
    fn union_of_grids() {
        let lat = ObservationLattice::new(0.5).unwrap();
        let a = GridGeometry::new(0.0, 0.0, 0.5, 4, 4).unwrap();
        let b = GridGeometry::new(-1.0, 1.5, 0.5, 2, 6).unwrap();
        let u = lat.union_of([&a, &b]).unwrap().unwrap();
        assert_eq!(
            (u.origin_x, u.origin_y, u.width, u.height),
            (-1.0, 0.0, 6, 9)
        );
    }
}
