//! Ground-truth files, key-frame interpolation, region of interest and the protocol.

use std::f64::consts::PI;
use std::io::Write;

use cogrid_eval::interpolate::{interpolate_frames, interpolate_times, wrap_angle};
use cogrid_eval::truth::{
    parse_csv, parse_json, parse_static_csv, read, read_static_csv, TruthBox, TruthSequence,
};
use cogrid_eval::{EvalError, Object, Protocol, Roi, RoiMode};
use cogrid_grid::Extent;
use proptest::prelude::*;

const HEADER: &str = "frame,time,id,class,x,y,heading,length,width,moving";

fn key(id: u64, frame: u64, x: f64, y: f64, heading: f64) -> TruthBox {
    TruthBox {
        frame,
        time: frame as f64 * 0.1,
        id,
        class: "car".into(),
        x,
        y,
        heading,
        length: 4.0,
        width: 2.0,
        moving: true,
    }
}

#[test]
fn csv_round_trip_and_flexible_fields() {
    let text = format!(
        "# simulator output\n{HEADER}\n0,0.0,3,car,1.5,-2.0,0.25,4.5,1.8,1\n\n1, 0.1 ,3,car,1.6,-2.0,0.25,4.5,1.8,true\n2,0.2,4,pedestrian,0,0,0,0.5,0.5,false\n"
    );
    let b = parse_csv(&text, "boxes.csv".as_ref()).unwrap();
    assert_eq!(b.len(), 3);
    assert_eq!(
        b[0],
        TruthBox {
            frame: 0,
            time: 0.0,
            id: 3,
            class: "car".into(),
            x: 1.5,
            y: -2.0,
            heading: 0.25,
            length: 4.5,
            width: 1.8,
            moving: true
        }
    );
    assert_eq!(b[1].time, 0.1);
    assert!(b[1].moving && !b[2].moving);
    // columns in another order, and an extra column
    let text =
        "id,frame,x,y,time,class,heading,length,width,moving,extra\n7,5,1,2,0.5,car,0,4,2,0,zzz\n";
    let b = parse_csv(text, "k.csv".as_ref()).unwrap();
    assert_eq!(
        (b[0].id, b[0].frame, b[0].x, b[0].moving),
        (7, 5, 1.0, false)
    );
}

#[test]
fn csv_errors_name_file_and_line() {
    let bad = |body: &str| -> String {
        let text = format!("{HEADER}\n0,0,1,car,0,0,0,4,2,1\n{body}\n");
        parse_csv(&text, "truth/boxes.csv".as_ref())
            .unwrap_err()
            .to_string()
    };
    let e = bad("1,0.1,1,car,NaN,0,0,4,2,1");
    assert!(
        e.starts_with("truth/boxes.csv:3:") && e.contains("x is not finite"),
        "{e}"
    );
    let e = bad("1,0.1,1,car,abc,0,0,4,2,1");
    assert!(
        e.contains(":3:") && e.contains("`abc` is not a number"),
        "{e}"
    );
    let e = bad("1,0.1,-1,car,0,0,0,4,2,1");
    assert!(e.contains("not an unsigned integer"), "{e}");
    let e = bad("1,0.1,1,car,0,0,0,4,2,maybe");
    assert!(e.contains("moving `maybe`"), "{e}");
    let e = bad("1,0.1,1,car,0,0");
    assert!(e.contains("6 fields"), "{e}");
    let e = bad("1,0.1,1,car,0,0,0,-4,2,1");
    assert!(e.contains("negative box size"), "{e}");
    let e = parse_csv("frame,time,id\n", "x.csv".as_ref())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("x.csv:1:") && e.contains("lacks column `class`"),
        "{e}"
    );
    assert!(matches!(
        parse_csv("", "e.csv".as_ref()),
        Err(EvalError::Parse { line: 0, .. })
    ));
}

#[test]
fn files_csv_and_json() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("keyframes.csv");
    let mut f = std::fs::File::create(&csv).unwrap();
    writeln!(
        f,
        "{HEADER}\n0,0,1,car,0,0,0,4,2,1\n10,1,1,car,10,0,0,4,2,1"
    )
    .unwrap();
    drop(f);
    let boxes = read(&csv).unwrap();
    assert_eq!(boxes.len(), 2);
    let json = dir.path().join("boxes.json");
    std::fs::write(&json, serde_json::to_string(&boxes).unwrap()).unwrap();
    assert_eq!(read(&json).unwrap(), boxes);
    let wrapped = format!("{{\"boxes\": {}}}", serde_json::to_string(&boxes).unwrap());
    assert_eq!(parse_json(&wrapped, "w.json".as_ref()).unwrap(), boxes);
    let e = parse_json("[{\"frame\": 1}]", "bad.json".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("bad.json:"), "{e}");
    let missing = dir.path().join("nope.csv");
    let e = read(&missing).unwrap_err();
    assert!(
        matches!(e, EvalError::Io { .. }) && e.to_string().contains("nope.csv"),
        "{e}"
    );
}

#[test]
fn static_objects_csv() {
    let text = "id,class,x,y,heading,length,width,present_from,present_to\n\
                12,car,-31.25,7.5,1.5707963267948966,4.4,1.8,0,50\n\
                13,car,5,5,0,4.4,1.8,12.5,30\n";
    let s = parse_static_csv(text, "truth/static_objects.csv".as_ref()).unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!((s[0].id, s[0].x, s[0].duration()), (12, -31.25, 50.0));
    assert_eq!(s[1].duration(), 17.5);
    let bad = "id,class,x,y,heading,length,width,present_from,present_to\n1,car,inf,0,0,1,1,0,1\n";
    let e = parse_static_csv(bad, "s.csv".as_ref())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("s.csv:2:") && e.contains("not finite"), "{e}");
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("static_objects.csv");
    std::fs::write(&p, text).unwrap();
    assert_eq!(read_static_csv(&p).unwrap(), s);
}

#[test]
fn interpolation_linear_and_bounded() {
    let keys = [
        key(1, 0, 0.0, 0.0, 0.0),
        key(1, 10, 10.0, -5.0, 1.0),
        key(2, 5, 3.0, 3.0, 0.0),
        key(2, 7, 5.0, 3.0, 0.0),
    ];
    let seq = interpolate_frames(&keys, 0..=20).unwrap();
    let at = |f: u64, id: u64| seq.at(f).iter().find(|b| b.id == id).cloned();
    let b = at(4, 1).unwrap();
    assert!((b.x - 4.0).abs() < 1e-12 && (b.y + 2.0).abs() < 1e-12);
    assert!((b.heading - 0.4).abs() < 1e-12);
    assert!((b.time - 0.4).abs() < 1e-12);
    assert_eq!(b.frame, 4);
    // key frames are returned unchanged
    assert_eq!(at(10, 1).unwrap(), keys[1]);
    // no extrapolation: object 2 exists on frames 5..=7 only, object 1 on 0..=10
    assert!(at(4, 2).is_none() && at(8, 2).is_none());
    assert_eq!(at(6, 2).unwrap().x, 4.0);
    assert!(at(11, 1).is_none());
    assert_eq!(seq.at(6).len(), 2);
    assert!(seq.at(15).is_empty());
    assert_eq!(seq.len(), 11 + 3);
}

#[test]
fn heading_takes_the_shorter_arc() {
    // from +170° to −170°: through ±180°, not through 0
    let a = 170f64.to_radians();
    let keys = [key(1, 0, 0.0, 0.0, a), key(1, 2, 0.0, 0.0, -a)];
    let seq = interpolate_frames(&keys, [1]).unwrap();
    let h = seq.at(1)[0].heading;
    assert!((h.abs() - PI).abs() < 1e-12, "{h}");
    // from −10° to +10° through 0
    let keys = [key(1, 0, 0.0, 0.0, -0.1745), key(1, 2, 0.0, 0.0, 0.1745)];
    assert!(
        interpolate_frames(&keys, [1]).unwrap().at(1)[0]
            .heading
            .abs()
            < 1e-12
    );
    // a key heading outside (−π, π] still interpolates along the shorter arc
    let keys = [
        key(1, 0, 0.0, 0.0, 0.0),
        key(1, 2, 0.0, 0.0, 2.0 * PI + 0.2),
    ];
    assert!((interpolate_frames(&keys, [1]).unwrap().at(1)[0].heading - 0.1).abs() < 1e-12);
}

#[test]
fn interpolation_by_time_and_errors() {
    let keys = [key(1, 0, 0.0, 0.0, 0.0), key(1, 10, 10.0, 0.0, 0.0)];
    // irregular frame times: frame 3 at t = 0.5 s lies halfway
    let seq = interpolate_times(&keys, &[(3, 0.5), (4, 1.5)]).unwrap();
    assert_eq!(seq.at(3)[0].x, 5.0);
    assert_eq!(seq.at(3)[0].time, 0.5);
    assert!(seq.at(4).is_empty());
    assert!(matches!(
        interpolate_times(&keys, &[(3, f64::NAN)]),
        Err(EvalError::NonFinite { .. })
    ));
    // two keys of one object at one frame
    let dup = [key(1, 0, 0.0, 0.0, 0.0), key(1, 0, 1.0, 0.0, 0.0)];
    assert!(matches!(
        interpolate_frames(&dup, 0..2),
        Err(EvalError::DuplicateBox { id: 1, frame: 0 })
    ));
    assert!(matches!(
        TruthSequence::from_boxes(dup),
        Err(EvalError::DuplicateBox { .. })
    ));
    // no key at all: empty truth
    assert!(interpolate_frames(&[], 0..10).unwrap().is_empty());
}

#[test]
fn roi_polygon() {
    // an L-shaped (concave) region
    let roi =
        Roi::parse(r#"{"polygon": [[0,0],[10,0],[10,4],[4,4],[4,10],[0,10],[0,0]]}"#).unwrap();
    assert_eq!(roi.polygon().len(), 6); // closing vertex dropped
    assert!(roi.contains(2.0, 8.0));
    assert!(roi.contains(8.0, 2.0));
    assert!(!roi.contains(8.0, 8.0)); // the notch
    assert!(roi.contains(4.0, 7.0)); // on an inner edge
    assert!(roi.contains(10.0, 0.0)); // a vertex
    assert!(!roi.contains(-0.001, 5.0));
    assert!(!roi.contains(f64::NAN, 5.0));
    // bad polygons
    assert!(matches!(
        Roi::new(vec![[0.0, 0.0], [1.0, 0.0]]),
        Err(EvalError::BadRoi { .. })
    ));
    assert!(Roi::new(vec![[0.0, 0.0], [1.0, f64::NAN], [1.0, 1.0]]).is_err());
    assert!(Roi::parse(r#"{"poly": []}"#).is_err());
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("roi.json");
    std::fs::write(&p, r#"{"polygon": [[0,0],[1,0]]}"#).unwrap();
    let e = Roi::read(&p).unwrap_err().to_string();
    assert!(e.contains("roi.json") && e.contains("at least 3"), "{e}");
    std::fs::write(&p, r#"{"polygon": [[0,0],[1,0],[1,1]]}"#).unwrap();
    assert!(Roi::read(&p).unwrap().contains(0.9, 0.1));
}

fn obj(x: f64, y: f64) -> Object {
    Object {
        x,
        y,
        cells: 4,
        extent: Extent {
            min_x: x,
            min_y: y,
            max_x: x,
            max_y: y,
        },
    }
}

#[test]
fn protocol_roi_modes_and_empty_roi() {
    let roi = Roi::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]).unwrap();
    let truth =
        TruthSequence::from_boxes([key(1, 0, 5.0, 5.0, 0.0), key(2, 0, 20.0, 5.0, 0.0)]).unwrap();
    // an object inside matching truth 1, one outside next to truth 2
    let objects = [obj(5.5, 5.0), obj(20.5, 5.0)];
    let frames = [(0u64, &objects[..])];
    let both = Protocol {
        roi: Some(roi.clone()),
        ..Protocol::default()
    };
    let r = both.evaluate(frames, &truth).unwrap();
    assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (1, 0, 0));
    // objects only: truth 2 (outside) still counts and is missed
    let only = Protocol {
        roi: Some(roi.clone()),
        roi_mode: RoiMode::ObjectsOnly,
        ..Protocol::default()
    };
    let r = only.evaluate(frames, &truth).unwrap();
    assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (1, 0, 1));
    // no ROI: everything counts
    let r = Protocol::default().evaluate(frames, &truth).unwrap();
    assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (2, 0, 0));
    // an ROI that holds nothing: all counts 0, scores 1 by convention
    let far = Roi::new(vec![[100.0, 100.0], [101.0, 100.0], [101.0, 101.0]]).unwrap();
    let r = Protocol {
        roi: Some(far),
        ..Protocol::default()
    }
    .evaluate(frames, &truth)
    .unwrap();
    assert_eq!((r.total.tp, r.total.fp, r.total.fn_), (0, 0, 0));
    assert_eq!(
        (r.total.precision, r.total.recall, r.total.f1),
        (1.0, 1.0, 1.0)
    );
    // a frame without truth: objects are false positives
    let r = both.evaluate([(3u64, &objects[..])], &truth).unwrap();
    assert_eq!((r.total.tp, r.total.fp), (0, 1));
    // NaN object centre: typed error naming the frame, with or without an ROI
    let bad = [obj(f64::NAN, 1.0)];
    let e = Protocol::default()
        .evaluate([(9u64, &bad[..])], &truth)
        .unwrap_err();
    assert!(e.to_string().contains("frame 9"), "{e}");
    let e = both.evaluate([(9u64, &bad[..])], &truth).unwrap_err();
    assert!(matches!(e, EvalError::NonFinite { .. }), "{e}");

    // bare centres, e.g. static map objects against static truth as one frame
    // ROI on both sides drops truth (60, 0): (9, 9) is the one miss; objects only: two
    for (p, fn_) in [(&both, 1), (&only, 2)] {
        let mut acc = p.accumulator().unwrap();
        p.add_points(
            &mut acc,
            0,
            &[[1.0, 1.0], [50.0, 50.0]],
            &[[1.5, 1.0], [9.0, 9.0], [60.0, 0.0]],
        )
        .unwrap();
        assert_eq!(acc.counts(), cogrid_eval::Counts { tp: 1, fp: 0, fn_ });
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn prop_wrap_angle(a in -100.0f64..100.0) {
        let w = wrap_angle(a);
        prop_assert!(w > -PI && w <= PI);
        let k = ((a - w) / (2.0 * PI)).round();
        prop_assert!((a - w - k * 2.0 * PI).abs() < 1e-9);
    }

    #[test]
    fn prop_interpolated_centre_on_segment(x0 in -50.0f64..50.0, y0 in -50.0f64..50.0, x1 in -50.0f64..50.0, y1 in -50.0f64..50.0, h0 in -3.1f64..3.1, h1 in -3.1f64..3.1, f in 0u64..=10) {
        let keys = [key(1, 0, x0, y0, h0), key(1, 10, x1, y1, h1)];
        let b = interpolate_frames(&keys, [f]).unwrap().at(f)[0].clone();
        let w = f as f64 / 10.0;
        prop_assert!((b.x - (x0 + w * (x1 - x0))).abs() < 1e-9);
        prop_assert!((b.y - (y0 + w * (y1 - y0))).abs() < 1e-9);
        // heading moves monotonically along the shorter arc
        let total = wrap_angle(h1 - h0);
        prop_assert!(wrap_angle(b.heading - h0 - w * total).abs() < 1e-9);
    }

    #[test]
    fn prop_convex_roi_contains_what_a_box_test_contains(x in -2.0f64..12.0, y in -2.0f64..12.0) {
        let roi = Roi::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]).unwrap();
        prop_assert_eq!(roi.contains(x, y), (0.0..=10.0).contains(&x) && (0.0..=10.0).contains(&y));
    }
}
