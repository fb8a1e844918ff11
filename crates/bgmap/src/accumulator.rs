//! Pass 2, accumulation: the map-sized grid of run counters that observations
//! stream into, one at a time, in time order.
//!
//! Memory is `size_of::<CellRuns>()` = 16 bytes per map cell, whatever the
//! number of observations; there is no per-cell history. Adding an
//! observation costs time proportional to the map cells its window covers
//! (rows in parallel with rayon); cells outside the window are not touched.
//! The counting rules are in [`crate::runs`]. Under
//! [`PassableRule::MotionEvidence`] each cell also keeps its
//! [`Departures`] (2 more bytes per cell).

use cogrid_dst_core::FocalSet;
use cogrid_grid::{GridGeometry, MapGrid};
use rayon::prelude::*;

use crate::extent::Placement;
use crate::{
    classify, swept, BgmapError, Category, CellRuns, Departures, MapParams, Observation,
    OccupiedSpan, PassableRule, RunKind,
};

/// The run counters of every map cell.
///
/// ```
/// use cogrid_bgmap::{MapParams, RunAccumulator};
/// use cogrid_dst_core::{FocalSet, MapSet};
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// let map = GridGeometry::new(0.0, 0.0, 0.2, 4, 4).unwrap();
/// let mut acc = RunAccumulator::new(map, MapParams::default()).unwrap();
/// // A 2×2 window at cell (1, 1): a wall seen 10 times.
/// let wall = CategoricalGrid::filled(GridGeometry::new(0.2, 0.2, 0.2, 2, 2).unwrap(), FocalSet::I);
/// for _ in 0..10 {
///     assert_eq!(acc.add(&wall).unwrap(), 4);
/// }
/// let bg = acc.classify();
/// assert_eq!(bg[(1, 1)], MapSet::I);
/// assert_eq!(bg[(0, 0)], MapSet::THETA);
/// ```
#[derive(Debug, Clone)]
pub struct RunAccumulator {
    geometry: GridGeometry,
    cells: Vec<CellRuns>,
    departures: Vec<Departures>,
    spans: Vec<OccupiedSpan>,
    params: MapParams,
    observations: u64,
}

impl RunAccumulator {
    /// Counters for a map of geometry `geometry` (see [`crate::MapExtent`]),
    /// all zero.
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] if `params` are invalid ([`MapParams::validate`]).
    pub fn new(geometry: GridGeometry, params: MapParams) -> Result<Self, BgmapError> {
        params.validate()?;
        Ok(RunAccumulator {
            geometry,
            cells: vec![CellRuns::default(); geometry.len()],
            departures: match params.passable {
                PassableRule::MotionEvidence => vec![Departures::default(); geometry.len()],
                PassableRule::LongestFreeRun => Vec::new(),
            },
            spans: match params.passable {
                PassableRule::MotionEvidence => vec![OccupiedSpan::default(); geometry.len()],
                PassableRule::LongestFreeRun => Vec::new(),
            },
            params,
            observations: 0,
        })
    }

    /// Bytes of counters per map cell (16).
    pub const BYTES_PER_CELL: usize = std::mem::size_of::<CellRuns>();

    /// Counts one observation, the next in time order. Each call is one
    /// observation of every cell under its window: feed each source's grid
    /// separately (as the paper accumulates them) or each instant's fused
    /// grid, in time order (several sources at one instant: any fixed order).
    /// Returns the number of
    /// map cells it covered; cells of the window outside the map are left out
    /// (a map may be smaller than the observations, e.g. a region of
    /// interest).
    ///
    /// # Errors
    ///
    /// [`BgmapError::LatticeMismatch`] if the observation is not on the map's
    /// lattice (another resolution, or an origin off the map's cell lines).
    pub fn add<O: Observation + ?Sized>(&mut self, obs: &O) -> Result<usize, BgmapError> {
        let p = Placement::of(&self.geometry, obs.geometry())?;
        let t = self.observations.min(u64::from(u32::MAX)) as u32;
        self.observations += 1;
        if p.len() == 0 {
            return Ok(0);
        }
        let w = self.geometry.width;
        let brk = self.params.unknown_breaks_runs;
        let rows = &mut self.cells[p.map_row * w..(p.map_row + p.height) * w];
        if !self.departures.is_empty() {
            let free_frames = self.params.departure_free_frames.min(u32::from(u16::MAX)) as u16;
            let span = p.map_row * w..(p.map_row + p.height) * w;
            let deps = &mut self.departures[span.clone()];
            let spans = &mut self.spans[span];
            rows.par_chunks_mut(w)
                .zip(deps.par_chunks_mut(w).zip(spans.par_chunks_mut(w)))
                .enumerate()
                .for_each_init(
                    || vec![Category::Unknown; p.width],
                    |cats, (i, (row, (drow, srow)))| {
                        let range = p.map_col..p.map_col + p.width;
                        obs.categories(p.obs_row + i, p.obs_col, cats);
                        for (((c, d), s), &cat) in row[range.clone()]
                            .iter_mut()
                            .zip(drow[range.clone()].iter_mut())
                            .zip(srow[range].iter_mut())
                            .zip(cats.iter())
                        {
                            c.push(cat, brk);
                            if brk && cat == Category::Unknown {
                                d.disarm();
                                s.end_run();
                            }
                            d.push(cat, c.current(RunKind::Passable), free_frames);
                            s.push(cat, t);
                        }
                    },
                );
            return Ok(p.len());
        }
        rows.par_chunks_mut(w).enumerate().for_each_init(
            || {
                (
                    vec![FocalSet::THETA; p.width],
                    vec![Category::Unknown; p.width],
                )
            },
            |(sets, cats), (i, row)| {
                let cells = &mut row[p.map_col..p.map_col + p.width];
                let (orow, ocol) = (p.obs_row + i, p.obs_col);
                // Binary observations: one table lookup per cell.
                if obs.sets(orow, ocol, sets) {
                    for (c, &a) in cells.iter_mut().zip(sets.iter()) {
                        c.push_set(a, brk);
                    }
                } else {
                    obs.categories(orow, ocol, cats);
                    for (c, &cat) in cells.iter_mut().zip(cats.iter()) {
                        c.push(cat, brk);
                    }
                }
            },
        );
        Ok(p.len())
    }

    /// The map geometry.
    pub fn geometry(&self) -> &GridGeometry {
        &self.geometry
    }

    /// The parameters given at construction.
    pub fn params(&self) -> &MapParams {
        &self.params
    }

    /// Number of observations added.
    pub fn observations(&self) -> u64 {
        self.observations
    }

    /// The counters of cell (col, row), if inside.
    pub fn cell(&self, col: usize, row: usize) -> Option<&CellRuns> {
        (col < self.geometry.width && row < self.geometry.height)
            .then(|| &self.cells[row * self.geometry.width + col])
    }

    /// All counters, row-major (row 0 south).
    pub fn cells(&self) -> &[CellRuns] {
        &self.cells
    }

    /// The background map with the construction parameters.
    pub fn classify(&self) -> MapGrid {
        self.classify_unchecked(&self.params)
    }

    fn classify_unchecked(&self, params: &MapParams) -> MapGrid {
        let mut map =
            classify::classify_cells(&self.geometry, &self.cells, &self.departures, params);
        if params.passable == PassableRule::MotionEvidence && !self.spans.is_empty() {
            swept::clear_swept(
                &mut map,
                &self.spans,
                params.swept_radius_cells,
                params.swept_overlap_percent,
            );
        }
        map
    }

    /// The background map with other thresholds (`unknown_breaks_runs` of
    /// `params` is ignored: runs are already counted). Re-thresholding needs
    /// no second accumulation, except that [`PassableRule::MotionEvidence`]
    /// needs departures counted with the same `departure_free_frames`.
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] if `params` are invalid
    /// ([`MapParams::validate`]), or if they ask for
    /// [`PassableRule::MotionEvidence`] while this accumulator counted no
    /// departures or counted them with another `departure_free_frames`.
    pub fn classify_with(&self, params: &MapParams) -> Result<MapGrid, BgmapError> {
        params.validate()?;
        if params.passable == PassableRule::MotionEvidence
            && (self.departures.is_empty()
                || params.departure_free_frames != self.params.departure_free_frames)
        {
            return Err(BgmapError::BadParams(
                "passable = \"motion_evidence\" needs departures counted during the accumulation \
                 with the same departure_free_frames"
                    .into(),
            ));
        }
        Ok(self.classify_unchecked(params))
    }
}
