//! Parameters of the background map (accumulation and classification), as one
//! serde struct with the paper's defaults.

use serde::{Deserialize, Serialize};

use crate::{BgmapError, CellRuns, FilterParams};

/// What a cell with enough occupancy but no class (w_i = w_s = 0) becomes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UnclassifiedOccupancy {
    /// The paper's tie rule (w_i ≥ w_s holds with 0 ≥ 0): immovable I.
    #[default]
    Immovable,
    /// Say only what is known: occupied by something not dynamic, {I, S}.
    ImmovableOrStatic,
}

/// Which evidence makes a cell passable (P).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PassableRule {
    /// The paper's: the longest free run w_f reaches t_f.
    #[default]
    LongestFreeRun,
    /// The paper's, or motion: at least `min_departures` times, movable or
    /// unclassified occupancy was followed by `departure_free_frames` free
    /// observations in a row (see `Departures`).
    MotionEvidence,
}

/// Parameters of pass 2 (accumulation) and of the classification.
///
/// Defaults are the paper's: t_f = 30, t_o = 5; unknown observations do not
/// break runs; unclassified occupancy follows the tie rule (I); passable by
/// the longest free run only.
///
/// ```
/// use cogrid_bgmap::MapParams;
/// let p: MapParams = toml::from_str("t_f = 12").unwrap();
/// assert_eq!((p.t_f, p.t_o), (12, 5));
/// assert!(MapParams { t_o: 0, ..MapParams::default() }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MapParams {
    /// t_f: minimal longest run of passable observations for P.
    pub t_f: u32,
    /// t_o: minimal longest run of occupied observations for I or S.
    pub t_o: u32,
    /// If `true`, an unknown observation ends every current run (default
    /// `false`: it changes nothing).
    pub unknown_breaks_runs: bool,
    /// The class of occupancy seen without class information.
    pub unclassified: UnclassifiedOccupancy,
    /// Which evidence makes a cell passable.
    pub passable: PassableRule,
    /// [`PassableRule::MotionEvidence`]: free observations in a row after
    /// occupancy that count as one departure.
    pub departure_free_frames: u32,
    /// [`PassableRule::MotionEvidence`]: departures that make a cell P.
    pub min_departures: u32,
    /// [`PassableRule::MotionEvidence`]: an S cell becomes Θ_M when fewer
    /// than this percentage of the S cells around it were occupied during its
    /// own occupied run (swept by something that moved, see
    /// `swept`); 0 keeps every S cell.
    pub swept_overlap_percent: u32,
    /// [`PassableRule::MotionEvidence`]: the neighbourhood of that test, in
    /// cells (Chebyshev radius).
    pub swept_radius_cells: u32,
}

impl Default for MapParams {
    fn default() -> Self {
        MapParams {
            t_f: 30,
            t_o: 5,
            unknown_breaks_runs: false,
            unclassified: UnclassifiedOccupancy::Immovable,
            passable: PassableRule::LongestFreeRun,
            departure_free_frames: 5,
            min_departures: 3,
            swept_overlap_percent: 50,
            swept_radius_cells: 25,
        }
    }
}

impl MapParams {
    /// Checks the thresholds: each must be in `1..=65535` (0 would classify
    /// never-observed cells; above [`CellRuns::MAX_RUN`] a saturated counter
    /// could never reach it).
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] naming the first of `t_f`, `t_o`,
    /// `departure_free_frames` that is 0 or above [`CellRuns::MAX_RUN`], or
    /// `min_departures` if 0 or above 32767 (the departure counter's maximum);
    /// or if `swept_overlap_percent` > 100 or `swept_radius_cells` > 1000.
    pub fn validate(&self) -> Result<(), BgmapError> {
        for (name, t) in [
            ("t_f", self.t_f),
            ("t_o", self.t_o),
            ("departure_free_frames", self.departure_free_frames),
            ("min_departures", self.min_departures),
        ] {
            let max = match name {
                "min_departures" => u32::from(crate::Departures::MAX),
                _ => u32::from(CellRuns::MAX_RUN),
            };
            if t == 0 || t > max {
                return Err(BgmapError::BadParams(format!(
                    "{name} = {t}, must be in 1..={max}"
                )));
            }
        }
        if self.swept_overlap_percent > 100 || self.swept_radius_cells > 1000 {
            return Err(BgmapError::BadParams(format!(
                "swept_overlap_percent = {} must be in 0..=100 and swept_radius_cells = {} in 0..=1000",
                self.swept_overlap_percent, self.swept_radius_cells
            )));
        }
        Ok(())
    }
}

/// All bgmap parameters: the map's and the temporal filter's.
///
/// ```
/// use cogrid_bgmap::{BgmapParams, FilterMode};
/// let p: BgmapParams = toml::from_str("[map]\nt_o = 8\n[filter]\nmode = \"forward\"").unwrap();
/// assert_eq!(p.map.t_o, 8);
/// assert_eq!(p.filter.mode, FilterMode::Forward);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BgmapParams {
    /// Accumulation and classification.
    pub map: MapParams,
    /// Temporal filtering of the observation grids.
    pub filter: FilterParams,
}

impl BgmapParams {
    /// Checks both parts.
    ///
    /// # Errors
    ///
    /// [`BgmapError::BadParams`] as [`MapParams::validate`], then as
    /// [`FilterParams::validate`].
    pub fn validate(&self) -> Result<(), BgmapError> {
        self.map.validate()?;
        self.filter.validate()
    }
}
