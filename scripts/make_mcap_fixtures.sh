#!/usr/bin/env bash
# Writes the MCAP fixtures of the Rust MCAP reader with the official Python
# writer (mcap-ros2-support, from the package registry) from the KITTI extract:
# small bags into crates/lidar/tests/data/mcap/ (kept in the repository) and
# the full-size bag into target/mcap-fixtures/ (not kept; the test that reads
# it skips when it is absent).
#
#   scripts/make_mcap_fixtures.sh [KITTI_DIR]
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
kitti="${1:-$root/../shared/data/kitti-odom-00-first6}"
venv="${MCAP_VENV:-$root/target/mcap-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
    "$venv/bin/pip" install --quiet mcap mcap-ros2-support numpy
fi
"$venv/bin/python" "$root/scripts/make_mcap_fixtures.py" "$kitti" \
    "$root/crates/lidar/tests/data/mcap" "$root/target/mcap-fixtures"
