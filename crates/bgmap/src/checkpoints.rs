//! Where forward + backward smoothing keeps its backward checkpoints: in
//! memory, or in a folder on disk so the grids held in memory do not grow
//! with the sequence's length ([`crate::smoother`] decides which).
//!
//! On disk each checkpoint is one file, `bNNNNNN.bin`: per cell a `u16`
//! mask of its non-zero focal masses, then those masses as little-endian
//! `f32`, in set order. Masses are kept bit for bit; a typical cell of two
//! or three focal elements takes 10–14 bytes instead of 64.

use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use cogrid_dst_core::Mass;
use cogrid_grid::MassGrid;

use crate::BgmapError;

/// The backward checkpoints of one smoothing run.
pub(crate) enum Checkpoints {
    /// Held in memory.
    Memory(Vec<MassGrid>),
    /// Written to `dir` (removed on drop); `count` of them.
    Disk { dir: PathBuf, count: usize },
}

fn io(path: &Path, source: std::io::Error) -> BgmapError {
    BgmapError::Checkpoint {
        path: path.to_path_buf(),
        source,
    }
}

impl Checkpoints {
    /// In memory (`spill` = `None`), or in a fresh folder inside `spill`.
    pub(crate) fn new(spill: Option<&Path>) -> Result<Self, BgmapError> {
        let Some(parent) = spill else {
            return Ok(Checkpoints::Memory(Vec::new()));
        };
        let dir = parent.join(format!("smoother-{}", std::process::id()));
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| io(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| io(&dir, e))?;
        Ok(Checkpoints::Disk { dir, count: 0 })
    }

    /// Appends a checkpoint.
    pub(crate) fn push(&mut self, grid: &MassGrid) -> Result<(), BgmapError> {
        match self {
            Checkpoints::Memory(v) => v.push(grid.clone()),
            Checkpoints::Disk { dir, count } => {
                let path = dir.join(format!("b{count:06}.bin"));
                let f = std::fs::File::create(&path).map_err(|e| io(&path, e))?;
                let mut w = BufWriter::with_capacity(1 << 20, f);
                write_cells(&mut w, grid.cells())
                    .and_then(|()| w.flush())
                    .map_err(|e| io(&path, e))?;
                *count += 1;
            }
        }
        Ok(())
    }

    /// Copies checkpoint `i` (in push order) into `into` (same geometry).
    pub(crate) fn load_into(&self, i: usize, into: &mut MassGrid) -> Result<(), BgmapError> {
        match self {
            Checkpoints::Memory(v) => into.clone_from(&v[i]),
            Checkpoints::Disk { dir, .. } => {
                let path = dir.join(format!("b{i:06}.bin"));
                let f = std::fs::File::open(&path).map_err(|e| io(&path, e))?;
                read_cells(&mut BufReader::with_capacity(1 << 20, f), into.cells_mut())
                    .map_err(|e| io(&path, e))?;
            }
        }
        Ok(())
    }
}

impl Drop for Checkpoints {
    fn drop(&mut self) {
        if let Checkpoints::Disk { dir, .. } = self {
            let _ = std::fs::remove_dir_all(dir);
        }
    }
}

/// Sparse cells: a mask of the non-zero masses, then those masses.
pub(crate) fn write_cells(w: &mut impl Write, cells: &[Mass]) -> std::io::Result<()> {
    let mut buf = Vec::with_capacity(cells.len() * 12);
    for m in cells {
        let a = m.as_array();
        let mask = a
            .iter()
            .enumerate()
            .filter(|(_, v)| v.to_bits() != 0)
            .fold(0u16, |k, (i, _)| k | (1 << i));
        buf.extend_from_slice(&mask.to_le_bytes());
        for v in a.iter().filter(|v| v.to_bits() != 0) {
            buf.extend_from_slice(&v.to_le_bytes());
        }
    }
    w.write_all(&buf)
}

/// Reads what [`write_cells`] wrote into `cells` (its length says how many).
pub(crate) fn read_cells(r: &mut impl Read, cells: &mut [Mass]) -> std::io::Result<()> {
    let mut two = [0u8; 2];
    let mut four = [0u8; 4];
    for c in cells {
        r.read_exact(&mut two)?;
        let mask = u16::from_le_bytes(two);
        let mut a = [0f32; 16];
        for (i, v) in a.iter_mut().enumerate() {
            if mask & (1 << i) != 0 {
                r.read_exact(&mut four)?;
                *v = f32::from_le_bytes(four);
            }
        }
        *c = Mass::from_array_unchecked(a);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        /// Cells come back bit for bit, zero and negative zero included.
        #[test]
        fn sparse_cells_round_trip(raw in prop::collection::vec(prop::array::uniform16(
            prop_oneof![Just(0.0f32), Just(-0.0f32), 0.0f32..1.0]), 0..40)) {
            let cells: Vec<Mass> = raw.iter().map(|a| Mass::from_array_unchecked(*a)).collect();
            let mut buf = Vec::new();
            write_cells(&mut buf, &cells).unwrap();
            let mut back = vec![Mass::vacuous(); cells.len()];
            read_cells(&mut buf.as_slice(), &mut back).unwrap();
            for (a, b) in cells.iter().zip(&back) {
                let bits = |m: &Mass| m.as_array().map(f32::to_bits);
                prop_assert_eq!(bits(a), bits(b));
            }
        }
    }
}
