#!/usr/bin/env node
// swarm export RUN_DIR --mcap FILE: a run folder as an MCAP file that Foxglove
// (and other MCAP tools) open, with Foxglove's published JSON schemas
// (@foxglove/schemas) written by the MCAP library (@mcap/core).
//
// What goes in (deploy/export/README.md has the full list):
//   /scene              foxglove.SceneUpdate  every pose step: a cylinder, heading arrow and id per
//                                             robot, the links in radio range, beacon, obstacles
//   /poses              foxglove.PosesInFrame every pose step: every robot's pose, in robot id order
//   /robot/<id>/pose    foxglove.PoseInFrame  every recorded pose row of that robot
//   /metrics            swarm.Metrics (JSON schema made from metrics.csv's header), every row
//   /events             foxglove.Log          every row of events.csv
// and the scenario and summary as MCAP metadata records. Log time = step x
// step_ms (simulated time at time scale 1), so a 100,000-step run at the
// default 10 ms per step lasts 1,000 s in the player. Chunks are compressed
// with zstd (@foxglove/wasm-zstd, the codec Foxglove's own readers use).
"use strict";

const fs = require("fs");
const path = require("path");
const { McapWriter } = require("@mcap/core");
const zstd = require("@foxglove/wasm-zstd");
const foxglove = require("@foxglove/schemas/jsonschema");
const YAML = require("yaml");

const BAD_INPUT = 2;
const ZSTD_LEVEL = 19;  // the file is written once and read often: small beats fast
const FAILED = 1;

class InputError extends Error {}

/// Parses CSV text as the monitor writes it (RFC 4180 quoting) into rows of strings.
function parseCsv(text) {
  const rows = [];
  let row = [];
  let field = "";
  let quoted = false;
  let i = 0;
  while (i < text.length) {
    const c = text[i];
    if (quoted) {
      if (c === '"') {
        if (text[i + 1] === '"') {
          field += '"';
          i += 2;
          continue;
        }
        quoted = false;
      } else {
        field += c;
      }
      i += 1;
      continue;
    }
    if (c === '"') quoted = true;
    else if (c === ",") {
      row.push(field);
      field = "";
    } else if (c === "\n") {
      row.push(field);
      rows.push(row);
      row = [];
      field = "";
    } else if (c !== "\r") field += c;
    i += 1;
  }
  if (field !== "" || row.length > 0) {
    row.push(field);
    rows.push(row);
  }
  return rows;
}

/// A CSV file of the run folder as {header, rows: [object]}; missing file: InputError.
function readTable(runDir, name) {
  const file = path.join(runDir, name);
  let text;
  try {
    text = fs.readFileSync(file, "utf8");
  } catch (e) {
    throw new InputError(`${file}: cannot read (${e.code || e.message})`);
  }
  const rows = parseCsv(text);
  if (rows.length === 0) throw new InputError(`${file}: no header`);
  const header = rows[0];
  return {
    header,
    rows: rows.slice(1).map((r) => Object.fromEntries(header.map((h, k) => [h, r[k] ?? ""]))),
  };
}

function readRun(runDir) {
  let st;
  try {
    st = fs.statSync(runDir);
  } catch (e) {
    throw new InputError(`RUN_DIR: value '${runDir}': no such folder`);
  }
  if (!st.isDirectory()) throw new InputError(`RUN_DIR: value '${runDir}': not a folder`);
  const scenarioFile = path.join(runDir, "scenario.yaml");
  let scenario;
  try {
    scenario = YAML.parse(fs.readFileSync(scenarioFile, "utf8")) || {};
  } catch (e) {
    throw new InputError(`${scenarioFile}: cannot read (${e.code || e.message})`);
  }
  let summary = {};
  try {
    summary = JSON.parse(fs.readFileSync(path.join(runDir, "summary.json"), "utf8"));
  } catch (e) {
    summary = {}; // a run still running, or killed: export what was recorded
  }
  return {
    scenario,
    summary,
    metrics: readTable(runDir, "metrics.csv"),
    poses: readTable(runDir, "poses.csv"),
    events: readTable(runDir, "events.csv"),
  };
}

/// Simulated time of a step, in nanoseconds (step x step_ms).
function stepTime(step, stepMs) {
  return BigInt(step) * BigInt(Math.round(stepMs * 1e6));
}

function stamp(ns) {
  return { sec: Number(ns / 1000000000n), nsec: Number(ns % 1000000000n) };
}

/// Yaw about z as a quaternion (theta in radians, counter-clockwise from +x).
function yaw(theta) {
  return { x: 0, y: 0, z: Math.sin(theta / 2), w: Math.cos(theta / 2) };
}

function num(v) {
  if (v === "" || v === undefined) return null;
  const x = Number(v);
  return Number.isFinite(x) ? x : null;
}

/// The JSON schema of one metrics.csv row: step an integer, every other column a number or null.
function metricsSchema(header) {
  const properties = {};
  for (const h of header) {
    properties[h] = h === "step" ? { type: "integer", description: "simulated step" } : { type: ["number", "null"] };
  }
  return {
    title: "swarm.Metrics",
    description: "One row of a swarm run's metrics.csv (README 'The run folder', monitor/README.md)",
    type: "object",
    properties,
    required: header.slice(),
  };
}

const STATE_NAMES = ["forward", "back", "random", "spin", "reverse", "escape", "stop"];

function robotColour(p) {
  if (p.alive !== "1") return { r: 0.5, g: 0.5, b: 0.5, a: 0.6 };
  if (p.red === "1") return { r: 0.9, g: 0.15, b: 0.1, a: 1 };
  const groups = [
    { r: 0.15, g: 0.45, b: 0.85, a: 1 },
    { r: 0.2, g: 0.7, b: 0.3, a: 1 },
    { r: 0.85, g: 0.6, b: 0.1, a: 1 },
  ];
  return groups[Math.abs(Number(p.group) || 0) % 3];
}

function emptyEntity(ts, id) {
  return {
    timestamp: ts,
    frame_id: "world",
    id,
    lifetime: { sec: 0, nsec: 0 },
    frame_locked: false,
    metadata: [],
    arrows: [],
    cubes: [],
    spheres: [],
    cylinders: [],
    lines: [],
    triangles: [],
    texts: [],
    models: [],
  };
}

const IDENTITY = { position: { x: 0, y: 0, z: 0 }, orientation: { x: 0, y: 0, z: 0, w: 1 } };

/// The scene at one sample: robots, links within comm_range between alive robots,
/// and (first sample only, never expiring) beacon and obstacles.
function sceneAt(step, ts, poses, scenario, first) {
  const body = Number(scenario.body_radius ?? 2);
  const range = Number(scenario.comm_range ?? 40);
  const entities = [];
  for (const p of poses) {
    const x = Number(p.x);
    const y = Number(p.y);
    const th = Number(p.theta);
    const e = emptyEntity(ts, `robot/${p.robot}`);
    const colour = robotColour(p);
    e.cylinders.push({
      pose: { position: { x, y, z: 0.5 }, orientation: yaw(th) },
      size: { x: 2 * body, y: 2 * body, z: 1 },
      bottom_scale: 1,
      top_scale: 1,
      color: colour,
    });
    e.arrows.push({
      pose: { position: { x, y, z: 1.05 }, orientation: yaw(th) },
      shaft_length: body * 1.2,
      shaft_diameter: body * 0.25,
      head_length: body * 0.6,
      head_diameter: body * 0.6,
      color: { r: 1, g: 1, b: 1, a: 1 },
    });
    e.texts.push({
      pose: { position: { x, y: y + body * 1.6, z: 1.2 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
      billboard: true,
      font_size: 12,
      scale_invariant: true,
      color: { r: 1, g: 1, b: 1, a: 1 },
      text: String(p.robot),
    });
    for (const k of ["state", "red", "group", "insider", "outsider", "degree", "alive", "beta"]) {
      const v = k === "state" ? `${p.state} (${STATE_NAMES[Number(p.state)] ?? "?"})` : String(p[k] ?? "");
      e.metadata.push({ key: k, value: v });
    }
    entities.push(e);
  }
  const links = emptyEntity(ts, "links");
  const points = [];
  const alive = poses.filter((p) => p.alive === "1").map((p) => [Number(p.x), Number(p.y)]);
  for (let i = 0; i < alive.length; i += 1) {
    for (let j = i + 1; j < alive.length; j += 1) {
      const dx = alive[i][0] - alive[j][0];
      const dy = alive[i][1] - alive[j][1];
      if (dx * dx + dy * dy <= range * range) {
        points.push({ x: alive[i][0], y: alive[i][1], z: 0 }, { x: alive[j][0], y: alive[j][1], z: 0 });
      }
    }
  }
  links.lines.push({
    type: 2, // LINE_LIST: each pair of points is one link
    pose: IDENTITY,
    thickness: 0.4,
    scale_invariant: false,
    points,
    color: { r: 0.6, g: 0.6, b: 0.6, a: 0.8 },
    colors: [],
    indices: [],
  });
  links.metadata.push({ key: "links", value: String(points.length / 2) }, { key: "step", value: String(step) });
  entities.push(links);
  if (first) {
    const env = emptyEntity(ts, "environment");
    const beacon = scenario.beacon || {};
    if (beacon.enabled) {
      env.spheres.push({
        pose: { position: { x: Number(beacon.x ?? 0), y: Number(beacon.y ?? 1000), z: 1 }, orientation: IDENTITY.orientation },
        size: { x: 10, y: 10, z: 10 },
        color: { r: 1, g: 0.9, b: 0.2, a: 1 },
      });
    }
    for (const o of scenario.obstacles || []) {
      if (o.disc) {
        const [cx, cy, r] = o.disc.map(Number);
        env.cylinders.push({
          pose: { position: { x: cx, y: cy, z: 0.5 }, orientation: IDENTITY.orientation },
          size: { x: 2 * r, y: 2 * r, z: 1 },
          bottom_scale: 1,
          top_scale: 1,
          color: { r: 0.4, g: 0.3, b: 0.25, a: 1 },
        });
      } else if (o.polygon) {
        const pts = o.polygon.map(([x, y]) => ({ x: Number(x), y: Number(y), z: 0.5 }));
        env.lines.push({
          type: 1, // LINE_LOOP
          pose: IDENTITY,
          thickness: 0.8,
          scale_invariant: false,
          points: pts,
          color: { r: 0.4, g: 0.3, b: 0.25, a: 1 },
          colors: [],
          indices: [],
        });
      }
    }
    entities.push(env);
  }
  return { deletions: [], entities };
}

const LOG_LEVEL = { INFO: 2, WARNING: 3, ERROR: 4 };

function eventLevel(kind) {
  if (kind === "run_failed" || kind === "restart_failed") return LOG_LEVEL.ERROR;
  if (
    ["robot_lost", "robot_hung", "disconnection_declared", "message_rejected", "fault_rejected", "monitor_behind",
      "monitor_gap", "run_interrupted", "lease_lapsed"].includes(kind)
  ) {
    return LOG_LEVEL.WARNING;
  }
  return LOG_LEVEL.INFO;
}

/// Writes a synchronous file as @mcap/core's IWritable.
class FileWritable {
  constructor(file) {
    this.fd = fs.openSync(file, "w");
    this.pos = 0n;
  }
  async write(buffer) {
    fs.writeSync(this.fd, buffer);
    this.pos += BigInt(buffer.byteLength);
  }
  position() {
    return this.pos;
  }
  close() {
    fs.closeSync(this.fd);
  }
}

/// Every message of the export, in log-time order, as {topic, logTime, data}, and the channel list.
function exportPlan(run) {
  const stepMs = Number(run.scenario.step_ms ?? 10);
  const byStep = new Map();
  const robots = new Set();
  for (const p of run.poses.rows) {
    if (!byStep.has(p.step)) byStep.set(p.step, []);
    byStep.get(p.step).push(p);
    robots.add(Number(p.robot));
  }
  const robotIds = [...robots].sort((a, b) => a - b);
  const channels = [
    { topic: "/scene", schema: "foxglove.SceneUpdate" },
    { topic: "/poses", schema: "foxglove.PosesInFrame" },
    ...robotIds.map((id) => ({ topic: `/robot/${id}/pose`, schema: "foxglove.PoseInFrame" })),
    { topic: "/metrics", schema: "swarm.Metrics" },
    { topic: "/events", schema: "foxglove.Log" },
  ];
  const messages = [];
  let first = true;
  for (const [step, poses] of byStep) {
    const t = stepTime(Number(step), stepMs);
    const ts = stamp(t);
    messages.push({ topic: "/scene", logTime: t, data: sceneAt(Number(step), ts, poses, run.scenario, first) });
    first = false;
    const inOrder = [...poses].sort((a, b) => Number(a.robot) - Number(b.robot));
    messages.push({
      topic: "/poses",
      logTime: t,
      data: {
        timestamp: ts,
        frame_id: "world",
        poses: inOrder.map((p) => ({ position: { x: Number(p.x), y: Number(p.y), z: 0 }, orientation: yaw(Number(p.theta)) })),
      },
    });
    for (const p of poses) {
      messages.push({
        topic: `/robot/${p.robot}/pose`,
        logTime: t,
        data: {
          timestamp: ts,
          frame_id: "world",
          pose: { position: { x: Number(p.x), y: Number(p.y), z: 0 }, orientation: yaw(Number(p.theta)) },
        },
      });
    }
  }
  for (const m of run.metrics.rows) {
    const t = stepTime(Number(m.step), stepMs);
    const row = {};
    for (const h of run.metrics.header) row[h] = h === "step" ? Number(m[h]) : num(m[h]);
    messages.push({ topic: "/metrics", logTime: t, data: row });
  }
  run.events.rows.forEach((e, k) => {
    const t = stepTime(Number(e.step), stepMs);
    const robot = e.robot !== "" && e.robot !== "-1" ? ` robot ${e.robot}` : "";
    messages.push({
      topic: "/events",
      logTime: t,
      data: {
        timestamp: stamp(t),
        level: eventLevel(e.kind),
        message: `${e.kind}${robot}${e.detail ? ": " + e.detail : ""}`,
        name: e.kind,
        file: "events.csv",
        line: k + 2, // the header is line 1
      },
    });
  });
  messages.sort((a, b) => (a.logTime < b.logTime ? -1 : a.logTime > b.logTime ? 1 : 0));
  return { channels, messages };
}

function flatStrings(obj, prefix = "", out = {}) {
  for (const [k, v] of Object.entries(obj || {})) {
    const key = prefix ? `${prefix}.${k}` : k;
    if (v !== null && typeof v === "object" && !Array.isArray(v)) flatStrings(v, key, out);
    else out[key] = typeof v === "string" ? v : JSON.stringify(v);
  }
  return out;
}

async function writeMcap(run, file) {
  const { channels, messages } = exportPlan(run);
  const schemaJson = {
    "foxglove.SceneUpdate": foxglove.SceneUpdate,
    "foxglove.PoseInFrame": foxglove.PoseInFrame,
    "foxglove.PosesInFrame": foxglove.PosesInFrame,
    "foxglove.Log": foxglove.Log,
    "swarm.Metrics": metricsSchema(run.metrics.header),
  };
  const out = new FileWritable(file);
  try {
    await zstd.isLoaded;
    const writer = new McapWriter({
      writable: out,
      compressChunk: (data) => ({ compression: "zstd", compressedData: zstd.compress(data, ZSTD_LEVEL) }),
    });
    await writer.start({ profile: "", library: "swarm export (@mcap/core)" });
    const schemaIds = {};
    for (const [name, schema] of Object.entries(schemaJson)) {
      schemaIds[name] = await writer.registerSchema({
        name,
        encoding: "jsonschema",
        data: new TextEncoder().encode(JSON.stringify(schema)),
      });
    }
    const channelIds = {};
    for (const c of channels) {
      channelIds[c.topic] = await writer.registerChannel({
        topic: c.topic,
        schemaId: schemaIds[c.schema],
        messageEncoding: "json",
        metadata: new Map(),
      });
    }
    const seq = {};
    const enc = new TextEncoder();
    for (const m of messages) {
      seq[m.topic] = (seq[m.topic] ?? 0) + 1;
      await writer.addMessage({
        channelId: channelIds[m.topic],
        sequence: seq[m.topic],
        logTime: m.logTime,
        publishTime: m.logTime,
        data: enc.encode(JSON.stringify(m.data)),
      });
    }
    await writer.addMetadata({ name: "scenario", metadata: new Map(Object.entries(flatStrings(run.scenario))) });
    await writer.addMetadata({ name: "summary", metadata: new Map(Object.entries(flatStrings(run.summary))) });
    await writer.end();
  } finally {
    out.close();
  }
  return { channels: channels.length, messages: messages.length };
}

const USAGE = `usage: swarm export RUN_DIR --mcap FILE

Writes the run folder RUN_DIR (scenario.yaml, metrics.csv, poses.csv,
events.csv, summary.json) as an MCAP file for Foxglove: /scene
(foxglove.SceneUpdate), /poses (foxglove.PosesInFrame, every robot),
/robot/<id>/pose (foxglove.PoseInFrame), /metrics (JSON, schema
swarm.Metrics), /events (foxglove.Log); log time = step x step_ms; chunks
compressed with zstd.

options:
  --mcap FILE   the MCAP file to write (required)
  -h, --help    this text
  --version     the version and the commit it was built from
`;

/** "swarm_export VERSION (commit HASH)", from swarm_version.txt beside the started script (written by CMake). */
function versionLine() {
  let version = "unknown";
  let commit = "unknown";
  try {
    const words = fs.readFileSync(path.join(path.dirname(process.argv[1] || ""), "swarm_version.txt"), "utf8").split(/\s+/);
    version = words[0] || version;
    commit = words[1] || commit;
  } catch (e) {
    // no version file: an exporter started from the source tree
  }
  return `swarm_export ${version} (commit ${commit})`;
}

function parseArgs(argv) {
  const opt = { runDir: null, mcap: null, help: false, version: false };
  for (let i = 0; i < argv.length; i += 1) {
    const a = argv[i];
    if (a === "-h" || a === "--help") opt.help = true;
    else if (a === "--version") opt.version = true;
    else if (a === "--mcap") {
      if (i + 1 >= argv.length) throw new InputError("--mcap: a file name is needed");
      opt.mcap = argv[++i];
    } else if (a.startsWith("--mcap=")) opt.mcap = a.slice(7);
    else if (a.startsWith("-")) throw new InputError(`${a}: unknown option (swarm export --help)`);
    else if (opt.runDir === null) opt.runDir = a;
    else throw new InputError(`${a}: one run folder only`);
  }
  if (opt.help || opt.version) return opt;
  if (opt.runDir === null) throw new InputError("RUN_DIR: a run folder is needed (swarm export --help)");
  if (!opt.mcap) throw new InputError("--mcap: a file name is needed (swarm export --help)");
  return opt;
}

async function main(argv) {
  let opt;
  try {
    opt = parseArgs(argv);
    if (opt.help) {
      process.stdout.write(USAGE);
      return 0;
    }
    if (opt.version) {
      process.stdout.write(`${versionLine()}\n`);
      return 0;
    }
    const run = readRun(opt.runDir);
    const n = await writeMcap(run, opt.mcap);
    if (!process.env.SWARM_EXPORT_QUIET) {
      process.stderr.write(`swarm export: ${opt.mcap}: ${n.messages} messages on ${n.channels} channels\n`);
    }
    return 0;
  } catch (e) {
    if (e instanceof InputError) {
      process.stderr.write(`swarm export: ${e.message}\n`);
      return BAD_INPUT;
    }
    process.stderr.write(`swarm export: ${e.message}\n`);
    return FAILED;
  }
}

module.exports = { parseCsv, readRun, exportPlan, writeMcap, metricsSchema, main };

if (require.main === module) {
  main(process.argv.slice(2)).then((code) => {
    process.exitCode = code;
  });
}
