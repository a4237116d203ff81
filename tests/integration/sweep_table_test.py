#!/usr/bin/python3
"""sweep_table_test.py: swarm_data.collect over a real 3 x 3 `swarm sweep` (beta x seed).

    sweep_table_test.py --bin BUILD/bin --module deploy/python --tmp DIR

Checks that the table cannot mix cells: every run has its own run_id (cell
and seed), the sweep folder itself is accepted and gives the varied key as a
column, and `counted` marks the samples of the run means: filtered by it, a
run's means are summary.json's. One robot starts out of range of the others,
so every run is declared disconnected at step 1,000 and its later samples do
not count. Exits 77 without pandas or PyYAML, 0 when every check passes.
"""

import argparse
import json
import math
import os
import shutil
import subprocess
import sys

SKIP = 77
failures = []

SWEEP = """title: "the table test's 3 x 3 sweep"
set:
  robots: 6
  sample_interval: 250
  initial_poses: [[0, 0, 0], [12, 0, 0], [0, 12, 0], [12, 12, 0], [6, 6, 0], [300, 0, 0]]
vary: {beta: [1, 2, 5]}
seeds: 1-3
steps: 3000
"""


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}", file=sys.stderr)


def close(a, b):
    return math.isclose(a, b, rel_tol=2e-5, abs_tol=1e-9)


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
    sweep_file = os.path.join(a.tmp, "table.yaml")
    with open(sweep_file, "w") as f:
        f.write(SWEEP)
    out = os.path.join(a.tmp, "sweep")
    r = subprocess.run([os.path.join(a.bin, "swarm"), "sweep", sweep_file, "--out", out, "--jobs", "2"],
                       capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        print(r.stdout, r.stderr, file=sys.stderr)
        return 1

    # The sweep folder itself: 9 runs, each its own run_id, cell, seed and beta first.
    t = swarm_data.collect(out)
    ids = sorted(t["run_id"].unique())
    check(len(ids) == 9, f"9 run_ids over a 3 x 3 sweep, got {ids}")
    check(list(t.columns[:4]) == ["run_id", "cell", "seed", "beta"], f"first columns: {list(t.columns[:6])}")
    check((t.groupby("run_id")["beta"].nunique() == 1).all(), "one beta per run_id")
    check((t.groupby("run_id")["seed"].nunique() == 1).all(), "one seed per run_id")
    check(sorted(t["beta"].unique().tolist()) == [1, 2, 5], f"beta values {sorted(t['beta'].unique())}")
    check(str(t["beta"].dtype) == "int64", f"beta is an integer column, got {t['beta'].dtype}")
    check(t.groupby(["beta", "seed"]).ngroups == 9, "9 (beta, seed) cells")
    check(all(i == f"{c}/{s}" for i, c, s in t[["run_id", "cell", "seed"]].drop_duplicates().itertuples(index=False)),
          "run_id is <cell>/<seed>")

    # The runs by a pattern: the same run_ids (the seed folders alone repeat over cells).
    globbed = swarm_data.collect(os.path.join(out, "runs", "*", "*"))
    check(sorted(globbed["run_id"].unique()) == ids, f"a pattern gives the same run_ids: {sorted(globbed['run_id'].unique())}")
    check((globbed.groupby("run_id")["beta"].nunique() == 1).all(), "pattern: one beta per run_id")
    # Two folders of the same name outside a sweep: a longer tail of the path tells them apart.
    for cell in ("x", "y"):
        shutil.copytree(os.path.join(out, "runs", t["cell"].iloc[0], "1"), os.path.join(a.tmp, "copies", cell, "1"))
    twins = swarm_data.collect(os.path.join(a.tmp, "copies", "*", "1"))
    check(sorted(twins["run_id"].unique()) == ["x/1", "y/1"], f"twins' run_ids: {sorted(twins['run_id'].unique())}")

    # counted: the samples of the run means. Filtered by it, every mean is summary.json's.
    check(t["counted"].dtype == bool, "counted is a boolean column")
    differs = 0
    for rid, run in t.groupby("run_id"):
        with open(os.path.join(out, "runs", rid, "summary.json")) as f:
            s = json.load(f)
        check(s["disconnected_at"] is not None, f"{rid}: declared disconnected (the far robot)")
        kept = run[run["counted"]]
        check(len(kept) == s["means"]["rows"], f"{rid}: {len(kept)} counted rows, summary says {s['means']['rows']}")
        odometry = run[run["counted_odometry"]]
        check(len(odometry) == len(kept) - 1, f"{rid}: the odometry means leave out the first row")
        for name in ("edge_connectivity", "vertex_connectivity", "area", "area_per_robot", "area_upper", "area_packed",
                     "largest", "components", "axial_ratio", "forward", "turn", "reverse", "stop"):
            rows = odometry if name in ("forward", "turn", "reverse", "stop") else kept
            got, want = rows[name].mean(), s["means"][name]
            check(close(got, want), f"{rid}: counted mean of {name} {got} != summary.json's {want}")
            if not close(run[name].mean(), want):
                differs += 1
    check(differs > 0, "some unfiltered mean differs from summary.json's (the test would catch a missing filter)")
    poses = swarm_data.collect(out, table="poses")
    check(len(poses["run_id"].unique()) == 9 and "counted" in poses.columns, "poses: 9 run_ids and counted")
    counted_steps = set(t.loc[t["counted"] & (t["run_id"] == ids[0]), "step"])
    with open(os.path.join(out, "runs", ids[0], "summary.json")) as f:
        declared = json.load(f)["disconnected_at"]
    pose_steps = set(poses.loc[poses["run_id"] == ids[0], "step"])
    counted_poses = set(poses.loc[poses["counted"] & (poses["run_id"] == ids[0]), "step"])
    check(counted_poses == {s for s in pose_steps if s < declared} and counted_steps <= counted_poses,
          f"poses.counted marks the poses before the declared split at {declared}")

    if failures:
        print(f"{len(failures)} checks failed", file=sys.stderr)
        return 1
    print("sweep_table_test: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
