//! The same pipeline on the same data, in memory and on disk: a simulated
//! scenario written in the recording layout, read back by `RecordingFrames`
//! and `Truth::from_dir`, gives the truth and the scores of the in-memory run.
//! (3 s: the last key frame's time, 29 × 0.1 s, differs from the clock's tick
//! in its last bit — the case that once lost the last frame's truth on disk.)

use cogrid::sim::{Scenario, Simulator};
use cogrid::{
    FrameSource, Pipeline, PipelineConfig, RecordingFrames, SimFrames, Truth, TruthBoxes,
};

#[test]
fn a_recording_on_disk_scores_as_the_simulation_in_memory() {
    let mut scenario = Scenario {
        duration_s: 3.0,
        ..Scenario::default()
    };
    scenario.sensing.azimuth_steps = Some(900);
    let sim = Simulator::new(&scenario).unwrap();
    let dir = tempfile::tempdir().unwrap();
    cogrid::sim::write_recording(&sim, dir.path()).unwrap();
    cogrid::sim::write_truth(&sim, dir.path()).unwrap();

    let config = PipelineConfig {
        compare_filters: false,
        map: cogrid::bgmap::MapParams {
            t_f: 10,
            ..Default::default()
        },
        ..PipelineConfig::default()
    };
    let disk = RecordingFrames::open(dir.path(), &config.frames).unwrap();
    assert_eq!(disk.frame_count(), sim.frame_count());
    let times: Vec<(u64, f64)> = (0..disk.frame_count())
        .map(|k| (k as u64, disk.frame_time(k)))
        .collect();
    let memory = SimFrames::new(&sim);
    for k in 0..sim.frame_count() {
        assert!((disk.frame_time(k) - memory.frame_time(k)).abs() < 1e-9);
    }

    let truth_mem = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let truth_disk =
        Truth::from_dir(&dir.path().join("truth"), &times, TruthBoxes::Keyframes).unwrap();
    for k in 0..sim.frame_count() as u64 {
        let (a, b) = (truth_mem.road_users.at(k), truth_disk.road_users.at(k));
        assert_eq!(a.len(), b.len(), "frame {k}: truth boxes");
        for (p, q) in a.iter().zip(b) {
            assert_eq!(p.id, q.id);
            assert!(
                (p.x - q.x).abs() < 1e-9 && (p.y - q.y).abs() < 1e-9,
                "frame {k}: {p:?} vs {q:?}"
            );
        }
    }
    assert_eq!(truth_mem.statics, truth_disk.statics);
    assert_eq!(truth_mem.span, truth_disk.span);

    let run = |frames: &dyn FrameSource, truth: &Truth<'_>| {
        let out = tempfile::tempdir().unwrap();
        Pipeline::new(config.clone())
            .unwrap()
            .with_progress(false)
            .run(frames, Some(truth), out.path())
            .unwrap()
    };
    let (a, b) = (run(&memory, &truth_mem), run(&disk, &truth_disk));
    assert_eq!(a.points, b.points);
    assert_eq!(a.map_geometry, b.map_geometry);
    let counts = |r: &cogrid::Report| {
        let t = r.filters[0].dynamic_objects.as_ref().unwrap().total;
        (t.tp, t.fp, t.fn_)
    };
    println!("in memory {:?}, on disk {:?}", counts(&a), counts(&b));
    assert!(counts(&a).0 > 0, "something is detected");
    assert_eq!(counts(&a), counts(&b));
}
