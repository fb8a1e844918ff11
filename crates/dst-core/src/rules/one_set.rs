//! One-set kernels: rules whose first argument is categorical (all its mass
//! on one set B) — a background-map cell (final grids), or a binary
//! observation (the temporal filter). One pass of static folds, no scatter.
//!
//! With B fixed, B ∩ C = A holds exactly for C = A ∪ X, X ⊆ Θ ∖ B. So
//! folding away, one by one, each atom j ∉ B (m(C) joins m(C ∖ {j})) leaves
//! v\[A\] = Σ_{C ∩ B = A} m(C) — the conjunctive combination with the
//! categorical mass on B. The map-priority rule then moves v\[∅\] (the mass
//! disjoint from B) to B. B is dispatched to a compile-time constant, so each
//! case is straight-line code; spatially coherent maps predict the dispatch.

use crate::{FocalSet, Mass};

/// The map-priority rule with a categorical first (map) mass m_map(B) = 1:
/// each m_obs(C) goes to B ∩ C, or to B when that is empty. Equals
/// `MapPriority.combine(&Mass::categorical(map), obs)` up to float rounding.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::rules::{one_set, MapPriority, Rule};
/// use cogrid_dst_core::{FocalSet, Mass};
/// let obs = Mass::from_pairs([(FocalSet::O, 0.6), (FocalSet::F, 0.3), (FocalSet::THETA, 0.1)]).unwrap();
/// let fin = one_set::map_priority(FocalSet::P, &obs);
/// assert!((fin.get(FocalSet::D) - 0.6).abs() < 1e-6);
/// assert!((fin.get(FocalSet::F) - 0.3).abs() < 1e-6);
/// assert!((fin.get(FocalSet::P) - 0.1).abs() < 1e-6);
/// let rule = MapPriority.combine(&Mass::categorical(FocalSet::P), &obs).unwrap();
/// assert!(fin.as_array().iter().zip(rule.as_array()).all(|(a, b)| (a - b).abs() < 1e-6));
/// ```
#[inline]
pub fn map_priority(map: FocalSet, obs: &Mass) -> Mass {
    Mass::from_array_unchecked(dispatch::<true>(map, obs.as_array()))
}

/// The unnormalised conjunctive rule with a categorical mass on `a`:
/// m(C) goes to A ∩ C (conflict stays on ∅). Equals
/// `Conjunctive.combine(&Mass::categorical(a), m)` up to float rounding.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::one_set, FocalSet, Mass};
/// let m = Mass::from_pairs([(FocalSet::O, 0.5), (FocalSet::F, 0.5)]).unwrap();
/// let c = one_set::conjunctive(FocalSet::P, &m);
/// assert_eq!((c.get(FocalSet::D), c.get(FocalSet::F)), (0.5, 0.5));
/// ```
#[inline]
pub fn conjunctive(a: FocalSet, m: &Mass) -> Mass {
    Mass::from_array_unchecked(dispatch::<false>(a, m.as_array()))
}

/// The map-priority rule with a dense first mass `a`: each a(B)·b(C) goes to
/// B ∩ C, or to B when that is empty — `MapPriority.combine(a, b)`. When `a`
/// has one focal set B (common in filtered grids: an atom observed under
/// the filter's default combination leaves exactly that atom), this is
/// a(B) times the one-set kernel of B; otherwise dst-core's rule. Equal to
/// `MapPriority.combine(a, b)` up to float rounding.
#[inline]
#[allow(
    clippy::missing_panics_doc,
    reason = "the `expect` follows a count of exactly one non-zero value"
)]
pub fn map_priority_dense(a: &Mass, b: &Mass) -> Mass {
    let v = a.as_array();
    let nonzero = v.iter().filter(|&&x| x != 0.0).count();
    if nonzero == 1 {
        let i = v.iter().position(|&x| x != 0.0).expect("one non-zero");
        let k = dispatch::<true>(FocalSet::from_bits_retain(i as u8), b.as_array());
        let w = v[i];
        let mut o = [0.0f32; 16];
        for (oa, ka) in o.iter_mut().zip(k) {
            *oa = w * ka;
        }
        return Mass::from_array_unchecked(o);
    }
    super::map_priority(a, b)
}

#[inline(always)]
fn dispatch<const PRIORITY: bool>(b: FocalSet, v: &[f32; 16]) -> [f32; 16] {
    match b.bits() {
        0 => fold::<0, PRIORITY>(v),
        1 => fold::<1, PRIORITY>(v),
        2 => fold::<2, PRIORITY>(v),
        3 => fold::<3, PRIORITY>(v),
        4 => fold::<4, PRIORITY>(v),
        5 => fold::<5, PRIORITY>(v),
        6 => fold::<6, PRIORITY>(v),
        7 => fold::<7, PRIORITY>(v),
        8 => fold::<8, PRIORITY>(v),
        9 => fold::<9, PRIORITY>(v),
        10 => fold::<10, PRIORITY>(v),
        11 => fold::<11, PRIORITY>(v),
        12 => fold::<12, PRIORITY>(v),
        13 => fold::<13, PRIORITY>(v),
        14 => fold::<14, PRIORITY>(v),
        _ => fold::<15, PRIORITY>(v),
    }
}

/// The kernel for one set B known at compile time (see the module doc).
#[inline(always)]
fn fold<const B: usize, const PRIORITY: bool>(v: &[f32; 16]) -> [f32; 16] {
    let mut v = *v;
    let mut j = 1;
    while j < 16 {
        if B & j == 0 {
            for c in 0..16 {
                if c & j != 0 {
                    v[c ^ j] += v[c];
                    v[c] = 0.0;
                }
            }
        }
        j <<= 1;
    }
    if PRIORITY {
        let t = v[0];
        v[0] = 0.0;
        v[B] += t;
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::{Conjunctive, MapPriority, Rule};
    use proptest::prelude::*;

    fn close(a: &Mass, b: &Mass) -> bool {
        a.as_array()
            .iter()
            .zip(b.as_array())
            .all(|(x, y)| (x - y).abs() < 1e-6)
    }

    #[test]
    fn categorical_pairs_equal_the_rules() {
        for b in FocalSet::subsets() {
            for c in FocalSet::subsets() {
                let m = Mass::categorical(c);
                let want = MapPriority.combine_categorical(b, c).unwrap();
                assert_eq!(map_priority(b, &m).as_categorical(), Some(want));
                assert_eq!(conjunctive(b, &m).as_categorical(), Some(b & c));
            }
        }
    }

    /// Up to five random focal sets plus a little mass on Θ.
    fn arb_mass() -> impl Strategy<Value = Mass> {
        crate::strategies::sparse_mass(5)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn kernels_equal_the_dst_core_rules(b in 0u8..16, m in arb_mass()) {
            let b = FocalSet::from_bits_retain(b);
            let cat = Mass::categorical(b);
            prop_assert!(close(&map_priority(b, &m), &MapPriority.combine(&cat, &m).unwrap()));
            prop_assert!(close(&conjunctive(b, &m), &Conjunctive.combine(&cat, &m).unwrap()));
        }

        #[test]
        fn dense_map_priority_equals_the_rule(a in arb_mass(), b in arb_mass(), one in 0u8..16, w in 0.0f32..1.0, single in any::<bool>()) {
            // Either a general mass or one with a single focal set of weight w.
            let a = if single {
                let mut v = [0.0f32; 16];
                v[one as usize] = w.max(1e-3);
                Mass::from_array_unchecked(v)
            } else {
                a
            };
            prop_assert!(close(&map_priority_dense(&a, &b), &MapPriority.combine(&a, &b).unwrap()));
        }
    }
}
