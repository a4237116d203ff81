#!/usr/bin/env python3
"""Thesis figures 4.43 and 4.44 (ch. 4.4): "the area covered by a swarm of 40 robots
when the beta threshold follows a transition from beta = 1 to beta = 20 and vice-versa
... when beta is raised the area coverage slowly reduces to reach an equilibrium in
around 100,000 time steps, whereas the swarm only needs 50,000 steps to return to the
initial spread" (4.43); the edge connectivity rises "towards a plateau and then swiftly"
falls (4.44).

A scenario has one beta for the whole run, so the transition is a chain of three runs
of the same seed: beta 1 for 100,000 steps, beta 20 for 200,000, beta 1 for 200,000;
each run starts from the poses and headings of the previous run's last step
(`initial_poses`, rounded to poses.csv's 6 decimals). What the chain does not carry
over: each robot's memory (last round's neighbour list, its state in a manoeuvre)
starts empty at each change, one cadence of difference from a threshold changed in
place. 40 robots, cadence 100, noise 2 %, 10 seeds (the thesis draws one run).

  transition.py run OUT_DIR [--swarm build/bin/swarm] [--seeds 1-10] [--check-seeds 1]
      the chains with swarm_floor (the in-process stepper); the chains of --check-seeds
      again as real multi-process `swarm run`s, compared byte for byte (metrics.csv and
      poses.csv of every phase)
  transition.py collect OUT_DIR     data/transition/runs.csv, series.csv and check.csv

Per seed (runs.csv): the area and edge connectivity as the mean of the last 10 samples
of each phase (area_1, area_2, area_3, edge_connectivity_1...), and the steps each
change took to go 90 % of the way to the next phase's level (aggregation_steps after
the raise, spreading_steps after the return).
"""
import csv
import filecmp
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENARIO = os.path.join(HERE, "..", "scenarios", "default.yaml")
SET = ["robots=40", "cadence=100", "noise.level=0.02", "sample_interval=1000"]
PHASES = [(1, 100000), (20, 200000), (1, 200000)]
DATA = os.path.join(HERE, "data", "transition")


def seeds_of(text):
    out = []
    for part in text.split(","):
        a, _, b = part.partition("-")
        out += list(range(int(a), int(b or a) + 1))
    return out


def last_poses(run_dir):
    """[[x, y, theta_degrees], ...] of the last step in poses.csv, by robot id."""
    with open(os.path.join(run_dir, "poses.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    last = max(int(r["step"]) for r in rows)
    rows = sorted((r for r in rows if int(r["step"]) == last), key=lambda r: int(r["robot"]))
    return [[float(r["x"]), float(r["y"]), math.degrees(float(r["theta"]))] for r in rows]


def yaml_poses(poses):
    return "[" + ", ".join(f"[{x:.6f}, {y:.6f}, {t:.6f}]" for x, y, t in poses) + "]"


def chain(swarm, out, seed, engine):
    """The three runs of one seed into OUT/ENGINE/SEED/PHASE; returns the run folders."""
    dirs, poses = [], None
    for i, (beta, steps) in enumerate(PHASES):
        d = os.path.join(out, engine, str(seed), str(i + 1))
        if os.path.exists(os.path.join(d, "summary.json")):
            dirs.append(d)
            poses = last_poses(d)
            continue
        sets = SET + [f"beta={beta}"] + ([f"initial_poses={yaml_poses(poses)}"] if poses else [])
        exe = [os.path.join(os.path.dirname(swarm), "swarm_floor")] if engine == "inprocess" else [swarm, "run", "--quiet"]
        cmd = exe + [SCENARIO, "--seed", str(seed), "--steps", str(steps), "--out", d]
        for s in sets:
            cmd += ["--set", s]
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
        dirs.append(d)
        poses = last_poses(d)
    return dirs


def run(argv):
    import argparse
    ap = argparse.ArgumentParser(prog="transition.py run")
    ap.add_argument("out")
    ap.add_argument("--swarm", default="build/bin/swarm")
    ap.add_argument("--seeds", default="1-10")
    ap.add_argument("--check-seeds", default="1")
    a = ap.parse_args(argv)
    checks = []
    for seed in seeds_of(a.seeds):
        chain(a.swarm, a.out, seed, "inprocess")
        print(f"transition: seed {seed} done", flush=True)
    for seed in seeds_of(a.check_seeds) if a.check_seeds else []:
        floor = chain(a.swarm, a.out, seed, "inprocess")
        proc = chain(a.swarm, a.out, seed, "processes")
        for i, (f, p) in enumerate(zip(floor, proc)):
            same = [int(filecmp.cmp(os.path.join(f, n), os.path.join(p, n), shallow=False)) for n in ("metrics.csv", "poses.csv")]
            checks.append([seed, i + 1, os.path.relpath(f, a.out), os.path.relpath(p, a.out)] + same)
            print(f"transition: seed {seed} phase {i + 1}: metrics {'identical' if same[0] else 'DIFFER'}, "
                  f"poses {'identical' if same[1] else 'DIFFER'}", flush=True)
    with open(os.path.join(a.out, "check.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["seed", "phase", "run_dir", "check_dir", "metrics_identical", "poses_identical"])
        w.writerows(checks)
    return 0 if all(c[4] and c[5] for c in checks) else 1


def series(run_dirs):
    """(step over the chain, area, edge connectivity, connected) per sample; each later phase's
    step-0 sample is the previous phase's last one, and is left out."""
    out, offset = [], 0
    for i, d in enumerate(run_dirs):
        with open(os.path.join(d, "metrics.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        for r in rows:
            if i > 0 and r["step"] == "0":
                continue
            ec = r["edge_connectivity"]
            out.append((offset + int(r["step"]), float(r["area"]), float(ec) if ec != "" else None, int(r["connected"])))
        offset += PHASES[i][1]
    return out


def _last10(rows, end, col):
    v = [r[col] for r in rows if r[0] <= end and r[col] is not None][-10:]
    return sum(v) / len(v) if v else None


def _time_to(rows, start, target_from, target_to):
    """Steps after `start` until the area first goes 90 % of the way from target_from to target_to."""
    goal = target_from + 0.9 * (target_to - target_from)
    for step, area, _, _ in rows:
        if step > start and ((target_to < target_from and area <= goal) or (target_to >= target_from and area >= goal)):
            return step - start
    return None


def collect(argv):
    out = argv[0]
    os.makedirs(DATA, exist_ok=True)
    root = os.path.join(out, "inprocess")
    seeds = sorted(int(s) for s in os.listdir(root))
    ends = [sum(p[1] for p in PHASES[:i + 1]) for i in range(len(PHASES))]
    cols = ["seed", "engine", "status", "successful", "disconnected_at", "area_1", "area_2", "area_3",
            "edge_connectivity_1", "edge_connectivity_2", "edge_connectivity_3", "aggregation_steps", "spreading_steps",
            "connected_share"]
    with open(os.path.join(DATA, "runs.csv"), "w", newline="") as f, \
            open(os.path.join(DATA, "series.csv"), "w", newline="") as g:
        w = csv.writer(f, lineterminator="\n")
        s = csv.writer(g, lineterminator="\n")
        w.writerow(cols)
        s.writerow(["seed", "step", "area", "edge_connectivity", "connected"])
        for seed in seeds:
            dirs = [os.path.join(root, str(seed), str(i + 1)) for i in range(len(PHASES))]
            rows = series(dirs)
            for r in rows:
                s.writerow([seed, r[0], repr(round(r[1], 6)), "" if r[2] is None else repr(round(r[2], 6)), r[3]])
            a = [_last10(rows, e, 1) for e in ends]
            ec = [_last10(rows, e, 2) for e in ends]
            agg = _time_to(rows, ends[0], a[0], a[1])
            spread = _time_to(rows, ends[1], a[1], a[2])
            first_split = next((r[0] for r in rows if not r[3]), None)
            w.writerow([seed, "inprocess", "completed", int(first_split is None), "" if first_split is None else first_split]
                       + [repr(round(x, 9)) if x is not None else "" for x in a + ec]
                       + ["" if agg is None else agg, "" if spread is None else spread,
                          repr(round(sum(r[3] for r in rows) / len(rows), 9))])
    check = os.path.join(out, "check.csv")
    if os.path.exists(check):
        with open(check) as src, open(os.path.join(DATA, "check.csv"), "w") as dst:
            dst.write(src.read())
    print(f"data/transition: {len(seeds)} chains")
    return 0


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "run":
        sys.exit(run(sys.argv[2:]))
    if len(sys.argv) == 3 and sys.argv[1] == "collect":
        sys.exit(collect(sys.argv[2:]))
    print(__doc__)
    sys.exit(2)
