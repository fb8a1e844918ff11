//! The streaming simulator: frame `k` on demand, all its scans computed in
//! parallel, with noisy and true poses and the frame's truth.

use glam::{Mat3, Vec3};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;
use rayon::prelude::*;

use cogrid_lidar::formats::recording::{parse_sensor_model, SourceInfo, VehicleBody};
use cogrid_lidar::{PointCloud, SensorModel};

use crate::caster::ColumnCaster;
use crate::reference::ParryScene;
use crate::scan::{Beams, Caster, ScanJob};
use crate::scan_buffer::{self, ChunkOut};
use crate::scenario::{Backend, Scenario};
use crate::seed::{self, Stream};
use crate::truth::{FrameTruth, StaticObject, TruthBox};
use crate::world::World;
use crate::SimError;

/// A source of the run: its index in [`Simulator::sources`], as lidar's
/// [`SourceId`] (one source identity across the crates).
pub use cogrid_lidar::observe::SourceId;

/// One source's scan of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SimScan {
    /// Which source.
    pub source: SourceId,
    /// Points in the sensor frame, with intensity, ring, labels and instances.
    pub cloud: PointCloud,
    /// Sensor → ENU pose as the GNSS/INS gives it (noisy).
    pub pose: Isometry3<f64>,
    /// Sensor → ENU pose, exact.
    pub true_pose: Isometry3<f64>,
}

/// Everything of one frame.
#[derive(Debug, Clone, PartialEq)]
pub struct SimFrame {
    /// Frame index.
    pub index: usize,
    /// Time (s).
    pub time: f64,
    /// One scan per source, in source order.
    pub scans: Vec<SimScan>,
    /// The frame's truth.
    pub truth: FrameTruth,
}

/// Where a source's sensor is.
#[derive(Debug, Clone)]
enum Mount {
    /// On equipped vehicle `user` (index in the world's users), at `mount` in its frame.
    Vehicle { user: usize, mount: [f64; 3] },
    /// Fixed.
    Roadside { pose: Isometry3<f64> },
}

#[derive(Debug, Clone)]
struct Source {
    info: SourceInfo,
    beams: Beams,
    max_range: f32,
    mount: Mount,
    /// Fixed calibration error of a roadside unit (applied to its reported pose).
    calibration: Isometry3<f64>,
}

/// Maximum range (m) of a sensor model.
pub fn default_max_range(model: SensorModel) -> f64 {
    match model {
        SensorModel::Vlp32c => 200.0,
        SensorModel::Vls128 => 245.0,
        SensorModel::Hdl64e => 120.0,
        _ => 100.0,
    }
}

/// Generates the frames of a scenario on demand.
///
/// ```
/// use cogrid_sim::{Scenario, Simulator};
/// let mut sc = Scenario::default();
/// sc.duration_s = 0.2;                      // two frames
/// sc.sensing.azimuth_steps = Some(90);      // coarse, for a quick example
/// let sim = Simulator::new(&sc).unwrap();
/// assert_eq!(sim.frame_count(), 2);
/// assert_eq!(sim.sources().len(), 4);       // three vehicles and a roadside unit
/// let f = sim.simulate_frame(1);
/// assert_eq!(f.scans.len(), 4);
/// assert!(f.scans.iter().all(|s| s.cloud.len() > 1000 && s.cloud.has_labels()));
/// assert!(!f.truth.boxes.is_empty());
/// ```
pub struct Simulator {
    scenario: Scenario,
    world: World,
    sources: Vec<Source>,
    parry_statics: Option<ParryScene>,
}

fn to_f32(p: &Isometry3<f64>) -> (Vec3, Mat3) {
    let t = p.translation.vector;
    let m = p.rotation.to_rotation_matrix();
    let m = m.matrix();
    let col = |c: usize| Vec3::new(m[(0, c)] as f32, m[(1, c)] as f32, m[(2, c)] as f32);
    (
        Vec3::new(t.x as f32, t.y as f32, t.z as f32),
        Mat3::from_cols(col(0), col(1), col(2)),
    )
}

impl Simulator {
    /// Checks the scenario and prepares the world.
    ///
    /// # Errors
    ///
    /// [`SimError::Invalid`] if the scenario fails [`Scenario::validate`].
    #[allow(
        clippy::missing_panics_doc,
        reason = "sensor names were checked by `Scenario::validate` first"
    )]
    pub fn new(scenario: &Scenario) -> Result<Simulator, SimError> {
        scenario.validate()?;
        let mut sc = scenario.clone();
        for (i, v) in sc.vehicles.iter_mut().enumerate() {
            if v.path.start_time > 0.0 {
                return Err(SimError::Invalid(format!(
                    "vehicles[{i}]: an equipped vehicle must exist from t = 0 (start_time <= 0)"
                )));
            }
            // An equipped vehicle keeps scanning where its path ends.
            v.path.stay_at_end = true;
        }
        let world = World::new(&sc).map_err(SimError::Invalid)?;
        let steps_of = |m: SensorModel| sc.sensing.azimuth_steps.unwrap_or(m.azimuth_steps());
        let range_of = |m: SensorModel| sc.sensing.max_range_m.unwrap_or(default_max_range(m));
        let mut sources = Vec::new();
        for (i, v) in sc.vehicles.iter().enumerate() {
            let model = parse_sensor_model(&v.sensor).expect("validated");
            sources.push(Source {
                info: SourceInfo::vehicle(
                    v.name.clone(),
                    model,
                    VehicleBody {
                        length: v.length,
                        width: v.width,
                        height: v.height,
                        mount: v.mount,
                    },
                ),
                beams: Beams::new(&model.beam_elevations_deg(), steps_of(model)),
                max_range: range_of(model) as f32,
                mount: Mount::Vehicle {
                    user: i,
                    mount: v.mount,
                },
                calibration: Isometry3::identity(),
            });
        }
        for (k, r) in sc.roadside.iter().enumerate() {
            let model = parse_sensor_model(&r.sensor).expect("validated");
            let [x, y, h] = r.position;
            let pose = Isometry3::from_parts(
                Translation3::new(x, y, sc.ground.height(x, y) + h),
                UnitQuaternion::from_euler_angles(0.0, 0.0, r.heading),
            );
            let id = (sc.vehicles.len() + k) as u64;
            let mut rng = seed::rng(sc.seed, Stream::Calibration, 0, id, 0);
            let calibration = pose_error(&mut rng, &sc, sc.noise.roadside_calibration_scale);
            sources.push(Source {
                info: SourceInfo::roadside(r.name.clone(), model),
                beams: Beams::new(&model.beam_elevations_deg(), steps_of(model)),
                max_range: range_of(model) as f32,
                mount: Mount::Roadside { pose },
                calibration,
            });
        }
        let parry_statics =
            (sc.sensing.backend == Backend::Parry).then(|| ParryScene::new(&world.statics));
        Ok(Simulator {
            scenario: sc,
            world,
            sources,
            parry_statics,
        })
    }

    /// The scenario (equipped vehicles with `stay_at_end` set).
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Number of frames.
    pub fn frame_count(&self) -> usize {
        self.scenario.frame_count()
    }

    /// Time of frame `k` (s): `k / rate_hz`.
    pub fn frame_time(&self, k: usize) -> f64 {
        k as f64 / self.scenario.rate_hz
    }

    /// The sources (vehicles first, then roadside units), as on disk.
    pub fn sources(&self) -> Vec<SourceInfo> {
        self.sources.iter().map(|s| s.info.clone()).collect()
    }

    /// Rays per frame over all sources.
    pub fn rays_per_frame(&self) -> usize {
        self.sources
            .iter()
            .map(|s| s.beams.steps() * s.beams.elev.len())
            .sum()
    }

    /// Exact sensor → ENU pose of a source at time `t`.
    ///
    /// # Panics
    ///
    /// If `source` is not one of this simulator's [`Simulator::sources`].
    pub fn true_pose(&self, source: SourceId, t: f64) -> Isometry3<f64> {
        match &self.sources[source.0 as usize].mount {
            Mount::Roadside { pose } => *pose,
            Mount::Vehicle { user, mount } => {
                let u = &self.world.users[*user];
                let s = u
                    .plan
                    .state_at(t.max(u.plan.start_time()))
                    .expect("equipped vehicles stay at their end");
                let g = self.scenario.ground;
                // Pitch and roll follow the ground plane.
                let body = Isometry3::from_parts(
                    Translation3::new(s.x, s.y, g.height(s.x, s.y)),
                    g.body_rotation(s.heading),
                );
                body * Translation3::new(mount[0], mount[1], mount[2])
            }
        }
    }

    /// The GNSS/INS pose of a source at frame `k`: the true pose with the
    /// configured noise (fresh per frame for vehicles, a fixed calibration
    /// error for roadside units).
    ///
    /// # Panics
    ///
    /// If `source` is not one of this simulator's [`Simulator::sources`].
    pub fn noisy_pose(&self, source: SourceId, k: usize) -> Isometry3<f64> {
        let truth = self.true_pose(source, self.frame_time(k));
        let src = &self.sources[source.0 as usize];
        let err = match src.mount {
            Mount::Roadside { .. } => src.calibration,
            Mount::Vehicle { .. } => {
                let mut rng = seed::rng(
                    self.scenario.seed,
                    Stream::Pose,
                    k as u64,
                    source.0 as u64,
                    0,
                );
                pose_error(&mut rng, &self.scenario, 1.0)
            }
        };
        // Position error in ENU, attitude error applied in the sensor frame.
        Isometry3::from_parts(
            Translation3::from(truth.translation.vector + err.translation.vector),
            truth.rotation * err.rotation,
        )
    }

    /// The truth of frame `k` (cheap: no ray casting): the road-user boxes.
    ///
    /// Its [`FrameTruth::returns`] is **empty**: the per-object return counts
    /// need the scans, so only `simulate_frame(k).truth` has them.
    pub fn truth(&self, k: usize) -> FrameTruth {
        let time = self.frame_time(k);
        FrameTruth {
            frame: k,
            time,
            boxes: self.world.boxes_at(time),
            returns: Vec::new(),
        }
    }

    /// Truth boxes of the key frames: every `keyframe_every` frames from 0,
    /// and the last frame (as a labeller closes a sequence), so that
    /// interpolated truth covers every frame.
    pub fn keyframes(&self) -> Vec<FrameTruth> {
        let n = self.frame_count();
        let mut keys: Vec<usize> = (0..n).step_by(self.scenario.keyframe_every).collect();
        if n > 0 && keys.last() != Some(&(n - 1)) {
            keys.push(n - 1);
        }
        keys.into_iter().map(|k| self.truth(k)).collect()
    }

    /// Every road-user box at time `t` (s), frame or not.
    pub fn boxes_at(&self, t: f64) -> Vec<TruthBox> {
        self.world.boxes_at(t)
    }

    /// The region of interest (ENU m).
    pub fn roi(&self) -> &[[f64; 2]] {
        &self.scenario.roi
    }

    /// Parked cars with their presence intervals (clamped to the sequence).
    pub fn static_objects(&self) -> Vec<StaticObject> {
        self.world.static_objects(self.scenario.duration_s)
    }

    /// Per-cell truth at time `t` on a lattice: cell `(i, j)` has its centre at
    /// `(origin_x + (i + ½)·resolution, origin_y + (j + ½)·resolution)`; the
    /// result is row-major, row 0 south (`index = j·width + i`), with the codes
    /// of [`code`](crate::code): 0 unknown (terrain), 1 passable (road or
    /// sidewalk), 2 immovable, 3 static (parked car present), 4 dynamic (road
    /// user present). The class at the cell centre decides; the highest code wins.
    ///
    /// ```
    /// use cogrid_sim::{code, Scenario, Simulator};
    /// let sim = Simulator::new(&Scenario::default()).unwrap();
    /// // 1 m cells around the intersection centre, which is road.
    /// let r = sim.truth_raster(-0.5, -0.5, 1.0, 1, 1, 0.0);
    /// assert!(r[0] == code::PASSABLE || r[0] == code::DYNAMIC);
    /// ```
    pub fn truth_raster(
        &self,
        origin_x: f64,
        origin_y: f64,
        resolution: f64,
        width: usize,
        height: usize,
        time: f64,
    ) -> Vec<u8> {
        self.world
            .truth_raster(origin_x, origin_y, resolution, width, height, time)
    }

    /// Simulates frame `k`: one scan per source (computed in parallel; the
    /// result does not depend on the thread count) and the frame's truth, with
    /// [`FrameTruth::returns`] counted from the scans (returns per instance id
    /// and source).
    pub fn simulate_frame(&self, k: usize) -> SimFrame {
        let time = self.frame_time(k);
        let prims = self.primitives_at(time);
        let g = self.scenario.ground;
        let slope = (g.slope_x as f32, g.slope_y as f32);
        let static_len = self.world.statics.len() as u32;
        let poses: Vec<Isometry3<f64>> = (0..self.sources.len())
            .map(|s| self.true_pose(SourceId(s as u32), time))
            .collect();
        let poses_f32: Vec<(Vec3, Mat3)> = poses.iter().map(to_f32).collect();
        let casters: Vec<Caster> = self
            .sources
            .par_iter()
            .enumerate()
            .map(|(s, src)| {
                let (origin, rot) = poses_f32[s];
                let exclude = match src.mount {
                    Mount::Vehicle { user, .. } => self.world.users[user].instance,
                    Mount::Roadside { .. } => 0,
                };
                match &self.parry_statics {
                    None => Caster::Fast(ColumnCaster::new(
                        &prims,
                        origin,
                        rot,
                        src.beams.steps(),
                        src.max_range,
                        slope,
                        exclude,
                    )),
                    Some(statics) => Caster::Parry {
                        statics,
                        frame: ParryScene::new(&prims[static_len as usize..]),
                        static_len,
                        origin,
                        max: src.max_range,
                        slope,
                        exclude,
                    },
                }
            })
            .collect();
        let jobs: Vec<ScanJob> = self
            .sources
            .iter()
            .enumerate()
            .map(|(s, src)| {
                let t = poses[s].translation.vector;
                ScanJob {
                    beams: &src.beams,
                    caster: &casters[s],
                    prims: &prims,
                    ground: &self.world.ground,
                    origin: [t.x, t.y, t.z],
                    rot: poses_f32[s].1,
                    noise: self.scenario.noise,
                    min_range: self.scenario.sensing.min_range_m as f32,
                    seed: self.scenario.seed,
                    frame: k as u64,
                    source: s as u64,
                }
            })
            .collect();
        // Each source's clouds have room for all its rays (zeroed in parallel:
        // that first touch page-faults); chunks (all sources' in one parallel
        // pass) fill their slices, then each cloud closes its gaps.
        let mut clouds: Vec<PointCloud> = self
            .sources
            .par_iter()
            .map(|src| scan_buffer::zeroed(src.beams.steps() * src.beams.elev.len()))
            .collect();
        let tasks: Vec<(usize, usize, ChunkOut)> = clouds
            .iter_mut()
            .zip(&jobs)
            .enumerate()
            .flat_map(|(s, (cloud, j))| {
                scan_buffer::split(cloud, j.rays_per_chunk())
                    .into_iter()
                    .enumerate()
                    .map(move |(c, out)| (s, c, out))
            })
            .collect();
        let filled: Vec<(usize, usize)> = tasks
            .into_par_iter()
            .map(|(s, c, out)| (s, jobs[s].run_chunk(c, out)))
            .collect();
        clouds.par_iter_mut().enumerate().for_each(|(s, cloud)| {
            let counts: Vec<usize> = filled
                .iter()
                .filter(|&&(t, _)| t == s)
                .map(|&(_, n)| n)
                .collect();
            scan_buffer::compact(cloud, jobs[s].rays_per_chunk(), &counts);
        });
        let mut truth = self.truth(k);
        truth.returns = FrameTruth::count_returns(clouds.iter().map(|c| &c.instance[..]));
        let scans = clouds
            .into_iter()
            .enumerate()
            .map(|(s, cloud)| SimScan {
                source: SourceId(s as u32),
                cloud,
                pose: self.noisy_pose(SourceId(s as u32), k),
                true_pose: poses[s],
            })
            .collect();
        SimFrame {
            index: k,
            time,
            scans,
            truth,
        }
    }

    /// The primitives present at `t`, statics first: what [`Simulator::simulate_frame`]
    /// casts against (exposed for tests and benches).
    #[doc(hidden)]
    pub fn primitives_at(&self, t: f64) -> Vec<crate::shapes::Primitive> {
        let mut prims = self.world.statics.clone();
        prims.extend(self.world.dynamic_at(t));
        prims
    }

    /// Number of static primitives (they come first in [`Simulator::primitives_at`]).
    #[doc(hidden)]
    pub fn static_primitive_count(&self) -> usize {
        self.world.statics.len()
    }
}

/// A random pose error: Gaussian position (σ xy, σ z) and attitude (σ tilt, σ yaw), scaled.
fn pose_error(rng: &mut impl Rng, s: &Scenario, scale: f64) -> Isometry3<f64> {
    let n = &s.noise;
    let mut g = || -> f64 { rng.sample(StandardNormal) };
    let (dx, dy, dz) = (g(), g(), g());
    let (r, p, y) = (g(), g(), g());
    Isometry3::from_parts(
        Translation3::from(
            Vector3::new(
                dx * n.pose_sigma_xy_m,
                dy * n.pose_sigma_xy_m,
                dz * n.pose_sigma_z_m,
            ) * scale,
        ),
        UnitQuaternion::from_euler_angles(
            r * n.pose_sigma_tilt_rad * scale,
            p * n.pose_sigma_tilt_rad * scale,
            y * n.pose_sigma_yaw_rad * scale,
        ),
    )
}
