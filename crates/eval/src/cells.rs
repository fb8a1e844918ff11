//! Cell-level scores: a confusion matrix, per-class IoU and accuracy of a grid's
//! per-cell decisions against a truth raster.
//!
//! Truth codes (the simulator's): `0` unknown or outside (ignored), `1`
//! passable, `2` immovable, `3` static object, `4` dynamic object; any other
//! code is an error. Predictions are a [`CellClass`] or *undecided* (`None`:
//! ignorance, conflict, or a set like M or O that names no single class).
//! Undecided cells count against accuracy and recall (they are a column of
//! the confusion matrix), never as a false positive of a class.
//!
//! `IoU_c = TP_c / (TP_c + FP_c + FN_c)`, `None` when the class is absent
//! from both truth and prediction; `accuracy = Σ TP_c / cells scored`.

use cogrid_dst_core::{decision, FocalSet, MapMass, MapSet, Mass};
use cogrid_grid::Raster;

use crate::EvalError;

/// A cell class, as in the truth raster.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CellClass {
    /// Passable (road, free ground): truth code 1.
    Passable,
    /// Immovable obstacle (building, pole, trunk): truth code 2.
    Immovable,
    /// Static object (parked car): truth code 3.
    Static,
    /// Dynamic object (moving road user): truth code 4.
    Dynamic,
}

impl CellClass {
    /// The four classes, in code order.
    pub const ALL: [CellClass; 4] = [
        CellClass::Passable,
        CellClass::Immovable,
        CellClass::Static,
        CellClass::Dynamic,
    ];

    /// Row/column index in the confusion matrix (code − 1).
    pub fn index(self) -> usize {
        self as usize
    }

    /// Decodes a truth code: `Ok(None)` for 0.
    ///
    /// # Errors
    ///
    /// [`EvalError::UnknownTruthCode`] for a code above 4 (naming the cell).
    pub fn from_code(code: u8, col: usize, row: usize) -> Result<Option<CellClass>, EvalError> {
        match code {
            0 => Ok(None),
            1..=4 => Ok(Some(CellClass::ALL[code as usize - 1])),
            _ => Err(EvalError::UnknownTruthCode { code, col, row }),
        }
    }

    /// The truth code (1–4).
    pub fn code(self) -> u8 {
        self as u8 + 1
    }
}

/// Decision of a final-grid cell (binary mass): F and P → passable, I, S, D → themselves, else undecided.
///
/// ```
/// use cogrid_eval::cells::{decide_focal, CellClass};
/// use cogrid_dst_core::FocalSet;
/// assert_eq!(decide_focal(&FocalSet::P), Some(CellClass::Passable));
/// assert_eq!(decide_focal(&FocalSet::M), None);
/// ```
pub fn decide_focal(set: &FocalSet) -> Option<CellClass> {
    match *set {
        FocalSet::F | FocalSet::P => Some(CellClass::Passable),
        FocalSet::I => Some(CellClass::Immovable),
        FocalSet::S => Some(CellClass::Static),
        FocalSet::D => Some(CellClass::Dynamic),
        _ => None,
    }
}

/// Decision of a final-grid cell (dense mass): the atom it is mostly (Bel > 0.5), else
/// passable if mostly P, else undecided.
pub fn decide_mass(m: &Mass) -> Option<CellClass> {
    if decision::mostly(m, FocalSet::D) {
        Some(CellClass::Dynamic)
    } else if decision::mostly(m, FocalSet::I) {
        Some(CellClass::Immovable)
    } else if decision::mostly(m, FocalSet::S) {
        Some(CellClass::Static)
    } else if decision::mostly(m, FocalSet::P) {
        Some(CellClass::Passable)
    } else {
        None
    }
}

/// Decision of a background-map cell (map frame): P, I, S → passable, immovable, static.
pub fn decide_map(set: &MapSet) -> Option<CellClass> {
    match *set {
        MapSet::P => Some(CellClass::Passable),
        MapSet::I => Some(CellClass::Immovable),
        MapSet::S => Some(CellClass::Static),
        _ => None,
    }
}

/// Decision of a background-map cell (dense map mass): the singleton with mass > 0.5.
pub fn decide_map_mass(m: &MapMass) -> Option<CellClass> {
    [MapSet::P, MapSet::I, MapSet::S]
        .into_iter()
        .find(|&s| m.get(s) > decision::MOSTLY_THRESHOLD)
        .and_then(|s| decide_map(&s))
}

/// Confusion matrix, IoU and accuracy.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CellScores {
    /// `confusion[truth][predicted]`: rows passable, immovable, static, dynamic;
    /// columns the same plus a fifth, undecided.
    pub confusion: [[u64; 5]; 4],
    /// Cells scored (truth code ≠ 0).
    pub cells: u64,
    /// Per-class IoU, in [`CellClass::ALL`] order; `None` for a class absent from both sides.
    pub iou: [Option<f64>; 4],
    /// Mean of the defined IoUs; `None` if none is.
    pub mean_iou: Option<f64>,
    /// Correct cells / cells scored; `None` with no cell scored.
    pub accuracy: Option<f64>,
    /// Decided cells / cells scored; `None` with no cell scored.
    pub decided: Option<f64>,
}

impl CellScores {
    /// The scores of a confusion matrix (`confusion[truth][predicted]`, as in
    /// [`CellScores::confusion`]), e.g. one summed over several frames.
    ///
    /// ```
    /// use cogrid_eval::cells::CellScores;
    /// let mut c = [[0u64; 5]; 4];
    /// c[0][0] = 3; // passable seen passable
    /// c[0][4] = 1; // passable left undecided
    /// let s = CellScores::from_confusion(c);
    /// assert_eq!((s.cells, s.accuracy, s.decided), (4, Some(0.75), Some(0.75)));
    /// assert_eq!(s.iou[0], Some(0.75));
    /// ```
    pub fn from_confusion(confusion: [[u64; 5]; 4]) -> CellScores {
        let cells: u64 = confusion.iter().flatten().sum();
        let mut iou = [None; 4];
        for c in 0..4 {
            let tp = confusion[c][c];
            let fnc: u64 = confusion[c].iter().sum::<u64>() - tp;
            let fp: u64 = (0..4).map(|t| confusion[t][c]).sum::<u64>() - tp;
            let den = tp + fp + fnc;
            iou[c] = (den > 0).then(|| tp as f64 / den as f64);
        }
        let defined: Vec<f64> = iou.iter().flatten().copied().collect();
        let correct: u64 = (0..4).map(|c| confusion[c][c]).sum();
        let undecided: u64 = (0..4).map(|t| confusion[t][4]).sum();
        CellScores {
            confusion,
            cells,
            iou,
            mean_iou: (!defined.is_empty())
                .then(|| defined.iter().sum::<f64>() / defined.len() as f64),
            accuracy: (cells > 0).then(|| correct as f64 / cells as f64),
            decided: (cells > 0).then(|| (cells - undecided) as f64 / cells as f64),
        }
    }

    /// The IoU of one class.
    pub fn iou_of(&self, c: CellClass) -> Option<f64> {
        self.iou[c.index()]
    }
}

/// Scores `pred` against `truth` cell by cell; both rasters must share one geometry.
///
/// # Errors
///
/// [`EvalError::GeometryMismatch`] if the rasters do not share one geometry,
/// [`EvalError::UnknownTruthCode`] on a truth code above 4.
///
/// # Examples
///
/// ```
/// use cogrid_eval::cells::{decide_focal, score_cells, CellClass};
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{GridGeometry, Raster};
/// let g = GridGeometry::new(0.0, 0.0, 1.0, 4, 1).unwrap();
/// let truth = Raster::from_vec(g, vec![1u8, 1, 4, 0]).unwrap();
/// let pred = Raster::from_vec(g, vec![FocalSet::F, FocalSet::D, FocalSet::D, FocalSet::I]).unwrap();
/// let s = score_cells(&truth, &pred, decide_focal).unwrap();
/// assert_eq!(s.cells, 3); // the code-0 cell is ignored
/// assert_eq!(s.iou_of(CellClass::Dynamic), Some(0.5));
/// assert_eq!(s.accuracy, Some(2.0 / 3.0));
/// ```
pub fn score_cells<T>(
    truth: &Raster<u8>,
    pred: &Raster<T>,
    decide: impl Fn(&T) -> Option<CellClass>,
) -> Result<CellScores, EvalError> {
    score_with(truth, pred, decide, false)
}

/// Scores a background map: as [`score_cells`], but truth *dynamic* counts as
/// passable (a map has no moving objects; the ground under them is passable).
///
/// # Errors
///
/// As [`score_cells`].
pub fn score_background_map<T>(
    truth: &Raster<u8>,
    map: &Raster<T>,
    decide: impl Fn(&T) -> Option<CellClass>,
) -> Result<CellScores, EvalError> {
    score_with(truth, map, decide, true)
}

fn score_with<T>(
    truth: &Raster<u8>,
    pred: &Raster<T>,
    decide: impl Fn(&T) -> Option<CellClass>,
    dynamic_as_passable: bool,
) -> Result<CellScores, EvalError> {
    if truth.geometry() != pred.geometry() {
        return Err(EvalError::GeometryMismatch(format!(
            "truth {:?} vs prediction {:?}",
            truth.geometry(),
            pred.geometry()
        )));
    }
    let mut confusion = [[0u64; 5]; 4];
    let w = truth.width().max(1);
    for (k, (&code, p)) in truth.cells().iter().zip(pred.cells()).enumerate() {
        let Some(mut t) = CellClass::from_code(code, k % w, k / w)? else {
            continue;
        };
        if dynamic_as_passable && t == CellClass::Dynamic {
            t = CellClass::Passable;
        }
        let col = decide(p).map_or(4, CellClass::index);
        confusion[t.index()][col] += 1;
    }
    Ok(CellScores::from_confusion(confusion))
}
