#!/usr/bin/env bash
# Cross-check of cogrid-lidar's ground segmentation against Patchwork++
# (pypatchworkpp, default parameters, sensor height 1.73 m) on the labelled KITTI
# scans 0-2 of the shared data: strict SemanticKITTI F1 (ground 40 44 48 49 60 72;
# 0 and 1 not scored), car (class 10) points within 15 m labelled ground, ground
# points missed because of the class-1 outliers (misses with them minus misses
# without them), and the F1 on the scans bent upward beyond 10 m by 0-20 deg
# (same three shapes as crates/lidar/tests/ground_bends.rs). Then prints ours
# from the tests. A measurement, not part of CI.
#
#   scripts/ground_crosscheck_patchwork.sh [SHARED_DATA_DIR]
#
# Patchwork++ is installed into a temporary venv under /tmp (removed at exit).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
data="${1:-$root/../shared/data}/kitti-odom-00-first6"
[ -d "$data" ] || { echo "no KITTI data at $data" >&2; exit 1; }
venv="$(mktemp -d /tmp/ground-pwpp.XXXXXX)"
trap 'rm -rf "$venv"' EXIT
python3 -m venv "$venv"
"$venv/bin/pip" install -q pypatchworkpp numpy
"$venv/bin/python" - "$data" <<'PY' | grep -v "INITIALIZATION COMPLETE"
import sys, numpy as np, pypatchworkpp
d = sys.argv[1]
GROUND = np.array([40, 44, 48, 49, 60, 72])
prm = pypatchworkpp.Parameters()
prm.sensor_height = 1.73
prm.verbose = False

def segment(pts):
    # A fresh instance per scan: Patchwork++ adapts its thresholds from scan to
    # scan, so a reused one gives results that depend on what it saw before.
    pw = pypatchworkpp.patchworkpp(prm)
    pw.estimateGround(pts.astype(np.float32))
    g = np.zeros(len(pts), bool)
    g[np.asarray(pw.getGroundIndices(), dtype=np.int64)] = True
    return g

def f1(g, lab):
    scored = (lab != 0) & (lab != 1)
    t = np.isin(lab, GROUND)
    tp = np.sum(g & t & scored); fp = np.sum(g & ~t & scored); fn = np.sum(~g & t & scored)
    p, r = tp / max(tp + fp, 1), tp / max(tp + fn, 1)
    return 200 * p * r / max(p + r, 1e-12)

def bend(pts, deg, shape, r0=10.0, z0=-1.73):
    s, c = np.sin(np.radians(deg)), np.cos(np.radians(deg))
    out = pts.copy()
    xy = pts[:, :2]
    if shape == "Ahead":
        m = pts[:, 0] > r0; u = np.tile([1.0, 0.0], (len(pts), 1))
    elif shape == "AheadAndBehind":
        m = np.abs(pts[:, 0]) > r0; u = np.stack([np.sign(pts[:, 0]), np.zeros(len(pts))], 1)
    else:
        r = np.linalg.norm(xy, axis=1); m = r > r0; u = xy / np.maximum(r, 1e-9)[:, None]
    along = np.sum(xy * u, 1)
    dd, h = along - r0, pts[:, 2] - z0
    new_xy = xy + u * (r0 + dd * c - h * s - along)[:, None]
    out[m, :2] = new_xy[m]
    out[m, 2] = (z0 + dd * s + h * c)[m]
    return out

macro = 0
for k in range(3):
    pts = np.fromfile(f"{d}/velodyne/{k:06d}.bin", np.float32).reshape(-1, 4).astype(np.float64)
    lab = (np.fromfile(f"{d}/labels/{k:06d}.label", np.uint32) & 0xFFFF).astype(np.int64)
    g = segment(pts)
    f = f1(g, lab); macro += f / 3
    car = np.sum((lab == 10) & g & (np.linalg.norm(pts[:, :2], axis=1) < 15))
    miss = lambda gg, ll: np.sum(np.isin(ll, GROUND) & ~gg)
    keep = lab != 1
    c1 = miss(g, lab) - miss(segment(pts[keep]), lab[keep])
    road = np.sum((lab == 40) & ~g) - np.sum((lab[keep] == 40) & ~segment(pts[keep]))
    print(f"Patchwork++ KITTI scan {k}: strict F1 {f:.2f}; car points < 15 m ground {car}; "
          f"misses due to class 1: road {road}, ground classes {c1}")
    for shape in ["Ahead", "AheadAndBehind", "Bowl"]:
        line = f"  {shape}:"
        for deg in [0, 5, 10, 15, 20]:
            b = bend(pts, deg, shape)
            line += f" {deg}° {f1(segment(b), lab):.2f}"
        print(line)
print(f"Patchwork++ macro strict F1 {macro:.3f}")
PY
echo "--- cogrid-lidar (tests' printed measurements) ---"
cd "$root"
cargo test -q -p cogrid-lidar --release --test ground_robustness --test ground_bends -- --nocapture 2>&1 \
  | grep -E "F1|car points|misses|KITTI scan"
