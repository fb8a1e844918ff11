//! Windows: cell sub-rectangles of a raster, copied out, written back, iterated by rows.

use core::fmt;

use crate::{GridError, GridGeometry, Raster};

/// A sub-rectangle of cells: columns `col..col+width`, rows `row..row+height`
/// (row 0 south, like the raster it addresses).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Window {
    /// First column (west edge).
    pub col: usize,
    /// First row (south edge).
    pub row: usize,
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
}

impl Window {
    /// A window of `width × height` cells whose south-west cell is `(col, row)`.
    pub const fn new(col: usize, row: usize, width: usize, height: usize) -> Self {
        Window {
            col,
            row,
            width,
            height,
        }
    }

    /// The whole of a `width × height` raster.
    pub const fn full(width: usize, height: usize) -> Self {
        Window::new(0, 0, width, height)
    }

    /// Number of cells.
    pub const fn len(&self) -> usize {
        self.width * self.height
    }

    /// `true` if the window holds no cell.
    pub const fn is_empty(&self) -> bool {
        self.width == 0 || self.height == 0
    }

    /// `true` if the window lies inside a `width × height` raster.
    pub fn fits(&self, width: usize, height: usize) -> bool {
        self.col.checked_add(self.width).is_some_and(|e| e <= width)
            && self
                .row
                .checked_add(self.height)
                .is_some_and(|e| e <= height)
    }

    /// The geometry of this window of a grid of geometry `g`.
    pub fn geometry_in(&self, g: &GridGeometry) -> GridGeometry {
        GridGeometry {
            origin_x: g.origin_x + self.col as f64 * g.resolution,
            origin_y: g.origin_y + self.row as f64 * g.resolution,
            resolution: g.resolution,
            width: self.width,
            height: self.height,
        }
    }

    fn check<T>(&self, r: &Raster<T>) -> Result<(), GridError> {
        if self.fits(r.width(), r.height()) {
            Ok(())
        } else {
            Err(GridError::WindowOutOfBounds {
                window: self.to_string(),
                width: r.width(),
                height: r.height(),
            })
        }
    }
}

impl fmt::Display for Window {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}×{} at ({}, {})",
            self.width, self.height, self.col, self.row
        )
    }
}

impl<T> Raster<T> {
    /// Rows of window `w`, south to north, each a slice of `w.width` cells.
    ///
    /// # Errors
    ///
    /// [`GridError::WindowOutOfBounds`] if `w` does not fit in the raster.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_grid::{GridGeometry, Raster, Window};
    /// let g = GridGeometry::new(0.0, 0.0, 1.0, 4, 3).unwrap();
    /// let r = Raster::from_vec(g, (0..12).collect()).unwrap();
    /// let rows: Vec<&[i32]> = r.window_rows(Window::new(1, 1, 2, 2)).unwrap().collect();
    /// assert_eq!(rows, vec![&[5, 6][..], &[9, 10][..]]);
    /// ```
    pub fn window_rows(&self, w: Window) -> Result<impl Iterator<Item = &[T]> + '_, GridError> {
        w.check(self)?;
        let width = self.width();
        let cells = self.cells();
        Ok((w.row..w.row + w.height).map(move |r| {
            let s = r * width + w.col;
            &cells[s..s + w.width]
        }))
    }

    /// Mutable rows of window `w`, south to north.
    ///
    /// # Errors
    ///
    /// [`GridError::WindowOutOfBounds`] if `w` does not fit in the raster.
    pub fn window_rows_mut(
        &mut self,
        w: Window,
    ) -> Result<impl Iterator<Item = &mut [T]> + '_, GridError> {
        w.check(self)?;
        let width = self.width().max(1);
        Ok(self
            .cells_mut()
            .chunks_mut(width)
            .skip(w.row)
            .take(w.height)
            .map(move |row| &mut row[w.col..w.col + w.width]))
    }

    /// Mutable row `row` (south to north), as a slice of `width` cells.
    pub fn row_mut(&mut self, row: usize) -> &mut [T] {
        let w = self.width();
        &mut self.cells_mut()[row * w..(row + 1) * w]
    }
}

impl<T: Clone> Raster<T> {
    /// Copies window `w` out as a raster of its own (its geometry is the
    /// window's place in the world, so it stays on the lattice).
    ///
    /// # Errors
    ///
    /// [`GridError::WindowOutOfBounds`] if `w` does not fit in the raster.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_grid::{GridGeometry, Raster, Window};
    /// let g = GridGeometry::new(10.0, 20.0, 0.5, 4, 3).unwrap();
    /// let r = Raster::from_vec(g, (0..12).collect()).unwrap();
    /// let sub = r.window(Window::new(1, 1, 2, 2)).unwrap();
    /// assert_eq!(sub.cells(), &[5, 6, 9, 10]);
    /// assert_eq!((sub.geometry().origin_x, sub.geometry().origin_y), (10.5, 20.5));
    /// ```
    #[allow(
        clippy::missing_panics_doc,
        reason = "the window was checked, so its cells fill its geometry"
    )]
    pub fn window(&self, w: Window) -> Result<Raster<T>, GridError> {
        let mut cells = Vec::with_capacity(w.len());
        for row in self.window_rows(w)? {
            cells.extend_from_slice(row);
        }
        let g = w.geometry_in(self.geometry());
        Ok(Raster::from_vec(g, cells).expect("window size matches its cells"))
    }

    /// Writes `src` (of exactly `w`'s size) into window `w` of `self`.
    ///
    /// # Errors
    ///
    /// [`GridError::SizeMismatch`] if `src` is not of `w`'s size,
    /// [`GridError::WindowOutOfBounds`] if `w` does not fit in `self`.
    pub fn write_window(&mut self, w: Window, src: &Raster<T>) -> Result<(), GridError> {
        if src.width() != w.width || src.height() != w.height {
            return Err(GridError::SizeMismatch {
                expected: format!("{}×{}", w.width, w.height),
                found: format!("{}×{}", src.width(), src.height()),
            });
        }
        for (dst, s) in self.window_rows_mut(w)?.zip(src.rows()) {
            dst.clone_from_slice(s);
        }
        Ok(())
    }
}
