//! Final grids: the fast categorical path and the dense path against the
//! dst-core map-priority rule, cell by cell; no conflict when the map has none.

use cogrid_bgmap::{BgmapError, MapFusion};
use cogrid_dst_core::rules::{MapPriority, Rule};
use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid, Raster};
use proptest::prelude::*;

const RES: f64 = 0.5;

fn map_geom() -> GridGeometry {
    GridGeometry::new(10.0, -4.0, RES, 7, 5).unwrap()
}

#[test]
fn the_papers_cases() {
    let cases = [
        (MapSet::P, FocalSet::O, FocalSet::D),
        (MapSet::P, FocalSet::F, FocalSet::F),
        (MapSet::I, FocalSet::O, FocalSet::I),
        (MapSet::I, FocalSet::F, FocalSet::I),
        (MapSet::S, FocalSet::M, FocalSet::S),
        (MapSet::S, FocalSet::F, FocalSet::S),
        (MapSet::P, FocalSet::THETA, FocalSet::P),
        (MapSet::THETA, FocalSet::M, FocalSet::M),
        (MapSet::THETA, FocalSet::F, FocalSet::F),
        (MapSet::P, FocalSet::EMPTY, FocalSet::P),
    ];
    let g = GridGeometry::new(0.0, 0.0, RES, cases.len(), 1).unwrap();
    let map = Raster::from_vec(g, cases.iter().map(|c| c.0).collect()).unwrap();
    let obs = CategoricalGrid::from_vec(g, cases.iter().map(|c| c.1).collect()).unwrap();
    let fusion = MapFusion::new(&map);
    let fin = fusion.fuse_categorical(&obs).unwrap();
    let want: Vec<FocalSet> = cases.iter().map(|c| c.2).collect();
    assert_eq!(fin.cells(), &want[..]);
    let dense = fusion.fuse_mass(&obs).unwrap();
    for (m, w) in dense.cells().iter().zip(&want) {
        assert_eq!(m.as_categorical(), Some(*w));
    }
}

fn arb_map() -> impl Strategy<Value = Raster<MapSet>> {
    proptest::collection::vec(0u8..8, 35).prop_map(|v| {
        Raster::from_vec(
            map_geom(),
            v.into_iter().map(MapSet::from_bits_retain).collect(),
        )
        .unwrap()
    })
}

/// A window on the map's lattice (may stick out), with its size.
fn arb_window_geom() -> impl Strategy<Value = GridGeometry> {
    (-3i64..9, -3i64..7, 1usize..9, 1usize..7).prop_map(|(c, r, w, h)| {
        let m = map_geom();
        GridGeometry::new(
            m.origin_x + c as f64 * RES,
            m.origin_y + r as f64 * RES,
            RES,
            w,
            h,
        )
        .unwrap()
    })
}

/// Up to four random focal sets plus a little mass on Θ.
fn arb_mass() -> impl Strategy<Value = Mass> {
    cogrid_dst_core::strategies::sparse_mass(4)
}

fn close(a: &Mass, b: &Mass) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-6)
}

/// The observation's cell seen at map cell (c, r), if the window covers it.
fn obs_at<T: Copy>(obs: &Raster<T>, c: usize, r: usize) -> Option<T> {
    let g = obs.geometry();
    let m = map_geom();
    let oc = c as i64 - ((g.origin_x - m.origin_x) / RES).round() as i64;
    let or = r as i64 - ((g.origin_y - m.origin_y) / RES).round() as i64;
    (oc >= 0 && or >= 0)
        .then(|| obs.get(oc as usize, or as usize).copied())
        .flatten()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn categorical_path_equals_the_rule_per_cell(
        map in arb_map(),
        g in arb_window_geom(),
        sets in proptest::collection::vec(0u8..16, 64),
    ) {
        let obs = CategoricalGrid::from_vec(g, sets[..g.len()].iter().map(|&b| FocalSet::from_bits_retain(b)).collect()).unwrap();
        let fusion = MapFusion::new(&map);
        let fin = fusion.fuse_categorical(&obs).unwrap();
        let mut reused = CategoricalGrid::filled(map_geom(), FocalSet::F);
        fusion.fuse_categorical_into(&obs, &mut reused).unwrap();
        prop_assert_eq!(&fin, &reused);
        let dense = fusion.fuse_mass(&obs).unwrap();
        for r in 0..5 {
            for c in 0..7 {
                let b = map[(c, r)].refine();
                let o = obs_at(&obs, c, r).unwrap_or(FocalSet::THETA);
                prop_assert_eq!(fin[(c, r)], MapPriority.combine_categorical(b, o).unwrap());
                let m = MapPriority.combine(&Mass::categorical(b), &Mass::categorical(o)).unwrap();
                prop_assert_eq!(m.as_categorical(), Some(fin[(c, r)]));
                prop_assert_eq!(dense[(c, r)].as_categorical(), Some(fin[(c, r)]));
            }
        }
    }

    #[test]
    fn dense_path_equals_the_rule_and_has_no_conflict(
        map in arb_map(),
        g in arb_window_geom(),
        masses in proptest::collection::vec(arb_mass(), 64),
    ) {
        let obs = MassGrid::from_vec(g, masses[..g.len()].to_vec()).unwrap();
        let fusion = MapFusion::new(&map);
        let fin = fusion.fuse_mass(&obs).unwrap();
        let mut reused = MassGrid::filled(map_geom(), Mass::categorical(FocalSet::EMPTY));
        fusion.fuse_mass_into(&obs, &mut reused).unwrap();
        prop_assert_eq!(&fin, &reused);
        let map_has_conflict = map.cells().iter().any(|s| s.is_empty());
        for r in 0..5 {
            for c in 0..7 {
                let b = Mass::categorical(map[(c, r)].refine());
                let o = obs_at(&obs, c, r).unwrap_or_else(Mass::vacuous);
                let want = MapPriority.combine(&b, &o).unwrap();
                prop_assert!(close(&fin[(c, r)], &want), "{:?} vs {:?}", fin[(c, r)], want);
                if !map[(c, r)].is_empty() {
                    prop_assert_eq!(fin[(c, r)].conflict(), 0.0);
                }
                let s: f32 = fin[(c, r)].as_array().iter().sum();
                prop_assert!((s - 1.0).abs() < 1e-4);
            }
        }
        if !map_has_conflict {
            prop_assert!(fin.cells().iter().all(|m| m.conflict() == 0.0));
        }
    }
}

#[test]
fn observation_off_the_lattice_is_an_error() {
    let fusion = MapFusion::new(&Raster::filled(map_geom(), MapSet::P));
    let off = GridGeometry::new(10.1, -4.0, RES, 2, 2).unwrap();
    assert!(matches!(
        fusion.fuse_categorical(&CategoricalGrid::filled(off, FocalSet::O)),
        Err(BgmapError::LatticeMismatch(_))
    ));
    let other_res = GridGeometry::new(10.0, -4.0, 0.25, 2, 2).unwrap();
    assert!(fusion
        .fuse_mass(&MassGrid::filled(other_res, Mass::vacuous()))
        .is_err());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// `fuse_decide_into` equals `fuse_mass` followed by grid's `decisions`
    /// and dst-core's `mostly(·, D)` on every cell, exactly, for dense and
    /// categorical observations.
    #[test]
    fn fuse_decide_equals_decisions_of_the_dense_final_grid(
        map in arb_map(),
        g in arb_window_geom(),
        masses in proptest::collection::vec(arb_mass(), 64),
        sets in proptest::collection::vec(0u8..16, 64),
        dyn_weight in 0.3f32..0.9,
    ) {
        // Some cells strongly dynamic, so the mask is not all false.
        let mut masses = masses[..g.len()].to_vec();
        for m in masses.iter_mut().step_by(3) {
            *m = Mass::from_pairs([(FocalSet::O, dyn_weight), (FocalSet::THETA, 1.0 - dyn_weight)]).unwrap();
        }
        let dense = MassGrid::from_vec(g, masses).unwrap();
        let cat = CategoricalGrid::from_vec(g, sets[..g.len()].iter().map(|&b| FocalSet::from_bits_retain(b)).collect()).unwrap();
        let fusion = MapFusion::new(&map);
        let mut decided = CategoricalGrid::filled(map_geom(), FocalSet::EMPTY);
        let mut dynamic = Raster::filled(map_geom(), false);
        for obs in [&dense as &dyn cogrid_bgmap::Observation, &cat] {
            fusion.fuse_decide_into(obs, &mut decided, &mut dynamic).unwrap();
            let fin = fusion.fuse_mass(obs).unwrap();
            prop_assert_eq!(&decided, &cogrid_grid::decision::decisions(&fin));
            let want: Vec<bool> = fin.cells().iter().map(|m| cogrid_dst_core::decision::mostly(m, FocalSet::D)).collect();
            prop_assert_eq!(dynamic.cells(), &want[..]);
        }
    }
}

#[test]
fn fuse_decide_buffers_of_the_wrong_size_are_errors() {
    let fusion = MapFusion::new(&Raster::filled(map_geom(), MapSet::P));
    let obs = CategoricalGrid::filled(map_geom(), FocalSet::O);
    let small = GridGeometry::new(10.0, -4.0, RES, 6, 5).unwrap();
    let mut decided = CategoricalGrid::filled(map_geom(), FocalSet::EMPTY);
    let mut dynamic = Raster::filled(small, false);
    assert!(matches!(
        fusion.fuse_decide_into(&obs, &mut decided, &mut dynamic),
        Err(BgmapError::GeometryMismatch { .. })
    ));
}
