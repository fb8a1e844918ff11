//! Parameters of the ground segmenter, every one named, documented and defaulted.

/// Parameters of [`GroundSegmenter`](super::GroundSegmenter). Lengths in metres,
/// angles in degrees, heights along the sensor's z axis.
///
/// The defaults were tuned on KITTI (HDL-64E, sensor 1.73 m above the road) and
/// checked on tilted, sparse, off-road and 128-beam scans; see the crate README.
///
/// ```
/// use cogrid_lidar::ground::GroundParams;
/// let p = GroundParams { sensor_height: Some(1.73), ..GroundParams::default() };
/// assert_eq!(p.sectors, 120);
/// assert!(p.validate().is_ok());
/// ```
///
/// In TOML (serde; absent keys keep their defaults, unknown keys are errors):
///
/// ```
/// use cogrid_lidar::ground::GroundParams;
/// let p: GroundParams = toml::from_str("sectors = 180\nsensor_height = 1.9").unwrap();
/// assert_eq!((p.sectors, p.sensor_height, p.range_bin), (180, Some(1.9), 1.0));
/// assert!(toml::from_str::<GroundParams>("sector = 180").is_err());
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GroundParams {
    // --- polar grid -------------------------------------------------------
    /// Azimuth sectors of the polar grid (each a vertical scan). Default 120 (3°).
    pub sectors: usize,
    /// Radial size of a grid cell (m). Default 1.0.
    pub range_bin: f32,
    /// Points closer than this (horizontal range, m) are not classified: they are
    /// returned as obstacle with the ground height of the first ring of cells
    /// (vehicle body, invalid returns at the origin). Default 1.0.
    pub min_range: f32,
    /// Outer edge of the grid (m). Farther points are classified against the ground
    /// height of the outermost cells. Default 100.
    pub max_range: f32,

    // --- sensor height and near-field plane ----------------------------------
    /// Height of the sensor above the ground beneath it (m). `None` (default):
    /// estimated per scan as the densest level of the lowest returns within
    /// `near_field_radius`. Either way a plane is then fitted to the near-field
    /// ground so that a tilted sensor or a slope is followed; the value only seeds
    /// that fit.
    pub sensor_height: Option<f32>,
    /// Radius (m) of the near field used to estimate the sensor height and the
    /// local ground plane. Default 15.
    pub near_field_radius: f32,
    /// Largest tilt (degrees) accepted for the near-field plane; beyond it the plane
    /// is taken level. Default 20.
    pub max_tilt_deg: f32,
    /// Fraction (0–1) of a scan's finite points that must lie below the sensor
    /// (z < 0), besides some near-field returns on the fitted ground, or the
    /// scan is implausible (nothing below the sensor): no point is labelled
    /// ground and [`GroundReport::implausible`] says why. 0 turns the fraction
    /// test off. A cloud shifted so that its origin is on the ground passes (about
    /// half its ground is below z = 0). Default 0.01.
    ///
    /// [`GroundReport::implausible`]: super::GroundReport::implausible
    pub min_below_sensor_fraction: f32,

    // --- stage 1: gradient along vertical scans ------------------------------
    /// Height difference (m) allowed between consecutive ground groups of a vertical
    /// scan at (nearly) the same range: a curb passes, a car side does not.
    /// Default 0.2.
    pub max_step: f32,
    /// Gradient (degrees) allowed between consecutive ground groups, on top of the
    /// running ground slope of the scan. Default 5.
    pub max_slope_deg: f32,
    /// Largest deviation (degrees, seen from the sensor) of a ground group from the
    /// near-field plane, and largest running ground slope of a vertical scan; a
    /// guard against following a long ramp of obstacles. Default 25 (was 8:
    /// ground bent up by more than about 12° beyond the near field was lost).
    pub max_plane_deviation_deg: f32,
    /// Largest change of gradient (degrees) at a bend of the ground (a ramp
    /// starting): a cell too steep for the running slope is ground anyway when
    /// it is at most two bins beyond the last ground group, its gradient from
    /// that group is at most this much steeper than the running slope, and the
    /// next `bend_confirm_cells` non-empty cells continue that gradient (each
    /// within `max_step` and `max_slope_deg`). Default 25.
    pub max_bend_deg: f32,
    /// Non-empty cells after a bend that must lie on the bent line (0: no
    /// bends). Default 4.
    pub bend_confirm_cells: usize,
    /// Running slope (degrees) beyond which a ground cell's `candidate_band`
    /// grows by the cell's rise on the steeper part of the slope, so that the
    /// candidates' mean is the height at the cell's centre, not near its lower
    /// edge. Default 7.5.
    pub steep_slope_deg: f32,
    /// Weight of a new gradient in the running ground slope of a scan (0–1).
    /// Default 0.3.
    pub slope_smoothing: f32,
    /// Points of a ground group within this height (m) of its lowest point are
    /// ground candidates; their mean is the group's measured ground height.
    /// Default 0.15.
    pub candidate_band: f32,
    /// A return more than this far (m) below the median lowest return of the
    /// neighbouring cells is an isolated outlier (a reflection seen through the
    /// road): it is left out of its cell's lowest return, so it neither makes
    /// the cell an obstacle nor pulls the ground down as an upper bound. Points
    /// this far below the estimated ground are not labelled ground. Default 2.
    pub outlier_depth: f32,

    // --- stage 2: Markov random field, loopy belief propagation -------------
    /// Weight of a cell's measured ground height per candidate point (1/m²),
    /// saturating at `saturation_points`. Default 4.
    pub data_weight: f32,
    /// Candidate count at which a cell's measurement weight saturates. Default 8.
    pub saturation_points: usize,
    /// Smoothness between neighbouring cells (1/m², scaled by 1/distance²): the
    /// higher, the more a cell follows its neighbours. Default 1.
    pub smoothness: f32,
    /// Weight (1/m²) pulling a cell without candidates below its lowest point when
    /// the estimate rises above it (ground cannot be above a return). Default 2.
    pub upper_bound_weight: f32,
    /// Weight (1/m²) of the near-field plane as a prior in every cell, so cells that
    /// saw nothing stay defined. Default 0.001.
    pub prior_weight: f32,
    /// Belief-propagation iterations per reweighting round (each iteration passes
    /// messages outward, inward, and both ways around). Default 1.
    pub lbp_iterations: usize,
    /// Reweighting rounds: after each, measurements far from the estimate and
    /// neighbour pairs with a height jump are down-weighted (robust MRF). Default 2.
    pub lbp_rounds: usize,
    /// Residual (m) beyond which a cell's measurement is treated as an outlier and
    /// down-weighted. Default 0.3.
    pub outlier_height: f32,
    /// Height jump (m) between neighbouring cells beyond which their coupling is
    /// relaxed, so a real step is kept. Default 0.5.
    pub discontinuity: f32,

    // --- stage 3: per-point label ---------------------------------------------
    /// A point is ground if it is at most this high (m) above the estimated local
    /// ground (bilinear between cell centres). Default 0.1.
    pub ground_threshold: f32,
    /// A cell holding a return more than this (m) above its lowest return is
    /// mixed: ground and an obstacle (a car's lower body, a bush) share it.
    /// Default 0.3.
    pub mixed_cell_height: f32,
    /// In a mixed cell a point is ground only if at most this high (m) above
    /// the estimated ground (and `ground_threshold`, whichever is lower): the
    /// lowest few centimetres of a car's body or a bush are not ground. Default
    /// 0.05.
    pub mixed_cell_threshold: f32,
}

impl Default for GroundParams {
    fn default() -> Self {
        GroundParams {
            sectors: 120,
            range_bin: 1.0,
            min_range: 1.0,
            max_range: 100.0,
            sensor_height: None,
            near_field_radius: 15.0,
            max_tilt_deg: 20.0,
            min_below_sensor_fraction: 0.01,
            max_step: 0.2,
            max_slope_deg: 5.0,
            max_plane_deviation_deg: 25.0,
            max_bend_deg: 25.0,
            bend_confirm_cells: 4,
            steep_slope_deg: 7.5,
            slope_smoothing: 0.3,
            candidate_band: 0.15,
            outlier_depth: 2.0,
            data_weight: 4.0,
            saturation_points: 8,
            smoothness: 1.0,
            upper_bound_weight: 2.0,
            prior_weight: 0.001,
            lbp_iterations: 1,
            lbp_rounds: 2,
            outlier_height: 0.3,
            discontinuity: 0.5,
            ground_threshold: 0.1,
            mixed_cell_height: 0.3,
            mixed_cell_threshold: 0.05,
        }
    }
}

/// Upper bound on the cells of the polar grid (memory stays below ~200 MB).
const MAX_CELLS: usize = 2_000_000;

/// A ground parameter outside its valid range (see [`GroundParams::sanitized`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("ground parameter {field} = {value} is out of range (nearest valid: {valid})")]
pub struct GroundParamsError {
    /// The parameter's name.
    pub field: &'static str,
    /// Its value.
    pub value: String,
    /// The value [`GroundParams::sanitized`] would use instead.
    pub valid: String,
}

impl GroundParams {
    /// Checks that every parameter is already valid — that
    /// [`GroundParams::sanitized`] would change nothing — and names the first
    /// that is not. For configuration from files, where a silent fix would
    /// hide a typo.
    ///
    /// # Errors
    ///
    /// A [`GroundParamsError`] naming the first field that
    /// [`GroundParams::sanitized`] would change, its value and the value it
    /// would use instead.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_lidar::ground::GroundParams;
    /// let bad = GroundParams { sectors: 0, ..GroundParams::default() };
    /// let e = bad.validate().unwrap_err();
    /// assert_eq!((e.field, e.valid.as_str()), ("sectors", "3"));
    /// ```
    pub fn validate(&self) -> Result<(), GroundParamsError> {
        let s = self.sanitized();
        macro_rules! check {
            ($($f:ident),*) => {$(
                if format!("{:?}", self.$f) != format!("{:?}", s.$f) {
                    return Err(GroundParamsError {
                        field: stringify!($f),
                        value: format!("{:?}", self.$f),
                        valid: format!("{:?}", s.$f),
                    });
                }
            )*};
        }
        check!(
            sectors,
            range_bin,
            min_range,
            max_range,
            sensor_height,
            near_field_radius,
            max_tilt_deg,
            min_below_sensor_fraction,
            max_step,
            max_slope_deg,
            max_plane_deviation_deg,
            max_bend_deg,
            bend_confirm_cells,
            steep_slope_deg,
            slope_smoothing,
            candidate_band,
            outlier_depth,
            data_weight,
            saturation_points,
            smoothness,
            upper_bound_weight,
            prior_weight,
            lbp_iterations,
            lbp_rounds,
            outlier_height,
            discontinuity,
            ground_threshold,
            mixed_cell_height,
            mixed_cell_threshold
        );
        Ok(())
    }

    /// The parameters made safe to use: counts at least 1, lengths positive and
    /// ordered, fractions in range, at most about two million grid cells (the
    /// range bin grows if needed). Non-finite values fall back to the defaults.
    /// Used by the segmenter, so no input panics.
    pub fn sanitized(&self) -> GroundParams {
        let pos = |v: f32, d: f32| if v.is_finite() && v > 0.0 { v } else { d };
        let nonneg = |v: f32, d: f32| if v.is_finite() && v >= 0.0 { v } else { d };
        let d = GroundParams::default();
        let sectors = self.sectors.clamp(3, 3600);
        let min_range = nonneg(self.min_range, d.min_range).min(1000.0);
        let mut range_bin = pos(self.range_bin, d.range_bin).clamp(0.01, 1000.0);
        let mut max_range = pos(self.max_range, d.max_range).min(10_000.0);
        if max_range < min_range + range_bin {
            max_range = min_range + range_bin;
        }
        // At most about two million cells.
        let max_bins = (MAX_CELLS / sectors).max(1) as f32;
        if (max_range - min_range) / range_bin > max_bins {
            range_bin = (max_range - min_range) / max_bins;
        }
        GroundParams {
            sectors,
            range_bin,
            min_range,
            max_range,
            sensor_height: self.sensor_height.filter(|h| h.is_finite()),
            near_field_radius: pos(self.near_field_radius, d.near_field_radius),
            max_tilt_deg: nonneg(self.max_tilt_deg, d.max_tilt_deg).min(60.0),
            min_below_sensor_fraction: nonneg(
                self.min_below_sensor_fraction,
                d.min_below_sensor_fraction,
            )
            .min(1.0),
            max_step: nonneg(self.max_step, d.max_step),
            max_slope_deg: nonneg(self.max_slope_deg, d.max_slope_deg).min(80.0),
            max_plane_deviation_deg: nonneg(
                self.max_plane_deviation_deg,
                d.max_plane_deviation_deg,
            )
            .min(80.0),
            max_bend_deg: nonneg(self.max_bend_deg, d.max_bend_deg).min(80.0),
            bend_confirm_cells: self.bend_confirm_cells.min(100),
            steep_slope_deg: nonneg(self.steep_slope_deg, d.steep_slope_deg).min(80.0),
            slope_smoothing: nonneg(self.slope_smoothing, d.slope_smoothing).min(1.0),
            candidate_band: nonneg(self.candidate_band, d.candidate_band),
            outlier_depth: pos(self.outlier_depth, d.outlier_depth),
            data_weight: pos(self.data_weight, d.data_weight),
            saturation_points: self.saturation_points.max(1),
            smoothness: nonneg(self.smoothness, d.smoothness),
            upper_bound_weight: nonneg(self.upper_bound_weight, d.upper_bound_weight),
            prior_weight: pos(self.prior_weight, d.prior_weight),
            lbp_iterations: self.lbp_iterations.min(1000),
            lbp_rounds: self.lbp_rounds.clamp(1, 100),
            outlier_height: pos(self.outlier_height, d.outlier_height),
            discontinuity: pos(self.discontinuity, d.discontinuity),
            ground_threshold: if self.ground_threshold.is_finite() {
                self.ground_threshold
            } else {
                d.ground_threshold
            },
            mixed_cell_height: pos(self.mixed_cell_height, d.mixed_cell_height),
            mixed_cell_threshold: if self.mixed_cell_threshold.is_finite() {
                self.mixed_cell_threshold
            } else {
                d.mixed_cell_threshold
            },
        }
    }
}
