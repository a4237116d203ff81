#!/usr/bin/python3
"""swarm_report.py: pictures of one run, or of several runs of one experiment.

    swarm_report.py RUN_DIR [RUN_DIR...] [--out DIR] [--steps S1,S2,...]

Writes into DIR (default: RUN_DIR/report for one run folder, ./report for
several):
  - one PNG per family of measures of metrics.csv over time (every column is
    in one of them); with several run folders, each run as a faint line and
    the mean across runs with a band of one standard deviation;
  - one SVG snapshot of the swarm per run folder and chosen step, drawn as the
    thesis draws its swarms: a circle per robot with its id and heading, a
    line per pair within the radio range, red robots in red, groups in
    colours, insiders and outsiders marked, the beacon and the obstacles of
    scenario.yaml;
  - index.html, which shows them together with each run's summary.

--steps picks the snapshot steps (the nearest recorded sample is drawn);
by default the first, middle and last samples. --movie also writes
movie.mp4 (ffmpeg; movie.gif without it): every sample of poses.csv drawn
as swarm view draws it (swarm_movie.py).

Several run folders are averaged only when their scenarios differ in the seed
alone; otherwise one line names the first key that differs and the exit code
is 2. Flags and shares stay within [0, 1] (a flag across runs is drawn as the
share of runs, without a band), counts and distances at or above 0. A measure
that does not apply is left out (without a beacon: no taxis figure, no beacon
distance in the means, no "red" legend). Every figure is subtitled with the
scenario (algorithm, robots, beta, noise, seeds, number of runs), and a PDF is
written beside each PNG. Needs Debian's
python3-matplotlib and python3-yaml. Exit codes: 0 done, 2 bad input.
"""

import argparse
import csv
import html
import json
import math
import os
import re
import sys

# figure_style.py and swarm_measures.py: beside this file in the build's binary folder; in the source
# tree, figure_style.py beside it and swarm_measures.py in ../python.
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [_HERE, os.path.join(_HERE, "..", "python")]
import figure_style  # noqa: E402
import swarm_measures  # noqa: E402
from report_cli import OneLineParser, version_line  # noqa: E402

try:
    import yaml
except ImportError:  # pragma: no cover - reported as an error in main()
    yaml = None

# --------------------------------------------------------------------------
# Reading a run folder


class BadInput(Exception):
    """A problem with the user's input: one line, exit code 2."""


def _number(text):
    """A metrics.csv field as a float; an empty field is NaN."""
    if text == "":
        return math.nan
    try:
        return float(text)
    except ValueError:
        return math.nan


class Run:
    """One run folder: its scenario, its metrics by column, its summary."""

    def __init__(self, path):
        self.path = os.path.abspath(path)
        self.name = os.path.basename(self.path.rstrip("/")) or self.path
        metrics = os.path.join(self.path, "metrics.csv")
        if not os.path.isfile(metrics):
            raise BadInput(f"{path}: not a run folder (no metrics.csv)")
        with open(metrics, newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            raise BadInput(f"{metrics}: empty")
        # Records from before the rename call area_packed area_lower.
        self.columns = ["area_packed" if c == "area_lower" else c for c in rows[0]]
        self.data = {c: [] for c in self.columns}
        for row in rows[1:]:
            if len(row) != len(self.columns):
                continue  # a row being written right now
            for c, v in zip(self.columns, row):
                self.data[c].append(_number(v))
        self.steps = [int(s) for s in self.data.get("step", [])]
        self.scenario = {}
        scenario = os.path.join(self.path, "scenario.yaml")
        if os.path.isfile(scenario):
            with open(scenario) as f:
                self.scenario = yaml.safe_load(f) or {}
        self.summary = {}
        summary = os.path.join(self.path, "summary.json")
        if os.path.isfile(summary):
            try:
                with open(summary) as f:
                    self.summary = json.load(f)
            except ValueError:
                self.summary = {}
        self.faults = fault_intervals(os.path.join(self.path, "events.csv"),
                                      max(self.steps[-1] if self.steps else 0, int(self.scenario.get("steps", 0) or 0)))

    def key(self, dotted):
        """A scenario key's value: a run's scenario.yaml is the resolved scenario and lists every key."""
        value = self.scenario
        for part in dotted.split("."):
            if not isinstance(value, dict) or part not in value:
                raise BadInput(f"{self.path}/scenario.yaml: no key {dotted} (a run's scenario.yaml lists every key)")
            value = value[part]
        return value

    def poses_at(self, wanted):
        """{step: [pose dict, ...]} for the steps in `wanted` (one pass over poses.csv)."""
        out = {s: [] for s in wanted}
        path = os.path.join(self.path, "poses.csv")
        if not os.path.isfile(path):
            return out
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader, [])
            index = {c: i for i, c in enumerate(header)}
            for row in reader:
                if len(row) != len(header):
                    continue
                step = int(row[index["step"]])
                if step not in out:
                    continue
                pose = {c: row[i] for c, i in index.items()}
                out[step].append(pose)
        return out


# Fault kinds that act at once (no interval of their own).
_INSTANT_FAULTS = {"heal", "clear", "thaw", "restart"}


def fault_intervals(events_csv, end):
    """[(from, to, kind, id)] of the faults in force, from events.csv's fault_started
    and fault_ended rows (detail "id=<id> {...kind: <kind>...}"); one not ended lasts to `end`."""
    out, open_ = [], {}
    if not os.path.isfile(events_csv):
        return out
    with open(events_csv, newline="") as f:
        for row in csv.DictReader(f):
            kind = row.get("kind")
            if kind not in ("fault_started", "fault_ended"):
                continue
            m = re.match(r"id=(\S+)\s*(.*)$", row.get("detail") or "")
            if not m:
                continue
            try:
                step = int(row["step"])
            except (KeyError, ValueError):
                continue
            if kind == "fault_started":
                k = re.search(r"kind:\s*([a-z_]+)", m.group(2))
                entry = [step, None, k.group(1) if k else "fault", m.group(1)]
                open_[m.group(1)] = entry
                out.append(entry)
            elif m.group(1) in open_:
                open_.pop(m.group(1))[1] = step
    return [(a, end if b is None else b, k, i) for a, b, k, i in out if k not in _INSTANT_FAULTS]


def shade_faults(ax, runs):
    """Shades every step a fault was in force in any of the runs (one legend entry)."""
    spans = sorted({(a, b, k) for r in runs for a, b, k, _ in r.faults})
    for n, (a, b, k) in enumerate(spans):
        ax.axvspan(a, max(b, a + 1), color="#ff8c00", alpha=0.13, linewidth=0,
                   label="fault in force" if n == 0 else None)


# --------------------------------------------------------------------------
# What the runs are: one scenario, several seeds

# Keys that do not change what a run does: the seed, and how swarm view is fed.
_NOT_SCENARIO = {"seed", "view"}


def check_same_scenario(runs):
    """Raises BadInput unless the runs' scenarios differ in the seed alone."""
    first = runs[0]
    for r in runs[1:]:
        keys = sorted((set(first.scenario) | set(r.scenario)) - _NOT_SCENARIO)
        for k in keys:
            a, b = first.scenario.get(k), r.scenario.get(k)
            if a != b:
                raise BadInput(f"{r.path}/scenario.yaml: {k} is {json.dumps(b)}, {json.dumps(a)} in {first.path}: "
                               "runs are averaged only when their scenarios differ in the seed alone")


def beacon_on(runs):
    return any(bool((r.scenario.get("beacon") or {}).get("enabled", False)) for r in runs)


def _seed_text(seeds):
    seeds = sorted(set(seeds))
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"seeds {seeds[0]}-{seeds[-1]}"
    return ("seed " if len(seeds) == 1 else "seeds ") + ", ".join(str(x) for x in seeds)


def robot_program(run):
    """The program the robots ran: summary.json's robot_program, else agent_command's first word's file name."""
    if run.summary.get("robot_program"):
        return str(run.summary["robot_program"])
    command = run.scenario.get("agent_command") or ["robot_agent"]
    first = command[0] if isinstance(command, list) else str(command).split()[0]
    return os.path.basename(str(first))


def driver(run):
    """What drove the robots, in words: the built-in algorithm, or "program NAME" (the user's own)."""
    program = robot_program(run)
    return str(run.scenario.get("algorithm", "?")) if program == "robot_agent" else f"program {program}"


def subtitle(runs):
    """One line naming the scenario of the runs: algorithm (or the robot program), robots, beta, noise, seeds, n."""
    s = runs[0].scenario
    algorithm = str(s.get("algorithm", "?"))
    if robot_program(runs[0]) != "robot_agent":
        algorithm = driver(runs[0])
        beta = f"agent_command {json.dumps(s.get('agent_command'))}"
    elif algorithm == "concentric":
        beta = f"group betas {s.get('group_betas')}"
    elif algorithm == "radial":
        beta = f"radial {s.get('radial_preset')} {s.get('radial_betas')}"
    elif algorithm == "alpha":
        beta = f"alpha = {s.get('alpha')}"
    else:
        beta = f"beta = {s.get('beta')}"
    noise = s.get("noise") or {}
    if isinstance(noise, dict):
        loss = noise.get("message_loss", noise.get("level", "?"))
        noise_text = f"message loss {loss:g}" if isinstance(loss, (int, float)) else f"noise {loss}"
    else:
        noise_text = f"noise {noise}"
    seeds = _seed_text([r.scenario.get("seed", "?") for r in runs if isinstance(r.scenario.get("seed"), int)])
    return f"{algorithm}, {s.get('robots', '?')} robots, {beta}, {noise_text}, {seeds}, n = {len(runs)}"


# --------------------------------------------------------------------------
# Plots of the measures over time

# One size and resolution for every figure the project draws (figure_style.py).
FIGURE_SIZE = figure_style.SIZE
FIGURE_DPI = figure_style.DPI

# Families of measures, one figure each: (file name, title, y label, columns).
# Columns absent from a run are skipped; a column in no family gets its own.
FAMILIES = [
    ("connectivity", "Connectivity of the communication graph", "links (edge) / robots (vertex)",
     ["edge_connectivity", "vertex_connectivity"]),
    ("robots", "Robots: all, alive, in the largest component", "robots", ["robots", "alive", "largest"]),
    ("components", "Components of the communication graph", "components", ["components"]),
    ("coherence", "Coherence", "share of samples (0 no, 1 yes)", ["connected", "coherent"]),
    ("delivered", "What the radio delivered in the last round, beside the range graph", "components / links",
     ["components", "delivered_components", "edge_connectivity", "delivered_edge_connectivity"]),
    ("area", "Area covered and its estimators", "units²", ["area", "area_upper", "area_packed"]),
    ("area_per_robot", "Area per robot", "units²", ["area_per_robot"]),
    ("centroid", "Centroid", "units", ["centroid_x", "centroid_y"]),
    ("taxis", "Taxis toward the beacon", "units", ["progress", "beacon_distance"]),
    ("axial_ratio", "Axial ratio (> 1: elongated north-south)", "ratio", ["axial_ratio"]),
    ("odometry", "Odometry shares", "share of robot-steps", ["forward", "turn", "reverse", "stop"]),
    ("group_distance", "Distance of each group to the swarm's centroid", "units",
     ["swarm_distance"] + [f"group{g}_distance" for g in range(10)]),
    ("mindist", "Mean minimum distance between groups (dashed: start baseline)", "units",
     [f"mindist_{g}_{h}" for g in range(10) for h in range(10) if g != h]),
    ("localisation_share", "Insiders and outsiders", "share of alive robots", ["insider_share", "outsider_share"]),
    ("localisation_distance", "Distance to the swarm's centroid", "units",
     ["swarm_distance", "insider_distance", "outsider_distance"]),
]

# Columns drawn in a family only beside the family's own measures.
REFERENCES = {"swarm_distance"}

# The measures' types, units and words: the monitor's table (deploy/python/swarm_measures.py).
def _is_flag(column):
    return swarm_measures.unit(column) == "flag"


def _is_bounded(column):
    """Flags (0 or 1 per sample) and shares: within [0, 1]."""
    return swarm_measures.unit(column) in ("flag", "share")


def _is_count(column):
    """Whole-number measures: robots, components, links."""
    return swarm_measures.is_integer(column) and not _is_flag(column)


# Measures about the beacon: left out when no run has one.
BEACON = {"progress", "beacon_distance"}


def label_of(column):
    """A measure's name in words, with its unit."""
    return swarm_measures.label(column, with_unit=True)


def _clip(values, column):
    """Band edges kept within the measure's range."""
    if _is_bounded(column):
        return [min(1.0, max(0.0, v)) if math.isfinite(v) else v for v in values]
    if swarm_measures.can_be_negative(column):
        return values
    return [max(0.0, v) if math.isfinite(v) else v for v in values]


def _companion_of(column):
    """Columns that are drawn inside another column's curve (a band or a baseline)."""
    if column.endswith("_sd"):
        return column[: -len("_sd")]
    if column.endswith("_baseline"):
        return column[: -len("_baseline")]
    return None


def _mean_sd(series):
    """Mean and population standard deviation of the finite values, per index."""
    n = max(len(s) for s in series)
    mean, sd = [], []
    for i in range(n):
        xs = [s[i] for s in series if i < len(s) and math.isfinite(s[i])]
        if not xs:
            mean.append(math.nan)
            sd.append(math.nan)
            continue
        m = sum(xs) / len(xs)
        mean.append(m)
        sd.append(math.sqrt(sum((x - m) ** 2 for x in xs) / len(xs)))
    return mean, sd


def _aligned(runs, column):
    """Steps (union over runs) and, per run, the column's values on those steps (NaN where absent)."""
    steps = sorted({s for r in runs for s in r.steps})
    series = []
    for r in runs:
        by_step = dict(zip(r.steps, r.data.get(column, [])))
        series.append([by_step.get(s, math.nan) for s in steps])
    return steps, series


def plot_measures(runs, out_dir, plt):
    """Writes one PNG per family of measures; returns [(file, title)]."""
    present = [c for c in runs[0].columns if c != "step"]
    for r in runs[1:]:
        present += [c for c in r.columns if c != "step" and c not in present]
    if not beacon_on(runs):
        present = [c for c in present if c not in BEACON]
    sub = subtitle(runs)
    families = []
    for f, t, y, cols in FAMILIES:
        have = [c for c in cols if c in present]
        # The whole swarm's distance is the reference of the group and the
        # localisation figures, not a reason to draw them.
        if f == "delivered" and "delivered_components" not in have:
            continue  # a record from before the delivered graph
        if any(c not in REFERENCES for c in have):
            families.append((f, t, y, have))
    covered = {c for _, _, _, cols in families for c in cols}
    for c in present:
        if c not in covered and (_companion_of(c) not in present):
            families.append((c, c, c, [c]))
    written = []
    several = len(runs) > 1
    for fname, title, ylabel, cols in families:
        if not cols:
            continue
        fig, ax = plt.subplots(figsize=FIGURE_SIZE, dpi=FIGURE_DPI)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        bounded = all(_is_bounded(c) for c in cols)
        for k, c in enumerate(cols):
            colour = colours[k % len(colours)]
            steps, series = _aligned(runs, c)
            mean, sd = _mean_sd(series)
            label = label_of(c)
            style = {}
            if fname == "robots" and c == "robots":
                # All robots, usually equal to the alive ones: a wide pale line under them.
                style = {"linewidth": 4.0, "alpha": 0.35}
            if fname == "connectivity":
                # Edge and vertex connectivity often coincide: a wide pale line
                # under a narrow dashed one shows both.
                if c == "edge_connectivity":
                    style = {"linewidth": 3.2, "alpha": 0.55}
                else:
                    e_steps, e_series = _aligned(runs, "edge_connectivity")
                    e_mean, _ = _mean_sd(e_series)
                    same = sum(1 for a, b in zip(mean, e_mean) if math.isfinite(a) and a == b)
                    n = sum(1 for a in mean if math.isfinite(a))
                    style = {"linewidth": 1.3, "linestyle": "--"}
                    if n:
                        label += f", dashed: equal to edge at {same} of {n} samples"
            if several:
                for s_ in series:
                    ax.plot(steps, s_, color=colour, alpha=0.25, linewidth=0.8)
                if _is_flag(c):
                    # A flag across runs: the share of runs where it holds, no band.
                    ax.plot(steps, mean, color=colour, linewidth=1.8, label=f"{label} (share of {len(runs)} runs)")
                    continue
                lo = _clip([m - d for m, d in zip(mean, sd)], c)
                hi = _clip([m + d for m, d in zip(mean, sd)], c)
                ax.fill_between(steps, lo, hi, color=colour, alpha=0.15, linewidth=0)
                ax.plot(steps, mean, color=colour, **({"linewidth": 1.8} | style),
                        label=f"{label} (mean of {len(runs)} runs, band: one sd)")
            else:
                sd_col = c + "_sd"
                ax.plot(steps, mean, color=colour, **({"linewidth": 1.4} | style),
                        label=label + (" (band: one sd over the robots)" if sd_col in present else ""))
                if sd_col in present:
                    _, sds = _aligned(runs, sd_col)
                    lo = _clip([m - d for m, d in zip(mean, sds[0])], c)
                    hi = _clip([m + d for m, d in zip(mean, sds[0])], c)
                    ax.fill_between(steps, lo, hi, color=colour, alpha=0.15, linewidth=0)
            base_col = c + "_baseline"
            if base_col in present:
                steps_b, base = _aligned(runs, base_col)
                base_mean, _ = _mean_sd(base)
                ax.plot(steps_b, base_mean, color=colour, linewidth=1.0, linestyle="--")
        shade_faults(ax, runs)
        if bounded:
            ax.set_ylim(-0.03, 1.03)
        elif all(_is_count(c) for c in cols):
            # Counts: whole-number ticks, from 0 to just above the largest value drawn.
            from matplotlib.ticker import MaxNLocator
            top = max((v for c in cols for r in runs for v in r.data.get(c, []) if math.isfinite(v)), default=1.0)
            ax.set_ylim(0, max(1.0, top) * 1.08 + 0.2)
            ax.yaxis.set_major_locator(MaxNLocator(integer=True))
        fig.suptitle(title, fontsize=12)
        ax.set_title(sub, fontsize=8.5, color="#444")
        ax.set_xlabel("step")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
        fig.tight_layout()
        path = os.path.join(out_dir, fname + ".png")
        fig.savefig(path)
        fig.savefig(os.path.join(out_dir, fname + ".pdf"))  # vector, for papers
        plt.close(fig)
        written.append((os.path.basename(path), title))
    return written


# --------------------------------------------------------------------------
# Snapshots of the swarm (SVG, our own drawing)

GROUP_COLOURS = ["#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#17becf"]
RED = "#d62728"


def _obstacles(scenario):
    """Obstacles of a scenario as ('disc', x, y, r) and ('polygon', [(x, y), ...])."""
    obs = scenario.get("obstacles") or []  # a run's scenario.yaml has `thesis_gaps` resolved into its discs
    out = []
    for o in obs:
        if isinstance(o, dict) and "disc" in o:
            x, y, r = (float(v) for v in o["disc"])
            out.append(("disc", x, y, r))
        elif isinstance(o, dict) and "polygon" in o:
            out.append(("polygon", [(float(p[0]), float(p[1])) for p in o["polygon"]]))
    return out


def snapshot_svg(run, step, poses, row, sub=None):
    """The SVG text of the swarm of `run` at `step`; `row` is its metrics row (dict), `sub` the scenario line."""
    s = run.scenario
    comm = float(run.key("comm_range"))
    body = float(run.key("body_radius"))
    algorithm = str(s.get("algorithm", ""))
    uses_groups = algorithm in ("concentric", "radial")
    robots = []
    for p in poses:
        robots.append({
            "id": int(p["robot"]), "x": float(p["x"]), "y": float(p["y"]), "theta": float(p["theta"]),
            "red": p.get("red") == "1", "group": int(p.get("group", "0") or 0),
            "insider": p.get("insider") == "1", "outsider": p.get("outsider") == "1",
            "alive": p.get("alive", "1") == "1",
        })
    obstacles = _obstacles(s)
    beacon = s.get("beacon") or {}
    beacon_on = bool(beacon.get("enabled", False))
    bx, by = float(beacon.get("x", 0)), float(beacon.get("y", 1000))

    # The view: cropped to the swarm (the robots with half a radio range around
    # them, at least two ranges wide); obstacles are clipped to it, a beacon
    # outside it is an arrow at its edge.
    xs = [r["x"] for r in robots] or [0.0]
    ys = [r["y"] for r in robots] or [0.0]
    x0, x1 = min(xs) - comm / 2, max(xs) + comm / 2
    y0, y1 = min(ys) - comm / 2, max(ys) + comm / 2
    if x1 - x0 < 2 * comm:
        m = (x0 + x1) / 2
        x0, x1 = m - comm, m + comm
    if y1 - y0 < 2 * comm:
        m = (y0 + y1) / 2
        y0, y1 = m - comm, m + comm
    cx, cy = (x0 + x1) / 2, (y0 + y1) / 2
    beacon_inside = beacon_on and x0 <= bx <= x1 and y0 <= by <= y1
    width_u, height_u = x1 - x0, y1 - y0
    scale = 640.0 / max(width_u, height_u)
    top = 78.0
    W, H = max(width_u * scale + 40, 600.0), height_u * scale + top + 40
    r_draw = max(body * scale, 5.0)  # a body too small to see is drawn at 5 px
    font = max(7.0, min(11.0, r_draw * 1.3))

    def X(x):
        return 20 + (x - x0) * scale

    def Y(y):
        return top + (y1 - y) * scale  # north up

    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W:.0f}" height="{H:.0f}" '
           f'viewBox="0 0 {W:.1f} {H:.1f}" font-family="sans-serif">',
           f'<rect width="100%" height="100%" fill="white"/>',
           f'<clipPath id="view"><rect x="20" y="{top:.1f}" width="{width_u * scale:.1f}" '
           f'height="{height_u * scale:.1f}"/></clipPath>',
           f'<rect x="20" y="{top:.1f}" width="{width_u * scale:.1f}" height="{height_u * scale:.1f}" '
           f'fill="none" stroke="#ddd"/>']

    def fitted(text, size, y):
        # A line that fits the picture's width: the font shrinks (about 0.55 em per character).
        size = min(size, (W - 30) / max(1, 0.55 * len(text)))
        return f'<text x="20" y="{y}" font-size="{size:.1f}">{html.escape(text)}</text>'

    out.append(fitted(f"{run.name}: step {step}", 14, 20))
    line2 = sub or ""
    if row:
        line2 = (f"{int(row.get('alive', len(robots)))} alive, {int(row.get('components', 0))} component(s), "
                 f"edge connectivity {int(row.get('edge_connectivity', 0))}, "
                 f"vertex connectivity {int(row.get('vertex_connectivity', 0))}")
    out.append(fitted(line2, 11, 37))
    if sub and row:
        out.append(fitted(sub, 10, 52))
    any_red = any(r["red"] for r in robots)
    legend = [("robot", "#444")]
    if beacon_on or any_red:
        legend.append(("red (sees the beacon)" if beacon_on else "red", RED))
    if uses_groups:
        legend += [(f"group {g}", GROUP_COLOURS[g]) for g in range(3)]
    lx = 20
    for label, colour in legend:
        out.append(f'<circle cx="{lx + 5}" cy="66" r="5" fill="{colour}"/>'
                   f'<text x="{lx + 14}" y="70" font-size="11">{html.escape(label)}</text>')
        lx += 24 + 6.5 * len(label)
    if algorithm == "localisation":
        out.append(f'<text x="{lx}" y="70" font-size="11">thick ring: insider, dotted ring: outsider</text>')
    out.append('<g clip-path="url(#view)">')

    # Obstacles, then links, then robots on top.
    for o in obstacles:
        if o[0] == "disc":
            out.append(f'<circle class="obstacle" cx="{X(o[1]):.1f}" cy="{Y(o[2]):.1f}" r="{o[3] * scale:.1f}" '
                       f'fill="#bbb" stroke="#777"/>')
        else:
            pts = " ".join(f"{X(px):.1f},{Y(py):.1f}" for px, py in o[1])
            out.append(f'<polygon class="obstacle" points="{pts}" fill="#bbb" stroke="#777"/>')
    if beacon_on:
        if beacon_inside:
            out.append(f'<circle class="beacon" cx="{X(bx):.1f}" cy="{Y(by):.1f}" r="9" fill="#ffd700" '
                       f'stroke="#b8860b"/><text x="{X(bx) + 12:.1f}" y="{Y(by) + 4:.1f}" font-size="11">beacon</text>')
        else:
            # An arrow at the edge of the view, toward the beacon.
            dx, dy = bx - cx, by - cy
            d = math.hypot(dx, dy)
            ux, uy = dx / d, dy / d
            half_w, half_h = width_u / 2, height_u / 2
            t = min(half_w / abs(ux) if ux else math.inf, half_h / abs(uy) if uy else math.inf) * 0.92
            ex, ey = cx + ux * t, cy + uy * t
            sx, sy = cx + ux * (t - 0.12 * min(half_w, half_h)), cy + uy * (t - 0.12 * min(half_w, half_h))
            out.append(f'<g class="beacon"><line x1="{X(sx):.1f}" y1="{Y(sy):.1f}" x2="{X(ex):.1f}" y2="{Y(ey):.1f}" '
                       f'stroke="#b8860b" stroke-width="3"/><circle cx="{X(ex):.1f}" cy="{Y(ey):.1f}" r="6" '
                       f'fill="#ffd700" stroke="#b8860b"/><text x="{X(ex) - 150:.1f}" y="{Y(ey) + 18:.1f}" '
                       f'font-size="11">beacon ({bx:g}, {by:g}), {d:.0f} away</text></g>')
    out.append("</g>")
    alive = [r for r in robots if r["alive"]]
    for i, a in enumerate(alive):
        for b in alive[i + 1:]:
            if math.hypot(a["x"] - b["x"], a["y"] - b["y"]) <= comm:
                out.append(f'<line class="link" x1="{X(a["x"]):.1f}" y1="{Y(a["y"]):.1f}" x2="{X(b["x"]):.1f}" '
                           f'y2="{Y(b["y"]):.1f}" stroke="#999" stroke-width="0.8"/>')
    for r in robots:
        x, y = X(r["x"]), Y(r["y"])
        if not r["alive"]:
            fill, stroke = "none", "#aaa"
        elif r["red"]:
            fill, stroke = RED, "#7a1010"
        elif uses_groups:
            fill, stroke = GROUP_COLOURS[r["group"] % len(GROUP_COLOURS)], "#222"
        else:
            fill, stroke = "#444", "#111"
        width, dash = 1.0, ""
        if r["insider"]:
            width = 3.0
        elif r["outsider"]:
            width, dash = 2.0, ' stroke-dasharray="2,2"'
        if not r["alive"]:
            dash = ' stroke-dasharray="3,2"'
        hx, hy = x + 1.8 * r_draw * math.cos(r["theta"]), y - 1.8 * r_draw * math.sin(r["theta"])
        out.append(f'<g class="robot-group"><circle class="robot" cx="{x:.1f}" cy="{y:.1f}" r="{r_draw:.1f}" '
                   f'fill="{fill}" stroke="{stroke}" stroke-width="{width}"{dash}/>'
                   f'<line class="heading" x1="{x:.1f}" y1="{y:.1f}" x2="{hx:.1f}" y2="{hy:.1f}" stroke="{stroke}" '
                   f'stroke-width="1.5"/><text x="{x + r_draw + 1:.1f}" y="{y - r_draw:.1f}" '
                   f'font-size="{font:.1f}">{r["id"]}</text></g>')
    # A scale bar of one radio range.
    bar = comm * scale
    out.append(f'<line x1="20" y1="{H - 14:.1f}" x2="{20 + bar:.1f}" y2="{H - 14:.1f}" stroke="black" '
               f'stroke-width="2"/><text x="{24 + bar:.1f}" y="{H - 10:.1f}" font-size="11">'
               f'radio range R = {comm:g} units</text>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _nearest(steps, wanted):
    return min(steps, key=lambda s: (abs(s - wanted), s))


def write_snapshots(runs, out_dir, wanted_steps):
    """SVG files per run and step; returns {run index: [(file, step)]}."""
    written = {}
    for k, run in enumerate(runs):
        if not run.steps:
            written[k] = []
            continue
        if wanted_steps:
            steps = sorted({_nearest(run.steps, w) for w in wanted_steps})
        else:
            steps = sorted({run.steps[0], run.steps[len(run.steps) // 2], run.steps[-1]})
        poses = run.poses_at(steps)
        files = []
        for step in steps:
            i = run.steps.index(step)
            row = {c: run.data[c][i] for c in run.columns}
            name = f"snapshot-{k}-{step}.svg" if len(runs) > 1 else f"snapshot-{step}.svg"
            with open(os.path.join(out_dir, name), "w") as f:
                f.write(snapshot_svg(run, step, poses[step], row, subtitle([run])))
            files.append((name, step))
        written[k] = files
    return written


# --------------------------------------------------------------------------
# index.html

def write_index(runs, out_dir, plots, snapshots, movie=None):
    parts = ["<!DOCTYPE html>", "<html><head><meta charset='utf-8'><title>swarm report</title>",
             "<style>body{font-family:sans-serif;margin:1.5em} img{max-width:100%} "
             ".grid{display:flex;flex-wrap:wrap;gap:1em} .grid figure{margin:0;flex:1 1 560px} "
             "table{border-collapse:collapse} td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}"
             "</style></head><body>"]
    parts.append(f"<h1>swarm report: {len(runs)} run{'s' if len(runs) > 1 else ''}</h1>")
    parts.append(f"<p>{html.escape(subtitle(runs))}</p>")
    parts.append("<table><tr><th>#</th><th>run folder</th><th>robots driven by</th><th>robots</th><th>steps</th>"
                 "<th>seed</th><th>status</th><th>successful</th><th>samples</th></tr>")
    for k, r in enumerate(runs):
        s, j = r.scenario, r.summary
        parts.append("<tr>" + "".join(f"<td>{html.escape(str(v))}</td>" for v in [
            k, r.path, driver(r), s.get("robots", "?"), s.get("steps", "?"), s.get("seed", "?"),
            j.get("status", "?"), j.get("successful", "?"), len(r.steps)]) + "</tr>")
    parts.append("</table>")
    means = [r.summary.get("means", {}) for r in runs]
    keys = [k for k in (means[0] if means else {}) if k != "rows" and (beacon_on(runs) or k not in BEACON)]
    if keys:
        parts.append("<h2>Run means</h2><table><tr><th>measure</th>" +
                     "".join(f"<th>run {k}</th>" for k in range(len(runs))) + "</tr>")
        for key in keys:
            cells = []
            for m in means:
                v = m.get(key)
                cells.append(f"<td>{v:.4g}</td>" if isinstance(v, (int, float)) else "<td>-</td>")
            parts.append(f"<tr><th>{html.escape(key)}</th>{''.join(cells)}</tr>")
        parts.append("</table>")
    parts.append("<h2>Measures over time</h2>")
    if len(runs) > 1:
        parts.append("<p>Faint lines: each run; thick line and band: mean and one standard deviation across runs.</p>")
    parts.append("<div class='grid'>")
    for f, title in plots:
        pdf = f[: -len(".png")] + ".pdf"
        parts.append(f"<figure><img src='{html.escape(f)}' alt='{html.escape(title)}'>"
                     f"<figcaption><a href='{html.escape(pdf)}'>PDF</a></figcaption></figure>")
    parts.append("</div><h2>The swarm</h2>")
    for k, files in snapshots.items():
        if len(runs) > 1:
            parts.append(f"<h3>run {k}: {html.escape(runs[k].name)}</h3>")
        parts.append("<div class='grid'>")
        for f, step in files:
            parts.append(f"<figure><img src='{html.escape(f)}' alt='step {step}'><figcaption>step {step}"
                         "</figcaption></figure>")
        parts.append("</div>")
    if movie:
        parts.append(f"<h2>Movie</h2><p><a href='{html.escape(os.path.basename(movie))}'>"
                     f"{html.escape(os.path.basename(movie))}</a></p>")
    parts.append("</body></html>")
    path = os.path.join(out_dir, "index.html")
    with open(path, "w") as f:
        f.write("\n".join(parts) + "\n")
    return path


# --------------------------------------------------------------------------

def parse_args(argv=None):
    parser = OneLineParser(
        prog="swarm report",
        description="Pictures of swarm runs: measures over time, snapshots, index.html.",
        epilog="Exit codes: 0 done, 2 bad input (one line says what).")
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders (swarm run --out DIR)")
    parser.add_argument("--out", metavar="DIR", help="output folder (default: RUN_DIR/report, or ./report for several runs)")
    parser.add_argument("--steps", metavar="S1,S2,...",
                        help="snapshot steps, comma separated; the nearest recorded sample is drawn "
                             "(default: first, middle and last sample)")
    parser.add_argument("--movie", action="store_true",
                        help="also movie.mp4 (ffmpeg) or movie.gif of every sample of poses.csv, drawn as swarm view draws it")
    parser.add_argument("--version", action="version", version=version_line(),
                        help="print the version and the commit it was built from, and exit")
    return parser.parse_args(argv)


def main(argv=None):
    # A swarm sweep folder: its figures come from sweep_report.py, beside this file.
    args_in = sys.argv[1:] if argv is None else argv
    if args_in and os.path.isfile(os.path.join(args_in[0], "sweep.json")):
        import sweep_report
        return sweep_report.main(args_in)
    args = parse_args(argv)
    try:
        if yaml is None:
            raise BadInput("needs python3-yaml (apt-get install python3-yaml)")
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            raise BadInput("needs python3-matplotlib (apt-get install python3-matplotlib)")
        wanted = None
        if args.steps:
            try:
                wanted = [int(s) for s in args.steps.split(",") if s.strip()]
            except ValueError:
                raise BadInput(f"--steps: '{args.steps}': expected steps like 0,5000,10000")
        runs = [Run(p) for p in args.runs]
        check_same_scenario(runs)
        out_dir = args.out or (os.path.join(runs[0].path, "report") if len(runs) == 1 else "report")
        os.makedirs(out_dir, exist_ok=True)
        plots = plot_measures(runs, out_dir, plt)
        snapshots = write_snapshots(runs, out_dir, wanted)
        movie = None
        if args.movie:
            import swarm_movie
            movie = swarm_movie.write_movie(runs[0], out_dir, plt, subtitle([runs[0]]))
        index = write_index(runs, out_dir, plots, snapshots, movie)
    except BadInput as e:
        print(f"swarm_report: {e}", file=sys.stderr)
        return 2
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
