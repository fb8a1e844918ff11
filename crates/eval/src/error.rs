//! Typed errors of the evaluation crate: bad parameters, bad input, bad files.

use std::path::{Path, PathBuf};

/// What went wrong while extracting objects or scoring them.
#[derive(Debug, thiserror::Error)]
pub enum EvalError {
    /// A parameter is out of its domain (for example `eps ≤ 0` or a NaN gate).
    #[error("invalid parameter {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Why it was rejected.
        reason: String,
    },
    /// A coordinate (or another number of the input) is NaN or infinite.
    #[error("non-finite {what}: {value}")]
    NonFinite {
        /// What the value is (e.g. "x of detection 3 in frame 12").
        what: String,
        /// The offending value.
        value: f64,
    },
    /// A cell outside its grid.
    #[error("cell ({col}, {row}) is outside the {width}×{height} grid")]
    CellOutsideGrid {
        /// Column.
        col: usize,
        /// Row.
        row: usize,
        /// Grid width (columns).
        width: usize,
        /// Grid height (rows).
        height: usize,
    },
    /// Two rasters that must share a geometry do not.
    #[error("geometry mismatch: {0}")]
    GeometryMismatch(String),
    /// A truth raster holds a code other than 0..=4.
    #[error("unknown truth code {code} at cell ({col}, {row})")]
    UnknownTruthCode {
        /// The code found.
        code: u8,
        /// Column.
        col: usize,
        /// Row.
        row: usize,
    },
    /// The same id appears twice in one frame (truth or hypotheses).
    #[error("id {id} appears twice in frame {frame} ({side})")]
    DuplicateId {
        /// The frame.
        frame: u64,
        /// The repeated id.
        id: u64,
        /// "truth" or "hypotheses".
        side: &'static str,
    },
    /// Two key frames (or boxes) of one object at the same frame.
    #[error("object {id} has two boxes at frame {frame}")]
    DuplicateBox {
        /// The object id.
        id: u64,
        /// The frame.
        frame: u64,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A line of a text file is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file (or `<memory>` for in-memory text).
        path: PathBuf,
        /// 1-based line number (0 when the error concerns the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A region of interest is not a usable polygon.
    #[error("bad region of interest{}: {reason}", path.as_ref().map(|p| format!(" in {}", p.display())).unwrap_or_default())]
    BadRoi {
        /// The file, when the polygon came from one.
        path: Option<PathBuf>,
        /// Why it was rejected.
        reason: String,
    },
}

impl EvalError {
    pub(crate) fn param(name: &'static str, reason: impl Into<String>) -> Self {
        EvalError::InvalidParameter {
            name,
            reason: reason.into(),
        }
    }
}

/// Checks that a value is finite, naming it otherwise.
pub(crate) fn finite(value: f64, what: impl FnOnce() -> String) -> Result<f64, EvalError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(EvalError::NonFinite {
            what: what(),
            value,
        })
    }
}

/// Reads a whole text file, naming it in the error.
pub(crate) fn read_text(path: &Path) -> Result<String, EvalError> {
    std::fs::read_to_string(path).map_err(|source| EvalError::Io {
        path: path.to_path_buf(),
        source,
    })
}
