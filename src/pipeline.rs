//! The pipeline, top-down: observe (pass 1: fused observations and map size),
//! accumulate (pass 2: background map), fuse (pass 3: final grids), then
//! extract objects and score them.

use std::path::Path;
use std::time::Instant;

use cogrid_bgmap::{
    filter_sequence_spilled, FilterMode, FilterParams, MapFusion, RunAccumulator, RunKind,
};
use cogrid_dst_core::FocalSet;
use cogrid_eval::{
    extract_objects, is_dynamic, is_mostly_dynamic, is_static, Dbscan, Gate, Object, Protocol,
    RoiMode,
};
use cogrid_grid::{CategoricalGrid, Extent, GridGeometry, Lattice, MapGrid, Raster};
use cogrid_lidar::observe::ObservationGrid;
use indicatif::{ProgressBar, ProgressStyle};

use std::sync::Arc;

use crate::observe_pass::{observe_all, Loaded, Observed};
use crate::outputs::Outputs;
use crate::report::{FilterScores, PassTimes, Report};
use crate::{FrameSource, ObjectTracker, PipelineConfig, PipelineError, TrackedObject, Truth};
use cogrid_eval::Visibility;
use cogrid_track::{
    demote_traffic, occupied_by_traffic, static_objects, FrameInput, OrientedBox, StaticBox,
    Tracker, Tracks,
};

/// The whole method, configured once, run on any [`FrameSource`].
///
/// ```no_run
/// use cogrid::{Pipeline, PipelineConfig, RecordingFrames};
/// let config = PipelineConfig::default();
/// let frames = RecordingFrames::open("my_recording", &config.frames).unwrap();
/// let report = Pipeline::new(config).unwrap().run(&frames, None, "out".as_ref()).unwrap();
/// println!("{}", report.table());
/// ```
pub struct Pipeline {
    config: PipelineConfig,
    progress: bool,
}

impl Pipeline {
    /// A pipeline.
    ///
    /// # Errors
    ///
    /// As [`PipelineConfig::validate`](crate::PipelineConfig::validate), on an
    /// invalid configuration.
    pub fn new(config: PipelineConfig) -> Result<Self, PipelineError> {
        config.validate()?;
        Ok(Pipeline {
            config,
            progress: true,
        })
    }

    /// Shows (default) or hides the progress bars.
    pub fn with_progress(mut self, on: bool) -> Self {
        self.progress = on;
        self
    }

    /// The configuration.
    pub fn config(&self) -> &PipelineConfig {
        &self.config
    }

    fn bar(&self, len: usize, what: &str) -> ProgressBar {
        if !self.progress {
            return ProgressBar::hidden();
        }
        let pb = ProgressBar::new(len as u64);
        pb.set_style(
            ProgressStyle::with_template(
                "{prefix:>12} [{bar:40}] {pos}/{len} frames {elapsed_precise} (eta {eta})",
            )
            .expect("static template")
            .progress_chars("=> "),
        );
        pb.set_prefix(what.to_string());
        pb
    }

    /// Runs every pass; writes pictures, grids and `metrics.json` into `out`
    /// (created if missing) and returns the report. `truth` enables scoring.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Empty`] if `frames` has no frame; the error of
    /// [`FrameSource::load_frame`](crate::FrameSource::load_frame) or
    /// [`PipelineError::BadFrame`] if a frame cannot be loaded or observed;
    /// [`PipelineError::Bgmap`], [`PipelineError::Grid`],
    /// [`PipelineError::Eval`] or [`PipelineError::Track`] if a map, grid,
    /// scoring or tracking step fails (a grid or the truth off the lattice, a
    /// bad ROI); [`PipelineError::Io`] or [`PipelineError::Grid`] if `out` or
    /// an output file cannot be written.
    pub fn run(
        &self,
        frames: &dyn FrameSource,
        truth: Option<&Truth<'_>>,
        out: &Path,
    ) -> Result<Report, PipelineError> {
        let cfg = &self.config;
        let n = frames.frame_count();
        if n == 0 {
            return Err(PipelineError::Empty("the source has no frame".into()));
        }
        let outputs = Outputs::create(out, &cfg.output)?;
        let t_all = Instant::now();

        // Pass 1: observations, fused per frame; map size from their extents.
        let t = Instant::now();
        let pb = self.bar(n, "observe");
        let observed = observe_all(cfg, frames, &pb, Some(out))?;
        pb.finish_and_clear();
        let observe_s = t.elapsed().as_secs_f64();

        // Pass 2: accumulation of runs → background map.
        let t = Instant::now();
        let pb = self.bar(n, "accumulate");
        let (map, seen) = accumulate(cfg, &observed, &pb)?;
        pb.finish_and_clear();
        let accumulate_s = t.elapsed().as_secs_f64();

        // Pass 3: final grids (map-priority fusion), objects and scores per filter mode.
        let t = Instant::now();
        let protocol = protocol(cfg, truth)?;
        let map_geometry = *map.geometry();
        let roi_window = filter_window(cfg, &map_geometry, &protocol)?;
        let dbscan = Dbscan {
            eps: cfg.eval.dbscan_eps,
            min_points: cfg.eval.dbscan_min_points,
        };
        let visibility = visibility(&observed, frames);
        let final_passes = |map: &MapGrid| -> Result<_, PipelineError> {
            let fusion = MapFusion::new(map);
            let mut filters = Vec::new();
            let mut object_level = None;
            for (i, mode) in cfg.filter_modes().into_iter().enumerate() {
                let pb = self.bar(n, &format!("final {}", mode_name(mode)));
                let pass = FinalPass {
                    cfg,
                    observed: &observed,
                    map,
                    fusion: &fusion,
                    protocol: &protocol,
                    roi_window,
                    dbscan,
                    truth,
                    frames,
                    visibility: visibility.as_ref(),
                    outputs: if i == 0 { Some(&outputs) } else { None },
                };
                let (scores, tracked) = pass.run(mode, &pb)?;
                pb.finish_and_clear();
                filters.push(scores);
                if tracked.is_some() {
                    object_level = tracked;
                }
            }
            Ok((filters, object_level))
        };
        let (mut filters, mut object_level) = final_passes(&map)?;

        // Static objects: the map's S clusters, split into single objects by
        // the object level (or the plain clusters without it).
        let static_boxes: Vec<StaticBox> = if cfg.track.enabled {
            static_objects(&map, dbscan, &cfg.track.priors)?
        } else {
            extract_objects(&map, is_static, dbscan)?
                .into_iter()
                .map(|o| {
                    let e = o.extent;
                    StaticBox {
                        object: o,
                        obox: OrientedBox::new(
                            (e.min_x + e.max_x) / 2.0,
                            (e.min_y + e.max_y) / 2.0,
                            0.0,
                            e.max_x - e.min_x,
                            e.max_y - e.min_y,
                        ),
                    }
                })
                .collect()
        };
        // Static objects whose centre travelling tracks covered were traffic:
        // not reported, and their S cells become {P, S} in the map written and
        // scored. The final grids read the map, so when some were traffic,
        // pass 3 runs once more on the corrected map (its tracks and scores
        // replace the first run's; the static objects stay as decided here).
        let mut map = map;
        let static_boxes = match &object_level {
            Some(ol) if cfg.track.traffic_min_frames > 0 => {
                let mut traffic =
                    occupied_by_traffic(&static_boxes, &ol.tracks, cfg.track.traffic_min_frames)
                        .into_iter();
                let (was_traffic, kept): (Vec<StaticBox>, Vec<StaticBox>) = static_boxes
                    .into_iter()
                    .partition(|_| traffic.next().unwrap_or(false));
                if !was_traffic.is_empty() {
                    demote_traffic(&mut map, &was_traffic);
                    (filters, object_level) = final_passes(&map)?;
                }
                kept
            }
            _ => static_boxes,
        };
        let final_s = t.elapsed().as_secs_f64();

        // The object level: smoothed tracks, scored, written and drawn.
        let tracks = match &object_level {
            Some(ol) => {
                let scored: Vec<usize> = (0..n).filter(|&k| observed.fused[k].is_some()).collect();
                outputs.tracks(&ol.tracks, frames)?;
                for p in &ol.pictures {
                    outputs.evaluation_picture(
                        p.frame,
                        frames.frame_time(p.frame),
                        &p.grid,
                        &p.objects,
                        ol.tracks.at(p.frame),
                        &p.truth,
                        &p.ignored,
                        protocol.gate,
                    )?;
                }
                Some(crate::track_scoring::score_tracks(
                    cfg,
                    &protocol,
                    truth,
                    frames,
                    &ol.tracks,
                    visibility.as_ref(),
                    &scored,
                    roi_window,
                )?)
            }
            None => None,
        };

        // Scored at the boxes' centres when the object level fitted them
        // (a parked car seen from one side has its cells' mean off centre).
        let statics: Vec<Object> = static_boxes
            .iter()
            .map(|s| match cfg.track.enabled {
                true => Object {
                    x: s.obox.x,
                    y: s.obox.y,
                    ..s.object
                },
                false => s.object,
            })
            .collect();
        let static_scores = match truth {
            Some(tr) => Some(crate::scoring::score_statics(
                &protocol, &statics, tr, frames,
            )?),
            None => None,
        };
        let (map_cells, map_cells_observed) = match truth.and_then(|tr| tr.raster.as_ref()) {
            Some(raster) => {
                let ov = Lattice::new(cfg.resolution)?.overlap(&map_geometry, &roi_window)?;
                let (all, observed) = crate::scoring::score_map(
                    &map.window(ov.in_a)?,
                    &seen.window(ov.in_a)?,
                    raster,
                    frames,
                )?;
                (Some(all), Some(observed))
            }
            None => (None, None),
        };
        outputs.background_map(&map)?;
        outputs.static_objects(&static_boxes)?;
        if let Some(tr) = truth.and_then(|t| t.raster.as_ref()) {
            let mid = frames.frame_time(n / 2);
            outputs.truth_picture(&tr(&map_geometry, mid), "truth_mid.png")?;
        }

        let report = Report {
            frames: n,
            sources: frames.sources().iter().map(|s| s.name.clone()).collect(),
            scans: observed.scans,
            points: observed.points,
            skipped: observed.skipped.clone(),
            warnings: run_warnings(cfg, frames, n, &observed.stalled),
            unassigned_scans: frames.unassigned_scans(),
            map_geometry,
            map_counts: crate::report::map_counts(&map),
            times: PassTimes {
                observe_s,
                accumulate_s,
                final_s,
                total_s: t_all.elapsed().as_secs_f64(),
            },
            peak_rss_bytes: crate::memory::peak_rss_bytes(),
            static_objects: static_scores,
            static_object_count: statics.len(),
            map_cells,
            map_cells_observed,
            filters,
            tracks,
            config: cfg.clone(),
        };
        outputs.metrics(&report)?;
        Ok(report)
    }
}

/// Returns on labelled instances per frame (the scans' instance ids), for the
/// observable-truth protocol; `None` when no scan carries instance labels.
fn visibility(observed: &Observed, frames: &dyn FrameSource) -> Option<Visibility> {
    if observed
        .fused
        .iter()
        .flatten()
        .all(|f| f.returns.is_empty())
    {
        return None;
    }
    let times = (0..frames.frame_count())
        .map(|k| frames.frame_time(k))
        .collect();
    let mut v = Visibility::new(times);
    for (k, f) in observed.fused.iter().enumerate() {
        for &(id, _, n) in f.iter().flat_map(|f| &f.returns) {
            v.add(k, id, n as u64);
        }
    }
    Some(v)
}

fn mode_name(m: FilterMode) -> &'static str {
    match m {
        FilterMode::Off => "off",
        FilterMode::Forward => "forward",
        FilterMode::ForwardBackward => "fwd+bwd",
    }
}

/// The source's own warnings, and a run too short for any cell to become passable.
fn run_warnings(
    cfg: &PipelineConfig,
    frames: &dyn FrameSource,
    n: usize,
    stalled: &[String],
) -> Vec<String> {
    let mut w = frames.warnings();
    w.extend_from_slice(stalled);
    // One fused observation per frame: a run of n frames has runs of at most n.
    if (n as u64) < u64::from(cfg.map.t_f) {
        w.push(format!(
            "{n} frames, fewer than t_f = {}: no cell can become passable, so no dynamic \
             object can be found (lower [map] t_f or record longer)",
            cfg.map.t_f
        ));
    }
    w
}

/// Pass 2: the background map, and which of its cells were observed at least once.
fn accumulate(
    cfg: &PipelineConfig,
    observed: &Observed,
    pb: &ProgressBar,
) -> Result<(MapGrid, Raster<bool>), PipelineError> {
    let mut acc = RunAccumulator::new(observed.map_geometry, cfg.map)?;
    observed.for_each(|_, l| {
        acc.add(as_observation(&l.fused.grid))?;
        pb.inc(1);
        Ok(())
    })?;
    let mut seen = Raster::filled(*acc.geometry(), false);
    for (s, c) in seen.cells_mut().iter_mut().zip(acc.cells()) {
        *s = RunKind::ALL.iter().any(|&k| c.longest(k) > 0);
    }
    Ok((
        cogrid_bgmap::uncertain_borders(&acc.classify(), cfg.map_border_cells),
        seen,
    ))
}

fn protocol(cfg: &PipelineConfig, truth: Option<&Truth<'_>>) -> Result<Protocol, PipelineError> {
    let gate = Gate {
        distance: cfg.eval.gate,
        inclusive: cfg.eval.gate_inclusive,
    };
    gate.validate()?;
    Ok(Protocol {
        roi: truth.and_then(|t| t.roi.clone()),
        roi_mode: if cfg.eval.roi_objects_only {
            RoiMode::ObjectsOnly
        } else {
            RoiMode::Both
        },
        gate,
    })
}

/// The window the temporal filter and the cell scores run on: the ROI's bounding box (snapped),
/// inside the map, or the whole map without an ROI. Filtering outside the
/// region scored would only cost time.
fn filter_window(
    cfg: &PipelineConfig,
    map: &GridGeometry,
    protocol: &Protocol,
) -> Result<GridGeometry, PipelineError> {
    let Some(roi) = &protocol.roi else {
        return Ok(*map);
    };
    let m = map.extent();
    let roi_box = Extent::from_points(roi.polygon().iter().copied());
    let Some(e) = roi_box.and_then(|e| e.intersection(&m)) else {
        return Ok(*map);
    };
    Ok(Lattice::new(cfg.resolution)?.covering(&e)?)
}

/// What pass 3 reads, for one filter mode after another.
struct FinalPass<'a, 't> {
    cfg: &'a PipelineConfig,
    observed: &'a Observed,
    map: &'a MapGrid,
    fusion: &'a MapFusion,
    protocol: &'a Protocol,
    roi_window: GridGeometry,
    dbscan: Dbscan,
    truth: Option<&'a Truth<'t>>,
    frames: &'a dyn FrameSource,
    visibility: Option<&'a Visibility>,
    /// Set for the configured mode: it writes the outputs and runs the object level.
    outputs: Option<&'a Outputs>,
}

/// An evaluation picture waiting for the smoothed tracks.
struct Picture {
    frame: usize,
    grid: CategoricalGrid,
    objects: Vec<Object>,
    truth: Vec<cogrid_eval::truth::TruthBox>,
    ignored: Vec<cogrid_eval::truth::TruthBox>,
}

/// The object level of the configured mode: its tracks and the pictures to draw with them.
struct ObjectLevel {
    tracks: Tracks,
    pictures: Vec<Picture>,
}

impl FinalPass<'_, '_> {
    fn run(
        &self,
        mode: FilterMode,
        pb: &ProgressBar,
    ) -> Result<(FilterScores, Option<ObjectLevel>), PipelineError> {
        let FinalPass {
            cfg,
            observed,
            map,
            fusion,
            protocol,
            roi_window,
            dbscan,
            truth,
            frames,
            visibility,
            outputs,
        } = *self;
        let mut scorer = crate::scoring::FrameScorer::new(
            protocol,
            truth,
            frames,
            cfg.eval.cell_score_every,
            roi_window,
        )?
        .with_observable(
            visibility,
            cfg.eval.observable_min_returns,
            cfg.track.bridge_max_s,
        )?;
        let mut sheet = crate::outputs::Sheet::default();
        let mut tracker = ObjectTracker::new(protocol.gate);
        let mut objects_tracker = match (outputs, cfg.track.enabled) {
            (Some(_), true) => Some(Tracker::new(&cfg.track)?),
            _ => None,
        };
        let mut pictures = Vec::new();
        let mut masks = match outputs {
            Some(_) => Some(crate::masks::MaskWriter::new(roi_window)?),
            None => None,
        };
        let mut all_objects: Vec<TrackedObject> = Vec::new();
        let mut per_frame =
            |k: usize, final_grid: FinalGrid<'_>, l: &Loaded<'_>| -> Result<(), PipelineError> {
                let objects: Vec<Object> = match &final_grid {
                    FinalGrid::Categorical(g) => extract_objects(g, is_dynamic, dbscan)?,
                    FinalGrid::Dense(g) => extract_objects(g, is_mostly_dynamic, dbscan)?,
                    FinalGrid::Decided(_, dynamic) => extract_objects(dynamic, |&d| d, dbscan)?,
                };
                let tracked = tracker.step(k, &objects)?;
                let cat = final_grid.decided();
                scorer.add(k, &tracked, Some(&cat))?;
                if let Some(t) = objects_tracker.as_mut() {
                    t.step(&FrameInput {
                        frame: k,
                        time: frames.frame_time(k),
                        grid: &cat,
                        evidence: &l.evidence,
                        known: &l.frame.known,
                    })?;
                }
                if let Some(m) = masks.as_mut() {
                    match &l.fused.grid {
                        ObservationGrid::Categorical(g) => m.add(k, g, &cat)?,
                        ObservationGrid::Dense(g) => {
                            m.add(k, &cogrid_grid::decision::decisions(g), &cat)?
                        }
                    }
                }
                if let Some(out) = outputs {
                    all_objects.extend_from_slice(&tracked);
                    if cfg.output.frames.contains(&k) {
                        let ov =
                            Lattice::new(cfg.resolution)?.overlap(cat.geometry(), &roi_window)?;
                        let (truth, ignored) = scorer.truth_of(k).unwrap_or_default();
                        pictures.push(Picture {
                            frame: k,
                            grid: cat.window(ov.in_a)?,
                            objects: objects.clone(),
                            truth,
                            ignored,
                        });
                    }
                    out.frame_pictures(
                        k,
                        l.frame.conjunctive.as_ref().unwrap_or(&l.fused),
                        &cat,
                        &mut sheet,
                    )?;
                }
                pb.inc(1);
                Ok(())
            };
        match mode {
            FilterMode::Off => {
                let mut buf = Raster::filled(*fusion.geometry(), FocalSet::EMPTY);
                observed.for_each(|k, l| match &l.fused.grid {
                    ObservationGrid::Categorical(g) => {
                        fusion.fuse_categorical_into(g, &mut buf)?;
                        per_frame(k, FinalGrid::Categorical(&buf), l)
                    }
                    ObservationGrid::Dense(g) => {
                        let m = fusion.fuse_mass(g)?;
                        per_frame(k, FinalGrid::Dense(&m), l)
                    }
                })?;
            }
            FilterMode::Forward | FilterMode::ForwardBackward => {
                // The filter and its final grids run on the ROI's window of the map.
                let ov = Lattice::new(cfg.resolution)?.overlap(fusion.geometry(), &roi_window)?;
                let wmap = map.window(ov.in_a)?;
                let wfusion = MapFusion::new(&wmap);
                let window = *wmap.geometry();
                let params = FilterParams { mode, ..cfg.filter };
                let vacuous = CategoricalGrid::filled(
                    GridGeometry {
                        width: 1,
                        height: 1,
                        ..window
                    },
                    FocalSet::THETA,
                );
                // The frame read last: the filter asks for frame t just before it emits t.
                let last: std::cell::RefCell<Option<(usize, Arc<Loaded<'_>>)>> = Default::default();
                let load = |k: usize| -> Result<Option<Arc<Loaded<'_>>>, PipelineError> {
                    if let Some((j, l)) = last.borrow().as_ref() {
                        if *j == k {
                            return Ok(Some(l.clone()));
                        }
                    }
                    let l = observed.load(k)?.map(Arc::new);
                    if let Some(l) = &l {
                        *last.borrow_mut() = Some((k, l.clone()));
                    }
                    Ok(l)
                };
                // Decisions and "mostly dynamic" flags of each final grid, without the dense grid.
                let mut decided = CategoricalGrid::filled(window, FocalSet::THETA);
                let mut dynamic = Raster::filled(window, false);
                filter_sequence_spilled(
                    window,
                    &params,
                    observed.fused.len(),
                    observed.spill_dir(),
                    |k| Ok::<_, PipelineError>(ObsRef(load(k)?, &vacuous)),
                    |k, state| -> Result<(), PipelineError> {
                        let Some(l) = load(k)? else {
                            return Ok(());
                        };
                        wfusion.fuse_decide_into(state, &mut decided, &mut dynamic)?;
                        per_frame(k, FinalGrid::Decided(&decided, &dynamic), &l)
                    },
                )?;
            }
        }
        if let (Some(out), Some(m)) = (outputs, masks) {
            m.finish(out.dir())?;
        }
        if let Some(out) = outputs {
            out.contact_sheet(&sheet)?;
            out.dynamic_objects(&all_objects, frames)?;
        }
        let scores = scorer.finish(mode)?;
        let level = match objects_tracker {
            Some(t) => Some(ObjectLevel {
                tracks: t.finish()?,
                pictures,
            }),
            None => {
                // Without the object level the pictures show the clusters only.
                if let Some(out) = outputs {
                    for p in &pictures {
                        out.evaluation_picture(
                            p.frame,
                            frames.frame_time(p.frame),
                            &p.grid,
                            &p.objects,
                            &[],
                            &p.truth,
                            &p.ignored,
                            protocol.gate,
                        )?;
                    }
                }
                None
            }
        };
        Ok((scores, level))
    }
}

/// A final grid: binary, dense, or already decided (with its "mostly dynamic" flags).
enum FinalGrid<'a> {
    Categorical(&'a CategoricalGrid),
    Dense(&'a cogrid_grid::MassGrid),
    Decided(&'a CategoricalGrid, &'a Raster<bool>),
}

impl FinalGrid<'_> {
    fn decided(&self) -> std::borrow::Cow<'_, CategoricalGrid> {
        match self {
            FinalGrid::Categorical(g) | FinalGrid::Decided(g, _) => std::borrow::Cow::Borrowed(*g),
            FinalGrid::Dense(g) => std::borrow::Cow::Owned(cogrid_grid::decision::decisions(g)),
        }
    }
}

/// An observation grid of either kind as a bgmap observation.
fn as_observation(g: &ObservationGrid) -> &dyn cogrid_bgmap::Observation {
    match g {
        ObservationGrid::Categorical(g) => g,
        ObservationGrid::Dense(g) => g,
    }
}

/// A frame's fused observation as a bgmap observation (vacuous when skipped).
struct ObsRef<'a>(Option<Arc<Loaded<'a>>>, &'a CategoricalGrid);

impl ObsRef<'_> {
    fn inner(&self) -> &dyn cogrid_bgmap::Observation {
        match &self.0 {
            Some(l) => as_observation(&l.fused.grid),
            None => self.1,
        }
    }
}

impl cogrid_bgmap::Observation for ObsRef<'_> {
    fn geometry(&self) -> &GridGeometry {
        self.inner().geometry()
    }
    fn categories(&self, row: usize, col: usize, out: &mut [cogrid_bgmap::Category]) {
        self.inner().categories(row, col, out)
    }
    fn masses(&self, row: usize, col: usize, out: &mut [cogrid_dst_core::Mass]) {
        self.inner().masses(row, col, out)
    }
    fn sets(&self, row: usize, col: usize, out: &mut [FocalSet]) -> bool {
        // Forwarded, so binary observations keep bgmap's binary fast paths.
        self.inner().sets(row, col, out)
    }
}
