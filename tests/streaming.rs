//! Streaming pass 1 to disk (`stream_to_disk`, the default) changes no
//! output: a short simulated run with every filter mode compared, once
//! streamed and once in memory, writes the same objects, tracks, masks,
//! pictures and scores; the spill folder is gone afterwards.

use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};

fn metrics_without_timing(path: &std::path::Path) -> serde_json::Value {
    let mut m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let o = m.as_object_mut().unwrap();
    o.remove("times");
    o.remove("peak_rss_bytes");
    o["config"]
        .as_object_mut()
        .unwrap()
        .remove("stream_to_disk");
    m
}

#[test]
fn streamed_and_in_memory_runs_write_the_same() {
    let scenario = Scenario {
        duration_s: 4.0,
        ..Scenario::default()
    };
    let sim = Simulator::new(&scenario).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let mut outs = Vec::new();
    for stream in [true, false] {
        let mut config = PipelineConfig {
            stream_to_disk: stream,
            ..PipelineConfig::default()
        };
        config.map.t_f = 10; // objects appear within the 40 frames
        config.output.frames = vec![25];
        let out = tempfile::tempdir().unwrap();
        Pipeline::new(config)
            .unwrap()
            .with_progress(false)
            .run(&SimFrames::new(&sim), Some(&truth), out.path())
            .unwrap();
        assert!(!out.path().join(".spill").exists(), "spill left behind");
        outs.push(out);
    }
    let (a, b) = (outs[0].path(), outs[1].path());
    let text = |d: &std::path::Path, f: &str| std::fs::read(d.join(f)).unwrap();
    for f in [
        "dynamic_objects.csv",
        "tracks.csv",
        "static_objects.csv",
        "frame_masks.bin",
        "background_map.npy",
        "objects_0025.png",
        "final_grid_0025.png",
        "fused_observation_0025.png",
        "final_grids_sheet.png",
    ] {
        assert!(text(a, f) == text(b, f), "{f} differs");
    }
    let tracks = String::from_utf8(text(a, "tracks.csv")).unwrap();
    assert!(tracks.lines().count() > 10, "a run with tracks:\n{tracks}");
    assert_eq!(
        metrics_without_timing(&a.join("metrics.json")),
        metrics_without_timing(&b.join("metrics.json"))
    );
}
