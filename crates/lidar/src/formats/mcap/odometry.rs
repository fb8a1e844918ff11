//! `nav_msgs/msg/Odometry`: the pose of `child_frame_id` (usually
//! `base_link`) in `header.frame_id` (usually `odom` or `map`), an edge of the
//! transform graph like a `/tf` sample. Twist and covariances are skipped.

use super::cdr::{Cdr, CdrError};
use super::read_header;
use super::tf::{read_pose, strip, Transform};

/// Parses an Odometry message into its transform.
pub(crate) fn parse(msg: &[u8]) -> Result<Transform, CdrError> {
    let mut r = Cdr::new(msg)?;
    let h = read_header(&mut r)?;
    let child = r.string("child_frame_id")?;
    let pose = read_pose(&mut r)?;
    Ok(Transform {
        stamp_ns: h.stamp_ns,
        parent: strip(h.frame_id).to_string(),
        child: strip(child).to_string(),
        pose,
    })
}
