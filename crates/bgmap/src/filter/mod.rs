//! Temporal filtering of measurement grids, forward: discount the previous
//! filtered grid (D faster than the rest), then combine it with the new
//! observation. Streaming: one [`ForwardFilter::step`] per frame.
//!
//! # One step, per cell
//!
//! 1. **Discount** with rate α ([`FilterParams::discount`]): every focal set
//!    A ≠ Θ keeps (1 − α)·m(A), the rest goes to Θ (conflict ∅ included).
//! 2. **Dynamic decay** with rate α_D ([`FilterParams::dynamic_discount`]),
//!    as [`FilterParams::dynamic_decay`] says:
//!    - [`DynamicDecay::TowardsFree`] (default): on every set A that holds D
//!      but not F ({D}, {I,D}, {S,D}, {I,S,D}), a fraction α_D moves to
//!      A ∪ {F}. A moving object does not stay: after it leaves, its cell is
//!      free, so "D" decays to "passable" P = {F, D}, "M" to {F, S, D}, "O"
//!      to Θ. Mass on those sets fades by (1 − α)(1 − α_D) per step,
//!      everything else (P and Θ included) by (1 − α).
//!    - [`DynamicDecay::TowardsIgnorance`], dst-core's
//!      [`DiscountRates::dynamic`](cogrid_dst_core::discount::DiscountRates::dynamic): every set A ≠ Θ holding D (P included)
//!      keeps (1 − α)(1 − α_D) of its mass, the rest goes to Θ; steps 1 and
//!      2 are then one discount.
//! 3. **Combine** the discounted grid m' with the observation o:
//!    - [`FilterCombination::ObservationPriority`] (default): conjunctive,
//!      except that each conflicting product m'(B)·o(C), B ∩ C = ∅, goes to
//!      the observation's C — `MapPriority.combine(o, m')`. The newest
//!      measurement wins a contradiction (a car arriving on a cell seen free
//!      is O, not conflict); agreeing evidence is specialised (O then M → M).
//!    - [`FilterCombination::Conjunctive`]: the plain unnormalised
//!      conjunctive rule; conflict stays on ∅. With binary grids a car
//!      arriving on a cell seen free the frame before yields m(∅) = 1 − α:
//!      its D evidence nearly vanishes in the final grid (the map-priority
//!      rule sends ∅ to the map's P). Kept for comparison.
//!
//! Cells outside the observation's window are combined with the vacuous mass
//! (for `ObservationPriority` this moves m'(∅) to Θ; for `Conjunctive` it
//! is the identity). The state is a dense [`MassGrid`](cogrid_grid::MassGrid) over the filter's
//! geometry (64 bytes per cell). A step costs time proportional to the
//! filter's grid (every cell is discounted), rows in parallel, one pass per
//! cell: binary observations (and binary masses inside dense ones) take the
//! step specialised to the observed set (`step_tables`: an observed atom
//! under `ObservationPriority` just sums the previous mass onto itself;
//! other sets age then fold); other dense masses the rule.
//!
//! # Layout (no module reaches back up)
//!
//! `params` (the switches) ← `age` (steps 1–2, one mass) ← `step_tables`
//! (per-set steps) ← `step` (one grid step, row by row) ← `forward`
//! ([`ForwardFilter`]) and `sequence` ([`filter_sequence`](crate::filter_sequence),
//! also at its old path `cogrid_bgmap::smoother`).

mod age;
mod forward;
mod params;
pub(crate) mod sequence;
mod step;
mod step_tables;

pub use age::discount_dynamic;
pub use forward::ForwardFilter;
pub use params::{DynamicDecay, FilterCombination, FilterMode, FilterParams};
