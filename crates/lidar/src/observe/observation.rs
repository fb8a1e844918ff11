//! Time-stamped observation grids: what the background map and the pipeline consume.

use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::{CategoricalGrid, Extent, GridGeometry, MassGrid};
use serde::{Deserialize, Serialize};

/// Identifies a source (a vehicle's LiDAR or a roadside unit) within a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct SourceId(pub u32);

impl core::fmt::Display for SourceId {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "source {}", self.0)
    }
}

/// An observation grid: binary masses (one focal set per cell, the default)
/// or dense graded masses.
#[derive(Debug, Clone, PartialEq)]
pub enum ObservationGrid {
    /// One focal set per cell, mass 1.
    Categorical(CategoricalGrid),
    /// One dense mass per cell.
    Dense(MassGrid),
}

impl ObservationGrid {
    /// The grid's geometry (on the run's lattice).
    pub fn geometry(&self) -> &GridGeometry {
        match self {
            ObservationGrid::Categorical(g) => g.geometry(),
            ObservationGrid::Dense(g) => g.geometry(),
        }
    }

    /// The mass of cell (col, row), `None` outside.
    pub fn mass(&self, col: usize, row: usize) -> Option<Mass> {
        match self {
            ObservationGrid::Categorical(g) => g.get(col, row).map(|&s| Mass::categorical(s)),
            ObservationGrid::Dense(g) => g.get(col, row).copied(),
        }
    }

    /// The cell's focal set if its mass is categorical, `None` outside or if
    /// the mass is spread over several sets.
    pub fn focal_set(&self, col: usize, row: usize) -> Option<FocalSet> {
        match self {
            ObservationGrid::Categorical(g) => g.get(col, row).copied(),
            ObservationGrid::Dense(g) => g.get(col, row).and_then(Mass::as_categorical),
        }
    }

    /// The mass at ENU point (x, y): vacuous outside the grid.
    pub fn mass_at(&self, x: f64, y: f64) -> Mass {
        match self.geometry().cell_of(x, y) {
            Some((c, r)) => self.mass(c, r).unwrap_or_default(),
            None => Mass::vacuous(),
        }
    }

    /// The categorical grid, if binary.
    pub fn as_categorical(&self) -> Option<&CategoricalGrid> {
        match self {
            ObservationGrid::Categorical(g) => Some(g),
            ObservationGrid::Dense(_) => None,
        }
    }

    /// The dense grid, if graded.
    pub fn as_dense(&self) -> Option<&MassGrid> {
        match self {
            ObservationGrid::Dense(g) => Some(g),
            ObservationGrid::Categorical(_) => None,
        }
    }

    /// A dense copy (categorical cells become categorical masses).
    #[allow(
        clippy::missing_panics_doc,
        reason = "a dense copy has the categorical grid's geometry and length"
    )]
    pub fn to_dense(&self) -> MassGrid {
        match self {
            ObservationGrid::Dense(g) => g.clone(),
            ObservationGrid::Categorical(g) => MassGrid::from_vec(
                *g.geometry(),
                g.cells().iter().map(|&s| Mass::categorical(s)).collect(),
            )
            .expect("same geometry, same length"),
        }
    }

    /// Number of cells that carry evidence (mass not all on Θ).
    pub fn informative_cells(&self) -> usize {
        match self {
            ObservationGrid::Categorical(g) => {
                g.cells().iter().filter(|&&s| s != FocalSet::THETA).count()
            }
            ObservationGrid::Dense(g) => g
                .cells()
                .iter()
                .filter(|m| m.get(FocalSet::THETA) < 1.0)
                .count(),
        }
    }
}

/// What a projection kept and dropped, per scan (counts of points).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct ObservationStats {
    /// Points in the scan.
    pub points: usize,
    /// Points with a non-finite coordinate or ground height (skipped).
    pub non_finite: usize,
    /// Points inside the self-hit crop box or nearer than `min_range`.
    pub cropped: usize,
    /// Non-ground points above the height band (no hit, no ray).
    pub above_band: usize,
    /// Non-ground points below the height band (ray only).
    pub below_band: usize,
    /// Ground points (F in their cell).
    pub ground: usize,
    /// Obstacle points in the band (a hit in their cell).
    pub obstacle: usize,
    /// Points beyond `max_range` (ray clipped, no hit).
    pub beyond_range: usize,
    /// Hits that fell outside the window (only with fixed map bounds).
    pub outside_window: usize,
    /// 2-D traversals run for free space.
    pub rays: usize,
}

/// One source's observation at one instant.
///
/// The grid covers exactly the cells the scan touched (`extent` is its
/// geometry's extent): the background map deduces its size from extents
/// alone. A scan that touched nothing (zero points, no footprint) gives an
/// empty 0×0 grid placed at the sensor's cell; [`Observation::is_empty`]
/// tells, and map-size deduction should skip it.
#[derive(Debug, Clone, PartialEq)]
pub struct Observation {
    /// Scan timestamp (s).
    pub time: f64,
    /// The source.
    pub source: SourceId,
    /// The evidence, on the run's lattice.
    pub grid: ObservationGrid,
    /// The ENU box of cells the scan touched (= the grid's extent).
    pub extent: Extent,
    /// What the projection kept and dropped.
    pub stats: ObservationStats,
}

impl Observation {
    /// `true` if the observation touched no cell.
    pub fn is_empty(&self) -> bool {
        self.grid.geometry().is_empty()
    }
}

/// The fusion of one frame's observations (all sources at one instant).
#[derive(Debug, Clone, PartialEq)]
pub struct FusedObservation {
    /// The frame's time (s).
    pub time: f64,
    /// The fused sources, in fusion order.
    pub sources: Vec<SourceId>,
    /// The fused evidence on the union window; conflict kept on ∅.
    pub grid: ObservationGrid,
    /// The union of the fused observations' extents (= the grid's extent).
    pub extent: Extent,
}
