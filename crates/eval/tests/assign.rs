//! Gated assignment and detection metrics: hand cases, edge cases, laws.

use cogrid_eval::{
    assign, distance, evaluate_detections, Counts, DetectionAccumulator, EvalError, Gate,
};
use proptest::prelude::*;

/// Minimum-distance assignment without a gate, then pairs beyond the gate
/// dropped: the "post-filtering" the issue warns against.
fn post_filtered(truth: &[[f64; 2]], dets: &[[f64; 2]], gate: f64) -> usize {
    let cost: Vec<f64> = truth
        .iter()
        .flat_map(|t| dets.iter().map(move |d| distance(*t, *d)))
        .collect();
    let (r, c) = lsap::solve(truth.len(), dets.len(), &cost, false).unwrap();
    r.iter()
        .zip(&c)
        .filter(|(&i, &j)| distance(truth[i], dets[j]) <= gate)
        .count()
}

#[test]
fn post_filtering_loses_a_true_positive_that_the_gated_assignment_keeps() {
    // Gate 2 m, two truths, two detections, costs
    //   a = t0–d0 = 0.2 (allowed)    b = t0–d1 = 1.95 (allowed)
    //   c = t1–d0 = 1.8 (allowed)    e = t1–d1 = hypot(2, 1.95) = 2.79 (forbidden)
    // Unconstrained minimum sum: a + e = 2.99 < b + c = 3.75, so it pairs
    // t0–d0 and t1–d1, and dropping t1–d1 afterwards leaves 1 TP. Forbidding
    // e inside the assignment gives t0–d1 + t1–d0: 2 TP.
    let truth = [[0.0, 0.0], [2.0, 0.0]];
    let dets = [[0.2, 0.0], [0.0, 1.95]];
    let g = Gate::default();
    assert!(g.allows(distance(truth[0], dets[1])));
    assert!(g.allows(distance(truth[1], dets[0])));
    assert!(!g.allows(distance(truth[1], dets[1])));
    assert_eq!(
        post_filtered(&truth, &dets, 2.0),
        1,
        "post-filtering keeps only t0–d0"
    );
    let a = assign(&truth, &dets, g).unwrap();
    assert_eq!(a.matches.len(), 2, "the gated assignment keeps both");
    assert_eq!((a.matches[0].truth, a.matches[0].detection), (0, 1));
    assert_eq!((a.matches[1].truth, a.matches[1].detection), (1, 0));
    assert!(a.unmatched_truth.is_empty() && a.unmatched_detections.is_empty());
}

#[test]
fn inclusive_and_exclusive_gate() {
    let truth = [[0.0, 0.0]];
    let dets = [[2.0, 0.0]];
    let inc = assign(
        &truth,
        &dets,
        Gate {
            distance: 2.0,
            inclusive: true,
        },
    )
    .unwrap();
    assert_eq!(inc.matches.len(), 1);
    assert_eq!(inc.matches[0].distance, 2.0);
    let exc = assign(
        &truth,
        &dets,
        Gate {
            distance: 2.0,
            inclusive: false,
        },
    )
    .unwrap();
    assert!(exc.matches.is_empty());
    assert_eq!(exc.unmatched_truth, vec![0]);
    assert_eq!(exc.unmatched_detections, vec![0]);
    // no gate at all
    let far = assign(&truth, &[[1e6, 0.0]], Gate::new(f64::INFINITY)).unwrap();
    assert_eq!(far.matches.len(), 1);
}

#[test]
fn minimises_distance_among_maximum_matchings() {
    // both matchings are complete; the cheaper is t0–d1, t1–d0
    let truth = [[0.0, 0.0], [1.0, 0.0]];
    let dets = [[1.1, 0.0], [0.1, 0.0]];
    let a = assign(&truth, &dets, Gate::default()).unwrap();
    assert_eq!((a.matches[0].detection, a.matches[1].detection), (1, 0));
}

#[test]
fn empty_frames_duplicates_and_nan() {
    let g = Gate::default();
    let a = assign(&[], &[[1.0, 1.0]], g).unwrap();
    assert_eq!(a.unmatched_detections, vec![0]);
    let a = assign(&[[1.0, 1.0]], &[], g).unwrap();
    assert_eq!(a.unmatched_truth, vec![0]);
    let a = assign(&[], &[], g).unwrap();
    assert_eq!(a, Default::default());
    // duplicated detections: one matches, the copy is a false positive
    let a = assign(&[[0.0, 0.0]], &[[0.5, 0.0], [0.5, 0.0]], g).unwrap();
    assert_eq!(a.matches.len(), 1);
    assert_eq!(a.unmatched_detections.len(), 1);
    // duplicated truth and detections: both pairs match
    let a = assign(&[[0.0, 0.0], [0.0, 0.0]], &[[0.5, 0.0], [0.5, 0.0]], g).unwrap();
    assert_eq!(a.matches.len(), 2);
    // NaN and infinities are typed errors
    for bad in [f64::NAN, f64::INFINITY] {
        let e = assign(&[[bad, 0.0]], &[[0.0, 0.0]], g).unwrap_err();
        assert!(matches!(e, EvalError::NonFinite { .. }), "{e}");
        let e = assign(&[[0.0, 0.0]], &[[0.0, bad]], g).unwrap_err();
        assert!(e.to_string().contains("detection 0"), "{e}");
    }
    let e = assign(&[], &[], Gate::new(f64::NAN)).unwrap_err();
    assert!(matches!(
        e,
        EvalError::InvalidParameter { name: "gate", .. }
    ));
    assert!(assign(&[], &[], Gate::new(-1.0)).is_err());
}

#[test]
fn detection_counts_by_hand() {
    // frame 0: 2 truth, 2 detections, one within the gate → TP 1, FP 1, FN 1
    // frame 1: no truth, one detection → FP 1
    // frame 2: one truth, no detection → FN 1
    // frame 3: nothing
    let f0t = [[0.0, 0.0], [10.0, 0.0]];
    let f0d = [[0.5, 0.0], [20.0, 0.0]];
    let f1d = [[3.0, 3.0]];
    let f2t = [[1.0, 1.0]];
    let r = evaluate_detections(
        [
            (0, &f0t[..], &f0d[..]),
            (1, &[][..], &f1d[..]),
            (2, &f2t[..], &[][..]),
            (3, &[][..], &[][..]),
        ],
        Gate::default(),
    )
    .unwrap();
    assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (1, 2, 2));
    assert_eq!(r.total.precision, 1.0 / 3.0);
    assert_eq!(r.total.recall, 1.0 / 3.0);
    assert_eq!(r.total.f1, 2.0 / 6.0);
    assert_eq!(r.total.mean_distance, Some(0.5));
    assert_eq!(r.frames.len(), 4);
    // per-frame zero-denominator conventions
    assert_eq!(r.frames[1].scores.recall, 1.0); // no truth: nothing missed
    assert_eq!(r.frames[1].scores.precision, 0.0);
    assert_eq!(r.frames[2].scores.precision, 1.0); // no detection: no false claim
    assert_eq!(r.frames[2].scores.f1, 0.0);
    assert_eq!(r.frames[3].scores.f1, 1.0); // nothing at all
    assert_eq!(r.frames[3].scores.mean_distance, None);
    // the table serialises for the pipeline's metrics.json
    let json = serde_json::to_value(&r).unwrap();
    assert_eq!(json["total"]["fn"], 2);
    assert_eq!(json["frames"][0]["tp"], 1);
    assert_eq!(json["gate"]["distance"], 2.0);
}

#[test]
fn paper_figures_as_counts() {
    // the paper's 0.95 / 0.97 / 0.96 from summed counts
    let c = Counts {
        tp: 970,
        fp: 51,
        fn_: 30,
    };
    assert!((c.precision() - 0.95).abs() < 0.005);
    assert!((c.recall() - 0.97).abs() < 0.005);
    assert!((c.f1() - 0.96).abs() < 0.005);
}

#[test]
fn nan_in_a_frame_names_the_frame() {
    let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
    acc.add_frame(0, &[[0.0, 0.0]], &[[0.0, 0.0]]).unwrap();
    let e = acc.add_frame(41, &[[0.0, f64::NAN]], &[]).unwrap_err();
    assert!(e.to_string().contains("frame 41"), "{e}");
    // the failed frame was not counted
    assert_eq!(
        acc.counts(),
        Counts {
            tp: 1,
            fp: 0,
            fn_: 0
        }
    );
}

/// All matchings of a small bipartite graph by brute force: (max size, min cost at that size).
struct Brute<'a> {
    t: &'a [[f64; 2]],
    d: &'a [[f64; 2]],
    g: Gate,
    used: Vec<bool>,
    best: (usize, f64),
}

impl Brute<'_> {
    fn rec(&mut self, i: usize, n: usize, c: f64) {
        if i == self.t.len() {
            if n > self.best.0 || (n == self.best.0 && c < self.best.1) {
                self.best = (n, c);
            }
            return;
        }
        self.rec(i + 1, n, c);
        for j in 0..self.d.len() {
            let dist = distance(self.t[i], self.d[j]);
            if !self.used[j] && self.g.allows(dist) {
                self.used[j] = true;
                self.rec(i + 1, n + 1, c + dist);
                self.used[j] = false;
            }
        }
    }
}

fn brute(t: &[[f64; 2]], d: &[[f64; 2]], g: Gate) -> (usize, f64) {
    let mut b = Brute {
        t,
        d,
        g,
        used: vec![false; d.len()],
        best: (0, 0.0),
    };
    b.rec(0, 0, 0.0);
    b.best
}

fn points(max: usize) -> impl Strategy<Value = Vec<[f64; 2]>> {
    prop::collection::vec(
        (-4.0f64..4.0, -4.0f64..4.0).prop_map(|(x, y)| [x, y]),
        0..max,
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(192))]

    #[test]
    fn prop_assignment_is_optimal_and_gated(t in points(6), d in points(6), gate in 0.5f64..3.0, inclusive in any::<bool>()) {
        let g = Gate { distance: gate, inclusive };
        let a = assign(&t, &d, g).unwrap();
        // never beyond the gate, one-to-one, bookkeeping consistent
        for m in &a.matches {
            prop_assert!(g.allows(m.distance));
            prop_assert_eq!(m.distance, distance(t[m.truth], d[m.detection]));
        }
        prop_assert_eq!(a.matches.len() + a.unmatched_truth.len(), t.len());
        prop_assert_eq!(a.matches.len() + a.unmatched_detections.len(), d.len());
        prop_assert!(a.matches.len() <= t.len().min(d.len()));
        // most matches, then least total distance (brute force)
        let (n, c) = brute(&t, &d, g);
        prop_assert_eq!(a.matches.len(), n);
        let cost: f64 = a.matches.iter().map(|m| m.distance).sum();
        prop_assert!((cost - c).abs() < 1e-9, "cost {} vs brute force {}", cost, c);
    }

    #[test]
    fn prop_scores_in_unit_interval(frames in prop::collection::vec((points(5), points(5)), 0..6)) {
        let r = evaluate_detections(
            frames.iter().enumerate().map(|(k, (t, d))| (k as u64, &t[..], &d[..])),
            Gate::default(),
        ).unwrap();
        let all = r.frames.iter().map(|f| f.scores).chain([r.total]);
        for s in all {
            for v in [s.precision, s.recall, s.f1] {
                prop_assert!((0.0..=1.0).contains(&v));
            }
        }
        let nt: usize = frames.iter().map(|f| f.0.len()).sum();
        let nd: usize = frames.iter().map(|f| f.1.len()).sum();
        prop_assert_eq!(r.total.tp + r.total.fn_, nt);
        prop_assert_eq!(r.total.tp + r.total.fp, nd);
        prop_assert!(r.total.tp <= nt.min(nd));
    }
}

#[test]
fn ignored_truth_is_matched_by_distance_not_dropped_beforehand() {
    // A real car at 0 m and an ignored parked car at 3 m; one detection at
    // 1.4 m (nearer the real car) and one at 2.9 m (on the parked car). The
    // joint assignment pairs real–1.4 and ignored–2.9: 1 TP, nothing else.
    // Dropping detections within the gate of the ignored car first would lose
    // the real car's detection (1.6 m from the parked car): 0 TP, 1 FN.
    let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
    let row = acc
        .add_frame_ignoring(0, &[[0.0, 0.0]], &[[3.0, 0.0]], &[[1.4, 0.0], [2.9, 0.0]])
        .unwrap();
    assert_eq!(
        (row.scores.tp, row.scores.fp, row.scores.fn_, row.ignored),
        (1, 0, 0, 1)
    );
    assert!((row.scores.mean_distance.unwrap() - 1.4).abs() < 1e-12);
    // An ignored object nobody detects is no false negative.
    let row = acc.add_frame_ignoring(1, &[], &[[3.0, 0.0]], &[]).unwrap();
    assert_eq!((row.scores.tp, row.scores.fp, row.scores.fn_), (0, 0, 0));
    let c = acc.counts();
    assert_eq!((c.tp, c.fp, c.fn_), (1, 0, 0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Ignored truth only ever removes errors: every detection is a TP, an FP
    /// or ignored; every real truth a TP or an FN; without ignored truth the
    /// counts are those of `add_frame`; FP and FN never exceed theirs.
    #[test]
    fn prop_ignored_truth_accounting(t in points(5), ig in points(3), d in points(6)) {
        let mut plain = DetectionAccumulator::new(Gate::default()).unwrap();
        let p = *plain.add_frame(0, &t, &d).unwrap();
        let mut acc = DetectionAccumulator::new(Gate::default()).unwrap();
        let r = *acc.add_frame_ignoring(0, &t, &ig, &d).unwrap();
        prop_assert_eq!(r.scores.tp + r.scores.fp + r.ignored, d.len());
        prop_assert_eq!(r.scores.tp + r.scores.fn_, t.len());
        prop_assert!(r.scores.fp <= p.scores.fp);
        prop_assert!(r.ignored <= ig.len());
        let e = *acc.add_frame_ignoring(1, &t, &[], &d).unwrap();
        prop_assert_eq!((e.scores.tp, e.scores.fp, e.scores.fn_, e.ignored), (p.scores.tp, p.scores.fp, p.scores.fn_, 0));
    }
}
