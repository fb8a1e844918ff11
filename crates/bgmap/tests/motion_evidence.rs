//! The motion-evidence rule of `[map] passable = "motion_evidence"`: departures
//! and swept space, against the paper's rule, on histories written out.

use cogrid_bgmap::{MapParams, PassableRule, RunAccumulator};
use cogrid_dst_core::{FocalSet, MapSet};
use cogrid_grid::{CategoricalGrid, GridGeometry};
use proptest::prelude::*;

fn motion() -> MapParams {
    MapParams {
        passable: PassableRule::MotionEvidence,
        ..MapParams::default()
    }
}

/// Accumulates per-cell histories (one focal set per observation) on a 1-row map.
fn run(histories: &[Vec<FocalSet>], p: MapParams) -> Vec<MapSet> {
    let n = histories.len();
    let g = GridGeometry::new(0.0, 0.0, 0.2, n, 1).unwrap();
    let mut acc = RunAccumulator::new(g, p).unwrap();
    let len = histories.iter().map(Vec::len).max().unwrap_or(0);
    for t in 0..len {
        let mut obs = CategoricalGrid::filled(g, FocalSet::THETA);
        for (c, h) in histories.iter().enumerate() {
            if let Some(&a) = h.get(t) {
                obs[(c, 0)] = a;
            }
        }
        acc.add(&obs).unwrap();
    }
    acc.classify().cells().to_vec()
}

#[test]
fn a_busy_lane_seen_from_a_fixed_sensor_is_passable() {
    // Cars stand 8 frames on the cell, gaps of 10 frames: never t_f free in a row.
    let lane: Vec<FocalSet> = (0..6)
        .flat_map(|_| [vec![FocalSet::M; 8], vec![FocalSet::F; 10]].concat())
        .collect();
    assert_eq!(
        run(std::slice::from_ref(&lane), MapParams::default()),
        [MapSet::S]
    );
    assert_eq!(run(&[lane], motion()), [MapSet::P]);
}

#[test]
fn a_parked_car_and_a_wall_stay() {
    let parked = vec![FocalSet::M; 200];
    // A wall's edge: immovable runs and free runs alternate; immovable
    // occupancy never arms a departure.
    let wall: Vec<FocalSet> = (0..20)
        .flat_map(|_| [vec![FocalSet::I; 6], vec![FocalSet::F; 6]].concat())
        .collect();
    assert_eq!(run(&[parked, wall], motion()), [MapSet::S, MapSet::I]);
}

#[test]
fn a_path_never_seen_free_is_not_static() {
    // A car drives along a row of 30 cells seen only while it covers them:
    // each cell is occupied 6 frames, one cell later each frame.
    let path: Vec<Vec<FocalSet>> = (0..30)
        .map(|c| {
            (0..40)
                .map(|t| {
                    if t >= c && t < c + 6 {
                        FocalSet::M
                    } else {
                        FocalSet::THETA
                    }
                })
                .collect()
        })
        .collect();
    assert!(run(&path, MapParams::default())
        .iter()
        .all(|&s| s == MapSet::S));
    assert!(run(&path, motion()).iter().all(|&s| s == MapSet::THETA));
}

#[test]
fn classify_with_needs_the_departures_counted() {
    let g = GridGeometry::new(0.0, 0.0, 0.2, 1, 1).unwrap();
    let acc = RunAccumulator::new(g, MapParams::default()).unwrap();
    assert!(acc.classify_with(&motion()).is_err());
    let acc = RunAccumulator::new(g, motion()).unwrap();
    assert!(acc
        .classify_with(&MapParams {
            departure_free_frames: 9,
            ..motion()
        })
        .is_err());
    assert!(acc
        .classify_with(&MapParams {
            min_departures: 1,
            ..motion()
        })
        .is_ok());
}

fn history() -> impl Strategy<Value = Vec<FocalSet>> {
    let sets = [
        FocalSet::F,
        FocalSet::M,
        FocalSet::O,
        FocalSet::I,
        FocalSet::THETA,
        FocalSet::D,
    ];
    proptest::collection::vec(proptest::sample::select(sets.to_vec()), 0..120)
}

proptest! {
    /// The rule never makes P a cell that was never observed free, and it only
    /// ever adds P or Θ_M where the paper's rule said otherwise.
    #[test]
    fn never_passable_without_free_observations(hs in proptest::collection::vec(history(), 1..12), k in 1u32..4, m in 1u32..8) {
        let p = MapParams { min_departures: k, departure_free_frames: m, ..motion() };
        let with = run(&hs, p);
        let paper = run(&hs, MapParams::default());
        for ((h, &a), &b) in hs.iter().zip(&with).zip(&paper) {
            let free = h.iter().any(|&s| s == FocalSet::F || s == FocalSet::D);
            if !free {
                prop_assert_ne!(a, MapSet::P);
            }
            prop_assert!(a == b || a == MapSet::P || a == MapSet::THETA, "{a} vs paper {b}");
        }
    }
}
