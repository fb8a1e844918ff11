//! The map frame Θ_M: refine/coarsen laws, typed fusion, sparse round trips.

mod common;

use cogrid_dst_core::{rules, FocalSet, MapMass, MapSet, Mass, SparseMass};
use common::*;
use proptest::prelude::*;

#[test]
fn refinement_of_atoms() {
    assert_eq!(MapSet::P.refine(), FocalSet::P);
    assert_eq!(MapSet::I.refine(), FocalSet::I);
    assert_eq!(MapSet::S.refine(), FocalSet::S);
    assert_eq!(MapSet::THETA.refine(), FocalSet::THETA);
    assert_eq!(MapSet::EMPTY.refine(), FocalSet::EMPTY);
    assert_eq!((MapSet::I | MapSet::S).to_string(), "{I,S}");
    assert_eq!(MapSet::THETA.to_string(), "Θ_M");
}

#[test]
fn final_grid_cases_of_the_design() {
    // O on P → D, F on P → F, O on I → I, F on I → I, anything on Θ → itself, Θ on P → P.
    let cases = [
        (MapSet::P, FocalSet::O, FocalSet::D),
        (MapSet::P, FocalSet::F, FocalSet::F),
        (MapSet::I, FocalSet::O, FocalSet::I),
        (MapSet::I, FocalSet::F, FocalSet::I),
        (MapSet::S, FocalSet::M, FocalSet::S),
        (MapSet::S, FocalSet::F, FocalSet::S),
        (MapSet::THETA, FocalSet::D, FocalSet::D),
        (MapSet::THETA, FocalSet::F, FocalSet::F),
        (MapSet::P, FocalSet::THETA, FocalSet::P),
    ];
    for (map, obs, want) in cases {
        let fused = MapMass::categorical(map).fuse_observation(&Mass::categorical(obs));
        assert_eq!(fused.as_categorical(), Some(want), "{map} ⊕ {obs}");
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn coarsen_after_refine_is_identity(m in map_mass()) {
        prop_assert_eq!(m.refine().coarsen(), m);
        prop_assert_eq!(m.refine().coarsen_inner(), m);
        prop_assert!((m.refine().sum() - m.as_array().iter().sum::<f32>()).abs() <= 1e-6);
    }

    #[test]
    fn refine_after_coarsen_only_weakens(m in mass()) {
        let w = m.coarsen().refine();
        prop_assert!((w.sum() - m.sum()).abs() <= 1e-6);
        for a in FocalSet::subsets() {
            prop_assert!(w.belief(a) <= m.belief(a) + 1e-6, "Bel grew on {a}");
            prop_assert!(w.plausibility(a) + 1e-6 >= m.plausibility(a), "Pl shrank on {a}");
        }
        // Focal sets that are already refinements of map sets are untouched.
        for s in MapSet::subsets() {
            prop_assert!((w.get(s.refine()) - (m.coarsen().get(s))).abs() <= 1e-6);
        }
    }

    #[test]
    fn outer_and_inner_reductions_bracket_the_set(b in focal()) {
        prop_assert!(b.is_subset_of(MapSet::coarsen_outer(b).refine()));
        prop_assert!(MapSet::coarsen_inner(b).refine().is_subset_of(b));
        prop_assert_eq!(Mass::categorical(b).coarsen(), MapMass::categorical(MapSet::coarsen_outer(b)));
    }

    #[test]
    fn outer_reduction_is_smallest(b in focal(), s in map_set()) {
        // Any map set whose refinement contains b contains the outer reduction.
        if b.is_subset_of(s.refine()) {
            prop_assert!(s.contains(MapSet::coarsen_outer(b)));
        }
        if s.refine().is_subset_of(b) {
            prop_assert!(MapSet::coarsen_inner(b).contains(s));
        }
    }

    #[test]
    fn fuse_observation_is_map_priority_on_the_refinement(map in map_mass(), obs in mass()) {
        prop_assert_eq!(map.fuse_observation(&obs), rules::map_priority(&map.refine(), &obs));
        if map.get(MapSet::EMPTY) == 0.0 {
            prop_assert_eq!(map.fuse_observation(&obs).conflict(), 0.0);
        }
    }

    #[test]
    fn sparse_round_trip(m in mass()) {
        let s = SparseMass::from(&m);
        prop_assert_eq!(s.to_dense(), m);
        prop_assert_eq!(s.len(), m.focal_elements().count());
        prop_assert!(s.as_slice().windows(2).all(|w| w[0].0 < w[1].0));
        prop_assert!(s.iter().all(|(_, v)| v > 0.0));
        let again = SparseMass::from_pairs(s.iter()).unwrap();
        prop_assert_eq!(&again, &s);
        for a in FocalSet::subsets() {
            prop_assert_eq!(s.get(a), m.get(a));
        }
    }

    #[test]
    fn map_mass_round_trips_through_pairs(m in map_mass()) {
        let back = MapMass::from_pairs(m.focal_elements()).unwrap();
        prop_assert_eq!(back, m);
    }
}
