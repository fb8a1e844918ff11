//! Per-source sensor configuration of the observation step (serde, with
//! documented defaults).
//!
//! Defaults describe a roof-mounted rotating LiDAR on a passenger car (the
//! KITTI HDL-64E set-up): 80 m reach, 1 m minimum range, a car-sized self-hit
//! crop box, an obstacle band 0.2–2.5 m above the local ground, free-space rays
//! by the polar method, binary masses, classifier "moving" evidence widened to
//! M, and a 4.8 m × 1.9 m ego footprint centred on the pose. A roadside unit
//! uses [`SensorConfig::roadside`] (no crop box, no footprint); a recorded
//! source's metadata gives its own with [`SensorConfig::for_source`].

use serde::{Deserialize, Serialize};

use crate::formats::recording::{SourceInfo, SourceKind, VehicleBody};
use crate::observe::ObserveError;

/// Margin (m) added around a recorded vehicle body for its self-hit crop box.
pub const BODY_CROP_MARGIN: f32 = 0.2;

/// An axis-aligned box in the sensor frame (metres; x forward, y left, z up).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CropBox {
    /// Lower corner `[x, y, z]` (m, sensor frame).
    pub min: [f32; 3],
    /// Upper corner `[x, y, z]` (m, sensor frame).
    pub max: [f32; 3],
}

impl CropBox {
    /// The default self-hit box of a roof LiDAR on a car: x ∈ [−2.7, 2.7],
    /// y ∈ [−1.1, 1.1], z ∈ [−2.0, 0.3] m around the sensor.
    pub const CAR: CropBox = CropBox {
        min: [-2.7, -1.1, -2.0],
        max: [2.7, 1.1, 0.3],
    };

    /// `true` if sensor-frame point `(x, y, z)` lies inside (bounds included).
    #[inline]
    pub fn contains(&self, x: f32, y: f32, z: f32) -> bool {
        x >= self.min[0]
            && x <= self.max[0]
            && y >= self.min[1]
            && y <= self.max[1]
            && z >= self.min[2]
            && z <= self.max[2]
    }
}

/// The height band above the local ground in which a non-ground return is
/// obstacle evidence (metres, measured along the sensor's z).
///
/// Points below `min` (kerbs, small debris) are not obstacles but still give a
/// free-space ray; points above `max` (tree canopy, bridges, sign gantries)
/// count for nothing: no hit and no ray, so canopy over a road does not block it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeightBand {
    /// Lowest obstacle height above the local ground (m). Default 0.2.
    pub min: f32,
    /// Highest obstacle height above the local ground (m). Default 2.5.
    pub max: f32,
}

impl Default for HeightBand {
    fn default() -> Self {
        HeightBand { min: 0.2, max: 2.5 }
    }
}

/// How free space along the rays is rasterised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FreeSpaceMode {
    /// No free-space rays: only ground returns give F.
    Off,
    /// One 2-D traversal per azimuth bin, towards that bin's nearest in-band
    /// obstacle return, or its farthest ray-giving return when it has no
    /// obstacle (the default; see [`crate::observe::free_space`]).
    #[default]
    Polar,
    /// One 2-D traversal per return (the reference; slow on dense scans).
    PerPoint,
}

/// Binary masses (the paper's default) or graded ones.
///
/// Graded masses, per cell of one scan, with `h` in-band obstacle hits whose
/// refined sets unite to `A`, and `n` free observations (ground returns in the
/// cell plus rays passing through it):
///
/// * `h > 0`: `m(A) = 1 − (1 − c_hit)^h`, `m(Θ) = (1 − c_hit)^h`
///   (obstacle outweighs free, as in the binary case);
/// * `h = 0, n > 0`: `m(F) = 1 − (1 − c_free)^n`, `m(Θ) = (1 − c_free)^n`;
/// * otherwise vacuous, `m(Θ) = 1`; the ego footprint is `m(D) = 1`.
///
/// That is the conjunctive combination of `h` (or `n`) independent simple
/// supports of weight `c_hit` (or `c_free`).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MassModel {
    /// One focal set per cell with mass 1 (a `CategoricalGrid`).
    #[default]
    Binary,
    /// Dense masses from counts (a `MassGrid`), see the type's doc.
    Graded {
        /// Confidence `c_hit ∈ [0, 1]` of one obstacle return.
        hit_confidence: f32,
        /// Confidence `c_free ∈ [0, 1]` of one free observation.
        free_confidence: f32,
    },
}

impl MassModel {
    /// Graded masses with `c_hit = 0.6`, `c_free = 0.3`.
    pub const GRADED_DEFAULT: MassModel = MassModel::Graded {
        hit_confidence: 0.6,
        free_confidence: 0.3,
    };
}

/// An equipped vehicle's box, relative to its pose (GNSS/INS body pose, or
/// the sensor pose when no body pose is given): length along the heading,
/// width across, and the box centre's offset from the pose origin.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct VehicleBox {
    /// Length along the heading (m).
    pub length: f32,
    /// Width across the heading (m).
    pub width: f32,
    /// Box centre ahead of the pose origin (m).
    #[serde(default)]
    pub center_forward: f32,
    /// Box centre left of the pose origin (m).
    #[serde(default)]
    pub center_left: f32,
}

impl VehicleBox {
    /// A passenger car, 4.8 m × 1.9 m, centred on the pose.
    pub const CAR: VehicleBox = VehicleBox {
        length: 4.8,
        width: 1.9,
        center_forward: 0.0,
        center_left: 0.0,
    };
}

/// How one source's scans become observation grids.
///
/// ```
/// use cogrid_lidar::observe::{FreeSpaceMode, SensorConfig};
/// let c = SensorConfig::default();
/// assert_eq!(c.max_range, 80.0);
/// assert_eq!((c.height_band.min, c.height_band.max), (0.2, 2.5));
/// assert_eq!(c.free_space, FreeSpaceMode::Polar);
/// assert!(c.footprint.is_some() && SensorConfig::roadside().footprint.is_none());
/// c.validate().unwrap();
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorConfig {
    /// Reach (m, horizontal): the window's half-side. Returns beyond it give
    /// no hit; their ray is clipped at this range. Default 80.
    pub max_range: f32,
    /// Returns nearer than this (m, horizontal) are dropped, and free-space
    /// rays start at this distance from the sensor. Default 1.
    pub min_range: f32,
    /// Self-hit box in the sensor frame: returns inside are dropped.
    /// Default [`CropBox::CAR`].
    pub crop_box: Option<CropBox>,
    /// Obstacle height band above the local ground. Default 0.2–2.5 m.
    pub height_band: HeightBand,
    /// Free-space rays. Default [`FreeSpaceMode::Polar`].
    pub free_space: FreeSpaceMode,
    /// Azimuth bins of the polar method; 0 (default) picks
    /// `⌈2π · max_range / resolution⌉`, so neighbouring bins' rays are at most
    /// one cell apart at full reach.
    pub azimuth_bins: u32,
    /// Binary (default) or graded masses.
    pub mass_model: MassModel,
    /// Keep a classifier's D ("moving") evidence; when `false` (default) it is
    /// widened to M, as the paper used classes for I/M only.
    pub moving_as_dynamic: bool,
    /// The vehicle's own box, drawn as D at the ego pose. `None` for roadside
    /// units. Default [`VehicleBox::CAR`].
    pub footprint: Option<VehicleBox>,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            max_range: 80.0,
            min_range: 1.0,
            crop_box: Some(CropBox::CAR),
            height_band: HeightBand::default(),
            free_space: FreeSpaceMode::Polar,
            azimuth_bins: 0,
            mass_model: MassModel::Binary,
            moving_as_dynamic: false,
            footprint: Some(VehicleBox::CAR),
        }
    }
}

impl SensorConfig {
    /// A roadside unit: the defaults without crop box or footprint.
    pub fn roadside() -> Self {
        SensorConfig {
            crop_box: None,
            footprint: None,
            ..SensorConfig::default()
        }
    }

    /// The configuration of a recorded source: a roadside unit gets
    /// [`SensorConfig::roadside`]; a vehicle with a body gets
    /// [`SensorConfig::for_vehicle`]; a vehicle without one the defaults.
    ///
    /// ```
    /// use cogrid_lidar::formats::recording::SourceInfo;
    /// use cogrid_lidar::observe::SensorConfig;
    /// use cogrid_lidar::SensorModel;
    /// let rsu = SourceInfo::roadside("rsu", SensorModel::Vls128);
    /// assert_eq!(SensorConfig::for_source(&rsu), SensorConfig::roadside());
    /// ```
    pub fn for_source(info: &SourceInfo) -> Self {
        match (info.kind, &info.vehicle) {
            (SourceKind::Roadside, _) => SensorConfig::roadside(),
            (SourceKind::Vehicle, Some(body)) => SensorConfig::for_vehicle(body),
            (SourceKind::Vehicle, None) => SensorConfig::default(),
        }
    }

    /// The defaults with a recorded vehicle's body: the footprint is the body
    /// box placed relative to the **sensor** pose (its centre is at `−mount`
    /// in the sensor frame, whose axes are the vehicle's), and the crop box is
    /// the body box in the sensor frame grown by `BODY_CROP_MARGIN`, from the
    /// ground under the body to its roof.
    pub fn for_vehicle(body: &VehicleBody) -> Self {
        let [mx, my, mz] = body.mount.map(|v| v as f32);
        let (hl, hw) = (body.length as f32 / 2.0, body.width as f32 / 2.0);
        let m = BODY_CROP_MARGIN;
        SensorConfig {
            crop_box: Some(CropBox {
                min: [-mx - hl - m, -my - hw - m, -mz - m],
                max: [-mx + hl + m, -my + hw + m, body.height as f32 - mz + m],
            }),
            footprint: Some(VehicleBox {
                length: body.length as f32,
                width: body.width as f32,
                center_forward: -mx,
                center_left: -my,
            }),
            ..SensorConfig::default()
        }
    }

    /// Checks every field; a typed error names the first bad one.
    ///
    /// # Errors
    ///
    /// [`ObserveError::BadConfig`] naming the first bad field.
    pub fn validate(&self) -> Result<(), ObserveError> {
        let bad = |s: String| Err(ObserveError::BadConfig(s));
        if !(self.max_range.is_finite() && self.max_range > 0.0) {
            return bad(format!(
                "max_range {} must be finite and > 0",
                self.max_range
            ));
        }
        if !(self.min_range.is_finite() && self.min_range >= 0.0 && self.min_range < self.max_range)
        {
            return bad(format!(
                "min_range {} must be finite, ≥ 0 and < max_range {}",
                self.min_range, self.max_range
            ));
        }
        if let Some(b) = &self.crop_box {
            if (0..3)
                .any(|k| !(b.min[k].is_finite() && b.max[k].is_finite() && b.min[k] <= b.max[k]))
            {
                return bad(format!("crop_box {b:?} must be finite with min ≤ max"));
            }
        }
        let h = &self.height_band;
        if !(h.min.is_finite() && h.max.is_finite() && h.min < h.max) {
            return bad(format!("height_band {h:?} must be finite with min < max"));
        }
        if let MassModel::Graded {
            hit_confidence,
            free_confidence,
        } = self.mass_model
        {
            for (n, c) in [
                ("hit_confidence", hit_confidence),
                ("free_confidence", free_confidence),
            ] {
                if !(0.0..=1.0).contains(&c) {
                    return bad(format!("{n} {c} must be in [0, 1]"));
                }
            }
        }
        if let Some(v) = &self.footprint {
            let ok = [v.length, v.width, v.center_forward, v.center_left]
                .iter()
                .all(|x| x.is_finite())
                && v.length > 0.0
                && v.width > 0.0;
            if !ok {
                return bad(format!(
                    "footprint {v:?} must be finite with positive sides"
                ));
            }
        }
        if self.azimuth_bins > 1 << 22 {
            return bad(format!(
                "azimuth_bins {} is over 4 194 304",
                self.azimuth_bins
            ));
        }
        Ok(())
    }
}
