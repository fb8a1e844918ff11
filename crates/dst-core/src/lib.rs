//! Typed Dempster–Shafer mass functions for evidential occupancy grids.
//!
//! The frame of discernment is Θ = {F, I, S, D}: free, immovable, static
//! object, dynamic object.
//!
//! - [`FocalSet`] names its 16 subsets (bit flags over one byte);
//! - [`Mass`] is a dense mass function (16 × f32, one cache line) for grids,
//!   [`SparseMass`] its sparse form for building and inspecting;
//! - [`MapSet`]/[`MapMass`] live on the map frame Θ_M = {P, I, S}, a distinct
//!   type, refined to Θ and coarsened back by explicit operations;
//! - [`rules`] combine masses (conjunctive, Dempster, disjunctive, Yager,
//!   Dubois–Prade, map priority), with fast dense kernels and byte kernels for
//!   binary masses ([`rules::categorical`]);
//! - [`transforms`] and [`mobius`] give belief, plausibility, commonality and
//!   implicability; [`pignistic()`], [`discount()`], [`condition()`] and
//!   [`decision`] the rest;
//! - with the feature `proptest`, `strategies` gives proptest strategies and
//!   `Arbitrary` impls for these types (and the tolerance of each law), and
//!   `testing` the checks the crates' test suites share.
//!
//! Occupancy seen on passable space is a dynamic object, O ∩ P = D:
//!
//! ```
//! use cogrid_dst_core::{rules, FocalSet, MapMass, MapSet, Mass};
//!
//! // Observation: something occupies the cell (80 % sure).
//! let obs = Mass::simple_support(FocalSet::O, 0.8).unwrap();
//! // Background map: the cell is passable over the whole drive.
//! let map = MapMass::categorical(MapSet::P);
//!
//! let fused = rules::conjunctive(&map.refine(), &obs);
//! assert_eq!(FocalSet::O & FocalSet::P, FocalSet::D);
//! assert!((fused.get(FocalSet::D) - 0.8).abs() < 1e-6);
//! assert!((fused.get(FocalSet::P) - 0.2).abs() < 1e-6);
//! assert!(fused.conflict().abs() < 1e-6);
//!
//! // Binary masses, one byte per cell: the same fusion is a bitwise AND.
//! let mut out = [FocalSet::EMPTY; 2];
//! rules::categorical::conjunctive_slice(&[FocalSet::O, FocalSet::F], &[FocalSet::P; 2], &mut out).unwrap();
//! assert_eq!(out, [FocalSet::D, FocalSet::F]);
//! ```
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]

mod conditioning;
pub mod decision;
pub mod discount;
mod error;
mod focal;
mod map_frame;
mod mass;
pub mod mobius;
mod pignistic;
pub mod rules;
mod sparse;
#[cfg(feature = "proptest")]
pub mod strategies;
#[cfg(feature = "proptest")]
pub mod testing;
pub mod transforms;

pub use conditioning::{condition, condition_unnormalised};
pub use discount::discount;
pub use error::MassError;
pub use focal::FocalSet;
pub use map_frame::{MapMass, MapSet};
pub use mass::{Mass, MASS_TOLERANCE};
pub use pignistic::{pignistic, pignistic_unnormalised, Pignistic};
pub use sparse::{SparseMass, SPARSE_INLINE};

/// The README's example, compiled and run as a doc test.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
