//! Ground truth for scoring: road-user boxes per frame, static objects, the
//! region of interest, and (simulated runs) a per-cell truth raster.

use std::path::Path;

use cogrid_eval::interpolate::interpolate_times;
use cogrid_eval::truth::{TruthBox, TruthSequence};
use cogrid_eval::Roi;
use cogrid_grid::{GridGeometry, Raster};

use crate::PipelineError;

/// Which boxes stand for the truth of a frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TruthBoxes {
    /// Key-frame boxes interpolated to every frame (the paper's protocol: a
    /// human draws key frames). Default.
    #[default]
    Keyframes,
    /// Every frame's exact boxes (simulated runs).
    Exact,
}

/// A per-cell truth raster maker: `(geometry, time) → codes` (0 unknown, 1
/// passable, 2 immovable, 3 static, 4 dynamic).
pub type RasterFn<'a> = Box<dyn Fn(&GridGeometry, f64) -> Raster<u8> + Sync + 'a>;

/// The truth the pipeline scores against.
pub struct Truth<'a> {
    /// Road users per frame (dynamic objects: every road user, stopped or moving).
    pub road_users: TruthSequence,
    /// Static objects (parked cars): centre and presence interval (s).
    pub statics: Vec<StaticTruth>,
    /// Region of interest, if any.
    pub roi: Option<Roi>,
    /// Per-cell truth, if known.
    pub raster: Option<RasterFn<'a>>,
    /// The time interval (s) the road-user boxes cover: frames outside it
    /// have no truth (nothing to interpolate from) and are not scored.
    /// `None`: every frame.
    pub span: Option<[f64; 2]>,
}

/// The time interval covered by `boxes` (`None` without a box).
fn span_of(boxes: &[TruthBox]) -> Option<[f64; 2]> {
    let lo = boxes.iter().map(|b| b.time).fold(f64::INFINITY, f64::min);
    let hi = boxes
        .iter()
        .map(|b| b.time)
        .fold(f64::NEG_INFINITY, f64::max);
    (lo <= hi).then_some([lo, hi])
}

/// A static object of the truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticTruth {
    /// Centre (ENU m).
    pub center: [f64; 2],
    /// Present from (s).
    pub from: f64,
    /// Present until (s, exclusive).
    pub to: f64,
}

impl From<&cogrid_sim::StaticObject> for StaticTruth {
    fn from(s: &cogrid_sim::StaticObject) -> Self {
        StaticTruth {
            center: [s.x, s.y],
            from: s.present_from,
            to: s.present_to,
        }
    }
}

fn sim_box(frame: usize, time: f64, b: &cogrid_sim::TruthBox) -> TruthBox {
    TruthBox {
        frame: frame as u64,
        time,
        id: b.id as u64,
        class: b.class.clone(),
        x: b.x,
        y: b.y,
        heading: b.heading,
        length: b.length,
        width: b.width,
        moving: b.moving,
    }
}

impl<'a> Truth<'a> {
    /// The truth of a simulated run, straight from the simulator.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Eval`] if the simulator's boxes cannot be interpolated
    /// to its frames or its ROI is not a valid polygon.
    #[allow(
        clippy::missing_panics_doc,
        reason = "the simulator's truth raster has width × height codes"
    )]
    pub fn from_sim(
        sim: &'a cogrid_sim::Simulator,
        which: TruthBoxes,
    ) -> Result<Self, PipelineError> {
        let n = sim.frame_count();
        let frames: Vec<(u64, f64)> = (0..n).map(|k| (k as u64, sim.frame_time(k))).collect();
        let mut span = None;
        let road_users = match which {
            TruthBoxes::Keyframes => {
                let keyframes = sim.keyframes();
                if let (Some(a), Some(b)) = (keyframes.first(), keyframes.last()) {
                    span = Some([a.time, b.time]);
                }
                let keys: Vec<TruthBox> = keyframes
                    .iter()
                    .flat_map(|f| f.boxes.iter().map(move |b| sim_box(f.frame, f.time, b)))
                    .collect();
                interpolate_times(&keys, &frames)?
            }
            TruthBoxes::Exact => TruthSequence::from_boxes((0..n).flat_map(|k| {
                let t = sim.truth(k);
                t.boxes
                    .iter()
                    .map(|b| sim_box(k, t.time, b))
                    .collect::<Vec<_>>()
            }))?,
        };
        let statics = sim.static_objects().iter().map(StaticTruth::from).collect();
        let roi = Some(Roi::new(sim.roi().to_vec())?);
        let raster: RasterFn<'a> = Box::new(move |g: &GridGeometry, t: f64| {
            let codes =
                sim.truth_raster(g.origin_x, g.origin_y, g.resolution, g.width, g.height, t);
            Raster::from_vec(*g, codes).expect("the simulator returns width × height codes")
        });
        Ok(Truth {
            road_users,
            statics,
            roi,
            raster: Some(raster),
            span,
        })
    }

    /// The truth folder of a recording (`truth/keyframes.csv` or `boxes.csv`,
    /// `roi.json`, `static_objects.csv`; each optional), interpolated to `frames`.
    ///
    /// # Errors
    ///
    /// [`PipelineError::Eval`] if a boxes file or `roi.json` cannot be read or
    /// is malformed, or the boxes cannot be interpolated to `frames`;
    /// [`PipelineError::Sim`] if `static_objects.csv` cannot be read or is
    /// malformed.
    pub fn from_dir(
        dir: &Path,
        frames: &[(u64, f64)],
        which: TruthBoxes,
    ) -> Result<Self, PipelineError> {
        let keyframes = dir.join("keyframes.csv");
        let boxes = dir.join("boxes.csv");
        let given = match which {
            TruthBoxes::Keyframes if keyframes.exists() => cogrid_eval::truth::read(&keyframes)?,
            _ if boxes.exists() => cogrid_eval::truth::read(&boxes)?,
            _ => Vec::new(),
        };
        let span = span_of(&given);
        let road_users = interpolate_times(&given, frames)?;
        let roi_path = dir.join("roi.json");
        let roi = if roi_path.exists() {
            Some(Roi::read(&roi_path)?)
        } else {
            None
        };
        let statics_path = dir.join("static_objects.csv");
        let statics = if statics_path.exists() {
            cogrid_sim::read_static_objects_csv(&statics_path)?
                .iter()
                .map(StaticTruth::from)
                .collect()
        } else {
            Vec::new()
        };
        Ok(Truth {
            road_users,
            statics,
            roi,
            raster: None,
            span,
        })
    }
}
