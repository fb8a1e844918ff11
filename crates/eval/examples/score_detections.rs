//! Scoring detections against truth the paper's way: per frame, a gated
//! Hungarian assignment of centres (2 m gate), then precision, recall and F1
//! over the summed counts. A frame without truth or detections has no score,
//! not 1.000 (`Counts::checked_*`).
//!
//! Run: `cargo run --release -p cogrid-eval --example score_detections`

use cogrid_eval::{DetectionAccumulator, Gate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut acc = DetectionAccumulator::new(Gate::default())?;
    // frame 0: two cars, both found (one 0.4 m off)
    acc.add_frame(0, &[[0.0, 0.0], [10.0, 3.0]], &[[0.4, 0.0], [10.0, 3.1]])?;
    // frame 1: one car missed, one ghost 6 m away from anything
    acc.add_frame(1, &[[1.0, 0.0], [11.0, 3.0]], &[[1.2, 0.1], [20.0, -5.0]])?;
    // frame 2: nothing there, nothing detected
    let empty = *acc.add_frame(2, &[], &[])?;
    let r = acc.finish();
    let t = r.total;
    println!(
        "TP {} FP {} FN {}: precision {:.3}, recall {:.3}, F1 {:.3}",
        t.tp, t.fp, t.fn_, t.precision, t.recall, t.f1
    );
    println!(
        "frame 2 alone: precision {:?} (no detection, so no score)",
        empty.scores.counts().checked_precision()
    );
    assert_eq!((t.tp, t.fp, t.fn_), (3, 1, 1));
    Ok(())
}
