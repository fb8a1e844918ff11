//! The filter step with a binary observation, specialised per observed set.
//!
//! Steps 1–3 of [`crate::filter`] are linear in the previous mass m when the
//! observation is categorical (one set C): aging (discount and dynamic decay)
//! is linear, and the combination with a categorical mass sends each m'(X)
//! to one set. For each of the 16 sets C, the image of every unit mass e_X
//! is computed once per [`FilterParams`](crate::FilterParams) with the
//! straightforward per-cell code ([`Ager::apply`] then the one-set kernel of
//! [`crate::kernels`]). When all 16 images are the same e_A, the step is
//! m ↦ (Σ m)·e_A: a sum of 16 floats instead of aging and folding. Under the
//! default [`FilterCombination::ObservationPriority`] that holds for every
//! atom C (X ∩ C is C or ∅, and ∅ goes to C): an observed F, I, S or D cell
//! forgets its past. Other sets (Θ, O, M, …) take aging + fold.
//!
//! (A dense 16 × 16 matrix per set, one matrix–vector product per cell, was
//! measured slower than aging + fold on the bench machine: 256
//! multiply-adds against about 60 operations.)
//!
//! Equal to the per-cell code up to float rounding (the collapse sums in
//! another order): tested here against dst-core's rules, and through the
//! filter in `tests/filter.rs`.

use cogrid_dst_core::{FocalSet, Mass};

use super::age::Ager;
use super::params::FilterCombination;
use cogrid_dst_core::rules::one_set::{
    conjunctive as conjunctive_categorical, map_priority as map_priority_categorical_map,
};

/// How one observed set transforms the previous mass.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Route {
    /// Everything goes to one set: m ↦ (Σ m)·e_A.
    Collapse(usize),
    /// Aging, then the one-set kernel of the observed set.
    Fold,
}

/// The step of one filter, specialised per observed set.
#[derive(Debug, Clone)]
pub(crate) struct StepTables {
    routes: [Route; 16],
    ager: Ager,
    comb: FilterCombination,
}

impl StepTables {
    /// The tables of one filter: aging `ager`, combination `comb`.
    pub(crate) fn new(ager: Ager, comb: FilterCombination) -> Self {
        let mut routes = [Route::Fold; 16];
        for (c, route) in routes.iter_mut().enumerate() {
            let set = FocalSet::from_bits_retain(c as u8);
            let images: Vec<[f32; 16]> = FocalSet::subsets()
                .map(|x| {
                    let aged = ager.apply(&Mass::categorical(x));
                    *match comb {
                        FilterCombination::ObservationPriority => {
                            map_priority_categorical_map(set, &aged)
                        }
                        FilterCombination::Conjunctive => conjunctive_categorical(set, &aged),
                    }
                    .as_array()
                })
                .collect();
            if let Some(a) = collapse_target(&images) {
                *route = Route::Collapse(a);
            }
        }
        StepTables { routes, ager, comb }
    }

    /// The aging step alone (steps 1–2).
    #[inline]
    pub(crate) fn ager(&self) -> &Ager {
        &self.ager
    }

    /// One step of `m` with the categorical observation `c`.
    #[inline(always)]
    pub(crate) fn step(&self, c: FocalSet, m: &Mass) -> Mass {
        match self.routes[c.bits() as usize & 15] {
            Route::Collapse(a) => {
                let mut o = [0.0f32; 16];
                o[a] = sum16(m.as_array());
                Mass::from_array_unchecked(o)
            }
            Route::Fold => {
                let aged = self.ager.apply(m);
                match self.comb {
                    FilterCombination::ObservationPriority => {
                        map_priority_categorical_map(c, &aged)
                    }
                    FilterCombination::Conjunctive => conjunctive_categorical(c, &aged),
                }
            }
        }
    }
}

/// `Some(a)` if every image is e_a (its one non-zero within 1e-6 of 1).
fn collapse_target(m: &[[f32; 16]]) -> Option<usize> {
    let a = m[0].iter().position(|&v| v != 0.0)?;
    m.iter()
        .all(|col| {
            col.iter().enumerate().all(|(i, &v)| {
                if i == a {
                    (v - 1.0).abs() <= 1e-6
                } else {
                    v == 0.0
                }
            })
        })
        .then_some(a)
}

/// Σ v, pairwise (vectorises).
#[inline(always)]
fn sum16(v: &[f32; 16]) -> f32 {
    let mut h = [0.0f32; 8];
    for i in 0..8 {
        h[i] = v[i] + v[i + 8];
    }
    let mut q = [0.0f32; 4];
    for i in 0..4 {
        q[i] = h[i] + h[i + 4];
    }
    (q[0] + q[2]) + (q[1] + q[3])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::age::{combine, combine_vacuous};
    use crate::{DynamicDecay, FilterParams};
    use proptest::prelude::*;

    fn arb_mass() -> impl Strategy<Value = Mass> {
        cogrid_dst_core::strategies::sparse_mass(7)
    }

    fn params(a: f32, ad: f32, to_free: bool, conj: bool) -> FilterParams {
        FilterParams {
            discount: a,
            dynamic_discount: ad,
            dynamic_decay: if to_free {
                DynamicDecay::TowardsFree
            } else {
                DynamicDecay::TowardsIgnorance
            },
            combination: if conj {
                FilterCombination::Conjunctive
            } else {
                FilterCombination::ObservationPriority
            },
            ..FilterParams::default()
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// The table step equals aging then dst-core's rule with the
        /// categorical observation, and the Θ table equals the vacuous
        /// shortcut of the straightforward code, within 2e-6 per set.
        #[test]
        fn table_step_equals_the_rules(
            m in arb_mass(), c in 0u8..16, a in 0.0f32..1.0, ad in 0.0f32..1.0,
            to_free in any::<bool>(), conj in any::<bool>(),
        ) {
            let p = params(a, ad, to_free, conj);
            let ager = Ager::of(&p).unwrap();
            let t = StepTables::new(ager, p.combination);
            let c = FocalSet::from_bits_retain(c);
            let want = combine(p.combination, &ager.apply(&m), &Mass::categorical(c)).unwrap();
            let got = t.step(c, &m);
            prop_assert!(got.max_abs_diff(&want) <= 2e-6, "{:?} vs {:?}", got, want);
            let vac = combine_vacuous(p.combination, ager.apply(&m));
            prop_assert!(t.step(FocalSet::THETA, &m).max_abs_diff(&vac) <= 2e-6);
        }
    }

    #[test]
    fn atoms_collapse_under_observation_priority() {
        let t = StepTables::new(
            Ager::of(&FilterParams::default()).unwrap(),
            FilterCombination::ObservationPriority,
        );
        for a in [FocalSet::F, FocalSet::I, FocalSet::S, FocalSet::D] {
            assert_eq!(t.routes[a.index()], Route::Collapse(a.index()));
        }
        for a in [FocalSet::THETA, FocalSet::O, FocalSet::M, FocalSet::P] {
            assert_eq!(t.routes[a.index()], Route::Fold);
        }
        let t = StepTables::new(
            Ager::of(&FilterParams::default()).unwrap(),
            FilterCombination::Conjunctive,
        );
        // Only the empty observation sends everything to one set (∅).
        assert_eq!(t.routes[0], Route::Collapse(0));
        assert!(t.routes[1..].iter().all(|r| *r == Route::Fold));
    }
}
