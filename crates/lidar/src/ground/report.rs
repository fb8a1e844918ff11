//! What the segmenter noticed about a scan besides the labels: points it
//! dropped, outliers it ignored, and whether the scan looked like a scan from a
//! sensor above the ground at all; and the typed error of the strict mode.

use super::{GroundPlane, GroundSegmenter};
use crate::{PointCloud, Segmentation};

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

/// Height (m) above the sensor beyond which a near-field ground is implausible
/// (a cloud whose origin is on the ground has its ground near 0).
pub const MAX_GROUND_ABOVE_SENSOR: f32 = 0.2;

impl GroundSegmenter {
    /// What the last scan's segmentation noticed: dropped non-finite points,
    /// ignored outliers, an implausible scan (see [`GroundReport`]).
    pub fn report(&self) -> &GroundReport {
        &self.report
    }

    /// As [`segment`](Self::segment), returning the scan's [`GroundReport`] too.
    ///
    /// ```
    /// use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
    /// use cogrid_lidar::PointCloud;
    /// use glam::Vec3;
    /// // Only points 2 m above the sensor: no ground below it.
    /// let mut cloud = PointCloud::default();
    /// for i in 0..2000 {
    ///     let (a, r) = (i as f32 * 0.01, 3.0 + (i % 50) as f32 * 0.2);
    ///     cloud.push(Vec3::new(r * a.cos(), r * a.sin(), 2.0), 0.0);
    /// }
    /// let mut seg = GroundSegmenter::new(GroundParams::default());
    /// let (out, report) = seg.segment_with_report(&cloud);
    /// assert!(report.implausible.is_some());
    /// assert!(out.ground.iter().all(|&g| !g));
    /// ```
    pub fn segment_with_report(&mut self, cloud: &PointCloud) -> (Segmentation, GroundReport) {
        let out = self.segment(cloud);
        (out, self.report.clone())
    }

    /// Strict mode: as [`segment`](Self::segment), but a scan with non-finite
    /// points or with nothing below the sensor is an error, not a flag.
    ///
    /// # Errors
    ///
    /// [`GroundError::NonFinitePoints`] if some points have a non-finite
    /// coordinate; [`GroundError::Implausible`] if the scan has no plausible
    /// ground below the sensor (see [`GroundReport::implausible`]).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_lidar::ground::{GroundError, GroundParams, GroundSegmenter};
    /// use cogrid_lidar::PointCloud;
    /// use glam::Vec3;
    /// let mut cloud = PointCloud::default();
    /// cloud.push(Vec3::new(5.0, f32::INFINITY, -1.7), 0.0);
    /// let mut seg = GroundSegmenter::new(GroundParams::default());
    /// let e = seg.segment_checked(&cloud).unwrap_err();
    /// assert_eq!(e, GroundError::NonFinitePoints { count: 1, points: 1 });
    /// ```
    pub fn segment_checked(&mut self, cloud: &PointCloud) -> Result<Segmentation, GroundError> {
        let out = self.segment(cloud);
        let r = &self.report;
        if r.dropped_non_finite > 0 {
            return Err(GroundError::NonFinitePoints {
                count: r.dropped_non_finite,
                points: r.points,
            });
        }
        match r.implausible {
            Some(why) => Err(GroundError::Implausible(why)),
            None => Ok(out),
        }
    }

    /// `Some` when too few points are below the sensor (`below` of the
    /// `finite` points), fewer than three near-field returns lie on the plane,
    /// or the plane is more than [`MAX_GROUND_ABOVE_SENSOR`] above the sensor.
    pub(super) fn check_plausible(
        &self,
        plane: GroundPlane,
        below: usize,
        finite: usize,
    ) -> Option<ImplausibleScan> {
        let on = self
            .samples
            .iter()
            .filter(|s| (s[2] - plane.z(s[0], s[1])).abs() <= 0.25)
            .count();
        let min = self.params.min_below_sensor_fraction;
        let frac = below as f32 / finite.max(1) as f32;
        let above = plane.c > MAX_GROUND_ABOVE_SENSOR;
        (frac < min || on < 3 || above).then_some(ImplausibleScan {
            below_sensor_fraction: frac,
            min_below_sensor_fraction: min,
            near_field_ground_returns: on,
            ground_z_at_sensor: if self.samples.is_empty() {
                f32::NAN
            } else {
                plane.c
            },
        })
    }
}
