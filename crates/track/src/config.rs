//! The object level's parameters (the `[track]` table of the pipeline's
//! configuration), with documented defaults and a check of every value.

use serde::{Deserialize, Serialize};

use crate::error::param;
use crate::TrackError;

/// Which motion model the tracker and the smoother use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionKind {
    /// Constant velocity for every class.
    ConstantVelocity,
    /// Constant velocity for pedestrians and two-wheelers, constant turn rate
    /// (CTRV) for vehicles. Default.
    #[default]
    TurnForVehicles,
}

/// Size priors (m) by class: what a one-sided view cannot see is taken from here
/// until the track has seen more. Length along the heading, width across it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SizePriors {
    /// A typical car, `[length, width]`. Default `[4.4, 1.8]`.
    pub vehicle: [f64; 2],
    /// A bicycle or motorcycle with its rider. Default `[1.8, 0.6]`.
    pub two_wheeler: [f64; 2],
    /// A pedestrian. Default `[0.5, 0.5]`.
    pub pedestrian: [f64; 2],
    /// The longest single object (m): a cluster longer than this holds several
    /// objects. Default 7.5 (vans; buses and trucks need more).
    pub max_length: f64,
    /// The widest single object (m). Default 3.0.
    pub max_width: f64,
    /// The widest pedestrian (m): a group walking abreast wider than this is
    /// split into ⌈width / this⌉ people. Default 0.9.
    pub max_pedestrian_width: f64,
}

impl Default for SizePriors {
    fn default() -> Self {
        SizePriors {
            vehicle: [4.4, 1.8],
            two_wheeler: [1.8, 0.6],
            pedestrian: [0.5, 0.5],
            max_length: 7.5,
            max_width: 3.0,
            max_pedestrian_width: 0.9,
        }
    }
}

/// Parameters of measurement, tracking and smoothing.
///
/// ```
/// use cogrid_track::TrackConfig;
/// let c = TrackConfig::default();
/// c.validate().unwrap();
/// assert_eq!((c.birth_hits, c.birth_window), (3, 5));
/// let bad = TrackConfig { gate: -1.0, ..c };
/// assert!(bad.validate().is_err());
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackConfig {
    /// Run the object level (tracks, `tracks.csv`, the `tracks` scores). Default true.
    pub enabled: bool,
    /// Radius (m) joining dynamic cells into one candidate object. Default 1.0.
    pub cluster_eps: f64,
    /// Cells within `cluster_eps` for a core cell (itself included). Default 3.
    pub cluster_min_points: usize,
    /// Largest distance (m) between a track's predicted centre and a
    /// measurement's centre for them to be associated. Default 2.0.
    pub gate: f64,
    /// Cells within this distance (m) of a track's predicted box are claimed
    /// by it (prediction-guided splitting). Default 0.5.
    pub claim_margin: f64,
    /// Birth: a track is confirmed once measured in `birth_hits` of its first
    /// `birth_window` frames. Default 3 of 5.
    pub birth_hits: usize,
    /// See `birth_hits`. Default 5.
    pub birth_window: usize,
    /// Longest gap (s) a track survives unmeasured and the smoother bridges
    /// (frames marked `interpolated`); a track unmeasured for longer ends. Default 1.0.
    pub bridge_max_s: f64,
    /// Tracks measured in fewer frames than this are dropped. Default 5.
    pub min_track_frames: usize,
    /// Tracks whose measurements hold fewer cells than this on average are dropped. Default 3.
    pub min_mean_cells: f64,
    /// Process noise: white acceleration σ (m/s²). Default 2.0.
    pub accel_sigma: f64,
    /// Process noise of the turn rate (rad/s², constant-turn model). Default 1.0.
    pub yaw_accel_sigma: f64,
    /// Measurement noise σ (m) of a centre seen from all sides; unseen extents add to it. Default 0.15.
    pub measurement_sigma: f64,
    /// Motion model. Default `turn_for_vehicles`.
    pub motion: MotionKind,
    /// Above this speed (m/s) the heading follows the velocity. Default 0.7.
    pub moving_speed: f64,
    /// Split objects moving across their long axis into pedestrians abreast. Default true.
    pub split_groups: bool,
    /// The equipped vehicles are tracks from their own poses and bodies. Default true.
    pub known_vehicles: bool,
    /// A confirmed track moving faster than this (m/s) that no measurement
    /// updated may be continued by the occupied cells inside its predicted
    /// box that the grid left ambiguous ({S,D}, {I,D}, O: beside parked cars
    /// and walls) or too sparse to cluster (DBSCAN noise); never a birth.
    /// Negative: off. Default 0.5.
    pub weak_min_speed: f64,
    /// A static object of the background map whose centre the boxes of
    /// travelling tracks (≥ [`TRAFFIC_MIN_TRAVEL`](crate::TRAFFIC_MIN_TRAVEL)
    /// m from where they were first seen) covered on this many frames or more
    /// was traffic (a queue, cars passing one after another): it is not
    /// reported, and its S cells become {P, S}
    /// ([`occupied_by_traffic`](crate::occupied_by_traffic)). 0: off (the
    /// paper's map as it is). Default 5, the map's default `t_o`.
    pub traffic_min_frames: usize,
    /// Fragments of one object are joined: a cluster no track reached joins
    /// the cells a confirmed track claimed, or another such cluster, when
    /// together they fit in one box (the track's, or the vehicle prior grown
    /// by `claim_margin`) and the grid saw fewer than half of the cells in
    /// the gap between them free. A car seen by sparse beams comes as strips
    /// with unobserved roof between them; two objects apart show free ground
    /// between them where the sensor sees it. Default true.
    pub adopt_fragments: bool,
    /// Size priors by class.
    pub priors: SizePriors,
}

impl Default for TrackConfig {
    fn default() -> Self {
        TrackConfig {
            enabled: true,
            cluster_eps: 1.0,
            cluster_min_points: 3,
            gate: 2.0,
            claim_margin: 0.5,
            birth_hits: 3,
            birth_window: 5,
            bridge_max_s: 1.0,
            min_track_frames: 5,
            min_mean_cells: 3.0,
            accel_sigma: 2.0,
            yaw_accel_sigma: 1.0,
            measurement_sigma: 0.15,
            weak_min_speed: 0.5,
            traffic_min_frames: 5,
            adopt_fragments: true,
            motion: MotionKind::default(),
            moving_speed: 0.7,
            split_groups: true,
            known_vehicles: true,
            priors: SizePriors::default(),
        }
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), TrackError> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(param(name, format!("{v} (must be finite and > 0)")))
    }
}

fn non_negative(name: &'static str, v: f64) -> Result<(), TrackError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(param(name, format!("{v} (must be finite and ≥ 0)")))
    }
}

impl TrackConfig {
    /// Checks every value; the error names the first bad one.
    ///
    /// # Errors
    ///
    /// [`TrackError::InvalidParameter`] naming the first bad value.
    pub fn validate(&self) -> Result<(), TrackError> {
        positive("cluster_eps", self.cluster_eps)?;
        if self.cluster_min_points == 0 {
            return Err(param("cluster_min_points", "0 (must be ≥ 1)"));
        }
        positive("gate", self.gate)?;
        non_negative("claim_margin", self.claim_margin)?;
        if self.weak_min_speed.is_nan() {
            return Err(param(
                "weak_min_speed",
                "NaN (must be a number; negative turns it off)",
            ));
        }
        if self.birth_hits == 0 || self.birth_hits > self.birth_window {
            return Err(param(
                "birth_hits",
                format!(
                    "{} of {} frames (need 1 ≤ birth_hits ≤ birth_window)",
                    self.birth_hits, self.birth_window
                ),
            ));
        }
        non_negative("bridge_max_s", self.bridge_max_s)?;
        non_negative("min_mean_cells", self.min_mean_cells)?;
        positive("accel_sigma", self.accel_sigma)?;
        positive("yaw_accel_sigma", self.yaw_accel_sigma)?;
        positive("measurement_sigma", self.measurement_sigma)?;
        non_negative("moving_speed", self.moving_speed)?;
        let p = &self.priors;
        for (name, [l, w]) in [
            ("priors.vehicle", p.vehicle),
            ("priors.two_wheeler", p.two_wheeler),
            ("priors.pedestrian", p.pedestrian),
        ] {
            positive(name, l)?;
            positive(name, w)?;
        }
        positive("priors.max_length", p.max_length)?;
        positive("priors.max_width", p.max_width)?;
        positive("priors.max_pedestrian_width", p.max_pedestrian_width)?;
        Ok(())
    }
}
