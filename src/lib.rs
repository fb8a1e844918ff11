//! cogrid: collaborative evidential grid mapping.
//!
//! Turns recorded drives — several vehicles with rotating LiDARs and GNSS/INS
//! poses, plus roadside LiDARs — into pseudo ground truth: a background map
//! over Θ_M = {P, I, S}, one final grid per time step over Θ = {F, I, S, D},
//! and objects scored against truth (Huet et al., 2023).
//!
//! The crates are re-exported ([`dst`], [`grid`], [`lidar`], [`bgmap`],
//! [`eval`], [`track`], [`sim`]) and wired together by [`Pipeline`]; the
//! object level ([`track`]) turns the final grids into tracked, box-shaped,
//! smoothed objects (`tracks.csv`, [`Report::tracks`]):
//!
//! ```no_run
//! use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};
//! let mut scenario = cogrid::sim::Scenario::default();
//! scenario.duration_s = 5.0;
//! let sim = cogrid::sim::Simulator::new(&scenario).unwrap();
//! let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
//! let report = Pipeline::new(PipelineConfig::default()).unwrap()
//!     .run(&SimFrames::new(&sim), Some(&truth), "out".as_ref()).unwrap();
//! println!("{}", report.table());
//! ```
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub use cogrid_bgmap as bgmap;
pub use cogrid_dst_core as dst;
pub use cogrid_eval as eval;
pub use cogrid_grid as grid;
pub use cogrid_lidar as lidar;
pub use cogrid_sim as sim;
pub use cogrid_track as track;

pub mod cli;
mod config;
pub mod convert;
mod error;
pub mod frame_marks;
mod masks;
mod memory;
mod observe_pass;
mod outputs;
mod overlay;
mod pipeline;
mod report;
mod scoring;
mod source;
mod spill;
mod track_scoring;
mod tracker;
mod truth;

/// Moved to [`cogrid_bgmap::uncertain_borders`] (a background-map post-process); kept here for existing callers.
pub use cogrid_bgmap::uncertain_borders;
/// Moved to [`cogrid_dst_core::rules::HitPriority`] (a combination rule); kept here for existing callers.
pub use cogrid_dst_core::rules::HitPriority;
pub use config::{EvalConfig, OutputConfig, PipelineConfig};
pub use error::PipelineError;
pub use masks::{FrameMask, FrameMasks, MaskCode, MaskSidecar, MaskWriter};
pub use memory::peak_rss_bytes;
pub use observe_pass::{sensor_config, FrameObservation, SkippedFrame};
pub use pipeline::Pipeline;
pub use report::{
    BoxScores, BoxStats, CellSummary, FilterScores, MapCounts, ObservableScores, PassTimes, Report,
    TrackScores, TrackingScores, PAPER_SCORES,
};
pub use source::{FrameScan, FrameSource, MemoryFrames, RecordingFrames, SimFrames};
pub use tracker::{ObjectTracker, TrackedObject};
pub use truth::{RasterFn, StaticTruth, Truth, TruthBoxes};

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
