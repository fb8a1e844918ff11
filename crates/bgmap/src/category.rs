//! The category of one observation of one cell: passable, immovable, static,
//! occupied-unclassified or unknown — the reading the run counters need.
//!
//! A mass is read with the "mostly X" predicate (Bel(X) > 0.5,
//! [`cogrid_dst_core::decision::MOSTLY_THRESHOLD`]), tested in this order:
//!
//! 1. **passable** if Bel(P) > 0.5 — mostly F, D or P = {F, D}. A moving road
//!    user (D) is passable: the space it drives over is road.
//! 2. **immovable** if Bel(I) > 0.5.
//! 3. **static** if Bel(M) > 0.5 — mostly M = {S, D} or S (Bel(S) ≤ Bel(M)).
//! 4. **occupied** (unclassified) if Bel(O) > 0.5, O = {I, S, D}.
//! 5. **unknown** otherwise: vacuous masses, sets such as {F, I}, and the
//!    conflict ∅ (Bel never counts m(∅), so a fully conflicting observation
//!    says nothing about the cell).
//!
//! Only P and M can both pass (through m(D)); the order gives P priority.
//! I is disjoint from P and from M, so its place in the order changes nothing.
//! For a categorical (binary) observation on a set A, Bel(X) is 1 if
//! ∅ ≠ A ⊆ X and 0 otherwise, so: F, D, P → passable; I → immovable;
//! S, M → static; {I,S}, {I,D}, O → occupied; everything else → unknown.

use cogrid_dst_core::{FocalSet, Mass};

/// How one observation reads for the run counters of one cell.
///
/// ```
/// use cogrid_bgmap::Category;
/// use cogrid_dst_core::{FocalSet, Mass};
/// assert_eq!(Category::of_set(FocalSet::D), Category::Passable);
/// assert_eq!(Category::of_set(FocalSet::M), Category::Static);
/// assert_eq!(Category::of_set(FocalSet::O), Category::Occupied);
/// assert_eq!(Category::of_set(FocalSet::EMPTY), Category::Unknown);
/// let m = Mass::simple_support(FocalSet::I, 0.6).unwrap();
/// assert_eq!(Category::of_mass(&m), Category::Immovable);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[repr(u8)]
pub enum Category {
    /// Vacuous, conflicting, or none of the others: says nothing.
    #[default]
    Unknown = 0,
    /// Mostly F, D or P.
    Passable = 1,
    /// Mostly I.
    Immovable = 2,
    /// Mostly M or S.
    Static = 3,
    /// Mostly O, without a class.
    Occupied = 4,
}

/// The category of each of the 16 focal sets, indexed by the set's bits.
const SET_CATEGORY: [Category; 16] = {
    let mut t = [Category::Unknown; 16];
    let mut i = 1;
    while i < 16 {
        let a = i as u8;
        t[i] = if a & !FocalSet::P.bits() == 0 {
            Category::Passable
        } else if a & !FocalSet::I.bits() == 0 {
            Category::Immovable
        } else if a & !FocalSet::M.bits() == 0 {
            Category::Static
        } else if a & !FocalSet::O.bits() == 0 {
            Category::Occupied
        } else {
            Category::Unknown
        };
        i += 1;
    }
    t
};

impl Category {
    /// The category of a categorical observation (all mass on `set`).
    #[inline]
    pub const fn of_set(set: FocalSet) -> Category {
        SET_CATEGORY[set.index()]
    }

    /// The category of a mass observation (see the module doc for the order).
    #[inline]
    pub fn of_mass(m: &Mass) -> Category {
        let v = m.as_array();
        let t = cogrid_dst_core::decision::MOSTLY_THRESHOLD;
        let (f, i, s, d) = (1, 2, 4, 8);
        let bel_p = v[f] + v[d] + v[f | d];
        if bel_p > t {
            return Category::Passable;
        }
        if v[i] > t {
            return Category::Immovable;
        }
        let bel_m = v[s] + v[d] + v[s | d];
        if bel_m > t {
            return Category::Static;
        }
        // Index order, as `decision::belief` sums it (same rounding at the boundary).
        let bel_o = v[i] + v[s] + v[i | s] + v[d] + v[i | d] + v[s | d] + v[i | s | d];
        if bel_o > t {
            return Category::Occupied;
        }
        Category::Unknown
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::decision::mostly;
    use proptest::prelude::*;

    fn reference(m: &Mass) -> Category {
        if mostly(m, FocalSet::P) {
            Category::Passable
        } else if mostly(m, FocalSet::I) {
            Category::Immovable
        } else if mostly(m, FocalSet::M) || mostly(m, FocalSet::S) {
            Category::Static
        } else if mostly(m, FocalSet::O) {
            Category::Occupied
        } else {
            Category::Unknown
        }
    }

    #[test]
    fn categorical_sets_match_the_mass_reading() {
        for a in FocalSet::subsets() {
            let m = Mass::categorical(a);
            assert_eq!(Category::of_set(a), reference(&m), "{a}");
            assert_eq!(Category::of_mass(&m), reference(&m), "{a}");
        }
    }

    #[test]
    fn named_sets() {
        use Category::*;
        let expect = [
            (FocalSet::EMPTY, Unknown),
            (FocalSet::F, Passable),
            (FocalSet::D, Passable),
            (FocalSet::P, Passable),
            (FocalSet::I, Immovable),
            (FocalSet::S, Static),
            (FocalSet::M, Static),
            (FocalSet::O, Occupied),
            (FocalSet::I | FocalSet::S, Occupied),
            (FocalSet::F | FocalSet::I, Unknown),
            (FocalSet::THETA, Unknown),
        ];
        for (a, c) in expect {
            assert_eq!(Category::of_set(a), c, "{a}");
        }
    }

    /// Many zero entries and exact ones, so the category boundaries get exercised.
    fn arb_mass() -> impl Strategy<Value = Mass> {
        cogrid_dst_core::strategies::mass()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn mass_reading_matches_dst_core_mostly(m in arb_mass()) {
            prop_assert_eq!(Category::of_mass(&m), reference(&m));
        }
    }
}
