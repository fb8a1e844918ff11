//! The `cogrid` binary end to end on a short simulation (3 s): export →
//! evaluate against itself is perfect, against the exact truth sensible;
//! the printed defaults parse back; bad input gives a plain-words error
//! naming the file and line, and a non-zero exit.

use std::path::Path;
use std::process::{Command, Output};

mod common;

fn cogrid(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cogrid"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}

fn ok(dir: &Path, args: &[&str]) -> String {
    let o = cogrid(dir, args);
    assert!(
        o.status.success(),
        "cogrid {args:?} failed:\n{}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).unwrap()
}

fn failure(dir: &Path, args: &[&str]) -> String {
    let o = cogrid(dir, args);
    assert!(!o.status.success(), "cogrid {args:?} should fail");
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(err.starts_with("error: "), "{err}");
    assert!(
        !err.contains("Os {") && !err.contains("Parse {"),
        "a Debug dump: {err}"
    );
    err
}

fn json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let mut a = args.to_vec();
    a.extend(["--json", "-"]);
    serde_json::from_str(&ok(dir, &a)).unwrap()
}

/// The `metrics.json` a run wrote into `out`.
fn metrics(out: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap()
}

fn num(v: &serde_json::Value, path: &str) -> f64 {
    v.pointer(path)
        .and_then(|x| x.as_f64())
        .unwrap_or_else(|| panic!("{path} missing in {v:#}"))
}

#[test]
fn simulate_run_export_evaluate() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(d, &["simulate", "--duration", "3", "--out", "s"]);
    assert!(d.join("s/truth/boxes.csv").is_file());
    ok(d, &["run", "s", "--out", "o", "--quiet"]);
    assert!(d.join("o/frame_masks.bin").is_file());
    for format in ["kitti", "mot"] {
        let file = ok(d, &["export", "o", "--format", format]);
        let file = file.trim();
        let e = json(d, &["evaluate", "--reference", "o", "--tracker", file]);
        for p in [
            "/detection/precision",
            "/detection/recall",
            "/detection/f1",
            "/clear_mot/mota",
            "/identity/idf1",
            "/hota/hota",
        ] {
            assert!((num(&e, p) - 1.0).abs() < 1e-9, "{format} {p}: {e:#}");
        }
        assert!(e["tracker"]["objects"].as_u64().unwrap() > 0);
        assert!(e["grid_check"]["frames_checked"].as_u64().unwrap() > 0);
        assert_eq!(e["grid_check"]["on_free_space"], 0);
        assert_eq!(e["grid_check"]["uncovered_reference"], 0);
    }
    let e = json(
        d,
        &[
            "evaluate",
            "--reference",
            "s/truth",
            "--tracker",
            "o/tracks_kitti.txt",
        ],
    );
    for p in [
        "/detection/f1",
        "/clear_mot/mota",
        "/identity/idf1",
        "/hota/hota",
    ] {
        let v = num(&e, p);
        assert!(v > 0.0 && v < 1.0, "against truth {p} = {v}");
    }
    // the recording folder itself also names its truth
    let e2 = json(
        d,
        &[
            "evaluate",
            "--reference",
            "s",
            "--tracker",
            "o/tracks_mot.txt",
        ],
    );
    assert_eq!(e2["detection"]["tp"], e["detection"]["tp"]);
}

#[test]
fn printed_defaults_parse_back() {
    let tmp = tempfile::tempdir().unwrap();
    let text = ok(tmp.path(), &["config", "default"]);
    assert_eq!(
        cogrid::PipelineConfig::from_toml_str(&text).unwrap(),
        cogrid::PipelineConfig::default()
    );
    let text = ok(tmp.path(), &["scenario", "default"]);
    assert_eq!(
        cogrid::sim::Scenario::from_toml_str(&text).unwrap(),
        cogrid::sim::Scenario::default()
    );
}

#[test]
fn bad_input_in_plain_words() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::create_dir(d.join("t")).unwrap();
    let header = "frame,time,id,class,x,y,heading,length,width,moving\n";
    std::fs::write(
        d.join("t/boxes.csv"),
        format!("{header}0,0,1,car,1,2,0,4,2,1\n1,0.1,1,car,1.5,2,0,4,2,1\n"),
    )
    .unwrap();
    // a missing tracker file
    let err = failure(
        d,
        &["evaluate", "--reference", "t", "--tracker", "nope.txt"],
    );
    assert!(err.contains("cannot read nope.txt"), "{err}");
    assert!(err.contains("caused by: "), "{err}");
    // a malformed tracker line names file and line
    std::fs::write(
        d.join("bad.txt"),
        "1,1,0,0,4,2,1,1,2,0\n2,1,0,0,four,2,1,1,2,0\n",
    )
    .unwrap();
    let err = failure(
        d,
        &[
            "evaluate",
            "--reference",
            "t",
            "--tracker",
            "bad.txt",
            "--format",
            "mot",
        ],
    );
    assert!(
        err.contains("bad.txt:2: bb_width `four` is not a number"),
        "{err}"
    );
    let err = failure(d, &["simulate", "--scenario", "missing.toml", "--out", "x"]);
    assert!(err.contains("missing.toml"), "{err}");
    let err = failure(
        d,
        &["evaluate", "--reference", "nowhere", "--tracker", "bad.txt"],
    );
    assert!(err.contains("nowhere"), "{err}");
    // the cause is said once
    assert_eq!(err.matches("nowhere").count(), 1, "{err}");
}

#[test]
fn empty_truth_gives_undefined_scores() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    std::fs::create_dir(d.join("t")).unwrap();
    std::fs::write(
        d.join("t/boxes.csv"),
        "frame,time,id,class,x,y,heading,length,width,moving\n",
    )
    .unwrap();
    std::fs::write(d.join("h.txt"), "1,1,0,0,4,2,1,2,1,0\n").unwrap();
    let args = ["evaluate", "--reference", "t", "--tracker", "h.txt"];
    let e = json(d, &args);
    for k in ["precision", "recall", "f1"] {
        assert!(e["detection"][k].is_null(), "{k}: {e:#}");
        assert!(e["undefined"][format!("detection.{k}")].is_string());
    }
    let table = ok(d, &args);
    assert!(table.contains('—') && !table.contains("1.000"), "{table}");
}

/// `cogrid convert` then `cogrid run` on the real KITTI extract and the real
/// Argoverse 2 log: the recording they write runs end to end.
#[test]
fn convert_then_run_on_real_data() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let inputs = [
        (
            "kitti",
            common::data("kitti-odom-00-first6"),
            "6 scans, 745811 points",
        ),
        (
            "av2",
            common::data("av2-sensor-log-adcf7d18/adcf7d18-0510-35b0-a2fa-b4cea13a6d76"),
            "1 scans, 100660 points",
        ),
    ];
    for (format, input, expect) in inputs {
        let Some(input) = input else { continue };
        let rec = dir.join(format);
        let out = ok(
            dir,
            &[
                "convert",
                format,
                input.to_str().unwrap(),
                "--out",
                rec.to_str().unwrap(),
            ],
        );
        assert!(out.contains(expect), "{out}");
        let res = dir.join(format!("{format}_out"));
        let out = ok(
            dir,
            &["run", rec.to_str().unwrap(), "--out", res.to_str().unwrap()],
        );
        assert!(out.contains("outputs in"), "{out}");
        assert!(res.join("tracks.csv").is_file());
        let m = metrics(&res);
        if format == "av2" {
            // The log has no calibration file: the converter's assumption
            // reaches the run's warnings through source.toml's notes.
            let w = m["warnings"].as_array().unwrap();
            assert!(
                w.iter().any(|x| {
                    let x = x.as_str().unwrap();
                    x.contains("assumed") && x.contains("noted when the recording was converted")
                }),
                "{w:?}"
            );
        }
    }
    // A missing input names it, with its cause once.
    let err = failure(dir, &["convert", "kitti", "no/such/sequence", "--out", "x"]);
    assert!(err.contains("no/such/sequence"), "{err}");
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
}

/// A ROS 2 bag with two vehicles (written by the official Python MCAP writer,
/// see `scripts/make_mcap_fixtures.sh`) converts into two source folders that
/// `cogrid run` goes through; the tf gap of one vehicle is warned about.
#[cfg(feature = "mcap")]
#[test]
fn convert_mcap_then_run() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let bag = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/lidar/tests/data/mcap/livox_two_vehicles.mcap"
    );
    let rec = dir.join("rec");
    let o = cogrid(
        dir,
        &[
            "convert",
            "mcap",
            bag,
            "--out",
            rec.to_str().unwrap(),
            "--name",
            "/car2=truck",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8(o.stdout).unwrap();
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        out.contains("car1: 6 scans") && out.contains("truck: 6 scans"),
        "{out}"
    );
    assert!(out.contains("deskew: "), "{out}");
    assert!(
        err.contains("truck: scan 3 is 0.104 s from the nearest pose sample"),
        "{err}"
    );
    for s in ["car1", "truck"] {
        let poses = std::fs::read_to_string(rec.join(s).join("poses.txt")).unwrap();
        assert_eq!(poses.lines().count(), 6);
    }
    let res = dir.join("rec_out");
    let out = ok(
        dir,
        &["run", rec.to_str().unwrap(), "--out", res.to_str().unwrap()],
    );
    assert!(out.contains("outputs in"), "{out}");
    assert!(res.join("metrics.json").is_file());
    // One source name for a bag of two topics is refused, naming the bag.
    let err = failure(
        dir,
        &["convert", "mcap", bag, "--out", "x", "--source", "one"],
    );
    assert!(
        err.contains("livox_two_vehicles.mcap") && err.contains("2 PointCloud2 topics"),
        "{err}"
    );
}

/// A bag's sensor model is guessed from its ring count, and the warning says
/// so and how to choose; `--sensor NAME` chooses (no guess, no warning); an
/// unknown name is refused with the names known.
#[cfg(feature = "mcap")]
#[test]
fn convert_mcap_sensor_guessed_or_given() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    let bag = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/crates/lidar/tests/data/mcap/velodyne_tf.mcap"
    );
    let sensor_of = |rec: &str| {
        let toml = std::fs::read_dir(dir.join(rec))
            .unwrap()
            .map(|e| e.unwrap().path().join("source.toml"))
            .find(|p| p.is_file())
            .unwrap();
        let text = std::fs::read_to_string(toml).unwrap();
        let line = text.lines().find(|l| l.starts_with("sensor")).unwrap();
        line.to_string()
    };
    let o = cogrid(dir, &["convert", "mcap", bag, "--out", "guessed"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(
        err.contains("sensor model hdl64e guessed from the ring count")
            && err.contains("rings 0..=63 (64 beams)")
            && err.contains("--sensor NAME"),
        "{err}"
    );
    assert_eq!(sensor_of("guessed"), r#"sensor = "hdl64e""#);
    let o = cogrid(
        dir,
        &[
            "convert", "mcap", bag, "--out", "given", "--sensor", "VLP32C",
        ],
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8(o.stderr).unwrap();
    assert!(!err.contains("guessed"), "{err}");
    assert_eq!(sensor_of("given"), r#"sensor = "vlp32c""#);
    let err = failure(
        dir,
        &[
            "convert",
            "mcap",
            bag,
            "--out",
            "x",
            "--sensor",
            "lidar9000",
        ],
    );
    assert!(
        err.contains("unknown sensor model `lidar9000`: not one of vlp16, vlp32c"),
        "{err}"
    );
}

/// A run shorter than t_f and a pose that jumps 1 km are warned about, on the
/// console and in `metrics.json` `warnings[]`.
#[test]
fn short_runs_and_pose_jumps_are_warned_about() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(d, &["simulate", "--duration", "1", "--out", "s"]);
    let poses = std::fs::read_dir(d.join("s"))
        .unwrap()
        .map(|e| e.unwrap().path().join("poses.txt"))
        .find(|p| p.is_file())
        .expect("a source folder with poses.txt");
    let text = std::fs::read_to_string(&poses).unwrap();
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let mut v: Vec<f64> = lines[5]
        .split_whitespace()
        .map(|x| x.parse().unwrap())
        .collect();
    v[3] += 1000.0;
    lines[5] = v
        .iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ");
    std::fs::write(&poses, lines.join("\n") + "\n").unwrap();
    let out = ok(d, &["run", "s", "--out", "o"]);
    assert!(
        out.contains("warning: 10 frames, fewer than t_f = 30"),
        "{out}"
    );
    assert!(out.contains("pose jumps"), "{out}");
    let m = metrics(&d.join("o"));
    let w = m["warnings"].as_array().unwrap();
    assert!(
        w.iter().any(|x| x.as_str().unwrap().contains("pose jumps")),
        "{w:?}"
    );
    assert!(
        w.iter().any(|x| x.as_str().unwrap().contains("t_f")),
        "{w:?}"
    );
    // Nothing detected: precision is no score, printed "—" and written null
    // with its reason, never 1.000.
    let total = &m["filters"][0]["dynamic_objects"]["total"];
    assert!(total["precision"].is_null(), "{total:#}");
    assert_eq!(total["undefined"]["precision"], "no detection");
    assert_eq!(total["recall"], 0.0);
    let line = out
        .lines()
        .find(|l| l.contains("cogrid, dynamic, filter Off"))
        .unwrap();
    assert!(line.contains('—') && !line.contains("1.000"), "{line}");
}

/// A recording as users break it: a scan repeated by a stalled driver, a
/// source folder whose `source.toml` was renamed, two folders giving the same
/// source name, a sensor name nobody knows. Each is warned about (console and
/// `metrics.json` `warnings[]`) and the run goes on.
#[test]
fn broken_recordings_are_warned_about() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(d, &["simulate", "--duration", "1", "--out", "s"]);
    let s = d.join("s");
    // vehicle1 stalls: scans 3..=5 repeat scan 2 (labels too).
    for k in 3..=5 {
        for (dir, ext) in [("velodyne", "bin"), ("labels", "label")] {
            std::fs::copy(
                s.join(format!("vehicle1/{dir}/000002.{ext}")),
                s.join(format!("vehicle1/{dir}/{k:06}.{ext}")),
            )
            .unwrap();
        }
    }
    // vehicle3's source.toml renamed: the folder is skipped.
    std::fs::rename(
        s.join("vehicle3/source.toml"),
        s.join("vehicle3/source.toml.bak"),
    )
    .unwrap();
    // vehicle2 calls itself vehicle1, with an unknown sensor.
    let info = s.join("vehicle2/source.toml");
    let text = std::fs::read_to_string(&info).unwrap();
    let text = text
        .replace("name = \"vehicle2\"", "name = \"vehicle1\"")
        .replace("vlp32c", "lidar9000");
    std::fs::write(&info, text).unwrap();

    let out = ok(d, &["run", "s", "--out", "o"]);
    let m = metrics(&d.join("o"));
    let w: Vec<&str> = m["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_str().unwrap())
        .collect();
    let has = |needle: &str| {
        assert!(
            w.iter().any(|x| x.contains(needle)),
            "{needle:?} not in {w:#?}"
        );
        assert!(out.contains(needle), "{needle:?} not printed:\n{out}");
    };
    has("vehicle1: 3 scan(s) from 3 to 5 repeat scan 2 exactly");
    has("vehicle3 skipped: no source.toml, though it holds velodyne, poses.txt, times.txt");
    has("source name \"vehicle1\" is given by 2 folders");
    has("unknown sensor \"lidar9000\"");
    // Only those: the untouched roadside unit is not blamed for anything.
    assert!(!w.iter().any(|x| x.starts_with("roadside")), "{w:#?}");
}

/// Bad values in a recording's files are errors naming the file, the line
/// and the cause: a zero rotation, a pose line of 13 numbers, an empty scan
/// beside its labels.
#[test]
fn bad_recording_files_name_file_line_and_cause() {
    let tmp = tempfile::tempdir().unwrap();
    let d = tmp.path();
    ok(d, &["simulate", "--duration", "1", "--out", "s"]);
    let poses = d.join("s/vehicle1/poses.txt");
    let good = std::fs::read_to_string(&poses).unwrap();
    let edit = |line: usize, f: &dyn Fn(&str) -> String| {
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        lines[line] = f(&lines[line]);
        std::fs::write(&poses, lines.join("\n") + "\n").unwrap();
    };
    edit(2, &|_| "0 0 0 1 0 0 0 2 0 0 0 3".into());
    let err = failure(d, &["run", "s", "--out", "o"]);
    assert!(
        err.contains("poses.txt: line 3: the 3×3 part is not a rotation"),
        "{err}"
    );
    edit(2, &|l| format!("{l} 1"));
    let err = failure(d, &["run", "s", "--out", "o"]);
    assert!(
        err.contains("line 3: expected 12 numbers (a row-major 3×4 [R | t]), found 13 numbers"),
        "{err}"
    );
    std::fs::write(&poses, &good).unwrap();
    std::fs::write(d.join("s/vehicle1/velodyne/000002.bin"), b"").unwrap();
    let err = failure(d, &["run", "s", "--out", "o"]);
    assert!(
        err.contains("vehicle1/velodyne/000002.bin: the scan holds no points, but"),
        "{err}"
    );
}
