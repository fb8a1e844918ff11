//! Every hard-case scenario of `crates/sim/scenarios/` goes through the whole
//! pipeline, object level included: a short, coarse version of each (3 s,
//! 360 azimuth steps), so a scenario that breaks a pass fails here. The full
//! runs and their scores are in the README (`--scenario FILE`).

use std::path::Path;

use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};

#[test]
fn every_scenario_family_runs_end_to_end() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/sim/scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 7, "{files:?}");
    for file in files {
        let mut sc = Scenario::from_toml_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        sc.duration_s = 3.0;
        sc.sensing.azimuth_steps = Some(360);
        let sim = Simulator::new(&sc).unwrap();
        let truth = Truth::from_sim(&sim, TruthBoxes::Exact).unwrap();
        let mut config = PipelineConfig {
            compare_filters: false,
            ..PipelineConfig::default()
        };
        config.output.frames = vec![];
        config.output.contact_sheet_every = 0;
        let out = tempfile::tempdir().unwrap();
        let report = Pipeline::new(config)
            .unwrap()
            .with_progress(false)
            .run(&SimFrames::new(&sim), Some(&truth), out.path())
            .unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let tracks = report.tracks.as_ref().expect("object level on");
        let d = tracks.dynamic_objects.as_ref().unwrap().total;
        println!(
            "{}: tracks P {:.3} R {:.3}",
            file.display(),
            d.precision,
            d.recall
        );
        // 3 s is shorter than the map needs (t_f = 30 frames) to learn much
        // passable space, so only the plumbing is checked here: scores exist,
        // rows were written, and every equipped vehicle is a known track.
        assert_eq!(tracks.scored_frames, 30, "{}", file.display());
        let (rows, _) = cogrid::track::read_tracks_file(out.path().join("tracks.csv")).unwrap();
        let known: std::collections::BTreeSet<u64> =
            rows.iter().filter(|r| r.known).map(|r| r.id).collect();
        assert_eq!(known.len(), sc.vehicles.len(), "{}", file.display());
        assert!(rows.iter().all(|r| r.obox.length >= r.obox.width));
    }
}
