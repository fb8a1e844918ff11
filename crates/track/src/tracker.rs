//! The online half of the object level: per frame, measurements (split where
//! the tracks' predictions claim different parts of a cluster), gated
//! assignment to the tracks' predictions (eval's Hungarian), births after M of
//! N frames, deaths after a gap longer than the bridgeable one. Every track
//! keeps what it measured; [`Tracker::finish`] smooths it offline.

use cogrid_dst_core::FocalSet;
use cogrid_eval::{assign_costs, Dbscan};
use cogrid_grid::CategoricalGrid;

use crate::boxfit::wrap_angle;
use crate::measure::{
    ambiguous_cells, clusters, dynamic_cells, evidence_of, split_along, Measurement,
};
use crate::motion::{ConstantVelocity, Filter, Measurement as Fix};
use crate::output::{ObjectClass, Tracks};
use crate::segments::split_oversized;
use crate::smooth::{smooth_tracks, KnownTrack, Measured, TrackHistory};
use crate::{FrameInput, OrientedBox, TrackConfig, TrackError};

/// The fastest a group of pedestrians walks (m/s): faster tracks are never split as groups.
const WALKING_TOP_SPEED: f64 = 2.5;

/// A standing line of cells shorter than this (m) may be people side by side;
/// longer ones are a vehicle's side.
const STANDING_GROUP_MAX: f64 = 3.0;

/// People standing side by side are cut only at gaps wider than this many
/// cells (a continuous surface has none wider than one cell).
const GROUP_GAP_CELLS: f64 = 1.25;

/// Measurements after which a track's velocity counts for its top speed.
const SETTLED_MEASUREMENTS: usize = 10;

/// A candidate object: its cells, the track claiming it, its box if fitted.
type Part = (Vec<[f64; 2]>, Option<usize>, Option<OrientedBox>);

/// Measured extents a track keeps for its size (the latest ones).
const SIZE_HISTORY: usize = 200;

/// A track while it is alive.
struct Live {
    history: TrackHistory,
    filter: Filter<ConstantVelocity>,
    confirmed: bool,
    /// Frames (indices into the tracker's frames) since birth, and measured ones among them.
    born: usize,
    measured: usize,
    last_time: f64,
    heading: f64,
    /// Fitted extents along and across the heading, one pair per measurement.
    lengths: Vec<f64>,
    widths: Vec<f64>,
    top_speed: f64,
    /// Split from a group: the next measurement starts a new size.
    resized: bool,
}

/// Weak continuation needs a track that has travelled this far (m) from its
/// first measurement: a phantom standing on a parked car jitters, it does not travel.
const WEAK_MIN_TRAVEL: f64 = 3.0;

/// The multi-object tracker: feed it every frame in time order with
/// [`Tracker::step`], then [`Tracker::finish`] for the smoothed tracks.
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// use cogrid_track::{FrameInput, TrackConfig, Tracker};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 200, 100).unwrap();
/// let mut tracker = Tracker::new(&TrackConfig::default()).unwrap();
/// for k in 0..20 {
///     // a 1 m × 0.6 m blob of D cells moving east at 1 m/s
///     let mut grid = CategoricalGrid::filled(g, FocalSet::F);
///     let c0 = 20 + k / 2;
///     for c in c0..c0 + 5 {
///         for r in 40..43 {
///             grid[(c, r)] = FocalSet::D;
///         }
///     }
///     let input = FrameInput { frame: k, time: k as f64 * 0.1, grid: &grid, evidence: &[], known: &[] };
///     tracker.step(&input).unwrap();
/// }
/// let tracks = tracker.finish().unwrap();
/// assert_eq!(tracks.tracks, 1);
/// assert_eq!(tracks.rows.len(), 20);
/// assert!((tracks.rows[19].velocity[0] - 1.0).abs() < 0.2);
/// ```
pub struct Tracker {
    cfg: TrackConfig,
    frames: Vec<(usize, f64)>,
    live: Vec<Live>,
    done: Vec<TrackHistory>,
    known: Vec<KnownTrack>,
    next_id: u64,
}

impl Tracker {
    /// A tracker for `cfg`.
    ///
    /// # Errors
    ///
    /// [`TrackError::InvalidParameter`] on an invalid configuration
    /// ([`TrackConfig::validate`]).
    pub fn new(cfg: &TrackConfig) -> Result<Self, TrackError> {
        cfg.validate()?;
        Ok(Tracker {
            cfg: cfg.clone(),
            frames: Vec::new(),
            live: Vec::new(),
            done: Vec::new(),
            known: Vec::new(),
            next_id: 1,
        })
    }

    fn new_id(&mut self) -> u64 {
        let id = self.next_id;
        self.next_id += 1;
        id
    }

    /// The size `[length, width]` (m) a track has now: the 90th percentile of
    /// what it measured per axis, or the class prior on an axis it has not
    /// seen to at least ¾ of the prior.
    fn size_of(&self, t: &Live) -> [f64; 2] {
        track_size(&t.lengths, &t.widths, t.top_speed, &self.cfg)
    }

    /// Reads one frame. Frames must come in increasing time.
    ///
    /// # Errors
    ///
    /// [`TrackError::FrameOrder`] if the frame's time is not after the previous
    /// one, [`TrackError::NonFinite`] on a non-finite input, [`TrackError::Eval`] or
    /// [`TrackError::Motion`] from the clustering or a track's filter.
    #[allow(
        clippy::missing_panics_doc,
        reason = "the `expect` reads a pair the gated assignment allowed"
    )]
    pub fn step(&mut self, input: &FrameInput<'_>) -> Result<(), TrackError> {
        if !input.time.is_finite() {
            return Err(TrackError::NonFinite {
                frame: input.frame,
                what: format!("time {}", input.time),
            });
        }
        if let Some(&(pf, pt)) = self.frames.last() {
            if input.time <= pt || input.frame <= pf {
                return Err(TrackError::FrameOrder {
                    frame: input.frame,
                    time: input.time,
                    previous: pf,
                    previous_time: pt,
                });
            }
        }
        let fi = self.frames.len();
        self.frames.push((input.frame, input.time));
        let g = *input.grid.geometry();
        let cells = dynamic_cells(input.grid);
        let centres: Vec<[f64; 2]> = cells
            .iter()
            .map(|&(c, r)| {
                let (x, y) = g.cell_center(c, r);
                [x, y]
            })
            .collect();
        let mut used = vec![false; cells.len()];
        self.known_objects(input, fi, &centres, &mut used)?;

        // Candidate objects: clusters of the cells no known object took.
        let free_idx: Vec<usize> = (0..cells.len()).filter(|&i| !used[i]).collect();
        let free_cells: Vec<(usize, usize)> = free_idx.iter().map(|&i| cells[i]).collect();
        let dbscan = Dbscan {
            eps: self.cfg.cluster_eps,
            min_points: self.cfg.cluster_min_points,
        };
        let groups: Vec<Vec<usize>> = clusters(&g, &free_cells, dbscan)?
            .into_iter()
            .map(|m| m.into_iter().map(|i| free_idx[i]).collect())
            .collect();

        // Predictions, and the parts of each cluster the tracks claim.
        let sizes: Vec<[f64; 2]> = self.live.iter().map(|t| self.size_of(t)).collect();
        let preds: Vec<OrientedBox> = self
            .live
            .iter()
            .zip(&sizes)
            .map(|(t, &[l, w])| {
                let p = t.filter.predicted_at(input.time);
                OrientedBox::new(p.position[0], p.position[1], t.heading, l, w)
            })
            .collect();
        let parts = self.claim(&groups, &centres, &preds, input.grid);
        let parts = self.split_parts(parts, input.time, g.resolution);

        let meas: Vec<(Measurement, Option<usize>)> = parts
            .into_iter()
            .filter_map(|(cells, owner, fit)| {
                Measurement::new(cells, fit, input).map(|m| (m, owner))
            })
            .collect();

        // Gated assignment of measurements to predictions.
        let anchored: Vec<Vec<Option<(crate::measure::Anchored, f64)>>> = self
            .live
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let size = sizes[i];
                let p = preds[i];
                let reach = self.cfg.gate + 0.5 * (p.length.hypot(p.width));
                meas.iter()
                    .map(|(m, owner)| {
                        if owner.is_some_and(|o| o != i) {
                            return None;
                        }
                        let far = (m.fit.x - p.x).hypot(m.fit.y - p.y)
                            > reach + 0.5 * m.fit.length.hypot(m.fit.width);
                        if far {
                            return None;
                        }
                        let a = m.anchor(t.heading, size);
                        let d = (a.centre[0] - p.x).hypot(a.centre[1] - p.y);
                        (d <= self.cfg.gate).then_some((a, d))
                    })
                    .collect()
            })
            .collect();
        let pairs = assign_costs(self.live.len(), meas.len(), |i, j| {
            anchored[i][j].map(|(_, d)| d)
        })?;
        let mut taken = vec![false; meas.len()];
        let mut updated = vec![false; self.live.len()];
        for &(i, j) in &pairs {
            taken[j] = true;
            updated[i] = true;
            let (a, _) = anchored[i][j].expect("assigned pairs are allowed");
            self.update(i, fi, input.time, &meas[j].0, a)?;
        }
        self.continue_weakly(
            input,
            fi,
            &centres,
            &used,
            &groups,
            &preds,
            &sizes,
            &mut updated,
        )?;
        // Misses, deaths and failed births.
        let mut keep = Vec::with_capacity(self.live.len());
        for (i, mut t) in std::mem::take(&mut self.live).into_iter().enumerate() {
            t.born += 1;
            let gap = input.time - t.last_time;
            let failed_birth = !t.confirmed && t.born >= self.cfg.birth_window;
            if !updated[i] && (gap > self.cfg.bridge_max_s + 1e-9 || failed_birth) {
                if t.confirmed {
                    self.done.push(t.history);
                }
                continue;
            }
            if failed_birth {
                // measured but still short of M in N: it never becomes a track
                continue;
            }
            keep.push(t);
        }
        self.live = keep;
        // Births.
        for (j, (m, _)) in meas.iter().enumerate() {
            if taken[j] {
                continue;
            }
            self.birth(fi, input.time, m)?;
        }
        Ok(())
    }

    /// Weak continuation (see [`TrackConfig::weak_min_speed`]): a moving
    /// confirmed track left without a measurement takes the ambiguous
    /// occupied cells and the unclustered D cells inside its predicted box
    /// (grown by `claim_margin`), when the box anchored on them stays within
    /// the gate.
    #[allow(clippy::too_many_arguments)]
    fn continue_weakly(
        &mut self,
        input: &FrameInput<'_>,
        fi: usize,
        centres: &[[f64; 2]],
        used: &[bool],
        groups: &[Vec<usize>],
        preds: &[OrientedBox],
        sizes: &[[f64; 2]],
        updated: &mut [bool],
    ) -> Result<(), TrackError> {
        let min_speed = self.cfg.weak_min_speed;
        let wanted: Vec<usize> = (0..self.live.len())
            .filter(|&i| !updated[i] && self.live[i].confirmed && min_speed >= 0.0)
            .filter(|&i| {
                let v = self.live[i].filter.predicted_at(input.time).velocity;
                v[0].hypot(v[1]) > min_speed && self.travelled(i) >= WEAK_MIN_TRAVEL
            })
            .collect();
        if wanted.is_empty() {
            return Ok(());
        }
        let mut clustered = vec![false; centres.len()];
        for &i in groups.iter().flatten() {
            clustered[i] = true;
        }
        let mut weak: Vec<[f64; 2]> = (0..centres.len())
            .filter(|&i| !used[i] && !clustered[i])
            .map(|i| centres[i])
            .collect();
        weak.extend(ambiguous_cells(input.grid));
        let margin = self.cfg.claim_margin;
        for i in wanted {
            let p = preds[i];
            // Only cells no other track's predicted box reaches: a part of
            // another object must not keep a phantom alive.
            let cells: Vec<[f64; 2]> = weak
                .iter()
                .copied()
                .filter(|c| p.distance_to(c[0], c[1]) <= margin)
                .filter(|c| {
                    preds
                        .iter()
                        .enumerate()
                        .all(|(k, q)| k == i || q.distance_to(c[0], c[1]) > margin)
                })
                .collect();
            if cells.is_empty() {
                continue;
            }
            let Some(m) = Measurement::new(cells, None, input) else {
                continue;
            };
            let a = m.anchor(self.live[i].heading, sizes[i]);
            if (a.centre[0] - p.x).hypot(a.centre[1] - p.y) <= self.cfg.gate {
                self.update(i, fi, input.time, &m, a)?;
                updated[i] = true;
            }
        }
        Ok(())
    }

    /// How far (m) the track's measured centre got from where it was first measured.
    fn travelled(&self, i: usize) -> f64 {
        let rows = &self.live[i].history.rows;
        match (rows.first(), rows.last()) {
            (Some(a), Some(b)) => (b.centre[0] - a.centre[0]).hypot(b.centre[1] - a.centre[1]),
            _ => 0.0,
        }
    }

    /// Claims the cells of the known objects (equipped vehicles), and records their rows.
    fn known_objects(
        &mut self,
        input: &FrameInput<'_>,
        fi: usize,
        centres: &[[f64; 2]],
        used: &mut [bool],
    ) -> Result<(), TrackError> {
        if !self.cfg.known_vehicles {
            return Ok(());
        }
        for k in input.known {
            let b = k.obox;
            if ![b.x, b.y, b.heading, b.length, b.width]
                .iter()
                .all(|v| v.is_finite())
            {
                return Err(TrackError::NonFinite {
                    frame: input.frame,
                    what: format!("box of known object {}", k.key),
                });
            }
            let grown = b.grow_faces(0.3, 0.3, 0.3, 0.3);
            let mut mine = Vec::new();
            for (i, c) in centres.iter().enumerate() {
                if !used[i] && grown.contains(c[0], c[1]) {
                    used[i] = true;
                    mine.push(*c);
                }
            }
            let (sources, hits) = evidence_of(&mine, input);
            let idx = match self.known.iter().position(|t| t.key == k.key) {
                Some(i) => i,
                None => {
                    let id = self.new_id();
                    self.known.push(KnownTrack {
                        key: k.key,
                        id,
                        rows: Vec::new(),
                    });
                    self.known.len() - 1
                }
            };
            self.known[idx].rows.push(Measured {
                frame: fi,
                obox: b,
                centre: [b.x, b.y],
                heading: b.heading,
                free: [1.0; 4],
                cells: mine.len(),
                sources,
                hits,
                touch: 0.0,
                resized: false,
            });
        }
        Ok(())
    }

    /// Splits the clusters by the tracks' predictions. The claimants of a
    /// cluster are the tracks with a cell within `claim_margin` of their
    /// predicted box; a claimant whose predicted box overlaps an older
    /// claimant's is a duplicate and claims nothing. One claimant takes the
    /// whole cluster; several split it, each cell going to the nearest
    /// predicted box, so two tracks are never fed one measurement. Returns
    /// `(cells, claiming track)` per part.
    fn claim(
        &self,
        groups: &[Vec<usize>],
        centres: &[[f64; 2]],
        preds: &[OrientedBox],
        grid: &CategoricalGrid,
    ) -> Vec<(Vec<[f64; 2]>, Option<usize>)> {
        let margin = self.cfg.claim_margin;
        let reach: Vec<f64> = preds
            .iter()
            .map(|p| 0.5 * p.length.hypot(p.width) + margin)
            .collect();
        // Older and confirmed tracks first.
        let rank = |t: usize| {
            let l = &self.live[t];
            (!l.confirmed, std::cmp::Reverse(l.measured), t)
        };
        let mut owned: Vec<Vec<[f64; 2]>> = vec![Vec::new(); preds.len()];
        let mut parts = Vec::new();
        let mut unclaimed: Vec<Vec<[f64; 2]>> = Vec::new();
        for group in groups {
            let n = group.len() as f64;
            let (mx, my) = group.iter().fold((0.0, 0.0), |(x, y), &i| {
                (x + centres[i][0] / n, y + centres[i][1] / n)
            });
            let rad = group
                .iter()
                .map(|&i| (centres[i][0] - mx).hypot(centres[i][1] - my))
                .fold(0.0, f64::max);
            let mut claimants: Vec<usize> = (0..preds.len())
                .filter(|&t| (preds[t].x - mx).hypot(preds[t].y - my) <= rad + reach[t])
                .filter(|&t| {
                    group
                        .iter()
                        .any(|&i| preds[t].distance_to(centres[i][0], centres[i][1]) <= margin)
                })
                .collect();
            claimants.sort_by_key(|&t| rank(t));
            let mut kept: Vec<usize> = Vec::with_capacity(claimants.len());
            for t in claimants {
                let dup = kept.iter().any(|&k| {
                    preds[k].contains(preds[t].x, preds[t].y)
                        || preds[t].contains(preds[k].x, preds[k].y)
                        || preds[k].iou(&preds[t]) > 0.05
                });
                if !dup {
                    kept.push(t);
                }
            }
            match kept.len() {
                0 => unclaimed.push(group.iter().map(|&i| centres[i]).collect()),
                1 => owned[kept[0]].extend(group.iter().map(|&i| centres[i])),
                _ => {
                    for &i in group {
                        let c = centres[i];
                        let best = kept
                            .iter()
                            .map(|&t| {
                                let d = preds[t].distance_to(c[0], c[1]);
                                let dc = (preds[t].x - c[0]).hypot(preds[t].y - c[1]);
                                (d, dc, t)
                            })
                            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)))
                            .expect("two claimants or more");
                        owned[best.2].push(c);
                    }
                }
            }
        }
        // Fragments of one object: a group no track reached joins the cells a
        // confirmed track claimed, or another such group, when they are
        // strips of one box (the track's, or a car's) with the gap between
        // them mostly not seen free (`one_object`). A car seen by sparse
        // beams comes as strips with unobserved roof between them; two
        // objects apart show free ground between them where the sensor sees it.
        if self.cfg.adopt_fragments {
            let car = self.cfg.priors.vehicle;
            let mut i = 0;
            while i < unclaimed.len() {
                let owner = (0..preds.len())
                    .filter(|&t| self.live[t].confirmed && !owned[t].is_empty())
                    .filter(|&t| {
                        let p = &preds[t];
                        let size = [p.length, p.width];
                        one_object(&owned[t], &unclaimed[i], p.heading, size, margin, grid)
                    })
                    .min_by_key(|&t| rank(t));
                if let Some(t) = owner {
                    let g = unclaimed.swap_remove(i);
                    owned[t].extend(g);
                    continue;
                }
                let other = (i + 1..unclaimed.len()).find(|&j| {
                    let heading = principal_heading(unclaimed[i].iter().chain(&unclaimed[j]));
                    one_object(&unclaimed[i], &unclaimed[j], heading, car, margin, grid)
                });
                match other {
                    Some(j) => {
                        let g = unclaimed.swap_remove(j);
                        unclaimed[i].extend(g);
                    }
                    None => i += 1,
                }
            }
        }
        parts.extend(unclaimed.into_iter().map(|g| (g, None)));
        for (t, cells) in owned.into_iter().enumerate() {
            if !cells.is_empty() {
                parts.push((cells, Some(t)));
            }
        }
        parts
    }

    /// Splits parts that hold several objects: a claimed part moving across
    /// its long axis (people walking abreast), and any part larger than the
    /// largest single object.
    fn split_parts(
        &mut self,
        parts: Vec<(Vec<[f64; 2]>, Option<usize>)>,
        time: f64,
        resolution: f64,
    ) -> Vec<Part> {
        let pr = self.cfg.priors;
        let mut out = Vec::with_capacity(parts.len());
        for (cells, owner) in parts {
            let Some(fit) = crate::boxfit::fit_box(&cells, 0.0, &crate::measure::FIT) else {
                continue;
            };
            let fit = fit.obox;
            let mut k = 1;
            let mut standing = false;
            let oversized = fit.length > pr.max_length || fit.width > pr.max_width;
            if oversized {
                k = 2;
            } else if let (true, Some(t)) = (self.cfg.split_groups, owner) {
                let tr = &self.live[t];
                let v = tr.filter.predicted_at(time).velocity;
                let speed = v[0].hypot(v[1]);
                // People walk; a vehicle is faster or was once seen vehicle-long.
                let walking =
                    tr.top_speed <= WALKING_TOP_SPEED && p90(&tr.lengths).unwrap_or(0.0) < 2.8;
                if tr.confirmed
                    && walking
                    && fit.width < pr.max_pedestrian_width
                    && fit.length > pr.max_pedestrian_width
                {
                    let across = wrap_angle(v[1].atan2(v[0]) - fit.heading).sin().abs();
                    let abreast =
                        speed > self.cfg.moving_speed && across > (60f64).to_radians().sin();
                    standing = speed <= self.cfg.moving_speed && fit.length < STANDING_GROUP_MAX;
                    if abreast || standing {
                        k = (fit.length / pr.max_pedestrian_width).ceil() as usize;
                    }
                }
            }
            if k <= 1 {
                out.push((cells, owner, Some(fit)));
                continue;
            }
            let pieces = if oversized {
                split_oversized(&cells, resolution, self.cfg.cluster_eps, &pr)
            } else {
                // Walking abreast is told by the motion; standing side by side
                // only by a gap the grid resolves.
                let min_gap = if standing {
                    resolution * GROUP_GAP_CELLS
                } else {
                    0.0
                };
                match split_along(&cells, fit.heading, k, min_gap) {
                    // every piece must be an object of its own, not a stray cell
                    Some(p) if p.iter().all(|q| q.len() >= self.cfg.cluster_min_points) => p,
                    _ => {
                        out.push((cells, owner, Some(fit)));
                        continue;
                    }
                }
            };
            // The owner keeps the piece nearest to its prediction; it restarts its size.
            let keep = owner.map(|t| {
                let p = self.live[t].filter.predicted_at(time).position;
                let mut best = (f64::INFINITY, 0);
                for (i, piece) in pieces.iter().enumerate() {
                    let n = piece.len() as f64;
                    let (x, y) = piece
                        .iter()
                        .fold((0.0, 0.0), |(x, y), c| (x + c[0] / n, y + c[1] / n));
                    let d = (x - p[0]).hypot(y - p[1]);
                    if d < best.0 {
                        best = (d, i);
                    }
                }
                let tr = &mut self.live[t];
                tr.lengths.clear();
                tr.widths.clear();
                tr.resized = true;
                best.1
            });
            for (i, piece) in pieces.into_iter().enumerate() {
                if piece.is_empty() {
                    continue;
                }
                let o = if keep == Some(i) { owner } else { None };
                out.push((piece, o, None));
            }
        }
        out
    }

    fn sigma(&self, grown: [f64; 2]) -> f64 {
        let s0 = self.cfg.measurement_sigma;
        (s0 * s0 + (0.25 * grown[0]).powi(2) + (0.25 * grown[1]).powi(2)).sqrt()
    }

    fn update(
        &mut self,
        i: usize,
        fi: usize,
        time: f64,
        m: &Measurement,
        a: crate::measure::Anchored,
    ) -> Result<(), TrackError> {
        let s = self.sigma(a.grown);
        let moving_speed = self.cfg.moving_speed;
        let t = &mut self.live[i];
        let fix = Fix {
            time,
            position: a.centre,
            cov: [[s * s, 0.0], [0.0, s * s]],
        };
        t.filter.update(&fix).map_err(|e| TrackError::Motion {
            track: t.history.id,
            source: e,
        })?;
        let st = t.filter.state();
        let speed = st.velocity[0].hypot(st.velocity[1]);
        // The top speed once the velocity has settled (a young track's
        // velocity still carries its first centres' jumps).
        if t.measured >= SETTLED_MEASUREMENTS {
            t.top_speed = t.top_speed.max(speed);
        }
        t.heading = if speed > moving_speed && t.measured >= 2 {
            st.velocity[1].atan2(st.velocity[0])
        } else {
            a.axis
        };
        if t.lengths.len() >= SIZE_HISTORY {
            t.lengths.remove(0);
            t.widths.remove(0);
        }
        t.lengths.push(a.dims[0]);
        t.widths.push(a.dims[1]);
        t.measured += 1;
        t.last_time = time;
        if t.measured >= self.cfg.birth_hits {
            t.confirmed = true;
        }
        t.history.rows.push(Measured {
            frame: fi,
            obox: m.fit,
            centre: a.centre,
            heading: t.heading,
            free: m.free,
            cells: m.cells.len(),
            sources: m.sources,
            hits: m.hits,
            touch: m.touch,
            resized: std::mem::take(&mut t.resized),
        });
        Ok(())
    }

    fn birth(&mut self, fi: usize, time: f64, m: &Measurement) -> Result<(), TrackError> {
        let id = self.new_id();
        let heading = m.fit.heading;
        let size = track_size(&[m.fit.length], &[m.fit.width], 0.0, &self.cfg);
        let a = m.anchor(heading, size);
        let s = self.sigma(a.grown);
        let fix = Fix {
            time,
            position: a.centre,
            cov: [[s * s, 0.0], [0.0, s * s]],
        };
        let filter = Filter::new(
            ConstantVelocity {
                accel_sigma: self.cfg.accel_sigma,
            },
            &fix,
            [0.0, 0.0],
            10.0,
        )
        .map_err(|e| TrackError::Motion {
            track: id,
            source: e,
        })?;
        let confirmed = self.cfg.birth_hits <= 1;
        self.live.push(Live {
            history: TrackHistory {
                id,
                rows: vec![Measured {
                    frame: fi,
                    obox: m.fit,
                    centre: a.centre,
                    heading,
                    free: m.free,
                    cells: m.cells.len(),
                    sources: m.sources,
                    hits: m.hits,
                    touch: m.touch,
                    resized: false,
                }],
            },
            filter,
            confirmed,
            born: 0,
            measured: 1,
            last_time: time,
            heading,
            lengths: vec![a.dims[0]],
            widths: vec![a.dims[1]],
            top_speed: 0.0,
            resized: false,
        });
        Ok(())
    }

    /// Ends every track and smooths them: see the module doc of `smooth`.
    ///
    /// # Errors
    ///
    /// [`TrackError::Motion`] if a track's smoothing fails.
    pub fn finish(mut self) -> Result<Tracks, TrackError> {
        for t in std::mem::take(&mut self.live) {
            if t.confirmed {
                self.done.push(t.history);
            }
        }
        smooth_tracks(&self.cfg, &self.frames, self.done, self.known)
    }
}

/// The 90th percentile of `v` (`None` when empty).
pub(crate) fn p90(v: &[f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    Some(s[((s.len() - 1) as f64 * 0.9).round() as usize])
}

/// A track's size from its measured extents and top speed (see [`Tracker`]'s `size_of`).
pub(crate) fn track_size(
    lengths: &[f64],
    widths: &[f64],
    top_speed: f64,
    cfg: &TrackConfig,
) -> [f64; 2] {
    let l = p90(lengths).unwrap_or(0.0);
    let w = p90(widths).unwrap_or(0.0);
    let class = ObjectClass::of(l, w, top_speed);
    let [pl, pw] = class.prior(&cfg.priors);
    let l = if l >= 0.75 * pl { l } else { pl };
    let w = if w >= 0.75 * pw { w } else { pw };
    [l.min(cfg.priors.max_length), w.min(cfg.priors.max_width)]
}

/// The heading (rad, from +x) of the principal axis of `cells`.
fn principal_heading<'a>(cells: impl Iterator<Item = &'a [f64; 2]> + Clone) -> f64 {
    let n = cells.clone().count().max(1) as f64;
    let (mx, my) = cells
        .clone()
        .fold((0.0, 0.0), |(x, y), c| (x + c[0] / n, y + c[1] / n));
    let (sxx, syy, sxy) = cells.fold((0.0, 0.0, 0.0), |(a, b, c), q| {
        let (dx, dy) = (q[0] - mx, q[1] - my);
        (a + dx * dx, b + dy * dy, c + dx * dy)
    });
    0.5 * (2.0 * sxy).atan2(sxx - syy)
}

/// `true` if the cells `a` and `b` are strips of one object: together they
/// fit in a box of `size` (`[length, width]`, grown by `margin`) along
/// `heading`; they lie apart along it, each spanning at least three
/// quarters of `size`'s width; and fewer than half of the cells of `grid`
/// in the gap between them (its boundary rows left out) are observed free.
fn one_object(
    a: &[[f64; 2]],
    b: &[[f64; 2]],
    heading: f64,
    size: [f64; 2],
    margin: f64,
    grid: &CategoricalGrid,
) -> bool {
    let g = grid.geometry();
    let (s, c) = heading.sin_cos();
    let uv = |q: [f64; 2]| [c * q[0] + s * q[1], -s * q[0] + c * q[1]];
    let range = |cells: &[[f64; 2]]| {
        cells.iter().fold(
            ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
            |(lo, hi), &q| {
                let p = uv(q);
                (
                    [lo[0].min(p[0]), lo[1].min(p[1])],
                    [hi[0].max(p[0]), hi[1].max(p[1])],
                )
            },
        )
    };
    let ((alo, ahi), (blo, bhi)) = (range(a), range(b));
    let lo = [alo[0].min(blo[0]), alo[1].min(blo[1])];
    let hi = [ahi[0].max(bhi[0]), ahi[1].max(bhi[1])];
    let r = g.resolution;
    if hi[0] - lo[0] + r > size[0] + margin || hi[1] - lo[1] + r > size[1] + margin {
        return false;
    }
    // Strips across one object: apart along its length, each spanning most
    // (three quarters) of the box's width. A cyclist or a person is no such
    // strip of a car, and neither is a car beside a cyclist.
    let k = 0;
    let width = |lo: [f64; 2], hi: [f64; 2]| hi[1] - lo[1] + r;
    let in_a_row = ahi[k] < blo[k] || bhi[k] < alo[k];
    if !in_a_row || 4.0 * width(alo, ahi) < 3.0 * size[1] || 4.0 * width(blo, bhi) < 3.0 * size[1] {
        return false;
    }
    let mut gap_lo = lo;
    let mut gap_hi = hi;
    (gap_lo[k], gap_hi[k]) = if ahi[k] < blo[k] {
        (ahi[k], blo[k])
    } else {
        (bhi[k], alo[k])
    };
    let half = 0.5 * r;
    // Cells strictly inside the gap, the union's boundary rows left out
    // (boundary cells are partly outside the object).
    let inside = |p: [f64; 2]| {
        (0..2).all(|j| {
            let pad = if j == k { half } else { half + r };
            p[j] > gap_lo[j] + pad && p[j] < gap_hi[j] - pad
        })
    };
    let corners = [
        [gap_lo[0], gap_lo[1]],
        [gap_lo[0], gap_hi[1]],
        [gap_hi[0], gap_lo[1]],
        [gap_hi[0], gap_hi[1]],
    ]
    .map(|[u, v]| [c * u - s * v, s * u + c * v]);
    let (mut xlo, mut xhi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in corners {
        for j in 0..2 {
            xlo[j] = xlo[j].min(q[j]);
            xhi[j] = xhi[j].max(q[j]);
        }
    }
    let (Some((c0, r0)), Some((c1, r1))) = (g.cell_of(xlo[0], xlo[1]), g.cell_of(xhi[0], xhi[1]))
    else {
        return false;
    };
    let (mut cells, mut free) = (0usize, 0usize);
    for row in r0.min(r1)..=r0.max(r1) {
        for col in c0.min(c1)..=c0.max(c1) {
            let (x, y) = g.cell_center(col, row);
            if inside(uv([x, y])) {
                cells += 1;
                free += usize::from(grid[(col, row)] == FocalSet::F);
            }
        }
    }
    // Two objects apart show free ground between them wherever the sensor
    // sees it; strips of one roof leave most of the gap unobserved.
    2 * free < cells
}
