"""swarm_measures: the monitor's table of measures, read rather than repeated.

Every measure (every column of metrics.csv) is one row of the monitor's table
(monitor/core/measures.cpp); `monitor --measures-json` prints it and the build
writes it to measures.json beside the binaries. The reports (swarm_report.py,
sweep_report.py) and the pandas loader (swarm_data.py) take the measures'
types, units and words from here.

    import swarm_measures
    m = swarm_measures.of("group1_distance")   # the row, or None
    swarm_measures.label("mindist_0_2")        # "group 0 to the nearest of group 2"
    swarm_measures.integers()                  # the integer columns' patterns' rows

Where the table is found, first that answers: $SWARM_MEASURES (a file);
measures.json beside this file (the copy of the build's binary folder); the
output of `monitor --measures-json`, the monitor found beside this file, in
../../build/bin (a source tree built with the default preset), or on PATH.
"""

from __future__ import annotations

import functools
import json
import os
import re
import shutil
import subprocess

_HERE = os.path.dirname(os.path.abspath(__file__))


def _monitor():
    for candidate in (os.path.join(_HERE, "monitor"), os.path.join(_HERE, "..", "..", "build", "bin", "monitor"),
                      shutil.which("monitor")):
        if candidate and os.path.isfile(candidate) and os.access(candidate, os.X_OK):
            return candidate
    return None


@functools.lru_cache(maxsize=None)
def table() -> list:
    """Every measure, in metrics.csv's column order: dicts with name (with {g}, {h} for
    group numbers), pattern, integer, when, mean, unit, can_be_negative, label."""
    for path in (os.environ.get("SWARM_MEASURES"), os.path.join(_HERE, "measures.json")):
        if path and os.path.isfile(path):
            with open(path) as f:
                return json.load(f)["measures"]
    monitor = _monitor()
    if monitor is None:
        raise FileNotFoundError("the measures' table: no measures.json beside " + _HERE +
                                ", no monitor to ask (build the project, or set SWARM_MEASURES)")
    out = subprocess.run([monitor, "--measures-json"], check=True, capture_output=True, text=True).stdout
    return json.loads(out)["measures"]


def of(column: str):
    """The row of a column of metrics.csv, or None for a column the table does not know."""
    for m in table():
        if re.match(m["pattern"], column):
            return m
    return None


def _groups(column: str, m: dict) -> dict:
    """The group numbers {g}, {h} of a per-group or per-pair column."""
    names = re.findall(r"\{([gh])\}", m["name"])
    digits = re.match(m["pattern"].replace("[0-9]", "([0-9])"), column).groups()
    return dict(zip(names, digits))


def label(column: str, with_unit: bool = False) -> str:
    """A column in words (its group numbers filled in); with_unit adds the unit in
    brackets unless it is a share or a flag or the words already say it."""
    m = of(column)
    if m is None:
        return column.replace("_", " ")
    words = m["label"]
    for k, v in _groups(column, m).items():
        words = words.replace("{" + k + "}", v)
    unit = m["unit"]
    if with_unit and unit not in ("share", "flag", "step") and unit not in words:
        words += f" ({unit})"
    return words


def is_integer(column: str) -> bool:
    m = of(column)
    return bool(m and m["integer"])


def unit(column: str):
    m = of(column)
    return m["unit"] if m else None


def can_be_negative(column: str) -> bool:
    m = of(column)
    return bool(m and m["can_be_negative"])
