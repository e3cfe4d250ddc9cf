#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# README command (2): install dependencies, build, run the whole test suite.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh" "$root/build"
ctest --test-dir "$root/build" --output-on-failure -j "${OMNIPROF_JOBS:-2}" --timeout 900
