//! The filter's parameters: mode, combination, dynamic decay, rates.

use serde::{Deserialize, Serialize};

use crate::BgmapError;

/// Which temporal filtering [`crate::filter_sequence`] applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterMode {
    /// No filtering: each frame is its own observation (the paper's figures).
    #[default]
    Off,
    /// The forward filter only (causal, streaming).
    Forward,
    /// Forward and backward passes combined (offline smoothing).
    ForwardBackward,
}

/// How the discounted previous grid meets the new observation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterCombination {
    /// Conjunctive; conflicts go to the newest measurement (see module doc).
    #[default]
    ObservationPriority,
    /// Unnormalised conjunctive; conflicts stay on ∅.
    Conjunctive,
}

/// Where the extra decay of dynamic evidence sends its mass (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DynamicDecay {
    /// Sets with D but not F move towards A ∪ {F} ("the mover has left").
    #[default]
    TowardsFree,
    /// Sets with D move towards Θ (dst-core's `DiscountRates::dynamic`).
    TowardsIgnorance,
}

/// Parameters of the temporal filter.
///
/// ```
/// use cogrid_bgmap::{FilterMode, FilterParams};
/// let p = FilterParams::default();
/// assert_eq!(p.mode, FilterMode::Off);
/// assert!(FilterParams { discount: 1.5, ..p }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FilterParams {
    /// Off, forward, or forward + backward.
    pub mode: FilterMode,
    /// α ∈ [0, 1]: the fraction of every mass sent to Θ per step (default 0.1).
    pub discount: f32,
    /// α_D ∈ [0, 1]: the extra fraction of dynamic mass decaying to A ∪ {F}
    /// per step (default 0.5).
    pub dynamic_discount: f32,
    /// Where dynamic evidence decays to.
    pub dynamic_decay: DynamicDecay,
    /// Conflict handling of the combination.
    pub combination: FilterCombination,
    /// Forward + backward only: one backward state is kept every this many
    /// frames (0: ⌈√n⌉ for n frames, which minimises memory).
    pub backward_checkpoint: usize,
}

impl Default for FilterParams {
    fn default() -> Self {
        FilterParams {
            mode: FilterMode::Off,
            discount: 0.1,
            dynamic_discount: 0.5,
            dynamic_decay: DynamicDecay::TowardsFree,
            combination: FilterCombination::ObservationPriority,
            backward_checkpoint: 0,
        }
    }
}

impl FilterParams {
    /// Checks that both rates lie in [0, 1].
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] naming the first of `discount` and
    /// `dynamic_discount` outside [0, 1] (or NaN).
    pub fn validate(&self) -> Result<(), BgmapError> {
        for (name, a) in [
            ("discount", self.discount),
            ("dynamic_discount", self.dynamic_discount),
        ] {
            if !(0.0..=1.0).contains(&a) {
                return Err(BgmapError::BadParams(format!(
                    "{name} = {a}, must be in [0, 1]"
                )));
            }
        }
        Ok(())
    }
}
