// Reads DIR/run.mcap back with the independent reader (@mcap/core, pinned in web/package-lock.json)
// and checks it against the run's CSV files:
//   - the indexed reader opens it (footer, summary CRC, statistics, chunk indexes), and reads
//     every message through the index with chunk CRCs validated; the stream reader reads the
//     whole file front to back with CRCs validated; the data section CRC is recomputed;
//   - per channel, the message count equals what was recorded (frames of trajectory.csv,
//     contacts of events.csv, keyframes, images), and the statistics agree;
//   - every message is JSON that validates against the schema its channel names, its log time
//     equals its timestamp, and the poses equal trajectory.csv's rows.
// Usage: node check_mcap.js DIR [--images N]   (exit 0: all good; 1: failures, listed)
"use strict";
const fs = require("node:fs");
const path = require("node:path");
const { McapIndexedReader, McapStreamReader } = require("@mcap/core");
const fzstd = require("fzstd");
const lz4 = require("lz4js");
const { validate } = require("./json_schema.js");

// CRC-32 (IEEE, as zlib and MCAP), written here: node's zlib.crc32 needs node >= 20.15, and
// Debian 12's nodejs is 18.
const CRC_TABLE = (() => {
  const t = new Uint32Array(256);
  for (let n = 0; n < 256; n++) {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    t[n] = c >>> 0;
  }
  return t;
})();
function crc32(bytes) {
  let c = 0xffffffff;
  for (let i = 0; i < bytes.length; i++) c = CRC_TABLE[(c ^ bytes[i]) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}

const decompressHandlers = {
  zstd: (data, size) => {
    const out = fzstd.decompress(data);
    if (BigInt(out.length) !== size) throw new Error("zstd: wrong size");
    return out;
  },
  lz4: (data, size) => {
    const out = Uint8Array.from(lz4.decompress(data, Number(size)));
    if (BigInt(out.length) !== size) throw new Error("lz4: wrong size");
    return out;
  },
};

function readCsv(file) {
  const lines = fs.readFileSync(file, "utf8").split("\n").filter((l) => l.length > 0);
  const header = lines[0].split(",");
  return lines.slice(1).map((l) => {
    const f = l.split(",");
    const row = {};
    header.forEach((h, i) => (row[h] = f[i]));
    return row;
  });
}

async function check(dir, expectImages) {
  const failures = [];
  const fail = (m) => failures.push(m);
  const file = path.join(dir, "run.mcap");
  const bytes = fs.readFileSync(file);

  const readable = {
    size: async () => BigInt(bytes.length),
    read: async (offset, length) => {
      if (offset + length > BigInt(bytes.length)) throw new Error("read past the end");
      return new Uint8Array(bytes.buffer, bytes.byteOffset + Number(offset), Number(length));
    },
  };
  const reader = await McapIndexedReader.Initialize({ readable, decompressHandlers });

  // Data section CRC, recomputed here over [0, Data End).
  const crcView = new DataView(bytes.buffer, bytes.byteOffset, bytes.length);
  const dataEnd = Number(reader.dataEndOffset);
  if (bytes[dataEnd] !== 0x0f) fail("no Data End record at dataEndOffset");
  const storedCrc = crcView.getUint32(dataEnd + 9, true);
  const dataCrc = crc32(bytes.subarray(0, dataEnd));
  if (storedCrc === 0 || storedCrc !== dataCrc) fail(`data section CRC ${storedCrc} != ${dataCrc}`);

  // The stream reader, front to back, CRCs validated.
  const stream = new McapStreamReader({ decompressHandlers, validateCrcs: true });
  stream.append(bytes);
  let streamed = 0, record;
  while ((record = stream.nextRecord())) if (record.type === "Message") streamed++;
  if (!stream.done()) fail("stream reader did not reach the end");

  const traj = readCsv(path.join(dir, "trajectory.csv"));
  const obstacles = readCsv(path.join(dir, "obstacles.csv"));
  const events = readCsv(path.join(dir, "events.csv"));
  const scene = JSON.parse(fs.readFileSync(path.join(dir, "scene.json"), "utf8"));
  const nd = scene.drones.length, no = scene.obstacles.length;
  const times = [...new Set((nd > 0 ? traj : obstacles).map((r) => r.t))].map(Number);
  let keyframes = 0, next = 0;
  for (const t of times) {
    if (t + 1e-9 >= next) {
      keyframes++;
      while (next <= t + 1e-9) next += 1.0;
    }
  }
  const hasMeshObstacle = scene.obstacles.some((o) => o.shape === "mesh");
  const obstacleRows = new Map();  // obstacles.csv's rows by time
  for (const r of obstacles) {
    const key = Number(r.t).toFixed(6);
    if (!obstacleRows.has(key)) obstacleRows.set(key, []);
    obstacleRows.get(key).push(r);
  }

  const expected = new Map([
    ["/tf", times.length],
    ["/scene/obstacles", keyframes],
    ["/scene/drones", keyframes],
    ["/drones/poses", times.length],
    ["/contacts", events.length],
  ]);
  for (let i = 0; i < nd; i++) expected.set(`/drone_${i}/state`, times.length);
  // Depth frames (cmasim run --depth --mcap): one message per frame in depth/<sensor>/.
  const depthDir = path.join(dir, "depth");
  if (fs.existsSync(depthDir)) {
    for (const sensor of fs.readdirSync(depthDir)) {
      // The frames, NNNNNN.png; not preview.png, the last frame again in false colour.
      const pngs = fs.readdirSync(path.join(depthDir, sensor)).filter((f) => /^\d+\.png$/.test(f));
      expected.set(`/depth/${sensor}`, pngs.length);
    }
  }

  const schemaById = new Map();
  for (const [id, s] of reader.schemasById) {
    if (s.encoding !== "jsonschema") fail(`schema ${s.name}: encoding ${s.encoding}`);
    const parsed = JSON.parse(new TextDecoder().decode(s.data));
    if (parsed.title !== s.name) fail(`schema ${s.name}: title ${parsed.title}`);
    schemaById.set(id, parsed);
  }
  const counts = new Map();
  let validated = 0, imageCount = 0, lastTime = -1n;
  const byTopic = new Map([...reader.channelsById.values()].map((c) => [c.id, c]));
  for await (const msg of reader.readMessages({ validateCrcs: true })) {
    const ch = byTopic.get(msg.channelId);
    counts.set(ch.topic, (counts.get(ch.topic) ?? 0) + 1);
    if (msg.logTime < lastTime) fail(`${ch.topic}: messages out of time order`);
    lastTime = msg.logTime;
    if (ch.messageEncoding !== "json") fail(`${ch.topic}: encoding ${ch.messageEncoding}`);
    let value;
    try {
      value = JSON.parse(new TextDecoder().decode(msg.data));
    } catch (e) {
      fail(`${ch.topic} @${msg.logTime}: not JSON (${e.message})`);
      continue;
    }
    const errors = validate(schemaById.get(ch.schemaId), value);
    if (errors.length) fail(`${ch.topic} @${msg.logTime}: ${errors.slice(0, 3).join("; ")}`);
    validated++;
    const stamp = value.timestamp ?? value.transforms?.[0]?.timestamp ?? value.entities?.[0]?.timestamp;
    if (stamp && BigInt(stamp.sec) * 1000000000n + BigInt(stamp.nsec) !== msg.logTime) {
      fail(`${ch.topic}: timestamp differs from log time ${msg.logTime}`);
    }
    if (ch.topic === "/drones/poses") {
      // Poses equal trajectory.csv's rows at that time (to the CSV's 6 decimals).
      const t = Number(msg.logTime) / 1e9;
      const rows = traj.filter((r) => Math.abs(Number(r.t) - t) < 1e-9);
      if (rows.length !== value.poses.length) fail(`/drones/poses @${t}: ${value.poses.length} poses`);
      rows.forEach((r, i) => {
        const p = value.poses[i];
        const d = Math.hypot(p.position.x - r.x, p.position.y - r.y, p.position.z - r.z);
        const q = Math.abs(p.orientation.w - r.qw) + Math.abs(p.orientation.x - r.qx);
        if (d > 2e-6 || q > 2e-9 * 2) fail(`/drones/poses @${t} drone ${i}: off by ${d} m`);
      });
    }
    if (ch.topic === "/tf" && no > 0) {
      // The obstacles move through their frames: world -> obstacle_<i> equals obstacles.csv's
      // row at that time (to the CSV's 6 and 9 decimals).
      const t = Number(msg.logTime) / 1e9;
      const rows = obstacleRows.get(t.toFixed(6));
      const tf = new Map(value.transforms.map((x) => [x.child_frame_id, x]));
      if (!rows || rows.length !== no) fail(`/tf @${t}: no obstacles.csv rows at this time`);
      else {
        rows.forEach((r) => {
          const x = tf.get(`obstacle_${r.obstacle}`);
          if (!x) return fail(`/tf @${t}: no frame obstacle_${r.obstacle}`);
          const p = x.translation, q = x.rotation;
          const d = Math.hypot(p.x - r.x, p.y - r.y, p.z - r.z);
          const dq = Math.abs(q.w - r.qw) + Math.abs(q.x - r.qx) + Math.abs(q.y - r.qy) + Math.abs(q.z - r.qz);
          if (d > 2e-6 || dq > 8e-9) fail(`/tf @${t} obstacle ${r.obstacle}: off by ${d} m`);
        });
      }
    }
    if (ch.topic === "/scene/obstacles") {
      // Every keyframe holds the arena and every obstacle, each locked to its own frame.
      const ids = new Map(value.entities.map((e) => [e.id, e]));
      if (!ids.has("arena") || ids.get("arena").frame_id !== "world") fail("/scene/obstacles: no arena in world");
      for (let i = 0; i < no; i++) {
        const e = ids.get(`obstacle_${i}`);
        if (!e) fail(`/scene/obstacles @${msg.logTime}: no obstacle_${i}`);
        else if (e.frame_id !== `obstacle_${i}` || e.frame_locked !== true) {
          fail(`/scene/obstacles: obstacle_${i} is not locked to its frame`);
        }
      }
    }
    if (ch.topic.startsWith("/depth/")) {
      // A 16-bit greyscale PNG (IHDR: bit depth 16, colour type 0), as depth/<sensor>/ holds.
      const png = Buffer.from(value.data, "base64");
      if (png.subarray(0, 8).toString("hex") !== "89504e470d0a1a0a") fail(`${ch.topic}: not a PNG`);
      else if (png[24] !== 16 || png[25] !== 0) fail(`${ch.topic}: not a 16-bit greyscale PNG`);
      if (!expected.has(ch.topic)) fail(`${ch.topic}: depth images but no depth/ folder`);
    }
    if (ch.topic.startsWith("/camera/")) {
      imageCount++;
      const png = Buffer.from(value.data, "base64");
      if (png.subarray(0, 8).toString("hex") !== "89504e470d0a1a0a") fail(`${ch.topic}: not a PNG`);
    }
    if (ch.topic === "/contacts" && !/touched/.test(value.message)) fail("contact log without bodies");
  }
  for (const [topic, n] of expected) {
    if ((counts.get(topic) ?? 0) !== n) fail(`${topic}: ${counts.get(topic) ?? 0} messages, recorded ${n}`);
  }
  if (expectImages !== undefined && imageCount !== expectImages) {
    fail(`camera images: ${imageCount}, rendered ${expectImages}`);
  }
  const total = [...counts.values()].reduce((a, b) => a + b, 0);
  if (streamed !== total) fail(`stream reader saw ${streamed} messages, indexed reader ${total}`);
  const stats = reader.statistics;
  if (!stats) fail("no statistics");
  else {
    if (stats.messageCount !== BigInt(total)) fail(`statistics: ${stats.messageCount} messages`);
    if (stats.chunkCount !== reader.chunkIndexes.length) fail("statistics: chunk count");
    for (const [id, n] of stats.channelMessageCounts) {
      if (n !== BigInt(counts.get(byTopic.get(id).topic) ?? 0)) fail(`statistics: channel ${id}`);
    }
  }
  if (reader.chunkIndexes.length === 0) fail("no chunk indexes");
  const compressions = new Set(reader.chunkIndexes.map((c) => c.compression));
  void hasMeshObstacle;
  return { failures, total, validated, chunks: reader.chunkIndexes.length, compressions: [...compressions], images: imageCount, nd, no };
}

if (require.main === module) {
  const dir = process.argv[2];
  const i = process.argv.indexOf("--images");
  const images = i > 0 ? Number(process.argv[i + 1]) : undefined;
  check(dir, images).then(
    (r) => {
      console.log(`${dir}/run.mcap: ${r.total} messages in ${r.chunks} chunks (${r.compressions.join(",") || "none"}), ` +
        `${r.validated} validated, ${r.images} images, ${r.nd} drones, ${r.no} obstacles`);
      for (const f of r.failures.slice(0, 30)) console.error("FAIL " + f);
      process.exit(r.failures.length ? 1 : 0);
    },
    (e) => {
      console.error("FAIL " + (e.stack ?? e));
      process.exit(1);
    });
}
module.exports = { check };
