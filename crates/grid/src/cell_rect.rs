//! Rectangles of cells in lattice indices: where a grid sits on the run's
//! lattice, as integers, so windows, overlaps and unions never touch metres.

/// A rectangle of lattice cells: lower-left cell index `(col0, row0)` (the
/// cell whose lower-left corner is `(col0·r, row0·r)`) and its size in cells.
///
/// A rectangle with `width ≤ 0` or `height ≤ 0` is empty. Obtained from a
/// geometry with [`Lattice::rect_of`](crate::Lattice::rect_of) and turned back
/// into one with [`Lattice::geometry_of`](crate::Lattice::geometry_of).
///
/// ```
/// use cogrid_grid::CellRect;
/// let a = CellRect { col0: 0, row0: 0, width: 4, height: 4 };
/// let b = CellRect { col0: 2, row0: -1, width: 4, height: 2 };
/// assert_eq!(a.intersect(&b), CellRect { col0: 2, row0: 0, width: 2, height: 1 });
/// assert_eq!(a.union(&b), CellRect { col0: 0, row0: -1, width: 6, height: 5 });
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CellRect {
    /// Lattice column of the lower-left cell.
    pub col0: i64,
    /// Lattice row of the lower-left cell.
    pub row0: i64,
    /// Columns (≤ 0: empty).
    pub width: i64,
    /// Rows (≤ 0: empty).
    pub height: i64,
}

impl CellRect {
    /// The common cells (possibly empty, then with a zero width or height).
    pub fn intersect(&self, o: &CellRect) -> CellRect {
        let c0 = self.col0.max(o.col0);
        let r0 = self.row0.max(o.row0);
        let c1 = (self.col0 + self.width).min(o.col0 + o.width);
        let r1 = (self.row0 + self.height).min(o.row0 + o.height);
        CellRect {
            col0: c0,
            row0: r0,
            width: (c1 - c0).max(0),
            height: (r1 - r0).max(0),
        }
    }

    /// The smallest rectangle holding both; an empty operand is ignored.
    pub fn union(&self, o: &CellRect) -> CellRect {
        if self.is_empty() {
            return *o;
        }
        if o.is_empty() {
            return *self;
        }
        let c0 = self.col0.min(o.col0);
        let r0 = self.row0.min(o.row0);
        let c1 = (self.col0 + self.width).max(o.col0 + o.width);
        let r1 = (self.row0 + self.height).max(o.row0 + o.height);
        CellRect {
            col0: c0,
            row0: r0,
            width: c1 - c0,
            height: r1 - r0,
        }
    }

    /// `true` if the rectangle holds no cell.
    pub fn is_empty(&self) -> bool {
        self.width <= 0 || self.height <= 0
    }
}
