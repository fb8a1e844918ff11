//! Motion evidence for one cell: how many times something that occupied it
//! left, in 2 bytes.
//!
//! The paper makes a cell passable (P) when its longest free run reaches t_f.
//! A fixed sensor watching a busy lane never gets t_f free frames in a row:
//! cars keep arriving. Yet every car that leaves shows that what occupied the
//! cell moves. [`Departures`] counts those events:
//!
//! - an occupied observation that is *movable or unclassified* (category
//!   [`Static`](Category::Static) or [`Occupied`](Category::Occupied)) **arms**
//!   the cell;
//! - once armed, a free run of `free_frames` passable observations in a row
//!   (the same run the paper's w_f counts) is one **departure**, and disarms
//!   the cell until the next occupancy.
//!
//! Immovable occupancy (category [`Immovable`](Category::Immovable): walls,
//! poles, what the segmentation calls building or vegetation) does not arm:
//! flicker at a wall's edge is not motion. A cell with at least
//! `min_departures` departures becomes P under
//! [`PassableRule::MotionEvidence`](crate::PassableRule::MotionEvidence).
//!
//! A departure needs free observations, so a cell never observed free is
//! never made passable by this count.
//!
//! The count saturates at [`Departures::MAX`] = 32 767; the top bit holds the
//! armed flag.
//!
//! [`OccupiedSpan`] keeps, per cell, when its longest occupied run began and
//! when it was last seen occupied (observation indices): what the swept-space
//! rule ([`crate::swept`]) reads to tell a car that drove through a region
//! never seen free from a car parked there.

use crate::Category;

/// Departures of one cell (see the module doc), and whether it is armed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub(crate) struct Departures(u16);

impl Departures {
    /// The saturation limit of the count.
    pub const MAX: u16 = 0x7fff;
    const ARMED: u16 = 0x8000;

    /// Counts one observation of category `c`; `free_run` is the cell's
    /// current passable run *after* this observation (its
    /// [`CellRuns::current`](crate::CellRuns::current) of
    /// [`RunKind::Passable`](crate::RunKind::Passable)).
    #[inline]
    pub fn push(&mut self, c: Category, free_run: u16, free_frames: u16) {
        match c {
            Category::Static | Category::Occupied => self.0 |= Self::ARMED,
            Category::Immovable => self.0 &= !Self::ARMED,
            Category::Passable if self.armed() && free_run >= free_frames => {
                self.0 = (self.0 & Self::MAX).saturating_add(1).min(Self::MAX);
            }
            _ => {}
        }
    }

    /// Ends the current arming (an unknown observation when unknowns break runs).
    #[inline]
    pub fn disarm(&mut self) {
        self.0 &= !Self::ARMED;
    }

    /// Departures counted so far.
    #[inline]
    pub fn count(&self) -> u16 {
        self.0 & Self::MAX
    }

    /// `true` while occupancy was seen and no departure has followed it yet.
    #[inline]
    pub fn armed(&self) -> bool {
        self.0 & Self::ARMED != 0
    }
}

/// When the longest occupied run of a cell began and last extended
/// (observation indices, inclusive), and the same for the current one.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub(crate) struct OccupiedSpan {
    current: (u32, u32),
    current_len: u32,
    longest: (u32, u32),
    longest_len: u32,
}

impl OccupiedSpan {
    /// Counts observation number `t` (0-based, increasing) of category `c`;
    /// unknowns extend nothing and break nothing (the runs' default), call
    /// [`OccupiedSpan::end_run`] when unknowns break runs.
    #[inline]
    pub fn push(&mut self, c: Category, t: u32) {
        match c {
            Category::Immovable | Category::Static | Category::Occupied => {
                if self.current_len == 0 {
                    self.current = (t, t);
                }
                self.current.1 = t;
                self.current_len += 1;
                if self.current_len > self.longest_len {
                    self.longest = self.current;
                    self.longest_len = self.current_len;
                }
            }
            Category::Passable => self.end_run(),
            Category::Unknown => {}
        }
    }

    /// Ends the current occupied run.
    #[inline]
    pub fn end_run(&mut self) {
        self.current_len = 0;
    }

    /// (first, last) observation index of the longest occupied run, if any.
    pub fn longest(&self) -> Option<(u32, u32)> {
        (self.longest_len > 0).then_some(self.longest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(seq: &[Category], free_frames: u16) -> Departures {
        let (mut d, mut free) = (Departures::default(), 0u16);
        for &c in seq {
            match c {
                Category::Passable => free += 1,
                Category::Unknown => {}
                _ => free = 0,
            }
            d.push(c, free, free_frames);
        }
        d
    }

    #[test]
    fn a_wall_edge_never_departs() {
        use Category::*;
        let seq = [
            Immovable, Passable, Passable, Passable, Immovable, Passable, Passable, Passable,
        ];
        assert_eq!(run(&seq, 2).count(), 0);
    }

    #[test]
    fn each_car_that_leaves_counts_once() {
        use Category::*;
        let mut seq = Vec::new();
        for _ in 0..3 {
            seq.extend([Static; 4]);
            seq.extend([Passable; 10]);
        }
        assert_eq!(run(&seq, 3).count(), 3);
        // Short gaps between cars of one queue are not departures.
        let seq = [Static, Passable, Static, Passable, Static, Passable];
        assert_eq!(run(&seq, 3).count(), 0);
    }

    #[test]
    fn saturates() {
        let mut d = Departures(Departures::MAX);
        d.push(Category::Occupied, 0, 1);
        d.push(Category::Passable, 1, 1);
        assert_eq!(d.count(), Departures::MAX);
    }

    #[test]
    fn doc_one_departure() {
        use crate::{Category, Departures};
        let mut d = Departures::default();
        let mut free_run = 0u16;
        // A car stands on the cell for 8 frames, then leaves for 5: one departure.
        for c in [[Category::Static; 8], [Category::Passable; 8]].concat() {
            free_run = if c == Category::Passable {
                free_run + 1
            } else {
                0
            };
            d.push(c, free_run, 5);
        }
        assert_eq!(d.count(), 1);
        assert!(!d.armed());
    }

    #[test]
    fn doc_longest_span() {
        use crate::{Category, OccupiedSpan};
        let mut s = OccupiedSpan::default();
        let seq = [
            Category::Static,
            Category::Static,
            Category::Passable,
            Category::Static,
        ];
        for (t, &c) in seq.iter().enumerate() {
            s.push(c, t as u32);
        }
        assert_eq!(s.longest(), Some((0, 1)));
    }
}
