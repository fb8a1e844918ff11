//! Argoverse 2 sensor log → recording folder (feature `av2`).

use std::path::Path;

use cogrid_lidar::formats::av2::{open_av2_log, Av2Options};
use cogrid_lidar::formats::recording::{SourceInfo, VehicleBody};
use cogrid_lidar::SensorModel;

use super::{limit, ConvertError, ConvertOptions, ConvertReport, Output};

/// AV2's Ford Fusion: 4.87 m × 1.85 m × 1.5 m; the ego origin (rear axle,
/// 0.35 m above the ground) is 1.4 m behind the body centre.
const BODY_FROM_EGO: [f64; 3] = [-1.4, 0.0, 0.35];

/// Converts an AV2 sensor log folder into `<out>/<name>`: each sweep in the
/// `up_lidar` frame (see [`cogrid_lidar::formats::av2`]), motion-compensated to
/// its timestamp when `options.deskew` (the default) and the sweep has
/// `offset_ns`; pose sensor → city at the sweep time; time ns → s.
///
/// # Errors
///
/// [`ConvertError::Read`] if the log cannot be opened or a sweep read
/// ([`cogrid_lidar::formats::av2::open_av2_log`]);
/// [`ConvertError::OutputExists`] if `<out>/<name>` already holds scans;
/// [`ConvertError::Write`] if the recording cannot be written.
///
/// # Examples
///
/// ```no_run
/// let r = cogrid::convert::av2("logs/adcf7d18".as_ref(), "rec".as_ref(), &Default::default())?;
/// if let Some(d) = r.deskew { println!("points moved up to {:.3} m", d.max_m); }
/// # Ok::<(), cogrid::convert::ConvertError>(())
/// ```
pub fn av2(
    input: &Path,
    out: &Path,
    options: &ConvertOptions,
) -> Result<ConvertReport, ConvertError> {
    let log = open_av2_log(
        input,
        &Av2Options {
            checks: options.checks,
            ..Default::default()
        },
    )
    .map_err(ConvertError::Read)?;
    let name = options.source_name.clone().unwrap_or_else(|| "av2".into());
    let t = log.sensor_to_ego.translation.vector;
    let body = VehicleBody {
        length: 4.87,
        width: 1.85,
        height: 1.5,
        mount: [
            t.x + BODY_FROM_EGO[0],
            t.y + BODY_FROM_EGO[1],
            t.z + BODY_FROM_EGO[2],
        ],
    };
    let info = SourceInfo::vehicle(name, SensorModel::Vlp32c, body);
    let mut o = Output::create(out, info, log.warnings.clone())?;
    for k in 0..limit(log.len(), options) {
        let (cloud, report, stats) = log
            .read_sweep(k, options.deskew)
            .map_err(ConvertError::Read)?;
        let pose = log.sweep_pose(k);
        o.write(
            &cloud,
            &pose,
            log.sweep_time(k),
            report.non_finite_dropped,
            stats,
        )?;
    }
    o.finish()
}
