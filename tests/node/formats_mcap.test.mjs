// SPDX-License-Identifier: BSD-3-Clause
// The MCAP file through @mcap/core's indexed reader and @foxglove/rosmsg2-serialization:
// every PointCloud2 decodes, its points through the TF chain are the PLY's, the chain
// is the odometry and the mount. The messages are the live view's (docs/live.md).
import assert from "node:assert/strict";
import fs from "node:fs";
import { test } from "node:test";

import { parse as parseDefinition } from "@foxglove/rosmsg";
import { MessageReader } from "@foxglove/rosmsg2-serialization";
import { McapIndexedReader } from "@mcap/core";
import { FileHandleReadable } from "@mcap/nodejs";

import { file, readPly } from "./formats_helpers.mjs";

// Quaternion {x, y, z, w} algebra, enough to apply and compare rigid transforms.
const qmul = (a, b) => ({
  w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
  x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
  y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
  z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
});
const rotate = (q, v) => {
  const r = qmul(qmul(q, { w: 0, ...v }), { w: q.w, x: -q.x, y: -q.y, z: -q.z });
  return { x: r.x, y: r.y, z: r.z };
};
const apply = (t, v) => {
  const r = rotate(t.rotation, v);
  return { x: r.x + t.translation.x, y: r.y + t.translation.y, z: r.z + t.translation.z };
};
const slerp = (a, b, s) => {
  let dot = a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
  const sign = dot < 0 ? -1 : 1;
  dot = Math.min(1, Math.abs(dot));
  const th = Math.acos(dot);
  const [ka, kb] = th < 1e-12 ? [1 - s, s] : [Math.sin((1 - s) * th) / Math.sin(th), Math.sin(s * th) / Math.sin(th)];
  return { w: ka * a.w + sign * kb * b.w, x: ka * a.x + sign * kb * b.x, y: ka * a.y + sign * kb * b.y, z: ka * a.z + sign * kb * b.z };
};
const sameRotation = (a, b, tol) => Math.abs(Math.abs(a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z) - 1) < tol;
const ns = (stamp) => BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nanosec);

function odometryAt(dataset, tNs) {
  const rows = fs.readFileSync(file(`${dataset}/odometry.csv`), 'utf8').trim().split('\n').slice(1).map((l) => l.split(','));
  const t = rows.map((r) => BigInt(r[0]));
  const k = t.findIndex((v) => v > tNs);
  assert.ok(k > 0, `odometry does not bracket ${tNs}`);
  const [a, b] = [rows[k - 1].map(Number), rows[k].map(Number)];
  const s = Number(tNs - t[k - 1]) / Number(t[k] - t[k - 1]);
  return {
    translation: { x: a[1] + s * (b[1] - a[1]), y: a[2] + s * (b[2] - a[2]), z: a[3] + s * (b[3] - a[3]) },
    rotation: slerp({ w: a[4], x: a[5], y: a[6], z: a[7] }, { w: b[4], x: b[5], y: b[6], z: b[7] }, s),
  };
}

async function readMcap(name) {
  const handle = await fs.promises.open(file(name));
  try {
    const reader = await McapIndexedReader.Initialize({ readable: new FileHandleReadable(handle) });
    const decoders = new Map();
    for (const [id, schema] of reader.schemasById) {
      assert.equal(schema.encoding, 'ros2msg');
      decoders.set(id, new MessageReader(parseDefinition(new TextDecoder().decode(schema.data), { ros2: true })));
    }
    const messages = [];
    for await (const m of reader.readMessages()) {
      const channel = reader.channelsById.get(m.channelId);
      messages.push({ topic: channel.topic, logTime: m.logTime, msg: decoders.get(channel.schemaId).readMessage(m.data) });
    }
    return { reader, messages };
  } finally {
    await handle.close();
  }
}

// process --output c.mcap, and capture --mcap cap.mcap beside --cloud cap.ply.
const recordings = [
  { mcap: 'c.mcap', ply: 'c.ply', dataset: 'ds' },
  { mcap: 'cap.mcap', ply: 'cap.ply', dataset: 'cap' },
];

for (const { mcap, ply: plyName, dataset } of recordings) {
test(`${mcap}: the summary indexes every message on the ROS 2 topics`, async () => {
  const { reader, messages } = await readMcap(mcap);
  assert.equal(reader.header.profile, 'ros2');
  assert.ok(reader.chunkIndexes.length >= 1);
  const topics = new Map([...reader.channelsById.values()].map((c) => [c.topic, c]));
  assert.deepEqual([...topics.keys()].sort(), ['/omniprof/profile', '/tf', '/tf_static']);
  for (const c of topics.values()) {
    assert.equal(c.messageEncoding, 'cdr');
    assert.match(c.metadata.get('offered_qos_profiles'), /reliability: 1/);
  }
  assert.match(topics.get('/tf_static').metadata.get('offered_qos_profiles'), /durability: 1/);
  const schemas = [...reader.schemasById.values()].map((s) => s.name).sort();
  assert.deepEqual(schemas, ['sensor_msgs/msg/PointCloud2', 'tf2_msgs/msg/TFMessage']);
  assert.equal(Number(reader.statistics.messageCount), messages.length);
  const clouds = messages.filter((m) => m.topic === '/omniprof/profile').length;
  assert.equal(messages.filter((m) => m.topic === '/tf').length, clouds);
  assert.equal(messages.filter((m) => m.topic === '/tf_static').length, 1);
});

test(`${mcap}: every PointCloud2 through the TF chain equals ${plyName}, field by field`, async () => {
  const { messages } = await readMcap(mcap);
  const ply = await readPly(plyName);
  const mount = JSON.parse(fs.readFileSync(file(`${dataset}/sensor.json`), 'utf8')).mount;
  const stat = messages.find((m) => m.topic === '/tf_static').msg.transforms[0];
  assert.equal(stat.header.frame_id, 'base');
  assert.equal(stat.child_frame_id, 'sensor');
  const [mw, mx, my, mz] = mount.rotation;
  assert.ok(sameRotation(stat.transform.rotation, { w: mw, x: mx, y: my, z: mz }, 1e-12));
  ['x', 'y', 'z'].forEach((k, i) => assert.ok(Math.abs(stat.transform.translation[k] - mount.translation[i]) < 1e-12));

  let worldBase = null;
  let n = 0;
  let worst = 0;
  for (const { topic, logTime, msg } of messages) {
    if (topic === '/tf') {
      const tf = msg.transforms[0];
      assert.equal(tf.header.frame_id, 'world');
      assert.equal(tf.child_frame_id, 'base');
      assert.equal(ns(tf.header.stamp), logTime);
      const odo = odometryAt(dataset, logTime);
      ['x', 'y', 'z'].forEach((k) => assert.ok(Math.abs(tf.transform.translation[k] - odo.translation[k]) < 1e-9, k));
      assert.ok(sameRotation(tf.transform.rotation, odo.rotation, 1e-9));
      worldBase = tf.transform;
      continue;
    }
    if (topic !== '/omniprof/profile') continue;
    assert.equal(msg.header.frame_id, 'sensor');
    assert.equal(ns(msg.header.stamp), logTime);
    const field = Object.fromEntries(msg.fields.map((f) => [f.name, f]));
    assert.deepEqual(Object.keys(field), ['x', 'y', 'z', 'intensity', 'ray', 'frame', 'range_sigma', 'time']);
    assert.equal(msg.height, 1);
    assert.equal(msg.data.length, msg.width * msg.point_step);
    const view = new DataView(msg.data.buffer, msg.data.byteOffset, msg.data.byteLength);
    for (let i = 0; i < msg.width; ++i, ++n) {
      const at = i * msg.point_step;
      const f32 = (name) => view.getFloat32(at + field[name].offset, true);
      const world = apply(worldBase, apply(stat.transform, { x: f32('x'), y: f32('y'), z: f32('z') }));
      ['x', 'y', 'z'].forEach((k, c) => {
        worst = Math.max(worst, Math.abs(world[k] - ply.position[3 * n + c]));
      });
      assert.equal(f32('intensity'), ply.intensity[n]);
      assert.equal(f32('range_sigma'), ply.range_sigma[n]);
      assert.equal(view.getInt32(at + field.ray.offset, true), ply.ray[n]);
      assert.equal(view.getInt32(at + field.frame.offset, true), ply.frame[n]);
      const time = view.getFloat64(at + field.time.offset, true);
      assert.equal(Math.fround(time), ply.time[n]);  // loaders.gl hands PLY doubles over as float32
      assert.equal(Math.round(time * 1e9), Number(logTime));
    }
  }
  assert.equal(n, ply.count);
  assert.ok(n > 1000, `only ${n} points`);
  assert.ok(worst < 2e-5, `sensor points through the TF chain are ${worst} m from the PLY's`);
});
}
