// swarm view: draws runs served by swarm_view (live over DDS, or replayed from
// run.sqlite). Plain JavaScript, no libraries. Robot rows are
// [id, x, y, theta, state, red, group, degree, alive, beta, delivered_component]
// (the last: the robot's component of the graph the radio delivered in the
// last round, -1 dead; absent in records from before it).
"use strict";

const STATES = ["forward", "back", "random", "spin", "reverse", "escape", "stop"];
const STATE_COLOURS = ["#2b7bba", "#d7301f", "#f0a30a", "#7b3294", "#8c510a", "#1a9850", "#555555"];
const GROUP_COLOURS = ["#1b9e77", "#d95f02", "#7570b3", "#e7298a", "#66a61e"];
// The measures drawn beside each run; their words come from the monitor's table
// (measures.json, written by the build beside this page: monitor --measures-json).
const PLOTS = ["components", "delivered_components", "edge_connectivity", "vertex_connectivity", "area", "alive"];
let MEASURES = [];
function labelOf(col) {
  const m = MEASURES.find((q) => new RegExp(q.pattern).test(col));
  if (!m) return col.replaceAll("_", " ");
  const unit = ["share", "flag", "step"].includes(m.unit) || m.label.includes(m.unit) ? "" : ` (${m.unit})`;
  return m.label + unit;
}
const TRAIL = 30;  // samples kept per robot for its trail
const PART_COLOURS = ["#1f78b4", "#e66101", "#33a02c", "#b2182b", "#6a3d9a", "#b15928"];
const FAULT_SHADE = "rgba(255,140,0,0.22)";  // a fault in force, on the timeline and every plot

// zoom: one factor for every panel (side-by-side runs share one scale); each
// panel keeps its own centre (drag pans it).
const view = { ready: false, mode: "loading", runs: [], step: 0, playing: false, steps: [], zoom: 1, baseScale: null };
window.swarmView = view;

const $ = (id) => document.getElementById(id);
const el = (tag, cls, text) => {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
};

function betaColour(b) {
  const t = Math.max(0, Math.min(1, (b - 1) / 9));
  const r = Math.round(40 + 200 * t), g = Math.round(90 + 60 * (1 - Math.abs(t - 0.5) * 2)), bl = Math.round(220 - 190 * t);
  return `rgb(${r},${g},${bl})`;
}

function colourOf(r) {
  if (!r[8]) return "#bbbbbb";
  switch ($("colour").value) {
    case "red": return r[5] ? "#e31a1c" : "#6b7b8c";
    case "group": return GROUP_COLOURS[r[6] % GROUP_COLOURS.length];
    case "beta": return betaColour(r[9]);
    default: return STATE_COLOURS[r[4]] || "#000";
  }
}

function legend() {
  const box = $("legend");
  box.textContent = "";
  const item = (c, t) => {
    const s = el("span");
    const i = el("i");
    i.style.background = c;
    s.append(i, t);
    box.append(s);
  };
  const mode = $("colour").value;
  if (mode === "state") STATES.forEach((s, k) => item(STATE_COLOURS[k], s));
  else if (mode === "red") { item("#e31a1c", "red"); item("#6b7b8c", "not red"); }
  else if (mode === "group") [0, 1, 2].forEach((g) => item(GROUP_COLOURS[g], "group " + g));
  else [1, 2, 4, 7, 10].forEach((b) => item(betaColour(b), "beta " + b));
  item("#bbbbbb", "dead");
}

// ---- one run -------------------------------------------------------------

function makeRun(info) {
  const sc = info.scenario;
  const run = {
    index: info.index, name: info.name, dir: info.dir, scenario: sc, finished: info.finished,
    mode: info.finished ? "replay" : "live",
    robots: [], step: -1, frames: [], columns: [], measures: [], events: [],
    trails: new Map(), selected: null, bounds: null, mseen: 0, eseen: 0, status: "",
    faults: [], parts: 0, moved: false,
  };
  const root = el("div", "run");
  root.dataset.run = info.index;
  const h = el("h2", null, info.name);
  const beacon = sc.beacon.enabled ? `, beacon at (${sc.beacon.x}, ${sc.beacon.y})` : "";
  const sub = el("div", "sub",
    `${sc.algorithm}, ${sc.robots} robots, beta ${sc.beta}, message loss ${sc.noise}, seed ${sc.seed}, ` +
    `R = ${sc.comm_range} units, ${sc.steps} steps, ${sc.mode}${beacon}`);
  const status = el("div", "status");
  const body = el("div", "body");
  const left = el("div", "left");
  const canvas = el("canvas", "world");
  canvas.width = 640;
  canvas.height = 640;
  left.append(canvas);
  const right = el("div", "right");
  const panel = el("div", "panel", "click a robot");
  right.append(panel);
  run.plots = PLOTS.map((col) => {
    const label = labelOf(col);
    const c = el("canvas", "plot");
    c.width = 300;
    c.height = 54;
    right.append(el("div", "plotname", label), c);
    return { col, label, canvas: c };
  });
  right.append(el("div", "plotname", "events"));
  const events = el("ul", "events");
  right.append(events);
  body.append(left, right);
  root.append(h, sub, status, body);
  $("runs").append(root);
  Object.assign(run, { root, canvas, panel, status: status, statusEl: status, eventsEl: events });
  const canvasPoint = (ev) => {
    const rect = canvas.getBoundingClientRect();
    return [(ev.clientX - rect.left) * canvas.width / rect.width, (ev.clientY - rect.top) * canvas.height / rect.height];
  };
  // Wheel: zoom about the pointer (every panel takes the same scale); drag: pan this panel.
  canvas.addEventListener("wheel", (ev) => {
    if (!run.bounds) return;
    ev.preventDefault();
    const [px, py] = canvasPoint(ev);
    zoomAt(run, px, py, Math.exp(-ev.deltaY * 0.0015));
  }, { passive: false });
  let drag = null;
  canvas.addEventListener("mousedown", (ev) => { drag = { p: canvasPoint(ev), moved: 0 }; });
  window.addEventListener("mouseup", () => { if (drag && drag.moved > 3) run.dragged = true; drag = null; });
  canvas.addEventListener("mousemove", (ev) => {
    if (!drag || !run.bounds) return;
    const [px, py] = canvasPoint(ev);
    const dx = px - drag.p[0], dy = py - drag.p[1];
    drag.moved += Math.abs(dx) + Math.abs(dy);
    drag.p = [px, py];
    run.cx -= dx / run.scale;
    run.cy += dy / run.scale;
    run.moved = true;
    draw(run);
  });
  canvas.addEventListener("click", (ev) => {
    if (run.dragged) { run.dragged = false; return; }
    const rect = canvas.getBoundingClientRect();
    const px = (ev.clientX - rect.left) * canvas.width / rect.width;
    const py = (ev.clientY - rect.top) * canvas.height / rect.height;
    let best = null, bestD = Infinity;
    for (const r of run.robots) {
      const [sx, sy] = toScreen(run, r[1], r[2]);
      const d = Math.hypot(sx - px, sy - py);
      if (d < bestD) { bestD = d; best = r[0]; }
    }
    run.selected = bestD <= Math.max(12, run.scale * sc.body_radius * 2) ? best : null;
    draw(run);
  });
  return run;
}

function toScreen(run, x, y) {
  const c = run.canvas;
  return [(x - run.cx) * run.scale + c.width / 2, c.height / 2 - (y - run.cy) * run.scale];
}

function fromScreen(run, sx, sy) {
  const c = run.canvas;
  return [(sx - c.width / 2) / run.scale + run.cx, (c.height / 2 - sy) / run.scale + run.cy];
}

/// One scale for every panel: the smallest that fits each run's swarm, times the zoom.
function lockScale() {
  const fits = view.runs.filter((r) => r.bounds).map((r) => r.fitScale);
  if (!fits.length) return;
  view.baseScale = Math.min(...fits);
  for (const r of view.runs) r.scale = view.baseScale * view.zoom;
}

function zoomAt(run, px, py, factor) {
  const [wx, wy] = fromScreen(run, px, py);
  view.zoom = Math.max(0.05, Math.min(200, view.zoom * factor));
  lockScale();
  // The point under the pointer stays there; the other panels zoom about their centres.
  const c = run.canvas;
  run.cx = wx - (px - c.width / 2) / run.scale;
  run.cy = wy - (c.height / 2 - py) / run.scale;
  run.moved = true;
  view.runs.forEach(draw);
}
view.zoomAt = (k, px, py, factor) => zoomAt(view.runs[k], px, py, factor);
/// Back to the fitted view (double click).
function resetZoom() {
  view.zoom = 1;
  for (const r of view.runs) {
    if (r.bounds) { r.cx = (r.bounds.x0 + r.bounds.x1) / 2; r.cy = (r.bounds.y0 + r.bounds.y1) / 2; r.moved = false; }
  }
  lockScale();
  view.runs.forEach(draw);
}

function fitBounds(run, rows, grow) {
  let x0 = Infinity, y0 = Infinity, x1 = -Infinity, y1 = -Infinity;
  for (const r of rows) {
    x0 = Math.min(x0, r[1]); x1 = Math.max(x1, r[1]);
    y0 = Math.min(y0, r[2]); y1 = Math.max(y1, r[2]);
  }
  if (!isFinite(x0)) return;
  const m = run.scenario.comm_range;  // a robot at the edge keeps its range circle in view
  x0 -= m; y0 -= m; x1 += m; y1 += m;
  if (grow && run.bounds) {
    const b = run.bounds;
    x0 = Math.min(x0, b.x0); y0 = Math.min(y0, b.y0); x1 = Math.max(x1, b.x1); y1 = Math.max(y1, b.y1);
  }
  run.bounds = { x0, y0, x1, y1 };
  const w = run.canvas.width, hgt = run.canvas.height;
  run.fitScale = Math.min(w / (x1 - x0), hgt / (y1 - y0));
  if (!run.moved) { run.cx = (x0 + x1) / 2; run.cy = (y0 + y1) / 2; }
  lockScale();
}

function truthDegree(run, r) {
  const R = run.scenario.comm_range;
  let d = 0;
  for (const o of run.robots) if (o !== r && o[8] && Math.hypot(o[1] - r[1], o[2] - r[2]) <= R) d++;
  return d;
}

function draw(run) {
  const c = run.canvas, g = c.getContext("2d"), sc = run.scenario;
  g.clearRect(0, 0, c.width, c.height);
  if (!run.bounds) {
    g.fillStyle = "#888";
    g.fillText(run.mode === "live" ? "waiting for the run's first poses" : "no poses", 20, 30);
    return;
  }
  const s = run.scale;
  // obstacles
  g.fillStyle = "#9a9a9a";
  for (const o of sc.obstacles) {
    g.beginPath();
    if (o.disc) {
      const [x, y] = toScreen(run, o.disc[0], o.disc[1]);
      g.arc(x, y, o.disc[2] * s, 0, 2 * Math.PI);
    } else {
      o.polygon.forEach((v, k) => { const [x, y] = toScreen(run, v[0], v[1]); k ? g.lineTo(x, y) : g.moveTo(x, y); });
      g.closePath();
    }
    g.fill();
  }
  // beacon: drawn where it is, or as an arrow at the edge toward it
  if (sc.beacon.enabled) {
    let [bx, by] = toScreen(run, sc.beacon.x, sc.beacon.y);
    const inside = bx >= 0 && by >= 0 && bx <= c.width && by <= c.height;
    g.fillStyle = "#f5c400";
    g.strokeStyle = "#a08000";
    if (inside) {
      g.beginPath(); g.arc(bx, by, 8, 0, 2 * Math.PI); g.fill(); g.stroke();
    } else {
      const cx = c.width / 2, cy = c.height / 2, a = Math.atan2(by - cy, bx - cx);
      const ex = cx + Math.cos(a) * (c.width / 2 - 14), ey = cy + Math.sin(a) * (c.height / 2 - 14);
      g.beginPath();
      g.moveTo(ex + Math.cos(a) * 10, ey + Math.sin(a) * 10);
      g.lineTo(ex + Math.cos(a + 2.5) * 10, ey + Math.sin(a + 2.5) * 10);
      g.lineTo(ex + Math.cos(a - 2.5) * 10, ey + Math.sin(a - 2.5) * 10);
      g.closePath(); g.fill(); g.stroke();
      g.fillStyle = "#806000";
      g.fillText("beacon", ex - 18, ey + (Math.sin(a) > 0 ? -12 : 20));
    }
  }
  const alive = run.robots.filter((r) => r[8]);
  // The delivered graph's components: more than one is a partition (a fault, loss, distance).
  const part = (r) => (r.length > 10 && r[10] >= 0 ? r[10] : 0);
  run.parts = new Set(alive.map(part)).size;
  // links within R (ground truth); a pair within R in two delivered components: cut (red, dashed)
  if ($("links").checked && run.parts > 1) {
    g.strokeStyle = "rgba(215,25,28,0.8)";
    g.lineWidth = 1.5;
    g.setLineDash([4, 3]);
    g.beginPath();
    const R = sc.comm_range;
    for (let i = 0; i < alive.length; i++) {
      for (let j = i + 1; j < alive.length; j++) {
        const a = alive[i], b = alive[j];
        if (part(a) !== part(b) && Math.hypot(a[1] - b[1], a[2] - b[2]) <= R) {
          const [x0, y0] = toScreen(run, a[1], a[2]), [x1, y1] = toScreen(run, b[1], b[2]);
          g.moveTo(x0, y0); g.lineTo(x1, y1);
        }
      }
    }
    g.stroke();
    g.setLineDash([]);
    g.lineWidth = 1;
  }
  if ($("links").checked) {
    g.strokeStyle = "rgba(60,90,160,0.25)";
    g.lineWidth = 1;
    g.beginPath();
    const R = sc.comm_range;
    for (let i = 0; i < alive.length; i++) {
      for (let j = i + 1; j < alive.length; j++) {
        const a = alive[i], b = alive[j];
        if ((run.parts <= 1 || part(a) === part(b)) && Math.hypot(a[1] - b[1], a[2] - b[2]) <= R) {
          const [x0, y0] = toScreen(run, a[1], a[2]), [x1, y1] = toScreen(run, b[1], b[2]);
          g.moveTo(x0, y0); g.lineTo(x1, y1);
        }
      }
    }
    g.stroke();
  }
  // trails
  if ($("trails").checked) {
    g.strokeStyle = "rgba(0,0,0,0.18)";
    for (const [, pts] of run.trails) {
      if (pts.length < 2) continue;
      g.beginPath();
      pts.forEach((p, k) => { const [x, y] = toScreen(run, p[0], p[1]); k ? g.lineTo(x, y) : g.moveTo(x, y); });
      g.stroke();
    }
  }
  // radio range of the selected robot
  const sel = run.robots.find((r) => r[0] === run.selected);
  if (sel) {
    const [x, y] = toScreen(run, sel[1], sel[2]);
    g.setLineDash([5, 4]);
    g.strokeStyle = "#3050c0";
    g.beginPath(); g.arc(x, y, sc.comm_range * s, 0, 2 * Math.PI); g.stroke();
    g.setLineDash([]);
  }
  // robots: disc with heading
  const rad = Math.max(3, sc.body_radius * s);
  run.drawn = 0;
  for (const r of run.robots) {
    run.drawn++;
    const [x, y] = toScreen(run, r[1], r[2]);
    if (run.parts > 1 && r[8]) {
      // a halo in the colour of its delivered component
      g.fillStyle = PART_COLOURS[part(r) % PART_COLOURS.length] + "55";
      g.beginPath(); g.arc(x, y, rad * 2.2, 0, 2 * Math.PI); g.fill();
    }
    g.fillStyle = colourOf(r);
    g.beginPath(); g.arc(x, y, rad, 0, 2 * Math.PI); g.fill();
    g.strokeStyle = r[0] === run.selected ? "#000" : "rgba(0,0,0,0.5)";
    g.lineWidth = r[0] === run.selected ? 2 : 1;
    g.stroke();
    g.beginPath(); g.moveTo(x, y); g.lineTo(x + Math.cos(r[3]) * rad * 1.6, y - Math.sin(r[3]) * rad * 1.6); g.stroke();
  }
  g.lineWidth = 1;
  // scale bar: R
  const bar = sc.comm_range * s;
  g.strokeStyle = "#333"; g.fillStyle = "#333";
  g.beginPath(); g.moveTo(12, c.height - 14); g.lineTo(12 + bar, c.height - 14); g.stroke();
  g.fillText(`R = ${sc.comm_range} units`, 14, c.height - 20);
  g.fillText(`step ${run.step}`, 12, 16);
  const inForce = run.faults.filter((f) => f.from <= run.step && run.step < f.to);
  if (run.parts > 1 || inForce.length) {
    g.fillStyle = run.parts > 1 ? "#b2182b" : "#a05000";
    const what = inForce.map((f) => f.kind).join(", ");
    g.fillText(`${run.parts > 1 ? `radio partitioned: ${run.parts} delivered components` : "radio whole"}` +
      `${what ? ` (fault in force: ${what})` : ""}`, 12, 30);
    g.fillStyle = "#333";
  }
  // the robot panel
  if (sel) {
    const st = STATES[sel[4]] || String(sel[4]);
    run.panel.textContent =
      `robot ${sel[0]}${sel[8] ? "" : " (dead)"}\nstate ${st}\n` +
      `degree ${sel[7]} counted, ${truthDegree(run, sel)} ground truth\n` +
      `beta ${sel[9]}, red ${sel[5] ? "yes" : "no"}, group ${sel[6]}\n` +
      `x ${sel[1].toFixed(2)}, y ${sel[2].toFixed(2)}`;
  } else {
    run.panel.textContent = "click a robot";
  }
  drawPlots(run);
}

function drawPlots(run) {
  const stepCol = 0;
  for (const p of run.plots) {
    const k = run.columns.indexOf(p.col);
    const c = p.canvas, g = c.getContext("2d");
    g.clearRect(0, 0, c.width, c.height);
    if (k < 0 || run.measures.length === 0) continue;
    const pts = run.measures.filter((m) => m[k] !== null).map((m) => [m[stepCol], m[k]]);
    if (!pts.length) continue;
    // Replay: the whole run; live: up to now.
    const lastStep = pts[pts.length - 1][0];
    const t1 = run.mode === "live" ? Math.max(1, run.step, lastStep) : Math.max(run.scenario.steps, lastStep);
    let v0 = Math.min(0, ...pts.map((q) => q[1])), v1 = Math.max(...pts.map((q) => q[1]));
    if (v1 <= v0) v1 = v0 + 1;
    const X = (t) => 4 + (c.width - 8) * t / t1, Y = (v) => c.height - 12 - (c.height - 18) * (v - v0) / (v1 - v0);
    shadeFaults(g, run.faults, X, c.height - 10);
    g.strokeStyle = "#2b7bba";
    g.beginPath();
    pts.forEach((q, i) => (i ? g.lineTo(X(q[0]), Y(q[1])) : g.moveTo(X(q[0]), Y(q[1]))));
    g.stroke();
    g.fillStyle = "#555";
    g.font = "10px sans-serif";
    const last = pts.filter((q) => q[0] <= Math.max(run.step, 0)).pop() || pts[0];
    g.fillText(`${+last[1].toFixed(2)} (max ${+v1.toFixed(2)})`, 6, c.height - 2);
    if (run.step >= 0) {
      g.strokeStyle = "#c33";
      g.beginPath(); g.moveTo(X(run.step), 0); g.lineTo(X(run.step), c.height - 10); g.stroke();
    }
  }
}

/// Shades the steps each fault was in force, [from, to), from x = X(step), height h.
function shadeFaults(g, faults, X, h) {
  g.fillStyle = FAULT_SHADE;
  for (const f of faults) {
    const a = X(f.from), b = X(Math.max(f.from + 1, f.to));
    g.fillRect(a, 0, Math.max(2, b - a), h);
  }
}

/// Fault intervals from events.csv's fault_started / fault_ended rows (detail "id=<id> {...}"):
/// {id, kind, from, to}; a fault not ended is in force to the run's end.
function faultIntervals(events, end) {
  const open = new Map(), out = [];
  for (const e of events) {
    if (e.kind !== "fault_started" && e.kind !== "fault_ended") continue;
    const m = /^id=(\S+)\s*(.*)$/.exec(e.detail || "");
    if (!m) continue;
    const kind = (/kind:\s*([a-z_]+)/.exec(m[2]) || [])[1] || "fault";
    if (e.kind === "fault_started") {
      const f = { id: m[1], kind, from: e.step, to: null };
      open.set(m[1], f);
      out.push(f);
    } else if (open.has(m[1])) {
      open.get(m[1]).to = e.step;
      open.delete(m[1]);
    }
  }
  // heal, clear and the like act at once: no interval of their own
  return out.filter((f) => !["heal", "clear", "thaw", "restart"].includes(f.kind))
    .map((f) => ({ ...f, to: f.to === null ? end : f.to }));
}

function addEvents(run, evs) {
  for (const e of evs) {
    run.events.push(e);
    if (e.kind === "agent_joined") continue;  // one per robot at the start: not news
    const li = el("li", null, `step ${e.step}: ${e.kind}${e.robot >= 0 ? " robot " + e.robot : ""}${e.detail ? " (" + e.detail + ")" : ""}`);
    li.addEventListener("click", () => { if (run.mode === "replay") setStep(e.step); });
    run.eventsEl.append(li);
  }
  run.faults = faultIntervals(run.events, Math.max(run.scenario.steps, run.step));
}

// ---- replay --------------------------------------------------------------

async function loadReplay(run) {
  const res = await fetch(`api/run/${run.index}/replay`);
  const j = await res.json();
  if (!res.ok) { run.statusEl.textContent = j.error || "no records"; return; }
  run.mode = "replay";
  run.frames = j.frames;
  run.columns = j.columns;
  run.measures = j.measures;
  run.eventsEl.textContent = "";
  run.events = [];
  addEvents(run, j.events);
  const all = [];
  for (const f of run.frames) for (const r of f.robots) all.push(r);
  run.bounds = null;
  // Fit the swarm over the whole replay (zoom and pan from there; a double click comes back).
  fitBounds(run, all, false);
  run.statusEl.textContent = `replay of ${run.dir}: ${run.frames.length} recorded poses (every ${run.scenario.pose_interval} steps)`;
}

function frameAt(run, step) {
  let lo = 0, hi = run.frames.length - 1, k = -1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (run.frames[mid].step <= step) { k = mid; lo = mid + 1; } else hi = mid - 1;
  }
  return k;
}

function showReplay(run, step) {
  const k = frameAt(run, step);
  if (k < 0) { run.robots = []; run.step = -1; draw(run); return; }
  run.robots = run.frames[k].robots;
  run.step = run.frames[k].step;
  run.trails = new Map();
  for (let i = Math.max(0, k - TRAIL); i <= k; i++) {
    for (const r of run.frames[i].robots) {
      if (!run.trails.has(r[0])) run.trails.set(r[0], []);
      run.trails.get(r[0]).push([r[1], r[2]]);
    }
  }
  draw(run);
}

function timeText(step) {
  const sc = view.runs[0].scenario;
  const sec = step * sc.step_ms / 1000;
  return `step ${step} of ${view.maxStep}, ${sec.toFixed(1)} s simulated`;
}

function setStep(step) {
  view.step = Math.max(0, Math.min(view.maxStep, Math.round(step)));
  $("slider").value = view.step;
  $("clock").textContent = timeText(view.step);
  for (const run of view.runs) if (run.mode === "replay") showReplay(run, view.step);
}
view.setStep = setStep;

function setupTimeline() {
  const replays = view.runs.filter((r) => r.mode === "replay");
  if (!replays.length) return;
  const steps = new Set();
  for (const r of replays) for (const f of r.frames) steps.add(f.step);
  view.steps = [...steps].sort((a, b) => a - b);
  view.maxStep = view.steps.length ? view.steps[view.steps.length - 1] : 0;
  $("timeline").hidden = false;
  $("slider").max = view.maxStep;
  $("slider").step = 1;
  const m = $("marks");
  m.width = m.clientWidth || 600;
  const g = m.getContext("2d");
  g.clearRect(0, 0, m.width, m.height);
  const X = (t) => m.width * t / Math.max(1, view.maxStep);
  for (const r of replays) shadeFaults(g, r.faults, X, m.height);
  g.fillStyle = "#c33";
  for (const r of replays) {
    for (const e of r.events) {
      if (e.kind === "agent_joined") continue;
      g.fillRect(Math.round(m.width * e.step / Math.max(1, view.maxStep)) - 1, 0, 2, m.height);
    }
  }
  setStep(view.step);
}

function stepBy(dir) {
  const s = view.steps;
  if (!s.length) return;
  let k = s.findIndex((x) => x > view.step);
  if (k < 0) k = s.length;
  const cur = s.indexOf(view.step);
  const next = dir > 0 ? (cur >= 0 ? cur + 1 : k) : (cur >= 0 ? cur - 1 : k - 1);
  setStep(s[Math.max(0, Math.min(s.length - 1, next))]);
}

let lastTick = null;
function playLoop(t) {
  if (!view.playing) return;
  if (lastTick !== null) {
    const sc = view.runs[0].scenario;
    // 1x: simulated time at the scenario's realtime pace (step_ms per step)
    const steps = (t - lastTick) / sc.step_ms * Number($("speed").value);
    view.fraction = (view.fraction || 0) + steps;
    const whole = Math.floor(view.fraction);
    view.fraction -= whole;
    if (view.step + whole >= view.maxStep) { setStep(view.maxStep); togglePlay(false); return; }
    setStep(view.step + whole);
  }
  lastTick = t;
  requestAnimationFrame(playLoop);
}

function togglePlay(on) {
  view.playing = on === undefined ? !view.playing : on;
  $("play").textContent = view.playing ? "pause" : "play";
  lastTick = null;
  if (view.playing) {
    if (view.step >= view.maxStep) setStep(0);
    requestAnimationFrame(playLoop);
  }
}

// ---- live ----------------------------------------------------------------

async function pollLive(run) {
  try {
    const res = await fetch(`api/run/${run.index}/live?m=${run.mseen}&e=${run.eseen}`);
    const j = await res.json();
    if (j.columns.length) run.columns = j.columns;
    run.measures.push(...j.measures);
    run.mseen = j.measures_total;
    addEvents(run, j.events);
    run.eseen = j.events_total;
    if (j.robots.length && j.step !== run.step) {
      run.robots = j.robots;
      run.step = j.step;
      fitBounds(run, run.robots, true);
      for (const r of run.robots) {
        if (!run.trails.has(r[0])) run.trails.set(r[0], []);
        const t = run.trails.get(r[0]);
        t.push([r[1], r[2]]);
        if (t.length > TRAIL * 4) t.shift();
      }
    }
    run.statusEl.textContent = `live: ${j.status}${j.error ? " (" + j.error + ")" : ""}, step ${j.step} of ${j.steps || run.scenario.steps}`;
    draw(run);
    if (j.finished) {
      // The run has ended: its records take over, with the timeline.
      await loadReplay(run);
      view.step = run.frames.length ? run.frames[run.frames.length - 1].step : 0;
      setupTimeline();
      return;
    }
  } catch (err) {
    run.statusEl.textContent = "live: " + err;
  }
  setTimeout(() => pollLive(run), 100);
}

// ---- start ---------------------------------------------------------------

async function start() {
  legend();
  for (const id of ["colour", "links", "trails"]) {
    $(id).addEventListener("change", () => { legend(); view.runs.forEach(draw); });
  }
  $("slider").addEventListener("input", () => setStep(Number($("slider").value)));
  $("play").addEventListener("click", () => togglePlay());
  $("back").addEventListener("click", () => stepBy(-1));
  document.addEventListener("dblclick", (ev) => { if (ev.target.classList.contains("world")) resetZoom(); });
  $("fwd").addEventListener("click", () => stepBy(1));
  try {
    MEASURES = (await (await fetch("measures.json")).json()).measures;
  } catch (e) {
    MEASURES = [];  // the columns' names stand for their words
  }
  const infos = await (await fetch("api/runs")).json();
  view.runs = infos.map(makeRun);
  for (const run of view.runs) if (run.mode === "replay") await loadReplay(run);
  setupTimeline();
  view.mode = view.runs.some((r) => r.mode === "live") ? "live" : "replay";
  for (const run of view.runs) {
    if (run.mode === "live") pollLive(run);
    else draw(run);
  }
  view.ready = true;
}

/// Where robot `id` of run `k` is drawn, in page coordinates (for tests and scripts).
view.screenOf = (k, id) => {
  const run = view.runs[k];
  const r = run.robots.find((q) => q[0] === id);
  if (!r) return null;
  const [sx, sy] = toScreen(run, r[1], r[2]);
  const rect = run.canvas.getBoundingClientRect();
  return { x: rect.left + sx * rect.width / run.canvas.width, y: rect.top + sy * rect.height / run.canvas.height };
};

start();
