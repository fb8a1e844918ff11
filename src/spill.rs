//! The spill: pass 1's per-frame fused observations and occupied-cell
//! evidence, written to `<out>/.spill/` in a compact binary form and read
//! back by the later passes, so peak memory does not grow with the run's
//! length. The folder is deleted when the spill is dropped (end of the run,
//! or an error).
//!
//! One file per frame, `NNNNNN.bin`, little endian: magic `CGSP`, version 1,
//! the frame time (f64), the fused sources (u32 count, u32 each), the extent
//! (4 × f64), the grid (kind u8: 0 categorical as runs, 2 categorical as
//! bytes, 1 dense; geometry: origin x, origin y, resolution as f64, width,
//! height as u64; categorical cells as runs of `(u8 focal-set bits, u32
//! length)` in raster order, or one byte per cell when that is smaller;
//! dense cells as 16 × f32 each), then the evidence (u64 count; per cell i64 col, i64 row,
//! u32 sources, u32 hits). Every value is written bit for bit.

use std::io::{BufReader, BufWriter, Read, Write};
use std::path::{Path, PathBuf};

use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::{CategoricalGrid, Extent, GridGeometry, MassGrid};
use cogrid_lidar::observe::{FusedObservation, ObservationGrid, SourceId};
use cogrid_track::CellEvidence;

use crate::PipelineError;

const MAGIC: &[u8; 4] = b"CGSP";

fn io_error(path: &Path, source: std::io::Error) -> PipelineError {
    PipelineError::Io {
        path: path.to_path_buf(),
        source,
    }
}
const VERSION: u32 = 1;

/// A spill folder (deleted on drop).
#[derive(Debug)]
pub struct Spill {
    dir: PathBuf,
}

impl Spill {
    /// Creates `<out>/.spill/` (emptied first if a crashed run left one).
    pub fn create(out: &Path) -> Result<Self, PipelineError> {
        let dir = out.join(".spill");
        if dir.exists() {
            std::fs::remove_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
        }
        std::fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;
        Ok(Spill { dir })
    }

    /// The folder (other passes may put their own spills inside).
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn path(&self, k: usize) -> PathBuf {
        self.dir.join(format!("{k:06}.bin"))
    }

    /// Writes frame `k`.
    pub fn write(
        &self,
        k: usize,
        fused: &FusedObservation,
        evidence: &[CellEvidence],
    ) -> Result<(), PipelineError> {
        let path = self.path(k);
        let file = std::fs::File::create(&path).map_err(|e| io_error(&path, e))?;
        let mut w = BufWriter::with_capacity(1 << 20, file);
        encode(&mut w, fused, evidence)
            .and_then(|()| w.flush())
            .map_err(|e| io_error(&path, e))
    }

    /// Reads frame `k` back, exactly as written.
    pub fn read(&self, k: usize) -> Result<(FusedObservation, Vec<CellEvidence>), PipelineError> {
        let path = self.path(k);
        let file = std::fs::File::open(&path).map_err(|e| io_error(&path, e))?;
        decode(&mut BufReader::with_capacity(1 << 20, file)).map_err(|e| io_error(&path, e))
    }
}

impl Drop for Spill {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

fn put_f64(w: &mut impl Write, v: f64) -> std::io::Result<()> {
    w.write_all(&v.to_le_bytes())
}

fn put_u32(w: &mut impl Write, v: u32) -> std::io::Result<()> {
    w.write_all(&v.to_le_bytes())
}

fn put_u64(w: &mut impl Write, v: u64) -> std::io::Result<()> {
    w.write_all(&v.to_le_bytes())
}

fn put_geometry(w: &mut impl Write, g: &GridGeometry) -> std::io::Result<()> {
    put_f64(w, g.origin_x)?;
    put_f64(w, g.origin_y)?;
    put_f64(w, g.resolution)?;
    put_u64(w, g.width as u64)?;
    put_u64(w, g.height as u64)
}

/// Writes one frame (see the module doc for the layout).
pub fn encode(
    w: &mut impl Write,
    fused: &FusedObservation,
    evidence: &[CellEvidence],
) -> std::io::Result<()> {
    w.write_all(MAGIC)?;
    put_u32(w, VERSION)?;
    put_f64(w, fused.time)?;
    put_u32(w, fused.sources.len() as u32)?;
    for s in &fused.sources {
        put_u32(w, s.0)?;
    }
    let e = &fused.extent;
    for v in [e.min_x, e.min_y, e.max_x, e.max_y] {
        put_f64(w, v)?;
    }
    match &fused.grid {
        ObservationGrid::Categorical(g) => {
            let bytes = FocalSet::as_bytes(g.cells());
            // Runs cost 5 bytes; ray patterns make them short, and then the
            // raw bytes (one per cell, written as they lie) are smaller.
            let runs = 1 + transitions(bytes);
            if runs.saturating_mul(5) < bytes.len() {
                w.write_all(&[0])?;
                put_geometry(w, g.geometry())?;
                let mut out = Vec::with_capacity(runs * 5);
                let mut start = 0;
                while start < bytes.len() {
                    let len = run_length(&bytes[start..]);
                    // runs longer than u32 are split
                    for part in (0..len).step_by(u32::MAX as usize) {
                        out.push(bytes[start]);
                        let n = (len - part).min(u32::MAX as usize);
                        out.extend_from_slice(&(n as u32).to_le_bytes());
                    }
                    start += len;
                }
                w.write_all(&out)?;
            } else {
                w.write_all(&[2])?;
                put_geometry(w, g.geometry())?;
                w.write_all(bytes)?;
            }
        }
        ObservationGrid::Dense(g) => {
            w.write_all(&[1])?;
            put_geometry(w, g.geometry())?;
            let mut out = Vec::with_capacity(g.cells().len() * 64);
            for m in g.cells() {
                for v in m.as_array() {
                    out.extend_from_slice(&v.to_le_bytes());
                }
            }
            w.write_all(&out)?;
        }
    }
    put_u64(w, evidence.len() as u64)?;
    let mut out = Vec::with_capacity(evidence.len() * 24);
    for c in evidence {
        out.extend_from_slice(&c.cell[0].to_le_bytes());
        out.extend_from_slice(&c.cell[1].to_le_bytes());
        out.extend_from_slice(&c.sources.to_le_bytes());
        out.extend_from_slice(&c.hits.to_le_bytes());
    }
    w.write_all(&out)
}

fn bad(what: impl Into<String>) -> std::io::Error {
    std::io::Error::new(std::io::ErrorKind::InvalidData, what.into())
}

fn take<const N: usize>(r: &mut impl Read) -> std::io::Result<[u8; N]> {
    let mut b = [0u8; N];
    r.read_exact(&mut b)?;
    Ok(b)
}

fn get_f64(r: &mut impl Read) -> std::io::Result<f64> {
    Ok(f64::from_le_bytes(take(r)?))
}

fn get_u32(r: &mut impl Read) -> std::io::Result<u32> {
    Ok(u32::from_le_bytes(take(r)?))
}

fn get_u64(r: &mut impl Read) -> std::io::Result<u64> {
    Ok(u64::from_le_bytes(take(r)?))
}

fn get_geometry(r: &mut impl Read) -> std::io::Result<GridGeometry> {
    let (ox, oy, res) = (get_f64(r)?, get_f64(r)?, get_f64(r)?);
    let (w, h) = (get_u64(r)? as usize, get_u64(r)? as usize);
    // Built field by field: an empty geometry (0 × 0) is valid here.
    Ok(GridGeometry {
        origin_x: ox,
        origin_y: oy,
        resolution: res,
        width: w,
        height: h,
    })
}

/// Reads one frame written by [`encode`].
/// How many neighbours differ in `bytes` (the runs less one), counted in
/// blocks of 255 with byte sums so that the loop vectorises.
fn transitions(bytes: &[u8]) -> usize {
    if bytes.len() < 2 {
        return 0;
    }
    let (a, b) = (&bytes[..bytes.len() - 1], &bytes[1..]);
    a.chunks(255)
        .zip(b.chunks(255))
        .map(|(x, y)| x.iter().zip(y).fold(0u8, |n, (p, q)| n + u8::from(p != q)) as usize)
        .sum()
}

/// The length of the run that starts `bytes` (≥ 1 for a non-empty slice),
/// compared eight bytes at a time.
fn run_length(bytes: &[u8]) -> usize {
    let v = bytes[0];
    let word = u64::from_ne_bytes([v; 8]);
    let mut i = 0;
    while let Some(chunk) = bytes.get(i..i + 8) {
        let diff = u64::from_le_bytes(chunk.try_into().expect("8 bytes")) ^ word;
        if diff != 0 {
            return i + (diff.trailing_zeros() / 8) as usize;
        }
        i += 8;
    }
    i + bytes[i..].iter().take_while(|&&b| b == v).count()
}

pub fn decode(r: &mut impl Read) -> std::io::Result<(FusedObservation, Vec<CellEvidence>)> {
    if &take::<4>(r)? != MAGIC || get_u32(r)? != VERSION {
        return Err(bad("not a cogrid spill file of version 1"));
    }
    let time = get_f64(r)?;
    let n = get_u32(r)? as usize;
    let sources = (0..n)
        .map(|_| get_u32(r).map(SourceId))
        .collect::<Result<_, _>>()?;
    let extent = Extent {
        min_x: get_f64(r)?,
        min_y: get_f64(r)?,
        max_x: get_f64(r)?,
        max_y: get_f64(r)?,
    };
    let kind = take::<1>(r)?[0];
    let g = get_geometry(r)?;
    let cells = g.width * g.height;
    let grid = match kind {
        0 => {
            let mut v = Vec::with_capacity(cells);
            while v.len() < cells {
                let [bits, a, b, c, d] = take::<5>(r)?;
                let len = u32::from_le_bytes([a, b, c, d]) as usize;
                if len == 0 || v.len() + len > cells {
                    return Err(bad("a run of cells overruns the grid"));
                }
                v.resize(v.len() + len, FocalSet::from_bits_retain(bits));
            }
            ObservationGrid::Categorical(
                CategoricalGrid::from_vec(g, v).ok_or_else(|| bad("cell count"))?,
            )
        }
        1 => {
            let mut bytes = vec![0u8; cells * 64];
            r.read_exact(&mut bytes)?;
            let v: Vec<Mass> = bytes
                .chunks_exact(64)
                .map(|c| {
                    let mut m = [0f32; 16];
                    for (x, b) in m.iter_mut().zip(c.chunks_exact(4)) {
                        *x = f32::from_le_bytes([b[0], b[1], b[2], b[3]]);
                    }
                    Mass::from_array_unchecked(m)
                })
                .collect();
            ObservationGrid::Dense(MassGrid::from_vec(g, v).ok_or_else(|| bad("cell count"))?)
        }
        2 => {
            let mut bytes = vec![0u8; cells];
            r.read_exact(&mut bytes)?;
            let v = FocalSet::try_from_bytes(&bytes)
                .map_err(|e| bad(format!("a cell: {e}")))?
                .to_vec();
            ObservationGrid::Categorical(
                CategoricalGrid::from_vec(g, v).ok_or_else(|| bad("cell count"))?,
            )
        }
        k => return Err(bad(format!("unknown grid kind {k}"))),
    };
    let n = get_u64(r)? as usize;
    let mut bytes = vec![0u8; n * 24];
    r.read_exact(&mut bytes)?;
    let evidence = bytes
        .chunks_exact(24)
        .map(|c| {
            let i = |a: usize| i64::from_le_bytes(c[a..a + 8].try_into().expect("8 bytes"));
            let u = |a: usize| u32::from_le_bytes(c[a..a + 4].try_into().expect("4 bytes"));
            CellEvidence {
                cell: [i(0), i(8)],
                sources: u(16),
                hits: u(20),
            }
        })
        .collect();
    Ok((
        FusedObservation {
            time,
            sources,
            grid,
            extent,
        },
        evidence,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn geometry() -> impl Strategy<Value = GridGeometry> {
        (
            -1e4..1e4f64,
            -1e4..1e4f64,
            0.05..2.0f64,
            0usize..40,
            0usize..40,
        )
            .prop_map(
                |(origin_x, origin_y, resolution, width, height)| GridGeometry {
                    origin_x,
                    origin_y,
                    resolution,
                    width,
                    height,
                },
            )
    }

    fn frame() -> impl Strategy<Value = (FusedObservation, Vec<CellEvidence>)> {
        let grid = (geometry(), any::<bool>(), any::<u64>()).prop_map(|(g, dense, seed)| {
            let n = g.width * g.height;
            // runs of 1 to 9 cells: written as runs, or as bytes when shorter
            let run = 1 + seed % 9;
            let set = |i: usize| {
                let h = (i as u64 / run).wrapping_mul(seed | 1).rotate_left(17);
                FocalSet::from_bits_retain((h % 16) as u8)
            };
            if dense {
                let cells = (0..n)
                    .map(|i| {
                        let mut m = [0f32; 16];
                        m[set(i).bits() as usize] = 0.25;
                        m[15] = 0.75;
                        Mass::from_array_unchecked(m)
                    })
                    .collect();
                ObservationGrid::Dense(MassGrid::from_vec(g, cells).unwrap())
            } else {
                let cells = (0..n).map(set).collect();
                ObservationGrid::Categorical(CategoricalGrid::from_vec(g, cells).unwrap())
            }
        });
        let evidence = prop::collection::vec(
            (any::<[i64; 2]>(), any::<u32>(), any::<u32>()).prop_map(|(cell, sources, hits)| {
                CellEvidence {
                    cell,
                    sources,
                    hits,
                }
            }),
            0..50,
        );
        (
            grid,
            evidence,
            any::<f64>(),
            prop::collection::vec(any::<u32>(), 0..5),
            any::<[f64; 4]>(),
        )
            .prop_map(|(grid, evidence, time, sources, e)| {
                let fused = FusedObservation {
                    time,
                    sources: sources.into_iter().map(SourceId).collect(),
                    grid,
                    extent: Extent {
                        min_x: e[0],
                        min_y: e[1],
                        max_x: e[2],
                        max_y: e[3],
                    },
                };
                (fused, evidence)
            })
    }

    fn bits(f: &FusedObservation) -> Vec<u64> {
        let e = &f.extent;
        [f.time, e.min_x, e.min_y, e.max_x, e.max_y]
            .iter()
            .map(|v| v.to_bits())
            .collect()
    }

    proptest! {
        /// What is written is read back bit for bit (NaN times included).
        #[test]
        fn round_trip((fused, evidence) in frame()) {
            let mut buf = Vec::new();
            encode(&mut buf, &fused, &evidence).unwrap();
            let (f2, e2) = decode(&mut buf.as_slice()).unwrap();
            prop_assert_eq!(bits(&f2), bits(&fused));
            prop_assert_eq!(&f2.sources, &fused.sources);
            prop_assert_eq!(&f2.grid, &fused.grid);
            prop_assert_eq!(e2, evidence);
        }

        /// A cut file is an error, never a wrong frame.
        #[test]
        fn truncated_is_an_error((fused, evidence) in frame(), cut in 0.0..1.0f64) {
            let mut buf = Vec::new();
            encode(&mut buf, &fused, &evidence).unwrap();
            let keep = ((buf.len() - 1) as f64 * cut) as usize;
            prop_assert!(decode(&mut &buf[..keep]).is_err());
        }
    }

    proptest! {
        #[test]
        fn run_scans_match_the_plain_ones(
            bytes in prop::collection::vec(prop_oneof![4 => Just(9u8), 1 => 0u8..16], 0..300),
        ) {
            let plain = bytes.windows(2).filter(|p| p[0] != p[1]).count();
            prop_assert_eq!(transitions(&bytes), plain);
            let mut start = 0;
            for run in bytes.chunk_by(|a, b| a == b) {
                prop_assert_eq!(run_length(&bytes[start..]), run.len());
                start += run.len();
            }
        }
    }

    #[test]
    fn short_runs_are_written_as_bytes_long_ones_as_runs() {
        let g = GridGeometry::new(0.0, 0.0, 0.2, 50, 4).unwrap();
        let kind = |cells: Vec<FocalSet>| {
            let fused = FusedObservation {
                time: 0.0,
                sources: vec![],
                extent: Extent {
                    min_x: 0.0,
                    min_y: 0.0,
                    max_x: 10.0,
                    max_y: 0.8,
                },
                grid: ObservationGrid::Categorical(CategoricalGrid::from_vec(g, cells).unwrap()),
            };
            let mut bytes = Vec::new();
            encode(&mut bytes, &fused, &[]).unwrap();
            let back = decode(&mut bytes.as_slice()).unwrap().0;
            assert_eq!(back.grid, fused.grid);
            // magic, version, time, source count, extent: the kind follows
            bytes[4 + 4 + 8 + 4 + 32]
        };
        let alternating = (0..200)
            .map(|i| FocalSet::from_bits_retain((i % 2) as u8 + 1))
            .collect();
        assert_eq!(kind(alternating), 2);
        assert_eq!(kind(vec![FocalSet::F; 200]), 0);
    }

    #[test]
    fn the_folder_goes_with_the_spill() {
        let out = tempfile::tempdir().unwrap();
        let spill = Spill::create(out.path()).unwrap();
        let g = GridGeometry::new(0.0, 0.0, 0.2, 3, 2).unwrap();
        let fused = FusedObservation {
            time: 1.5,
            sources: vec![SourceId(2)],
            grid: ObservationGrid::Categorical(CategoricalGrid::filled(g, FocalSet::F)),
            extent: g.extent(),
        };
        spill.write(7, &fused, &[]).unwrap();
        assert_eq!(spill.read(7).unwrap().0, fused);
        let err = spill.read(8).unwrap_err().to_string();
        assert!(err.contains("000008.bin"), "{err}");
        drop(spill);
        assert!(!out.path().join(".spill").exists());
    }
}
