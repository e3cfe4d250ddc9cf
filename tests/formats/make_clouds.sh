#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The formats fixture: a short simulated corridor drive (odometry, a rotated mount)
# processed into every cloud format, and a capture with its ROS 2 recording (--mcap),
# for the tests with outside readers.
# Usage: make_clouds.sh OMNIPROF WORK
set -euo pipefail
omniprof=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
"$omniprof" simulate corridor --frames 24 --output "$work/ds" >/dev/null
"$omniprof" process "$work/ds" --output "$work/c.ply" --output "$work/c.pcd" --output "$work/c.obj" \
  --output "$work/c.las" --output "$work/c.mcap" --json >"$work/process.json"
"$omniprof" process "$work/ds" --output "$work/color.ply" --color height --output "$work/organized.pcd" \
  --organized >/dev/null
"$omniprof" capture "sim:corridor?frames=12" --output "$work/cap" --cloud "$work/cap.ply" --mcap "$work/cap.mcap" \
  --json --quiet >"$work/capture.json"
