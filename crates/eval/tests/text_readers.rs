//! The text readers (issue 15): numbers read back bit for bit, a leading
//! UTF-8 byte-order mark, and JSON boxes with a missing field.

use cogrid_eval::truth::{
    parse_csv, parse_json, parse_static_csv, read, read_json, read_static_csv, TruthBox,
};
use cogrid_eval::{EvalError, Roi};
use proptest::prelude::*;

const HEADER: &str = "frame,time,id,class,x,y,heading,length,width,moving";
const BOM: &str = "\u{feff}";

fn boxed(time: f64, x: f64, y: f64, heading: f64, length: f64, width: f64) -> TruthBox {
    TruthBox {
        frame: 3,
        time,
        id: 7,
        class: "car".into(),
        x,
        y,
        heading,
        length,
        width,
        moving: true,
    }
}

#[test]
fn a_leading_bom_is_skipped_by_every_reader() {
    let csv = format!("{HEADER}\n0,0.0,1,car,1.5,-2.0,0.25,4.5,1.8,1\n");
    let plain = parse_csv(&csv, "b.csv".as_ref()).unwrap();
    assert_eq!(
        parse_csv(&format!("{BOM}{csv}"), "b.csv".as_ref()).unwrap(),
        plain
    );
    let stat = "id,class,x,y,heading,length,width,present_from,present_to\n\
                9,car,3.0,4.0,0.0,4.5,1.8,0.0,50.0\n";
    let plain_static = parse_static_csv(stat, "s.csv".as_ref()).unwrap();
    assert_eq!(
        parse_static_csv(&format!("{BOM}{stat}"), "s.csv".as_ref()).unwrap(),
        plain_static
    );
    let json = serde_json::to_string(&plain).unwrap();
    assert_eq!(
        parse_json(&format!("{BOM}{json}"), "b.json".as_ref()).unwrap(),
        plain
    );
    let roi = r#"{"polygon": [[0,0],[1,0],[1,1]]}"#;
    assert_eq!(
        Roi::parse(&format!("{BOM}{roi}")).unwrap(),
        Roi::parse(roi).unwrap()
    );
    // and from files
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, format!("{BOM}{text}")).unwrap();
        p
    };
    assert_eq!(read(write("boxes.csv", &csv)).unwrap(), plain);
    assert_eq!(read(write("boxes.json", &json)).unwrap(), plain);
    assert_eq!(read_json(write("other.json", &json)).unwrap(), plain);
    assert_eq!(
        read_static_csv(write("static.csv", stat)).unwrap(),
        plain_static
    );
    assert!(Roi::read(write("roi.json", roi))
        .unwrap()
        .contains(0.9, 0.1));
    // a BOM anywhere else is still not a header name
    let e = parse_csv(&format!("\n{BOM}{csv}"), "b.csv".as_ref()).unwrap_err();
    assert!(e.to_string().contains("lacks column `frame`"), "{e}");
}

#[test]
fn a_missing_json_field_names_the_file_the_box_and_the_field() {
    let good = serde_json::to_value(boxed(0.3, 1.0, 2.0, 0.0, 4.5, 1.8)).unwrap();
    let mut missing = good.clone();
    missing.as_object_mut().unwrap().remove("time");
    let list = serde_json::Value::Array(vec![good.clone(), good.clone(), missing.clone()]);
    // the same box twice is fine for the reader: the sequence checks duplicates
    for text in [
        list.to_string(),
        serde_json::json!({ "boxes": list }).to_string(),
    ] {
        let e = parse_json(&text, "truth/keyframes.json".as_ref()).unwrap_err();
        let msg = e.to_string();
        for part in ["truth/keyframes.json", "box 2", "frame 3", "id 7", "`time`"] {
            assert!(msg.contains(part), "`{part}` not in: {msg}");
        }
        assert!(msg.contains("missing field"), "{msg}");
    }
    // a box without frame and id is still named by its index
    let bare = serde_json::json!([{ "x": 1.0 }]).to_string();
    let msg = parse_json(&bare, "b.json".as_ref())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("b.json") && msg.contains("box 0"), "{msg}");
    assert!(msg.contains("missing field `frame`"), "{msg}");
    // a field of the wrong type is named too
    let mut wrong = good.clone();
    wrong["x"] = serde_json::json!("left");
    let msg = parse_json(
        &serde_json::json!([good, wrong]).to_string(),
        "w.json".as_ref(),
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("w.json") && msg.contains("box 1") && msg.contains("`x`"),
        "{msg}"
    );
    // not a list of boxes at all
    let msg = parse_json(r#"{"frames": []}"#, "n.json".as_ref())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("n.json") && msg.contains("boxes"), "{msg}");
    // syntax errors keep their line
    let e = parse_json("[\n{\"frame\": 1,,}]", "s.json".as_ref()).unwrap_err();
    assert!(matches!(e, EvalError::Parse { line: 2, .. }), "{e}");
}

/// Finite doubles of every kind: normal, subnormal, zero, both signs.
fn finite() -> impl Strategy<Value = f64> {
    use prop::num::f64::{NEGATIVE, NORMAL, POSITIVE, SUBNORMAL, ZERO};
    POSITIVE | NEGATIVE | NORMAL | SUBNORMAL | ZERO
}

/// A decimal string: up to 25 significant digits, an optional fraction and exponent.
fn decimal() -> impl Strategy<Value = String> {
    (
        any::<bool>(),
        "[1-9][0-9]{0,24}",
        prop::option::of("[0-9]{1,20}"),
        prop::option::of(-340i32..320),
    )
        .prop_map(|(neg, int, frac, exp)| {
            let mut s = String::new();
            if neg {
                s.push('-');
            }
            s.push_str(&int);
            if let Some(f) = frac {
                s.push('.');
                s.push_str(&f);
            }
            if let Some(e) = exp {
                s.push_str(&format!("e{e}"));
            }
            s
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn prop_json_numbers_round_trip_bit_for_bit(
        time in finite(), x in finite(), y in finite(), heading in finite(),
        length in finite(), width in finite(),
    ) {
        let b = boxed(time, x, y, heading, length.abs(), width.abs());
        let text = serde_json::to_string(&vec![b.clone()]).unwrap();
        let back = parse_json(&text, "r.json".as_ref()).unwrap();
        let bits = |b: &TruthBox| [b.time, b.x, b.y, b.heading, b.length, b.width].map(f64::to_bits);
        prop_assert_eq!(bits(&back[0]), bits(&b), "{}", text);
        let roi = Roi::new(vec![[x, y], [x + 1.0, y], [x, y + 1.0]]);
        if let Ok(roi) = roi {
            let text = format!("{{\"polygon\": {}}}", serde_json::to_string(roi.polygon()).unwrap());
            prop_assert_eq!(Roi::parse(&text).unwrap(), roi);
        }
    }

    #[test]
    fn prop_json_decimals_agree_with_str_parse(s in decimal()) {
        let expect: f64 = s.parse().unwrap();
        prop_assume!(expect.is_finite());
        let text = format!(
            r#"[{{"frame": 0, "time": {s}, "id": 1, "class": "car", "x": {s}, "y": 0,
                 "heading": 0, "length": 4, "width": 2, "moving": false}}]"#
        );
        let back = parse_json(&text, "d.json".as_ref()).unwrap();
        prop_assert_eq!(back[0].time.to_bits(), expect.to_bits(), "{}", s);
        prop_assert_eq!(back[0].x.to_bits(), expect.to_bits(), "{}", s);
    }
}
