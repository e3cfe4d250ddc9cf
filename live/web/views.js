// SPDX-License-Identifier: BSD-3-Clause
// The page's drawings: the polar profile, the orbiting swath, the counters.

/// Colour ramp (blue - cyan - yellow - red) for t in [0, 1].
function ramp(t) {
  t = Math.min(1, Math.max(0, t));
  const r = Math.round(255 * Math.min(1, Math.max(0, 2 * t - 0.5)));
  const g = Math.round(255 * Math.min(1, 2 * t, 2 - 2 * t + 0.5));
  const b = Math.round(255 * Math.max(0, 1 - 2 * t));
  return `rgb(${r},${g},${b})`;
}

export function drawProfile(canvas, cloud) {
  const ctx = canvas.getContext("2d");
  const w = canvas.width, h = canvas.height;
  ctx.fillStyle = "#000";
  ctx.fillRect(0, 0, w, h);
  let maxRange = 1;
  for (let i = 0; i < cloud.count; i++) maxRange = Math.max(maxRange, Math.hypot(cloud.x[i], cloud.y[i]));
  const ringStep = maxRange > 4 ? 2 : maxRange > 2 ? 1 : 0.5;
  const outer = Math.ceil(maxRange / ringStep) * ringStep;
  const scale = (Math.min(w, h) / 2 - 20) / outer;
  ctx.strokeStyle = "#333";
  ctx.fillStyle = "#9aa3ad";
  ctx.font = "12px sans-serif";
  for (let r = ringStep; r <= outer + 1e-9; r += ringStep) {
    ctx.beginPath();
    ctx.arc(w / 2, h / 2, r * scale, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.fillText(`${r} m`, w / 2 + r * scale + 2, h / 2 - 2);
  }
  ctx.fillStyle = "#3ddc84";
  for (let i = 0; i < cloud.count; i++) {
    ctx.fillRect(w / 2 + cloud.x[i] * scale - 1, h / 2 + cloud.y[i] * scale - 1, 2.5, 2.5);
  }
}

/// A point cloud seen by an orbiting camera (drag: orbit, wheel: zoom).
export class Swath {
  constructor(canvas, byIntensity) {
    this.canvas = canvas;
    this.byIntensity = byIntensity;
    this.cloud = null;
    this.yaw = -0.6;
    this.pitch = 0.5;
    this.zoom = 1;
    let drag = null;
    canvas.addEventListener("pointerdown", (e) => { drag = { x: e.clientX, y: e.clientY }; canvas.setPointerCapture(e.pointerId); });
    canvas.addEventListener("pointerup", () => { drag = null; });
    canvas.addEventListener("pointermove", (e) => {
      if (!drag) return;
      this.yaw += (e.clientX - drag.x) * 0.01;
      this.pitch = Math.min(1.5, Math.max(-1.5, this.pitch + (e.clientY - drag.y) * 0.01));
      drag = { x: e.clientX, y: e.clientY };
      this.draw();
    });
    canvas.addEventListener("wheel", (e) => { e.preventDefault(); this.zoom *= Math.exp(-e.deltaY * 0.001); this.draw(); },
                            { passive: false });
    byIntensity.addEventListener("change", () => this.draw());
  }

  set(cloud) { this.cloud = cloud; this.draw(); }

  draw() {
    const ctx = this.canvas.getContext("2d");
    const w = this.canvas.width, h = this.canvas.height;
    ctx.fillStyle = "#000";
    ctx.fillRect(0, 0, w, h);
    const c = this.cloud;
    if (!c || c.count === 0) return;
    const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    let imax = 1;
    for (let i = 0; i < c.count; i++) {
      lo[0] = Math.min(lo[0], c.x[i]); hi[0] = Math.max(hi[0], c.x[i]);
      lo[1] = Math.min(lo[1], c.y[i]); hi[1] = Math.max(hi[1], c.y[i]);
      lo[2] = Math.min(lo[2], c.z[i]); hi[2] = Math.max(hi[2], c.z[i]);
      imax = Math.max(imax, c.intensity[i]);
    }
    const mid = [0, 1, 2].map((k) => (lo[k] + hi[k]) / 2);
    const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-3);
    const scale = this.zoom * Math.min(w, h) / size;
    const cy = Math.cos(this.yaw), sy = Math.sin(this.yaw), cp = Math.cos(this.pitch), sp = Math.sin(this.pitch);
    const useIntensity = this.byIntensity.checked;
    const bins = 32;
    const colours = Array.from({ length: bins }, (_, k) => ramp(k / (bins - 1)));
    const zspan = Math.max(hi[2] - lo[2], 1e-6);
    for (let i = 0; i < c.count; i++) {
      const x = c.x[i] - mid[0], y = c.y[i] - mid[1], z = c.z[i] - mid[2];
      const u = cy * x - sy * y;        // yaw about z
      const v = sy * x + cy * y;
      const depthUp = cp * z - sp * v;  // pitch about the screen's horizontal axis
      const t = useIntensity ? c.intensity[i] / imax : (c.z[i] - lo[2]) / zspan;
      ctx.fillStyle = colours[Math.round(t * (bins - 1))];
      ctx.fillRect(w / 2 + u * scale, h / 2 - depthUp * scale, 1.5, 1.5);
    }
  }
}

const COUNTERS = [
  ["fps", "frames/s", (v) => v.toFixed(1)],
  ["frames", "frames", String],
  ["dropped", "dropped", String],
  ["incomplete", "incomplete", String],
  ["queue_depth", "queue depth", String],
  ["rays_with_peak", "rays with a peak", String],
  ["rays_in_fan", "rays in the fan", String],
  ["saturated_share", "saturated", (v) => `${(100 * v).toFixed(1)} %`],
  ["exposure_us", "exposure", (v) => `${v} µs`],
  ["laser", "laser", String],
  ["odometry_lag_s", "odometry lag", (v) => `${(1000 * v).toFixed(0)} ms`],
  ["disk_mb_s", "disk", (v) => `${v.toFixed(1)} MB/s`],
  ["disk_free_gb", "free space", (v) => `${v.toFixed(1)} GB`],
  ["camera_temperature_c", "camera temperature", (v) => `${v.toFixed(1)} °C`],
  ["cloud_points", "cloud points", String],
];

export function drawCounters(dl, status) {
  if (!dl.childElementCount) {
    for (const [key, label] of COUNTERS) {
      const row = document.createElement("div");
      row.innerHTML = `<dt>${label}</dt><dd id="count-${key}">-</dd>`;
      dl.appendChild(row);
    }
  }
  for (const [key, , format] of COUNTERS) {
    const v = status[key];
    dl.querySelector(`#count-${key}`).textContent = v === null || v === undefined ? "n/a" : format(v);
  }
}
