#!/usr/bin/env bash
# README command (1): install dependencies, build, run the main job.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build"
out=${OMNIPROF_OUT:-$root/out}
mkdir -p "$out"
"$root/build/apps/omniprof" design --max-range 3 --max-error 0.01 --width 2320 --height 1728 \
  --pixel-size 7e-6 --magnification 0.75 --frame-rate 25 --sweep "$out/design"
