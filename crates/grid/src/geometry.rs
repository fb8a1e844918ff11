//! Grid geometry on a shared ENU lattice: origin, resolution, size, extents.
//!
//! Metres, East-North-Up, right-handed. Cell (col, row) covers
//! `[x0 + col·r, x0 + (col+1)·r) × [y0 + row·r, y0 + (row+1)·r)`; row 0 is the
//! southernmost row.

use crate::{GeometryFault, GridError};

/// An axis-aligned box in ENU metres: `[min_x, max_x) × [min_y, max_y)`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "io", derive(serde::Serialize, serde::Deserialize))]
pub struct Extent {
    /// West edge (m).
    pub min_x: f64,
    /// South edge (m).
    pub min_y: f64,
    /// East edge (m).
    pub max_x: f64,
    /// North edge (m).
    pub max_y: f64,
}

impl Extent {
    /// The smallest box holding both.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_grid::Extent;
    /// let a = Extent { min_x: 0.0, min_y: 0.0, max_x: 1.0, max_y: 1.0 };
    /// let b = Extent { min_x: 2.0, min_y: -1.0, max_x: 3.0, max_y: 0.5 };
    /// assert_eq!(a.union(&b), Extent { min_x: 0.0, min_y: -1.0, max_x: 3.0, max_y: 1.0 });
    /// ```
    pub fn union(&self, other: &Extent) -> Extent {
        Extent {
            min_x: self.min_x.min(other.min_x),
            min_y: self.min_y.min(other.min_y),
            max_x: self.max_x.max(other.max_x),
            max_y: self.max_y.max(other.max_y),
        }
    }

    /// The common part of both boxes; `None` if they share no area (they are
    /// disjoint or only touch: `min ≥ max` on an axis).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_grid::Extent;
    /// let a = Extent { min_x: 0.0, min_y: 0.0, max_x: 2.0, max_y: 2.0 };
    /// let b = Extent { min_x: 1.0, min_y: -1.0, max_x: 3.0, max_y: 1.0 };
    /// assert_eq!(a.intersection(&b), Some(Extent { min_x: 1.0, min_y: 0.0, max_x: 2.0, max_y: 1.0 }));
    /// let far = Extent { min_x: 2.0, min_y: 0.0, max_x: 3.0, max_y: 1.0 };
    /// assert_eq!(a.intersection(&far), None); // touching edges only
    /// ```
    pub fn intersection(&self, other: &Extent) -> Option<Extent> {
        let e = Extent {
            min_x: self.min_x.max(other.min_x),
            min_y: self.min_y.max(other.min_y),
            max_x: self.max_x.min(other.max_x),
            max_y: self.max_y.min(other.max_y),
        };
        (e.min_x < e.max_x && e.min_y < e.max_y).then_some(e)
    }

    /// The smallest box holding every point `[x, y]` (its edges through the
    /// extreme points, so a single point gives a box of zero area); `None`
    /// for no point. NaN coordinates are ignored (as by `f64::min`).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_grid::Extent;
    /// let e = Extent::from_points([[1.0, 2.0], [-1.0, 5.0], [0.0, 3.0]]).unwrap();
    /// assert_eq!(e, Extent { min_x: -1.0, min_y: 2.0, max_x: 1.0, max_y: 5.0 });
    /// assert_eq!(Extent::from_points(std::iter::empty()), None);
    /// ```
    pub fn from_points(points: impl IntoIterator<Item = [f64; 2]>) -> Option<Extent> {
        let e = points.into_iter().fold(
            Extent {
                min_x: f64::INFINITY,
                min_y: f64::INFINITY,
                max_x: f64::NEG_INFINITY,
                max_y: f64::NEG_INFINITY,
            },
            |e, [x, y]| Extent {
                min_x: e.min_x.min(x),
                min_y: e.min_y.min(y),
                max_x: e.max_x.max(x),
                max_y: e.max_y.max(y),
            },
        );
        (e.min_x <= e.max_x && e.min_y <= e.max_y).then_some(e)
    }
}

/// Where a grid sits on the lattice: lower-left corner, resolution, size.
///
/// ```
/// use cogrid_grid::GridGeometry;
/// let g = GridGeometry::new(-10.0, -10.0, 0.5, 40, 40).unwrap();
/// assert_eq!(g.cell_of(0.1, 0.1), Some((20, 20)));
/// assert_eq!(g.cell_center(20, 20), (0.25, 0.25));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "io", derive(serde::Serialize, serde::Deserialize))]
pub struct GridGeometry {
    /// ENU x of the lower-left corner (m).
    pub origin_x: f64,
    /// ENU y of the lower-left corner (m).
    pub origin_y: f64,
    /// Cell side (m).
    pub resolution: f64,
    /// Number of columns (along +x, east).
    pub width: usize,
    /// Number of rows (along +y, north).
    pub height: usize,
}

impl GridGeometry {
    /// A geometry: lower-left corner (ENU m), cell side (m), columns and rows.
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] on a non-positive or non-finite resolution, or a
    /// non-finite origin.
    pub fn new(
        origin_x: f64,
        origin_y: f64,
        resolution: f64,
        width: usize,
        height: usize,
    ) -> Result<Self, GridError> {
        let ok = resolution.is_finite()
            && resolution > 0.0
            && origin_x.is_finite()
            && origin_y.is_finite();
        if !ok {
            return Err(GridError::BadGeometry(GeometryFault::Placement {
                origin_x,
                origin_y,
                resolution,
            }));
        }
        Ok(GridGeometry {
            origin_x,
            origin_y,
            resolution,
            width,
            height,
        })
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.width * self.height
    }

    /// `true` if the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The cell (col, row) holding ENU point (x, y), if inside.
    pub fn cell_of(&self, x: f64, y: f64) -> Option<(usize, usize)> {
        let c = ((x - self.origin_x) / self.resolution).floor();
        let r = ((y - self.origin_y) / self.resolution).floor();
        if c >= 0.0 && r >= 0.0 && (c as usize) < self.width && (r as usize) < self.height {
            Some((c as usize, r as usize))
        } else {
            None
        }
    }

    /// ENU centre of cell (col, row).
    pub fn cell_center(&self, col: usize, row: usize) -> (f64, f64) {
        (
            self.origin_x + (col as f64 + 0.5) * self.resolution,
            self.origin_y + (row as f64 + 0.5) * self.resolution,
        )
    }

    /// The grid's extent in metres.
    pub fn extent(&self) -> Extent {
        Extent {
            min_x: self.origin_x,
            min_y: self.origin_y,
            max_x: self.origin_x + self.width as f64 * self.resolution,
            max_y: self.origin_y + self.height as f64 * self.resolution,
        }
    }
}
