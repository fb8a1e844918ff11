//! `frame_masks.bin` + `frame_masks.json`: per frame, what each cell of the
//! scored window was at that instant — not observed, observed and not free,
//! or free in the final grid. Compact (one zlib stream of one byte per cell
//! per frame), written by the pipeline, read by `cogrid evaluate` to check a
//! tracker's objects against the grids (objects on free space, objects in
//! space no sensor saw).
//!
//! `frame_masks.bin` is a sequence of records, one per observed frame in
//! increasing order: `u32` frame index (little endian), `u32` byte count,
//! then that many bytes of zlib holding `height × width` codes, numpy row 0
//! the northernmost row (as `background_map.npy`). The sidecar gives the
//! geometry and the codes.

use std::io::{Read, Write};
use std::path::Path;

use cogrid_dst_core::FocalSet;
use cogrid_grid::io::atomic::write_atomic;
use cogrid_grid::{CategoricalGrid, GridGeometry, Lattice};

use crate::PipelineError;

/// The code of a cell at one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum MaskCode {
    /// No source observed the cell at that frame (its fused observation is vacuous).
    Unobserved = 0,
    /// Observed, and the final grid does not say free.
    Observed = 1,
    /// The final grid says free (F).
    Free = 2,
}

/// The sidecar, `frame_masks.json`.
#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct MaskSidecar {
    /// ENU position (m) of the window's south-west corner.
    pub origin: [f64; 2],
    /// Cell side (m).
    pub resolution: f64,
    /// Columns.
    pub width: usize,
    /// Rows.
    pub height: usize,
    /// `north_up`: numpy row 0 is the northernmost row.
    pub row_order: String,
    /// Code → meaning.
    pub codes: Vec<String>,
    /// Frames stored.
    pub frames: usize,
}

/// Collects the masks frame by frame, written at the end by [`MaskWriter::finish`].
pub struct MaskWriter {
    window: GridGeometry,
    lattice: Lattice,
    records: Vec<u8>,
    frames: usize,
    codes: Vec<u8>,
}

impl MaskWriter {
    /// Masks on `window` (on the lattice of `resolution`).
    ///
    /// # Errors
    ///
    /// [`PipelineError::Grid`] if `window`'s resolution is not finite and > 0.
    pub fn new(window: GridGeometry) -> Result<Self, PipelineError> {
        Ok(MaskWriter {
            lattice: Lattice::new(window.resolution)?,
            codes: vec![0; window.len()],
            window,
            records: Vec::new(),
            frames: 0,
        })
    }

    /// Adds frame `k`: `observation` its fused observation (decided), `final_grid` its decided final grid.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Grid`] ([`GridError::LatticeMismatch`](cogrid_grid::GridError::LatticeMismatch))
    /// if the window, `observation` or `final_grid` is not on the lattice.
    #[allow(
        clippy::missing_panics_doc,
        reason = "zlib compression into a Vec cannot fail"
    )]
    pub fn add(
        &mut self,
        k: usize,
        observation: &CategoricalGrid,
        final_grid: &CategoricalGrid,
    ) -> Result<(), PipelineError> {
        let (w, h) = (self.window.width, self.window.height);
        let (wc, wr) = self.lattice.cell_offset(&self.window)?;
        let (oc, or) = self.lattice.cell_offset(observation.geometry())?;
        let (fc, fr) = self.lattice.cell_offset(final_grid.geometry())?;
        let at = |g: &CategoricalGrid, c0: i64, r0: i64, c: usize, r: usize| {
            let (gc, gr) = (wc + c as i64 - c0, wr + r as i64 - r0);
            if gc < 0 || gr < 0 {
                return None;
            }
            g.get(gc as usize, gr as usize).copied()
        };
        for r in 0..h {
            let out_row = h - 1 - r;
            for c in 0..w {
                let free = at(final_grid, fc, fr, c, r) == Some(FocalSet::F);
                let seen = at(observation, oc, or, c, r).is_some_and(|s| s != FocalSet::THETA);
                self.codes[out_row * w + c] = if free {
                    MaskCode::Free
                } else if seen {
                    MaskCode::Observed
                } else {
                    MaskCode::Unobserved
                } as u8;
            }
        }
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
        z.write_all(&self.codes).expect("writing to memory");
        let bytes = z.finish().expect("writing to memory");
        self.records.extend_from_slice(&(k as u32).to_le_bytes());
        self.records
            .extend_from_slice(&(bytes.len() as u32).to_le_bytes());
        self.records.extend_from_slice(&bytes);
        self.frames += 1;
        Ok(())
    }

    /// Writes `frame_masks.bin` and `frame_masks.json` into `dir`.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Grid`] ([`GridError::Io`](cogrid_grid::GridError::Io))
    /// if a file cannot be written.
    #[allow(
        clippy::missing_panics_doc,
        reason = "the sidecar holds only numbers and strings, which JSON writes"
    )]
    pub fn finish(self, dir: &Path) -> Result<(), PipelineError> {
        let side = MaskSidecar {
            origin: [self.window.origin_x, self.window.origin_y],
            resolution: self.window.resolution,
            width: self.window.width,
            height: self.window.height,
            row_order: "north_up".into(),
            codes: vec![
                "not observed".into(),
                "observed, not free".into(),
                "free".into(),
            ],
            frames: self.frames,
        };
        write_atomic(&dir.join("frame_masks.bin"), |w| w.write_all(&self.records))?;
        let json = serde_json::to_vec_pretty(&side).expect("the sidecar serialises");
        write_atomic(&dir.join("frame_masks.json"), |w| w.write_all(&json))?;
        Ok(())
    }
}

/// The masks of a run, read back.
///
/// ```no_run
/// let masks = cogrid::FrameMasks::read("out".as_ref()).unwrap();
/// if let Some(m) = masks.frame(100).unwrap() {
///     println!("{:?}", m.code(12.0, -3.5));
/// }
/// ```
pub struct FrameMasks {
    /// The window's geometry.
    pub geometry: GridGeometry,
    /// Compressed codes per frame.
    frames: std::collections::BTreeMap<usize, Vec<u8>>,
    path: std::path::PathBuf,
}

/// One frame's codes.
pub struct FrameMask<'a> {
    geometry: &'a GridGeometry,
    codes: Vec<u8>,
}

impl FrameMask<'_> {
    /// The code at ENU `(x, y)`; `None` outside the window.
    pub fn code(&self, x: f64, y: f64) -> Option<MaskCode> {
        let (c, r) = self.geometry.cell_of(x, y)?;
        let i = (self.geometry.height - 1 - r) * self.geometry.width + c;
        Some(match self.codes[i] {
            2 => MaskCode::Free,
            1 => MaskCode::Observed,
            _ => MaskCode::Unobserved,
        })
    }
}

impl FrameMasks {
    /// Reads `frame_masks.json` and `frame_masks.bin` from `dir`.
    ///
    /// # Errors
    ///
    /// Errors name the file: [`PipelineError::Io`] if a file cannot be read;
    /// [`PipelineError::ConfigFile`] if the sidecar is not valid JSON of the
    /// expected fields or a record of the `.bin` is cut short;
    /// [`PipelineError::Grid`] if the sidecar's geometry is invalid.
    pub fn read(dir: &Path) -> Result<Self, PipelineError> {
        let sp = dir.join("frame_masks.json");
        let bp = dir.join("frame_masks.bin");
        let io = |p: &Path| {
            let p = p.to_path_buf();
            move |e| PipelineError::Io { path: p, source: e }
        };
        let bad = |p: &Path, m: String| PipelineError::ConfigFile {
            path: p.to_path_buf(),
            message: m,
        };
        let side: MaskSidecar = serde_json::from_slice(&std::fs::read(&sp).map_err(io(&sp))?)
            .map_err(|e| bad(&sp, e.to_string()))?;
        let geometry = GridGeometry::new(
            side.origin[0],
            side.origin[1],
            side.resolution,
            side.width,
            side.height,
        )?;
        let bytes = std::fs::read(&bp).map_err(io(&bp))?;
        let mut frames = std::collections::BTreeMap::new();
        let mut at = 0usize;
        while at < bytes.len() {
            let cut = || bad(&bp, format!("the record at byte {at} is cut short"));
            let word = |i: usize| -> Result<u32, PipelineError> {
                let b = bytes.get(i..i + 4).ok_or_else(cut)?;
                Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
            };
            let (k, n) = (word(at)? as usize, word(at + 4)? as usize);
            let z = bytes.get(at + 8..at + 8 + n).ok_or_else(cut)?;
            frames.insert(k, z.to_vec());
            at += 8 + n;
        }
        Ok(FrameMasks {
            geometry,
            frames,
            path: bp,
        })
    }

    /// The mask of frame `k` (`None` for a frame not stored).
    ///
    /// # Errors
    ///
    /// [`PipelineError::ConfigFile`], naming the file and frame, if the record
    /// does not decompress or holds another number of cells than the sidecar's
    /// geometry.
    pub fn frame(&self, k: usize) -> Result<Option<FrameMask<'_>>, PipelineError> {
        let Some(z) = self.frames.get(&k) else {
            return Ok(None);
        };
        let bad = |m: String| PipelineError::ConfigFile {
            path: self.path.clone(),
            message: format!("frame {k}: {m}"),
        };
        let mut codes = Vec::with_capacity(self.geometry.len());
        flate2::read::ZlibDecoder::new(z.as_slice())
            .read_to_end(&mut codes)
            .map_err(|e| bad(e.to_string()))?;
        if codes.len() != self.geometry.len() {
            return Err(bad(format!(
                "{} codes, the sidecar says {} × {}",
                codes.len(),
                self.geometry.width,
                self.geometry.height
            )));
        }
        Ok(Some(FrameMask {
            geometry: &self.geometry,
            codes,
        }))
    }

    /// `true` if frame `k` is stored.
    pub fn has_frame(&self, k: usize) -> bool {
        self.frames.contains_key(&k)
    }
}
