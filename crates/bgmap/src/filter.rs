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
//!      [`DiscountRates::dynamic`]: every set A ≠ Θ holding D (P included)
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
//! is the identity). The state is a dense [`MassGrid`] over the filter's
//! geometry (64 bytes per cell). A step costs time proportional to the
//! filter's grid (every cell is discounted), rows in parallel, one pass per
//! cell: binary observations (and binary masses inside dense ones) take the
//! step specialised to the observed set (`step_tables`: an observed atom
//! under `ObservationPriority` just sums the previous mass onto itself;
//! other sets age then fold); other dense masses the rule.

use std::convert::Infallible;

use cogrid_dst_core::discount::DiscountRates;
use cogrid_dst_core::rules::{Conjunctive, MapPriority, Rule};
use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::{GridGeometry, MassGrid, Raster};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::extent::Placement;
use crate::step_tables::StepTables;
use crate::{BgmapError, Observation};
use cogrid_dst_core::rules::one_set::map_priority_dense;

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

    /// Steps 1 and 2 of the filter, ready to apply. Errors on bad rates.
    pub(crate) fn ager(&self) -> Result<Ager, BgmapError> {
        self.validate()?;
        Ok(match self.dynamic_decay {
            DynamicDecay::TowardsFree => Ager::TowardsFree(self.discount, self.dynamic_discount),
            DynamicDecay::TowardsIgnorance => {
                let d = 1.0 - (1.0 - self.discount) * (1.0 - self.dynamic_discount);
                Ager::Rates(DiscountRates::dynamic(self.discount, d.clamp(0.0, 1.0))?)
            }
        })
    }
}

/// Steps 1 and 2 of the filter, parameters resolved.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Ager {
    /// [`discount_dynamic`] with (α, α_D).
    TowardsFree(f32, f32),
    /// dst-core's per-set discounting.
    Rates(DiscountRates),
}

impl Ager {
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

/// One filter step from `prev` into `out` (from `out` itself, in place, when
/// `prev` is `None`; otherwise `prev` has `out`'s geometry): every cell is
/// discounted, then combined with `obs` under its window and with the vacuous
/// mass elsewhere. Binary observations and cells outside the window take the
/// per-set steps of [`StepTables`]; dense observations the rule per cell.
pub(crate) fn step_with<O: Observation + ?Sized>(
    tables: &StepTables,
    comb: FilterCombination,
    prev: Option<&MassGrid>,
    out: &mut MassGrid,
    obs: &O,
) -> Result<(), BgmapError> {
    debug_assert!(prev.is_none_or(|g| g.geometry() == out.geometry()));
    let place = Placement::of(out.geometry(), obs.geometry())?;
    let w = out.width().max(1);
    out.cells_mut()
        .par_chunks_mut(w)
        .enumerate()
        .try_for_each_init(
            || RowScratch::new(place.width),
            |scratch, (r, row)| {
                let src = prev.map(|g| g.row(r));
                step_row(tables, comb, &place, obs, r, src, row, scratch)
            },
        )
}

/// Per-task buffers of [`step_row`]: one observation row's sets and masses.
pub(crate) struct RowScratch {
    sets: Vec<FocalSet>,
    masses: Vec<Mass>,
}

impl RowScratch {
    /// Buffers for observation rows of `width` cells.
    pub(crate) fn new(width: usize) -> Self {
        RowScratch {
            sets: vec![FocalSet::THETA; width],
            masses: vec![Mass::vacuous(); width],
        }
    }
}

/// One row `r` of a filter step: `row[i] = step(src[i] or row[i], obs)`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn step_row<O: Observation + ?Sized>(
    tables: &StepTables,
    comb: FilterCombination,
    place: &Placement,
    obs: &O,
    r: usize,
    src: Option<&[Mass]>,
    row: &mut [Mass],
    scratch: &mut RowScratch,
) -> Result<(), BgmapError> {
    let outside = |src: Option<&[Mass]>, cells: &mut [Mass]| {
        map_cells(src, cells, |_, m| tables.step(FocalSet::THETA, m));
    };
    if !place.covers_row(r) {
        outside(src, row);
        return Ok(());
    }
    let (c0, c1) = (place.map_col, place.map_col + place.width);
    outside(src.map(|s| &s[..c0]), &mut row[..c0]);
    outside(src.map(|s| &s[c1..]), &mut row[c1..]);
    let (orow, ocol) = (place.obs_row_of(r), place.obs_col);
    let (src, inside) = (src.map(|s| &s[c0..c1]), &mut row[c0..c1]);
    let RowScratch { sets, masses } = scratch;
    if obs.sets(orow, ocol, sets) {
        map_cells(src, inside, |i, m| tables.step(sets[i], m));
        Ok(())
    } else {
        obs.masses(orow, ocol, masses);
        let ager = tables.ager();
        try_map_cells(src, inside, |i, m| {
            let o = &masses[i];
            // A binary mass in a dense observation takes the table too.
            if let Some(c) = unit_set(o) {
                return Ok(tables.step(c, m));
            }
            let aged = ager.apply(m);
            Ok(match comb {
                FilterCombination::ObservationPriority => map_priority_dense(o, &aged),
                FilterCombination::Conjunctive => combine(comb, &aged, o)?,
            })
        })
    }
}

/// `Some(A)` if `m` is exactly the categorical mass on A (m(A) = 1, all else 0).
#[inline(always)]
fn unit_set(m: &Mass) -> Option<FocalSet> {
    let v = m.as_array();
    let i = v.iter().position(|&x| x != 0.0)?;
    (v[i] == 1.0 && v[i + 1..].iter().all(|&x| x == 0.0))
        .then(|| FocalSet::from_bits_retain(i as u8))
}

/// `dst[i] = f(i, src[i])`, or `dst[i] = f(i, dst[i])` in place.
#[inline(always)]
pub(crate) fn map_cells(
    src: Option<&[Mass]>,
    dst: &mut [Mass],
    mut f: impl FnMut(usize, &Mass) -> Mass,
) {
    // `Infallible`: the `?` of the shared loop compiles away.
    let Ok(()) = try_map_cells::<Infallible>(src, dst, |i, m| Ok(f(i, m)));
}

/// [`map_cells`] with a fallible `f` (stops at the first error).
#[inline(always)]
fn try_map_cells<E>(
    src: Option<&[Mass]>,
    dst: &mut [Mass],
    mut f: impl FnMut(usize, &Mass) -> Result<Mass, E>,
) -> Result<(), E> {
    match src {
        Some(s) => {
            for (i, (o, m)) in dst.iter_mut().zip(s).enumerate() {
                *o = f(i, m)?;
            }
        }
        None => {
            for (i, o) in dst.iter_mut().enumerate() {
                let m = *o;
                *o = f(i, &m)?;
            }
        }
    }
    Ok(())
}

/// The forward evidential filter: a dense state over a fixed geometry (usually
/// the map's), updated by one observation window per frame.
///
/// ```
/// use cogrid_bgmap::{FilterParams, ForwardFilter};
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 2, 1).unwrap();
/// let mut f = ForwardFilter::new(g, FilterParams::default()).unwrap();
/// f.step(&CategoricalGrid::filled(g, FocalSet::F)).unwrap();
/// // The next frame sees nothing: the free evidence persists, discounted.
/// let s = f.step(&CategoricalGrid::filled(g, FocalSet::THETA)).unwrap();
/// assert!((s[(0, 0)].get(FocalSet::F) - 0.9).abs() < 1e-6);
/// ```
#[derive(Debug, Clone)]
pub struct ForwardFilter {
    params: FilterParams,
    tables: StepTables,
    state: MassGrid,
    steps: u64,
}

impl ForwardFilter {
    /// A filter over `geometry`, its state vacuous. `params.mode` is not
    /// used here (this is always the forward filter). Errors on bad rates.
    pub fn new(geometry: GridGeometry, params: FilterParams) -> Result<Self, BgmapError> {
        let tables = StepTables::new(params.ager()?, params.combination);
        Ok(ForwardFilter {
            params,
            tables,
            state: Raster::filled(geometry, Mass::vacuous()),
            steps: 0,
        })
    }

    /// Filters the next frame's observation and returns the filtered grid.
    /// Errors if `obs` is not on the filter's lattice.
    pub fn step<O: Observation + ?Sized>(&mut self, obs: &O) -> Result<&MassGrid, BgmapError> {
        step_with(
            &self.tables,
            self.params.combination,
            None,
            &mut self.state,
            obs,
        )?;
        self.steps += 1;
        Ok(&self.state)
    }

    /// The current filtered grid.
    pub fn state(&self) -> &MassGrid {
        &self.state
    }

    /// Number of steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The parameters.
    pub fn params(&self) -> &FilterParams {
        &self.params
    }

    /// Back to the vacuous state.
    pub fn reset(&mut self) {
        self.state.cells_mut().fill(Mass::vacuous());
        self.steps = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
        let ager = p.ager().unwrap();
        let m = Mass::from_pairs([(FocalSet::D, 0.5), (FocalSet::I, 0.25), (FocalSet::P, 0.25)])
            .unwrap();
        let aged = ager.apply(&m);
        assert!((aged.get(FocalSet::D) - 0.5 * 0.45).abs() < 1e-6);
        assert!((aged.get(FocalSet::P) - 0.25 * 0.45).abs() < 1e-6);
        assert!((aged.get(FocalSet::I) - 0.25 * 0.9).abs() < 1e-6);
        // Towards free, the faded D mass lands on P instead.
        let free = FilterParams::default().ager().unwrap().apply(&m);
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
