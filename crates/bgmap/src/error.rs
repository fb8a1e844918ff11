//! Typed errors of the background map: lattices, geometries, parameters, sources.

use cogrid_dst_core::MassError;
use cogrid_grid::GridError;

/// What went wrong while building a background map, a final grid or a filter.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum BgmapError {
    /// Two grids are not on one lattice: another resolution, or an origin that
    /// is not a whole number of cells away.
    #[error("lattice mismatch: {0}")]
    LatticeMismatch(String),
    /// A grid does not have the geometry it must have (for example an output
    /// buffer that is not the map's size).
    #[error("geometry mismatch: expected {expected}, found {found}")]
    GeometryMismatch {
        /// The geometry required, displayed.
        expected: String,
        /// The geometry given, displayed.
        found: String,
    },
    /// Map size deduction over no observation at all.
    #[error("no observation: the map size cannot be deduced")]
    NoObservations,
    /// A parameter outside its domain (threshold 0, discount outside [0, 1], ...).
    #[error("bad parameter: {0}")]
    BadParams(String),
    /// A grid operation failed.
    #[error(transparent)]
    Grid(#[from] GridError),
    /// A mass operation failed.
    #[error(transparent)]
    Mass(#[from] MassError),
    /// The caller's observation source failed (reading a file, decoding, ...).
    #[error("observation source failed")]
    Source(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// Forward + backward smoothing could not write or read back one of its
    /// spilled checkpoints ([`crate::filter_sequence_spilled`]).
    #[error("{}: smoothing checkpoint I/O", path.display())]
    Checkpoint {
        /// The checkpoint file or folder.
        path: std::path::PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::testing::assert_each_cause_once;

    #[test]
    fn each_cause_is_printed_once() {
        let grid_io = GridError::Io {
            path: "m.npy".into(),
            source: std::io::Error::other("disk"),
        };
        for e in [
            BgmapError::from(grid_io),
            BgmapError::from(MassError::TotalConflict),
            BgmapError::from(GridError::from(MassError::TotalConflict)),
            BgmapError::Source(Box::new(std::io::Error::other("unplugged"))),
            BgmapError::Checkpoint {
                path: "spill/b000001.bin".into(),
                source: std::io::Error::other("disk full"),
            },
        ] {
            assert_each_cause_once(&e);
        }
        let src = BgmapError::Source(Box::new(std::io::Error::other("unplugged")));
        assert_eq!(
            std::error::Error::source(&src).unwrap().to_string(),
            "unplugged"
        );
    }
}
