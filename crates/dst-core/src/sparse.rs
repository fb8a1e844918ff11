//! Sparse mass functions: only the focal sets, for building and inspecting.
//!
//! A [`SparseMass`] is a short list of (focal set, mass) pairs, sorted by set
//! index, with no zero and no repeated set, held inline (no allocation up to 8
//! focal sets). It converts to and from the dense [`Mass`] losslessly.

use smallvec::SmallVec;

use crate::mass::{check_in_theta, check_sum, check_value};
use crate::{FocalSet, Mass, MassError};

/// Inline capacity of [`SparseMass`] before it spills to the heap.
pub const SPARSE_INLINE: usize = 8;

/// A mass function on Θ as its focal elements (m > 0), sorted by set index.
///
/// ```
/// use cogrid_dst_core::{FocalSet, Mass, SparseMass};
/// let s = SparseMass::from_pairs([(FocalSet::O, 0.5), (FocalSet::THETA, 0.25), (FocalSet::O, 0.25)]).unwrap();
/// assert_eq!(s.len(), 2);
/// assert_eq!(s.get(FocalSet::O), 0.75);
/// let dense: Mass = s.to_dense();
/// assert_eq!(SparseMass::from(&dense), s);
/// assert_eq!(s.to_string(), "{O: 0.75, Θ: 0.25}");
/// ```
#[derive(Clone, PartialEq, Default)]
pub struct SparseMass {
    elems: SmallVec<[(FocalSet, f32); SPARSE_INLINE]>,
}

impl SparseMass {
    /// The vacuous mass m(Θ) = 1.
    pub fn vacuous() -> SparseMass {
        SparseMass::categorical(FocalSet::THETA)
    }

    /// The categorical mass m(A) = 1.
    pub fn categorical(a: FocalSet) -> SparseMass {
        let mut elems = SmallVec::new();
        elems.push((a & FocalSet::THETA, 1.0));
        SparseMass { elems }
    }

    /// From `(set, mass)` pairs: repeated sets add up, zeros are dropped.
    /// Validated like [`Mass::from_pairs`] (finite, ≥ 0,
    /// Σ = 1 ± [`MASS_TOLERANCE`](crate::MASS_TOLERANCE)); a set with bits outside Θ
    /// is [`MassError::InvalidFocalSet`] (naming the pair's position).
    ///
    /// # Errors
    ///
    /// As [`Mass::from_pairs`]: [`MassError::NotFinite`], [`MassError::Negative`],
    /// [`MassError::InvalidFocalSet`], [`MassError::NotNormalised`].
    pub fn from_pairs<I: IntoIterator<Item = (FocalSet, f32)>>(
        pairs: I,
    ) -> Result<SparseMass, MassError> {
        let mut dense = [0.0f32; 16];
        for (k, (a, v)) in pairs.into_iter().enumerate() {
            check_in_theta(k, a)?;
            check_value(a, v)?;
            dense[a.index()] += v;
        }
        check_sum(dense.iter().sum())?;
        Ok(SparseMass::from_dense_array(&dense))
    }

    fn from_dense_array(v: &[f32; 16]) -> SparseMass {
        let elems = v
            .iter()
            .enumerate()
            .filter(|(_, &x)| x != 0.0)
            .map(|(i, &x)| (FocalSet::from_bits_retain(i as u8), x))
            .collect();
        SparseMass { elems }
    }

    /// The dense form.
    pub fn to_dense(&self) -> Mass {
        let mut m = [0.0f32; 16];
        for &(a, v) in &self.elems {
            m[a.index()] = v;
        }
        Mass::from_array_unchecked(m)
    }

    /// m(A) (0 if A is not focal).
    pub fn get(&self, a: FocalSet) -> f32 {
        self.elems
            .iter()
            .find(|(b, _)| *b == a)
            .map_or(0.0, |&(_, v)| v)
    }

    /// Number of focal elements.
    pub fn len(&self) -> usize {
        self.elems.len()
    }

    /// `true` if there is no focal element (only [`SparseMass::default`]; not a valid mass).
    pub fn is_empty(&self) -> bool {
        self.elems.is_empty()
    }

    /// The focal elements, sorted by set index.
    pub fn iter(&self) -> impl Iterator<Item = (FocalSet, f32)> + '_ {
        self.elems.iter().copied()
    }

    /// The focal elements as a slice, sorted by set index.
    pub fn as_slice(&self) -> &[(FocalSet, f32)] {
        &self.elems
    }

    /// Conjunctive combination over focal elements only: |a|·|b| products,
    /// exact like the textbook double sum (cheap when both are sparse).
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, SparseMass};
    /// let o = SparseMass::from_pairs([(FocalSet::O, 0.5), (FocalSet::THETA, 0.5)]).unwrap();
    /// let p = SparseMass::categorical(FocalSet::P);
    /// let m = o.conjunctive(&p);
    /// assert_eq!(m.get(FocalSet::D), 0.5);
    /// assert_eq!(m.get(FocalSet::P), 0.5);
    /// ```
    pub fn conjunctive(&self, other: &SparseMass) -> SparseMass {
        let mut out = [0.0f32; 16];
        for &(x, va) in &self.elems {
            for &(y, vb) in &other.elems {
                out[(x & y).index()] += va * vb;
            }
        }
        SparseMass::from_dense_array(&out)
    }
}

impl From<&Mass> for SparseMass {
    fn from(m: &Mass) -> SparseMass {
        SparseMass::from_dense_array(m.as_array())
    }
}

impl From<Mass> for SparseMass {
    fn from(m: Mass) -> SparseMass {
        SparseMass::from(&m)
    }
}

impl From<&SparseMass> for Mass {
    fn from(s: &SparseMass) -> Mass {
        s.to_dense()
    }
}

impl From<SparseMass> for Mass {
    fn from(s: SparseMass) -> Mass {
        s.to_dense()
    }
}

impl core::fmt::Display for SparseMass {
    /// `{O: 0.75, Θ: 0.25}`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str("{")?;
        for (k, (a, v)) in self.iter().enumerate() {
            if k > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{a}: {v}")?;
        }
        f.write_str("}")
    }
}

impl core::fmt::Debug for SparseMass {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        core::fmt::Display::fmt(self, f)
    }
}
