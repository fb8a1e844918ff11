//! Detection metrics: TP / FP / FN per frame from the gated assignment,
//! summed over frames, then precision, recall and F1.
//!
//! Zero denominators: a score whose denominator is 0 had no chance to be
//! wrong, and is 1. So with no detection precision is 1; with no truth recall
//! is 1; with neither, F1 is 1 (otherwise F1 = 2TP / (2TP + FP + FN) is 0
//! whenever TP = 0). Counts are always given beside the scores.

use crate::assign::{assign, check_points, Gate};
use crate::EvalError;

/// Summed association counts.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Counts {
    /// True positives: matched pairs.
    pub tp: usize,
    /// False positives: unmatched detections.
    pub fp: usize,
    /// False negatives: unmatched truth.
    #[serde(rename = "fn")]
    pub fn_: usize,
}

fn ratio(num: usize, den: usize) -> f64 {
    if den == 0 {
        1.0
    } else {
        num as f64 / den as f64
    }
}

impl Counts {
    /// TP / (TP + FP); 1 when there is no detection.
    ///
    /// ```
    /// use cogrid_eval::Counts;
    /// let c = Counts { tp: 95, fp: 5, fn_: 3 };
    /// assert_eq!(c.precision(), 0.95);
    /// assert!((c.recall() - 95.0 / 98.0).abs() < 1e-12);
    /// assert!((c.f1() - 190.0 / 198.0).abs() < 1e-12);
    /// ```
    pub fn precision(&self) -> f64 {
        ratio(self.tp, self.tp + self.fp)
    }

    /// TP / (TP + FN); 1 when there is no truth.
    pub fn recall(&self) -> f64 {
        ratio(self.tp, self.tp + self.fn_)
    }

    /// 2TP / (2TP + FP + FN); 1 when there is neither truth nor detection.
    pub fn f1(&self) -> f64 {
        ratio(2 * self.tp, 2 * self.tp + self.fp + self.fn_)
    }
}

impl Counts {
    /// TP / (TP + FP), `None` when there is no detection (0/0 is no score).
    ///
    /// ```
    /// use cogrid_eval::Counts;
    /// assert_eq!(Counts { tp: 0, fp: 0, fn_: 4 }.checked_precision(), None);
    /// assert_eq!(Counts { tp: 1, fp: 1, fn_: 4 }.checked_precision(), Some(0.5));
    /// ```
    pub fn checked_precision(&self) -> Option<f64> {
        (self.tp + self.fp > 0).then(|| self.precision())
    }

    /// TP / (TP + FN), `None` when there is no truth.
    pub fn checked_recall(&self) -> Option<f64> {
        (self.tp + self.fn_ > 0).then(|| self.recall())
    }

    /// 2TP / (2TP + FP + FN), `None` when there is neither truth nor detection.
    pub fn checked_f1(&self) -> Option<f64> {
        (self.tp + self.fp + self.fn_ > 0).then(|| self.f1())
    }

    /// Which scores are undefined, each with the reason in words.
    pub fn undefined(&self) -> Vec<(&'static str, &'static str)> {
        let mut u = Vec::new();
        if self.checked_precision().is_none() {
            u.push(("precision", "no detection"));
        }
        if self.checked_recall().is_none() {
            u.push(("recall", "no truth"));
        }
        if self.checked_f1().is_none() {
            u.push(("f1", "neither truth nor detection"));
        }
        u
    }
}

impl core::ops::AddAssign for Counts {
    fn add_assign(&mut self, o: Counts) {
        self.tp += o.tp;
        self.fp += o.fp;
        self.fn_ += o.fn_;
    }
}

/// Counts with their scores, ready to serialise.
///
/// The `f64` scores follow [`Counts`] (1 on 0/0, so sums and comparisons stay
/// total); serialised, an undefined score is `null` and an `undefined` object
/// gives each such score's reason, so no report shows 1.000 for nothing.
///
/// ```
/// use cogrid_eval::{DetectionAccumulator, Gate};
/// let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
/// acc.add_frame(0, &[], &[]).unwrap();
/// let json = serde_json::to_value(acc.finish().total).unwrap();
/// assert!(json["precision"].is_null());
/// assert_eq!(json["undefined"]["recall"], "no truth");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scores {
    /// True positives.
    pub tp: usize,
    /// False positives.
    pub fp: usize,
    /// False negatives.
    pub fn_: usize,
    /// See [`Counts::precision`].
    pub precision: f64,
    /// See [`Counts::recall`].
    pub recall: f64,
    /// See [`Counts::f1`].
    pub f1: f64,
    /// Mean distance of the matched pairs (m), `None` without matches.
    pub mean_distance: Option<f64>,
}

impl serde::Serialize for Scores {
    fn serialize<S: serde::Serializer>(&self, ser: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let c = self.counts();
        let undefined = c.undefined();
        let fields = if undefined.is_empty() { 7 } else { 8 };
        let mut st = ser.serialize_struct("Scores", fields)?;
        st.serialize_field("tp", &self.tp)?;
        st.serialize_field("fp", &self.fp)?;
        st.serialize_field("fn", &self.fn_)?;
        st.serialize_field("precision", &c.checked_precision())?;
        st.serialize_field("recall", &c.checked_recall())?;
        st.serialize_field("f1", &c.checked_f1())?;
        st.serialize_field("mean_distance", &self.mean_distance)?;
        if !undefined.is_empty() {
            let map: std::collections::BTreeMap<_, _> = undefined.into_iter().collect();
            st.serialize_field("undefined", &map)?;
        }
        st.end()
    }
}

impl Scores {
    /// The counts behind the scores.
    pub fn counts(&self) -> Counts {
        Counts {
            tp: self.tp,
            fp: self.fp,
            fn_: self.fn_,
        }
    }

    fn new(c: Counts, distance_sum: f64) -> Scores {
        Scores {
            tp: c.tp,
            fp: c.fp,
            fn_: c.fn_,
            precision: c.precision(),
            recall: c.recall(),
            f1: c.f1(),
            mean_distance: (c.tp > 0).then(|| distance_sum / c.tp as f64),
        }
    }
}

/// One row of the per-frame table.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct FrameRow {
    /// Frame index.
    pub frame: u64,
    /// Truth positions evaluated.
    pub truth: usize,
    /// Detections evaluated (those matched to ignored truth included).
    pub detections: usize,
    /// Detections matched to ignored truth: neither true nor false positives.
    pub ignored: usize,
    /// Counts and scores of this frame alone.
    #[serde(flatten)]
    pub scores: Scores,
}

/// Per-frame table and the totals over all frames (counts summed, then scored).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DetectionReport {
    /// The gate used.
    pub gate: Gate,
    /// One row per frame, in the order given.
    pub frames: Vec<FrameRow>,
    /// Counts summed over frames, and their scores.
    pub total: Scores,
}

/// Accumulates frames one at a time (the pipeline's streaming form of [`evaluate_detections`]).
///
/// ```
/// use cogrid_eval::{DetectionAccumulator, Gate};
/// let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
/// acc.add_frame(0, &[[0.0, 0.0]], &[[0.5, 0.0]]).unwrap();
/// acc.add_frame(1, &[[0.0, 0.0]], &[]).unwrap();
/// let r = acc.finish();
/// assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (1, 0, 1));
/// assert_eq!(r.total.recall, 0.5);
/// ```
#[derive(Debug, Clone)]
pub struct DetectionAccumulator {
    gate: Gate,
    rows: Vec<FrameRow>,
    total: Counts,
    distance_sum: f64,
}

impl DetectionAccumulator {
    /// An empty accumulator.
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] on a bad gate (see [`Gate::validate`](crate::Gate::validate)).
    pub fn new(gate: Gate) -> Result<Self, EvalError> {
        gate.validate_matching()?;
        Ok(DetectionAccumulator {
            gate,
            rows: Vec::new(),
            total: Counts::default(),
            distance_sum: 0.0,
        })
    }

    /// Scores one frame and adds it to the totals.
    ///
    /// # Errors
    ///
    /// [`EvalError::NonFinite`] (naming the frame) on a non-finite position.
    pub fn add_frame(
        &mut self,
        frame: u64,
        truth: &[[f64; 2]],
        detections: &[[f64; 2]],
    ) -> Result<&FrameRow, EvalError> {
        self.add_frame_ignoring(frame, truth, &[], detections)
    }

    /// As [`DetectionAccumulator::add_frame`], with "don't care" truth: objects
    /// that may or may not be detected (KITTI's DontCare). The assignment runs
    /// on `truth` and `ignored` together; a detection matched to an ignored
    /// object counts for nothing, an unmatched ignored object is no false
    /// negative. So an object detected near both a real and an ignored one is
    /// still matched by distance, never dropped beforehand.
    ///
    /// # Errors
    ///
    /// As [`DetectionAccumulator::add_frame`].
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_eval::{DetectionAccumulator, Gate};
    /// let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
    /// // truth at 0, an ignored parked car at 10; detections at 0.3, 10.4 and 30
    /// let row = acc.add_frame_ignoring(0, &[[0.0, 0.0]], &[[10.0, 0.0]],
    ///     &[[0.3, 0.0], [10.4, 0.0], [30.0, 0.0]]).unwrap();
    /// assert_eq!((row.scores.tp, row.scores.fp, row.scores.fn_, row.ignored), (1, 1, 0, 1));
    /// ```
    #[allow(
        clippy::missing_panics_doc,
        reason = "the `expect` reads the row pushed just before"
    )]
    pub fn add_frame_ignoring(
        &mut self,
        frame: u64,
        truth: &[[f64; 2]],
        ignored: &[[f64; 2]],
        detections: &[[f64; 2]],
    ) -> Result<&FrameRow, EvalError> {
        check_points(truth, "truth", Some(frame))?;
        check_points(ignored, "ignored truth", Some(frame))?;
        check_points(detections, "detection", Some(frame))?;
        let all: Vec<[f64; 2]> = truth.iter().chain(ignored).copied().collect();
        let a = assign(&all, detections, self.gate)?;
        let real = |t: usize| t < truth.len();
        let matched_real = a.matches.iter().filter(|m| real(m.truth));
        let c = Counts {
            tp: matched_real.clone().count(),
            fp: a.unmatched_detections.len(),
            fn_: a.unmatched_truth.iter().filter(|&&t| real(t)).count(),
        };
        let dsum: f64 = matched_real.map(|m| m.distance).sum();
        self.total += c;
        self.distance_sum += dsum;
        self.rows.push(FrameRow {
            frame,
            truth: truth.len(),
            detections: detections.len(),
            ignored: a.matches.len() - c.tp,
            scores: Scores::new(c, dsum),
        });
        Ok(self.rows.last().expect("just pushed"))
    }

    /// The counts so far.
    pub fn counts(&self) -> Counts {
        self.total
    }

    /// The report.
    pub fn finish(self) -> DetectionReport {
        DetectionReport {
            gate: self.gate,
            frames: self.rows,
            total: Scores::new(self.total, self.distance_sum),
        }
    }
}

/// Scores a sequence of `(frame, truth positions, detected positions)`.
///
/// # Errors
///
/// [`EvalError::InvalidParameter`] on a bad gate, [`EvalError::NonFinite`] on a non-finite
/// position (naming the frame).
pub fn evaluate_detections<'a>(
    frames: impl IntoIterator<Item = (u64, &'a [[f64; 2]], &'a [[f64; 2]])>,
    gate: Gate,
) -> Result<DetectionReport, EvalError> {
    let mut acc = DetectionAccumulator::new(gate)?;
    for (f, t, d) in frames {
        acc.add_frame(f, t, d)?;
    }
    Ok(acc.finish())
}
