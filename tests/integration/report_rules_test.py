#!/usr/bin/python3
"""report_rules_test.py: the rules of swarm_report.py's pictures, on real runs.

    report_rules_test.py --bin BUILD/bin --report deploy/report/swarm_report.py --tmp DIR

- runs whose scenarios differ in more than the seed are refused: one line, exit 2;
- flags and shares are drawn within [0, 1] (bands clipped, axes bounded), counts
  and areas never below 0 (every band of every figure is inspected as it is saved);
- without a beacon: no taxis figure, no beacon distance in the means, no "red" legend;
- every figure has a subtitle naming the scenario, and a PDF beside its PNG;
- --movie writes an MP4 with one frame per recorded pose step (pose_interval), at 25 frames per second.
Exits 77 without python3-matplotlib or python3-yaml.
"""

import argparse
import importlib.util
import math
import os
import shutil
import subprocess
import sys

SKIP = 77
failures = []


def check(cond, what):
    print(("ok: " if cond else "FAIL: ") + what, file=sys.stderr if not cond else sys.stdout)
    if not cond:
        failures.append(what)


def run(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=600)


def make_run(bin_dir, out, seed, *sets):
    cmd = [os.path.join(bin_dir, "swarm"), "run", "--robots", "10", "--steps", "3000", "--seed", str(seed),
           "--set", "sample_interval=250", "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    r = run(cmd)
    if r.returncode != 0:
        print(r.stdout, r.stderr, file=sys.stderr)
        sys.exit(1)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--report", required=True)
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
    runs = [os.path.join(a.tmp, f"seed{k}") for k in (1, 2, 3)]
    for k, d in enumerate(runs):
        make_run(a.bin, d, k + 1, "noise.message_loss=0.1")
    other = os.path.join(a.tmp, "robots12")
    make_run(a.bin, other, 4, "noise.message_loss=0.1", "robots=12")

    # Mixed scenarios: refused, one line naming the key.
    r = run([sys.executable, a.report, runs[0], other, "--out", os.path.join(a.tmp, "mixed")])
    lines = [l for l in r.stderr.splitlines() if l.strip()]
    check(r.returncode == 2, f"mixed scenarios: exit 2 ({r.returncode})")
    check(len(lines) == 1 and "robots" in lines[0], f"mixed scenarios: one line naming robots: {lines}")
    check(not os.path.exists(os.path.join(a.tmp, "mixed", "index.html")), "mixed scenarios: nothing written")

    # Seeds of one scenario: every band of every figure inspected as it is saved.
    spec = importlib.util.spec_from_file_location("swarm_report", a.report)
    report = importlib.util.module_from_spec(spec)
    sys.path.insert(0, os.path.dirname(os.path.abspath(a.report)))
    spec.loader.exec_module(report)
    seen = {}
    original = matplotlib.figure.Figure.savefig

    def inspect(fig, path, *args, **kw):
        name = os.path.basename(str(path))
        if name.endswith(".png"):
            ax = fig.axes[0]
            ys = []
            for coll in ax.collections:
                for path_ in coll.get_paths():
                    ys += [float(v[1]) for v in path_.vertices if math.isfinite(v[1])]
            seen[name] = {"band_y": ys, "ylim": ax.get_ylim(), "subtitle": ax.get_title(),
                          "legend": [t.get_text() for t in ax.get_legend().get_texts()] if ax.get_legend() else []}
        return original(fig, path, *args, **kw)

    matplotlib.figure.Figure.savefig = inspect
    out = os.path.join(a.tmp, "seeds")
    rc = report.main(runs + ["--out", out])
    matplotlib.figure.Figure.savefig = original
    check(rc == 0, f"seeds of one scenario: report exit 0 ({rc})")
    for name in ("coherence.png", "odometry.png"):
        f = seen.get(name)
        check(f is not None, f"{name} drawn")
        if not f:
            continue
        check(all(-1e-9 <= y <= 1 + 1e-9 for y in f["band_y"]), f"{name}: no band past [0, 1] "
              f"({min(f['band_y'], default=0):.3f} .. {max(f['band_y'], default=0):.3f})")
        check(f["ylim"][0] >= -0.05 and f["ylim"][1] <= 1.05, f"{name}: axis within [0, 1] ({f['ylim']})")
    check(len(seen.get("odometry.png", {}).get("band_y", [])) > 0, "odometry.png: the bands are there")
    for name, f in seen.items():
        if name == "centroid.png":
            continue
        check(all(y >= -1e-9 for y in f["band_y"]), f"{name}: no band below 0")
        check("robots" in f["subtitle"] and "seeds 1-3" in f["subtitle"] and "n = 3" in f["subtitle"]
              and "beta" in f["subtitle"] and "message loss 0.1" in f["subtitle"],
              f"{name}: subtitled with the scenario ({f['subtitle']!r})")
        check(not any("_" in t for t in f["legend"]), f"{name}: legends in words ({f['legend']})")
        check(os.path.isfile(os.path.join(out, name[:-4] + ".pdf")), f"{name}: a PDF beside it")
    conn = seen.get("connectivity.png", {}).get("legend", [])
    check(any("edge" in t for t in conn) and any("vertex" in t for t in conn), f"connectivity: edge and vertex ({conn})")
    check("taxis.png" not in seen and not os.path.exists(os.path.join(out, "taxis.png")), "no beacon: no taxis figure")
    index = open(os.path.join(out, "index.html")).read()
    check("beacon_distance" not in index, "no beacon: no beacon distance in the means")
    check("connected" in index or "edge_connectivity" in index, "the means table is there")
    for f in os.listdir(out):
        if f.startswith("snapshot-") and f.endswith(".svg"):
            svg = open(os.path.join(out, f)).read()
            check("sees the beacon" not in svg and ">red<" not in svg, f"{f}: no red legend without a beacon")
            check('clip-path="url(#view)"' in svg, f"{f}: cropped to the swarm")
            check("radio range R = 40 units" in svg or "R = 40 units" in svg, f"{f}: scale bar")

    # The movie: one frame per recorded pose step, 25 per second: every 100 steps (pose_interval)
    # and with every metrics row (sample_interval 250): 31 + 6 (250, 750, ..., 2750) = 37.
    r = run([sys.executable, a.report, runs[0], "--movie", "--out", os.path.join(a.tmp, "movie")])
    check(r.returncode == 0, f"--movie: exit 0 ({r.stderr.strip()})")
    mp4 = os.path.join(a.tmp, "movie", "movie.mp4")
    gif = os.path.join(a.tmp, "movie", "movie.gif")
    if shutil.which("ffmpeg"):
        check(os.path.isfile(mp4) and open(mp4, "rb").read(12)[4:8] == b"ftyp", "movie.mp4 is an MP4")
        probe = shutil.which("ffprobe")
        if probe and os.path.isfile(mp4):
            q = run([probe, "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
                     "stream=nb_read_frames", "-of", "csv=p=0", mp4])
            check(q.stdout.strip() == "37", f"movie.mp4: 37 frames ({q.stdout.strip()})")
            q = run([probe, "-v", "error", "-select_streams", "v:0", "-show_entries", "stream=r_frame_rate",
                     "-of", "csv=p=0", mp4])
            check(q.stdout.strip() == "25/1", f"movie.mp4: 25 frames per second ({q.stdout.strip()})")
    else:
        check(os.path.isfile(gif), "movie.gif without ffmpeg")
    print("report_rules_test: " + ("ok" if not failures else f"{len(failures)} failures"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
