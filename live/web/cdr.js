// SPDX-License-Identifier: BSD-3-Clause
// Reads the ROS 2 CDR messages the server sends (little-endian XCDR1, alignment counted
// after the 4-byte encapsulation header): PointCloud2 and CompressedImage.
class CdrReader {
  constructor(buffer, offset, length) {
    this.view = new DataView(buffer, offset, length);
    this.bytes = new Uint8Array(buffer, offset, length);
    this.pos = 4;
  }
  align(n) { this.pos += (n - ((this.pos - 4) % n)) % n; }
  u8() { return this.view.getUint8(this.pos++); }
  u32() { this.align(4); const v = this.view.getUint32(this.pos, true); this.pos += 4; return v; }
  i32() { this.align(4); const v = this.view.getInt32(this.pos, true); this.pos += 4; return v; }
  string() {
    const n = this.u32();
    const s = new TextDecoder().decode(this.bytes.subarray(this.pos, this.pos + n - 1));
    this.pos += n;
    return s;
  }
  bytesSeq() {
    const n = this.u32();
    const b = this.bytes.subarray(this.pos, this.pos + n);
    this.pos += n;
    return b;
  }
  header() { return { sec: this.i32(), nanosec: this.u32(), frameId: this.string() }; }
}

/// {x, y, z, intensity: Float32Array, count}
export function decodePointCloud2(buffer, offset, length) {
  const r = new CdrReader(buffer, offset, length);
  const header = r.header();
  const height = r.u32();
  const width = r.u32();
  const fields = {};
  const nFields = r.u32();
  for (let i = 0; i < nFields; i++) {
    const name = r.string();
    const fieldOffset = r.u32();
    const datatype = r.u8();
    r.u32();
    fields[name] = { offset: fieldOffset, datatype };
  }
  r.u8();  // is_bigendian: the server always sends little endian
  const step = r.u32();
  r.u32();  // row_step
  const data = r.bytesSeq();
  const count = width * height;
  const dv = new DataView(data.buffer, data.byteOffset, data.byteLength);
  const out = { header, count, x: new Float32Array(count), y: new Float32Array(count), z: new Float32Array(count),
                intensity: new Float32Array(count) };
  for (let i = 0; i < count; i++) {
    const base = i * step;
    out.x[i] = dv.getFloat32(base + fields.x.offset, true);
    out.y[i] = dv.getFloat32(base + fields.y.offset, true);
    out.z[i] = dv.getFloat32(base + fields.z.offset, true);
    out.intensity[i] = fields.intensity ? dv.getFloat32(base + fields.intensity.offset, true) : 0;
  }
  return out;
}

/// {format, data: Uint8Array}
export function decodeCompressedImage(buffer, offset, length) {
  const r = new CdrReader(buffer, offset, length);
  r.header();
  const format = r.string();
  return { format, data: r.bytesSeq() };
}
