//! Writing a simulation and reading it back with the shared recording reader
//! gives the same frames, poses, times and truth.

mod common;

use cogrid_lidar::formats::recording::Recording;
use cogrid_sim::{
    read_boxes_csv, read_returns_csv, read_roi_json, read_static_objects_csv, write_recording,
    ReturnsRow, Scenario, Simulator,
};

#[test]
fn written_recording_reads_back_to_the_same_frames() {
    let sc = common::short_default(3, 120);
    let sim = Simulator::new(&sc).unwrap();
    let dir = common::tmp("roundtrip");
    let summary = write_recording(&sim, &dir).unwrap();
    assert_eq!(summary.frames, 3);
    let rec = Recording::open(&dir).unwrap();
    let infos = sim.sources();
    assert_eq!(rec.sources().len(), infos.len());
    let mut returns = Vec::new();
    for k in 0..3 {
        let f = sim.simulate_frame(k);
        assert!(!f.truth.returns.is_empty());
        returns.extend(f.truth.returns.iter().map(|r| ReturnsRow {
            frame: k as u64,
            time: f.time,
            id: r.id,
            source: infos[r.source].name.clone(),
            returns: r.returns,
        }));
        for scan in &f.scans {
            let info = &infos[scan.source.0 as usize];
            let src = rec.source(&info.name).unwrap();
            assert_eq!(src.info(), info);
            let c = src.read_scan(k).unwrap();
            assert_eq!(c.xyz, scan.cloud.xyz);
            assert_eq!(c.intensity, scan.cloud.intensity);
            assert_eq!(c.label, scan.cloud.label);
            assert_eq!(c.instance, scan.cloud.instance);
            let d = src.poses()[k].inverse() * scan.pose;
            assert!(d.translation.vector.norm() < 1e-9 && d.rotation.angle() < 1e-9);
            assert_eq!(src.times()[k], f.time);
        }
    }
    // Truth files.
    let t = dir.join("truth");
    let boxes = read_boxes_csv(t.join("boxes.csv")).unwrap();
    assert_eq!(boxes.len(), 3);
    for (k, b) in boxes.iter().enumerate() {
        assert_eq!(b, &sim.truth(k));
    }
    let keys = read_boxes_csv(t.join("keyframes.csv")).unwrap();
    assert_eq!(keys, sim.keyframes());
    assert_eq!(
        read_static_objects_csv(t.join("static_objects.csv")).unwrap(),
        sim.static_objects()
    );
    assert_eq!(read_roi_json(t.join("roi.json")).unwrap(), sim.roi());
    let text = std::fs::read_to_string(t.join("scenario.toml")).unwrap();
    assert_eq!(&Scenario::from_toml_str(&text).unwrap(), sim.scenario());
    assert_eq!(read_returns_csv(t.join("returns.csv")).unwrap(), returns);
    let head = std::fs::read_to_string(t.join("returns.csv")).unwrap();
    assert!(head.starts_with("frame,time,id,source,returns\n"));
    let head = std::fs::read_to_string(t.join("boxes.csv")).unwrap();
    assert!(head.starts_with("frame,time,id,class,x,y,heading,length,width,moving\n"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn malformed_truth_files_are_typed_errors() {
    let dir = common::tmp("badtruth");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("boxes.csv");
    std::fs::write(&p, "frame,time\n").unwrap();
    assert!(matches!(
        read_boxes_csv(&p),
        Err(cogrid_sim::SimError::Malformed { .. })
    ));
    std::fs::write(
        &p,
        format!("{}\n0,0,1,car,x,0,0,4,2,1\n", cogrid_sim::BOXES_HEADER),
    )
    .unwrap();
    match read_boxes_csv(&p) {
        Err(cogrid_sim::SimError::Malformed { path, what }) => {
            assert_eq!(path, p);
            assert!(what.contains("line 2"), "{what}");
        }
        other => panic!("{other:?}"),
    }
    let r = dir.join("returns.csv");
    std::fs::write(&r, "frame,time,id,source,returns\n0,0,3,vehicle1,-2\n").unwrap();
    assert!(matches!(
        read_returns_csv(&r),
        Err(cogrid_sim::SimError::Malformed { what, .. }) if what.contains("line 2")
    ));
    std::fs::write(&r, "frame,time,id,source\n").unwrap();
    assert!(read_returns_csv(&r).is_err());
    assert!(matches!(
        read_returns_csv(dir.join("missing.csv")),
        Err(cogrid_sim::SimError::Io { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}
