#!/usr/bin/env node
// swarm view in a real browser: Debian's /usr/bin/chromium, headless, driven by
// puppeteer-core (deploy/view/test/package-lock.json).
//
//   node view_test.js --bin BUILD/bin --tmp DIR
//
// 1. live: a running 10-robot realtime run; the page draws 10 robots and its step advances;
// 2. replay: a finished lockstep run; scrubbed to a sampled step, the positions the page
//    holds equal poses.csv there; a clicked robot's panel names it, its degree and beta;
// 3. a screenshot (DIR/view-replay.png, DIR/view-live.png) that is not blank;
// 4. poses at their own interval: a 3,000-step replay has 31 frames (pose_interval 100), not
//    the 7 metrics rows (sample_interval 500);
// 5. two runs side by side, one with a partition: one scale for both panels, the wheel zooms
//    both, a drag pans one; the fault's steps shaded on the timeline and the plots; the
//    partition drawn (delivered components, cut links) at a step inside it, not after.
// Exits 77 (ctest: skipped) when puppeteer-core or chromium is not installed, 1 on a failure.
"use strict";

const { spawn } = require("child_process");
const fs = require("fs");
const path = require("path");

const args = process.argv.slice(2);
const opt = (k, d) => { const i = args.indexOf(k); return i >= 0 ? args[i + 1] : d; };
const bin = path.resolve(opt("--bin", "build/bin"));
const tmp = path.resolve(opt("--tmp", "/tmp/swarm-view-test"));
const chromium = opt("--chromium", "/usr/bin/chromium");

let puppeteer;
try {
  puppeteer = require("puppeteer-core");
} catch (e) {
  console.error("view_test: puppeteer-core missing (deploy/install_deps.sh runs npm ci in deploy/view/test): skipped");
  process.exit(77);
}
if (!fs.existsSync(chromium)) {
  console.error(`view_test: ${chromium} missing (Debian package chromium): skipped`);
  process.exit(77);
}

const failures = [];
function check(cond, what) {
  if (!cond) { failures.push(what); console.error("FAIL: " + what); } else console.log("ok: " + what);
}
const children = [];
function start(cmd, argv) {
  const p = spawn(cmd, argv, { stdio: ["ignore", "pipe", "pipe"] });
  p.out = "";
  p.stdout.on("data", (d) => { p.out += d; });
  p.stderr.on("data", (d) => { p.out += d; });
  p.done = new Promise((res) => p.on("exit", (code, sig) => res(code === null ? 128 + 1 : code)));
  children.push(p);
  return p;
}
async function stop(p) {
  if (p.exitCode === null && p.signalCode === null) p.kill("SIGINT");
  const t = setTimeout(() => p.kill("SIGKILL"), 60000);
  await p.done;
  clearTimeout(t);
}
// A free port chosen by the OS: swarm view prints the URL it bound.
async function viewUrl(p) {
  for (let i = 0; i < 600; i++) {
    const m = p.out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
    if (m) return m[0];
    if (p.exitCode !== null) break;
    await new Promise((r) => setTimeout(r, 100));
  }
  throw new Error("swarm view printed no URL: " + p.out);
}
// A GET with the Host header a DNS-rebound page would send (a browser does not let a page set it).
function getWithHost(port, host, pathname) {
  return new Promise((resolve, reject) => {
    const req = require("http").request({ host: "127.0.0.1", port, path: pathname, headers: { Host: host } }, (res) => {
      let body = "";
      res.on("data", (d) => { body += d; });
      res.on("end", () => resolve({ status: res.statusCode, body }));
    });
    req.on("error", reject);
    req.end();
  });
}
function poses(dir) {
  const lines = fs.readFileSync(path.join(dir, "poses.csv"), "utf8").trim().split("\n");
  const head = lines[0].split(",");
  return lines.slice(1).map((l) => Object.fromEntries(l.split(",").map((v, k) => [head[k], Number(v)])));
}
async function notBlank(page, file) {
  await page.screenshot({ path: file });
  check(fs.statSync(file).size > 10000, `${file} is more than 10 kB`);
  // The world canvas: many drawn pixels, several colours.
  const stats = await page.evaluate(() => {
    const c = document.querySelector("canvas.world");
    const d = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
    let painted = 0;
    const colours = new Set();
    for (let i = 0; i < d.length; i += 4) {
      if (d[i + 3] > 0) { painted++; colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]); }
    }
    return { painted, colours: colours.size, total: d.length / 4 };
  });
  check(stats.painted > 500 && stats.colours >= 3, `${path.basename(file)}: canvas drawn (${stats.painted} px, ${stats.colours} colours)`);
}

async function main() {
  fs.rmSync(tmp, { recursive: true, force: true });
  fs.mkdirSync(tmp, { recursive: true });
  const swarm = path.join(bin, "swarm");
  const browser = await puppeteer.launch({
    executablePath: chromium,
    headless: true,
    args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"],
    protocolTimeout: 900000,  // above every wait below
  });
  try {
    // ---- live ----
    const liveDir = path.join(tmp, "live");
    const run = start(swarm, ["run", "--robots", "10", "--mode", "realtime", "--steps", "200000", "--out", liveDir, "--quiet"]);
    const live = start(swarm, ["view", liveDir]);
    const url = await viewUrl(live);
    const page = await browser.newPage();
    await page.setViewport({ width: 1200, height: 800 });
    page.setDefaultTimeout(180000);
    await page.goto(url, { waitUntil: "load" });
    try {
      await page.waitForFunction(() => window.swarmView.ready && window.swarmView.runs[0].drawn === 10 && window.swarmView.runs[0].step > 0,
        { timeout: 300000, polling: 200 });
    } catch (e) {
      const status = await page.evaluate(() => document.querySelector(".run .status")?.textContent);
      throw new Error(`live view: no 10 robots within 300 s (page: ${status}; swarm run: ${run.out.trim()}; progress: ` +
        `${fs.existsSync(path.join(liveDir, "progress")) ? fs.readFileSync(path.join(liveDir, "progress"), "utf8").trim() : "none"})`);
    }
    const first = await page.evaluate(() => window.swarmView.runs[0].step);
    check(true, `live view draws 10 robots at step ${first}`);
    await page.waitForFunction((s) => window.swarmView.runs[0].step > s, { timeout: 120000, polling: 200 }, first);
    const later = await page.evaluate(() => window.swarmView.runs[0].step);
    check(later > first, `live step advances (${first} -> ${later})`);
    await notBlank(page, path.join(tmp, "view-live.png"));
    await page.close();
    await stop(run);
    await stop(live);

    // ---- replay ----
    const repDir = path.join(tmp, "replay");
    const lock = start(swarm, ["run", "--robots", "10", "--steps", "3000", "--set", "sample_interval=500", "--seed", "5", "--out", repDir, "--quiet"]);
    const rc = await lock.done;
    check(rc === 0, `lockstep run exits 0 (${rc}) ${rc ? lock.out : ""}`);
    const rows = poses(repDir);
    // A row naming files by absolute paths, as a failed run's run_failed does ("see RUN/logs/world.log"),
    // added the one way the record takes a row from outside its monitor.
    const added = start(path.join(bin, "monitor"), ["--scenario", path.join(repDir, "scenario.yaml"), "--run-dir", repDir,
      "--add-event", "run_failed", "--step", "3000", "--detail", `planted: see ${repDir}/logs/world.log and /etc/hostname`]);
    const addedRc = await added.done;
    check(addedRc === 0, `monitor --add-event exits 0 (${addedRc}) ${addedRc ? added.out : ""}`);
    const view = start(swarm, ["view", repDir]);
    const url2 = await viewUrl(view);
    // The Host check (DNS rebinding) and no absolute path of this machine in the API.
    const port = Number(new URL(url2).port);
    const own = await getWithHost(port, `127.0.0.1:${port}`, "/api/runs");
    check(own.status === 200, `/api/runs for Host 127.0.0.1:${port} answers 200 (${own.status})`);
    check(!own.body.includes(tmp) && !/"dir":"\//.test(own.body), `/api/runs names no absolute path (${own.body.slice(0, 120)})`);
    // Nor the record's own text: the planted row comes with the run's name and file names only.
    const replayApi = await getWithHost(port, `127.0.0.1:${port}`, "/api/run/0/replay");
    const planted = replayApi.status === 200 ? JSON.parse(replayApi.body).events.find((e) => e.kind === "run_failed") : undefined;
    check(planted && planted.detail === "planted: see replay/logs/world.log and hostname",
      `/api/run/0/replay's events name no absolute path (${planted ? planted.detail : replayApi.status})`);
    check(!replayApi.body.includes(tmp) && !replayApi.body.includes("/etc/"), "/api/run/0/replay names no absolute path anywhere");
    const rebound = await getWithHost(port, `evil.example:${port}`, "/api/runs");
    check(rebound.status === 403 && !rebound.body.includes("scenario"), `/api/runs for Host evil.example is refused (${rebound.status})`);
    const page403 = await getWithHost(port, `evil.example:${port}`, "/");
    check(page403.status === 403, `the page for Host evil.example is refused (${page403.status})`);
    const p2 = await browser.newPage();
    await p2.setViewport({ width: 1200, height: 800 });
    p2.setDefaultTimeout(180000);
    await p2.goto(url2, { waitUntil: "load" });
    await p2.waitForFunction(() => window.swarmView.ready && window.swarmView.mode === "replay", { timeout: 120000 });
    const target = 1500;
    // Scrub: the slider, as a user drags it.
    await p2.evaluate((t) => {
      const s = document.getElementById("slider");
      s.value = t;
      s.dispatchEvent(new Event("input"));
    }, target);
    const shown = await p2.evaluate(() => ({ step: window.swarmView.runs[0].step, robots: window.swarmView.runs[0].robots,
      clock: document.getElementById("clock").textContent }));
    check(shown.step === target, `replay scrubbed to step ${target} (page at ${shown.step}, "${shown.clock}")`);
    const at = rows.filter((r) => r.step === target);
    check(at.length === 10 && shown.robots.length === 10, `10 poses at step ${target} (csv ${at.length}, page ${shown.robots.length})`);
    let worst = 0;
    for (const r of at) {
      const q = shown.robots.find((x) => x[0] === r.robot);
      if (!q) { worst = Infinity; continue; }
      worst = Math.max(worst, Math.abs(q[1] - r.x), Math.abs(q[2] - r.y), Math.abs(q[3] - r.theta));
      check(q[4] === r.state && q[7] === r.degree && q[8] === r.alive, `robot ${r.robot}: state, degree, alive as in poses.csv`);
    }
    check(worst <= 1e-5, `positions equal poses.csv at step ${target} within its 6 decimals (worst ${worst})`);
    // Click robot 3 and read its panel.
    const pos = await p2.evaluate(() => window.swarmView.screenOf(0, 3));
    await p2.mouse.click(pos.x, pos.y);
    const panel = await p2.$eval(".run .panel", (e) => e.textContent);
    const r3 = at.find((r) => r.robot === 3);
    check(panel.includes("robot 3"), `panel names robot 3: ${JSON.stringify(panel)}`);
    check(panel.includes(`degree ${r3.degree} counted`), `panel shows the counted degree ${r3.degree}`);
    check(/\d+ ground truth/.test(panel), "panel shows the ground-truth degree");
    check(panel.includes(`beta ${r3.beta}`), `panel shows beta ${r3.beta}`);
    // Poses at their own interval: 31 frames over 3,000 steps; the step button goes to the next one.
    const frames = await p2.evaluate(() => window.swarmView.runs[0].frames.map((f) => f.step));
    check(frames.length === 31 && frames[1] === 100 && frames[30] === 3000,
      `replay: 31 frames, every 100 steps (${frames.length}: ${frames.slice(0, 3).join(", ")}, ...)`);
    await p2.click("#fwd");
    check((await p2.evaluate(() => window.swarmView.runs[0].step)) === target + 100, "the step button goes to the next frame");
    await p2.evaluate((t) => window.swarmView.setStep(t), target);
    await notBlank(p2, path.join(tmp, "view-replay.png"));
    await stop(view);

    // ---- two runs side by side, time-locked ----
    const repDir2 = path.join(tmp, "replay2");
    // The second run: a still swarm (speed 0, no noise), cut by a line through its centroid from 1000 to 2000.
    const lock2 = start(swarm, ["run", "--robots", "10", "--steps", "3000", "--set", "sample_interval=500", "--seed", "6",
      "--set", "speed=0", "--set", "noise.level=0",
      "--set", "faults=[{at: 1000, duration: 1000, kind: partition, line: {angle: 90}}]", "--out", repDir2, "--quiet"]);
    check((await lock2.done) === 0, "second lockstep run exits 0");
    const both = start(swarm, ["view", repDir, repDir2]);
    const url3 = await viewUrl(both);
    const p3 = await browser.newPage();
    await p3.setViewport({ width: 1600, height: 800 });
    p3.setDefaultTimeout(180000);
    await p3.goto(url3, { waitUntil: "load" });
    await p3.waitForFunction(() => window.swarmView.ready && window.swarmView.runs.length === 2, { timeout: 120000 });
    await p3.evaluate(() => window.swarmView.setStep(2000));
    const steps = await p3.evaluate(() => window.swarmView.runs.map((r) => [r.step, r.robots.length]));
    check(JSON.stringify(steps) === JSON.stringify([[2000, 10], [2000, 10]]), `two runs time-locked at step 2000 (${JSON.stringify(steps)})`);
    const p2000 = poses(repDir2).filter((r) => r.step === 2000);
    const shown2 = await p3.evaluate(() => window.swarmView.runs[1].robots);
    check(p2000.every((r) => shown2.some((q) => q[0] === r.robot && Math.abs(q[1] - r.x) <= 1e-5 && Math.abs(q[2] - r.y) <= 1e-5)),
      "the second run shows its own poses.csv at step 2000");
    // One scale for both panels; the wheel zooms both about the pointer, a drag pans one.
    const scales = () => p3.evaluate(() => window.swarmView.runs.map((r) => r.scale));
    const s0 = await scales();
    check(s0[0] > 0 && s0[0] === s0[1], `one scale for both panels (${s0.map((x) => x.toFixed(3)).join(", ")})`);
    const gap = async () => {
      const a = await p3.evaluate(() => window.swarmView.screenOf(0, 0));
      const b = await p3.evaluate(() => window.swarmView.screenOf(0, 1));
      return Math.hypot(a.x - b.x, a.y - b.y);
    };
    const gap0 = await gap();
    const box = await p3.evaluate(() => { const r = document.querySelector("canvas.world").getBoundingClientRect(); return { x: r.left + r.width / 2, y: r.top + r.height / 2 }; });
    await p3.mouse.move(box.x, box.y);
    await p3.mouse.wheel({ deltaY: -400 });
    await p3.waitForFunction((s) => window.swarmView.runs[0].scale > s * 1.2, { timeout: 10000 }, s0[0]).catch(() => {});
    const s1 = await scales();
    const gap1 = await gap();
    check(s1[0] > s0[0] * 1.2 && s1[0] === s1[1], `the wheel zooms both panels (${s0[0].toFixed(3)} -> ${s1.map((x) => x.toFixed(3)).join(", ")})`);
    check(gap1 > gap0 * 1.2, `robots 0 and 1 drawn further apart after zooming in (${gap0.toFixed(1)} -> ${gap1.toFixed(1)} px)`);
    const before = await p3.evaluate(() => window.swarmView.screenOf(0, 0));
    await p3.mouse.move(box.x, box.y);
    await p3.mouse.down();
    await p3.mouse.move(box.x + 60, box.y + 30, { steps: 5 });
    await p3.mouse.up();
    const after = await p3.evaluate(() => window.swarmView.screenOf(0, 0));
    check(Math.abs(after.x - before.x - 60) < 2 && Math.abs(after.y - before.y - 30) < 2,
      `a drag pans the panel (robot 0 moved ${(after.x - before.x).toFixed(1)}, ${(after.y - before.y).toFixed(1)} px)`);
    // The fault: an interval from events.csv, shaded on the timeline and the plots.
    const faults = await p3.evaluate(() => window.swarmView.runs[1].faults);
    check(faults.length === 1 && faults[0].from === 1000 && faults[0].to === 2000 && faults[0].kind === "partition",
      `the partition's interval (${JSON.stringify(faults)})`);
    const shade = await p3.evaluate(() => {
      const px = (c, fx) => {
        const d = c.getContext("2d").getImageData(Math.round(c.width * fx), 1, 1, 1).data;
        return [d[0], d[1], d[2], d[3]];
      };
      const marks = document.getElementById("marks");
      const plot = document.querySelectorAll(".run")[1].querySelector("canvas.plot");
      return { inside: px(marks, 0.5), outside: px(marks, 0.85), plotIn: px(plot, 0.5), plotOut: px(plot, 0.85) };
    });
    const orange = (p) => p[3] > 20 && p[0] > 200 && p[1] > 100 && p[1] < 200 && p[2] < 80;
    check(orange(shade.inside) && !orange(shade.outside), `the timeline shades the fault's steps (${JSON.stringify(shade)})`);
    check(orange(shade.plotIn) && !orange(shade.plotOut), "the plot shades the fault's steps");
    // The partition drawn: one delivered component at 500, two or more at 1500, one at 2500.
    await p3.evaluate(() => window.swarmView.setStep(500));
    const whole = await p3.evaluate(() => window.swarmView.runs[1].parts);
    check(whole === 1, `before the fault: one delivered component (${whole})`);
    await p3.evaluate(() => window.swarmView.setStep(1500));
    const during = await p3.evaluate(() => window.swarmView.runs[1].parts);
    check(during >= 2, `at step 1500 the partitioned run draws ${during} delivered components`);
    await p3.screenshot({ path: path.join(tmp, "view-partition.png") });
    await p3.evaluate(() => window.swarmView.setStep(2500));
    const healed = await p3.evaluate(() => window.swarmView.runs[1].parts);
    check(healed === 1, `healed at step 2500: one delivered component (${healed})`);
    await p3.screenshot({ path: path.join(tmp, "view-two-runs.png") });
    await stop(both);
  } finally {
    await browser.close();
    for (const p of children) if (p.exitCode === null && p.signalCode === null) p.kill("SIGKILL");
  }
}

main().then(() => {
  if (failures.length) { console.error(`${failures.length} failure(s)`); process.exit(1); }
  console.log("view_test: all checks passed");
}, (e) => {
  console.error("view_test: " + (e && e.stack || e));
  for (const p of children) if (p.exitCode === null && p.signalCode === null) p.kill("SIGKILL");
  process.exit(1);
});
