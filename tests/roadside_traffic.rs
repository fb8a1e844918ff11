//! A roadside unit alone (`roadside_only.toml`, shortened and coarsened): the
//! static objects that travelling tracks covered are traffic, and pass 3 runs
//! again on the corrected map, so the final grids no longer hold the lanes'
//! false static cells.

mod common;

use cogrid::sim::Simulator;
use cogrid::{Pipeline, Report, SimFrames, Truth, TruthBoxes};

fn run(traffic_min_frames: usize) -> Report {
    let mut sc = common::scenario("roadside_only.toml");
    sc.duration_s = 20.0;
    sc.sensing.azimuth_steps = Some(900);
    let sim = Simulator::new(&sc).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let mut config = common::quiet_config();
    config.track.traffic_min_frames = traffic_min_frames;
    let out = tempfile::tempdir().unwrap();
    Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&SimFrames::new(&sim), Some(&truth), out.path())
        .unwrap()
}

#[test]
fn traffic_leaves_the_map_and_the_final_grids() {
    let (off, on) = (run(0), run(5));
    let s_iou = |r: &Report| r.filters[0].cells.as_ref().unwrap().iou[2].unwrap();
    let fp = |r: &Report| r.static_objects.as_ref().unwrap().total.fp;
    println!(
        "static FP {} -> {}, final-grid S IoU {:.3} -> {:.3}, map S {} -> {}",
        fp(&off),
        fp(&on),
        s_iou(&off),
        s_iou(&on),
        off.map_counts.static_object,
        on.map_counts.static_object
    );
    assert!(fp(&on) < fp(&off));
    assert!(on.map_counts.static_object < off.map_counts.static_object);
    // The final grids read the corrected map: fewer false S cells.
    assert!(s_iou(&on) > s_iou(&off) + 0.02);
}
