#!/usr/bin/env node
// mcap_test.js: `record_mcap: true` and `swarm export` on a real run, read back
// with @mcap/core's indexed reader.
//
//   node mcap_test.js --bin BUILD/bin --export-dir deploy/export --tmp DIR
//
// Checks: the run writes RUN_DIR/run.mcap and `swarm export` writes the same
// bytes; every channel, its schema (name, jsonschema encoding, Foxglove's own
// schema text) and json message encoding; the message counts against the CSV
// files; a sampled pose, the links of a scene and the metrics row against
// poses.csv and metrics.csv; /poses (foxglove.PosesInFrame) holds every robot's pose of a
// step; every chunk is zstd-compressed, read back through @foxglove/wasm-zstd and smaller
// than its data; events as foxglove.Log; metadata; bad input exits 2.
"use strict";

const assert = require("assert");
const { spawnSync } = require("child_process");
const fs = require("fs");
const { createRequire } = require("module");
const path = require("path");

const args = {};
for (let i = 2; i < process.argv.length; i += 2) args[process.argv[i].replace(/^--/, "")] = process.argv[i + 1];
const bin = path.resolve(args.bin);
const exportDir = path.resolve(args["export-dir"]);
const tmp = path.resolve(args.tmp);
const req = createRequire(path.join(exportDir, "package.json"));
const { McapIndexedReader } = req("@mcap/core");
const zstd = req("@foxglove/wasm-zstd");
const foxglove = req("@foxglove/schemas/jsonschema");
const { parseCsv } = require(path.join(exportDir, "swarm_export.js"));

let failures = 0;
function check(cond, what) {
  if (!cond) {
    failures += 1;
    console.error(`FAIL: ${what}`);
  }
}

function run(cmd, argv) {
  const r = spawnSync(cmd, argv, { encoding: "utf8", timeout: 240000 });
  return { code: r.status, out: r.stdout, err: r.stderr };
}

function table(file) {
  const rows = parseCsv(fs.readFileSync(file, "utf8"));
  const header = rows[0];
  return rows.slice(1).map((r) => Object.fromEntries(header.map((h, k) => [h, r[k]])));
}

class FileReadable {
  constructor(file) {
    this.fd = fs.openSync(file, "r");
    this.bytes = BigInt(fs.fstatSync(this.fd).size);
  }
  async size() {
    return this.bytes;
  }
  async read(offset, size) {
    const buf = Buffer.alloc(Number(size));
    fs.readSync(this.fd, buf, 0, Number(size), Number(offset));
    return new Uint8Array(buf.buffer, buf.byteOffset, buf.byteLength);
  }
}

async function main() {
  fs.rmSync(tmp, { recursive: true, force: true });
  fs.mkdirSync(tmp, { recursive: true });
  const dir = path.join(tmp, "run");
  const robots = 8;
  const r = run(path.join(bin, "swarm"), [
    "run", "--robots", String(robots), "--steps", "3000", "--seed", "5", "--set", "sample_interval=500",
    "--set", "record_mcap=true", "--set", "faults=[{at: 1000, duration: 500, kind: loss, p: 1.0}]",
    "--out", dir, "--quiet",
  ]);
  assert.strictEqual(r.code, 0, `swarm run exits 0: ${r.err}`);
  const recorded = path.join(dir, "run.mcap");
  check(fs.existsSync(recorded), "record_mcap: true writes RUN_DIR/run.mcap");

  const exported = path.join(tmp, "exported.mcap");
  const e = run(path.join(bin, "swarm"), ["export", dir, "--mcap", exported]);
  check(e.code === 0, `swarm export exits 0: ${e.err}`);
  check(fs.readFileSync(recorded).equals(fs.readFileSync(exported)), "swarm export writes the bytes the run recorded");

  const poses = table(path.join(dir, "poses.csv"));
  const metrics = table(path.join(dir, "metrics.csv"));
  const events = table(path.join(dir, "events.csv"));
  const summary = JSON.parse(fs.readFileSync(path.join(dir, "summary.json"), "utf8"));
  const stepMs = 10; // the default step_ms
  const sampleSteps = [...new Set(poses.map((p) => p.step))];

  const readable = new FileReadable(recorded);
  await zstd.isLoaded;
  const used = new Set();
  const reader = await McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (data, size) => { used.add("zstd"); return zstd.decompress(data, Number(size)); } },
  });
  // Every chunk compressed with zstd, and smaller for it.
  const chunks = reader.chunkIndexes;
  check(chunks.length > 0, `the file has chunks (${chunks.length})`);
  check(chunks.every((c) => c.compression === "zstd"), `every chunk is zstd (${[...new Set(chunks.map((c) => c.compression))]})`);
  const raw = chunks.reduce((a, c) => a + Number(c.uncompressedSize), 0);
  const packed = chunks.reduce((a, c) => a + Number(c.compressedSize), 0);
  check(packed * 3 < raw, `chunks compressed at least threefold (${packed} of ${raw} bytes)`);

  // Channels and schemas.
  const byTopic = new Map([...reader.channelsById.values()].map((c) => [c.topic, c]));
  const expected = {
    "/scene": "foxglove.SceneUpdate",
    "/poses": "foxglove.PosesInFrame",
    "/metrics": "swarm.Metrics",
    "/events": "foxglove.Log",
  };
  for (let i = 0; i < robots; i += 1) expected[`/robot/${i}/pose`] = "foxglove.PoseInFrame";
  check(byTopic.size === Object.keys(expected).length, `${Object.keys(expected).length} channels, got ${byTopic.size}`);
  for (const [topic, schemaName] of Object.entries(expected)) {
    const c = byTopic.get(topic);
    check(c !== undefined, `channel ${topic}`);
    if (!c) continue;
    const s = reader.schemasById.get(c.schemaId);
    check(s && s.name === schemaName, `${topic} has schema ${schemaName}, got ${s && s.name}`);
    check(s && s.encoding === "jsonschema", `${topic}: schema encoding jsonschema`);
    check(c.messageEncoding === "json", `${topic}: message encoding json`);
    const published = { "foxglove.SceneUpdate": foxglove.SceneUpdate, "foxglove.PoseInFrame": foxglove.PoseInFrame,
      "foxglove.PosesInFrame": foxglove.PosesInFrame, "foxglove.Log": foxglove.Log }[schemaName];
    if (published && s) {
      check(JSON.stringify(JSON.parse(new TextDecoder().decode(s.data))) === JSON.stringify(published),
        `${topic}: the schema text is @foxglove/schemas' ${schemaName}`);
    }
  }
  const metricsSchema = JSON.parse(new TextDecoder().decode(reader.schemasById.get(byTopic.get("/metrics").schemaId).data));
  check(JSON.stringify(Object.keys(metricsSchema.properties)) === JSON.stringify(Object.keys(metrics[0])),
    "swarm.Metrics has metrics.csv's columns in order");

  // Message counts (the summary's statistics and by reading them all).
  const counts = {};
  const messages = {};
  const dec = new TextDecoder();
  for await (const m of reader.readMessages()) {
    const topic = reader.channelsById.get(m.channelId).topic;
    counts[topic] = (counts[topic] ?? 0) + 1;
    (messages[topic] ??= []).push({ logTime: m.logTime, data: JSON.parse(dec.decode(m.data)) });
  }
  check(counts["/scene"] === sampleSteps.length, `/scene: one per sample (${sampleSteps.length}), got ${counts["/scene"]}`);
  check(used.has("zstd"), "messages were read through the zstd handler");
  check(counts["/poses"] === sampleSteps.length, `/poses: one per pose step (${sampleSteps.length}), got ${counts["/poses"]}`);
  check(sampleSteps.length === 31, `poses every 100 steps: 31 pose steps over 3,000 (${sampleSteps.length})`);
  check(counts["/metrics"] === metrics.length, `/metrics: ${metrics.length} rows, got ${counts["/metrics"]}`);
  check(counts["/events"] === events.length, `/events: ${events.length} rows, got ${counts["/events"]}`);
  for (let i = 0; i < robots; i += 1) {
    const n = poses.filter((p) => p.robot === String(i)).length;
    check(counts[`/robot/${i}/pose`] === n, `/robot/${i}/pose: ${n} rows, got ${counts[`/robot/${i}/pose`]}`);
  }
  const total = Object.values(counts).reduce((a, b) => a + b, 0);
  check(reader.statistics && Number(reader.statistics.messageCount) === total, "statistics count every message");
  check(metrics.length >= 7 && events.length >= 4, `a real record (${metrics.length} samples, ${events.length} events)`);

  // A sampled pose: robot 3 at the middle sample.
  const step = sampleSteps[Math.floor(sampleSteps.length / 2)];
  const row = poses.find((p) => p.step === step && p.robot === "3");
  const t = BigInt(step) * BigInt(stepMs) * 1000000n;
  const pose = messages["/robot/3/pose"].find((m) => m.logTime === t);
  check(pose !== undefined, `a /robot/3/pose message at step ${step} (log time ${t} ns)`);
  if (pose) {
    const p = pose.data.pose;
    check(Math.abs(p.position.x - Number(row.x)) < 1e-9 && Math.abs(p.position.y - Number(row.y)) < 1e-9,
      `pose position (${p.position.x}, ${p.position.y}) = poses.csv (${row.x}, ${row.y})`);
    const q = p.orientation;
    const yaw = Math.atan2(2 * q.w * q.z, 1 - 2 * q.z * q.z);
    const d = Math.atan2(Math.sin(yaw - Number(row.theta)), Math.cos(yaw - Number(row.theta)));
    check(Math.abs(d) < 1e-9, `pose yaw ${yaw} = poses.csv theta ${row.theta} (radians)`);
    check(pose.data.frame_id === "world" && pose.data.timestamp.sec === Number(t / 1000000000n), "pose frame and stamp");
  }

  // /poses at that step: every robot, in id order, where poses.csv has it.
  const all = messages["/poses"].find((m) => m.logTime === t);
  check(all !== undefined && all.data.frame_id === "world" && all.data.poses.length === robots, `/poses at step ${step}: ${robots} poses`);
  if (all) {
    const p3 = all.data.poses[3];
    check(Math.abs(p3.position.x - Number(row.x)) < 1e-9 && Math.abs(p3.position.y - Number(row.y)) < 1e-9,
      "/poses' fourth pose is robot 3's");
  }

  // The scene at that step: one entity per robot where poses.csv has it, and its links.
  const scene = messages["/scene"].find((m) => m.logTime === t);
  check(scene !== undefined, `a /scene message at step ${step}`);
  if (scene) {
    const ids = scene.data.entities.map((x) => x.id);
    for (let i = 0; i < robots; i += 1) check(ids.includes(`robot/${i}`), `scene has robot/${i}`);
    const ent = scene.data.entities.find((x) => x.id === "robot/3");
    check(Math.abs(ent.cylinders[0].pose.position.x - Number(row.x)) < 1e-9, "robot/3's cylinder at its pose");
    const alive = poses.filter((p) => p.step === step && p.alive === "1");
    let links = 0;
    for (let i = 0; i < alive.length; i += 1) {
      for (let j = i + 1; j < alive.length; j += 1) {
        if (Math.hypot(alive[i].x - alive[j].x, alive[i].y - alive[j].y) <= 40) links += 1;
      }
    }
    const l = scene.data.entities.find((x) => x.id === "links");
    check(l && l.lines[0].points.length === 2 * links, `scene links: ${links} pairs within comm_range`);
    check(links > 0, "the scene has links");
  }

  // Metrics rows and events.
  const m0 = messages["/metrics"][metrics.length - 1].data;
  const last = metrics[metrics.length - 1];
  check(m0.step === Number(last.step) && Math.abs(m0.area - Number(last.area)) < 1e-6, "last /metrics = last metrics.csv row");
  const started = messages["/events"].find((m) => m.data.name === "fault_started");
  check(started !== undefined && started.logTime === 1000n * BigInt(stepMs) * 1000000n, "fault_started at step 1000 as a Log");
  check(messages["/events"].every((m) => m.data.level >= 1 && m.data.level <= 5 && m.data.file === "events.csv"),
    "events are foxglove.Log with a level");

  // Metadata: the scenario and the summary (with the provenance keys).
  const meta = {};
  for await (const md of reader.readMetadata()) meta[md.name] = md.metadata;
  check(meta.scenario && meta.scenario.get("robots") === String(robots), "metadata scenario.robots");
  check(meta.summary && meta.summary.get("commit") === summary.commit, "metadata summary.commit");
  fs.closeSync(readable.fd);

  // Bad input: one line, exit 2.
  for (const argv of [["export", dir], ["export", path.join(tmp, "nope"), "--mcap", exported], ["export", dir, "--bogus"]]) {
    const b = run(path.join(bin, "swarm"), argv);
    check(b.code === 2, `swarm ${argv.join(" ")} exits 2, got ${b.code}`);
    check(b.err.trim().split("\n").length === 1, `one line: ${b.err}`);
  }
  const h = run(path.join(bin, "swarm"), ["export", "--help"]);
  check(h.code === 0 && h.out.includes("--mcap"), "swarm export --help lists --mcap");

  console.log(failures === 0 ? "mcap_test: all checks passed" : `mcap_test: ${failures} checks failed`);
  return failures === 0 ? 0 : 1;
}

main().then(
  (code) => process.exit(code),
  (e) => {
    console.error(e.stack || String(e));
    process.exit(1);
  },
);
