//! Key frames that used to break the interpolation (issue 15): a NaN key
//! time, and keys closer together than the time tolerance.

use cogrid_eval::interpolate::{interpolate_frames, interpolate_times, TIME_TOLERANCE};
use cogrid_eval::truth::TruthBox;
use cogrid_eval::EvalError;
use proptest::prelude::*;

fn key(frame: u64, time: f64, x: f64, class: &str) -> TruthBox {
    TruthBox {
        frame,
        time,
        id: 7,
        class: class.into(),
        x,
        y: 0.0,
        heading: 0.0,
        length: 4.0,
        width: 2.0,
        moving: true,
    }
}

#[test]
fn nan_key_time_is_a_typed_error_naming_the_key() {
    let cases: [Vec<TruthBox>; 3] = [
        vec![key(0, f64::NAN, 0.0, "car")],
        vec![key(0, 0.0, 0.0, "car"), key(5, f64::NAN, 1.0, "car")],
        vec![key(3, f64::NAN, 0.0, "car"), key(9, 0.9, 1.0, "car")],
    ];
    for keys in &cases {
        let bad = keys.iter().position(|k| k.time.is_nan()).unwrap();
        for t in [-1.0, 0.0, 0.3, 0.9, 2.0] {
            let e = interpolate_times(keys, &[(1, t)]).unwrap_err();
            assert!(matches!(e, EvalError::NonFinite { .. }), "{e}");
            let msg = e.to_string();
            assert!(msg.contains(&format!("key {bad}")), "{msg}");
            assert!(msg.contains("id 7") && msg.contains("time"), "{msg}");
        }
    }
    // other non-finite key fields are refused the same way, by time and by frame
    let mut k = key(0, 0.0, 0.0, "car");
    k.x = f64::INFINITY;
    let keys = [k, key(10, 1.0, 1.0, "car")];
    let e = interpolate_times(&keys, &[(5, 0.5)]).unwrap_err();
    assert!(e.to_string().contains("x of key 0"), "{e}");
    let e = interpolate_frames(&keys, 0..10).unwrap_err();
    assert!(e.to_string().contains("x of key 0"), "{e}");
}

#[test]
fn keys_a_nanosecond_apart_keep_their_own_boxes() {
    for t0 in [0.0, 1.0, 1234.5] {
        let t1 = t0 + 1e-9;
        let keys = [key(10, t0, 0.0, "car"), key(11, t1, 1.0, "truck")];
        let seq = interpolate_times(&keys, &[(10, t0), (11, t1)]).unwrap();
        assert_eq!(seq.at(10)[0].x, 0.0, "t0 = {t0}");
        assert_eq!(seq.at(11)[0].x, 1.0, "t0 = {t0}");
        assert_eq!(seq.at(11)[0].class, "truck", "t0 = {t0}");
        // a time nearer the second key (within the tolerance) takes the second key
        let seq = interpolate_times(&keys, &[(12, t1 + 1e-10)]).unwrap();
        assert_eq!(seq.at(12)[0].class, "truck", "t0 = {t0}");
        let seq = interpolate_times(&keys, &[(12, t0 - 1e-10)]).unwrap();
        assert_eq!(seq.at(12)[0].class, "car", "t0 = {t0}");
    }
    // three keys inside one tolerance: each exact time gets its own key
    let keys = [
        key(0, 0.0, 0.0, "a"),
        key(1, 1e-9, 1.0, "b"),
        key(2, 2e-9, 2.0, "c"),
    ];
    let seq = interpolate_times(&keys, &[(0, 0.0), (1, 1e-9), (2, 2e-9)]).unwrap();
    for (f, class) in [(0, "a"), (1, "b"), (2, "c")] {
        assert_eq!(seq.at(f)[0].class, class);
        assert_eq!(seq.at(f)[0].x, f as f64);
    }
}

#[test]
fn keys_far_apart_still_snap_within_the_tolerance() {
    let keys = [key(0, 0.0, 0.0, "car"), key(29, 29.0 * 0.1, 29.0, "car")];
    let seq = interpolate_times(&keys, &[(29, 2.9), (30, 2.9 + 2.0 * TIME_TOLERANCE)]).unwrap();
    assert_eq!(seq.at(29)[0].x, 29.0);
    assert!(seq.at(30).is_empty());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Whatever the spacing, a frame at a key's exact time gets that key, and
    /// a frame between two keys gets a box between them.
    #[test]
    fn prop_exact_key_times_get_their_key(
        t0 in -1e3f64..1e3,
        gaps in prop::collection::vec(1e-12f64..1e-5, 1..6),
        w in 0.0f64..1.0,
    ) {
        let mut times = vec![t0];
        for g in &gaps {
            let next = times.last().unwrap() + g;
            prop_assume!(next > *times.last().unwrap());
            times.push(next);
        }
        let keys: Vec<TruthBox> = times
            .iter()
            .enumerate()
            .map(|(i, &t)| key(i as u64, t, i as f64, &format!("k{i}")))
            .collect();
        let frames: Vec<(u64, f64)> = times.iter().enumerate().map(|(i, &t)| (i as u64, t)).collect();
        let seq = interpolate_times(&keys, &frames).unwrap();
        for (i, _) in times.iter().enumerate() {
            let b = &seq.at(i as u64)[0];
            prop_assert_eq!(b.x, i as f64);
            prop_assert_eq!(&b.class, &format!("k{i}"));
        }
        // between the first two keys: x within [0, 1]
        let t = times[0] + w * (times[1] - times[0]);
        let seq = interpolate_times(&keys, &[(99, t)]).unwrap();
        let x = seq.at(99)[0].x;
        prop_assert!((0.0..=1.0).contains(&x), "x = {}", x);
    }
}
