#!/usr/bin/python3
"""sweep_report.py: the figures of a `swarm sweep` folder, as the thesis draws them.

    swarm report SWEEP_DIR [--out DIR] [--x KEY] [--lines KEY]
    (swarm_report.py hands a folder holding sweep.json over to this module)

Reads SWEEP_DIR/sweep.json, cells.csv and results.csv and writes into DIR
(default SWEEP_DIR/report):
  - measure_<name>.png for each measure (the sweep file's `measures`, else
    edge and vertex connectivity, area and area per robot): the mean and one
    standard deviation over the successful runs of each cell (the thesis
    counts measures of successful runs only) against the first varied key
    (--x), one line per value of the second (--lines), n beside each point;
  - success.png: the share of successful runs against the same key, k/n
    beside each point;
  - odometry.png: the shares of time forward, turning, reversing and stopped
    (successful runs), one panel per value of the second key;
  - index.html with the figures and the cells and runs tables.
Each figure is titled with what it shows and subtitled with the scenario
values common to every run. With more than two varied keys, one set of
figures per combination of the others. Exit codes: 0 done, 2 bad input.
"""

import csv
import html
import json
import math
import os
import sys

# figure_style.py and swarm_measures.py: beside this file in the build's binary folder; in the source
# tree, figure_style.py beside it and swarm_measures.py in ../python.
_HERE = os.path.dirname(os.path.abspath(__file__))
sys.path[:0] = [_HERE, os.path.join(_HERE, "..", "python")]
import figure_style  # noqa: E402
import swarm_measures  # noqa: E402
from report_cli import OneLineParser, version_line  # noqa: E402

DEFAULT_MEASURES = ["edge_connectivity", "vertex_connectivity", "area", "area_per_robot"]
# Every figure the project draws: one size and resolution (figure_style.py).
FIGURE_SIZE = figure_style.SIZE
FIGURE_DPI = figure_style.DPI
# A measure's words come from the monitor's table (swarm_measures), a scenario key's from figure_style.
SUBTITLE_KEYS = ["algorithm", "robots", "beta", "alpha", "cadence", "noise.level", "noise.message_loss",
                 "noise.actuator", "noise.light", "noise.ir", "steps", "mode", "speed_ratio"]


class BadInput(Exception):
    """A problem with the user's input: one line, exit code 2."""


def label(key):
    """A measure or a scenario key in words."""
    if swarm_measures.of(key) is not None:
        return swarm_measures.label(key)
    return figure_style.key_words(key)


def odometry():
    """The odometry shares (averaged over the rows with robot-steps): (column, words)."""
    return [(m["name"], m["label"]) for m in swarm_measures.table() if m["mean"] == "odometry_rows"]


def _float(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return math.nan
    return v


def _read_csv(path):
    if not os.path.isfile(path):
        raise BadInput(f"{path}: no such file (is this a swarm sweep folder?)")
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def is_sweep(path):
    return os.path.isfile(os.path.join(path, "sweep.json"))


class SweepDir:
    def __init__(self, path):
        self.path = path
        try:
            with open(os.path.join(path, "sweep.json")) as f:
                self.plan = json.load(f)
        except (OSError, ValueError) as e:
            raise BadInput(f"{path}/sweep.json: unreadable ({e})")
        self.cells = _read_csv(os.path.join(path, "cells.csv"))
        self.results = _read_csv(os.path.join(path, "results.csv"))
        self.axes = self.plan.get("axes", [])
        self.title = self.plan.get("title") or os.path.basename(os.path.normpath(path))
        self.fixed = self.plan.get("fixed", {})
        self.seeds = self.plan.get("seeds", [])

    def measures(self):
        have = set(self.cells[0].keys()) if self.cells else set()
        wanted = self.plan.get("measures") or DEFAULT_MEASURES
        out = [m for m in wanted if f"{m}_mean" in have]
        return out

    def subtitle(self, varied):
        """The scenario values common to every run that matter for its algorithm."""
        f = self.fixed
        algo = f.get("algorithm", "")
        keys = ["algorithm", "robots"]
        keys += ["alpha"] if algo == "alpha" else [] if algo in ("basic", "concentric", "radial") else ["beta"]
        keys += ["cadence", "noise.level"]
        level = f.get("noise.level")
        for k in ("noise.message_loss", "noise.actuator", "noise.light"):
            if k in f and f[k] != level:
                keys.append(k)
        if _float(f.get("noise.ir", "0")) != 0:
            keys.append("noise.ir")
        if algo == "axis":
            keys.append("speed_ratio")
        keys += ["steps"]
        parts = []
        for k in keys:
            if k in f and k not in varied:
                v = f[k]
                if k.startswith("noise.") and _float(v) == _float(v):
                    v = f"{_float(v):g}"  # as the scenario writes it: a probability, not a percentage
                parts.append(f"{label(k)} {v}")
        if f.get("mode", "lockstep") != "lockstep":
            parts.append(f"mode {f['mode']}")
        parts.append(f"{len(self.seeds)} seeds per point")
        return ", ".join(parts)


def _sort_key(v):
    f = _float(v)
    return (0, f, "") if f == f else (1, 0.0, v)


def _positions(values):
    """x positions: the numbers themselves, or 0, 1, ... for other values."""
    if all(_float(v) == _float(v) for v in values):
        return {v: _float(v) for v in values}, False
    return {v: i for i, v in enumerate(values)}, True


def _groups(sweep, x_key, line_key):
    """{other-keys combination: {line value: [cell rows]}} and the other keys."""
    varied = [k for a in sweep.axes for k in a["keys"]]
    others = [k for a in sweep.axes for k in a["keys"][:1] if k not in (x_key, line_key)]
    # Keys zipped with x or lines go along with them; the rest pick figures.
    zipped = set()
    for a in sweep.axes:
        if x_key in a["keys"] or (line_key and line_key in a["keys"]):
            zipped.update(a["keys"])
    others = [k for k in others if k not in zipped]
    out = {}
    for row in sweep.cells:
        combo = tuple((k, row[k]) for k in others)
        line = row[line_key] if line_key else ""
        out.setdefault(combo, {}).setdefault(line, []).append(row)
    return out, varied


def _suffix(combo):
    if not combo:
        return ""
    s = "_".join(f"{k}-{v}" for k, v in combo)
    return "_" + "".join(ch if ch.isalnum() or ch in "._-" else "-" for ch in s)


def _wrap(text, width=95):
    """Long subtitles on two lines or more, cut at commas."""
    lines, cur = [], ""
    for part in text.split(", "):
        if cur and len(cur) + len(part) + 2 > width:
            lines.append(cur + ",")
            cur = part
        else:
            cur = f"{cur}, {part}" if cur else part
    return "\n".join(lines + [cur])


def _figure(plt, title, subtitle):
    subtitle = _wrap(subtitle)
    fig, ax = plt.subplots(figsize=FIGURE_SIZE, dpi=FIGURE_DPI)
    fig.suptitle(title, fontsize=11)
    ax.set_title(subtitle, fontsize=8, color="#444444")
    return fig, ax


def _annotate(ax, x, y, text, line=0, colour="#333333"):
    """A point's count beside it; each line's labels at their own height, so that
    lines through one x do not write over each other."""
    ax.annotate(text, (x, y), textcoords="offset points", xytext=(5, 4 - 10 * line), fontsize=7, color=colour,
                va="center")


def _one_count(values):
    """The count shared by every point, or None when they differ."""
    values = set(values)
    return values.pop() if len(values) == 1 else None


def _x_axis(ax, x_key, xs, categorical):
    ax.set_xlabel(label(x_key))
    # Ticks at the swept values only (no 1.5 between beta 1 and 2).
    ax.set_xticks(list(xs.values()))
    if categorical:
        ax.set_xticklabels(list(xs.keys()), rotation=20, fontsize=8)
    else:
        ax.set_xticklabels([f"{v:g}" for v in xs.values()], fontsize=8)
        lo, hi = min(xs.values()), max(xs.values())
        pad = (hi - lo) * 0.06 or 0.5
        ax.set_xlim(lo - pad, hi + pad * 2.5)  # room on the right for the counts
    ax.grid(True, alpha=0.3)


def draw(sweep, out_dir, plt, x_key=None, line_key=None):
    keys = [a["keys"][0] for a in sweep.axes]
    if not keys:
        raise BadInput(f"{sweep.path}: the sweep varies nothing; nothing to draw against")
    x_key = x_key or keys[0]
    if line_key is None and len(keys) > 1:
        line_key = next(k for k in keys if k != x_key)
    all_keys = [k for a in sweep.axes for k in a["keys"]]
    for k in (x_key, line_key):
        if k and k not in all_keys:
            raise BadInput(f"--x/--lines: key '{k}': not varied by this sweep (varied: {', '.join(all_keys)})")
    groups, varied = _groups(sweep, x_key, line_key)
    x_values = sorted({row[x_key] for row in sweep.cells}, key=_sort_key)
    xs, categorical = _positions(x_values)
    figures = []
    for combo, lines in sorted(groups.items()):
        sub = sweep.subtitle(varied)
        if combo:
            sub = ", ".join(f"{label(k)} {v}" for k, v in combo) + "; " + sub
        suffix = _suffix(combo)
        line_items = sorted(lines.items(), key=lambda kv: _sort_key(kv[0]))

        def legend(ax):
            if line_key:
                ax.legend(title=label(line_key), fontsize=8, title_fontsize=8)

        for m in sweep.measures():
            counts = _one_count(r["successful"] for _, rows in line_items for r in rows)
            fig, ax = _figure(plt, f"{label(m)} against {label(x_key)}", sub + "; mean ± sd of successful runs" +
                              (f", n = {counts} per point" if counts is not None else ""))
            colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
            for k, (lv, rows) in enumerate(line_items):
                rows = sorted(rows, key=lambda r: _sort_key(r[x_key]))
                pts = [(xs[r[x_key]], _float(r[f"{m}_mean_successful"]), _float(r[f"{m}_sd_successful"]),
                        r["successful"]) for r in rows]
                pts = [p for p in pts if p[1] == p[1]]
                if not pts:
                    continue
                colour = colours[k % len(colours)]
                ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                            yerr=[p[2] if p[2] == p[2] else 0.0 for p in pts], marker="o", capsize=3,
                            color=colour, label=f"{lv}" if line_key else None)
                if counts is None:  # counts differ: each beside its point
                    for p in pts:
                        _annotate(ax, p[0], p[1], f"n = {p[3]}", k, colour)
            _x_axis(ax, x_key, xs, categorical)
            ax.set_ylabel(label(m))
            legend(ax)
            name = f"measure_{m}{suffix}.png"
            fig.tight_layout()
            fig.savefig(os.path.join(out_dir, name))
            plt.close(fig)
            figures.append((name, f"{label(m)} against {label(x_key)}", combo))

        fig, ax = _figure(plt, f"proportion of successful runs against {label(x_key)}", sub)
        colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
        for k, (lv, rows) in enumerate(line_items):
            rows = sorted(rows, key=lambda r: _sort_key(r[x_key]))
            pts = [(xs[r[x_key]], _float(r["success_share"]), r["successful"], r["n"]) for r in rows]
            pts = [p for p in pts if p[1] == p[1]]
            if not pts:
                continue
            colour = colours[k % len(colours)]
            ax.plot([p[0] for p in pts], [p[1] for p in pts], marker="o", color=colour,
                    label=f"{lv}" if line_key else None)
            for p in pts:
                _annotate(ax, p[0], p[1], f"{p[2]}/{p[3]}", k, colour)
        _x_axis(ax, x_key, xs, categorical)
        ax.set_ylim(-0.05, 1.1)
        ax.set_ylabel("successful runs (share)")
        legend(ax)
        name = f"success{suffix}.png"
        fig.tight_layout()
        fig.savefig(os.path.join(out_dir, name))
        plt.close(fig)
        figures.append((name, f"successful runs against {label(x_key)}", combo))

        if sweep.cells and "forward_mean" in sweep.cells[0]:
            n = len(line_items)
            fig, axes = plt.subplots(1, n, figsize=FIGURE_SIZE, dpi=FIGURE_DPI, sharey=True, squeeze=False)
            fig.suptitle(f"odometry against {label(x_key)}", fontsize=11)
            for ax, (lv, rows) in zip(axes[0], line_items):
                rows = sorted(rows, key=lambda r: _sort_key(r[x_key]))
                for col, name_ in odometry():
                    pts = [(xs[r[x_key]], _float(r[f"{col}_mean_successful"]), _float(r[f"{col}_sd_successful"]),
                            r["successful"]) for r in rows]
                    pts = [p for p in pts if p[1] == p[1]]
                    if pts:
                        ax.errorbar([p[0] for p in pts], [p[1] for p in pts],
                                    yerr=[p[2] if p[2] == p[2] else 0.0 for p in pts], marker="o", capsize=3,
                                    label=name_)
                ns = ", ".join(r["successful"] for r in rows)
                ax.set_title((f"{label(line_key)} {lv}; " if line_key else "") + f"n = {ns}", fontsize=8)
                _x_axis(ax, x_key, xs, categorical)
            axes[0][0].set_ylabel("share of robot-steps (successful runs)")
            axes[0][0].legend(fontsize=8)
            fig.text(0.5, 0.005, _wrap(sub, 140), ha="center", fontsize=7, color="#444444")
            fig.tight_layout(rect=(0, 0.04, 1, 1))
            name = f"odometry{suffix}.png"
            fig.savefig(os.path.join(out_dir, name))
            plt.close(fig)
            figures.append((name, f"odometry against {label(x_key)}", combo))
    return figures


def _table(rows, columns):
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(str(r.get(c, '')))}</td>" for c in columns) + "</tr>"
                   for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def _short(text):
    f = _float(text)
    if f != f:
        return text
    return f"{f:.4g}"


def write_index(sweep, out_dir, figures):
    varied = [k for a in sweep.axes for k in a["keys"]]
    ms = sweep.measures()
    cell_rows = []
    for r in sweep.cells:
        row = {k: r[k] for k in varied}
        row.update({"n": r["n"], "successful": r["successful"], "failed": r["failed"]})
        for m in ms:
            row[m] = f"{_short(r[m + '_mean_successful'])} ± {_short(r[m + '_sd_successful'])}"
        cell_rows.append(row)
    cell_cols = varied + ["n", "successful", "failed"] + ms
    run_cols = varied + ["seed", "status", "successful", "disconnected_at"] + ms + ["wall_s"]
    run_rows = [{c: (_short(r.get(c, "")) if c in ms or c == "wall_s" else r.get(c, "")) for c in run_cols}
                for r in sweep.results]
    rel = os.path.relpath(sweep.path, out_dir)
    links = {n: html.escape(os.path.join(rel, n)) for n in ("cells.csv", "results.csv", "sweep.sqlite")}
    imgs = "\n".join(f"<figure><img src='{html.escape(n)}' alt='{html.escape(t)}'><figcaption>{html.escape(t)}"
                     f"</figcaption></figure>" for n, t, _ in figures)
    page = f"""<!doctype html>
<html><head><meta charset="utf-8"><title>{html.escape(sweep.title)}</title>
<style>body{{font-family:sans-serif;margin:1em}} figure{{display:inline-block;margin:.5em}}
table{{border-collapse:collapse;font-size:12px}} td,th{{border:1px solid #ccc;padding:2px 6px}}</style></head>
<body><h1>{html.escape(sweep.title)}</h1>
<p>{html.escape(sweep.subtitle(varied))}. Measures: mean ± sd over the successful runs of each cell
(<a href='{links["cells.csv"]}'>cells.csv</a> has them over all runs too; <a href='{links["results.csv"]}'>results.csv</a>,
<a href='{links["sweep.sqlite"]}'>sweep.sqlite</a>).</p>
{imgs}
<h2>Cells</h2>{_table(cell_rows, cell_cols)}
<h2>Runs</h2>{_table(run_rows, run_cols)}
</body></html>
"""
    path = os.path.join(out_dir, "index.html")
    with open(path, "w") as f:
        f.write(page)
    return path


def main(argv=None):
    # Bad arguments: one line and exit 2, --version: as swarm report's own (report_cli.py).
    parser = OneLineParser(prog="swarm report", description="Figures of a swarm sweep folder: measures against parameters.")
    parser.add_argument("sweep", metavar="SWEEP_DIR", help="a swarm sweep --out folder")
    parser.add_argument("--out", help="output folder (default SWEEP_DIR/report)")
    parser.add_argument("--x", help="the varied key on the x axis (default: the first)")
    parser.add_argument("--lines", help="the varied key drawn as one line per value (default: the second)")
    parser.add_argument("--version", action="version", version=version_line(),
                        help="print the version and the commit it was built from, and exit")
    args = parser.parse_args(argv)
    try:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            raise BadInput("needs python3-matplotlib (apt-get install python3-matplotlib)")
        if not is_sweep(args.sweep):
            raise BadInput(f"{args.sweep}: not a swarm sweep folder (no sweep.json)")
        sweep = SweepDir(args.sweep)
        if not sweep.cells:
            raise BadInput(f"{args.sweep}/cells.csv: no cells")
        out_dir = args.out or os.path.join(args.sweep, "report")
        os.makedirs(out_dir, exist_ok=True)
        figures = draw(sweep, out_dir, plt, args.x, args.lines)
        index = write_index(sweep, out_dir, figures)
    except BadInput as e:
        print(f"swarm_report: {e}", file=sys.stderr)
        return 2
    print(index)
    return 0


if __name__ == "__main__":
    sys.exit(main())
