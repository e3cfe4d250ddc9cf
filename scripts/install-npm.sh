#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Installs the Node tests' npm packages (tests/node/package-lock.json, exact versions)
# into BUILD_DIR/node/node_modules. Usage: scripts/install-npm.sh BUILD_DIR
# Idempotent: nothing is fetched again while the lock file is unchanged.
# Lifecycle scripts are off: puppeteer-core never downloads a browser (Debian's chromium is used).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
dest=${1:?usage: install-npm.sh BUILD_DIR}/node
mkdir -p "$dest"
if [ -d "$dest/node_modules" ] && cmp -s "$root/tests/node/package-lock.json" "$dest/package-lock.json"; then
  exit 0
fi
cp "$root/tests/node/package.json" "$root/tests/node/package-lock.json" "$dest/"
(cd "$dest" && npm ci --ignore-scripts --no-audit --no-fund --loglevel=error)
