//! Typed errors for invalid mass functions.

use crate::FocalSet;

/// Why a mass function was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum MassError {
    /// A mass is NaN or infinite.
    #[error("mass on {set} is not finite ({value})")]
    NotFinite {
        /// The focal set (a map-frame set as its refinement on Θ: P ↦ P = {F,D}).
        set: FocalSet,
        /// The offending value.
        value: f32,
    },
    /// A mass is negative.
    #[error("mass on {set} is negative ({value})")]
    Negative {
        /// The focal set (a map-frame set as its refinement on Θ: P ↦ P = {F,D}).
        set: FocalSet,
        /// The offending value.
        value: f32,
    },
    /// The masses do not sum to 1 within [`crate::MASS_TOLERANCE`].
    #[error("masses sum to {sum}, not 1 (tolerance {tolerance})")]
    NotNormalised {
        /// The sum found.
        sum: f32,
        /// The tolerance used.
        tolerance: f32,
    },
    /// A reliability or discount factor outside [0, 1].
    #[error("factor {0} is outside [0, 1]")]
    FactorOutOfRange(f32),
    /// Dempster's rule on totally conflicting masses (m(∅) = 1).
    #[error("total conflict: Dempster's rule is undefined")]
    TotalConflict,
    /// A focal set (or byte) that is not a subset of Θ (bits must be `< 16`;
    /// `< 8` on the map frame).
    #[error("set bits {value} at position {index} are not a subset of the frame")]
    InvalidFocalSet {
        /// Position of the set in its input (slice index or pair number).
        index: usize,
        /// The offending bits.
        value: u8,
    },
    /// Slices passed to a batch kernel have different lengths.
    #[error("slice lengths differ: {a}, {b} and output {out}")]
    LengthMismatch {
        /// Length of the first input.
        a: usize,
        /// Length of the second input.
        b: usize,
        /// Length of the output.
        out: usize,
    },
    /// Conditioning on a set of zero plausibility.
    #[error("conditioning on {0} whose plausibility is zero")]
    ZeroPlausibility(FocalSet),
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::assert_each_cause_once;

    #[test]
    fn no_variant_has_a_cause_to_repeat() {
        let all = [
            MassError::TotalConflict,
            MassError::LengthMismatch { a: 1, b: 2, out: 3 },
            MassError::ZeroPlausibility(FocalSet::O),
        ];
        for e in &all {
            assert_each_cause_once(e);
            assert!(std::error::Error::source(e).is_none());
        }
    }

    #[test]
    fn sets_print_by_name() {
        let e = MassError::Negative {
            set: FocalSet::P,
            value: -0.5,
        };
        assert_eq!(e.to_string(), "mass on P is negative (-0.5)");
        let e = MassError::NotFinite {
            set: FocalSet::F | FocalSet::I,
            value: f32::NAN,
        };
        assert_eq!(e.to_string(), "mass on {F,I} is not finite (NaN)");
        assert_eq!(
            MassError::ZeroPlausibility(FocalSet::O).to_string(),
            "conditioning on O whose plausibility is zero"
        );
    }
}
