//! The whole pipeline on a short simulated scenario, scored against its truth.
//!
//! Bounds are the bars (F1 ≥ 0.90, map accuracy ≥ 0.90), a little
//! below what the run measured (dynamic P 0.953 / R 0.980 / F1 0.967, map
//! accuracy on observed cells 0.962), so a regression in any pass —
//! observation, map, fusion, extraction, scoring — fails here.

use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};

#[test]
fn a_short_scenario_maps_and_scores() {
    // The first 15 s of the default scenario (150 frames, full sensor
    // resolution), scored by the paper's protocol on interpolated key frames.
    let scenario = Scenario {
        duration_s: 15.0,
        ..Scenario::default()
    };
    let sim = Simulator::new(&scenario).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let mut config = PipelineConfig {
        compare_filters: false,
        ..PipelineConfig::default()
    };
    config.output.frames = vec![50];
    let out = tempfile::tempdir().unwrap();
    let report = Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&SimFrames::new(&sim), Some(&truth), out.path())
        .unwrap();
    println!("{}", report.table());

    // The bars: dynamic objects F1 ≥ 0.90, background-map cell
    // accuracy ≥ 0.90 on the cells the sources observed at least once.
    let dynamic = &report.filters[0].dynamic_objects.as_ref().unwrap().total;
    assert!(dynamic.f1 >= 0.90, "dynamic F1 {}", dynamic.f1);
    assert!(dynamic.recall >= 0.90, "dynamic recall {}", dynamic.recall);
    assert!(
        dynamic.precision >= 0.90,
        "dynamic precision {}",
        dynamic.precision
    );
    let map = report.map_cells_observed.as_ref().unwrap();
    assert!(
        map.accuracy.unwrap() >= 0.90,
        "map accuracy on observed cells {:?}",
        map.accuracy
    );
    let map = report.map_cells.as_ref().unwrap();
    assert!(
        map.accuracy_decided.unwrap() >= 0.95,
        "map accuracy on decided cells {:?}",
        map.accuracy_decided
    );
    // Track ids from frame-to-frame association: MOTA measured 0.921, IDF1 0.912.
    let tracking = report.filters[0].tracking.as_ref().unwrap();
    assert!(tracking.mota.unwrap() >= 0.85, "MOTA {:?}", tracking.mota);
    assert!(tracking.idf1.unwrap() >= 0.85, "IDF1 {:?}", tracking.idf1);
    let iou = report.filters[0].cells.as_ref().unwrap().iou;
    assert!(iou[0].unwrap() >= 0.9, "passable IoU {:?}", iou[0]);
    for f in [
        "background_map.png",
        "background_map.npy",
        "final_grid_0050.png",
        "fused_observation_0050.png",
        "objects_0050.png",
        "metrics.json",
        "dynamic_objects.csv",
        "static_objects.csv",
        "tracks.csv",
    ] {
        assert!(out.path().join(f).exists(), "{f} written");
    }
    // One line per dynamic object of every frame, as many as were detected.
    let csv = std::fs::read_to_string(out.path().join("dynamic_objects.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert!(rows.len() >= dynamic.tp + dynamic.fp, "{} rows", rows.len());
    assert!(rows.iter().all(|r| r.split(',').count() == 10));
    let map = cogrid::grid::io::load_map(out.path().join("background_map.npy")).unwrap();
    let (a, b) = (map.geometry(), &report.map_geometry);
    assert_eq!((a.width, a.height), (b.width, b.height));
    assert!((a.origin_x - b.origin_x).abs() < 1e-9 && (a.origin_y - b.origin_y).abs() < 1e-9);
    assert!((a.resolution - b.resolution).abs() < 1e-12);

    // The object level: tracks above the same final grids score at least as
    // well as the clusters, and tracks.csv holds their rows.
    let tracks = report
        .tracks
        .as_ref()
        .expect("the object level is on by default");
    let t = &tracks.dynamic_objects.as_ref().unwrap().total;
    assert!(
        t.f1 >= dynamic.f1,
        "tracks F1 {} < clusters {}",
        t.f1,
        dynamic.f1
    );
    let tt = tracks.tracking.as_ref().unwrap();
    assert!(
        tt.idf1.unwrap() >= tracking.idf1.unwrap(),
        "tracks IDF1 {:?}",
        tt.idf1
    );
    let boxes = tracks.boxes.as_ref().unwrap();
    assert!(
        boxes.cars.centre_error_median_m.unwrap() <= 0.3,
        "{boxes:?}"
    );
    assert!(boxes.cars.bev_iou_median.unwrap() >= 0.7, "{boxes:?}");
    let observable = tracks.observable.as_ref().unwrap();
    let o = &observable.dynamic_objects.as_ref().unwrap().total;
    assert!(
        o.recall >= t.recall - 1e-12,
        "observable recall {} vs {}",
        o.recall,
        t.recall
    );
    let (rows, names) = cogrid::track::read_tracks_file(out.path().join("tracks.csv")).unwrap();
    assert!(rows.len() >= t.tp, "{} rows", rows.len());
    assert!(
        names.iter().all(|n| report.sources.contains(n)),
        "{names:?}"
    );
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.path().join("metrics.json")).unwrap()).unwrap();
    for key in ["mota", "motp", "idf1", "hota", "switches"] {
        assert!(
            !json["tracks"]["tracking"][key].is_null(),
            "tracks.tracking.{key}"
        );
    }
    assert!(json["tracks"]["dynamic_objects"]["total"]["f1"].is_number());
    assert!(json["tracks"]["boxes"]["bev_iou_median"].is_number());
}
