// SPDX-License-Identifier: BSD-3-Clause
// Shared by the live-view tests: a simulated dataset, `omniprof serve` on it, and readers of
// the files the CLI writes (sensor.json, profile CSV, binary PLY) to compare against.
import { execFileSync, spawn } from "node:child_process";
import fs from "node:fs";
import path from "node:path";

export const OMNIPROF = process.env.OMNIPROF;
export const WORK = process.env.WORK;

export function run(...args) {
  return execFileSync(OMNIPROF, args, { encoding: "utf8", stdio: ["ignore", "pipe", "pipe"] });
}

/// A 20-frame corridor drive in WORK/corridor (PNG frames, so that `extract` reads them).
export function makeDataset() {
  fs.mkdirSync(WORK, { recursive: true });
  const dir = path.join(WORK, "corridor");
  run("simulate", "corridor", "--output", dir, "--frames", "20", "--format", "png", "--overwrite");
  return dir;
}

/// Starts `omniprof serve`; resolves once it listens. stop() sends SIGTERM and resolves to its JSON.
export function serve(args) {
  const child = spawn(OMNIPROF, ["serve", ...args, "--json"], { stdio: ["ignore", "pipe", "pipe"] });
  let stdout = "", stderr = "";
  child.stdout.on("data", (d) => { stdout += d; });
  // "close", not "exit": only then has all of the child's stdout been read.
  const exited = new Promise((resolve) => child.on("close", (code) => resolve(code)));
  const ready = new Promise((resolve, reject) => {
    child.stderr.on("data", (d) => {
      stderr += d;
      const m = /serving http:\/\/([^/]+)\//.exec(stderr);
      if (m) resolve(m[1]);
    });
    exited.then((code) => reject(new Error(`omniprof serve exited (${code}): ${stderr}`)));
  });
  return {
    ready,
    stderr: () => stderr,
    async stop() {
      child.kill("SIGTERM");
      const code = await exited;
      if (code !== 0) throw new Error(`omniprof serve exited with ${code}: ${stderr}`);
      return JSON.parse(stdout);
    },
  };
}

/// Sensor-frame points of one frame from `omniprof extract` (CONTRACT: eq. 6 on each radius).
export function extractPoints(dataset, frameIndex) {
  const sensor = JSON.parse(fs.readFileSync(path.join(dataset, "sensor.json"), "utf8"));
  const frames = fs.readdirSync(path.join(dataset, "frames")).sort();
  const csv = path.join(WORK, `extract_${frameIndex}.csv`);
  run("extract", path.join(dataset, "frames", frames[frameIndex]), "--sensor", path.join(dataset, "sensor.json"),
      "--output", csv);
  const a = sensor.mirror.curvature ?? 1 / (4 * sensor.mirror.focal_length);
  const b = sensor.laser.baseline;
  const rays = sensor.extraction?.rays ?? 2048;
  const mm = sensor.camera.pixel_size / sensor.lens.magnification;
  const points = new Map();
  for (const line of fs.readFileSync(csv, "utf8").trim().split("\n").slice(1)) {
    const [ray, radius] = line.split(",").map(Number);
    const r = radius * mm;
    const rho = ((1 + 4 * a * b) / (1 - 4 * a * a * r * r)) * r;
    const phi = (2 * Math.PI * ray) / rays;
    points.set(ray, [rho * Math.cos(phi), rho * Math.sin(phi), -b]);
  }
  return points;
}

/// Vertices of a binary little-endian PLY as objects keyed by property name.
export function readPly(file) {
  const buf = fs.readFileSync(file);
  const end = buf.indexOf("end_header\n") + "end_header\n".length;
  const header = buf.subarray(0, end).toString("latin1").split("\n");
  const sizes = { float: 4, float32: 4, int: 4, int32: 4, uint: 4, uint32: 4, double: 8, uchar: 1, uint8: 1 };
  let count = 0;
  const props = [];
  for (const line of header) {
    const w = line.trim().split(/\s+/);
    if (w[0] === "element" && w[1] === "vertex") count = Number(w[2]);
    if (w[0] === "property") props.push({ type: w[1], name: w[2] });
  }
  const step = props.reduce((s, p) => s + sizes[p.type], 0);
  const dv = new DataView(buf.buffer, buf.byteOffset + end, count * step);
  const out = [];
  for (let i = 0; i < count; i++) {
    const v = {};
    let off = i * step;
    for (const p of props) {
      if (p.type.startsWith("float")) v[p.name] = dv.getFloat32(off, true);
      else if (p.type === "double") v[p.name] = dv.getFloat64(off, true);
      else if (p.type.startsWith("u")) v[p.name] = p.type.includes("char") || p.type === "uint8" ? dv.getUint8(off) : dv.getUint32(off, true);
      else v[p.name] = dv.getInt32(off, true);
      off += sizes[p.type];
    }
    out.push(v);
  }
  return out;
}

/// Resolves when `pred()` holds, checking at every event of `emitter` named `event`.
export function until(emitter, event, pred) {
  return new Promise((resolve) => {
    const check = () => {
      if (pred()) {
        emitter.off?.(event, check);
        resolve();
      }
    };
    emitter.on(event, check);
    check();
  });
}
