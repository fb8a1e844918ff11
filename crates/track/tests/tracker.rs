//! The tracker on synthetic final grids: gating, bridging, births, deaths,
//! known objects, splitting of neighbours, and bad input.

use cogrid_dst_core::FocalSet;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use cogrid_track::{
    FrameInput, KnownObject, OrientedBox, TrackConfig, TrackError, Tracker, Tracks,
};
use proptest::prelude::*;

const RES: f64 = 0.2;

fn geometry() -> GridGeometry {
    GridGeometry::new(0.0, 0.0, RES, 300, 150).unwrap()
}

/// A free grid with D cells on the outline of the given boxes (what a LiDAR
/// sees: the cells whose centres lie within half a cell of the outline).
fn grid_with(boxes: &[OrientedBox]) -> CategoricalGrid {
    let g = geometry();
    let mut grid = CategoricalGrid::filled(g, FocalSet::F);
    for b in boxes {
        let r = b.length.hypot(b.width) / 2.0 + RES;
        let (c0, r0) = g
            .cell_of((b.x - r).max(0.0), (b.y - r).max(0.0))
            .unwrap_or((0, 0));
        let (c1, r1) = g
            .cell_of(b.x + r, b.y + r)
            .unwrap_or((g.width - 1, g.height - 1));
        for row in r0..=r1 {
            for col in c0..=c1 {
                let (x, y) = g.cell_center(col, row);
                let [u, v] = b.to_local(x, y);
                let (du, dv) = (b.length / 2.0 - u.abs(), b.width / 2.0 - v.abs());
                let inside = du >= -RES / 2.0 && dv >= -RES / 2.0;
                if inside && (du <= RES / 2.0 || dv <= RES / 2.0) {
                    grid[(col, row)] = FocalSet::D;
                }
            }
        }
    }
    grid
}

fn run(frames: &[(Vec<OrientedBox>, Vec<KnownObject>)], cfg: &TrackConfig) -> Tracks {
    let mut t = Tracker::new(cfg).unwrap();
    for (k, (boxes, known)) in frames.iter().enumerate() {
        let grid = grid_with(boxes);
        t.step(&FrameInput {
            frame: k,
            time: 0.1 * k as f64,
            grid: &grid,
            evidence: &[],
            known,
        })
        .unwrap();
    }
    t.finish().unwrap()
}

fn ids(t: &Tracks) -> Vec<u64> {
    let mut v: Vec<u64> = t.rows.iter().map(|r| r.id).collect();
    v.sort_unstable();
    v.dedup();
    v
}

/// A pedestrian walks east at 1.4 m/s; in frames 30..55 (2.5 s, longer than
/// the bridge; it has walked 4.2 m by then) it passes beside a parked car,
/// where the map is uncertain and its cells decide to {S, D} instead of D.
fn walk_past_a_parked_car(cfg: &TrackConfig) -> Tracks {
    let mut t = Tracker::new(cfg).unwrap();
    for k in 0..70 {
        let b = OrientedBox::new(5.0 + 0.14 * k as f64, 12.0, 0.0, 0.6, 0.5);
        let mut grid = grid_with(&[b]);
        if (30..55).contains(&k) {
            for v in grid.cells_mut() {
                if *v == FocalSet::D {
                    *v = FocalSet::M;
                }
            }
        }
        t.step(&FrameInput {
            frame: k,
            time: 0.1 * k as f64,
            grid: &grid,
            evidence: &[],
            known: &[],
        })
        .unwrap();
    }
    t.finish().unwrap()
}

#[test]
fn a_moving_track_is_continued_through_ambiguous_cells() {
    let t = walk_past_a_parked_car(&TrackConfig::default());
    assert_eq!(ids(&t).len(), 1, "{:?}", ids(&t));
    assert_eq!(t.rows.len(), 70);
    assert!(t.rows[30..55].iter().all(|r| !r.interpolated));
    let x = t.rows[45].obox.x;
    assert!((x - (5.0 + 0.14 * 45.0)).abs() < 0.3, "x {x}");
    // Without weak continuation the track ends where the cells turn ambiguous.
    let off = TrackConfig {
        weak_min_speed: -1.0,
        ..TrackConfig::default()
    };
    let t = walk_past_a_parked_car(&off);
    assert!(t.rows.len() < 60, "{} rows", t.rows.len());
}

#[test]
fn ambiguous_cells_never_start_a_track() {
    let frames: Vec<CategoricalGrid> = (0..30)
        .map(|k| {
            let mut g = grid_with(&[OrientedBox::new(5.0 + 0.14 * k as f64, 12.0, 0.0, 0.6, 0.5)]);
            for v in g.cells_mut() {
                if *v == FocalSet::D {
                    *v = FocalSet::M;
                }
            }
            g
        })
        .collect();
    let mut t = Tracker::new(&TrackConfig::default()).unwrap();
    for (k, grid) in frames.iter().enumerate() {
        t.step(&FrameInput {
            frame: k,
            time: 0.1 * k as f64,
            grid,
            evidence: &[],
            known: &[],
        })
        .unwrap();
    }
    assert!(t.finish().unwrap().rows.is_empty());
}

#[test]
fn a_car_driving_by_is_one_track_with_its_size_and_speed() {
    let frames: Vec<_> = (0..40)
        .map(|k| {
            let x = 10.0 + 0.8 * k as f64; // 8 m/s east
            (vec![OrientedBox::new(x, 15.0, 0.0, 4.5, 1.8)], vec![])
        })
        .collect();
    let t = run(&frames, &TrackConfig::default());
    assert_eq!(ids(&t).len(), 1, "{:?}", ids(&t));
    assert_eq!(t.rows.len(), 40);
    let mid = &t.rows[20];
    assert!((mid.obox.x - 26.0).abs() < 0.15, "x {}", mid.obox.x);
    assert!((mid.obox.y - 15.0).abs() < 0.15, "y {}", mid.obox.y);
    assert!(
        (mid.velocity[0] - 8.0).abs() < 0.3,
        "vx {}",
        mid.velocity[0]
    );
    assert!(
        mid.obox.heading.abs() < 0.05,
        "heading {}",
        mid.obox.heading
    );
    assert!(
        (mid.obox.length - 4.5).abs() < 0.3,
        "length {}",
        mid.obox.length
    );
    assert!(
        (mid.obox.width - 1.8).abs() < 0.3,
        "width {}",
        mid.obox.width
    );
}

#[test]
fn a_one_sided_view_keeps_its_visible_face_and_takes_the_size_from_the_track() {
    // A car seen whole for 20 frames, then only its rear face (the sensor behind it).
    let frames: Vec<(Vec<OrientedBox>, Vec<KnownObject>)> = (0..40)
        .map(|k| {
            let x = 10.0 + 0.5 * k as f64;
            let b = OrientedBox::new(x, 15.0, 0.0, 4.5, 1.8);
            if k < 20 {
                (vec![b], vec![])
            } else {
                // the rear face: a thin box at the back, 1.8 m wide
                let rear = OrientedBox::new(x - 2.25 + 0.1, 15.0, 0.0, 0.2, 1.8);
                (vec![rear], vec![])
            }
        })
        .collect();
    // In the rear view the car's body behind its rear face is unseen: unknown cells.
    let cfg = TrackConfig::default();
    let mut t = Tracker::new(&cfg).unwrap();
    for (k, (boxes, _)) in frames.iter().enumerate() {
        let mut grid = grid_with(boxes);
        if k >= 20 {
            let x = 10.0 + 0.5 * k as f64;
            let body = OrientedBox::new(x + 0.3, 15.0, 0.0, 4.5, 2.4);
            let g = *grid.geometry();
            for row in 0..g.height {
                for col in 0..g.width {
                    let (cx, cy) = g.cell_center(col, row);
                    if body.contains(cx, cy) && grid[(col, row)] != FocalSet::D {
                        grid[(col, row)] = FocalSet::THETA;
                    }
                }
            }
        }
        t.step(&FrameInput {
            frame: k,
            time: 0.1 * k as f64,
            grid: &grid,
            evidence: &[],
            known: &[],
        })
        .unwrap();
    }
    let t = t.finish().unwrap();
    assert_eq!(ids(&t).len(), 1);
    for r in t.rows.iter().filter(|r| r.frame >= 25) {
        let truth_x = 10.0 + 0.5 * r.frame as f64;
        assert!(
            (r.obox.x - truth_x).abs() < 0.3,
            "frame {}: x {} vs {}",
            r.frame,
            r.obox.x,
            truth_x
        );
    }
}

#[test]
fn two_neighbours_tracked_apart_stay_apart_when_they_touch() {
    // Two pedestrians walking north side by side, 1.5 m apart, then 0.3 m apart.
    let frames: Vec<_> = (0..60)
        .map(|k| {
            let y = 5.0 + 0.14 * k as f64;
            let gap = if k < 20 { 1.5 } else { 0.3 };
            (
                vec![
                    OrientedBox::new(20.0, y, 1.57, 0.5, 0.5),
                    OrientedBox::new(20.5 + gap, y, 1.57, 0.5, 0.5),
                ],
                vec![],
            )
        })
        .collect();
    let t = run(&frames, &TrackConfig::default());
    assert_eq!(ids(&t).len(), 2, "{:?}", ids(&t));
    for k in 0..60 {
        assert_eq!(t.at(k).len(), 2, "frame {k}");
    }
}

#[test]
fn three_walking_abreast_are_split_into_three_tracks() {
    // Three pedestrians abreast, 0.3 m gaps, walking north at 1.4 m/s: one cluster.
    let frames: Vec<_> = (0..60)
        .map(|k| {
            let y = 5.0 + 0.14 * k as f64;
            (
                (0..3)
                    .map(|i| OrientedBox::new(20.0 + 0.8 * i as f64, y, 1.57, 0.5, 0.5))
                    .collect(),
                vec![],
            )
        })
        .collect();
    let t = run(&frames, &TrackConfig::default());
    let late: Vec<_> = (30..60).map(|k| t.at(k).len()).collect();
    assert!(late.iter().all(|&n| n == 3), "{late:?}");
}

#[test]
fn known_objects_are_tracks_from_their_boxes() {
    let frames: Vec<_> = (0..10)
        .map(|k| {
            let b = OrientedBox::new(10.0 + 0.5 * k as f64, 10.0, 0.0, 4.5, 1.8);
            (vec![b], vec![KnownObject { key: 3, obox: b }])
        })
        .collect();
    let t = run(&frames, &TrackConfig::default());
    assert_eq!(ids(&t).len(), 1);
    assert!(t.rows.iter().all(|r| r.known && r.cells > 0));
    assert!((t.rows[5].velocity[0] - 5.0).abs() < 1e-9);
}

#[test]
fn a_blob_seen_twice_is_no_track() {
    let mut frames: Vec<_> = (0..2)
        .map(|_| (vec![OrientedBox::new(20.0, 10.0, 0.0, 0.6, 0.6)], vec![]))
        .collect();
    frames.extend((0..10).map(|_| (vec![], vec![])));
    let t = run(&frames, &TrackConfig::default());
    assert!(t.rows.is_empty());
}

#[test]
fn bad_input_is_a_typed_error() {
    let grid = grid_with(&[]);
    let mut t = Tracker::new(&TrackConfig::default()).unwrap();
    let f = |frame, time| FrameInput {
        frame,
        time,
        grid: &grid,
        evidence: &[],
        known: &[],
    };
    t.step(&f(1, 0.1)).unwrap();
    assert!(matches!(
        t.step(&f(1, 0.2)),
        Err(TrackError::FrameOrder { .. })
    ));
    assert!(matches!(
        t.step(&f(2, 0.05)),
        Err(TrackError::FrameOrder { .. })
    ));
    assert!(matches!(
        t.step(&f(3, f64::NAN)),
        Err(TrackError::NonFinite { .. })
    ));
    let known = [KnownObject {
        key: 0,
        obox: OrientedBox {
            x: f64::NAN,
            y: 0.0,
            heading: 0.0,
            length: 1.0,
            width: 1.0,
        },
    }];
    let bad = FrameInput {
        frame: 4,
        time: 0.4,
        grid: &grid,
        evidence: &[],
        known: &known,
    };
    assert!(matches!(t.step(&bad), Err(TrackError::NonFinite { .. })));
    let cfg = TrackConfig {
        birth_hits: 6,
        ..TrackConfig::default()
    };
    assert!(matches!(
        Tracker::new(&cfg),
        Err(TrackError::InvalidParameter {
            name: "birth_hits",
            ..
        })
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// A standing object that jumps farther than the gate is a new track;
    /// one that jumps well within it keeps its id.
    #[test]
    fn gating_never_matches_beyond_the_gate(jump in 0.3f64..6.0, gate in 0.8f64..4.0) {
        prop_assume!((jump - gate).abs() > 0.4);
        let cfg = TrackConfig { gate, ..TrackConfig::default() };
        let frames: Vec<_> = (0..20)
            .map(|k| {
                let x = if k < 10 { 20.0 } else { 20.0 + jump };
                (vec![OrientedBox::new(x, 15.0, 0.0, 0.6, 0.6)], vec![])
            })
            .collect();
        let t = run(&frames, &cfg);
        let before = t.at(9).first().map(|r| r.id);
        let after = t.at(12).first().map(|r| r.id);
        prop_assert!(before.is_some() && after.is_some());
        if jump > gate {
            prop_assert_ne!(before, after);
        } else {
            prop_assert_eq!(before, after);
        }
    }

    /// Bridged rows lie strictly inside their track's measured span, the
    /// gaps bridged are no longer than `bridge_max_s`, and a frame without a
    /// measurement of the track is never reported as measured.
    #[test]
    fn bridging_never_invents_frames_outside_a_track_span(
        seen in proptest::collection::vec(prop::bool::weighted(0.7), 20..60),
        bridge in 0.0f64..1.0,
    ) {
        let cfg = TrackConfig { bridge_max_s: bridge, min_track_frames: 1, ..TrackConfig::default() };
        let frames: Vec<_> = seen
            .iter()
            .enumerate()
            .map(|(k, &s)| {
                let b = OrientedBox::new(10.0 + 0.1 * k as f64, 15.0, 0.0, 0.6, 0.6);
                (if s { vec![b] } else { vec![] }, vec![])
            })
            .collect();
        let t = run(&frames, &cfg);
        for id in ids(&t) {
            let rows: Vec<_> = t.rows.iter().filter(|r| r.id == id).collect();
            let first = rows.first().unwrap();
            let last = rows.last().unwrap();
            prop_assert!(!first.interpolated && !last.interpolated);
            let mut gap = 0;
            for r in &rows {
                prop_assert!(r.interpolated || seen[r.frame]);
                if r.interpolated {
                    prop_assert!(r.cells == 0);
                    gap += 1;
                    prop_assert!(gap as f64 * 0.1 <= bridge + 1e-9);
                } else {
                    gap = 0;
                }
            }
            // consecutive frames: no hole inside a track
            for w in rows.windows(2) {
                prop_assert_eq!(w[1].frame, w[0].frame + 1);
            }
        }
    }
}
