//! Typed errors of the evaluation crate: bad parameters, bad input, bad files.

use std::path::{Path, PathBuf};

/// What went wrong while extracting objects or scoring them.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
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
    /// A file could not be read (the reason is the source).
    #[error("cannot read {path}")]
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
    /// A box of a JSON truth file is unusable. JSON has no line per box: the
    /// box is named by its index in the list (and its frame and id when it
    /// has them).
    ///
    /// ```
    /// use cogrid_eval::{truth::parse_json, EvalError};
    /// let e = parse_json(r#"[{"frame": 1, "id": 3, "x": "left"}]"#, "t.json".as_ref()).unwrap_err();
    /// assert!(matches!(e, EvalError::BadBox { index: 0, frame: Some(1), id: Some(3), .. }));
    /// assert_eq!(e.to_string(), "t.json: box 0 (frame 1, id 3): missing field `time`");
    /// ```
    #[error("{}: box {index}{}: {problem}", path.display(), box_names(*frame, *id))]
    BadBox {
        /// The file (or the name given to in-memory text).
        path: PathBuf,
        /// 0-based index of the box in the file's list.
        index: usize,
        /// The box's frame, if it has a readable one.
        frame: Option<u64>,
        /// The box's id, if it has a readable one.
        id: Option<u64>,
        /// What is wrong, naming the field (e.g. "missing field `time`").
        problem: String,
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

/// " (frame 3, id 7)", " (frame 3)", " (id 7)" or "".
fn box_names(frame: Option<u64>, id: Option<u64>) -> String {
    match (frame, id) {
        (Some(f), Some(i)) => format!(" (frame {f}, id {i})"),
        (Some(f), None) => format!(" (frame {f})"),
        (None, Some(i)) => format!(" (id {i})"),
        (None, None) => String::new(),
    }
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

/// Reads a whole text file, naming it in the error (the parsers skip a
/// leading byte-order mark: [`strip_bom`]).
pub(crate) fn read_text(path: &Path) -> Result<String, EvalError> {
    std::fs::read_to_string(path).map_err(|source| EvalError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// The UTF-8 byte-order mark some editors write at the start of a file.
const BOM: char = '\u{feff}';

/// The text without a leading byte-order mark.
pub(crate) fn strip_bom(text: &str) -> &str {
    text.strip_prefix(BOM).unwrap_or(text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::testing::assert_each_cause_once;

    #[test]
    fn each_cause_is_printed_once() {
        let io = EvalError::Io {
            path: "truth/keyframes.csv".into(),
            source: std::io::Error::other("gone"),
        };
        assert_each_cause_once(&io);
        assert!(std::error::Error::source(&io).is_some());
        assert!(io.to_string().contains("keyframes.csv"));
    }
}
