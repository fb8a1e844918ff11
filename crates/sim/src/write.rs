//! Writing a simulation to disk in the recording layout (one folder per
//! source, see `cogrid_lidar::formats::recording`) and its truth folder, and
//! reading the truth files back.
//!
//! `<dir>/truth/`: `boxes.csv` (`frame,time,id,class,x,y,heading,length,width,moving`,
//! every frame), `keyframes.csv` (same columns, every `keyframe_every` frames and the last),
//! `roi.json` (`{"polygon": [[x, y], ...]}`), `static_objects.csv`
//! (`id,class,x,y,heading,length,width,present_from,present_to`), and
//! `scenario.toml` (the scenario that made it), and, from [`write_recording`]
//! only (it needs the scans), `returns.csv` (`frame,time,id,source,returns`:
//! per frame, object and source the number of returns, nonzero only).
//! Numbers are printed in the shortest form that reads back to the same `f64`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use cogrid_lidar::formats::recording::RecordingWriter;

use crate::truth::{FrameTruth, StaticObject, TruthBox};
use crate::{SimError, Simulator};

/// Header of `boxes.csv` and `keyframes.csv`.
pub const BOXES_HEADER: &str = "frame,time,id,class,x,y,heading,length,width,moving";
/// Header of `returns.csv`.
pub const RETURNS_HEADER: &str = "frame,time,id,source,returns";
/// Header of `static_objects.csv`.
pub const STATIC_HEADER: &str = "id,class,x,y,heading,length,width,present_from,present_to";

/// What [`write_recording`] wrote.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct WriteSummary {
    /// Frames written.
    pub frames: usize,
    /// Scans written (frames × sources).
    pub scans: usize,
    /// Points written over all scans.
    pub points: u64,
    /// Bytes of scan and label files.
    pub bytes: u64,
}

/// One row of `truth/returns.csv`: source `source` got `returns` points on
/// object `id` (road user or parked car) at frame `frame`.
#[derive(Debug, Clone, PartialEq)]
pub struct ReturnsRow {
    /// Frame index.
    pub frame: u64,
    /// Time (s).
    pub time: f64,
    /// Instance id of the object (truth box or static object id).
    pub id: u32,
    /// Source name (its folder name).
    pub source: String,
    /// Number of returns (> 0 when written by [`write_recording`]).
    pub returns: u32,
}

/// Simulates every frame and writes the recording and its truth under `dir`:
/// the truth folder of [`write_truth`] plus `truth/returns.csv`
/// ([`RETURNS_HEADER`]), the per-object return counts of every frame
/// ([`FrameTruth::returns`], sources by name).
///
/// # Errors
///
/// [`SimError::Io`] naming the file that cannot be written, [`SimError::Lidar`]
/// from the recording writer.
///
/// # Examples
///
/// ```
/// use cogrid_sim::{write_recording, Scenario, Simulator};
/// use cogrid_lidar::formats::recording::Recording;
/// let mut sc = Scenario::default();
/// sc.duration_s = 0.2;
/// sc.sensing.azimuth_steps = Some(60);
/// let sim = Simulator::new(&sc).unwrap();
/// let dir = std::env::temp_dir().join(format!("cogrid-sim-doc-{}", std::process::id()));
/// let summary = write_recording(&sim, &dir).unwrap();
/// assert_eq!(summary.scans, 8);
/// let rec = Recording::open(&dir).unwrap();
/// assert_eq!(rec.sources().len(), 4);
/// assert_eq!(rec.sources()[0].scan_count(), 2);
/// assert!(dir.join("truth/boxes.csv").is_file());
/// let returns = cogrid_sim::read_returns_csv(dir.join("truth/returns.csv")).unwrap();
/// assert!(returns.iter().all(|r| r.returns > 0 && r.frame < 2));
/// std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn write_recording(sim: &Simulator, dir: impl AsRef<Path>) -> Result<WriteSummary, SimError> {
    let dir = dir.as_ref();
    let mut w = RecordingWriter::create(dir)?;
    let mut writers = sim
        .sources()
        .into_iter()
        .map(|info| w.add_source(info))
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<String> = sim.sources().into_iter().map(|s| s.name).collect();
    let mut returns = format!("{RETURNS_HEADER}\n");
    let mut summary = WriteSummary::default();
    for k in 0..sim.frame_count() {
        let f = sim.simulate_frame(k);
        for r in &f.truth.returns {
            let _ = writeln!(
                returns,
                "{},{},{},{},{}",
                f.index, f.time, r.id, names[r.source], r.returns
            );
        }
        for scan in &f.scans {
            writers[scan.source.0 as usize].write_scan(&scan.cloud, &scan.pose, f.time)?;
            summary.points += scan.cloud.len() as u64;
            summary.bytes += scan.cloud.len() as u64 * 20;
            summary.scans += 1;
        }
        summary.frames += 1;
    }
    for sw in writers {
        sw.finish()?;
    }
    write_truth(sim, dir.join("truth"))?;
    write_file(dir.join("truth").join("returns.csv"), &returns)?;
    Ok(summary)
}

fn write_file(path: PathBuf, text: &str) -> Result<(), SimError> {
    std::fs::write(&path, text).map_err(|e| SimError::io(path, e))
}

fn box_rows(out: &mut String, t: &FrameTruth) {
    for b in &t.boxes {
        let _ = writeln!(
            out,
            "{},{},{},{},{},{},{},{},{},{}",
            t.frame, t.time, b.id, b.class, b.x, b.y, b.heading, b.length, b.width, b.moving as u8
        );
    }
}

/// Writes the truth folder (`boxes.csv`, `keyframes.csv`, `roi.json`,
/// `static_objects.csv`, `scenario.toml`); no ray casting involved, so no
/// `returns.csv` (only [`write_recording`] writes it).
///
/// # Errors
///
/// [`SimError::Io`] naming the file that cannot be written.
pub fn write_truth(sim: &Simulator, dir: impl AsRef<Path>) -> Result<(), SimError> {
    let dir = dir.as_ref();
    std::fs::create_dir_all(dir).map_err(|e| SimError::io(dir, e))?;
    let mut boxes = format!("{BOXES_HEADER}\n");
    for k in 0..sim.frame_count() {
        box_rows(&mut boxes, &sim.truth(k));
    }
    write_file(dir.join("boxes.csv"), &boxes)?;
    let mut keys = format!("{BOXES_HEADER}\n");
    for t in sim.keyframes() {
        box_rows(&mut keys, &t);
    }
    write_file(dir.join("keyframes.csv"), &keys)?;
    let roi = serde_json::json!({ "polygon": sim.roi() });
    write_file(dir.join("roi.json"), &format!("{roi}\n"))?;
    let mut st = format!("{STATIC_HEADER}\n");
    for o in sim.static_objects() {
        let _ = writeln!(
            st,
            "{},{},{},{},{},{},{},{},{}",
            o.id, o.class, o.x, o.y, o.heading, o.length, o.width, o.present_from, o.present_to
        );
    }
    write_file(dir.join("static_objects.csv"), &st)?;
    write_file(dir.join("scenario.toml"), &sim.scenario().to_toml_string())
}

fn csv_rows(path: &Path, header: &str) -> Result<Vec<(usize, Vec<String>)>, SimError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
    let mut lines = text.lines().enumerate();
    match lines.next() {
        Some((_, h)) if h.trim() == header => {}
        _ => {
            return Err(SimError::malformed(
                path,
                format!("line 1: expected header {header}"),
            ))
        }
    }
    let cols = header.split(',').count();
    let mut out = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let f: Vec<String> = line.split(',').map(|s| s.trim().to_string()).collect();
        if f.len() != cols {
            return Err(SimError::malformed(
                path,
                format!("line {}: {} fields, expected {cols}", i + 1, f.len()),
            ));
        }
        out.push((i + 1, f));
    }
    Ok(out)
}

fn num<T: std::str::FromStr>(path: &Path, line: usize, s: &str) -> Result<T, SimError> {
    s.parse()
        .map_err(|_| SimError::malformed(path, format!("line {line}: bad number {s:?}")))
}

/// Reads `boxes.csv` or `keyframes.csv` back into per-frame truths (frames in file order).
///
/// # Errors
///
/// [`SimError::Io`] if the file cannot be read, [`SimError::Malformed`] naming it
/// (and the line) if its content is not what [`write_truth`] writes.
pub fn read_boxes_csv(path: impl AsRef<Path>) -> Result<Vec<FrameTruth>, SimError> {
    let path = path.as_ref();
    let mut out: Vec<FrameTruth> = Vec::new();
    for (line, f) in csv_rows(path, BOXES_HEADER)? {
        let frame: usize = num(path, line, &f[0])?;
        let time: f64 = num(path, line, &f[1])?;
        let b = TruthBox {
            id: num(path, line, &f[2])?,
            class: f[3].clone(),
            x: num(path, line, &f[4])?,
            y: num(path, line, &f[5])?,
            heading: num(path, line, &f[6])?,
            length: num(path, line, &f[7])?,
            width: num(path, line, &f[8])?,
            moving: match f[9].as_str() {
                "1" | "true" => true,
                "0" | "false" => false,
                s => {
                    return Err(SimError::malformed(
                        path,
                        format!("line {line}: moving must be 0 or 1, not {s:?}"),
                    ))
                }
            },
        };
        match out.last_mut() {
            Some(t) if t.frame == frame => t.boxes.push(b),
            _ => out.push(FrameTruth {
                frame,
                time,
                boxes: vec![b],
                returns: Vec::new(),
            }),
        }
    }
    Ok(out)
}

/// Reads `returns.csv` (rows in file order).
///
/// # Errors
///
/// [`SimError::Io`] if the file cannot be read, [`SimError::Malformed`] naming it
/// (and the line) if its content is not what [`write_recording`] writes.
pub fn read_returns_csv(path: impl AsRef<Path>) -> Result<Vec<ReturnsRow>, SimError> {
    let path = path.as_ref();
    csv_rows(path, RETURNS_HEADER)?
        .into_iter()
        .map(|(line, f)| {
            if f[3].is_empty() {
                return Err(SimError::malformed(
                    path,
                    format!("line {line}: empty source name"),
                ));
            }
            Ok(ReturnsRow {
                frame: num(path, line, &f[0])?,
                time: num(path, line, &f[1])?,
                id: num(path, line, &f[2])?,
                source: f[3].clone(),
                returns: num(path, line, &f[4])?,
            })
        })
        .collect()
}

/// Reads `static_objects.csv`.
///
/// # Errors
///
/// [`SimError::Io`] if the file cannot be read, [`SimError::Malformed`] naming it
/// (and the line) if its content is not what [`write_truth`] writes.
pub fn read_static_objects_csv(path: impl AsRef<Path>) -> Result<Vec<StaticObject>, SimError> {
    let path = path.as_ref();
    csv_rows(path, STATIC_HEADER)?
        .into_iter()
        .map(|(line, f)| {
            Ok(StaticObject {
                id: num(path, line, &f[0])?,
                class: f[1].clone(),
                x: num(path, line, &f[2])?,
                y: num(path, line, &f[3])?,
                heading: num(path, line, &f[4])?,
                length: num(path, line, &f[5])?,
                width: num(path, line, &f[6])?,
                present_from: num(path, line, &f[7])?,
                present_to: num(path, line, &f[8])?,
            })
        })
        .collect()
}

/// Reads `roi.json` (`{"polygon": [[x, y], ...]}`).
///
/// # Errors
///
/// [`SimError::Io`] if the file cannot be read, [`SimError::Malformed`] naming it
/// (and the line) if its content is not what [`write_truth`] writes.
pub fn read_roi_json(path: impl AsRef<Path>) -> Result<Vec<[f64; 2]>, SimError> {
    #[derive(serde::Deserialize)]
    struct Roi {
        polygon: Vec<[f64; 2]>,
    }
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
    let r: Roi =
        serde_json::from_str(&text).map_err(|e| SimError::malformed(path, e.to_string()))?;
    Ok(r.polygon)
}
