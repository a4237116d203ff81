#!/usr/bin/python3
"""figure_rules_test.py: every figure the project draws, held to one set of rules.

    figure_rules_test.py --bin BUILD/bin --source REPO --tmp DIR

The figures: swarm_report.py's of a real multi-process run, sweep_report.py's of a real 3 x 3 sweep
(beta x robots, 2 seeds, in-process engine) and deploy/experiments/figures.py's of the committed record.
Each is inspected as it is saved, drawn on its canvas:
- one size and resolution for all (figure_style.py: 880 x 506 pixels);
- ticks at the swept values: a sweep's or the record's x ticks are exactly the values the data holds;
- the same words: axis labels, tick labels and legends hold no "_" (a key in words, figure_style.key_words),
  and an axis over a swept key is labelled with that key's words;
- no overlapping labels: no two pieces of text (titles, axis and tick labels, legends, counts beside
  points) cover each other by more than 2 pixels each way;
- axes fitted to what they show: every drawn point inside the axes, and the data spanning at least a
  fifth of the y axis (no measure squashed at the bottom of another's scale).
Exits 77 without python3-matplotlib or python3-yaml.
"""

import argparse
import csv
import importlib.util
import math
import os
import shutil
import subprocess
import sys

SKIP = 77
failures = []


def check(cond, what):
    if not cond:
        print("FAIL: " + what, file=sys.stderr)
        failures.append(what)
    return cond


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=900)
    if r.returncode != 0:
        print(" ".join(cmd), r.stdout, r.stderr, file=sys.stderr)
        sys.exit(1)
    return r


def load(path, name):
    sys.path.insert(0, os.path.dirname(os.path.abspath(path)))
    spec = importlib.util.spec_from_file_location(name, path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def shown_ticks(axis):
    """The tick labels drawn: those at a tick inside the axis's view (matplotlib keeps others unseen)."""
    lo, hi = sorted(axis.get_view_interval())
    span = (hi - lo) * 1e-9
    return [t.label1 for t in axis.get_major_ticks() if lo - span <= t.get_loc() <= hi + span]


def legends_of(fig):
    return [(f"axes {k}", ax.get_legend()) for k, ax in enumerate(fig.axes) if ax.get_legend() is not None] + \
        [("figure", leg) for leg in fig.legends]


def covered_points(fig, renderer):
    """Data points (markers and line vertices) under a legend's box."""
    found = []
    for where, leg in legends_of(fig):
        box = leg.get_window_extent(renderer)
        for k, ax in enumerate(fig.axes):
            for line in ax.get_lines():
                if not line.get_visible() or line.get_transform() != ax.transData or not len(line.get_xdata()):
                    continue
                pts = ax.transData.transform(list(zip(line.get_xdata(orig=False), line.get_ydata(orig=False))))
                for x, y in pts:
                    if math.isfinite(x) and math.isfinite(y) and box.x0 + 1 < x < box.x1 - 1 and box.y0 + 1 < y < box.y1 - 1:
                        found.append(f"{where} legend covers a point of axes {k} at ({x:.0f}, {y:.0f}) px")
    return found


def texts_of(fig):
    """Every visible piece of text of a figure, with what it is."""
    out = []
    if fig._suptitle is not None:
        out.append(("suptitle", fig._suptitle))
    out += [("figure text", t) for t in fig.texts if t is not fig._suptitle]
    for k, ax in enumerate(fig.axes):
        out += [(f"axes {k} title", t) for t in (ax.title, ax._left_title, ax._right_title)]
        out += [(f"axes {k} x label", ax.xaxis.label), (f"axes {k} y label", ax.yaxis.label)]
        out += [(f"axes {k} x tick", t) for t in shown_ticks(ax.xaxis)]
        out += [(f"axes {k} y tick", t) for t in shown_ticks(ax.yaxis)]
        out += [(f"axes {k} text", t) for t in ax.texts]
    for k, leg in legends_of(fig):
        out += [(f"{k} legend", t) for t in leg.get_texts()] + [(f"{k} legend title", leg.get_title())]
    return [(what, t) for what, t in out if t.get_visible() and t.get_text().strip()]


def overlaps(fig, renderer):
    boxes = [(what, t.get_text(), t.get_window_extent(renderer)) for what, t in texts_of(fig)]
    # Tick labels outside their axis's view are not drawn.
    found = []
    for i in range(len(boxes)):
        for j in range(i + 1, len(boxes)):
            a, b = boxes[i][2], boxes[j][2]
            w = min(a.x1, b.x1) - max(a.x0, b.x0)
            h = min(a.y1, b.y1) - max(a.y0, b.y0)
            if w > 2 and h > 2:
                found.append(f"{boxes[i][0]} {boxes[i][1]!r} over {boxes[j][0]} {boxes[j][1]!r}")
    return found


def data_of(ax):
    xs, ys = [], []
    for line in ax.get_lines():
        if not line.get_visible():
            continue
        x, y = line.get_xdata(orig=False), line.get_ydata(orig=False)
        if line.get_transform() != ax.transData:
            continue  # a guide across the axes (axvline, axhline): not data
        xs += [float(v) for v in x if math.isfinite(float(v))]
        ys += [float(v) for v in y if math.isfinite(float(v))]
    for coll in ax.collections:
        for p in coll.get_paths():
            xs += [float(a) for a, _ in p.vertices if math.isfinite(a)]
            ys += [float(b) for _, b in p.vertices if math.isfinite(b)]
    return xs, ys


class Inspector:
    def __init__(self, matplotlib, style):
        self.mpl = matplotlib
        self.style = style
        self.seen = {}
        self.original = matplotlib.figure.Figure.savefig

    def __enter__(self):
        me = self

        def inspect(fig, path, *args, **kw):
            name = os.path.basename(str(path))
            if name.endswith(".png"):
                me.rules(me.prefix + name, fig)
            return me.original(fig, path, *args, **kw)

        self.mpl.figure.Figure.savefig = inspect
        return self

    def __exit__(self, *exc):
        self.mpl.figure.Figure.savefig = self.original

    def rules(self, name, fig):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        px = tuple(round(v * fig.dpi) for v in fig.get_size_inches())
        want = tuple(round(v * self.style.DPI) for v in self.style.SIZE)
        check(px == want, f"{name}: {px[0]} x {px[1]} pixels, not {want[0]} x {want[1]}")
        for o in overlaps(fig, renderer):
            check(False, f"{name}: overlapping text: {o}")
        for o in covered_points(fig, renderer):
            check(False, f"{name}: {o}")
        for what, t in texts_of(fig):
            if "title" in what and "legend" not in what or what == "figure text":
                continue  # subtitles quote the scenario's keys and values
            check("_" not in t.get_text(), f"{name}: {what} {t.get_text()!r} not in words")
        for k, ax in enumerate(fig.axes):
            xs, ys = data_of(ax)
            if not ys:
                continue
            lo, hi = sorted(ax.get_ylim())
            xlo, xhi = sorted(ax.get_xlim())
            tol = (hi - lo) * 1e-6
            check(all(lo - tol <= y <= hi + tol for y in ys), f"{name}: axes {k}: a point outside y {lo:g}..{hi:g}")
            check(all(xlo - tol <= x <= xhi + (xhi - xlo) * 1e-6 for x in xs),
                  f"{name}: axes {k}: a point outside x {xlo:g}..{xhi:g}")
            span = max(ys) - min(ys)
            if span > 0:
                check(span >= 0.2 * (hi - lo), f"{name}: axes {k}: data {min(ys):g}..{max(ys):g} squashed on "
                      f"a {lo:g}..{hi:g} axis")
        self.seen[name] = fig


def tick_texts(ax):
    return [t.get_text() for t in shown_ticks(ax.xaxis) if t.get_visible() and t.get_text()]


def g(text):
    v = float(text)
    return f"{v:g}"


def sweep_figures(a, plt_mod, inspector, tmp):
    sweep_file = os.path.join(tmp, "grid.yaml")
    with open(sweep_file, "w") as f:
        f.write(f"base: {os.path.join(a.source, 'deploy', 'scenarios', 'default.yaml')}\n"
                "vary:\n  beta: [1, 2, 3]\n  robots: [6, 9, 12]\n"
                "seeds: 1-2\nsteps: 3000\nset: {sample_interval: 250}\n")
    out = os.path.join(tmp, "sweep")
    run([os.path.join(a.bin, "swarm"), "sweep", sweep_file, "--engine", "inprocess", "--check-per-cell", "0",
         "--jobs", "2", "--out", out])
    report = load(os.path.join(a.bin, "sweep_report.py"), "sweep_report")
    inspector.prefix = "sweep "
    rc = report.main([out, "--out", os.path.join(tmp, "sweep-report")])
    check(rc == 0, f"sweep_report exit 0 ({rc})")
    style = inspector.style
    figs = {n: f for n, f in inspector.seen.items() if n.startswith("sweep ")}
    check(len(figs) >= 3, f"sweep_report drew its figures ({sorted(figs)})")
    for name, fig in figs.items():
        for k, ax in enumerate(fig.axes):
            check(ax.get_xlabel() == style.key_words("beta"), f"{name}: axes {k} x label {ax.get_xlabel()!r}")
            check(tick_texts(ax) == ["1", "2", "3"], f"{name}: axes {k}: ticks at the swept betas ({tick_texts(ax)})")
        legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
        if "odometry" not in name:
            check(legends and legends[0].get_title().get_text() == style.key_words("robots")
                  and [t.get_text() for t in legends[0].get_texts()] == ["6", "9", "12"],
                  f"{name}: one line per swept size, titled in words")


def record_figures(a, inspector):
    exp = os.path.join(a.source, "deploy", "experiments")
    figures = load(os.path.join(exp, "figures.py"), "figures")
    record = sys.modules["record"]
    import matplotlib.pyplot as plt
    drawn = 0
    for name, spec in figures.FIGURES.items():
        if name not in record.present():
            continue
        fig = figures.draw(name, plt)
        inspector.prefix = "record "
        inspector.rules(f"record {name}.png", fig)
        drawn += 1
        if spec is not None:
            x = spec[0]
            with open(os.path.join(exp, "data", record.data_of(name), "runs.csv"), newline="") as f:
                rows = [r for r in csv.DictReader(f) if r["status"] == "completed"]
            if spec[5] == "real_beta":
                rows = [r for r in rows if r["label"] == "beta"]
            if x in rows[0]:
                want = sorted({r[x] for r in rows}, key=float)
                for k, ax in enumerate(fig.axes):
                    check(tick_texts(ax) == [g(v) for v in want],
                          f"record {name}: axes {k}: ticks {tick_texts(ax)} at the data's {x} {[g(v) for v in want]}")
            for ax in fig.axes:
                check(ax.get_xlabel() == figures.words_of(x), f"record {name}: x label {ax.get_xlabel()!r}")
        plt.close(fig)
    check(drawn >= 10, f"the record's figures drawn ({drawn})")


def run_figures(a, inspector, tmp):
    out = os.path.join(tmp, "run")
    run([os.path.join(a.bin, "swarm"), "run", "--robots", "10", "--steps", "3000", "--set", "sample_interval=250",
         "--out", out, "--quiet"])
    report = load(os.path.join(a.bin, "swarm_report.py"), "swarm_report")
    inspector.prefix = "run "
    rc = report.main([out, "--out", os.path.join(tmp, "run-report")])
    check(rc == 0, f"swarm_report exit 0 ({rc})")
    check(sum(1 for n in inspector.seen if n.startswith("run ")) >= 5, "swarm_report drew its figures")


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--source", required=True)
    p.add_argument("--tmp", required=True)
    a = p.parse_args()
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.figure
        import matplotlib.pyplot as plt
        import yaml  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e} (apt-get install python3-matplotlib python3-yaml)")
        return SKIP
    shutil.rmtree(a.tmp, ignore_errors=True)
    os.makedirs(a.tmp)
    style = load(os.path.join(a.bin, "figure_style.py"), "figure_style")
    with Inspector(matplotlib, style) as inspector:
        run_figures(a, inspector, a.tmp)
        sweep_figures(a, plt, inspector, a.tmp)
        record_figures(a, inspector)
    print(f"figure_rules_test: {len(inspector.seen)} figures; " + ("ok" if not failures else f"{len(failures)} failures"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
