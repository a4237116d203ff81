#!/usr/bin/python3
"""swarm_data_test.py: deploy/python/swarm_data.py on real run folders made by the launcher.

    swarm_data_test.py --bin BUILD/bin --module deploy/python --tmp DIR

Exits 77 (ctest SKIP_RETURN_CODE) when pandas or PyYAML is missing, 0 when
every check passes, 1 otherwise.
"""

import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys

SKIP = 77
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}", file=sys.stderr)


def make_run(bin_dir, out, seed, *sets):
    cmd = [os.path.join(bin_dir, "swarm"), "run", "--robots", "6", "--steps", "3000", "--seed", str(seed),
           "--set", "sample_interval=500", "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=240)
    if r.returncode != 0:
        print(r.stdout, r.stderr, file=sys.stderr)
        sys.exit(1)


def csv_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", required=True)
    ap.add_argument("--module", required=True)
    ap.add_argument("--tmp", required=True)
    a = ap.parse_args()
    try:
        import pandas  # noqa: F401
        import yaml  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e}")
        return SKIP
    sys.path.insert(0, a.module)
    import swarm_data

    shutil.rmtree(a.tmp, ignore_errors=True)
    os.makedirs(a.tmp)
    runs = {}
    for beta, seed in ((1, 2), (5, 3)):
        d = os.path.join(a.tmp, f"beta{beta}")
        make_run(a.bin, d, seed, f"beta={beta}", "noise.message_loss=0.05",
                 "faults=[{at: 1000, duration: 500, kind: loss, p: 1.0}]")
        runs[beta] = d

    # load(): every table and both dicts, equal to the files.
    d = runs[1]
    run = swarm_data.load(d)
    metrics_rows = csv_rows(os.path.join(d, "metrics.csv"))
    poses_rows = csv_rows(os.path.join(d, "poses.csv"))
    events_rows = csv_rows(os.path.join(d, "events.csv"))
    check(len(run.metrics) == len(metrics_rows) == 7, f"metrics: 7 rows, got {len(run.metrics)}")
    check(list(run.metrics.columns) == list(metrics_rows[0].keys()), "metrics: the CSV's columns in order")
    check(str(run.metrics["step"].dtype) == "int64", "metrics.step is an integer column")
    check(run.metrics["step"].tolist() == [int(r["step"]) for r in metrics_rows], "metrics steps")
    check(all(math.isclose(x, float(r["area"]), rel_tol=1e-12) for x, r in zip(run.metrics["area"], metrics_rows)),
          "metrics area equals the CSV")
    check(len(run.poses) == len(poses_rows) == 6 * 31, f"poses: 186 rows (every 100 steps), got {len(run.poses)}")
    check("beta" in run.poses.columns and (run.poses["beta"] == 1).all(), "poses.beta is the beta in force")
    row = run.poses[(run.poses.step == 1500) & (run.poses.robot == 4)].iloc[0]
    src = next(r for r in poses_rows if r["step"] == "1500" and r["robot"] == "4")
    check(math.isclose(row.x, float(src["x"])) and math.isclose(row.theta, float(src["theta"])),
          "a sampled pose equals poses.csv")
    check(len(run.events) == len(events_rows), "events: every row")
    check(set(run.events["kind"]) >= {"run_started", "fault_started", "fault_ended", "run_completed"},
          f"events kinds: {sorted(set(run.events['kind']))}")
    check(run.events["detail"].map(type).eq(str).all(), "events.detail is text")
    check(isinstance(run.scenario, dict) and run.scenario["beta"] == 1 and run.scenario["noise"]["message_loss"] == 0.05,
          "scenario is the resolved scenario.yaml as a dict")
    with open(os.path.join(d, "summary.json")) as f:
        check(run.summary == json.load(f), "summary is summary.json as a dict")
    metrics, poses, events, scenario, summary = run
    check(metrics is run.metrics and summary is run.summary, "load() unpacks as a tuple")

    # collect(): one DataFrame over both runs, run_id and flattened scenario keys.
    table = swarm_data.collect([runs[1], runs[5]])
    check(len(table) == 14, f"collect: 14 rows, got {len(table)}")
    check(table.columns[0] == "run_id" and sorted(table["run_id"].unique()) == ["beta1", "beta5"], "collect: run_id")
    check(table.groupby("run_id")["beta"].first().to_dict() == {"beta1": 1, "beta5": 5}, "collect: beta column")
    check((table["noise.message_loss"] == 0.05).all(), "collect: nested keys flattened (noise.message_loss)")
    check("scenario.robots" in table.columns and (table["scenario.robots"] == 6).all(),
          "collect: a key clashing with a metrics column is scenario.<key>")
    check(isinstance(table["faults"].iloc[0], str) and json.loads(table["faults"].iloc[0])[0]["kind"] == "loss",
          "collect: lists as JSON text")
    means = table.groupby("beta")["edge_connectivity"].mean()
    check(len(means) == 2, "collect: a groupby over beta")
    globbed = swarm_data.collect(os.path.join(a.tmp, "beta*"), table="poses", summary=True)
    check(len(globbed) == 372 and "summary.seed" in globbed.columns, "collect: a pattern, poses, summary keys")
    check(sorted(globbed.groupby("run_id")["summary.seed"].first().tolist()) == [2, 3], "collect: summary.seed")
    try:
        swarm_data.load(os.path.join(a.tmp, "nope"))
        check(False, "load of a missing folder raises")
    except FileNotFoundError as e:
        check("metrics.csv" in str(e), f"the error names the file: {e}")

    if failures:
        print(f"{len(failures)} checks failed", file=sys.stderr)
        return 1
    print("swarm_data_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
