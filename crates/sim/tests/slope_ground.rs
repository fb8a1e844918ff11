//! A level roadside sensor above the 12 % slope of `scenarios/steep_slope.toml`
//! (6.8° against the sensor, nearest ground return 8.6 m away, cars passing
//! and queueing under it): the ground segmenter's near-field plane is the
//! road's in every frame, and the road is ground. Before planes through
//! sample triples competed with the level-seeded fit, the roofs of cars below
//! the sensor were taken for the ground in some frames (a plane 1.5 m up,
//! tilt 1–6°) and the uphill road turned into obstacles.

use std::path::PathBuf;

use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_sim::{Scenario, Simulator, SourceKind};

/// SemanticKITTI road and sidewalk.
const ROAD: [u16; 2] = [40, 48];

#[test]
fn a_level_roadside_sensor_finds_the_sloped_road_in_every_frame() {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios/steep_slope.toml");
    let s = Scenario::from_toml_str(&std::fs::read_to_string(p).unwrap()).unwrap();
    let slope = s.ground.slope_x.hypot(s.ground.slope_y);
    let sim = Simulator::new(&s).unwrap();
    let rsu = sim
        .sources()
        .iter()
        .position(|i| i.kind == SourceKind::Roadside)
        .expect("the scenario has a roadside unit");
    let mut seg = GroundSegmenter::new(GroundParams::default());
    for k in [0, 100, 125, 200, 225] {
        let frame = sim.simulate_frame(k);
        let cloud = &frame.scans[rsu].cloud;
        let out = seg.segment(cloud);
        let plane = seg.plane().unwrap();
        let tilt = plane.tilt_deg();
        assert!(
            (tilt - slope.atan().to_degrees() as f32).abs() < 0.5 && (plane.c + 4.0).abs() < 0.2,
            "frame {k}: near-field plane {plane:?} (tilt {tilt:.2}°)"
        );
        assert!(cloud.has_labels());
        let (mut road, mut ground) = (0usize, 0usize);
        for (i, l) in cloud.label.iter().enumerate() {
            if ROAD.contains(l) && cloud.xyz[i].truncate().length() < 40.0 {
                road += 1;
                ground += out.ground[i] as usize;
            }
        }
        assert!(
            ground as f64 >= 0.99 * road as f64,
            "frame {k}: {ground} of {road} road returns within 40 m labelled ground"
        );
    }
}
