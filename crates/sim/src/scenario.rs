//! The scenario description (serde, TOML): scene, road users, equipped agents,
//! noise and timing. [`Scenario::default`] is the paper-like town block.
//!
//! Frames and units: ENU metres (x east, y north, z up), headings in radians
//! from +x, times in seconds from the start of the sequence. Heights of objects
//! are above the local ground.

use serde::{Deserialize, Serialize};

use crate::trajectory::Path;
use crate::SimError;

/// A whole simulated sequence (the crate docs simulate one).
///
/// # Examples
///
/// ```
/// use cogrid_sim::Scenario;
/// let mut sc = Scenario::default();
/// sc.duration_s = 2.0;
/// let back = Scenario::from_toml_str(&sc.to_toml_string()).unwrap();
/// assert_eq!(back, sc);
/// sc.duration_s = f64::NAN;
/// assert!(sc.validate().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Seed of every random stream (noise, dropouts, pose errors).
    pub seed: u64,
    /// Frame rate (Hz); every source scans once per frame.
    pub rate_hz: f64,
    /// Sequence length (s); frames are `k / rate_hz` for `k < round(duration · rate)`.
    pub duration_s: f64,
    /// Key frames of the truth (as a human would label them): every N frames, and the last frame.
    pub keyframe_every: usize,
    /// Ground surface.
    pub ground: Ground,
    /// Sensor and pose noise.
    pub noise: Noise,
    /// Ray-casting settings.
    pub sensing: Sensing,
    /// Region of interest polygon (ENU m) of the evaluation.
    pub roi: Vec<[f64; 2]>,
    /// Road and sidewalk polygons: the truth of passable space. Elsewhere is terrain.
    pub areas: Vec<Area>,
    /// Buildings (occluders, immovable).
    #[serde(default)]
    pub buildings: Vec<Building>,
    /// Trees: trunk cylinder and spherical canopy.
    #[serde(default)]
    pub trees: Vec<Tree>,
    /// Poles (street lights, signs).
    #[serde(default)]
    pub poles: Vec<Pole>,
    /// Fences (thin walls).
    #[serde(default)]
    pub fences: Vec<Fence>,
    /// Parked cars (static objects), possibly present for part of the sequence only.
    #[serde(default)]
    pub parked_cars: Vec<ParkedCar>,
    /// Moving road users (without sensors).
    #[serde(default)]
    pub road_users: Vec<RoadUser>,
    /// Equipped vehicles with a roof LiDAR (road users too).
    #[serde(default)]
    pub vehicles: Vec<EquippedVehicle>,
    /// Roadside LiDAR units on poles.
    #[serde(default)]
    pub roadside: Vec<RoadsideUnit>,
}

/// The ground: a plane `z = slope_x · x + slope_y · y` (flat when both are 0).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ground {
    /// Gradient along x (dimensionless, e.g. 0.03 for 3 %).
    #[serde(default)]
    pub slope_x: f64,
    /// Gradient along y.
    #[serde(default)]
    pub slope_y: f64,
}

impl Ground {
    /// Ground height at `(x, y)` (m).
    pub fn height(&self, x: f64, y: f64) -> f64 {
        self.slope_x * x + self.slope_y * y
    }

    /// Orientation (body → ENU) of a vehicle of `heading` (rad from +x)
    /// standing on the plane: pitch and roll follow the ground, so the body's
    /// z axis is (nearly) the ground normal. Level ground: the yaw alone.
    pub fn body_rotation(&self, heading: f64) -> nalgebra::UnitQuaternion<f64> {
        let (sh, ch) = heading.sin_cos();
        let fwd = self.slope_x * ch + self.slope_y * sh;
        let left = -self.slope_x * sh + self.slope_y * ch;
        nalgebra::UnitQuaternion::from_euler_angles(left.atan(), -fwd.atan(), heading)
    }

    /// `true` if the plane is level.
    pub fn is_level(&self) -> bool {
        self.slope_x == 0.0 && self.slope_y == 0.0
    }
}

/// Noise of the sensors and of the GNSS/INS poses (one standard deviation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// Range noise σ (m), Gaussian, along the ray.
    pub range_sigma_m: f64,
    /// Probability that a ray which hit something returns nothing.
    pub dropout: f64,
    /// Horizontal position error σ of vehicle poses (m, per axis).
    pub pose_sigma_xy_m: f64,
    /// Vertical position error σ (m).
    pub pose_sigma_z_m: f64,
    /// Heading error σ (rad).
    pub pose_sigma_yaw_rad: f64,
    /// Roll and pitch error σ (rad).
    pub pose_sigma_tilt_rad: f64,
    /// Scale of the roadside units' fixed calibration error relative to the
    /// vehicle σ above (the error is drawn once per unit, not per frame).
    pub roadside_calibration_scale: f64,
}

/// Which ray caster computes the scans.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Backend {
    /// Analytic primitives, culled per azimuth column (fast; tested against parry3d).
    #[default]
    Fast,
    /// parry3d: a BVH over the static scene plus the dynamic boxes of the frame (reference).
    Parry,
}

/// Ray-casting settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensing {
    /// Azimuth steps per revolution; `None` uses the sensor model's own (1800 at 10 Hz).
    #[serde(default)]
    pub azimuth_steps: Option<usize>,
    /// Maximum range (m) of every sensor; `None` uses the model's (VLP-32C 200 m, VLS-128 245 m).
    #[serde(default)]
    pub max_range_m: Option<f64>,
    /// Returns closer than this (m) are discarded, as the sensors do.
    pub min_range_m: f64,
    /// The ray caster.
    #[serde(default)]
    pub backend: Backend,
}

/// Kind of a ground area.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AreaKind {
    /// Road (SemanticKITTI 40).
    Road,
    /// Sidewalk (SemanticKITTI 48).
    Sidewalk,
}

/// A ground polygon; later areas win where they overlap.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Area {
    /// Road or sidewalk.
    pub kind: AreaKind,
    /// Vertices (ENU m), at least three.
    pub polygon: Vec<[f64; 2]>,
}

/// A box building.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Building {
    /// Footprint centre (ENU m).
    pub center: [f64; 2],
    /// Heading of the length axis (rad).
    #[serde(default)]
    pub heading: f64,
    /// Footprint length (m).
    pub length: f64,
    /// Footprint width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
}

/// A tree: a trunk cylinder up to the canopy centre, and a spherical canopy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Tree {
    /// Trunk position (ENU m).
    pub position: [f64; 2],
    /// Trunk radius (m).
    pub trunk_radius: f64,
    /// Canopy centre offset from the trunk (m), e.g. toward the road.
    #[serde(default)]
    pub canopy_offset: [f64; 2],
    /// Canopy centre height above ground (m); the trunk reaches it.
    pub canopy_height: f64,
    /// Canopy radius (m).
    pub canopy_radius: f64,
}

/// A vertical pole.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pole {
    /// Position (ENU m).
    pub position: [f64; 2],
    /// Radius (m).
    pub radius: f64,
    /// Height (m).
    pub height: f64,
}

/// A straight fence between two points.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fence {
    /// One end (ENU m).
    pub from: [f64; 2],
    /// Other end (ENU m).
    pub to: [f64; 2],
    /// Height (m).
    pub height: f64,
    /// Thickness (m).
    pub thickness: f64,
}

/// A parked car: a static object present during `[present_from, present_to)`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParkedCar {
    /// Footprint centre (ENU m).
    pub center: [f64; 2],
    /// Heading (rad).
    pub heading: f64,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Height (m).
    pub height: f64,
    /// Arrival time (s); `None`: there from the start.
    #[serde(default)]
    pub present_from: Option<f64>,
    /// Departure time (s); `None`: there until the end.
    #[serde(default)]
    pub present_to: Option<f64>,
}

impl ParkedCar {
    /// `true` if the car is parked at time `t`.
    pub fn present_at(&self, t: f64) -> bool {
        self.present_from.is_none_or(|a| t >= a) && self.present_to.is_none_or(|b| t < b)
    }
}

/// Class of a road user (also the truth's class string).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UserClass {
    /// A car (SemanticKITTI 10, moving 252).
    Car,
    /// A cyclist (SemanticKITTI 31 bicyclist, moving 253).
    Cyclist,
    /// A pedestrian (SemanticKITTI 30 person, moving 254).
    Pedestrian,
}

impl UserClass {
    /// The class name used in truth files.
    pub fn name(&self) -> &'static str {
        match self {
            UserClass::Car => "car",
            UserClass::Cyclist => "cyclist",
            UserClass::Pedestrian => "pedestrian",
        }
    }

    /// SemanticKITTI class id, moving or not.
    pub fn semantic_kitti(&self, moving: bool) -> u16 {
        match (self, moving) {
            (UserClass::Car, false) => 10,
            (UserClass::Car, true) => 252,
            (UserClass::Cyclist, false) => 31,
            (UserClass::Cyclist, true) => 253,
            (UserClass::Pedestrian, false) => 30,
            (UserClass::Pedestrian, true) => 254,
        }
    }
}

/// A road user without a sensor: a box moving along a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadUser {
    /// Class.
    pub class: UserClass,
    /// Box length (m).
    pub length: f64,
    /// Box width (m).
    pub width: f64,
    /// Box height (m).
    pub height: f64,
    /// Path and speed profile.
    pub path: Path,
}

/// An equipped vehicle: a car box with a roof LiDAR, on a path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquippedVehicle {
    /// Source name (folder name on disk).
    pub name: String,
    /// Sensor model name (`vlp32c`, ...).
    pub sensor: String,
    /// Box length (m).
    pub length: f64,
    /// Box width (m).
    pub width: f64,
    /// Box height (m).
    pub height: f64,
    /// Sensor position in the vehicle frame (m; origin at the footprint centre on the ground).
    pub mount: [f64; 3],
    /// Path and speed profile (usually `stay_at_end`, so the vehicle exists throughout).
    pub path: Path,
}

/// A roadside LiDAR on a pole.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RoadsideUnit {
    /// Source name.
    pub name: String,
    /// Sensor model name (`vls128`, ...).
    pub sensor: String,
    /// Position of the sensor: x, y (ENU m) and height above ground (m).
    pub position: [f64; 3],
    /// Heading of the sensor's x axis (rad).
    pub heading: f64,
    /// Radius of the carrying pole (m); the pole ends just below the sensor.
    pub pole_radius: f64,
}

impl Scenario {
    /// Parses a scenario from TOML and checks it.
    ///
    /// # Errors
    ///
    /// [`SimError::Toml`] if the text does not parse as a scenario,
    /// [`SimError::Invalid`] if it fails [`Scenario::validate`].
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_sim::Scenario;
    /// let s = Scenario::default();
    /// let back = Scenario::from_toml_str(&s.to_toml_string()).unwrap();
    /// assert_eq!(back, s);
    /// assert!(Scenario::from_toml_str("seed = \"x\"").is_err());
    /// ```
    pub fn from_toml_str(text: &str) -> Result<Scenario, SimError> {
        let s: Scenario = toml::from_str(text)?;
        s.validate()?;
        Ok(s)
    }

    /// The scenario as TOML.
    #[allow(
        clippy::missing_panics_doc,
        reason = "every field of a `Scenario` serialises to TOML"
    )]
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a Scenario always serialises")
    }

    /// Number of frames: `round(duration_s · rate_hz)`.
    pub fn frame_count(&self) -> usize {
        (self.duration_s * self.rate_hz).round().max(0.0) as usize
    }

    /// Checks every field; the error names the offending item.
    ///
    /// # Errors
    ///
    /// [`SimError::Invalid`] naming the offending item (a bad number, overlapping
    /// road users, vehicles or structures, an unknown sensor, ...).
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::Invalid(m));
        let pos = |v: f64| v > 0.0 && v.is_finite();
        if !pos(self.rate_hz) || !pos(self.duration_s) {
            return bad("rate_hz and duration_s must be > 0".into());
        }
        if self.keyframe_every == 0 {
            return bad("keyframe_every must be >= 1".into());
        }
        if !self.ground.slope_x.is_finite()
            || !self.ground.slope_y.is_finite()
            || self.ground.slope_x.hypot(self.ground.slope_y) > 0.3
        {
            return bad("ground slope must be finite and at most 0.3".into());
        }
        let n = &self.noise;
        for (name, v) in [
            ("range_sigma_m", n.range_sigma_m),
            ("pose_sigma_xy_m", n.pose_sigma_xy_m),
            ("pose_sigma_z_m", n.pose_sigma_z_m),
            ("pose_sigma_yaw_rad", n.pose_sigma_yaw_rad),
            ("pose_sigma_tilt_rad", n.pose_sigma_tilt_rad),
            ("roadside_calibration_scale", n.roadside_calibration_scale),
        ] {
            if !(v >= 0.0 && v.is_finite()) {
                return bad(format!("noise.{name} = {v} must be >= 0"));
            }
        }
        if !(0.0..1.0).contains(&n.dropout) {
            return bad(format!("noise.dropout = {} must be in [0, 1)", n.dropout));
        }
        if self
            .sensing
            .azimuth_steps
            .is_some_and(|a| !(8..=100_000).contains(&a))
        {
            return bad("sensing.azimuth_steps must be in 8..=100000".into());
        }
        if self.sensing.max_range_m.is_some_and(|r| !pos(r))
            || !(self.sensing.min_range_m >= 0.0 && self.sensing.min_range_m.is_finite())
        {
            return bad("sensing ranges must be > 0".into());
        }
        // Every position and angle finite, naming the object (a NaN centre
        // would make the object vanish from the scene without a word).
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        let mut placed: Vec<(String, Vec<f64>)> = Vec::new();
        for (i, b) in self.buildings.iter().enumerate() {
            placed.push((
                format!("buildings[{i}]: center and heading"),
                vec![b.center[0], b.center[1], b.heading],
            ));
        }
        for (i, t) in self.trees.iter().enumerate() {
            let v = [t.position, t.canopy_offset].concat();
            placed.push((format!("trees[{i}]: position and canopy_offset"), v));
        }
        for (i, p) in self.poles.iter().enumerate() {
            placed.push((format!("poles[{i}]: position"), p.position.to_vec()));
        }
        for (i, f) in self.fences.iter().enumerate() {
            placed.push((format!("fences[{i}]: from and to"), [f.from, f.to].concat()));
        }
        for (i, c) in self.parked_cars.iter().enumerate() {
            let mut v = vec![c.center[0], c.center[1], c.heading];
            v.extend(c.present_from.iter().chain(&c.present_to));
            placed.push((
                format!("parked_cars[{i}]: center, heading and presence times"),
                v,
            ));
        }
        for (i, v) in self.vehicles.iter().enumerate() {
            placed.push((
                format!("vehicles[{i}] ({}): mount", v.name),
                v.mount.to_vec(),
            ));
        }
        for (i, r) in self.roadside.iter().enumerate() {
            let mut v = r.position.to_vec();
            v.push(r.heading);
            placed.push((
                format!("roadside[{i}] ({}): position and heading", r.name),
                v,
            ));
        }
        placed.push(("roi".into(), self.roi.iter().flatten().copied().collect()));
        if let Some((what, _)) = placed.iter().find(|(_, v)| !finite(v)) {
            return bad(format!("{what} must be finite numbers"));
        }
        if self.roi.len() < 3 {
            return bad("roi needs at least three vertices".into());
        }
        for (i, a) in self.areas.iter().enumerate() {
            if a.polygon.len() < 3 || a.polygon.iter().flatten().any(|v| !v.is_finite()) {
                return bad(format!("areas[{i}]: at least three finite vertices"));
            }
        }
        for (i, b) in self.buildings.iter().enumerate() {
            if !(pos(b.length) && pos(b.width) && pos(b.height)) {
                return bad(format!("buildings[{i}]: length, width, height must be > 0"));
            }
        }
        for (i, t) in self.trees.iter().enumerate() {
            if !(pos(t.trunk_radius) && pos(t.canopy_radius) && pos(t.canopy_height)) {
                return bad(format!("trees[{i}]: radii and canopy_height must be > 0"));
            }
        }
        for (i, p) in self.poles.iter().enumerate() {
            if !(pos(p.radius) && pos(p.height)) {
                return bad(format!("poles[{i}]: radius and height must be > 0"));
            }
        }
        for (i, f) in self.fences.iter().enumerate() {
            let len = (f.to[0] - f.from[0]).hypot(f.to[1] - f.from[1]);
            if !(pos(f.height) && pos(f.thickness) && pos(len)) {
                return bad(format!(
                    "fences[{i}]: height, thickness, length must be > 0"
                ));
            }
        }
        for (i, c) in self.parked_cars.iter().enumerate() {
            if !(pos(c.length) && pos(c.width) && pos(c.height)) {
                return bad(format!("parked_cars[{i}]: dimensions must be > 0"));
            }
        }
        for (i, u) in self.road_users.iter().enumerate() {
            if !(pos(u.length) && pos(u.width) && pos(u.height)) {
                return bad(format!("road_users[{i}]: dimensions must be > 0"));
            }
            u.path
                .plan()
                .map_err(|e| SimError::Invalid(format!("road_users[{i}].path: {e}")))?;
        }
        let mut names = std::collections::BTreeSet::new();
        for (i, v) in self.vehicles.iter().enumerate() {
            if !(pos(v.length) && pos(v.width) && pos(v.height)) {
                return bad(format!("vehicles[{i}]: dimensions must be > 0"));
            }
            if v.mount[2] <= v.height {
                return bad(format!(
                    "vehicles[{i}]: the sensor (mount z {}) must be above the roof ({})",
                    v.mount[2], v.height
                ));
            }
            v.path
                .plan()
                .map_err(|e| SimError::Invalid(format!("vehicles[{i}].path: {e}")))?;
            if cogrid_lidar::formats::recording::parse_sensor_model(&v.sensor).is_none() {
                return bad(format!("vehicles[{i}]: unknown sensor {:?}", v.sensor));
            }
            names.insert(v.name.clone());
        }
        for (i, r) in self.roadside.iter().enumerate() {
            if cogrid_lidar::formats::recording::parse_sensor_model(&r.sensor).is_none() {
                return bad(format!("roadside[{i}]: unknown sensor {:?}", r.sensor));
            }
            if !(pos(r.position[2]) && pos(r.pole_radius)) {
                return bad(format!("roadside[{i}]: height and pole_radius must be > 0"));
            }
            names.insert(r.name.clone());
        }
        let all = self.vehicles.len() + self.roadside.len();
        if names.len() != all {
            return bad("source names must be unique".into());
        }
        for name in &names {
            if name.is_empty()
                || name == "truth"
                || !name
                    .chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
            {
                return bad(format!(
                    "source name {name:?}: use letters, digits, '_' or '-' (not \"truth\")"
                ));
            }
        }
        if all == 0 {
            return bad("a scenario needs at least one sensor".into());
        }
        if self.road_users.len() + self.vehicles.len() + self.parked_cars.len() > 60_000 {
            return bad("too many road users for 16-bit instance ids".into());
        }
        if let Some(o) = crate::overlap::first_overlap(self) {
            return bad(format!(
                "{} and {} overlap by {:.2} m at t = {:.2} s (road users, equipped vehicles, \
                 parked cars and structures must not share ground)",
                o.a, o.b, o.depth_m, o.time
            ));
        }
        Ok(())
    }
}
