//! Frames: scans of all sources grouped by timestamp onto a clock of ticks.
//!
//! Ticks are `start + k·period` (`k ∈ ℤ`; `start` defaults to the earliest
//! finite scan time). Each scan goes to its **nearest** tick if it lies within
//! `tolerance` of it (a time exactly half-way between two ticks rounds away
//! from `start`, i.e. to the later tick after `start`). A scan is never dropped
//! silently: one farther than `tolerance` from every tick, one with a
//! non-finite time, or a second scan of a source already present at that tick
//! (the one nearer the tick is kept; on a tie the earlier in the input) is
//! listed in [`Framing::unassigned`] with its reason.

use serde::{Deserialize, Serialize};

use crate::observe::{ObserveError, SourceId};

/// The frame clock.
///
/// ```
/// use cogrid_lidar::observe::{group_frames, FrameClock, ScanStamp, SourceId};
/// let s = |id, t| ScanStamp { source: SourceId(id), time: t };
/// let stamps = [s(0, 10.00), s(1, 10.02), s(0, 10.10), s(1, 10.16), s(1, 10.21)];
/// let clock = FrameClock { period: 0.1, tolerance: 0.03, start: None };
/// let f = group_frames(&stamps, &clock).unwrap();
/// assert_eq!(f.frames.len(), 3);
/// assert_eq!(f.frames[0].members, vec![0, 1]);
/// assert_eq!(f.frames[1].members, vec![2]);      // 10.16 is 0.04 s off: unassigned
/// assert_eq!(f.frames[2].members, vec![4]);
/// assert_eq!(f.unassigned.len(), 1);
/// assert_eq!(f.unassigned[0].index, 3);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FrameClock {
    /// Time between ticks (s). Default 0.1 (10 Hz).
    pub period: f64,
    /// Largest |scan time − tick| for a scan to join the tick (s). Default 0.05.
    pub tolerance: f64,
    /// Time of tick 0 (s); `None` (default) = the earliest finite scan time.
    pub start: Option<f64>,
}

impl Default for FrameClock {
    fn default() -> Self {
        FrameClock {
            period: 0.1,
            tolerance: 0.05,
            start: None,
        }
    }
}

/// One scan to place: its source and timestamp (s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ScanStamp {
    /// The source.
    pub source: SourceId,
    /// The scan's timestamp (s).
    pub time: f64,
}

/// The scans of one tick, at most one per source.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Tick index `k`.
    pub tick: i64,
    /// Tick time `start + k·period` (s).
    pub time: f64,
    /// Indices into the input stamps, ordered by source id.
    pub members: Vec<usize>,
}

/// Why a scan is in no frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum UnassignedReason {
    /// The timestamp is NaN or infinite.
    NonFiniteTime,
    /// Farther than the tolerance from its nearest tick.
    OutsideTolerance {
        /// The nearest tick.
        nearest_tick: i64,
        /// Scan time − that tick's time (s).
        offset: f64,
    },
    /// The source already has a scan nearer this tick.
    DuplicateSource {
        /// The tick.
        tick: i64,
        /// Index of the scan kept at that tick.
        kept: usize,
    },
}

/// A scan left out of every frame, and why.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unassigned {
    /// Index into the input stamps.
    pub index: usize,
    /// Why.
    pub reason: UnassignedReason,
}

/// The result of [`group_frames`]: non-empty frames in tick order, and every
/// scan not in a frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Framing {
    /// Frames with at least one scan, by increasing tick (gaps show as missing ticks).
    pub frames: Vec<Frame>,
    /// Scans in no frame, by input index.
    pub unassigned: Vec<Unassigned>,
}

/// Groups scans into frames on `clock` (rules in the module doc).
///
/// # Errors
///
/// [`ObserveError::BadConfig`] on a bad clock only: a period not finite and > 0,
/// a tolerance not finite and ≥ 0, a non-finite start.
pub fn group_frames(stamps: &[ScanStamp], clock: &FrameClock) -> Result<Framing, ObserveError> {
    if !(clock.period.is_finite() && clock.period > 0.0) {
        return Err(ObserveError::BadConfig(format!(
            "frame period {} s must be finite and > 0",
            clock.period
        )));
    }
    if !(clock.tolerance.is_finite() && clock.tolerance >= 0.0) {
        return Err(ObserveError::BadConfig(format!(
            "frame tolerance {} s must be finite and ≥ 0",
            clock.tolerance
        )));
    }
    if let Some(s) = clock.start {
        if !s.is_finite() {
            return Err(ObserveError::BadConfig(format!(
                "frame start {s} s must be finite"
            )));
        }
    }
    let start = clock.start.unwrap_or_else(|| {
        stamps
            .iter()
            .map(|s| s.time)
            .filter(|t| t.is_finite())
            .fold(f64::INFINITY, f64::min)
    });
    let mut out = Framing::default();
    // (tick, source, |offset|, index) of candidates.
    let mut cand: Vec<(i64, SourceId, f64, usize)> = Vec::with_capacity(stamps.len());
    for (i, s) in stamps.iter().enumerate() {
        if !s.time.is_finite() {
            out.unassigned.push(Unassigned {
                index: i,
                reason: UnassignedReason::NonFiniteTime,
            });
            continue;
        }
        let k = ((s.time - start) / clock.period).round();
        if k.abs() > 1e15 {
            out.unassigned.push(Unassigned {
                index: i,
                reason: UnassignedReason::OutsideTolerance {
                    nearest_tick: if k > 0.0 { i64::MAX } else { i64::MIN },
                    offset: f64::INFINITY,
                },
            });
            continue;
        }
        let k = k as i64;
        let offset = s.time - (start + k as f64 * clock.period);
        if offset.abs() > clock.tolerance + 1e-12 {
            out.unassigned.push(Unassigned {
                index: i,
                reason: UnassignedReason::OutsideTolerance {
                    nearest_tick: k,
                    offset,
                },
            });
            continue;
        }
        cand.push((k, s.source, offset.abs(), i));
    }
    cand.sort_by(|a, b| {
        (a.0, a.1)
            .cmp(&(b.0, b.1))
            .then(a.2.total_cmp(&b.2))
            .then(a.3.cmp(&b.3))
    });
    let mut j = 0;
    while j < cand.len() {
        let tick = cand[j].0;
        let mut frame = Frame {
            tick,
            time: start + tick as f64 * clock.period,
            members: Vec::new(),
        };
        while j < cand.len() && cand[j].0 == tick {
            let (src, kept) = (cand[j].1, cand[j].3);
            frame.members.push(kept);
            j += 1;
            while j < cand.len() && cand[j].0 == tick && cand[j].1 == src {
                out.unassigned.push(Unassigned {
                    index: cand[j].3,
                    reason: UnassignedReason::DuplicateSource { tick, kept },
                });
                j += 1;
            }
        }
        out.frames.push(frame);
    }
    out.unassigned.sort_by_key(|u| u.index);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn st(id: u32, t: f64) -> ScanStamp {
        ScanStamp {
            source: SourceId(id),
            time: t,
        }
    }

    #[test]
    fn duplicates_and_nan_are_reported() {
        let stamps = [st(0, 0.0), st(0, 0.01), st(1, f64::NAN), st(1, 0.099)];
        let f = group_frames(&stamps, &FrameClock::default()).unwrap();
        assert_eq!(f.frames.len(), 2);
        assert_eq!(f.frames[0].members, vec![0]);
        assert_eq!(f.frames[1].members, vec![3]);
        assert_eq!(
            f.unassigned,
            vec![
                Unassigned {
                    index: 1,
                    reason: UnassignedReason::DuplicateSource { tick: 0, kept: 0 }
                },
                Unassigned {
                    index: 2,
                    reason: UnassignedReason::NonFiniteTime
                },
            ]
        );
    }

    #[test]
    fn bad_clock_is_an_error() {
        let bad = FrameClock {
            period: 0.0,
            ..FrameClock::default()
        };
        assert!(group_frames(&[], &bad).is_err());
        let bad = FrameClock {
            tolerance: -1.0,
            ..FrameClock::default()
        };
        assert!(group_frames(&[], &bad).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        /// Every scan is either in exactly one frame or listed as unassigned.
        #[test]
        fn every_scan_accounted_for(
            times in proptest::collection::vec((0u32..4, 0.0f64..5.0), 0..60),
            tol in 0.0f64..0.06,
        ) {
            let stamps: Vec<_> = times.iter().map(|&(s, t)| st(s, t)).collect();
            let clock = FrameClock { period: 0.1, tolerance: tol, start: Some(0.0) };
            let f = group_frames(&stamps, &clock).unwrap();
            let mut seen = vec![0u32; stamps.len()];
            for fr in &f.frames {
                let mut srcs: Vec<_> = fr.members.iter().map(|&i| stamps[i].source).collect();
                let n = srcs.len();
                srcs.dedup();
                prop_assert_eq!(srcs.len(), n, "one scan per source per frame");
                for &i in &fr.members {
                    seen[i] += 1;
                    prop_assert!((stamps[i].time - fr.time).abs() <= tol + 1e-9);
                }
            }
            for u in &f.unassigned { seen[u.index] += 1; }
            prop_assert!(seen.iter().all(|&c| c == 1));
        }
    }
}
