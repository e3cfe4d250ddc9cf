// SPDX-License-Identifier: BSD-3-Clause
// The LAS 1.4 file through @loaders.gl/las: header, count, coordinates (within the
// scale), intensity and GPS time equal the PLY's.
import assert from "node:assert/strict";
import fs from "node:fs";
import { createRequire } from "node:module";
import path from "node:path";
import { test } from "node:test";
import { pathToFileURL } from "node:url";

import { parse } from "@loaders.gl/core";

import { file, readPly } from "./formats_helpers.mjs";

const require = createRequire(import.meta.url);

// The LAS 1.4 loader (LAZRsLoader) initialises its WASM module from a URL, which Node's
// fetch cannot load from a file: its ES module build is given the module's bytes first.
async function lazRsLoader() {
  const dist = path.dirname(require.resolve('@loaders.gl/las'));
  const wasm = path.join(dist, 'libs/laz-rs-wasm');
  const init = (await import(pathToFileURL(path.join(wasm, 'laz_rs_wasm.js')))).default;
  await init({ module_or_path: fs.readFileSync(path.join(wasm, 'laz_rs_wasm_bg.wasm')) });
  return (await import(pathToFileURL(path.join(dist, 'index.js')))).LAZRsLoader;
}

test('the LAS header, points, intensity and GPS time equal the PLY', async () => {
  const bytes = fs.readFileSync(file('c.las'));
  const las = await parse(bytes, await lazRsLoader(), { worker: false, las: { fp64: true } });
  const ply = await readPly('c.ply');
  const h = las.loaderData;
  assert.equal(h.versionAsString, '1.4');
  assert.equal(h.pointsFormatId, 6);
  assert.equal(h.isCompressed, false);
  assert.equal(h.pointsCount, ply.count);
  assert.deepEqual(h.scale, [1e-4, 1e-4, 1e-4]);
  const pos = las.attributes.POSITION.value;
  const intensity = las.attributes.intensity.value;
  assert.equal(pos.length, 3 * ply.count);
  // GPS time is in each record at byte 22 of format 6; the loader does not expose it.
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  let worst = 0;
  const lo = [Infinity, Infinity, Infinity];
  const hi = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < ply.count; ++i) {
    for (let c = 0; c < 3; ++c) {
      worst = Math.max(worst, Math.abs(pos[3 * i + c] - ply.position[3 * i + c]));
      lo[c] = Math.min(lo[c], ply.position[3 * i + c]);
      hi[c] = Math.max(hi[c], ply.position[3 * i + c]);
    }
    assert.equal(intensity[i], Math.min(65535, Math.round(ply.intensity[i] * 257)));
    // loaders.gl hands PLY doubles over as float32
    assert.equal(Math.fround(view.getFloat64(h.pointsOffset + i * h.pointsStructSize + 22, true)), ply.time[i]);
  }
  assert.ok(worst <= 0.5e-4 + 1e-9, `coordinates ${worst} m from the PLY's, more than half the scale`);
  for (let c = 0; c < 3; ++c) {
    assert.ok(Math.abs(h.mins[c] - lo[c]) < 1e-9 && Math.abs(h.maxs[c] - hi[c]) < 1e-9, `bounds of axis ${c}`);
  }
});
