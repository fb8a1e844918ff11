//! Simulated collaborative LiDAR scenarios with exact ground truth.
//!
//! A [`Scenario`] (serde, TOML) describes a town block — roads and sidewalks
//! (the truth of passable space), buildings, trees, poles, fences, parked cars
//! — road users on trajectories, equipped vehicles with roof LiDARs and
//! roadside LiDARs. [`Scenario::default`] resembles the paper's dataset: three
//! vehicles with VLP-32C, a roadside VLS-128 at an intersection, 10 Hz for 50 s,
//! ten other road users, occlusions by buildings and vehicles.
//!
//! A [`Simulator`] streams frames on demand ([`Simulator::simulate_frame`]):
//! one ray per beam and azimuth step, range noise, dropouts, SemanticKITTI
//! labels and instance ids per point, noisy GNSS/INS poses next to the true
//! ones, and the frame's truth (road-user boxes, and per object and source the
//! number of returns it got). [`write_recording`] writes the
//! on-disk layout real data uses (see the crate README), read back by
//! `cogrid_lidar::formats::recording::Recording`.
//!
//! The same seed gives the same bytes, whatever the number of threads.
//!
//! ```
//! use cogrid_sim::{Scenario, Simulator};
//! let mut sc = Scenario::default();
//! sc.duration_s = 0.1;
//! sc.sensing.azimuth_steps = Some(120);
//! let sim = Simulator::new(&sc).unwrap();
//! let frame = sim.simulate_frame(0);
//! for scan in &frame.scans {
//!     let info = &sim.sources()[scan.source.0 as usize];
//!     println!("{}: {} points", info.name, scan.cloud.len());
//! }
//! ```
//!
//! Frames and units: ENU metres (x east, y north, z up, right-handed), headings
//! in radians from +x, times in seconds; scans are in their sensor frame and
//! poses map sensor → ENU.
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod caster;
mod default_scenario;
mod error;
mod ground;
pub mod overlap;
pub mod polygon;
pub mod reference;
mod scan;
mod scan_buffer;
mod scenario;
mod seed;
pub mod shapes;
mod simulator;
mod trajectory;
mod truth;
mod world;
mod write;

pub use error::SimError;
pub use ground::{ROAD, SIDEWALK, TERRAIN};
pub use scenario::{
    Area, AreaKind, Backend, Building, EquippedVehicle, Fence, Ground, Noise, ParkedCar, Pole,
    RoadUser, RoadsideUnit, Scenario, Sensing, Tree, UserClass,
};
pub use simulator::{default_max_range, SimFrame, SimScan, Simulator, SourceId};
pub use trajectory::{Path, Plan, Stop, UserState, MOVING_SPEED};
pub use truth::{code, FrameTruth, ObjectReturns, StaticObject, TruthBox};
pub use write::{
    read_boxes_csv, read_returns_csv, read_roi_json, read_static_objects_csv, write_recording,
    write_truth, ReturnsRow, WriteSummary, BOXES_HEADER, RETURNS_HEADER, STATIC_HEADER,
};

pub use cogrid_lidar::formats::recording::{SourceInfo, SourceKind, VehicleBody};

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
