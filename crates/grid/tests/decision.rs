//! Decisions, class counts and conversions between grid kinds.

use cogrid_dst_core::pignistic_unnormalised as pignistic_atoms;
use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::convert::{coarsen_to_map, refine_map, to_categorical, to_dense};
use cogrid_grid::decision::{decisions, label as decide, ClassCounts};
use cogrid_grid::{CategoricalGrid, GridError, GridGeometry, MapGrid, Raster};
use proptest::prelude::*;

fn geo(w: usize, h: usize) -> GridGeometry {
    GridGeometry::new(0.0, 0.0, 1.0, w, h).unwrap()
}

#[test]
fn decide_follows_the_documented_rule() {
    for s in FocalSet::subsets() {
        assert_eq!(decide(&Mass::categorical(s)), s, "categorical {s}");
    }
    let m = |p: &[(FocalSet, f32)]| Mass::from_pairs(p.iter().copied()).unwrap();
    assert_eq!(
        decide(&m(&[(FocalSet::O, 0.7), (FocalSet::THETA, 0.3)])),
        FocalSet::O
    );
    assert_eq!(
        decide(&m(&[(FocalSet::D, 0.4), (FocalSet::M, 0.6)])),
        FocalSet::D
    );
    assert_eq!(
        decide(&m(&[
            (FocalSet::F, 0.3),
            (FocalSet::I, 0.3),
            (FocalSet::THETA, 0.4)
        ])),
        FocalSet::F | FocalSet::I
    );
    assert_eq!(
        decide(&m(&[(FocalSet::EMPTY, 0.6), (FocalSet::F, 0.4)])),
        FocalSet::EMPTY
    );
    assert_eq!(
        decide(&m(&[(FocalSet::EMPTY, 0.4), (FocalSet::F, 0.6)])),
        FocalSet::F
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn pignistic_conserves_mass(v in proptest::collection::vec(0.0f32..1.0, 16)) {
        let sum: f32 = v.iter().sum::<f32>() + 1e-3;
        let mut a = [0f32; 16];
        for (x, y) in a.iter_mut().zip(&v) { *x = y / sum; }
        a[15] += 1.0 - a.iter().sum::<f32>();
        let m = Mass::from_array(a).unwrap();
        let b = pignistic_atoms(&m);
        prop_assert!((b.iter().sum::<f32>() + m.conflict() - 1.0).abs() < 1e-4);
        // Normalised, it is dst-core's BetP.
        let p = cogrid_dst_core::pignistic(&m).unwrap();
        for (bk, pk) in b.iter().zip(p.as_array()) {
            prop_assert!((bk / (1.0 - m.conflict()) - pk).abs() < 1e-4);
        }
        // The decision is never empty unless conflict dominates, and its atoms are the best.
        let d = decide(&m);
        if m.as_categorical().is_none() && !d.is_empty() {
            let best = b.iter().copied().fold(f32::MIN, f32::max);
            for (k, atom) in [FocalSet::F, FocalSet::I, FocalSet::S, FocalSet::D].iter().enumerate() {
                prop_assert_eq!(d.contains(*atom), best - b[k] <= 1e-6);
            }
        }
    }
}

#[test]
fn counts_and_conversions() {
    let mut g = CategoricalGrid::filled(geo(4, 2), FocalSet::F);
    g[(0, 0)] = FocalSet::D;
    g[(3, 1)] = FocalSet::EMPTY;
    let c = ClassCounts::of(&g);
    assert_eq!(
        (
            c.get(FocalSet::F),
            c.get(FocalSet::D),
            c.get(FocalSet::EMPTY),
            c.total()
        ),
        (6, 1, 1, 8)
    );
    assert_eq!(c.iter().count(), 3);

    let d = to_dense(&g);
    assert_eq!(to_categorical(&d).unwrap(), g);
    assert_eq!(decisions(&d), g);
    assert_eq!(ClassCounts::of_decisions(&d), c);
    let mut graded = d.clone();
    graded[(2, 1)] = Mass::simple_support(FocalSet::I, 0.6).unwrap();
    assert!(matches!(
        to_categorical(&graded),
        Err(GridError::NotCategorical { col: 2, row: 1 })
    ));
    assert_eq!(decisions(&graded)[(2, 1)], FocalSet::I);

    let m: MapGrid =
        Raster::from_vec(geo(3, 1), vec![MapSet::P, MapSet::I, MapSet::THETA]).unwrap();
    let r = refine_map(&m);
    assert_eq!(r.cells(), &[FocalSet::P, FocalSet::I, FocalSet::THETA]);
    assert_eq!(coarsen_to_map(&r).unwrap(), m);
    assert_eq!(ClassCounts::of_map(&m).get(FocalSet::P), 1);
    assert!(matches!(
        coarsen_to_map(&g),
        Err(GridError::NotMapSet { col: 0, row: 0, .. })
    ));
}

#[test]
fn coarsen_set_inverts_refine_exactly() {
    use cogrid_grid::convert::coarsen_set;
    for m in MapSet::subsets() {
        assert_eq!(coarsen_set(m.refine()), Some(m), "{m:?}");
    }
    for s in FocalSet::subsets() {
        match coarsen_set(s) {
            Some(m) => assert_eq!(m.refine(), s),
            None => assert_ne!(s.contains(FocalSet::F), s.contains(FocalSet::D), "{s}"),
        }
    }
}
