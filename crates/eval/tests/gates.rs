//! Gates (issue 15): `Gate::validate` refuses every gate some metric refuses,
//! so a run checked at its start cannot fail in HOTA at its end.

use cogrid_eval::{
    assign, clear_mot, evaluate_detections, hota, identity, DetectionAccumulator, EvalError, Gate,
    Protocol, Tracked, TrackingFrame,
};
use proptest::prelude::*;

fn frames() -> Vec<TrackingFrame> {
    (0..4)
        .map(|f| TrackingFrame {
            frame: f,
            truth: vec![Tracked::new(1, f as f64, 0.0), Tracked::new(2, 5.0, 5.0)],
            hypotheses: vec![Tracked::new(10, f as f64 + 0.3, 0.1)],
        })
        .collect()
}

/// Every metric entry point of the crate on a small sequence; `Err` names the first refusal.
fn run_all(gate: Gate) -> Vec<(&'static str, Result<(), EvalError>)> {
    let fr = frames();
    let truth = [[0.0, 0.0], [5.0, 5.0]];
    let dets = [[0.3, 0.1]];
    let det_frames = [(0u64, &truth[..], &dets[..])];
    let protocol = Protocol {
        gate,
        ..Protocol::default()
    };
    vec![
        ("assign", assign(&truth, &dets, gate).map(drop)),
        ("accumulator", DetectionAccumulator::new(gate).map(drop)),
        (
            "evaluate_detections",
            evaluate_detections(det_frames, gate).map(drop),
        ),
        ("protocol", protocol.accumulator().map(drop)),
        (
            "protocol.evaluate",
            protocol.evaluate([], &Default::default()).map(drop),
        ),
        ("clear_mot", clear_mot(&fr, gate).map(drop)),
        ("identity", identity(&fr, gate).map(drop)),
        ("hota", hota(&fr, gate.distance).map(drop)),
    ]
}

#[test]
fn validate_refuses_every_gate_a_metric_refuses() {
    let bad = [
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        -1.0,
        -f64::MIN_POSITIVE,
    ];
    for distance in bad {
        for inclusive in [true, false] {
            let gate = Gate {
                distance,
                inclusive,
            };
            let e = gate.validate().unwrap_err();
            assert!(
                matches!(e, EvalError::InvalidParameter { name: "gate", .. }),
                "{e}"
            );
            let msg = e.to_string();
            assert!(
                msg.contains("gate") && msg.contains("finite") && msg.contains("> 0"),
                "{msg}"
            );
            // no entry point panics; at least HOTA refuses it
            let results = run_all(gate);
            assert!(results.iter().any(|(_, r)| r.is_err()), "{distance}");
        }
    }
}

#[test]
fn assignment_alone_keeps_its_wider_domain() {
    // an infinite gate is "no gate" for the assignment and CLEAR MOT / IDF1
    let far = assign(&[[0.0, 0.0]], &[[1e6, 0.0]], Gate::new(f64::INFINITY)).unwrap();
    assert_eq!(far.matches.len(), 1);
    assert!(clear_mot(&frames(), Gate::new(f64::INFINITY)).is_ok());
    assert!(assign(&[], &[], Gate::new(0.0)).is_ok());
    // NaN and negative gates stay refused everywhere
    for d in [f64::NAN, -1.0] {
        for (name, r) in run_all(Gate::new(d)) {
            assert!(r.is_err(), "{name} accepted gate {d}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// A gate `validate` accepts is accepted by every metric.
    #[test]
    fn prop_a_valid_gate_passes_every_metric(
        distance in prop_oneof![
            prop::num::f64::POSITIVE | prop::num::f64::NEGATIVE | prop::num::f64::ZERO,
            prop::num::f64::ANY,
            1e-300f64..1e300,
        ],
        inclusive in any::<bool>(),
    ) {
        let gate = Gate { distance, inclusive };
        let all_ok = run_all(gate).iter().all(|(_, r)| r.is_ok());
        if gate.validate().is_ok() {
            for (name, r) in run_all(gate) {
                prop_assert!(r.is_ok(), "{} refused gate {}: {:?}", name, distance, r);
            }
        }
        prop_assert!(gate.validate().is_err() || all_ok);
    }
}
