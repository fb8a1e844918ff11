//! A corrupt scan in a recording stops the pipeline with an error naming it,
//! or, when asked, is reported, skipped and counted while the rest goes on.

use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, PipelineError, RecordingFrames};

fn recording(dir: &std::path::Path) {
    let mut s = Scenario {
        duration_s: 0.5,
        ..Scenario::default()
    };
    s.sensing.azimuth_steps = Some(360);
    let sim = Simulator::new(&s).unwrap();
    cogrid::sim::write_recording(&sim, dir).unwrap();
    cogrid::sim::write_truth(&sim, dir).unwrap();
}

fn corrupt_one_scan(dir: &std::path::Path) -> std::path::PathBuf {
    let src = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.join("source.toml").exists())
        .min()
        .unwrap();
    let scan = src.join("velodyne/000002.bin");
    let mut bytes = std::fs::read(&scan).unwrap();
    bytes.truncate(bytes.len() - 5); // no longer a multiple of 16 bytes
    std::fs::write(&scan, bytes).unwrap();
    scan
}

#[test]
fn a_corrupt_scan_stops_the_run_and_is_named() {
    let tmp = tempfile::tempdir().unwrap();
    recording(tmp.path());
    let scan = corrupt_one_scan(tmp.path());
    let config = PipelineConfig {
        compare_filters: false,
        ..PipelineConfig::default()
    };
    let frames = RecordingFrames::open(tmp.path(), &config.frames).unwrap();
    let out = tmp.path().join("out");
    let err = Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&frames, None, &out);
    let err = match err {
        Err(e) => e,
        Ok(_) => panic!("a corrupt scan must stop the run"),
    };
    assert!(
        matches!(err, PipelineError::BadFrame { frame: 2, .. }),
        "{err}"
    );
    assert!(
        err.to_string().contains(&scan.display().to_string()),
        "{err}"
    );
    assert!(
        !out.join("metrics.json").exists(),
        "no metrics from a failed run"
    );
}

#[test]
fn a_corrupt_scan_is_skipped_and_counted_when_asked() {
    let tmp = tempfile::tempdir().unwrap();
    recording(tmp.path());
    corrupt_one_scan(tmp.path());
    let config = PipelineConfig {
        compare_filters: false,
        skip_bad_frames: true,
        ..PipelineConfig::default()
    };
    let frames = RecordingFrames::open(tmp.path(), &config.frames).unwrap();
    let out = tmp.path().join("out");
    let report = Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&frames, None, &out)
        .unwrap();
    assert_eq!(report.frames, 5);
    assert_eq!(report.skipped.len(), 1);
    assert_eq!(report.skipped[0].frame, 2);
    assert!(out.join("metrics.json").exists());
    assert!(out.join("background_map.png").exists());
}

#[test]
fn configuration_round_trips_and_rejects_unknown_keys() {
    let c = PipelineConfig::default();
    assert_eq!(
        PipelineConfig::from_toml_str(&c.to_toml_string()).unwrap(),
        c
    );
    assert!(PipelineConfig::from_toml_str("no_such_key = 1").is_err());
    assert!(Pipeline::new(PipelineConfig {
        resolution: -1.0,
        ..c.clone()
    })
    .is_err());
    // Ground parameters come from TOML too; a value out of range is an error naming it.
    let g = PipelineConfig::from_toml_str("[ground]\nsectors = 180\nsensor_height = 1.9").unwrap();
    assert_eq!((g.ground.sectors, g.ground.sensor_height), (180, Some(1.9)));
    assert!(PipelineConfig::from_toml_str("[ground]\nsector = 180").is_err());
    let bad = PipelineConfig::from_toml_str("[ground]\nsectors = 0").unwrap();
    let e = Pipeline::new(bad)
        .err()
        .expect("sectors = 0 is rejected")
        .to_string();
    assert!(e.contains("sectors"), "{e}");
}
