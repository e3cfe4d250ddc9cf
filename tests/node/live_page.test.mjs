// SPDX-License-Identifier: BSD-3-Clause
// The live page in Debian's headless chromium (puppeteer-core, no browser download) against
// `omniprof serve --loop`: the swath fills, the counters show the status, the camera image
// and profile arrive, no console error, and a screenshot (kept in the build tree) that is
// not blank.
import assert from "node:assert/strict";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { test } from "node:test";

import puppeteer from "puppeteer-core";

import { makeDataset, serve, WORK } from "./live_helpers.mjs";

const MIN_POINTS = 5000;

test("the live page shows the swath, the camera and the counters", { timeout: 180_000 }, async () => {
  const dataset = makeDataset();
  // 2 Hz: the swath passes MIN_POINTS after 4 of the 20 frames, so the checks below have the
  // rest of the 10 s loop before --loop restarts it and clears the swath.
  const server = serve([dataset, "--listen", "127.0.0.1:8770", "--rate", "2", "--loop"]);
  const address = await server.ready;
  const profileDir = fs.mkdtempSync(path.join(os.tmpdir(), "omniprof-chromium-"));
  const browser = await puppeteer.launch({
    executablePath: process.env.CHROMIUM ?? "/usr/bin/chromium",
    headless: true,
    userDataDir: profileDir,
    args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
           "--disable-component-update", "--disable-sync", "--disable-dev-shm-usage"],
  });
  try {
    const page = await browser.newPage();
    await page.setViewport({ width: 1280, height: 1100 });
    const errors = [];
    page.on("console", (m) => { if (m.type() === "error") errors.push(m.text()); });
    page.on("pageerror", (e) => errors.push(e.message));
    page.on("requestfailed", (r) => errors.push(`request failed: ${r.url()}`));
    await page.goto(`http://${address}/`, { waitUntil: "load" });
    await page.waitForFunction((n) => {
      const l = window.omniprofLive;
      return l.cloudPoints >= n && l.profiles > 0 && l.images > 0 && l.statuses > 1;
    }, { timeout: 120_000, polling: 200 }, MIN_POINTS);

    const text = (sel) => page.$eval(sel, (e) => e.textContent);
    assert.match(await text("#swath-points"), /^\d+ points$/);
    assert.ok(Number((await text("#swath-points")).split(" ")[0]) >= MIN_POINTS);
    assert.ok(Number(await text("#count-frames")) > 0);
    assert.ok(Number(await text("#count-rays_in_fan")) > 1000);
    assert.ok(Number(await text("#count-rays_with_peak")) > 0);
    assert.equal(await text("#count-laser"), "unknown");
    assert.equal(await text("#connection"), "connected");
    assert.match(await text("#source"), /^replay:/);
    assert.equal(await page.$eval("#banner", (e) => e.hidden), true);
    assert.ok(await page.$eval("#camera", (e) => e.complete && e.naturalWidth > 0));

    const shot = path.join(WORK, "live_page.png");
    const png = await page.screenshot({ path: shot, fullPage: true });
    // Read the saved screenshot back and count the lit pixels where the swath is drawn
    // (its canvas is black where there are no points).
    const box = await page.$eval("#swath", (e) => {
      const r = e.getBoundingClientRect();
      return { x: r.left + window.scrollX, y: r.top + window.scrollY, w: r.width, h: r.height };
    });
    const lit = await page.evaluate(async (b64, b) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement("canvas");
      c.width = Math.floor(b.w);
      c.height = Math.floor(b.h);
      const ctx = c.getContext("2d");
      ctx.drawImage(img, -b.x, -b.y);
      const d = ctx.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < d.length; i += 4) if (d[i] + d[i + 1] + d[i + 2] > 120) n++;
      return n / (d.length / 4);
    }, Buffer.from(png).toString("base64"), box);
    assert.ok(fs.statSync(shot).size > 10_000);
    // A blank canvas is 0 %; a swath of MIN_POINTS about 0.5-1 %.
    assert.ok(lit > 0.001, `only ${(100 * lit).toFixed(2)} % of the swath is lit in the screenshot`);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    fs.rmSync(profileDir, { recursive: true, force: true });
    await server.stop();
  }
});
