//! Where frames come from: a recording folder on disk, or a simulator in memory.
//!
//! A frame is the set of scans of all sources at one instant (one per source at
//! most). [`FrameSource`] is the seam: the pipeline reads frames through it and
//! does not care whether they were recorded or simulated.

use cogrid_lidar::formats::recording::{Recording, SourceInfo};
use cogrid_lidar::observe::{group_frames, FrameClock, ScanStamp, SourceId};
use cogrid_lidar::PointCloud;
use nalgebra::Isometry3;

use crate::PipelineError;

/// One scan of one frame.
#[derive(Debug, Clone)]
pub struct FrameScan {
    /// Index of the source in [`FrameSource::sources`].
    pub source: usize,
    /// Scan time (s).
    pub time: f64,
    /// Points, sensor frame (labels where known).
    pub cloud: PointCloud,
    /// Sensor → ENU.
    pub pose: Isometry3<f64>,
}

/// A sequence of frames of several sources.
pub trait FrameSource: Sync {
    /// The sources, in a fixed order.
    fn sources(&self) -> &[SourceInfo];
    /// Number of frames.
    fn frame_count(&self) -> usize;
    /// Time of frame `k` (s).
    fn frame_time(&self, k: usize) -> f64;
    /// The scans of frame `k`.
    ///
    /// # Errors
    ///
    /// The implementation's [`PipelineError`], naming the source that failed
    /// (a scan that cannot be read, a frame index out of range, ...).
    fn load_frame(&self, k: usize) -> Result<Vec<FrameScan>, PipelineError>;
    /// Scans the grouping left out of every frame (reported, never silently dropped).
    fn unassigned_scans(&self) -> usize {
        0
    }
    /// What the source finds doubtful in its own input (pose gaps and
    /// jumps, times out of order, …), in words; none by default.
    fn warnings(&self) -> Vec<String> {
        Vec::new()
    }
}

/// Frames of a recording folder (the layout `cogrid-sim` writes; real data arranged the same way).
pub struct RecordingFrames {
    recording: Recording,
    infos: Vec<SourceInfo>,
    /// Per frame: its time and `(source index, scan index)` members.
    frames: Vec<(f64, Vec<(usize, usize)>)>,
    unassigned: usize,
}

impl RecordingFrames {
    /// Opens `dir` and groups its scans into frames on `clock`.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Lidar`] if the recording cannot be opened
    /// ([`Recording::open`]); [`PipelineError::Empty`] if it holds no scan;
    /// [`PipelineError::Observe`] if `clock` is invalid (a period that is not
    /// finite and > 0, ...).
    pub fn open(
        dir: impl AsRef<std::path::Path>,
        clock: &FrameClock,
    ) -> Result<Self, PipelineError> {
        let recording = Recording::open(dir)?;
        let infos: Vec<SourceInfo> = recording
            .sources()
            .iter()
            .map(|s| s.info().clone())
            .collect();
        let mut stamps = Vec::new();
        let mut index = Vec::new();
        for (si, s) in recording.sources().iter().enumerate() {
            for (k, &t) in s.times().iter().enumerate() {
                stamps.push(ScanStamp {
                    source: SourceId(si as u32),
                    time: t,
                });
                index.push((si, k));
            }
        }
        if stamps.is_empty() {
            return Err(PipelineError::Empty(format!(
                "{}: no scans",
                recording.dir().display()
            )));
        }
        let framing = group_frames(&stamps, clock)?;
        let frames = framing
            .frames
            .iter()
            .map(|f| (f.time, f.members.iter().map(|&m| index[m]).collect()))
            .collect();
        Ok(RecordingFrames {
            recording,
            infos,
            frames,
            unassigned: framing.unassigned.len(),
        })
    }

    /// The underlying recording.
    pub fn recording(&self) -> &Recording {
        &self.recording
    }
}

impl FrameSource for RecordingFrames {
    fn sources(&self) -> &[SourceInfo] {
        &self.infos
    }
    /// What opening the folder found ([`Recording::warnings`]: skipped
    /// folders, duplicate names, unknown sensors), what the converter noted
    /// in `source.toml` (`notes`: assumptions it made), then the pose and time
    /// checks of every source folder
    /// ([`check_poses_and_times`](cogrid_lidar::formats::checks::check_poses_and_times)).
    fn warnings(&self) -> Vec<String> {
        let params = cogrid_lidar::formats::checks::CheckParams::default();
        let opened = self.recording.warnings().iter().map(|w| w.to_string());
        let noted = self.recording.sources().iter().flat_map(|s| {
            s.info()
                .notes
                .iter()
                .map(|n| format!("{n} (noted when the recording was converted)"))
        });
        opened
            .chain(noted)
            .chain(self.recording.sources().iter().flat_map(|s| {
                cogrid_lidar::formats::checks::check_poses_and_times(
                    &s.info().name,
                    s.times(),
                    s.poses(),
                    &params,
                )
                .into_iter()
                .map(|w| w.to_string())
            }))
            .collect()
    }
    fn frame_count(&self) -> usize {
        self.frames.len()
    }
    fn frame_time(&self, k: usize) -> f64 {
        self.frames[k].0
    }
    fn load_frame(&self, k: usize) -> Result<Vec<FrameScan>, PipelineError> {
        let (time, members) = &self.frames[k];
        members
            .iter()
            .map(|&(si, scan)| {
                let src = &self.recording.sources()[si];
                let bad = |message: String| PipelineError::BadFrame {
                    frame: k,
                    time: *time,
                    source_name: src.info().name.clone(),
                    message,
                };
                let cloud = src.read_scan(scan).map_err(|e| bad(e.to_string()))?;
                let pose = *src
                    .poses()
                    .get(scan)
                    .ok_or_else(|| bad(format!("no pose for scan {scan}")))?;
                Ok(FrameScan {
                    source: si,
                    time: src.times()[scan],
                    cloud,
                    pose,
                })
            })
            .collect()
    }
    fn unassigned_scans(&self) -> usize {
        self.unassigned
    }
}

/// Frames simulated on demand by a [`cogrid_sim::Simulator`] (nothing written to disk).
pub struct SimFrames<'a> {
    sim: &'a cogrid_sim::Simulator,
    infos: Vec<SourceInfo>,
}

impl<'a> SimFrames<'a> {
    /// Wraps a simulator.
    pub fn new(sim: &'a cogrid_sim::Simulator) -> Self {
        SimFrames {
            infos: sim.sources(),
            sim,
        }
    }
}

impl FrameSource for SimFrames<'_> {
    fn sources(&self) -> &[SourceInfo] {
        &self.infos
    }
    fn frame_count(&self) -> usize {
        self.sim.frame_count()
    }
    fn frame_time(&self, k: usize) -> f64 {
        self.sim.frame_time(k)
    }
    fn load_frame(&self, k: usize) -> Result<Vec<FrameScan>, PipelineError> {
        let f = self.sim.simulate_frame(k);
        Ok(f.scans
            .into_iter()
            .map(|s| FrameScan {
                source: s.source.0 as usize,
                time: f.time,
                cloud: s.cloud,
                pose: s.pose,
            })
            .collect())
    }
}

/// Frames held in memory: every frame of another source, loaded once (in
/// parallel). For benchmarks and repeated runs; a frame is cloned on each
/// [`FrameSource::load_frame`]. Memory: all points of the sequence (about
/// 24 bytes per point with labels).
///
/// ```
/// use cogrid::{FrameSource, MemoryFrames, SimFrames};
/// let mut scenario = cogrid::sim::Scenario::default();
/// scenario.duration_s = 0.2;
/// let sim = cogrid::sim::Simulator::new(&scenario).unwrap();
/// let frames = MemoryFrames::load(&SimFrames::new(&sim)).unwrap();
/// assert_eq!(frames.frame_count(), 2);
/// assert_eq!(frames.load_frame(1).unwrap().len(), sim.sources().len());
/// ```
pub struct MemoryFrames {
    infos: Vec<SourceInfo>,
    frames: Vec<(f64, Vec<FrameScan>)>,
    unassigned: usize,
}

impl MemoryFrames {
    /// Loads every frame of `source`.
    ///
    /// # Errors
    ///
    /// The error of the first frame that fails to load
    /// ([`FrameSource::load_frame`]).
    pub fn load(source: &dyn FrameSource) -> Result<Self, PipelineError> {
        use rayon::prelude::*;
        let frames = (0..source.frame_count())
            .into_par_iter()
            .map(|k| Ok((source.frame_time(k), source.load_frame(k)?)))
            .collect::<Result<_, PipelineError>>()?;
        Ok(MemoryFrames {
            infos: source.sources().to_vec(),
            frames,
            unassigned: source.unassigned_scans(),
        })
    }

    /// Points held, over all frames.
    pub fn points(&self) -> usize {
        self.frames
            .iter()
            .flat_map(|(_, scans)| scans.iter().map(|s| s.cloud.len()))
            .sum()
    }
}

impl FrameSource for MemoryFrames {
    fn sources(&self) -> &[SourceInfo] {
        &self.infos
    }
    fn frame_count(&self) -> usize {
        self.frames.len()
    }
    fn frame_time(&self, k: usize) -> f64 {
        self.frames[k].0
    }
    fn load_frame(&self, k: usize) -> Result<Vec<FrameScan>, PipelineError> {
        Ok(self.frames[k].1.clone())
    }
    fn unassigned_scans(&self) -> usize {
        self.unassigned
    }
}
