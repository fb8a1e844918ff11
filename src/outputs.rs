//! The output folder: pictures in the paper's colours, grid files, a contact
//! sheet of final grids over time, and `metrics.json`. Every file is written
//! to a temporary name and renamed, so none is ever left half written.

use std::path::{Path, PathBuf};

use cogrid_dst_core::FocalSet;
use cogrid_grid::io::atomic::write_atomic;
use cogrid_grid::render::{
    colour_of, contact_sheet, render_categorical, render_map, render_raster, save_png, Legend,
    LegendEntry, RenderOptions,
};
use cogrid_grid::Lattice;
use cogrid_grid::{CategoricalGrid, MapGrid, Raster};
use cogrid_lidar::observe::{FusedObservation, ObservationGrid};
use image::RgbImage;
use std::io::Write;

use crate::config::OutputConfig;
use crate::report::Report;
use crate::{FrameSource, PipelineError, TrackedObject};
use cogrid_eval::Object;

/// Width (pixels) of each picture of the contact sheet.
const SHEET_TILE: u32 = 360;

/// Pictures collected for the contact sheet.
#[derive(Default)]
pub struct Sheet {
    images: Vec<RgbImage>,
    captions: Vec<String>,
}

/// The output folder and what to write there.
pub struct Outputs {
    dir: PathBuf,
    config: OutputConfig,
}

impl Outputs {
    /// Creates `dir` if missing.
    pub fn create(dir: &Path, config: &OutputConfig) -> Result<Self, PipelineError> {
        std::fs::create_dir_all(dir).map_err(|e| PipelineError::Io {
            path: dir.to_path_buf(),
            source: e,
        })?;
        Ok(Outputs {
            dir: dir.to_path_buf(),
            config: config.clone(),
        })
    }

    /// The folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    fn opts(&self) -> RenderOptions {
        RenderOptions {
            scale: self.config.scale.max(1),
            legend: Legend::Named,
            ..RenderOptions::default()
        }
    }

    /// The background map: `background_map.png` (with legend) and `background_map.npy` (+ sidecar).
    pub fn background_map(&self, map: &MapGrid) -> Result<(), PipelineError> {
        save_png(
            &render_map(map, &self.opts()),
            self.dir.join("background_map.png"),
        )?;
        cogrid_grid::io::save_map(map, self.dir.join("background_map.npy"))?;
        Ok(())
    }

    /// `dynamic_objects.csv`: every final grid's dynamic objects with their
    /// track ids (`frame,time,id,x,y,cells,min_x,min_y,max_x,max_y`; ENU m).
    pub fn dynamic_objects(
        &self,
        objects: &[TrackedObject],
        frames: &dyn FrameSource,
    ) -> Result<(), PipelineError> {
        write_atomic(&self.dir.join("dynamic_objects.csv"), |w| {
            writeln!(w, "frame,time,id,x,y,cells,min_x,min_y,max_x,max_y")?;
            for t in objects {
                let (o, e) = (&t.object, &t.object.extent);
                writeln!(
                    w,
                    "{},{},{},{:.3},{:.3},{},{:.3},{:.3},{:.3},{:.3}",
                    t.frame,
                    frames.frame_time(t.frame),
                    t.id,
                    o.x,
                    o.y,
                    o.cells,
                    e.min_x,
                    e.min_y,
                    e.max_x,
                    e.max_y
                )?;
            }
            Ok(())
        })?;
        Ok(())
    }

    /// `static_objects.csv`: the background map's static objects
    /// (`x,y,cells,min_x,min_y,max_x,max_y,box_x,box_y,heading,length,width`;
    /// ENU m, rad: the mean of the cells' centres, their count and extent,
    /// then the fitted box).
    pub fn static_objects(&self, objects: &[cogrid_track::StaticBox]) -> Result<(), PipelineError> {
        write_atomic(&self.dir.join("static_objects.csv"), |w| {
            writeln!(
                w,
                "x,y,cells,min_x,min_y,max_x,max_y,box_x,box_y,heading,length,width"
            )?;
            for s in objects {
                let (o, b) = (&s.object, &s.obox);
                let e = &o.extent;
                writeln!(
                    w,
                    "{:.3},{:.3},{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.3},{:.4},{:.3},{:.3}",
                    o.x,
                    o.y,
                    o.cells,
                    e.min_x,
                    e.min_y,
                    e.max_x,
                    e.max_y,
                    b.x,
                    b.y,
                    b.heading,
                    b.length,
                    b.width
                )?;
            }
            Ok(())
        })?;
        Ok(())
    }

    /// `objects_NNNN.png`: frame `k`'s final grid on the ROI's box (2 pixels
    /// per cell) with its truth and objects as scored by the gated
    /// assignment, and the tracks' boxes with their ids.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluation_picture(
        &self,
        k: usize,
        time: f64,
        grid: &CategoricalGrid,
        objects: &[Object],
        tracks: &[cogrid_track::TrackRow],
        truth: &[cogrid_eval::truth::TruthBox],
        ignored: &[cogrid_eval::truth::TruthBox],
        gate: cogrid_eval::Gate,
    ) -> Result<(), PipelineError> {
        let img = crate::overlay::evaluation_picture(
            grid,
            &crate::overlay::Layers {
                frame: k,
                time,
                objects,
                tracks,
                truth,
                ignored,
            },
            gate,
            2,
        )?;
        save_png(&img, self.dir.join(format!("objects_{k:04}.png")))?;
        Ok(())
    }

    /// `tracks.csv`: the object level's rows (see `cogrid_track::write_tracks_csv`).
    pub fn tracks(
        &self,
        tracks: &cogrid_track::Tracks,
        frames: &dyn FrameSource,
    ) -> Result<(), PipelineError> {
        let names: Vec<String> = frames.sources().iter().map(|s| s.name.clone()).collect();
        write_atomic(&self.dir.join("tracks.csv"), |w| {
            cogrid_track::write_tracks_csv(w, &tracks.rows, &names)
        })?;
        Ok(())
    }

    /// A truth raster (codes 0–4) drawn in the same colours.
    pub fn truth_picture(&self, truth: &Raster<u8>, name: &str) -> Result<(), PipelineError> {
        let set = |c: &u8| match c {
            1 => FocalSet::P,
            2 => FocalSet::I,
            3 => FocalSet::S,
            4 => FocalSet::D,
            _ => FocalSet::THETA,
        };
        let entries: Vec<LegendEntry> = [
            (FocalSet::P, "PASSABLE"),
            (FocalSet::I, "IMMOVABLE"),
            (FocalSet::S, "STATIC"),
            (FocalSet::D, "DYNAMIC"),
            (FocalSet::THETA, "OUTSIDE"),
        ]
        .iter()
        .map(|&(s, l)| LegendEntry::new(colour_of(s), l))
        .collect();
        let img = render_raster(
            truth,
            |c| colour_of(set(c)),
            &entries,
            Some("TRUTH".into()),
            self.config.scale.max(1),
        );
        save_png(&img, self.dir.join(name))?;
        Ok(())
    }

    /// Pictures of frame `k` if it was asked for, and its tile of the contact sheet.
    pub fn frame_pictures(
        &self,
        k: usize,
        fused: &FusedObservation,
        final_grid: &CategoricalGrid,
        sheet: &mut Sheet,
    ) -> Result<(), PipelineError> {
        if self.config.frames.contains(&k) {
            let mut obs = CategoricalGrid::filled(*final_grid.geometry(), FocalSet::THETA);
            let decided;
            let g = match &fused.grid {
                ObservationGrid::Categorical(g) => g,
                ObservationGrid::Dense(g) => {
                    decided = cogrid_grid::decision::decisions(g);
                    &decided
                }
            };
            place(&mut obs, g)?;
            let opts = self.opts();
            for (grid, name) in [(&obs, "fused_observation"), (final_grid, "final_grid")] {
                let mut img = render_categorical(grid, &opts);
                crate::frame_marks::draw(
                    &mut img,
                    grid.geometry(),
                    opts.scale,
                    Some((k, fused.time)),
                );
                save_png(&img, self.dir.join(format!("{name}_{k:04}.png")))?;
            }
        }
        let every = self.config.contact_sheet_every;
        if every > 0 && k.is_multiple_of(every) {
            let opts = RenderOptions {
                scale: 1,
                legend: Legend::None,
                ..RenderOptions::default()
            };
            let img = render_categorical(final_grid, &opts);
            let h =
                (img.height() as u64 * SHEET_TILE as u64 / img.width().max(1) as u64).max(1) as u32;
            let small =
                image::imageops::resize(&img, SHEET_TILE, h, image::imageops::FilterType::Nearest);
            sheet.images.push(small);
            sheet
                .captions
                .push(format!("FRAME {k} T {:.1} S", fused.time));
        }
        Ok(())
    }

    /// `final_grids_sheet.png`: the collected tiles, four to a row.
    pub fn contact_sheet(&self, sheet: &Sheet) -> Result<(), PipelineError> {
        if sheet.images.is_empty() {
            return Ok(());
        }
        let img = contact_sheet(&sheet.images, &sheet.captions, 4, 8, 2);
        save_png(&img, self.dir.join("final_grids_sheet.png"))?;
        Ok(())
    }

    /// `metrics.json` (the report) and `summary.txt` (its table).
    pub fn metrics(&self, report: &Report) -> Result<(), PipelineError> {
        let json = serde_json::to_vec_pretty(report).expect("the report always serialises");
        let write = |name: &str, bytes: &[u8]| -> Result<(), PipelineError> {
            write_atomic(&self.dir.join(name), |w| w.write_all(bytes))?;
            Ok(())
        };
        write("metrics.json", &json)?;
        write("summary.txt", report.table().as_bytes())
    }
}

/// Copies the cells of `src` into `dst` where they overlap (same lattice).
fn place(dst: &mut CategoricalGrid, src: &CategoricalGrid) -> Result<(), PipelineError> {
    let ov = Lattice::new(dst.geometry().resolution)?.overlap(dst.geometry(), src.geometry())?;
    if !ov.is_empty() {
        dst.write_window(ov.in_a, &src.window(ov.in_b)?)?;
    }
    Ok(())
}
