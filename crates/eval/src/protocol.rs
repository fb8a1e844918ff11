//! The paper's object-wise protocol in one place: objects and truth of each
//! frame, the region of interest, the gate, then detection metrics.

use crate::assign::check_points;
use crate::truth::{TruthBox, TruthSequence};
use crate::{DetectionAccumulator, DetectionReport, EvalError, Gate, Object, Roi, RoiMode};

/// Settings of the object-wise evaluation (defaults: no ROI, gate 2 m inclusive).
///
/// ```
/// use cogrid_eval::{Object, Protocol, Roi};
/// use cogrid_eval::truth::TruthSequence;
/// use cogrid_grid::Extent;
/// let roi = Roi::new(vec![[0.0, 0.0], [20.0, 0.0], [20.0, 20.0], [0.0, 20.0]]).unwrap();
/// let p = Protocol { roi: Some(roi), ..Protocol::default() };
/// let obj = |x, y| Object { x, y, cells: 10, extent: Extent { min_x: x, min_y: y, max_x: x, max_y: y } };
/// let mut acc = p.accumulator().unwrap();
/// // the object at (30, 5) is outside the ROI: ignored, not a false positive
/// p.add_frame(&mut acc, 0, &[obj(5.0, 5.0), obj(30.0, 5.0)], &[]).unwrap();
/// assert_eq!(acc.counts().fp, 1);
/// ```
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Protocol {
    /// Region of interest; `None` keeps everything.
    pub roi: Option<Roi>,
    /// What the ROI filters.
    pub roi_mode: RoiMode,
    /// Association gate.
    pub gate: Gate,
}

impl Protocol {
    /// A fresh accumulator with this protocol's gate.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] on a bad gate.
    pub fn accumulator(&self) -> Result<DetectionAccumulator, EvalError> {
        DetectionAccumulator::new(self.gate)
    }

    /// Filters one frame by the ROI and adds it to `acc`.
    ///
    /// # Errors
    ///
    /// [`EvalError::NonFinite`] (naming the frame) on a non-finite object or truth
    /// centre, inside the ROI or not.
    pub fn add_frame(
        &self,
        acc: &mut DetectionAccumulator,
        frame: u64,
        objects: &[Object],
        truth: &[TruthBox],
    ) -> Result<(), EvalError> {
        self.add_frame_ignoring(acc, frame, objects, truth, &[])
    }

    /// As [`Protocol::add_frame`], with "don't care" truth `ignored` (see
    /// [`DetectionAccumulator::add_frame_ignoring`]); the ROI filters it as it
    /// filters the truth.
    ///
    /// # Errors
    ///
    /// As [`Protocol::add_frame`].
    pub fn add_frame_ignoring(
        &self,
        acc: &mut DetectionAccumulator,
        frame: u64,
        objects: &[Object],
        truth: &[TruthBox],
        ignored: &[TruthBox],
    ) -> Result<(), EvalError> {
        let centres = |b: &[TruthBox]| b.iter().map(|b| [b.x, b.y]).collect::<Vec<_>>();
        let objects: Vec<[f64; 2]> = objects.iter().map(|o| [o.x, o.y]).collect();
        self.add_points_ignoring(acc, frame, &objects, &centres(truth), &centres(ignored))
    }

    /// As [`Protocol::add_frame`], for bare centres (ENU m): e.g. static objects
    /// of a background map against static truth, as one "frame".
    ///
    /// # Errors
    ///
    /// As [`Protocol::add_frame`].
    pub fn add_points(
        &self,
        acc: &mut DetectionAccumulator,
        frame: u64,
        objects: &[[f64; 2]],
        truth: &[[f64; 2]],
    ) -> Result<(), EvalError> {
        self.add_points_ignoring(acc, frame, objects, truth, &[])
    }

    /// As [`Protocol::add_points`], with "don't care" truth `ignored`.
    ///
    /// # Errors
    ///
    /// As [`Protocol::add_frame`].
    pub fn add_points_ignoring(
        &self,
        acc: &mut DetectionAccumulator,
        frame: u64,
        objects: &[[f64; 2]],
        truth: &[[f64; 2]],
        ignored: &[[f64; 2]],
    ) -> Result<(), EvalError> {
        // check before filtering: a NaN is never inside an ROI, and must not vanish silently
        check_points(objects, "object", Some(frame))?;
        check_points(truth, "truth", Some(frame))?;
        check_points(ignored, "ignored truth", Some(frame))?;
        let inside = |p: &&[f64; 2]| self.roi.as_ref().is_none_or(|r| r.contains(p[0], p[1]));
        let objects: Vec<[f64; 2]> = objects.iter().filter(inside).copied().collect();
        let keep = |t: &[[f64; 2]]| -> Vec<[f64; 2]> {
            match self.roi_mode {
                RoiMode::Both => t.iter().filter(inside).copied().collect(),
                RoiMode::ObjectsOnly => t.to_vec(),
            }
        };
        acc.add_frame_ignoring(frame, &keep(truth), &keep(ignored), &objects)?;
        Ok(())
    }

    /// Evaluates `(frame, objects)` pairs against the truth of those frames.
    ///
    /// Only the frames given are evaluated (pass an empty list for a frame
    /// without objects); truth at other frames is not looked at.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] on a bad gate, [`EvalError::NonFinite`] on a non-finite
    /// centre (naming the frame).
    pub fn evaluate<'a>(
        &self,
        frames: impl IntoIterator<Item = (u64, &'a [Object])>,
        truth: &TruthSequence,
    ) -> Result<DetectionReport, EvalError> {
        let mut acc = self.accumulator()?;
        for (f, objects) in frames {
            self.add_frame(&mut acc, f, objects, truth.at(f))?;
        }
        Ok(acc.finish())
    }
}
