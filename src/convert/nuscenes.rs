//! nuScenes → recording folder: a dataroot with v1.0 tables, or a single
//! sweep with its `sample_info.json` (the shared test data's layout).

use std::path::Path;

use cogrid_lidar::formats::checks::check_poses_and_times;
use cogrid_lidar::formats::nuscenes::read_pcd_bin;
use cogrid_lidar::formats::nuscenes_info::read_sample_info;
use cogrid_lidar::formats::nuscenes_tables::{LidarSweep, NuScenesTables};
use cogrid_lidar::formats::recording::{SourceInfo, VehicleBody};
use cogrid_lidar::SensorModel;

use super::{limit, ConvertError, ConvertOptions, ConvertReport, Output};

/// The nuScenes Renault Zoe, about 4.08 m × 1.73 m × 1.56 m; the HDL-32E
/// (`lidar2ego` of the fixture) 0.94 m ahead of the rear axle and 1.84 m above
/// the ego origin, which nuScenes keeps on the ground (`ego_pose` z = 0); the
/// rear axle is about 1.34 m behind the body centre, so the mount is about
/// 0.4 m behind it. Approximate: only the footprint and the crop use it.
pub const NUSCENES_BODY: VehicleBody = VehicleBody {
    length: 4.08,
    width: 1.73,
    height: 1.56,
    mount: [-0.4, 0.0, 1.84],
};

/// Converts nuScenes LiDAR sweeps into `<out>/<name>`: `input` is a dataroot
/// (or its `v1.0-*` folder) whose tables give each sweep's file, time (µs → s)
/// and pose (`ego_pose · calibrated_sensor`, sensor → global), in time order;
/// or a folder with one `*.pcd.bin` and a `sample_info.json`. Points keep the
/// sensor frame; the ring field is not written (the recording's scans hold
/// x, y, z, intensity).
///
/// # Errors
///
/// [`ConvertError::Read`] if the tables, `sample_info.json` or a sweep
/// cannot be read or are malformed;
/// [`ConvertError::Empty`] if there is no sweep of the channel, or the
/// single-sweep folder does not hold exactly one `*.pcd.bin`;
/// [`ConvertError::OutputExists`] if `<out>/<name>` already holds scans;
/// [`ConvertError::Write`] if the recording cannot be written.
///
/// # Examples
///
/// ```no_run
/// let options = cogrid::convert::ConvertOptions {
///     nuscenes_scene: Some("scene-0061".into()),
///     ..Default::default()
/// };
/// let r = cogrid::convert::nuscenes("/data/nuscenes".as_ref(), "rec".as_ref(), &options)?;
/// println!("{} sweeps", r.scans);
/// # Ok::<(), cogrid::convert::ConvertError>(())
/// ```
pub fn nuscenes(
    input: &Path,
    out: &Path,
    options: &ConvertOptions,
) -> Result<ConvertReport, ConvertError> {
    let sweeps = if input.join("sample_info.json").is_file() {
        single_sweep(input)?
    } else {
        NuScenesTables::open(input)
            .and_then(|t| {
                t.lidar_sweeps(&options.nuscenes_channel, options.nuscenes_scene.as_deref())
            })
            .map_err(ConvertError::Read)?
    };
    if sweeps.is_empty() {
        return Err(ConvertError::Empty {
            path: input.to_path_buf(),
            what: format!("no {} sweep", options.nuscenes_channel),
        });
    }
    let name = options
        .source_name
        .clone()
        .unwrap_or_else(|| "nuscenes".into());
    let times: Vec<f64> = sweeps.iter().map(|s| s.time).collect();
    let poses: Vec<_> = sweeps.iter().map(|s| s.sensor_to_global).collect();
    let warnings = check_poses_and_times(&name, &times, &poses, &options.checks);
    let info = SourceInfo::vehicle(name, SensorModel::Hdl32e, NUSCENES_BODY);
    let mut o = Output::create(out, info, warnings)?;
    for s in &sweeps[..limit(sweeps.len(), options)] {
        let (mut cloud, r) = read_pcd_bin(&s.file).map_err(ConvertError::Read)?;
        cloud.ring.clear();
        o.write(
            &cloud,
            &s.sensor_to_global,
            s.time,
            r.non_finite_dropped,
            None,
        )?;
    }
    o.finish()
}

/// The one sweep of a folder with `sample_info.json` and one `*.pcd.bin`.
fn single_sweep(input: &Path) -> Result<Vec<LidarSweep>, ConvertError> {
    let info = read_sample_info(input.join("sample_info.json")).map_err(ConvertError::Read)?;
    let mut bins: Vec<_> = std::fs::read_dir(input)
        .map_err(|e| {
            ConvertError::Read(cogrid_lidar::LidarError::Io {
                path: input.into(),
                source: e,
            })
        })?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".pcd.bin"))
        .collect();
    bins.sort();
    if bins.len() != 1 {
        return Err(ConvertError::Empty {
            path: input.to_path_buf(),
            what: format!(
                "{} .pcd.bin files beside sample_info.json, expected 1",
                bins.len()
            ),
        });
    }
    Ok(vec![LidarSweep {
        token: info.token.clone(),
        file: bins.remove(0),
        time: info.timestamp,
        sensor_to_global: info.lidar_to_global(),
        is_key_frame: true,
    }])
}
