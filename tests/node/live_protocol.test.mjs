// SPDX-License-Identifier: BSD-3-Clause
// `omniprof serve` against the Foxglove reference client (@foxglove/ws-protocol over ws):
// handshake, advertise, every channel subscribed and decoded with the ROS 2 CDR reader of
// @foxglove/rosmsg2-serialization, the points checked against `omniprof extract` and
// `omniprof process` of the same frames, while 20 more clients and one that never reads
// are connected: the replay still serves every frame.
import assert from "node:assert/strict";
import { EventEmitter } from "node:events";
import path from "node:path";
import { test } from "node:test";

import { parse } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import wsProtocol from "@foxglove/ws-protocol";
import WebSocket from "ws";

import { extractPoints, makeDataset, readPly, run, serve, until, WORK } from "./live_helpers.mjs";

const { FoxgloveClient } = wsProtocol; // a CommonJS package: its named exports come through the default one

const TOPICS = ["/omniprof/profile", "/omniprof/cloud", "/tf", "/omniprof/image", "/omniprof/status"];

function connect(address) {
  return new FoxgloveClient({ ws: new WebSocket(`ws://${address}/`, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
}

/// A client that subscribes to everything and then stops reading its socket.
function stuckClient(address) {
  const ws = new WebSocket(`ws://${address}/`, ["foxglove.websocket.v1"]);
  ws.on("message", (data, binary) => {
    if (binary) return;
    const msg = JSON.parse(data.toString());
    if (msg.op !== "advertise") return;
    ws.send(JSON.stringify({ op: "subscribe", subscriptions: msg.channels.map((c) => ({ id: c.id, channelId: c.id })) }));
    ws._socket.pause();
  });
  return ws;
}

function cloudPoints(msg) {
  const off = Object.fromEntries(msg.fields.map((f) => [f.name, f.offset]));
  const dv = new DataView(msg.data.buffer, msg.data.byteOffset, msg.data.byteLength);
  const pts = [];
  for (let i = 0; i < msg.width * msg.height; i++) {
    const b = i * msg.point_step;
    pts.push({ x: dv.getFloat32(b + off.x, true), y: dv.getFloat32(b + off.y, true), z: dv.getFloat32(b + off.z, true),
               ray: dv.getInt32(b + off.ray, true), frame: dv.getInt32(b + off.frame, true),
               time: dv.getFloat64(b + off.time, true) });
  }
  return pts;
}

test("omniprof serve speaks the Foxglove WebSocket protocol", { timeout: 120_000 }, async () => {
  const dataset = makeDataset();
  const server = serve([dataset, "--listen", "127.0.0.1:8765", "--rate", "8"]);
  const address = await server.ready;

  const client = connect(address);
  const events = new EventEmitter();
  let serverInfo = null;
  const channels = new Map();   // id -> channel
  const latest = new Map();     // topic -> decoded message
  const readers = new Map();    // subscription id -> {topic, decode}
  client.on("serverInfo", (info) => { serverInfo = info; events.emit("update"); });
  client.on("error", (e) => { throw e; });
  client.on("advertise", (list) => {
    for (const c of list) {
      channels.set(c.id, c);
      const decode = c.encoding === "cdr"
        ? ((reader) => (dv) => reader.readMessage(dv))(new MessageReader(parse(c.schema, { ros2: true })))
        : (dv) => JSON.parse(new TextDecoder().decode(dv));
      readers.set(client.subscribe(c.id), { topic: c.topic, decode });
    }
    events.emit("update");
  });
  client.on("message", ({ subscriptionId, data }) => {
    const r = readers.get(subscriptionId);
    latest.set(r.topic, r.decode(data));
    events.emit("update");
  });

  const crowd = Array.from({ length: 20 }, () => stuckClient(address));
  crowd.push(...Array.from({ length: 20 }, () => connect(address)).map((c) => {
    c.on("advertise", (list) => list.forEach((ch) => c.subscribe(ch.id)));
    return c;
  }));

  await until(events, "update", () => latest.get("/omniprof/status")?.frames === 20 && latest.has("/omniprof/profile")
                                   && latest.has("/omniprof/image") && latest.has("/tf") && latest.has("/omniprof/cloud")
                                   && latest.get("/omniprof/cloud").width > 0);
  assert.equal(serverInfo.name, "omniprof");
  assert.deepEqual([...channels.values()].map((c) => c.topic).sort(), [...TOPICS].sort());
  for (const c of channels.values()) {
    if (c.topic === "/omniprof/status") {
      assert.equal(c.schemaEncoding, "jsonschema");
      assert.equal(JSON.parse(c.schema).type, "object");
    } else {
      assert.equal(c.encoding, "cdr");
      assert.equal(c.schemaEncoding, "ros2msg");
    }
  }

  // The current profile, in the sensor frame, equals `extract` of its frame to float precision.
  const profile = latest.get("/omniprof/profile");
  assert.equal(profile.header.frame_id, "sensor");
  const pts = cloudPoints(profile);
  assert.ok(pts.length > 500, `${pts.length} points`);
  const frame = pts[0].frame;
  // Every point carries its frame's time (seconds, float64), the header's stamp.
  const stamp = profile.header.stamp.sec + profile.header.stamp.nanosec * 1e-9;
  for (const p of pts) assert.ok(Math.abs(p.time - stamp) < 1e-6, `point time ${p.time} vs stamp ${stamp}`);
  const expected = extractPoints(dataset, frame);
  assert.equal(pts.length, expected.size);
  for (const p of pts) {
    const e = expected.get(p.ray);
    assert.ok(e, `ray ${p.ray} has no peak in extract's CSV`);
    const tol = 5e-6;  // metres: the CSV keeps 4 decimals of a pixel radius, the message float32
    assert.ok(Math.abs(p.x - e[0]) < tol && Math.abs(p.y - e[1]) < tol && Math.abs(p.z - e[2]) < tol,
              `ray ${p.ray}: ${[p.x, p.y, p.z]} vs ${e}`);
  }

  // The world cloud holds every frame's points, as `process` writes them.
  const ply = path.join(WORK, "corridor.ply");
  run("process", dataset, "--output", ply);
  const world = readPly(ply);
  const key = (v) => `${v.frame}/${v.ray}`;
  const byKey = new Map(world.map((v) => [key(v), v]));
  await until(events, "update", () => latest.get("/omniprof/cloud").width === world.length);
  for (const p of cloudPoints(latest.get("/omniprof/cloud"))) {
    const v = byKey.get(key(p));
    assert.ok(v, `world point ${key(p)} is not in process's cloud`);
    assert.ok(Math.abs(p.x - v.x) < 1e-5 && Math.abs(p.y - v.y) < 1e-5 && Math.abs(p.z - v.z) < 1e-5, key(p));
  }

  const tf = latest.get("/tf");
  assert.deepEqual(tf.transforms.map((t) => `${t.header.frame_id}->${t.child_frame_id}`), ["base->sensor", "world->base"]);
  const image = latest.get("/omniprof/image");
  assert.equal(image.format, "jpeg");
  assert.deepEqual([...image.data.subarray(0, 2)], [0xff, 0xd8]);

  client.close();
  crowd.forEach((c) => (c.terminate ? c.terminate() : c.close()));
  const totals = await server.stop();
  // The clients never cost the replay a frame.
  assert.equal(totals.frames, 20);
  assert.ok(totals.clients >= 41, JSON.stringify(totals));
});

test("serve refuses a bad --listen as a usage error and a port in use clearly", { timeout: 60_000 }, async () => {
  const dataset = path.join(WORK, "corridor");
  assert.throws(() => run("serve", dataset, "--listen", "nonsense:1"), (e) => e.status !== 0 && /--listen/.test(e.stderr));
  const first = serve([dataset, "--listen", "127.0.0.1:8766", "--rate", "50"]);
  await first.ready;
  assert.throws(() => run("serve", dataset, "--listen", "127.0.0.1:8766"),
                (e) => e.status === 1 && /cannot listen on 127\.0\.0\.1:8766.*in use/.test(e.stderr));
  await first.stop();
});

test("capture --serve publishes while it records and records every frame", { timeout: 120_000 }, async () => {
  const { spawn } = await import("node:child_process");
  const out = path.join(WORK, "captured");
  const child = spawn(process.env.OMNIPROF, ["capture", "sim:corridor", "--output", out, "--overwrite", "--frames", "40",
                                             "--rate", "10", "--serve", "127.0.0.1:8767", "--json"],
                      { stdio: ["ignore", "pipe", "pipe"] });
  let stdout = "", stderr = "";
  child.stdout.on("data", (d) => { stdout += d; });
  const exited = new Promise((resolve) => child.on("close", resolve));  // stdout fully read
  const address = await new Promise((resolve, reject) => {
    child.stderr.on("data", (d) => {
      stderr += d;
      const m = /live view at http:\/\/([^/]+)\//.exec(stderr);
      if (m) resolve(m[1]);
    });
    exited.then((code) => reject(new Error(`capture exited (${code}) before serving: ${stderr}`)));
  });
  const client = connect(address);
  const stuck = stuckClient(address);
  const seen = new Set();
  let statuses = 0;
  const subs = new Map();
  client.on("advertise", (list) => {
    for (const c of list) subs.set(client.subscribe(c.id), c);
  });
  client.on("message", ({ subscriptionId, data }) => {
    const c = subs.get(subscriptionId);
    if (c.topic === "/omniprof/profile") {
      const msg = new MessageReader(parse(c.schema, { ros2: true })).readMessage(data);
      seen.add(cloudPoints(msg)[0]?.frame);
    }
    if (c.topic === "/omniprof/status") statuses++;
  });
  assert.equal(await exited, 0, stderr);
  client.close();
  stuck.terminate();
  const summary = JSON.parse(stdout);
  assert.equal(summary.frames, 40);
  assert.equal(summary.dropped, 0);
  assert.equal(summary.profiles, 40);
  assert.ok(seen.size >= 5, `profiles of ${seen.size} frames seen`);
  assert.ok(statuses >= 1);
});
