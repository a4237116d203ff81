"""swarm_data: swarm run folders as pandas DataFrames.

    import sys; sys.path.insert(0, "deploy/python")
    import swarm_data

    run = swarm_data.load("runs/beta5")
    run.metrics            # DataFrame: one row per sample (metrics.csv)
    run.poses              # DataFrame: one row per robot per sample (poses.csv)
    run.events             # DataFrame: step, kind, robot, detail (events.csv)
    run.scenario           # dict: the resolved scenario (scenario.yaml)
    run.summary            # dict: summary.json ({} while the run runs)

    table = swarm_data.collect(["runs/a", "runs/b"])   # or collect("runs/*")
    table.groupby("beta")["edge_connectivity"].mean()

    table = swarm_data.collect("runs/beta")            # a `swarm sweep` folder: its runs
    table[table.counted].groupby(["beta", "robots"])["edge_connectivity"].mean()

`collect` gives one DataFrame of every run's metrics rows with a `run_id`
column, unique over the table: the folder's name, "<cell>/<seed>" for a run
of a sweep, and a longer tail of the path where two folders share a name. The
scenario's keys follow, flattened into columns (`noise.message_loss`,
`beacon.enabled`, ...); lists (`group_betas`, `initial_poses`, `faults`, ...)
become their JSON text so the columns stay scalar. Given a sweep folder (one
with sweep.json and results.csv) it reads the sweep's completed runs, in
results.csv's order, with `cell`, `seed` and the varied keys right after
`run_id`. `counted` (metrics and poses) is True on the samples the run means
of summary.json count: those before the run was declared disconnected, so
`table[table.counted]`'s mean of a run is summary.json's mean.
`counted_odometry` (metrics) is the same without each run's first row, whose
odometry shares (forward, turn, reverse, stop) cover no robot-steps: the rows
of summary.json's means of the shares. Units: README "Units" (distances in units, time in steps, angles in
poses.csv in radians, turn_rate in the scenario in degrees per step).

Needs pandas and PyYAML (Debian: python3-pandas, python3-yaml; the system
python3 has them after deploy/install_deps.sh).
"""

from __future__ import annotations

import csv
import glob
import io
import json
import math
import os
from dataclasses import dataclass, field
from typing import Iterable

import pandas as pd
import yaml

import sys  # noqa: E402
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import swarm_measures  # noqa: E402  (beside this file)

__all__ = ["Run", "load", "collect", "flatten", "is_sweep", "run_id", "read_metrics", "read_poses", "read_events",
           "read_scenario", "read_summary"]


@dataclass
class Run:
    """One run folder, read."""

    run_dir: str
    metrics: pd.DataFrame
    poses: pd.DataFrame
    events: pd.DataFrame
    scenario: dict = field(default_factory=dict)
    summary: dict = field(default_factory=dict)

    @property
    def run_id(self) -> str:
        return run_id(self.run_dir)

    # A Run unpacks like a tuple: metrics, poses, events, scenario, summary = load(d)
    def __iter__(self):
        return iter((self.metrics, self.poses, self.events, self.scenario, self.summary))


def is_sweep(path: str) -> bool:
    """True for a `swarm sweep` folder (its plan sweep.json and its results.csv)."""
    return os.path.isfile(os.path.join(path, "sweep.json")) and os.path.isfile(os.path.join(path, "results.csv"))


def run_id(run_dir: str) -> str:
    """The name of a run folder: its last path component, or "<cell>/<seed>" for
    a run of a sweep (SWEEP/runs/<cell>/<seed>; "check/<cell>/<seed>" for a
    multi-process check run), whose seed folders alone repeat across cells."""
    p = os.path.abspath(run_dir)
    seed, cell, runs = os.path.basename(p), os.path.dirname(p), os.path.dirname(os.path.dirname(p))
    if os.path.basename(runs) == "runs":
        root = os.path.dirname(runs)
        if is_sweep(root):
            return f"{os.path.basename(cell)}/{seed}"
        if os.path.basename(root) == "check" and is_sweep(os.path.dirname(root)):
            return f"check/{os.path.basename(cell)}/{seed}"
    return seed


def _path(run_dir: str, name: str) -> str:
    p = os.path.join(run_dir, name)
    if not os.path.isfile(p):
        raise FileNotFoundError(f"{p}: not found (is {run_dir} a swarm run folder?)")
    return p


def _complete_lines(path: str) -> io.StringIO:
    """The file up to its last newline: a running run's row being written is left out."""
    with open(path, newline="") as f:
        text = f.read()
    return io.StringIO(text[: text.rfind("\n") + 1])


def read_metrics(run_dir: str) -> pd.DataFrame:
    """metrics.csv: empty fields (a measure that does not exist) are NaN."""
    df = pd.read_csv(_complete_lines(_path(run_dir, "metrics.csv")))
    for c in df.columns:  # the integer measures of the monitor's table
        if swarm_measures.is_integer(c) and df[c].notna().all():
            df[c] = df[c].astype("int64")
    return df


def read_poses(run_dir: str) -> pd.DataFrame:
    """poses.csv: x, y in units, theta in radians (README "Units")."""
    return pd.read_csv(_complete_lines(_path(run_dir, "poses.csv")))


def read_events(run_dir: str) -> pd.DataFrame:
    """events.csv: `detail` stays text (empty string when there is none)."""
    return pd.read_csv(_complete_lines(_path(run_dir, "events.csv")), dtype={"kind": str, "detail": str},
                       keep_default_na=False)


def read_scenario(run_dir: str) -> dict:
    with open(_path(run_dir, "scenario.yaml")) as f:
        return yaml.safe_load(f) or {}


def read_summary(run_dir: str) -> dict:
    """summary.json, or {} when the run has not written it yet."""
    p = os.path.join(run_dir, "summary.json")
    if not os.path.isfile(p):
        return {}
    with open(p) as f:
        return json.load(f)


def load(run_dir: str) -> Run:
    """Reads one run folder: metrics, poses and events as DataFrames, scenario and summary as dicts."""
    return Run(run_dir=run_dir, metrics=read_metrics(run_dir), poses=read_poses(run_dir),
               events=read_events(run_dir), scenario=read_scenario(run_dir), summary=read_summary(run_dir))


def flatten(d: dict, prefix: str = "") -> dict:
    """Nested maps as dotted keys; lists as their JSON text (scalar columns)."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, dict):
            out.update(flatten(v, key))
        elif isinstance(v, (list, tuple)):
            out[key] = json.dumps(v)
        else:
            out[key] = v
    return out


@dataclass
class _Source:
    """One run folder to collect, with what its sweep says about it."""

    run_dir: str
    sweep: dict = field(default_factory=dict)  # results.csv's cell, seed and varied keys (text)


def _sweep_runs(sweep_dir: str) -> list[_Source]:
    """The completed runs of a sweep folder, in results.csv's order."""
    with open(os.path.join(sweep_dir, "results.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
        header = rows[0].keys() if rows else []
    header = list(header)
    # results.csv: cell, the varied keys, seed, status, ... (deploy/sweep/sweep.hpp).
    varied = header[1:header.index("seed")] if "seed" in header else []
    out = []
    for r in rows:
        if r.get("status") != "completed":
            continue
        d = r["run_dir"] if os.path.isabs(r["run_dir"]) else os.path.join(sweep_dir, r["run_dir"])
        out.append(_Source(d, {"cell": r["cell"], "seed": r["seed"], **{k: r[k] for k in varied}}))
    return out


def _expand(dirs: Iterable[str] | str) -> list[_Source]:
    if isinstance(dirs, str):
        dirs = [dirs]
    out, seen = [], set()
    for d in dirs:
        matches = sorted(glob.glob(d)) if any(c in d for c in "*?[") else [d]
        for m in matches:
            if not os.path.isdir(m):
                continue
            for src in (_sweep_runs(m) if is_sweep(m) else [_Source(m)]):
                key = os.path.realpath(src.run_dir)
                if key not in seen:  # a folder named twice is read once
                    seen.add(key)
                    out.append(src)
    return out


def _unique_ids(run_dirs: list[str]) -> list[str]:
    """run_id of each folder; where two are equal, longer tails of their paths until none is."""
    ids = [run_id(d) for d in run_dirs]
    parts = [os.path.abspath(d).split(os.sep) for d in run_dirs]
    depth = [max(1, i.count("/") + 1) for i in ids]
    while True:
        count = {}
        for i in ids:
            count[i] = count.get(i, 0) + 1
        clash = [k for k, i in enumerate(ids) if count[i] > 1 and depth[k] < len(parts[k]) - 1]
        if not clash:
            return ids
        for k in clash:
            depth[k] += 1
            ids[k] = "/".join(parts[k][-depth[k]:])


def _typed(text: str):
    """A results.csv field as the YAML value it was given as (`2` -> 2, `true` -> True)."""
    try:
        v = yaml.safe_load(text)
    except yaml.YAMLError:
        return text
    return json.dumps(v) if isinstance(v, (list, dict)) else v


def _declared_at(run_dir: str) -> float:
    """The step from which samples no longer count (the run declared disconnected there;
    metrics rows from it on are not coherent): summary.json's disconnected_at, else
    the first such row's step (a run still running), or infinity."""
    try:
        at = read_summary(run_dir).get("disconnected_at")
    except (OSError, ValueError):
        at = None
    if isinstance(at, (int, float)):
        return float(at)
    m = read_metrics(run_dir)
    off = m.loc[m["coherent"] != 1, "step"]
    return float(off.min()) if len(off) else math.inf


def collect(dirs: Iterable[str] | str, table: str = "metrics", summary: bool = False) -> pd.DataFrame:
    """One DataFrame over many runs.

    Every row of each run's `table` ("metrics", "poses" or "events"), with
    `run_id` first (unique over the table) and then the run's scenario keys
    flattened into columns (`beta`, `noise.message_loss`, ...). A scenario
    key that clashes with a column of the table (`robots` in metrics.csv) is
    named `scenario.<key>`. `summary=True` adds summary.json's scalar keys as
    `summary.<key>`. Shell patterns are expanded (`collect("runs/sweep/*")`);
    a sweep folder stands for its completed runs, which get `cell`, `seed` and
    the varied keys right after `run_id`; folders are read in the order given.
    metrics and poses get `counted`: True on the samples the run means count;
    metrics also `counted_odometry`, the rows of the odometry shares' means.
    """
    readers = {"metrics": read_metrics, "poses": read_poses, "events": read_events}
    if table not in readers:
        raise ValueError(f"table: value '{table}': expected metrics, poses or events")
    sources = _expand(dirs)
    frames = []
    for src, rid in zip(sources, _unique_ids([s.run_dir for s in sources])):
        d = src.run_dir
        df = readers[table](d)
        if table == "metrics":
            df["counted"] = df["coherent"] == 1
            # The odometry shares are per robot-step since the previous row: the first row has none.
            df["counted_odometry"] = df["counted"] & (df["step"] != df["step"].min())
        elif table == "poses":
            # Poses come every pose_interval steps, rows every sample_interval: count by step.
            df["counted"] = df["step"] < _declared_at(d)
        keys = flatten(read_scenario(d))
        if summary:
            keys.update({f"summary.{k}": v for k, v in flatten(read_summary(d)).items()})
        cols = {("scenario." + k if k in df.columns else k): v for k, v in keys.items()}
        front = {}
        for k, text in src.sweep.items():
            name = "scenario." + k if k in df.columns and k not in ("cell", "seed") else k
            front[name] = cols.pop(name) if name in cols else text if k == "cell" else _typed(text)
        extra = pd.DataFrame({k: [v] * len(df) for k, v in cols.items()}, index=df.index)
        first = pd.DataFrame({k: [v] * len(df) for k, v in front.items()}, index=df.index)
        df = pd.concat([first, df, extra], axis=1)
        df.insert(0, "run_id", rid)
        frames.append(df)
    if not frames:
        raise FileNotFoundError(f"no run folder in {list(dirs) if not isinstance(dirs, str) else dirs}")
    return pd.concat(frames, ignore_index=True, sort=False)
