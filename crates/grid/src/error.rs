//! Typed errors for grids: geometry, lattices, windows and files.

use std::path::PathBuf;

use crate::Extent;

/// What went wrong with a grid.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum GridError {
    /// A geometry with a bad resolution, origin or extent.
    #[error("bad grid geometry: {0}")]
    BadGeometry(GeometryFault),
    /// Two grids are not on the same lattice (resolution or origin offset).
    #[error("lattice mismatch: {0}")]
    LatticeMismatch(String),
    /// Combination failed (for example Dempster's rule on total conflict).
    #[error(transparent)]
    Mass(#[from] dst::MassError),
    /// A window (sub-rectangle) does not fit in the raster it addresses.
    #[error("window {window} does not fit in a {width}×{height} raster")]
    WindowOutOfBounds {
        /// The window, displayed.
        window: String,
        /// Raster columns.
        width: usize,
        /// Raster rows.
        height: usize,
    },
    /// Two rasters that must have the same size do not.
    #[error("size mismatch: expected {expected}, found {found}")]
    SizeMismatch {
        /// Expected size, displayed.
        expected: String,
        /// Size found, displayed.
        found: String,
    },
    /// A dense cell is not categorical (all mass on one set) where it must be.
    #[error("cell ({col}, {row}) is not categorical")]
    NotCategorical {
        /// Column of the first offending cell.
        col: usize,
        /// Row of the first offending cell.
        row: usize,
    },
    /// A map grid cell holds a set of Θ that is not the refinement of a map set.
    #[error("cell ({col}, {row}) holds {set}, which is not a refined map set")]
    NotMapSet {
        /// Column of the first offending cell.
        col: usize,
        /// Row of the first offending cell.
        row: usize,
        /// The set found.
        set: dst::FocalSet,
    },
    /// Reading or writing a file failed at the operating-system level.
    #[error("{}: I/O error", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file's content is malformed (bad header, wrong dtype or shape,
    /// truncated data, unknown sidecar field, invalid mass, ...).
    #[error("{}: {reason}", path.display())]
    BadFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
}

/// What is wrong with a geometry ([`GridError::BadGeometry`]): the values
/// rejected, so a caller can tell them apart without parsing a message.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum GeometryFault {
    /// A grid origin or resolution that is not finite, or a resolution ≤ 0.
    Placement {
        /// Origin x (m).
        origin_x: f64,
        /// Origin y (m).
        origin_y: f64,
        /// Cell side (m).
        resolution: f64,
    },
    /// A lattice resolution that is not finite and > 0.
    Resolution(f64),
    /// An extent with a non-finite bound or `min > max`.
    Extent(Extent),
}

impl std::fmt::Display for GeometryFault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            GeometryFault::Placement {
                origin_x,
                origin_y,
                resolution,
            } => write!(
                f,
                "origin ({origin_x}, {origin_y}), resolution {resolution}"
            ),
            GeometryFault::Resolution(r) => write!(f, "resolution {r}"),
            GeometryFault::Extent(e) => write!(f, "extent {e:?}"),
        }
    }
}

impl GridError {
    /// An I/O error on `path`.
    #[cfg(any(feature = "io", feature = "render"))]
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        GridError::Io {
            path: path.into(),
            source,
        }
    }

    /// A malformed file at `path`.
    #[cfg(feature = "io")]
    pub(crate) fn bad_file(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        GridError::BadFile {
            path: path.into(),
            reason: reason.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::testing::assert_each_cause_once;

    #[test]
    fn each_cause_is_printed_once() {
        let io = GridError::Io {
            path: "x.npy".into(),
            source: std::io::Error::new(std::io::ErrorKind::NotFound, "gone"),
        };
        assert_each_cause_once(&io);
        assert!(io.to_string().contains("x.npy"));
        assert!(std::error::Error::source(&io).is_some());
        let bad = GridError::BadGeometry(GeometryFault::Resolution(-1.0));
        assert_eq!(bad.to_string(), "bad grid geometry: resolution -1");
        assert_each_cause_once(&bad);
        let mass = GridError::from(dst::MassError::TotalConflict);
        assert_each_cause_once(&mass);
        assert_eq!(mass.to_string(), dst::MassError::TotalConflict.to_string());
    }
}
