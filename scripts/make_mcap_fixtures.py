"""Writes ROS 2 bags (MCAP) from the KITTI extract with the official Python
writer (mcap-ros2-support), as fixtures for the Rust MCAP reader, and next to
each bag a JSON file with what a reader must return (point counts, first and
last points, poses, times), computed here with numpy, independently of the
Rust code.

Usage: python make_mcap_fixtures.py KITTI_DIR SMALL_OUT_DIR FULL_OUT_DIR

KITTI_DIR holds velodyne/NNNNNN.bin, poses.txt (camera-0 poses), calib.txt
(Tr = velodyne -> camera 0) and times.txt. LiDAR poses are Tr^-1 T Tr (world =
the Velodyne frame of scan 0). The small bags keep every 100th point.
"""

import json
import math
import os
import sys

import numpy as np
from mcap.writer import CompressionType
from mcap_ros2.writer import Writer

SEP = "=" * 80 + "\n"
HEADER = (
    SEP + "MSG: std_msgs/Header\nbuiltin_interfaces/Time stamp\nstring frame_id\n"
    + SEP + "MSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n"
)
POINTCLOUD2 = (
    "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
    "bool is_bigendian\nuint32 point_step\nuint32 row_step\nuint8[] data\nbool is_dense\n"
    + HEADER
    + SEP + "MSG: sensor_msgs/PointField\nuint8 INT8=1\nuint8 UINT8=2\nuint8 INT16=3\n"
    "uint8 UINT16=4\nuint8 INT32=5\nuint8 UINT32=6\nuint8 FLOAT32=7\nuint8 FLOAT64=8\n"
    "string name\nuint32 offset\nuint8 datatype\nuint32 count\n"
)
GEOM = (
    SEP + "MSG: geometry_msgs/Vector3\nfloat64 x\nfloat64 y\nfloat64 z\n"
    + SEP + "MSG: geometry_msgs/Quaternion\nfloat64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"
)
TFMESSAGE = (
    "geometry_msgs/TransformStamped[] transforms\n"
    + SEP + "MSG: geometry_msgs/TransformStamped\nstd_msgs/Header header\nstring child_frame_id\n"
    "Transform transform\n"
    + HEADER
    + SEP + "MSG: geometry_msgs/Transform\nVector3 translation\nQuaternion rotation\n"
    + GEOM
)
ODOMETRY = (
    "std_msgs/Header header\nstring child_frame_id\ngeometry_msgs/PoseWithCovariance pose\n"
    "geometry_msgs/TwistWithCovariance twist\n"
    + HEADER
    + SEP + "MSG: geometry_msgs/PoseWithCovariance\nPose pose\nfloat64[36] covariance\n"
    + SEP + "MSG: geometry_msgs/Pose\nPoint position\nQuaternion orientation\n"
    + SEP + "MSG: geometry_msgs/Point\nfloat64 x\nfloat64 y\nfloat64 z\n"
    + SEP + "MSG: geometry_msgs/TwistWithCovariance\nTwist twist\nfloat64[36] covariance\n"
    + SEP + "MSG: geometry_msgs/Twist\nVector3 linear\nVector3 angular\n"
    + GEOM
)
NAVSATFIX = (
    "std_msgs/Header header\nNavSatStatus status\nfloat64 latitude\nfloat64 longitude\n"
    "float64 altitude\nfloat64[9] position_covariance\nuint8 position_covariance_type\n"
    + HEADER
    + SEP + "MSG: sensor_msgs/NavSatStatus\nint8 status\nuint16 service\n"
)

EPOCH_S = 1317384000  # 2011-09-30, the day KITTI 00 was recorded


def read_kitti(d):
    cal = {}
    for line in open(os.path.join(d, "calib.txt")):
        k, _, v = line.partition(":")
        cal[k.strip()] = np.array([float(x) for x in v.split()])
    tr = np.eye(4)
    tr[:3, :4] = cal["Tr"].reshape(3, 4)
    poses = []
    for line in open(os.path.join(d, "poses.txt")):
        t = np.eye(4)
        t[:3, :4] = np.array([float(x) for x in line.split()]).reshape(3, 4)
        poses.append(np.linalg.inv(tr) @ t @ tr)
    times = [float(x) for x in open(os.path.join(d, "times.txt")).read().split()]
    scans = []
    for k in range(len(poses)):
        p = os.path.join(d, "velodyne", f"{k:06d}.bin")
        if os.path.exists(p):
            scans.append(np.fromfile(p, dtype="<f4").reshape(-1, 4))
    return scans, poses[: len(scans)], times[: len(scans)]


def quat(r):
    """Rotation matrix -> (x, y, z, w)."""
    t = np.trace(r)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        w, x, y, z = 0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s
    elif r[0, 0] > r[1, 1] and r[0, 0] > r[2, 2]:
        s = math.sqrt(1.0 + r[0, 0] - r[1, 1] - r[2, 2]) * 2
        w, x, y, z = (r[2, 1] - r[1, 2]) / s, 0.25 * s, (r[0, 1] + r[1, 0]) / s, (r[0, 2] + r[2, 0]) / s
    elif r[1, 1] > r[2, 2]:
        s = math.sqrt(1.0 + r[1, 1] - r[0, 0] - r[2, 2]) * 2
        w, x, y, z = (r[0, 2] - r[2, 0]) / s, (r[0, 1] + r[1, 0]) / s, 0.25 * s, (r[1, 2] + r[2, 1]) / s
    else:
        s = math.sqrt(1.0 + r[2, 2] - r[0, 0] - r[1, 1]) * 2
        w, x, y, z = (r[1, 0] - r[0, 1]) / s, (r[0, 2] + r[2, 0]) / s, (r[1, 2] + r[2, 1]) / s, 0.25 * s
    n = math.sqrt(w * w + x * x + y * y + z * z)
    return x / n, y / n, z / n, w / n


def quat_to_matrix(x, y, z, w):
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def interpolate(a, b, s):
    """Translation linearly, rotation by slerp."""
    qa, qb = np.array(quat(a[:3, :3])), np.array(quat(b[:3, :3]))
    if qa @ qb < 0:
        qb = -qb
    th = math.acos(min(1.0, qa @ qb))
    q = qa if th < 1e-12 else (math.sin((1 - s) * th) * qa + math.sin(s * th) * qb) / math.sin(th)
    m = np.eye(4)
    m[:3, :3] = quat_to_matrix(*(q / np.linalg.norm(q)))
    m[:3, 3] = (1 - s) * a[:3, 3] + s * b[:3, 3]
    return m


def stamp(ns):
    return {"sec": ns // 1_000_000_000, "nanosec": ns % 1_000_000_000}


def header(ns, frame):
    return {"stamp": stamp(ns), "frame_id": frame}


def transform(ns, parent, child, m):
    x, y, z, w = quat(m[:3, :3])
    return {
        "header": header(ns, parent),
        "child_frame_id": child,
        "transform": {
            "translation": {"x": m[0, 3], "y": m[1, 3], "z": m[2, 3]},
            "rotation": {"x": x, "y": y, "z": z, "w": w},
        },
    }


def mount(x, y, z, yaw):
    m = np.eye(4)
    c, s = math.cos(yaw), math.sin(yaw)
    m[:3, :3] = [[c, -s, 0], [s, c, 0], [0, 0, 1]]
    m[:3, 3] = [x, y, z]
    return m


# (name, numpy type, ROS datatype code)
F4, F8, U2, U4, U1 = ("<f4", 7), ("<f8", 8), ("<u2", 4), ("<u4", 6), ("u1", 2)


def cloud_message(ns, frame, cols, layout, point_step, height=1, row_pad=0, big=False):
    """cols: name -> array (n,). layout: [(name, offset, (dtype, code))]."""
    n = len(next(iter(cols.values())))
    width = n // height
    row_step = width * point_step + row_pad
    buf = np.zeros(height * row_step, dtype=np.uint8)
    rows = buf.reshape(height, row_step)[:, : width * point_step].reshape(height, width, point_step)
    for name, off, (dt, _) in layout:
        dt = np.dtype(dt).newbyteorder(">" if big else "<") if np.dtype(dt).itemsize > 1 else np.dtype(dt)
        v = np.asarray(cols[name][: width * height]).astype(dt).reshape(height, width)
        rows[:, :, off : off + dt.itemsize] = v.view(np.uint8).reshape(height, width, dt.itemsize)
    fields = [{"name": nm, "offset": off, "datatype": code, "count": 1} for nm, off, (_, code) in layout]
    return {
        "header": header(ns, frame),
        "height": height,
        "width": width,
        "fields": fields,
        "is_bigendian": big,
        "point_step": point_step,
        "row_step": row_step,
        "data": buf.tobytes(),
        "is_dense": False,
    }


def as_f32(v):
    return float(np.float32(v))


def expect_points(cols, xyz_type):
    """What a reader returns: points at the origin or non-finite are dropped;
    coordinates as f32 (of the stored type)."""
    x, y, z = (np.asarray(cols[c]).astype(xyz_type).astype(np.float32) for c in "xyz")
    keep = np.isfinite(x) & np.isfinite(y) & np.isfinite(z) & ~((x == 0) & (y == 0) & (z == 0))
    idx = np.nonzero(keep)[0]

    def point(i):
        p = {"xyz": [float(x[i]), float(y[i]), float(z[i])], "intensity": as_f32(cols["intensity"][i])}
        if "ring" in cols:
            p["ring"] = int(cols["ring"][i])
        if "time_s" in cols:
            p["time"] = as_f32(cols["time_s"][i])
        return p

    return {"points": int(len(idx)), "first": point(idx[0]), "last": point(idx[-1]), "dropped": int(len(x) - len(idx))}


def scan_columns(scan, step):
    s = scan[::step]
    n = len(s)
    az = np.arctan2(s[:, 1], s[:, 0])
    # A plausible sweep: 0.1 s per turn, starting behind the sensor.
    time_s = ((np.pi - az) / (2 * np.pi) * 0.1).astype(np.float32)
    ring = (np.arange(n) * 64 // max(n, 1)).astype(np.uint16)
    return {"x": s[:, 0], "y": s[:, 1], "z": s[:, 2], "intensity": s[:, 3], "ring": ring, "time_s": time_s}


def pose_list(ms):
    return [[float(v) for v in m[:3, :4].reshape(-1)] for m in ms]


def write_bag(path, compression, build):
    with open(path, "wb") as f:
        w = Writer(f, compression=compression, chunk_size=256 * 1024)
        schemas = {
            "pc2": w.register_msgdef("sensor_msgs/msg/PointCloud2", POINTCLOUD2),
            "tf": w.register_msgdef("tf2_msgs/msg/TFMessage", TFMESSAGE),
            "odom": w.register_msgdef("nav_msgs/msg/Odometry", ODOMETRY),
            "fix": w.register_msgdef("sensor_msgs/msg/NavSatFix", NAVSATFIX),
        }
        expect = build(w, schemas)
        w.finish()
    with open(path + ".expect.json", "w") as f:
        json.dump(expect, f, indent=1)
    print(f"{path}: {os.path.getsize(path)} bytes")


VELODYNE = [("x", 0, F4), ("y", 4, F4), ("z", 8, F4), ("intensity", 16, F4), ("ring", 20, U2), ("time", 24, F4)]
MOUNT = mount(0.27, 0.0, 1.73, 0.02)


def velodyne_tf(scans, poses, ns_times, step, prefix=""):
    """Velodyne-like float32 points with ring and time; poses as /tf
    map -> base_link (at the scan stamps) and /tf_static base_link -> velodyne."""

    def build(w, sc):
        w.write_message(prefix + "/tf_static", sc["tf"],
                        {"transforms": [transform(ns_times[0], "base_link", "velodyne", MOUNT)]},
                        log_time=ns_times[0])
        exp = {"sources": [{"topic": prefix + "/velodyne_points", "frame_id": "velodyne", "scans": []}]}
        for scan, pose, ns in zip(scans, poses, ns_times):
            base = pose @ np.linalg.inv(MOUNT)
            w.write_message(prefix + "/tf", sc["tf"], {"transforms": [transform(ns, "map", "base_link", base)]},
                            log_time=ns)
            cols = scan_columns(scan, step)
            cols["time"] = cols["time_s"]
            w.write_message(prefix + "/velodyne_points", sc["pc2"],
                            cloud_message(ns, "velodyne", cols, VELODYNE, 32), log_time=ns)
            e = expect_points(cols, np.float32)
            e.update(time=ns / 1e9, stamp_ns=ns, pose=pose_list([pose])[0])
            exp["sources"][0]["scans"].append(e)
        return exp

    return build


def main():
    kitti, small, full = sys.argv[1:4]
    os.makedirs(small, exist_ok=True)
    os.makedirs(full, exist_ok=True)
    scans, poses, times = read_kitti(kitti)
    # KITTI's ground-truth rotations are orthonormal to about 1e-7 only; a bag
    # stores quaternions, so the poses written (and expected) are the
    # orthonormal rotations of those quaternions.
    for m in poses:
        m[:3, :3] = quat_to_matrix(*quat(m[:3, :3]))
    ns_times = [EPOCH_S * 1_000_000_000 + round(t * 1e9) for t in times]

    # 1. Velodyne-like, float32 + ring + time, /tf + /tf_static, zstd chunks.
    write_bag(os.path.join(small, "velodyne_tf.mcap"), CompressionType.ZSTD,
              velodyne_tf(scans, poses, ns_times, 100))
    # The full-size bag: every point.
    write_bag(os.path.join(full, "kitti-odom-00-first6.mcap"), CompressionType.ZSTD,
              velodyne_tf(scans, poses, ns_times, 1))
    # The same, uncompressed (rosbag2's MCAP default), for the throughput bench.
    write_bag(os.path.join(full, "kitti-odom-00-first6-uncompressed.mcap"), CompressionType.NONE,
              velodyne_tf(scans, poses, ns_times, 1))

    # 2. float64 big-endian xyz, float32 intensity, poses from nav_msgs/Odometry
    #    (odom -> base_link) at twice the scan rate, lz4 chunks.
    def odom(w, sc):
        w.write_message("/tf_static", sc["tf"],
                        {"transforms": [transform(ns_times[0], "base_link", "lidar", MOUNT)]}, log_time=ns_times[0])
        layout = [("x", 0, F8), ("y", 8, F8), ("z", 16, F8), ("intensity", 24, F4)]
        exp = {"sources": [{"topic": "/lidar/points", "frame_id": "lidar", "scans": []}]}
        # Odometry at the scan stamps and half-way between (there: the mean
        # position, the earlier orientation; no scan is posed from them alone).
        stamps = []
        for k in range(len(ns_times)):
            stamps.append((ns_times[k], poses[k]))
            if k + 1 < len(ns_times):
                mid = poses[k].copy()
                mid[:3, 3] = (poses[k][:3, 3] + poses[k + 1][:3, 3]) / 2
                stamps.append(((ns_times[k] + ns_times[k + 1]) // 2, mid))
        for ns, pose in stamps:
            base = pose @ np.linalg.inv(MOUNT)
            x, y, z, qw = quat(base[:3, :3])
            w.write_message("/odom", sc["odom"], {
                "header": header(ns, "odom"), "child_frame_id": "base_link",
                "pose": {"pose": {"position": {"x": base[0, 3], "y": base[1, 3], "z": base[2, 3]},
                                  "orientation": {"x": x, "y": y, "z": z, "w": qw}},
                         "covariance": [0.0] * 36},
                "twist": {"twist": {"linear": {"x": 0.0, "y": 0.0, "z": 0.0},
                                    "angular": {"x": 0.0, "y": 0.0, "z": 0.0}}, "covariance": [0.0] * 36},
            }, log_time=ns)
        for scan, pose, ns in zip(scans, poses, ns_times):
            cols = scan_columns(scan, 100)
            cols = {k: cols[k] for k in ("x", "y", "z", "intensity")}
            cols = {k: v.astype(np.float64) if k in "xyz" else v for k, v in cols.items()}
            w.write_message("/lidar/points", sc["pc2"], cloud_message(ns, "lidar", cols, layout, 28, big=True),
                            log_time=ns)
            e = expect_points(cols, np.float64)
            e.update(time=ns / 1e9, stamp_ns=ns, pose=pose_list([pose])[0])
            exp["sources"][0]["scans"].append(e)
        return exp

    write_bag(os.path.join(small, "float64_bigendian_odom.mcap"), CompressionType.LZ4, odom)

    # 3. Ouster-like, organized 8 rows with point and row padding, t in ns,
    #    reflectivity, ring; no-return points at the origin; uncompressed.
    def ouster(w, sc):
        layout = [("x", 0, F4), ("y", 4, F4), ("z", 8, F4), ("intensity", 16, F4), ("t", 20, U4),
                  ("reflectivity", 24, U2), ("ring", 26, U2), ("ambient", 28, U2), ("range", 32, U4)]
        w.write_message("/os1/tf_static", sc["tf"],
                        {"transforms": [transform(ns_times[0], "base_link", "os_sensor", MOUNT)]}, log_time=ns_times[0])
        exp = {"sources": [{"topic": "/os1/points", "frame_id": "os_sensor", "scans": []}]}
        for k, (scan, pose, ns) in enumerate(zip(scans, poses, ns_times)):
            base = pose @ np.linalg.inv(MOUNT)
            w.write_message("/os1/tf", sc["tf"], {"transforms": [transform(ns, "map", "base_link", base)]},
                            log_time=ns)
            cols = scan_columns(scan, 160)
            n = len(cols["x"]) // 8 * 8
            cols = {c: np.array(v[:n]) for c, v in cols.items()}
            cols["x"][::50] = 0.0  # no return
            cols["y"][::50] = 0.0
            cols["z"][::50] = 0.0
            cols["t"] = (cols["time_s"].astype(np.float64) * 1e9).round().astype(np.uint32)
            cols["time_s"] = (cols["t"].astype(np.float64) * 1e-9).astype(np.float32)
            cols["reflectivity"] = np.full(n, 7, np.uint16)
            cols["ambient"] = np.full(n, 3, np.uint16)
            cols["range"] = np.full(n, 1000, np.uint32)
            w.write_message("/os1/points", sc["pc2"],
                            cloud_message(ns, "os_sensor", cols, layout, 48, height=8, row_pad=16), log_time=ns)
            e = expect_points(cols, np.float32)
            e.update(time=ns / 1e9, stamp_ns=ns, pose=pose_list([pose])[0])
            exp["sources"][0]["scans"].append(e)
        return exp

    write_bag(os.path.join(small, "ouster_padded.mcap"), CompressionType.NONE, ouster)

    # 4. Two vehicles in one bag, Livox-like points (line u8, absolute timestamp
    #    f64 ns), each in its own namespace with the same frame names; car2
    #    drives 3.5 m to the left of car1; car2's tf misses scan 3's stamp, so
    #    that scan is posed by interpolation between scans 2 and 4 (slerp),
    #    0.104 s from the nearest sample.
    def livox(w, sc):
        layout = [("x", 0, F4), ("y", 4, F4), ("z", 8, F4), ("intensity", 12, F4), ("tag", 16, U1),
                  ("line", 17, U1), ("timestamp", 18, F8)]
        exp = {"sources": []}
        cars = [("/car1", np.eye(4)), ("/car2", mount(0.0, 3.5, 0.0, 0.0))]
        for ns_, off in cars:
            w.write_message(ns_ + "/tf_static", sc["tf"],
                            {"transforms": [transform(ns_times[0], "base_link", "livox_frame", MOUNT)]},
                            log_time=ns_times[0])
            exp["sources"].append({"topic": ns_ + "/livox/lidar", "frame_id": "livox_frame", "scans": []})
        for k, (scan, pose, ns) in enumerate(zip(scans, poses, ns_times)):
            for j, (ns_, off) in enumerate(cars):
                p = off @ pose
                base = p @ np.linalg.inv(MOUNT)
                if not (j == 1 and k == 3):
                    w.write_message(ns_ + "/tf", sc["tf"], {"transforms": [transform(ns, "map", "base_link", base)]},
                                    log_time=ns)
                else:
                    p = interpolate(off @ poses[2] @ np.linalg.inv(MOUNT), off @ poses[4] @ np.linalg.inv(MOUNT),
                                    (ns - ns_times[2]) / (ns_times[4] - ns_times[2])) @ MOUNT
                cols = scan_columns(scan, 100 + 10 * j)
                cols["tag"] = np.zeros(len(cols["x"]), np.uint8)
                cols["line"] = (cols["ring"] % 6).astype(np.uint8)
                cols["ring"] = cols["line"]
                cols["timestamp"] = ns + cols["time_s"].astype(np.float64) * 1e9
                cols["time_s"] = (cols["timestamp"] * 1e-9 - ns * 1e-9).astype(np.float32)
                w.write_message(ns_ + "/livox/lidar", sc["pc2"],
                                cloud_message(ns, "livox_frame", cols, layout, 26), log_time=ns)
                e = expect_points(cols, np.float32)
                e.update(time=ns / 1e9, stamp_ns=ns, pose=pose_list([p])[0])
                exp["sources"][j]["scans"].append(e)
        return exp

    write_bag(os.path.join(small, "livox_two_vehicles.mcap"), CompressionType.ZSTD, livox)

    # 5. NavSatFix: the LiDAR poses' positions as WGS84 fixes about
    #    lat 49.011, lon 8.4236, alt 112.0 (Karlsruhe), world x = east; a fix
    #    with status -1 (no fix) in between; x, y, z only.
    def navsat(w, sc):
        lat0, lon0, alt0 = 49.011, 8.4236, 112.0
        a, f = 6378137.0, 1 / 298.257223563
        e2 = f * (2 - f)

        def ecef(lat, lon, alt):
            lat, lon = math.radians(lat), math.radians(lon)
            n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
            return np.array([(n + alt) * math.cos(lat) * math.cos(lon), (n + alt) * math.cos(lat) * math.sin(lon),
                             (n * (1 - e2) + alt) * math.sin(lat)])

        def geodetic(p):
            lon = math.atan2(p[1], p[0])
            r = math.hypot(p[0], p[1])
            lat = math.atan2(p[2], r * (1 - e2))
            for _ in range(10):
                n = a / math.sqrt(1 - e2 * math.sin(lat) ** 2)
                alt = r / math.cos(lat) - n
                lat = math.atan2(p[2], r * (1 - e2 * n / (n + alt)))
            return math.degrees(lat), math.degrees(lon), alt

        sl, cl = math.sin(math.radians(lat0)), math.cos(math.radians(lat0))
        so, co = math.sin(math.radians(lon0)), math.cos(math.radians(lon0))
        enu_to_ecef = np.array([[-so, -sl * co, cl * co], [co, -sl * so, cl * so], [0, cl, sl]])
        o = ecef(lat0, lon0, alt0)
        gps = mount(-0.3, 0.0, 1.2, 0.0)  # base_link -> gps antenna
        w.write_message("/tf_static", sc["tf"], {"transforms": [
            transform(ns_times[0], "base_link", "velodyne", MOUNT),
            transform(ns_times[0], "base_link", "gps", gps)]}, log_time=ns_times[0])
        exp = {"sources": [{"topic": "/velodyne_points", "frame_id": "velodyne", "scans": []}],
               "enu_origin": [lat0, lon0, alt0]}
        layout = [("x", 0, F4), ("y", 4, F4), ("z", 8, F4)]
        for k, (scan, pose, ns) in enumerate(zip(scans, poses, ns_times)):
            antenna = pose @ np.linalg.inv(MOUNT) @ gps
            lat, lon, alt = geodetic(o + enu_to_ecef @ antenna[:3, 3])
            fix = {"header": header(ns, "gps"), "status": {"status": 0, "service": 1},
                   "latitude": lat, "longitude": lon, "altitude": alt,
                   "position_covariance": [0.0] * 9, "position_covariance_type": 0}
            w.write_message("/gps/fix", sc["fix"], fix, log_time=ns)
            if k == 2:
                bad = dict(fix, header=header(ns + 50_000_000, "gps"), status={"status": -1, "service": 1},
                           latitude=0.0, longitude=0.0, altitude=0.0)
                w.write_message("/gps/fix", sc["fix"], bad, log_time=ns + 50_000_000)
            cols = scan_columns(scan, 100)
            w.write_message("/velodyne_points", sc["pc2"], cloud_message(ns, "velodyne", cols, layout, 12),
                            log_time=ns)
            e = expect_points({c: cols[c] for c in ("x", "y", "z", "intensity")}, np.float32)
            e["first"]["intensity"] = e["last"]["intensity"] = 0.0
            e.update(time=ns / 1e9, stamp_ns=ns, pose=pose_list([pose])[0])
            exp["sources"][0]["scans"].append(e)
        return exp

    write_bag(os.path.join(small, "navsat.mcap"), CompressionType.ZSTD, navsat)


if __name__ == "__main__":
    main()
