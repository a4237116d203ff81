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

`collect` gives one DataFrame of every run's metrics rows with a `run_id`
column (the folder's name) and the scenario's keys flattened into columns
(`noise.message_loss`, `beacon.enabled`, ...); lists (`group_betas`,
`initial_poses`, `faults`, ...) become their JSON text so the columns stay
scalar. Units: README "Units" (distances in units, time in steps, angles in
poses.csv in radians, turn_rate in the scenario in degrees per step).

Needs pandas and PyYAML (Debian: python3-pandas, python3-yaml; the system
python3 has them after deploy/install_deps.sh).
"""

from __future__ import annotations

import glob
import io
import json
import os
from dataclasses import dataclass, field
from typing import Iterable

import pandas as pd
import yaml

__all__ = ["Run", "load", "collect", "flatten", "read_metrics", "read_poses", "read_events",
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


def run_id(run_dir: str) -> str:
    """The name of a run folder (its last path component)."""
    return os.path.basename(os.path.normpath(run_dir))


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
    for c in ("step", "robots", "alive", "components", "largest", "connected", "coherent",
              "edge_connectivity", "vertex_connectivity"):
        if c in df.columns and df[c].notna().all():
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


def _expand(dirs: Iterable[str] | str) -> list[str]:
    if isinstance(dirs, str):
        dirs = [dirs]
    out = []
    for d in dirs:
        matches = sorted(glob.glob(d)) if any(c in d for c in "*?[") else [d]
        out.extend(m for m in matches if os.path.isdir(m))
    return out


def collect(dirs: Iterable[str] | str, table: str = "metrics", summary: bool = False) -> pd.DataFrame:
    """One DataFrame over many runs.

    Every row of each run's `table` ("metrics", "poses" or "events"), with
    `run_id` first and then the run's scenario keys flattened into columns
    (`beta`, `noise.message_loss`, ...). A scenario key that clashes with a
    column of the table (`robots` in metrics.csv) is named `scenario.<key>`.
    `summary=True` adds summary.json's scalar keys as `summary.<key>`.
    Shell patterns are expanded (`collect("runs/sweep/*")`); folders are read
    in the order given.
    """
    readers = {"metrics": read_metrics, "poses": read_poses, "events": read_events}
    if table not in readers:
        raise ValueError(f"table: value '{table}': expected metrics, poses or events")
    frames = []
    for d in _expand(dirs):
        df = readers[table](d)
        keys = flatten(read_scenario(d))
        if summary:
            keys.update({f"summary.{k}": v for k, v in flatten(read_summary(d)).items()})
        cols = {("scenario." + k if k in df.columns else k): v for k, v in keys.items()}
        extra = pd.DataFrame({k: [v] * len(df) for k, v in cols.items()}, index=df.index)
        df = pd.concat([df, extra], axis=1)
        df.insert(0, "run_id", run_id(d))
        frames.append(df)
    if not frames:
        raise FileNotFoundError(f"no run folder in {list(dirs) if not isinstance(dirs, str) else dirs}")
    return pd.concat(frames, ignore_index=True, sort=False)
