#!/usr/bin/env python3
"""beta = 2 under faults (issue 6's experiment): bursty message loss at 0, 5, 10
and 20 % (a Gilbert-Elliott channel per link, mean burst 4 messages, on top of
the 2 % i.i.d. base noise) and the loss of 10 % of the agents (SIGKILL at step
20,000, no restart). Real lockstep `swarm run`s; prints one row per condition
with the coherence and connectivity figures, medians and means over seeds.

    tests/bench/faults_experiment.py [--build build] [--seeds 6] [--robots 20] [--steps 100000]
                                     [--parts none,bursty,kill]   (also: iid, the same rates i.i.d.)
"""
import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import tempfile


def conditions(robots, parts):
    killed = max(1, round(robots * 0.1))
    if "none" in parts:
        yield "no fault", "[]"
    for rate in (0.05, 0.10, 0.20):
        if "bursty" in parts:
            yield f"bursty loss {int(rate * 100)} %", f"[{{at: 0, kind: loss, model: bursty, rate: {rate}, burst: 4}}]"
        if "iid" in parts:
            yield f"i.i.d. loss {int(rate * 100)} %", f"[{{at: 0, kind: loss, p: {rate}}}]"
    ids = ", ".join(str(i) for i in range(killed))
    if "kill" in parts:
        yield f"{killed} of {robots} agents killed at 20k", f"[{{at: 20000, kind: kill, robots: [{ids}]}}]"


def run(bin_dir, out, robots, steps, seed, faults):
    cmd = [os.path.join(bin_dir, "swarm"), "run", "--robots", str(robots), "--steps", str(steps), "--seed", str(seed),
           "--set", "beta=2", "--set", f"faults={faults}", "--out", out, "--quiet"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    s = json.load(open(os.path.join(out, "summary.json")))
    rows = list(csv.DictReader(open(os.path.join(out, "metrics.csv"))))
    connected = sum(int(r["connected"]) for r in rows) / len(rows)
    return {
        "coherent": bool(s.get("coherent")),
        "connected_share": connected,
        "edge": s["means"]["edge_connectivity"],
        "vertex": s["means"]["vertex_connectivity"],
        "largest": s["means"]["largest"],
        "alive_end": int(rows[-1]["alive"]),
        "wall": s["wall_s"],
    }


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default="build")
    ap.add_argument("--seeds", type=int, default=6)
    ap.add_argument("--robots", type=int, default=20)
    ap.add_argument("--steps", type=int, default=100000)
    ap.add_argument("--parts", default="none,bursty,kill", help="comma list of none, bursty, iid, kill")
    a = ap.parse_args()
    bin_dir = os.path.join(a.build, "bin")
    tmp = tempfile.mkdtemp(prefix="swarm-faults-")
    print(f"beta = 2, {a.robots} robots, {a.steps} steps, seeds 1-{a.seeds}, lockstep; run folders in {tmp}")
    print("| condition | coherent runs | samples connected (mean) | edge connectivity (mean of run means) "
          "| vertex connectivity | largest component | alive at end |")
    print("|---|---|---|---|---|---|---|")
    for name, faults in conditions(a.robots, a.parts.split(",")):
        res = [run(bin_dir, os.path.join(tmp, f"{name.replace(' ', '_')}-{seed}"), a.robots, a.steps, seed, faults)
               for seed in range(1, a.seeds + 1)]
        m = lambda k: statistics.mean(r[k] for r in res)
        per_run = ", ".join("%.2f" % r["edge"] for r in res)
        print(f"| {name} | {sum(r['coherent'] for r in res)}/{len(res)} | {m('connected_share'):.3f} | "
              f"{m('edge'):.2f} (per run: {per_run}) | {m('vertex'):.2f} | "
              f"{m('largest'):.1f} | {m('alive_end'):.1f} |", flush=True)


if __name__ == "__main__":
    sys.exit(main())
