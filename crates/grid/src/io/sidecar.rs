//! The JSON sidecar beside every `.npy` grid: geometry, frame, kind, layer
//! and row order. Unknown fields are rejected.
//!
//! ```json
//! {
//!   "format": "cogrid-grid/1",
//!   "kind": "categorical",
//!   "frame": "ENU",
//!   "units": "m",
//!   "origin": [-10.0, 4.5],
//!   "resolution": 0.5,
//!   "width": 400,
//!   "height": 300,
//!   "row_order": "north_up",
//!   "atoms": ["F", "I", "S", "D"],
//!   "set_order": ["∅", "F", "I", "{F,I}", "S", "...", "Θ"]
//! }
//! ```
//!
//! - `origin` is the ENU position (metres) of the grid's south-west corner.
//! - `row_order`: `north_up` means numpy row 0 is the northernmost grid row
//!   (grid row `height − 1`), so `plt.imshow(np.load(f))` shows north up;
//!   `south_up` means numpy row 0 is grid row 0. cogrid writes `north_up` and
//!   reads both.
//! - `atoms` gives the bit of each atom (F = 1, I = 2, S = 4, D = 8);
//!   `set_order[k]` names the focal set whose bits are `k`. In a dense file
//!   (`H×W×16` float32) it is layer `k`; in a categorical or map file (`H×W`
//!   uint8) it is the meaning of value `k`. Map files hold the refined Θ sets
//!   of Θ_M (P is stored as 9 = {F,D}).

use std::path::{Path, PathBuf};

use dst::FocalSet;
use serde::{Deserialize, Serialize};

use crate::{GridError, GridGeometry};

/// The format tag written in every sidecar.
pub const FORMAT: &str = "cogrid-grid/1";

/// What an `.npy` grid holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum GridKind {
    /// `H×W` uint8 focal-set bits (binary masses).
    Categorical,
    /// `H×W×16` float32 masses, layer `k` = focal set with bits `k`.
    Dense,
    /// `H×W` uint8 refined map sets of Θ_M = {P, I, S}.
    Map,
}

/// Which grid row numpy row 0 holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RowOrder {
    /// numpy row 0 = northernmost grid row (picture order). Written by cogrid.
    NorthUp,
    /// numpy row 0 = grid row 0 (south).
    SouthUp,
}

/// The sidecar's content (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sidecar {
    /// Always [`FORMAT`].
    pub format: String,
    /// What the array holds.
    pub kind: GridKind,
    /// Always `"ENU"`.
    pub frame: String,
    /// Always `"m"`.
    pub units: String,
    /// ENU `[x, y]` of the south-west corner (m).
    pub origin: [f64; 2],
    /// Cell side (m).
    pub resolution: f64,
    /// Columns (numpy axis 1).
    pub width: usize,
    /// Rows (numpy axis 0).
    pub height: usize,
    /// Which grid row numpy row 0 is.
    pub row_order: RowOrder,
    /// Atom names in bit order.
    pub atoms: Vec<String>,
    /// Focal-set names in bit order (layers or values).
    pub set_order: Vec<String>,
}

fn atoms() -> Vec<String> {
    ["F", "I", "S", "D"].map(String::from).to_vec()
}

fn set_order() -> Vec<String> {
    FocalSet::subsets().map(|s| s.to_string()).collect()
}

impl Sidecar {
    /// The sidecar cogrid writes for a grid of `kind` on `g` (north up).
    pub fn new(kind: GridKind, g: &GridGeometry) -> Self {
        Sidecar {
            format: FORMAT.into(),
            kind,
            frame: "ENU".into(),
            units: "m".into(),
            origin: [g.origin_x, g.origin_y],
            resolution: g.resolution,
            width: g.width,
            height: g.height,
            row_order: RowOrder::NorthUp,
            atoms: atoms(),
            set_order: set_order(),
        }
    }

    /// The geometry it describes.
    ///
    /// # Errors
    ///
    /// [`GridError::BadGeometry`] if the recorded origin or resolution is not valid.
    pub fn geometry(&self) -> Result<GridGeometry, GridError> {
        GridGeometry::new(
            self.origin[0],
            self.origin[1],
            self.resolution,
            self.width,
            self.height,
        )
    }

    /// Reads and checks a sidecar.
    ///
    /// # Errors
    ///
    /// [`GridError::Io`] if the file cannot be read; [`GridError::BadFile`] naming
    /// `path` for unknown fields, another format, frame, units, atom or set order, or
    /// a bad geometry.
    pub fn read(path: &Path) -> Result<Sidecar, GridError> {
        let text = std::fs::read_to_string(path).map_err(|e| GridError::io(path, e))?;
        let s: Sidecar = serde_json::from_str(&text)
            .map_err(|e| GridError::bad_file(path, format!("sidecar: {e}")))?;
        let bad = |r: String| Err(GridError::bad_file(path, r));
        if s.format != FORMAT {
            return bad(format!("format '{}', expected '{FORMAT}'", s.format));
        }
        if s.frame != "ENU" {
            return bad(format!("frame '{}', expected 'ENU'", s.frame));
        }
        if s.units != "m" {
            return bad(format!("units '{}', expected 'm'", s.units));
        }
        if s.atoms != atoms() || s.set_order != set_order() {
            return bad("atom or set order differs from F=1, I=2, S=4, D=8".into());
        }
        s.geometry()
            .map_err(|e| GridError::bad_file(path, e.to_string()))?;
        Ok(s)
    }

    /// Writes the sidecar atomically (pretty JSON).
    ///
    /// # Errors
    ///
    /// [`GridError::Io`] if the file cannot be written; `path` is then untouched.
    pub fn write(&self, path: &Path) -> Result<(), GridError> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|e| GridError::io(path, std::io::Error::other(e)))?;
        super::atomic::write_atomic(path, |w| {
            use std::io::Write;
            w.write_all(text.as_bytes())?;
            w.write_all(b"\n")
        })
    }
}

/// The sidecar path of an `.npy` grid: the same path with extension `.json`.
pub fn sidecar_path(npy: &Path) -> PathBuf {
    npy.with_extension("json")
}
