//! Pass 1: every frame's scans → observation grids → one fused observation
//! per frame, and the union of their extents (the map size deduction).

use cogrid_bgmap::MapExtent;
use cogrid_grid::GridGeometry;
use cogrid_lidar::classes::SemanticKittiClasses;
use cogrid_lidar::formats::recording::{SourceInfo, SourceKind};
use cogrid_lidar::ground::GroundSegmenter;
use cogrid_lidar::observe::{
    fuse, fuse_with, FusedObservation, Observation, ObservationGrid, ObservationLattice,
    ObserveError, Projector, ScanInput, SensorConfig, SourceId,
};
use cogrid_lidar::Segmentation;
use std::borrow::Cow;

use cogrid_dst_core::FocalSet;
use cogrid_grid::CategoricalGrid;
use indicatif::ProgressBar;
use rayon::prelude::*;

use cogrid_track::{collect_evidence, CellEvidence, KnownObject, OrientedBox};
use nalgebra::{Isometry3, Point3, Vector3};

use crate::spill::Spill;
use crate::{FrameSource, HitPriority, PipelineConfig, PipelineError};

/// A frame that was reported and skipped.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SkippedFrame {
    /// Frame index.
    pub frame: usize,
    /// Why.
    pub reason: String,
}

/// One frame's fused observations, and what the object level reads of its scans.
///
/// When the run streams to disk (`stream_to_disk`), the frames kept in
/// memory hold `fused` with an empty grid and no `evidence`: both are in the
/// spill, and the passes read them back whole.
pub struct FrameObservation {
    /// Sources fused with [`HitPriority`]: what the map and final grids read.
    pub fused: FusedObservation,
    /// Sources fused conjunctively (conflict kept), for the frames drawn.
    pub conjunctive: Option<FusedObservation>,
    /// Which sources saw which cells occupied (sorted by lattice cell).
    pub evidence: Vec<CellEvidence>,
    /// Returns per labelled instance and source: `(instance id, source index, returns)`;
    /// empty when the scans carry no instance labels. Scoring only: the tracker never reads it.
    pub returns: Vec<(u64, usize, u32)>,
    /// The equipped vehicles' boxes, from their poses and bodies.
    pub known: Vec<KnownObject>,
    /// `(source index, digest)` of each non-empty scan ([`cogrid_lidar::PointCloud::digest`]).
    pub digests: Vec<(usize, u64)>,
    /// The geometry of `fused.grid` (kept when the grid itself is spilled).
    pub grid_geometry: GridGeometry,
}

/// A frame's observation whole: its small parts, and its grid and evidence
/// (borrowed from memory, or read back from the spill).
pub struct Loaded<'a> {
    /// The frame as kept in memory.
    pub frame: &'a FrameObservation,
    /// Its fused observation.
    pub fused: Cow<'a, FusedObservation>,
    /// Its occupied-cell evidence.
    pub evidence: Cow<'a, [CellEvidence]>,
}

/// What pass 1 leaves for the next passes.
pub struct Observed {
    /// Per frame, its fused observation (`None` for a skipped frame); read
    /// whole frames through [`Observed::load`].
    pub fused: Vec<Option<FrameObservation>>,
    /// Where the grids and evidence are, when streamed to disk.
    spill: Option<Spill>,
    /// The deduced map geometry.
    pub map_geometry: GridGeometry,
    /// Frames reported and skipped.
    pub skipped: Vec<SkippedFrame>,
    /// Scans processed.
    pub scans: usize,
    /// Points processed.
    pub points: usize,
    /// Scans identical to the one before them, per source, in words.
    pub stalled: Vec<String>,
}

impl Observed {
    /// The spill folder, when the run streams to disk.
    pub fn spill_dir(&self) -> Option<&std::path::Path> {
        self.spill.as_ref().map(Spill::dir)
    }

    /// Frame `k` whole (`None` for a skipped frame).
    pub fn load(&self, k: usize) -> Result<Option<Loaded<'_>>, PipelineError> {
        let Some(frame) = self.fused[k].as_ref() else {
            return Ok(None);
        };
        Ok(Some(match &self.spill {
            None => Loaded {
                frame,
                fused: Cow::Borrowed(&frame.fused),
                evidence: Cow::Borrowed(&frame.evidence),
            },
            Some(spill) => {
                let (fused, evidence) = spill.read(k)?;
                Loaded {
                    frame,
                    fused: Cow::Owned(fused),
                    evidence: Cow::Owned(evidence),
                }
            }
        }))
    }

    /// Calls `f(k, frame)` for every observed frame in order; frames are read
    /// back from the spill a few at a time in parallel, ahead of `f`.
    pub fn for_each<F>(&self, mut f: F) -> Result<(), PipelineError>
    where
        F: FnMut(usize, &Loaded<'_>) -> Result<(), PipelineError>,
    {
        let n = self.fused.len();
        let batch = if self.spill.is_some() {
            2 * rayon::current_num_threads().max(1)
        } else {
            1
        };
        let mut start = 0;
        while start < n {
            let end = (start + batch).min(n);
            let loaded: Vec<_> = (start..end)
                .into_par_iter()
                .map(|k| self.load(k))
                .collect::<Result<_, _>>()?;
            for (k, l) in (start..end).zip(loaded) {
                if let Some(l) = l {
                    f(k, &l)?;
                }
            }
            start = end;
        }
        Ok(())
    }
}

/// The observation settings of one source: the config of its kind, with the
/// vehicle's footprint and self-hit box taken from its `source.toml` body.
pub fn sensor_config(cfg: &PipelineConfig, info: &SourceInfo) -> SensorConfig {
    match (info.kind, info.vehicle) {
        (SourceKind::Roadside, _) => cfg.roadside.clone(),
        (SourceKind::Vehicle, None) => cfg.vehicle.clone(),
        (SourceKind::Vehicle, Some(body)) => {
            // The body's footprint and crop box, on top of the configured vehicle settings.
            let from_body = SensorConfig::for_vehicle(&body);
            let mut c = cfg.vehicle.clone();
            if c.footprint.is_some() {
                c.footprint = from_body.footprint;
            }
            if c.crop_box.is_some() {
                c.crop_box = from_body.crop_box;
            }
            c
        }
    }
}

/// Runs pass 1 over all frames (frames in parallel; sources of a frame in parallel).
/// With `out` given and `cfg.stream_to_disk`, the frames' grids and evidence
/// go to a spill under `out` as soon as each frame is observed.
pub fn observe_all(
    cfg: &PipelineConfig,
    frames: &dyn FrameSource,
    progress: &ProgressBar,
    out: Option<&std::path::Path>,
) -> Result<Observed, PipelineError> {
    let lattice = ObservationLattice::new(cfg.resolution)?;
    let projectors: Vec<Projector> = frames
        .sources()
        .iter()
        .map(|s| Projector::new(sensor_config(cfg, s), lattice))
        .collect::<Result<_, _>>()?;
    let classes = SemanticKittiClasses {
        moving_as_dynamic: cfg.vehicle.moving_as_dynamic,
    };
    let n = frames.frame_count();
    let spill = match (cfg.stream_to_disk, out) {
        (true, Some(out)) => Some(Spill::create(out)?),
        _ => None,
    };
    let results: Vec<Result<(FrameObservation, usize, usize), PipelineError>> = (0..n)
        .into_par_iter()
        .map_init(
            || (GroundSegmenter::new(cfg.ground.clone()), Vec::new()),
            |(seg, segs), k| {
                let mut r = observe_one(cfg, frames, &projectors, &classes, seg, segs, k);
                if let (Some(spill), Ok((f, _, _))) = (&spill, &mut r) {
                    // Only the small parts stay in memory.
                    spill.write(k, &f.fused, &f.evidence)?;
                    f.evidence = Vec::new();
                    f.fused.grid = ObservationGrid::Categorical(CategoricalGrid::filled(
                        GridGeometry {
                            width: 0,
                            height: 0,
                            ..f.grid_geometry
                        },
                        FocalSet::THETA,
                    ));
                }
                progress.inc(1);
                r
            },
        )
        .collect();
    let mut fused = Vec::with_capacity(n);
    let mut skipped = Vec::new();
    let mut extent = MapExtent::new();
    let (mut scans, mut points) = (0, 0);
    for (k, r) in results.into_iter().enumerate() {
        match r {
            Ok((f, s, p)) => {
                if !f.grid_geometry.is_empty() {
                    extent.add(&f.grid_geometry)?;
                }
                scans += s;
                points += p;
                fused.push(Some(f));
            }
            Err(e) if cfg.skip_bad_frames => {
                progress.println(format!("skipped: {e}"));
                skipped.push(SkippedFrame {
                    frame: k,
                    reason: e.to_string(),
                });
                fused.push(None);
            }
            Err(e) => return Err(e),
        }
    }
    if fused.iter().all(Option::is_none) {
        return Err(PipelineError::Empty("no frame could be observed".into()));
    }
    let stalled = stalled_scans(frames, &fused);
    Ok(Observed {
        fused,
        spill,
        map_geometry: extent.geometry()?,
        skipped,
        scans,
        points,
        stalled,
    })
}

/// Per source, runs of frames whose scan repeats the source's scan of the
/// frame before exactly (a skipped frame, or a frame without that source,
/// breaks a run).
fn stalled_scans(frames: &dyn FrameSource, fused: &[Option<FrameObservation>]) -> Vec<String> {
    let mut out = Vec::new();
    for (si, info) in frames.sources().iter().enumerate() {
        let digests: Vec<Option<u64>> = fused
            .iter()
            .map(|f| {
                f.as_ref()
                    .and_then(|f| f.digests.iter().find(|d| d.0 == si).map(|d| d.1))
            })
            .collect();
        for w in cogrid_lidar::formats::checks::stalled_scans(&info.name, &digests) {
            out.push(format!("{w} (indices are frames)"));
        }
    }
    out
}

fn observe_one(
    cfg: &PipelineConfig,
    frames: &dyn FrameSource,
    projectors: &[Projector],
    classes: &SemanticKittiClasses,
    seg: &mut GroundSegmenter,
    segs: &mut Vec<Segmentation>,
    k: usize,
) -> Result<(FrameObservation, usize, usize), PipelineError> {
    let time = frames.frame_time(k);
    let scans = frames.load_frame(k)?;
    if scans.is_empty() {
        return Err(PipelineError::BadFrame {
            frame: k,
            time,
            source_name: "-".into(),
            message: "no scan in this frame".into(),
        });
    }
    // The segmentations' buffers are the thread's, reused frame after frame.
    segs.resize_with(scans.len().max(segs.len()), Segmentation::default);
    for (s, out) in scans.iter().zip(segs.iter_mut()) {
        seg.segment_into(&s.cloud, out);
    }
    let segs = &segs[..scans.len()];
    let inputs: Vec<(&Projector, ScanInput<'_>)> = scans
        .iter()
        .zip(segs)
        .map(|(s, sg)| {
            let mut input = ScanInput::new(s.time, SourceId(s.source as u32), &s.cloud, sg, s.pose);
            if cfg.use_labels && s.cloud.has_labels() {
                input = input.with_classifier(classes);
            }
            (&projectors[s.source], input)
        })
        .collect();
    let points = scans.iter().map(|s| s.cloud.len()).sum();
    let digests = scans
        .iter()
        .filter(|s| !s.cloud.is_empty())
        .map(|s| (s.source, s.cloud.digest()))
        .collect();
    let bad = |e: ObserveError, who: &str| PipelineError::BadFrame {
        frame: k,
        time,
        source_name: who.to_string(),
        message: e.to_string(),
    };
    let observations: Vec<Observation> = inputs
        .par_iter()
        .map(|(p, s)| {
            p.project(s)
                .map_err(|e| bad(e, &frames.sources()[s.source.0 as usize].name))
        })
        .collect::<Result<_, _>>()?;
    // For the map and final grids, hits outweigh other sources' free space;
    // the plain conjunctive fusion (conflict kept) is kept for the pictures.
    let fused = fuse_with(time, &observations, &HitPriority).map_err(|e| bad(e, "frame"))?;
    let conjunctive = if cfg.output.frames.contains(&k) {
        Some(fuse(time, &observations).map_err(|e| bad(e, "frame"))?)
    } else {
        None
    };
    let (evidence, returns, known) = if cfg.track.enabled {
        object_inputs(cfg, frames, &scans, &observations)
    } else {
        (Vec::new(), Vec::new(), Vec::new())
    };
    let grid_geometry = *fused.grid.geometry();
    Ok((
        FrameObservation {
            fused,
            conjunctive,
            evidence,
            returns,
            known,
            digests,
            grid_geometry,
        },
        scans.len(),
        points,
    ))
}

/// Per-source occupied cells, returns per instance, known boxes.
type ObjectInputs = (Vec<CellEvidence>, Vec<(u64, usize, u32)>, Vec<KnownObject>);

/// What the object level reads of a frame's scans: per-source occupied
/// cells, returns per labelled instance (for scoring), and the equipped
/// vehicles' boxes.
fn object_inputs(
    cfg: &PipelineConfig,
    frames: &dyn FrameSource,
    scans: &[crate::FrameScan],
    observations: &[Observation],
) -> ObjectInputs {
    let decided: Vec<(usize, std::borrow::Cow<'_, cogrid_grid::CategoricalGrid>)> = observations
        .iter()
        .map(|o| {
            let g = match &o.grid {
                ObservationGrid::Categorical(g) => std::borrow::Cow::Borrowed(g),
                ObservationGrid::Dense(g) => {
                    std::borrow::Cow::Owned(cogrid_grid::decision::decisions(g))
                }
            };
            (o.source.0 as usize, g)
        })
        .collect();
    let evidence = collect_evidence(decided.iter().map(|(s, g)| (*s, g.as_ref())));
    let mut returns = Vec::new();
    for s in scans {
        if s.cloud.instance.len() != s.cloud.len() {
            continue;
        }
        let mut ids: Vec<u16> = s
            .cloud
            .instance
            .iter()
            .copied()
            .filter(|&i| i != 0)
            .collect();
        ids.sort_unstable();
        for chunk in ids.chunk_by(|a, b| a == b) {
            returns.push((chunk[0] as u64, s.source, chunk.len() as u32));
        }
    }
    let mut known = Vec::new();
    for s in scans {
        let info = &frames.sources()[s.source];
        if let Some(fp) = sensor_config(cfg, info).footprint {
            known.push(KnownObject {
                key: s.source as u64,
                obox: footprint_box(&s.pose, &fp),
            });
        }
    }
    (evidence, returns, known)
}

/// The box of a vehicle footprint at a sensor pose (sensor → ENU): the
/// footprint's centre offset is in the sensor frame; heading = the sensor's yaw.
fn footprint_box(pose: &Isometry3<f64>, fp: &cogrid_lidar::observe::VehicleBox) -> OrientedBox {
    let c = pose * Point3::new(fp.center_forward as f64, fp.center_left as f64, 0.0);
    let fwd = pose.rotation * Vector3::x();
    OrientedBox::new(
        c.x,
        c.y,
        fwd.y.atan2(fwd.x),
        fp.length as f64,
        fp.width as f64,
    )
}
