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
}

/// Walks `e`'s `source()` chain and fails if a message repeats the text of
/// its cause (so a report printing every cause shows each once).
#[cfg(test)]
pub(crate) fn assert_each_cause_once(e: &dyn std::error::Error) {
    let mut msg = e.to_string();
    let mut cause = e.source();
    let mut depth = 0;
    while let Some(c) = cause {
        let text = c.to_string();
        assert!(!msg.contains(&text), "{msg:?} repeats its cause {text:?}");
        msg = text;
        cause = c.source();
        depth += 1;
    }
    assert!(depth < 16, "cause chain too deep");
}

#[cfg(test)]
mod tests {
    use super::*;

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
