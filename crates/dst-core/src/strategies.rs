//! Property-testing kit (feature `proptest`): strategies for the types of
//! this crate, and [`Arbitrary`] impls, so a downstream crate writes
//! `m in any::<Mass>()` or `m in strategies::sparse_mass(4)`.
//!
//! Every generated mass is valid ([`Mass::from_array`] accepts it: entries
//! ≥ 0, sum 1 within [`MASS_TOLERANCE`](crate::MASS_TOLERANCE); weights are
//! normalised in f64, so the sum is 1 within 10⁻⁵ in f32). Zeros and
//! exact ones are drawn often, so boundaries (categorical masses, empty
//! entries) are exercised.
//!
//! | strategy | what | m(∅) |
//! |---|---|---|
//! | [`mass`] (= `any::<Mass>()`) | 16 weights, each 0 (½), uniform in [0, 1) (⅓) or 1 (⅙), normalised; all zero gives the vacuous mass | any |
//! | [`normal_mass`] | as [`mass`] | 0 |
//! | [`sparse_mass`]`(k)` | 1 to `k` focal sets (any of the 16) with weights in [0, 1), plus 10⁻³ on Θ, normalised | any |
//! | [`sparse_normal_mass`]`(k)` | 1 to `k` non-empty focal sets with weights in [0.01, 1), normalised (often highly conflicting with another) | 0 |
//! | [`focal_set`] (= `any::<FocalSet>()`) | one of the 16 subsets of Θ, uniformly | — |
//! | [`map_mass`] (= `any::<MapMass>()`) | as [`mass`] on the 8 subsets of Θ_M | any |
//! | [`map_set`] (= `any::<MapSet>()`) | one of the 8 subsets of Θ_M | — |
//!
//! # Tolerances of the derived laws
//!
//! With `TOL` = [`COMBINATION_TOLERANCE`](crate::rules::COMBINATION_TOLERANCE)
//! (2·10⁻⁶, per focal set, the fast kernels against the textbook double
//! sums), on these strategies, the laws this crate's own tests check hold:
//!
//! | law | tolerance (max over focal sets) |
//! |---|---|
//! | commutativity of conjunctive, disjunctive, Yager, Dempster | exact (`==`) |
//! | commutativity of Dubois–Prade | `TOL` |
//! | associativity of conjunctive, disjunctive (two fast combinations per side) | `3 · TOL` |
//! | vacuous (∅ for disjunctive) is neutral | `TOL`; Dempster `2 · TOL` |
//! | mass conservation (sum of a combination) | `1e-5` on the sum, no entry < 0 |
//! | categorical inputs give the set operation | exact |
//! | De Morgan duality conjunctive ↔ disjunctive | `2 · TOL` |
//! | q₁₂ = q₁·q₂, Möbius round trip | `TOL` |
//! | Dempster = normalised conjunctive (on [`normal_mass`]) | `1e-6` |
//! | discounting by α keeps the sum | `1e-6` |
//!
//! # Examples
//!
//! ```
//! use cogrid_dst_core::{rules::{self, COMBINATION_TOLERANCE}, strategies, Mass};
//! use proptest::prelude::*;
//!
//! proptest! {
//!     #![proptest_config(ProptestConfig::with_cases(32))]
//!     // `#[test]` in a test file; a plain function here, called below.
//!     fn vacuous_is_neutral(m in any::<Mass>(), s in strategies::sparse_mass(3)) {
//!         prop_assert!(rules::conjunctive(&m, &Mass::vacuous()).max_abs_diff(&m) <= COMBINATION_TOLERANCE);
//!         prop_assert!((s.sum() - 1.0).abs() <= 1e-5);
//!     }
//! }
//! # fn main() { vacuous_is_neutral(); }
//! ```

use ::proptest::arbitrary::Arbitrary;
use ::proptest::prelude::*;
use ::proptest::strategy::BoxedStrategy;

use crate::{FocalSet, MapMass, MapSet, Mass};

/// `w` normalised in f64; the vacuous mass when every weight is zero.
fn normalise16(mut w: [f64; 16], allow_empty: bool) -> Mass {
    if !allow_empty {
        w[0] = 0.0;
    }
    let s: f64 = w.iter().sum();
    if s <= 0.0 {
        return Mass::vacuous();
    }
    let mut m = [0.0f32; 16];
    for (o, x) in m.iter_mut().zip(w) {
        *o = (x / s) as f32;
    }
    Mass::from_array(m).expect("normalised weights are a valid mass")
}

/// One weight: 0 (½), uniform in [0, 1) (⅓), or 1 (⅙).
fn weight() -> impl Strategy<Value = f64> {
    prop_oneof![3 => Just(0.0), 2 => 0.0f64..1.0, 1 => Just(1.0)]
}

/// A valid mass on Θ, possibly with m(∅) > 0, often with zero entries.
pub fn mass() -> impl Strategy<Value = Mass> {
    ::proptest::array::uniform16(weight()).prop_map(|w| normalise16(w, true))
}

/// A valid mass with m(∅) = 0.
pub fn normal_mass() -> impl Strategy<Value = Mass> {
    ::proptest::array::uniform16(weight()).prop_map(|w| normalise16(w, false))
}

/// A mass with 1 to `max_sets` random focal sets (∅ allowed) plus 10⁻³ on
/// Θ (so it is never empty), normalised.
///
/// # Panics
///
/// If `max_sets` is 0.
pub fn sparse_mass(max_sets: usize) -> impl Strategy<Value = Mass> {
    assert!(max_sets > 0, "sparse_mass needs at least one focal set");
    ::proptest::collection::vec((0usize..16, 0.0f64..1.0), 1..=max_sets).prop_map(|pairs| {
        let mut w = [0.0f64; 16];
        for (s, v) in pairs {
            w[s] += v;
        }
        w[15] += 1e-3;
        normalise16(w, true)
    })
}

/// A mass with 1 to `max_sets` non-empty focal sets and m(∅) = 0, normalised.
///
/// # Panics
///
/// If `max_sets` is 0.
pub fn sparse_normal_mass(max_sets: usize) -> impl Strategy<Value = Mass> {
    assert!(
        max_sets > 0,
        "sparse_normal_mass needs at least one focal set"
    );
    ::proptest::collection::vec((1usize..16, 0.01f64..1.0), 1..=max_sets).prop_map(|pairs| {
        let mut w = [0.0f64; 16];
        for (s, v) in pairs {
            w[s] += v;
        }
        normalise16(w, false)
    })
}

/// Any focal set of Θ (the 16 subsets, ∅ and Θ included).
pub fn focal_set() -> impl Strategy<Value = FocalSet> {
    (0u8..16).prop_map(FocalSet::from_bits_retain)
}

/// A valid map-frame mass (on the 8 subsets of Θ_M), possibly with m(∅) > 0.
#[allow(
    clippy::missing_panics_doc,
    reason = "weights normalised in f64 sum to 1 within `MASS_TOLERANCE` in f32"
)]
pub fn map_mass() -> impl Strategy<Value = MapMass> {
    ::proptest::array::uniform8(weight()).prop_map(|w| {
        let s: f64 = w.iter().sum();
        if s <= 0.0 {
            return MapMass::vacuous();
        }
        let mut m = [0.0f32; 8];
        for (o, x) in m.iter_mut().zip(w) {
            *o = (x / s) as f32;
        }
        MapMass::from_array(m).expect("normalised weights are a valid map mass")
    })
}

/// Any map set (the 8 subsets of Θ_M).
#[allow(
    clippy::missing_panics_doc,
    reason = "every value below 8 is a map set"
)]
pub fn map_set() -> impl Strategy<Value = MapSet> {
    (0u8..8).prop_map(|b| MapSet::from_bits(b).expect("3 bits are a map set"))
}

impl Arbitrary for Mass {
    type Parameters = ();
    type Strategy = BoxedStrategy<Mass>;
    /// [`mass`].
    fn arbitrary_with(_: ()) -> Self::Strategy {
        mass().boxed()
    }
}

impl Arbitrary for FocalSet {
    type Parameters = ();
    type Strategy = BoxedStrategy<FocalSet>;
    /// [`focal_set`].
    fn arbitrary_with(_: ()) -> Self::Strategy {
        focal_set().boxed()
    }
}

impl Arbitrary for MapMass {
    type Parameters = ();
    type Strategy = BoxedStrategy<MapMass>;
    /// [`map_mass`].
    fn arbitrary_with(_: ()) -> Self::Strategy {
        map_mass().boxed()
    }
}

impl Arbitrary for MapSet {
    type Parameters = ();
    type Strategy = BoxedStrategy<MapSet>;
    /// [`map_set`].
    fn arbitrary_with(_: ()) -> Self::Strategy {
        map_set().boxed()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        #[test]
        fn every_strategy_gives_valid_masses(
            m in mass(), n in normal_mass(), s in sparse_mass(4), t in sparse_normal_mass(3), mm in map_mass()
        ) {
            for x in [m, n, s, t] {
                prop_assert!(Mass::from_array(*x.as_array()).is_ok());
                prop_assert!((x.sum() - 1.0).abs() <= 1e-5);
            }
            prop_assert_eq!(n.conflict(), 0.0);
            prop_assert_eq!(t.conflict(), 0.0);
            prop_assert!(MapMass::from_array(*mm.as_array()).is_ok());
            let focal = s.as_array().iter().filter(|&&x| x > 0.0).count();
            prop_assert!((1..=5).contains(&focal), "{} focal sets", focal);
        }
    }
}
