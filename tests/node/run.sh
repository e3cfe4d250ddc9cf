#!/bin/sh
# SPDX-License-Identifier: BSD-3-Clause
# Runs one Node test (live view, formats) from NODE_DIR (BUILD_DIR/node, where scripts/install-npm.sh put
# node_modules): ES modules resolve packages from their own folder, so the test files are
# copied there first. Usage: run.sh NODE_DIR TEST.mjs  (OMNIPROF and WORK in the environment)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
dest=$1
cp "$here"/*.mjs "$dest/"
cd "$dest"
exec node --test --test-reporter=spec "$dest/$2"
