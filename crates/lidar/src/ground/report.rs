//! What the segmenter noticed about a scan besides the labels: points it
//! dropped, outliers it ignored, and whether the scan looked like a scan from a
//! sensor above the ground at all; and the typed error of the strict mode.

/// Why a scan is implausible: (almost) nothing below the sensor, no near-field
/// return on the ground found, or that ground more than
/// [`MAX_GROUND_ABOVE_SENSOR`](super::MAX_GROUND_ABOVE_SENSOR) above the sensor.
///
/// A rotating LiDAR above the ground sees the ground below itself. When (almost)
/// no point is below the sensor (a scan shifted or flipped, a wrong frame, a
/// cloud of canopy and building tops only), the near-field plane is fitted to
/// whatever is lowest and nearly every point would come out "ground". The
/// segmenter then labels no point ground and says so. Checked by
/// [`GroundParams::min_below_sensor_fraction`](super::GroundParams::min_below_sensor_fraction).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImplausibleScan {
    /// Fraction (0–1) of the finite points below the sensor (z < 0).
    pub below_sensor_fraction: f32,
    /// The fraction required.
    pub min_below_sensor_fraction: f32,
    /// Near-field returns within 0.25 m of the fitted near-field ground (at
    /// least 3 are required).
    pub near_field_ground_returns: usize,
    /// Height (sensor-frame z, m) of the fitted near-field ground at the
    /// sensor's foot; `NaN` when there was no near-field return at all.
    pub ground_z_at_sensor: f32,
}

impl std::fmt::Display for ImplausibleScan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{:.2} % of the points are below the sensor (at least {:.2} % required) and {} \
             near-field returns lie on the ground found at z = {:.2} m under it (at least 3 \
             required, and at most 0.2 m above the sensor): nothing plausible below the sensor",
            100.0 * self.below_sensor_fraction,
            100.0 * self.min_below_sensor_fraction,
            self.near_field_ground_returns,
            self.ground_z_at_sensor
        )
    }
}

/// What the last scan's segmentation noticed
/// ([`GroundSegmenter::report`](super::GroundSegmenter::report)).
///
/// ```
/// use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
/// use cogrid_lidar::PointCloud;
/// use glam::Vec3;
/// let mut cloud = PointCloud::default();
/// for i in 0..400 {
///     let a = i as f32 * 0.05;
///     cloud.push(Vec3::new(6.0 * a.cos(), 6.0 * a.sin(), -1.7), 0.0);
/// }
/// cloud.push(Vec3::new(f32::NAN, 0.0, -1.7), 0.0);
/// let mut seg = GroundSegmenter::new(GroundParams::default());
/// let (out, report) = seg.segment_with_report(&cloud);
/// assert_eq!((report.points, report.dropped_non_finite), (401, 1));
/// assert!(!out.ground[400] && out.ground_z[400].is_finite());
/// assert!(report.implausible.is_none());
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct GroundReport {
    /// Points in the scan.
    pub points: usize,
    /// Points with a non-finite coordinate: left out of every stage, never
    /// ground; their `ground_z` is the ground below their (x, y) when those
    /// are finite, else the near-field plane's height at the sensor's foot.
    pub dropped_non_finite: usize,
    /// Returns far below their neighbouring cells' lowest returns (reflections),
    /// left out of the ground estimate
    /// ([`GroundParams::outlier_depth`](super::GroundParams::outlier_depth)).
    pub below_ground_outliers: usize,
    /// `Some` when the scan has no plausible ground below the sensor; then no
    /// point is labelled ground.
    pub implausible: Option<ImplausibleScan>,
}

/// A scan the strict mode
/// ([`GroundSegmenter::segment_checked`](super::GroundSegmenter::segment_checked))
/// refuses.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GroundError {
    /// Some points have a NaN or infinite coordinate.
    #[error("{count} of {points} points have a coordinate that is not a finite number")]
    NonFinitePoints {
        /// Points with a non-finite coordinate.
        count: usize,
        /// Points in the scan.
        points: usize,
    },
    /// The scan has no plausible ground below the sensor.
    #[error("implausible scan: {0}")]
    Implausible(ImplausibleScan),
}
