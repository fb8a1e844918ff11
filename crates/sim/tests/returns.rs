//! Visibility in the truth: `simulate_frame(k).truth.returns` counts, per
//! object and source, exactly the points of that source's scan with the
//! object's instance id; an object no sensor can see has no entry; the cheap
//! `truth(k)` has none.

mod common;

use std::collections::BTreeMap;

use cogrid_sim::{
    EquippedVehicle, ParkedCar, Path, RoadUser, Scenario, SimFrame, Simulator, UserClass,
};

/// Counts of the scans themselves: (id, source) → points.
fn counted(f: &SimFrame) -> BTreeMap<(u32, usize), u32> {
    let mut m = BTreeMap::new();
    for s in &f.scans {
        for &i in &s.cloud.instance {
            if i != 0 {
                *m.entry((i as u32, s.source.0 as usize)).or_insert(0) += 1;
            }
        }
    }
    m
}

fn check_counts(f: &SimFrame) {
    let r = &f.truth.returns;
    assert!(
        r.windows(2)
            .all(|w| (w[0].id, w[0].source) < (w[1].id, w[1].source)),
        "sorted by (id, source), no duplicates"
    );
    assert!(r.iter().all(|o| o.returns > 0));
    let from_truth: BTreeMap<(u32, usize), u32> =
        r.iter().map(|o| ((o.id, o.source), o.returns)).collect();
    assert_eq!(from_truth, counted(f), "frame {}", f.index);
}

#[test]
fn returns_match_the_scans_on_the_default_scene() {
    let sim = Simulator::new(&common::short_default(2, 180)).unwrap();
    for k in 0..2 {
        let f = sim.simulate_frame(k);
        check_counts(&f);
        assert!(!f.truth.returns.is_empty());
        // Every source sees something with an instance, and every id is a
        // road user or a parked car.
        for s in 0..sim.sources().len() {
            assert!(f.truth.returns.iter().any(|o| o.source == s), "source {s}");
        }
        let ids: Vec<u32> = f
            .truth
            .boxes
            .iter()
            .map(|b| b.id)
            .chain(sim.static_objects().iter().map(|o| o.id))
            .collect();
        assert!(f.truth.returns.iter().all(|o| ids.contains(&o.id)));
        // The cheap truth has the same boxes and no returns.
        let cheap = sim.truth(k);
        assert!(cheap.returns.is_empty());
        assert_eq!(cheap.boxes, f.truth.boxes);
        assert!(sim.keyframes().iter().all(|t| t.returns.is_empty()));
    }
}

fn walker(class: UserClass, from: [f64; 2], to: [f64; 2]) -> RoadUser {
    RoadUser {
        class,
        length: 0.5,
        width: 0.5,
        height: 1.75,
        path: Path {
            waypoints: vec![from, to],
            speed: 1.0,
            accel: 1.0,
            start_time: 0.0,
            stops: vec![],
            start_at_rest: false,
            stay_at_end: true,
        },
    }
}

#[test]
fn a_road_user_hidden_behind_a_building_has_no_entry() {
    // Roadside sensor at (0, 0, 2 m) facing +x; a 30 m tall wall x ∈ [10, 20],
    // y ∈ [-20, 20]. One pedestrian behind it, one in front, a parked car in
    // front, and an equipped vehicle west of the sensor.
    let mut sc = common::wall_scene(10.0, 2.0, 0.0);
    sc.duration_s = 0.2;
    sc.sensing.azimuth_steps = Some(360);
    sc.road_users = vec![
        walker(UserClass::Pedestrian, [25.0, -2.0], [25.0, 2.0]), // hidden
        walker(UserClass::Pedestrian, [5.0, 2.0], [5.0, 6.0]),    // visible
    ];
    sc.parked_cars = vec![ParkedCar {
        center: [5.0, -5.0],
        heading: 0.0,
        length: 4.4,
        width: 1.8,
        height: 1.5,
        present_from: None,
        present_to: None,
    }];
    sc.vehicles = vec![EquippedVehicle {
        name: "car".into(),
        sensor: "vlp32c".into(),
        length: 4.6,
        width: 1.85,
        height: 1.55,
        mount: [0.3, 0.0, 1.9],
        path: Path {
            waypoints: vec![[-12.0, -3.0], [-8.0, -3.0]],
            speed: 1.0,
            accel: 1.0,
            start_time: 0.0,
            stops: vec![],
            start_at_rest: true,
            stay_at_end: true,
        },
    }];
    let sim = Simulator::new(&sc).unwrap();
    // Instance ids: the equipped vehicle 1, the pedestrians 2 and 3, the parked car 4.
    let (hidden, visible, parked) = (2u32, 3u32, 4u32);
    for k in 0..sim.frame_count() {
        let f = sim.simulate_frame(k);
        check_counts(&f);
        assert!(f.truth.boxes.iter().any(|b| b.id == hidden));
        assert!(
            f.truth.returns.iter().all(|o| o.id != hidden),
            "frame {k}: {:?}",
            f.truth.returns
        );
        assert_eq!(f.truth.returns_of(hidden), 0);
        for id in [visible, parked] {
            for s in 0..2 {
                assert!(
                    f.truth
                        .returns
                        .iter()
                        .any(|o| o.id == id && o.source == s && o.returns > 0),
                    "frame {k}: object {id} unseen by source {s}"
                );
            }
        }
        // The roadside unit sees the equipped vehicle; the vehicle not itself.
        assert!(f.truth.returns.iter().any(|o| o.id == 1 && o.source == 1));
        assert!(!f.truth.returns.iter().any(|o| o.id == 1 && o.source == 0));
    }
    // Scenario with no road users at all: no entries but the parked car's.
    let mut empty: Scenario = sc.clone();
    empty.road_users.clear();
    let f = Simulator::new(&empty).unwrap().simulate_frame(0);
    check_counts(&f);
    assert!(f.truth.returns.iter().all(|o| o.id == 1 || o.id == 2));
}
