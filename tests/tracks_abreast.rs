//! The object level end to end: three pedestrians walking abreast with 0.3 m
//! gaps (`crates/sim/scenarios/pedestrians_abreast.toml`, only them on the
//! scene) are one DBSCAN cluster in every frame; the tracks must be three.

use std::path::Path;

use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};

#[test]
fn three_pedestrians_abreast_are_three_tracks() {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/sim/scenarios/pedestrians_abreast.toml");
    let mut scenario = Scenario::from_toml_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    // The three abreast (road_users[12..15]): they walk north from t = 0,
    // wait 5 s at the curb, then cross the road from about t = 8 s.
    scenario.road_users = scenario.road_users[12..15].to_vec();
    scenario.parked_cars.clear();
    scenario.duration_s = 16.0;
    let sim = Simulator::new(&scenario).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Exact).unwrap();
    let mut config = PipelineConfig {
        compare_filters: false,
        ..PipelineConfig::default()
    };
    config.output.frames = vec![120];
    let out = tempfile::tempdir().unwrap();
    let report = Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&SimFrames::new(&sim), Some(&truth), out.path())
        .unwrap();
    println!("{}", report.table());

    let (rows, _) = cogrid::track::read_tracks_file(out.path().join("tracks.csv")).unwrap();
    let (mut frames, mut three, mut extra) = (0, 0, 0);
    let mut ids = std::collections::BTreeSet::new();
    for k in 100..160 {
        let people: Vec<[f64; 2]> = sim
            .truth(k)
            .boxes
            .into_iter()
            .filter(|b| b.class == "pedestrian")
            .map(|b| [b.x, b.y])
            .collect();
        assert_eq!(people.len(), 3);
        let here: Vec<&cogrid::track::TrackRow> =
            rows.iter().filter(|r| r.frame == k && !r.known).collect();
        let centres: Vec<[f64; 2]> = here.iter().map(|r| [r.obox.x, r.obox.y]).collect();
        // one distinct track within 0.5 m of each person
        let a = cogrid::eval::assign(&people, &centres, cogrid::eval::Gate::new(0.5)).unwrap();
        frames += 1;
        if a.matches.len() == 3 {
            three += 1;
        }
        ids.extend(a.matches.iter().map(|m| here[m.detection].id));
        extra += a.unmatched_detections.len();
    }
    println!("three tracks in {three} of {frames} frames, {extra} extra rows, ids {ids:?}");
    // Measured: all three people have their own track in 60 of the 60
    // frames of the crossing (the clusters give one object); 11 extra rows.
    assert!(
        three as f64 >= 0.9 * frames as f64,
        "three tracks in {three} of {frames} frames"
    );
    assert!(
        extra as f64 <= 0.5 * frames as f64,
        "{extra} extra rows in {frames} frames"
    );
    assert!(ids.len() <= 5, "ids {ids:?}: identities must hold");
    let tracks = report.tracks.as_ref().unwrap();
    let d = &tracks.dynamic_objects.as_ref().unwrap().total;
    let clusters = &report.filters[0].dynamic_objects.as_ref().unwrap().total;
    assert!(
        d.recall > clusters.recall,
        "tracks recall {} vs clusters {}",
        d.recall,
        clusters.recall
    );
    assert!(out.path().join("objects_0120.png").exists());
}
