//! Temporal filtering over a whole sequence (off, forward, forward + backward):
//! now in `filter/sequence.rs`; this path is kept for existing callers.

pub use crate::filter::sequence::{filter_sequence, filter_sequence_spilled, SPILLED_BLOCK_MAX};
