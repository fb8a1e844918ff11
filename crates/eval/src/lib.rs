//! Object extraction and evaluation for evidential grids (the paper's section 6.4).
//!
//! - [`Dbscan`] clusters grid cells on the lattice; [`objects_of`] /
//!   [`extract_objects`] turn clusters into [`Object`]s (centre, cell count, extent).
//! - [`truth`] reads bird's-eye ground-truth boxes (CSV or JSON);
//!   [`interpolate`] brings key-frame boxes to every frame; [`Roi`] keeps what
//!   lies inside a region of interest.
//! - [`assign()`] is the gated Hungarian assignment; [`DetectionAccumulator`] /
//!   [`evaluate_detections`] sum TP/FP/FN over frames into precision, recall
//!   and F1; [`Protocol`] is the paper's protocol (ROI, gate, per-frame table).
//! - Where ids exist: [`clear_mot()`] (py-motmetrics conventions),
//!   [`identity()`] (IDF1) and [`hota()`] (TrackEval's HOTA).
//! - [`cells`] scores grids cell by cell against a truth raster.
//! - [`formats`] reads and writes KITTI tracking labels and MOTChallenge-style CSV.
//! - [`Visibility`] records the returns on truth objects, for the observable-truth protocol.
//!
//! Units: metres, ENU, right-handed; headings in radians from +x.
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod assign;
pub mod cells;
mod clear_mot;
mod dbscan;
mod detection_metrics;
mod error;
pub mod formats;
mod hota;
mod identity;
pub mod interpolate;
mod json_box;
mod objects;
mod protocol;
mod roi;
mod tracking;
pub mod truth;
mod visibility;

pub use assign::{assign, assign_costs, distance, Assignment, Gate, Match};
pub use clear_mot::{clear_mot, ClearMot};
pub use dbscan::{CellLabel, Clustering, Dbscan, EPS_RELATIVE_TOLERANCE, MAX_RADIUS_CELLS};
pub use detection_metrics::{
    evaluate_detections, Counts, DetectionAccumulator, DetectionReport, FrameRow, Scores,
};
pub use error::EvalError;
pub use hota::{alphas, hota, Hota, HotaAlpha, ALPHA_COUNT};
pub use identity::{identity, Identity};
pub use objects::{
    extract_objects, is_dynamic, is_mostly_dynamic, is_mostly_static, is_static, objects_of, Object,
};
pub use protocol::Protocol;
pub use roi::{Roi, RoiMode, BOUNDARY_TOLERANCE};
pub use tracking::{Tracked, TrackingFrame};
pub use visibility::Visibility;

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
