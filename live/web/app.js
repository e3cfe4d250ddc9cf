// SPDX-License-Identifier: BSD-3-Clause
// The live page: a Foxglove WebSocket v1 client of the server that served it.
import { decodeCompressedImage, decodePointCloud2 } from "./cdr.js";
import { Swath, drawCounters, drawProfile } from "./views.js";

const $ = (id) => document.getElementById(id);
const swath = new Swath($("swath"), $("by-intensity"));
// What the page has shown, for people and for the browser test.
const live = { profiles: 0, images: 0, statuses: 0, cloudPoints: 0, connected: false };
window.omniprofLive = live;

const handlers = {
  "/omniprof/profile": (buf, off, len) => {
    drawProfile($("profile"), decodePointCloud2(buf, off, len));
    live.profiles++;
  },
  "/omniprof/cloud": (buf, off, len) => {
    const cloud = decodePointCloud2(buf, off, len);
    swath.set(cloud);
    live.cloudPoints = cloud.count;
    $("swath-points").textContent = `${cloud.count} points`;
  },
  "/omniprof/image": (buf, off, len) => {
    const image = decodeCompressedImage(buf, off, len);
    const img = $("camera");
    const old = img.src;
    img.src = URL.createObjectURL(new Blob([image.data], { type: `image/${image.format}` }));
    if (old) URL.revokeObjectURL(old);
    live.images++;
  },
  "/omniprof/status": (buf, off, len) => {
    const status = JSON.parse(new TextDecoder().decode(new Uint8Array(buf, off, len)));
    drawCounters($("counters"), status);
    $("source").textContent = status.source;
    showBanner(status);
    live.statuses++;
  },
};

function showBanner(status) {
  const problems = [];
  if (status.camera_lost) problems.push("camera lost");
  if (status.odometry_lost) problems.push("odometry lost");
  if (status.laser === "off") problems.push("laser off");
  setBanner(problems.join(" · "));
}

function setBanner(text) {
  $("banner").hidden = text === "";
  $("banner").textContent = text;
}

function setConnection(text, ok) {
  $("connection").textContent = text;
  $("connection").className = `pill ${ok ? "ok" : "bad"}`;
}

function connect() {
  const ws = new WebSocket(`ws://${location.host}/`, ["foxglove.websocket.v1"]);
  ws.binaryType = "arraybuffer";
  const bySubscription = new Map();
  let nextId = 1;
  ws.onopen = () => { setConnection("connected", true); live.connected = true; };
  ws.onclose = () => {
    setConnection("disconnected, retrying", false);
    setBanner("connection to the instrument lost");
    live.connected = false;
    setTimeout(connect, 2000);
  };
  ws.onmessage = (event) => {
    if (typeof event.data === "string") {
      const msg = JSON.parse(event.data);
      if (msg.op !== "advertise") return;
      const subscriptions = [];
      for (const channel of msg.channels) {
        if (!handlers[channel.topic]) continue;
        const id = nextId++;
        bySubscription.set(id, handlers[channel.topic]);
        subscriptions.push({ id, channelId: channel.id });
      }
      ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
      return;
    }
    const view = new DataView(event.data);
    if (view.getUint8(0) !== 1) return;  // MessageData only
    const handler = bySubscription.get(view.getUint32(1, true));
    if (handler) handler(event.data, 13, event.data.byteLength - 13);
  };
}

connect();
