// SPDX-License-Identifier: BSD-3-Clause
// Shared by the formats tests: where the clouds are (the formats_clouds fixture), and the
// PLY as loaders.gl's PLY reader sees it (the reference the other formats are held to).
import fs from "node:fs";
import path from "node:path";

import { parse } from "@loaders.gl/core";
import { PLYLoader } from "@loaders.gl/ply";

export const dir = process.env.OMNIPROF_CLOUDS;
if (!dir) throw new Error("OMNIPROF_CLOUDS must name the folder the formats fixture wrote");

export const file = (name) => path.join(dir, name);

export async function readPly(name) {
  const mesh = await parse(fs.readFileSync(file(name)), PLYLoader, { worker: false });
  const a = mesh.attributes;
  const column = (key) => {
    if (!a[key]) throw new Error(`the PLY reader found no '${key}' property`);
    return a[key].value;
  };
  return {
    count: mesh.header.vertexCount,
    position: column("POSITION"),
    intensity: column("intensity"),
    ray: column("ray"),
    frame: column("frame"),
    range_sigma: column("range_sigma"),
    time: column("time"),
  };
}
