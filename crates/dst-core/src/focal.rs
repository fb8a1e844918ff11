//! Focal sets: the 16 subsets of the frame Θ = {F, I, S, D}, as bit flags.

use bitflags::bitflags;

bitflags! {
    /// A subset of the frame of discernment Θ = {F, I, S, D}.
    ///
    /// Atoms: `F` free, `I` immovable, `S` static object, `D` dynamic object.
    /// Named sets: [`FocalSet::M`] = {S,D} (movable), [`FocalSet::O`] = {I,S,D}
    /// (occupied), [`FocalSet::P`] = {F,D} (passable), [`FocalSet::THETA`].
    ///
    /// The bit value of a set is its index in a dense [`crate::Mass`].
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// assert_eq!(FocalSet::O & FocalSet::P, FocalSet::D);
    /// assert_eq!(FocalSet::P.bits(), 0b1001);
    /// ```
    ///
    /// `FocalSet` is `#[repr(transparent)]` over `u8`: a slice of focal sets is a
    /// slice of bytes ([`FocalSet::as_bytes`], [`FocalSet::try_from_bytes`]), so a
    /// categorical grid stores one byte per cell.
    #[repr(transparent)]
    #[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
    pub struct FocalSet: u8 {
        /// Free space.
        const F = 1;
        /// Immovable occupancy (buildings, poles, trunks).
        const I = 2;
        /// Static object: movable but not moving (parked car).
        const S = 4;
        /// Dynamic object: moving road user.
        const D = 8;
    }
}

impl FocalSet {
    /// The empty set ∅ (conflict).
    pub const EMPTY: FocalSet = FocalSet::empty();
    /// Movable objects M = {S, D}.
    pub const M: FocalSet = FocalSet::S.union(FocalSet::D);
    /// Occupied O = {I, S, D}.
    pub const O: FocalSet = FocalSet::I.union(FocalSet::S).union(FocalSet::D);
    /// Passable P = {F, D}.
    pub const P: FocalSet = FocalSet::F.union(FocalSet::D);
    /// The whole frame Θ = {F, I, S, D} (ignorance).
    pub const THETA: FocalSet = FocalSet::all();
    /// Number of subsets of Θ.
    pub const COUNT: usize = 16;
    /// The four atoms of Θ in index order: F, I, S, D.
    pub const ATOMS: [FocalSet; 4] = [FocalSet::F, FocalSet::I, FocalSet::S, FocalSet::D];

    /// The focal set with the given index (its bits), `None` if `index >= 16`.
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// assert_eq!(FocalSet::from_index(9), Some(FocalSet::P));
    /// assert_eq!(FocalSet::from_index(16), None);
    /// ```
    pub const fn from_index(index: usize) -> Option<FocalSet> {
        if index < 16 {
            Some(FocalSet::from_bits_retain(index as u8))
        } else {
            None
        }
    }

    /// Index of this set in a dense mass (its bits as `usize`).
    pub const fn index(self) -> usize {
        self.bits() as usize
    }

    /// All 16 subsets of Θ, in index order (∅ first, Θ last).
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// assert_eq!(FocalSet::subsets().count(), 16);
    /// ```
    pub fn subsets() -> impl Iterator<Item = FocalSet> + Clone {
        (0u8..16).map(FocalSet::from_bits_retain)
    }

    /// Complement with respect to Θ.
    pub const fn complement_in_theta(self) -> FocalSet {
        FocalSet::from_bits_retain(!self.bits() & 0x0F)
    }

    /// `true` if `self ⊆ other`.
    pub const fn is_subset_of(self, other: FocalSet) -> bool {
        self.bits() & !other.bits() == 0
    }

    /// Number of atoms in the set.
    pub const fn cardinality(self) -> u32 {
        self.bits().count_ones()
    }

    /// The atoms of this set, in the order F, I, S, D.
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// let atoms: Vec<_> = FocalSet::P.atoms().collect();
    /// assert_eq!(atoms, [FocalSet::F, FocalSet::D]);
    /// ```
    pub fn atoms(self) -> impl Iterator<Item = FocalSet> + Clone {
        FocalSet::ATOMS
            .into_iter()
            .filter(move |a| self.contains(*a))
    }

    /// `true` if the set is a single atom (a singleton).
    pub const fn is_atom(self) -> bool {
        self.bits().count_ones() == 1 && self.bits() & !0x0F == 0
    }

    /// Views a slice of focal sets as their bytes (no copy).
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// assert_eq!(FocalSet::as_bytes(&[FocalSet::F, FocalSet::P]), &[1u8, 9]);
    /// ```
    pub fn as_bytes(sets: &[FocalSet]) -> &[u8] {
        // SAFETY: FocalSet is #[repr(transparent)] over bitflags' internal type,
        // itself #[repr(transparent)] over u8 (checked at compile time below).
        unsafe { core::slice::from_raw_parts(sets.as_ptr().cast::<u8>(), sets.len()) }
    }

    /// Views bytes as focal sets (no copy), if every byte is `< 16`.
    ///
    /// # Errors
    ///
    /// [`crate::MassError::InvalidFocalSet`] naming the first byte that is not a
    /// subset of Θ.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::FocalSet;
    /// assert_eq!(FocalSet::try_from_bytes(&[8, 15]).unwrap(), &[FocalSet::D, FocalSet::THETA]);
    /// assert!(FocalSet::try_from_bytes(&[16]).is_err());
    /// ```
    pub fn try_from_bytes(bytes: &[u8]) -> Result<&[FocalSet], crate::MassError> {
        if let Some(i) = bytes.iter().position(|&b| b >= 16) {
            return Err(crate::MassError::InvalidFocalSet {
                index: i,
                value: bytes[i],
            });
        }
        // SAFETY: same layout as u8 (see `as_bytes`); every value is a valid FocalSet.
        Ok(unsafe { core::slice::from_raw_parts(bytes.as_ptr().cast::<FocalSet>(), bytes.len()) })
    }

    /// The set's conventional name, where it has one ("F", "P", "Θ", "∅", ...).
    pub fn name(self) -> Option<&'static str> {
        Some(match self.bits() {
            0 => "∅",
            1 => "F",
            2 => "I",
            4 => "S",
            8 => "D",
            12 => "M",
            14 => "O",
            9 => "P",
            15 => "Θ",
            _ => return None,
        })
    }
}

impl core::fmt::Display for FocalSet {
    /// Writes the set's name where it has one, else its atoms: `{F,I}`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write_set(f, self.name(), self.atoms().filter_map(FocalSet::name))
    }
}

/// Writes a set's `name` if it has one, else its atoms' names in braces: `{F,I}`.
/// Shared by the displays of [`FocalSet`] and [`crate::MapSet`].
pub(crate) fn write_set<'a>(
    f: &mut core::fmt::Formatter<'_>,
    name: Option<&str>,
    atoms: impl Iterator<Item = &'a str>,
) -> core::fmt::Result {
    if let Some(n) = name {
        return f.write_str(n);
    }
    f.write_str("{")?;
    for (k, c) in atoms.enumerate() {
        if k > 0 {
            f.write_str(",")?;
        }
        f.write_str(c)?;
    }
    f.write_str("}")
}

impl core::fmt::Debug for FocalSet {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        core::fmt::Display::fmt(self, f)
    }
}

// FocalSet must stay byte-sized for the slice casts above and the categorical kernels.
const _: () =
    assert!(core::mem::size_of::<FocalSet>() == 1 && core::mem::align_of::<FocalSet>() == 1);
