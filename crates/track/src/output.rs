//! What the object level gives: one row per track and frame (the pseudo
//! ground truth of `tracks.csv`), with the object's class hint and the
//! evidence behind it.

use serde::{Deserialize, Serialize};

use crate::config::SizePriors;
use crate::OrientedBox;

/// A coarse class from size and speed (a hint, not a detector's label).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObjectClass {
    /// Cars, vans, trucks (see [`ObjectClass::of`]).
    Vehicle,
    /// Bicycles and motorcycles.
    TwoWheeler,
    /// People (alone, or side by side before they are told apart).
    Pedestrian,
}

impl ObjectClass {
    /// The class of an object `length` long along its heading and `width`
    /// wide across it (m), whose top speed is `speed` (m/s):
    ///
    /// - longer than 2.8 m: a vehicle;
    /// - 1.6–2.3 m wide (a vehicle's rear or front), or 1.3–1.6 m wide and
    ///   faster than walking (2.5 m/s): a vehicle seen from behind or ahead;
    /// - wider than 2.3 m: a vehicle when at least 1 m long, else people side by side;
    /// - longer than 1.2 m or faster than 3 m/s: a two-wheeler;
    /// - else a pedestrian.
    pub fn of(length: f64, width: f64, speed: f64) -> ObjectClass {
        let (l, w) = (length, width);
        let rear = (1.6..=2.3).contains(&w) || ((1.3..1.6).contains(&w) && speed > 2.5);
        if l >= 2.8 || rear || (w > 2.3 && l >= 1.0) {
            ObjectClass::Vehicle
        } else if w > 2.3 {
            ObjectClass::Pedestrian
        } else if l >= 1.2 || speed > 3.0 {
            ObjectClass::TwoWheeler
        } else {
            ObjectClass::Pedestrian
        }
    }

    /// Its name in files: `vehicle`, `two_wheeler`, `pedestrian`.
    pub fn name(self) -> &'static str {
        match self {
            ObjectClass::Vehicle => "vehicle",
            ObjectClass::TwoWheeler => "two_wheeler",
            ObjectClass::Pedestrian => "pedestrian",
        }
    }

    /// The class of a name written by [`ObjectClass::name`].
    pub fn parse(name: &str) -> Option<ObjectClass> {
        [
            ObjectClass::Vehicle,
            ObjectClass::TwoWheeler,
            ObjectClass::Pedestrian,
        ]
        .into_iter()
        .find(|c| c.name() == name.trim())
    }

    /// Its size prior `[length, width]` (m).
    pub fn prior(self, p: &SizePriors) -> [f64; 2] {
        match self {
            ObjectClass::Vehicle => p.vehicle,
            ObjectClass::TwoWheeler => p.two_wheeler,
            ObjectClass::Pedestrian => p.pedestrian,
        }
    }
}

/// One track at one frame: the pseudo ground truth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrackRow {
    /// Frame index.
    pub frame: usize,
    /// Frame time (s).
    pub time: f64,
    /// Track id: unique in the sequence, never reused.
    pub id: u64,
    /// Class hint.
    pub class: ObjectClass,
    /// The box (ENU m; heading of the length axis, along the motion when moving).
    pub obox: OrientedBox,
    /// Velocity (m/s, ENU).
    pub velocity: [f64; 2],
    /// Dynamic cells measured at this frame (0 when interpolated).
    pub cells: usize,
    /// Bit mask of the sources that saw it at this frame.
    pub sources: u32,
    /// Occupied observations of its cells, summed over sources.
    pub hits: u32,
    /// Bridged by the smoother through a gap in the measurements (occlusion).
    pub interpolated: bool,
    /// An equipped vehicle: the box comes from its own pose and body.
    pub known: bool,
}

/// Every track of a sequence, with what the smoother did.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Tracks {
    /// Rows sorted by frame, then id.
    pub rows: Vec<TrackRow>,
    /// Tracks kept.
    pub tracks: usize,
    /// Tracks dropped (too short or too weakly supported).
    pub dropped: usize,
    /// Frames bridged by the smoother (rows marked `interpolated`).
    pub bridged_frames: usize,
}

impl Tracks {
    /// The rows of frame `frame` (sorted by id).
    pub fn at(&self, frame: usize) -> &[TrackRow] {
        let lo = self.rows.partition_point(|r| r.frame < frame);
        let hi = self.rows.partition_point(|r| r.frame <= frame);
        &self.rows[lo..hi]
    }
}
