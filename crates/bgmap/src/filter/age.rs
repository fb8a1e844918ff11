//! Steps 1 and 2 of a filter step (discount, dynamic decay) and step 3's
//! combination on one mass.

use cogrid_dst_core::discount::DiscountRates;
use cogrid_dst_core::rules::{Conjunctive, MapPriority, Rule};
use cogrid_dst_core::{FocalSet, Mass};

use super::params::{DynamicDecay, FilterCombination, FilterParams};
use crate::BgmapError;

/// Steps 1 and 2 of the filter, parameters resolved.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ager {
    /// [`discount_dynamic`] with (α, α_D).
    TowardsFree(f32, f32),
    /// dst-core's per-set discounting.
    Rates(DiscountRates),
}

impl Ager {
    /// Steps 1 and 2 of the filter with `params`, ready to apply. Errors on bad rates.
    pub(crate) fn of(params: &FilterParams) -> Result<Ager, BgmapError> {
        params.validate()?;
        Ok(match params.dynamic_decay {
            DynamicDecay::TowardsFree => {
                Ager::TowardsFree(params.discount, params.dynamic_discount)
            }
            DynamicDecay::TowardsIgnorance => {
                let d = 1.0 - (1.0 - params.discount) * (1.0 - params.dynamic_discount);
                Ager::Rates(DiscountRates::dynamic(params.discount, d.clamp(0.0, 1.0))?)
            }
        })
    }

    /// Ages one mass by one step.
    #[inline]
    pub(crate) fn apply(&self, m: &Mass) -> Mass {
        match self {
            Ager::TowardsFree(a, ad) => discount_dynamic(m, *a, *ad),
            Ager::Rates(r) => r.apply(m),
        }
    }
}

/// Steps 1 and 2 of the filter on one mass with [`DynamicDecay::TowardsFree`]:
/// discount by α towards Θ, then decay D-without-F sets by α_D towards
/// A ∪ {F}. Keeps the total mass.
///
/// ```
/// use cogrid_bgmap::discount_dynamic;
/// use cogrid_dst_core::{FocalSet, Mass};
/// let d = discount_dynamic(&Mass::categorical(FocalSet::D), 0.1, 0.5);
/// assert!((d.get(FocalSet::D) - 0.45).abs() < 1e-6);
/// assert!((d.get(FocalSet::P) - 0.45).abs() < 1e-6);
/// assert!((d.get(FocalSet::THETA) - 0.1).abs() < 1e-6);
/// let i = discount_dynamic(&Mass::categorical(FocalSet::I), 0.1, 0.5);
/// assert!((i.get(FocalSet::I) - 0.9).abs() < 1e-6);
/// ```
#[inline]
pub fn discount_dynamic(m: &Mass, alpha: f32, alpha_d: f32) -> Mass {
    let v = m.as_array();
    let mut o = [0.0f32; 16];
    let mut moved = 0.0f32;
    for a in 0..15 {
        let t = alpha * v[a];
        o[a] = v[a] - t;
        moved += t;
    }
    o[15] = v[15] + moved;
    let (f, d) = (FocalSet::F.index(), FocalSet::D.index());
    for a in [d, d | 2, d | 4, d | 6] {
        let t = alpha_d * o[a];
        o[a] -= t;
        o[a | f] += t;
    }
    Mass::from_array_unchecked(o)
}

/// Step 3: the filter's combination of the discounted previous mass `prev`
/// with the observation `obs`.
#[inline]
pub(crate) fn combine(c: FilterCombination, prev: &Mass, obs: &Mass) -> Result<Mass, BgmapError> {
    Ok(match c {
        FilterCombination::ObservationPriority => MapPriority.combine(obs, prev)?,
        FilterCombination::Conjunctive => Conjunctive.combine(prev, obs)?,
    })
}

/// Step 3 with a vacuous observation (cells outside the window), without the
/// double sum: identity for `Conjunctive`; m(∅) moves to Θ for
/// `ObservationPriority`.
#[cfg(test)]
#[inline]
pub(crate) fn combine_vacuous(c: FilterCombination, prev: Mass) -> Mass {
    match c {
        FilterCombination::Conjunctive => prev,
        FilterCombination::ObservationPriority => {
            let mut v = *prev.as_array();
            if v[0] != 0.0 {
                v[15] += v[0];
                v[0] = 0.0;
            }
            Mass::from_array_unchecked(v)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::filter::ForwardFilter;
    use cogrid_grid::GridGeometry;
    use proptest::prelude::*;

    fn arb_mass() -> impl Strategy<Value = Mass> {
        cogrid_dst_core::strategies::mass()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        #[test]
        fn discount_keeps_mass_and_decays_d_faster(m in arb_mass(), a in 0.0f32..1.0, ad in 0.0f32..1.0) {
            let d = discount_dynamic(&m, a, ad);
            let s: f32 = d.as_array().iter().sum();
            prop_assert!((s - 1.0).abs() < 1e-4);
            prop_assert!(d.as_array().iter().all(|&v| v >= 0.0));
            prop_assert!((d.get(FocalSet::I) - (1.0 - a) * m.get(FocalSet::I)).abs() < 1e-6);
            prop_assert!((d.get(FocalSet::D) - (1.0 - a) * (1.0 - ad) * m.get(FocalSet::D)).abs() < 1e-6);
        }

        #[test]
        fn vacuous_shortcut_equals_the_rule(m in arb_mass()) {
            for c in [FilterCombination::ObservationPriority, FilterCombination::Conjunctive] {
                let fast = combine_vacuous(c, m);
                let slow = combine(c, &m, &Mass::vacuous()).unwrap();
                for (x, y) in fast.as_array().iter().zip(slow.as_array()) {
                    prop_assert!((x - y).abs() < 1e-6);
                }
            }
        }
    }

    #[test]
    fn towards_ignorance_fades_d_sets_alike() {
        let p = FilterParams {
            dynamic_decay: DynamicDecay::TowardsIgnorance,
            ..FilterParams::default()
        };
        let ager = Ager::of(&p).unwrap();
        let m = Mass::from_pairs([(FocalSet::D, 0.5), (FocalSet::I, 0.25), (FocalSet::P, 0.25)])
            .unwrap();
        let aged = ager.apply(&m);
        assert!((aged.get(FocalSet::D) - 0.5 * 0.45).abs() < 1e-6);
        assert!((aged.get(FocalSet::P) - 0.25 * 0.45).abs() < 1e-6);
        assert!((aged.get(FocalSet::I) - 0.25 * 0.9).abs() < 1e-6);
        // Towards free, the faded D mass lands on P instead.
        let free = Ager::of(&FilterParams::default()).unwrap().apply(&m);
        assert!((free.get(FocalSet::D) - 0.5 * 0.45).abs() < 1e-6);
        assert!((free.get(FocalSet::P) - (0.25 * 0.9 + 0.5 * 0.45)).abs() < 1e-6);
    }

    #[test]
    fn bad_rates_are_errors() {
        let g = GridGeometry::new(0.0, 0.0, 1.0, 1, 1).unwrap();
        let p = FilterParams {
            dynamic_discount: -0.1,
            ..FilterParams::default()
        };
        assert!(matches!(
            ForwardFilter::new(g, p),
            Err(BgmapError::BadParams(_))
        ));
        let p = FilterParams {
            discount: f32::NAN,
            ..FilterParams::default()
        };
        assert!(ForwardFilter::new(g, p).is_err());
    }
}
