//! The scenario files of `scenarios/`: each parses, is valid and
//! overlap-free (at every frame time), simulates (a
//! 0.3 s cut at 180 azimuth steps) with scans from every source, and holds
//! the hard case it is named after. The default scenario's TOML of the
//! previous release (no new fields) still parses.

mod common;

use std::path::PathBuf;

use cogrid_sim::{Scenario, Simulator, SourceKind, TruthBox, UserClass};

fn scenario_files() -> Vec<PathBuf> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

fn load(name: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    Scenario::from_toml_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn dist(a: &TruthBox, b: &TruthBox) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

fn dims(b: &TruthBox, l: f64, w: f64) -> bool {
    (b.length - l).abs() < 1e-9 && (b.width - w).abs() < 1e-9
}

#[test]
fn every_scenario_file_is_valid_overlap_free_and_simulates() {
    let files = scenario_files();
    let names: Vec<String> = files
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    for expected in [
        "long_drive.toml",
        "parked_rows.toml",
        "pedestrians_abreast.toml",
        "roadside_only.toml",
        "single_vehicle.toml",
        "slope.toml",
        "steep_slope.toml",
        "traffic_light_queue.toml",
    ] {
        assert!(names.iter().any(|n| n == expected), "missing {expected}");
    }
    for (path, name) in files.iter().zip(&names) {
        let text = std::fs::read_to_string(path).unwrap();
        assert!(
            text.starts_with("# "),
            "{name}: starts with a comment block"
        );
        let sc = Scenario::from_toml_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"));
        sc.validate().unwrap();
        // validate refuses overlaps; said again here so the family files
        // are known to pass the check, not to have skipped it.
        assert_eq!(cogrid_sim::overlap::first_overlap(&sc), None, "{name}");
        let mut short = sc.clone();
        short.duration_s = 0.3;
        short.sensing.azimuth_steps = Some(180);
        let sim = Simulator::new(&short).unwrap_or_else(|e| panic!("{name}: {e}"));
        let sources = sim.sources().len();
        assert!(sources >= 1);
        assert_eq!(sim.frame_count(), 3);
        for k in 0..3 {
            let f = sim.simulate_frame(k);
            assert_eq!(f.scans.len(), sources, "{name} frame {k}");
            for (s, scan) in f.scans.iter().enumerate() {
                assert_eq!(scan.source.0 as usize, s);
                assert!(scan.cloud.len() > 500, "{name} frame {k} source {s}");
            }
            assert!(!f.truth.returns.is_empty(), "{name} frame {k}");
            assert_eq!(f.truth.boxes, sim.truth(k).boxes);
        }
    }
}

#[test]
fn pedestrians_abreast_has_the_trio_the_group_and_slow_users() {
    let sc = load("pedestrians_abreast.toml");
    let sim = Simulator::new(&sc).unwrap();
    let peds: Vec<TruthBox> = sim
        .truth(0)
        .boxes
        .into_iter()
        .filter(|b| b.class == "pedestrian")
        .collect();
    // Three adults pairwise within 2 m of each other.
    let adults: Vec<&TruthBox> = peds.iter().filter(|b| dims(b, 0.5, 0.5)).collect();
    let trio_at = |boxes: &[TruthBox]| -> Option<[u32; 3]> {
        let a: Vec<&TruthBox> = boxes
            .iter()
            .filter(|b| b.class == "pedestrian" && dims(b, 0.5, 0.5))
            .collect();
        for i in 0..a.len() {
            for j in i + 1..a.len() {
                for k in j + 1..a.len() {
                    let (p, q, r) = (a[i], a[j], a[k]);
                    if dist(p, q) < 2.0 && dist(q, r) < 2.0 && dist(p, r) < 2.0 {
                        return Some([p.id, q.id, r.id]);
                    }
                }
            }
        }
        None
    };
    let trio = trio_at(&peds).expect("three pedestrians abreast at t = 0");
    // Still abreast while crossing the road, inside the region of interest.
    let roi = cogrid_sim::polygon::bounds(sim.roi());
    let crossing = (0..sim.frame_count()).any(|k| {
        let b = sim.truth(k).boxes;
        trio_at(&b) == Some(trio)
            && b.iter()
                .filter(|x| trio.contains(&x.id))
                .all(|x| x.y.abs() < 5.5 && x.x > roi[0] && x.x < roi[2] && x.moving)
    });
    assert!(crossing, "the trio crosses the road abreast");
    // A child and a dog beside adults.
    let child = peds.iter().find(|b| dims(b, 0.35, 0.3)).expect("a child");
    let dog = peds.iter().find(|b| dims(b, 0.7, 0.25)).expect("a dog");
    for small in [child, dog] {
        assert!(adults.iter().any(|a| dist(a, small) < 1.0));
    }
    let i = sc
        .road_users
        .iter()
        .position(|u| u.length == 0.7 && u.width == 0.25)
        .unwrap();
    assert_eq!(sc.road_users[i].height, 0.5);
    assert_eq!(sc.road_users[i].class, UserClass::Pedestrian);
    assert!(sc.road_users.iter().any(|u| u.height == 1.1));
    // Slow users.
    assert!(sc
        .road_users
        .iter()
        .any(|u| u.class == UserClass::Pedestrian && u.path.speed == 0.5));
    assert!(sc
        .road_users
        .iter()
        .any(|u| u.class == UserClass::Cyclist && u.path.speed == 2.0));
}

#[test]
fn parked_rows_has_a_bumper_to_bumper_row_and_a_van() {
    let sc = load("parked_rows.toml");
    let sim = Simulator::new(&sc).unwrap();
    let st = sim.static_objects();
    let mut row: Vec<_> = st
        .iter()
        .filter(|o| (o.y - 4.5).abs() < 1e-9 && (10.0..35.0).contains(&o.x))
        .collect();
    row.sort_by(|a, b| a.x.total_cmp(&b.x));
    assert_eq!(row.len(), 4);
    for w in row.windows(2) {
        let gap = (w[1].x - w[1].length / 2.0) - (w[0].x + w[0].length / 2.0);
        assert!((gap - 0.8).abs() < 1e-9, "gap {gap}");
    }
    let van = st
        .iter()
        .find(|o| o.length == 6.0 && o.width == 2.1)
        .expect("a van");
    assert!(sc
        .parked_cars
        .iter()
        .any(|c| c.length == 6.0 && c.height == 2.5));
    let beside = st.iter().any(|o| {
        o.id != van.id
            && (o.x - van.x).abs() < 1.0
            && ((o.y - van.y).abs() - (o.width + van.width) / 2.0 - 0.4).abs() < 1e-9
    });
    assert!(beside, "the van 0.4 m beside a parked car");
    // Traffic drives past the row, within 2 m of it.
    let passes = (0..sim.frame_count()).any(|k| {
        sim.truth(k)
            .boxes
            .iter()
            .any(|b| (b.y - 4.5).abs() < 2.0 && (14.0..30.0).contains(&b.x))
    });
    assert!(passes);
}

#[test]
fn traffic_light_queue_holds_five_cars_then_leaves() {
    let sc = load("traffic_light_queue.toml");
    let sim = Simulator::new(&sc).unwrap();
    let queue = |t: f64| -> Vec<TruthBox> {
        let mut q: Vec<TruthBox> = sim
            .boxes_at(t)
            .into_iter()
            .filter(|b| {
                b.class == "car"
                    && !b.moving
                    && (b.y + 1.75).abs() < 0.05
                    && (-55.0..-7.0).contains(&b.x)
            })
            .collect();
        q.sort_by(|a, b| b.x.total_cmp(&a.x));
        q
    };
    let q = queue(20.0);
    assert!(q.len() >= 5, "{} cars queued", q.len());
    assert!(
        (q[0].x + q[0].length / 2.0 - -7.75).abs() < 1e-6,
        "at the stop line"
    );
    for w in q.windows(2) {
        let gap = (w[0].x - w[0].length / 2.0) - (w[1].x + w[1].length / 2.0);
        assert!((1.5..=2.5 + 1e-9).contains(&gap), "gap {gap}");
    }
    // Each of the first five cars stands there for 10-15 s.
    for b in &q[..5] {
        let stopped: Vec<f64> = (0..500)
            .map(|k| k as f64 * 0.1)
            .filter(|&t| {
                sim.boxes_at(t)
                    .iter()
                    .any(|c| c.id == b.id && !c.moving && (c.x - b.x).abs() < 1e-6)
            })
            .collect();
        let span = stopped.last().unwrap() - stopped[0];
        assert!(
            (10.0..=15.0).contains(&span),
            "car {} stopped {span} s",
            b.id
        );
    }
    assert!(queue(5.0).is_empty());
    assert!(queue(40.0).is_empty(), "the queue leaves");
    // Cross traffic passes in front of the queue while it waits.
    let cross = (100..240).any(|k| {
        sim.truth(k).boxes.iter().any(|b| {
            b.x.abs() < 4.0
                && b.y.abs() < 5.5
                && (b.heading.abs() - std::f64::consts::FRAC_PI_2).abs() < 0.1
        })
    });
    assert!(cross);
}

#[test]
fn sensor_sets_of_single_vehicle_and_roadside_only() {
    let sim = Simulator::new(&load("single_vehicle.toml")).unwrap();
    let src = sim.sources();
    assert_eq!(src.len(), 1);
    assert_eq!(src[0].kind, SourceKind::Vehicle);
    let sim = Simulator::new(&load("roadside_only.toml")).unwrap();
    let src = sim.sources();
    assert!(!src.is_empty());
    assert!(src.iter().all(|s| s.kind == SourceKind::Roadside));
    assert_eq!(
        sim.scenario().road_users,
        Scenario::default().road_users,
        "the default's road users"
    );
}

#[test]
fn long_drive_has_a_second_wave_after_60_s() {
    let sc = load("long_drive.toml");
    assert_eq!(sc.duration_s, 110.0);
    let sim = Simulator::new(&sc).unwrap();
    assert_eq!(sim.frame_count(), 1100);
    let n0 = sc.vehicles.len() as u32;
    let late: Vec<u32> = sc
        .road_users
        .iter()
        .enumerate()
        .filter(|(_, u)| u.path.start_time > 60.0)
        .map(|(i, _)| n0 + 1 + i as u32)
        .collect();
    assert!(late.len() >= 5, "{} late road users", late.len());
    let ids = |t: f64| -> Vec<u32> { sim.boxes_at(t).iter().map(|b| b.id).collect() };
    assert!(late.iter().all(|id| !ids(59.9).contains(id)));
    let later: Vec<u32> = (600..1100).flat_map(|k| ids(k as f64 * 0.1)).collect();
    assert!(late.iter().all(|id| later.contains(id)));
    // Road users in the region of interest after 70 s.
    let roi = cogrid_sim::polygon::bounds(sim.roi());
    assert!(
        sim.boxes_at(75.0)
            .iter()
            .filter(|b| b.x > roi[0] && b.x < roi[2] && b.y > roi[1] && b.y < roi[3])
            .count()
            >= 5
    );
}

#[test]
fn slope_tilts_the_ground_and_the_vehicles() {
    for (file, slope) in [("slope.toml", 0.06), ("steep_slope.toml", 0.12)] {
        tilted(file, slope);
    }
}

fn tilted(file: &str, slope: f64) {
    let mut sc = load(file);
    assert_eq!(sc.ground.slope_x, slope);
    sc.duration_s = 0.1;
    sc.sensing.azimuth_steps = Some(180);
    let sim = Simulator::new(&sc).unwrap();
    let f = sim.simulate_frame(0);
    for scan in &f.scans {
        let t = scan.true_pose.translation.vector;
        let above = t.z - slope * t.x;
        assert!(
            (1.8..4.2).contains(&above),
            "sensor {above} m above the ground"
        );
    }
    // Ground points follow the plane (in ENU).
    let scan = &f.scans[0];
    let mut n = 0;
    for (p, &l) in scan.cloud.xyz.iter().zip(&scan.cloud.label) {
        if l == 40 {
            let q = scan.true_pose * nalgebra::Point3::new(p.x as f64, p.y as f64, p.z as f64);
            assert!((q.z - slope * q.x).abs() < 0.15, "road point {q:?}");
            n += 1;
        }
    }
    assert!(n > 100);
}

#[test]
fn the_previous_releases_default_toml_still_parses() {
    // Written by `Scenario::default().to_toml_string()` of release 0.1 (before
    // any optional field was added).
    let text = include_str!("data/default_scenario_v0.1.toml");
    let sc = Scenario::from_toml_str(text).unwrap();
    assert_eq!(sc, Scenario::default());
}
