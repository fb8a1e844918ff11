//! The streaming forward filter, one [`ForwardFilter::step`] per frame.

use cogrid_dst_core::Mass;
use cogrid_grid::{GridGeometry, MassGrid, Raster};

use super::age::Ager;
use super::params::FilterParams;
use super::step::step_with;
use super::step_tables::StepTables;
use crate::{BgmapError, Observation};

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
    /// used here (this is always the forward filter).
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] if a rate of `params` is outside [0, 1]
    /// ([`FilterParams::validate`]).
    pub fn new(geometry: GridGeometry, params: FilterParams) -> Result<Self, BgmapError> {
        let tables = StepTables::new(Ager::of(&params)?, params.combination);
        Ok(ForwardFilter {
            params,
            tables,
            state: Raster::filled(geometry, Mass::vacuous()),
            steps: 0,
        })
    }

    /// Filters the next frame's observation and returns the filtered grid.
    ///
    /// # Errors
    ///
    /// [`BgmapError::LatticeMismatch`] if `obs` is not on the filter's lattice.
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
