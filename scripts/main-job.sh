#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# README command (1): install dependencies, build, run the main job: the sensor design,
# then a virtual corridor drive of 400 frames processed into corridor.obj, corridor.ply
# and corridor.png, with the point count, the processing speed and the error against
# ground truth.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build"
out=${OMNIPROF_OUT:-$root/out}
frames=${OMNIPROF_FRAMES:-400}
omniprof="$root/build/apps/omniprof"
mkdir -p "$out"
"$omniprof" design --max-range 3 --max-error 0.01 --width 2320 --height 1728 \
  --pixel-size 7e-6 --magnification 0.75 --frame-rate 25 --sweep "$out/design"

echo
echo "== simulating a corridor drive of $frames frames"
"$omniprof" simulate corridor --output "$out/corridor" --frames "$frames" --overwrite
echo
echo "== processing it (extraction, eq. 6, odometry and mount) into corridor.obj and corridor.ply"
"$omniprof" process "$out/corridor" --output "$out/corridor.obj" --output "$out/corridor.ply"
echo
echo "== rendering corridor.png"
"$omniprof" view "$out/corridor.ply" --output "$out/corridor.png" --cut-above 2.3 --color-by height \
  --title "Virtual corridor, $frames frames (ceiling left out)"
echo
echo "== error against ground truth"
"$omniprof" evaluate "$out/corridor.ply" --truth "$out/corridor"
