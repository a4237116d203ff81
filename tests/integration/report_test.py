#!/usr/bin/python3
"""report_test.py: swarm_report.py on real run folders made by the launcher.

    report_test.py --bin BUILD/bin --report deploy/report/swarm_report.py --tmp DIR

Exits 77 (ctest SKIP_RETURN_CODE) when python3-matplotlib or python3-yaml is
missing, 0 when every check passes, 1 otherwise.
"""

import argparse
import csv
import math
import os
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET

SKIP = 77
SVG = "{http://www.w3.org/2000/svg}"
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print(f"FAIL: {what}", file=sys.stderr)


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, timeout=240, **kw)


def make_run(bin_dir, out, seed, *sets):
    cmd = [os.path.join(bin_dir, "swarm"), "run", "--robots", "10", "--steps", "3000", "--seed", str(seed),
           "--set", "sample_interval=500", "--out", out, "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    r = run(cmd)
    if r.returncode != 0:
        print(r.stdout, r.stderr, file=sys.stderr)
        sys.exit(1)


def links_in(run_dir, step, comm):
    with open(os.path.join(run_dir, "poses.csv"), newline="") as f:
        pts = [(float(r["x"]), float(r["y"])) for r in csv.DictReader(f) if int(r["step"]) == step and r["alive"] == "1"]
    return sum(1 for i, a in enumerate(pts) for b in pts[i + 1:] if math.hypot(a[0] - b[0], a[1] - b[1]) <= comm)


def shaded_pixels(png):
    """Pixels of the fault shade (#ff8c00 at alpha 0.13 over white) in a PNG."""
    import matplotlib.image
    img = matplotlib.image.imread(png)
    rgb = (img[:, :, :3] * 255).round()
    want = (255, 255 - 0.13 * 115, 255 - 0.13 * 255)
    near = (abs(rgb[:, :, 0] - want[0]) <= 3) & (abs(rgb[:, :, 1] - want[1]) <= 3) & (abs(rgb[:, :, 2] - want[2]) <= 3)
    return int(near.sum())


def check_report(out, snapshots, runs):
    index = os.path.join(out, "index.html")
    check(os.path.isfile(index), f"{index} exists")
    text = open(index).read() if os.path.isfile(index) else ""
    pngs = sorted(f for f in os.listdir(out) if f.endswith(".png"))
    svgs = sorted(f for f in os.listdir(out) if f.endswith(".svg"))
    check(len(pngs) >= 9, f"at least 9 plots in {out}: {pngs}")
    for f in pngs + svgs:
        check(f"'{f}'" in text, f"index.html shows {f}")
        check(os.path.getsize(os.path.join(out, f)) > 500, f"{f} is not empty")
    for f in pngs:
        with open(os.path.join(out, f), "rb") as fh:
            check(fh.read(8) == b"\x89PNG\r\n\x1a\n", f"{f} is a PNG")
    check(sorted(svgs) == sorted(snapshots), f"snapshots {svgs} == {sorted(snapshots)}")
    for name, (run_dir, step) in snapshots.items():
        path = os.path.join(out, name)
        if not os.path.isfile(path):
            continue
        root = ET.parse(path).getroot()  # well-formed XML
        robots = [e for e in root.iter(SVG + "circle") if e.get("class") == "robot"]
        links = [e for e in root.iter(SVG + "line") if e.get("class") == "link"]
        headings = [e for e in root.iter(SVG + "line") if e.get("class") == "heading"]
        check(len(robots) == 10, f"{name}: 10 robots drawn, not {len(robots)}")
        check(len(headings) == 10, f"{name}: 10 headings drawn")
        check(len(links) == links_in(run_dir, step, 40.0), f"{name}: one line per pair within range")
        ids = sorted(int(e.text) for e in root.iter(SVG + "text") if e.text and e.text.isdigit())
        check(ids == list(range(10)), f"{name}: every robot's id written ({ids})")
    return text


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--bin", required=True)
    p.add_argument("--report", required=True)
    p.add_argument("--tmp", required=True)
    a = p.parse_args()
    try:
        import matplotlib  # noqa: F401
        import yaml  # noqa: F401
    except ImportError as e:
        print(f"skipped: {e} (apt-get install python3-matplotlib python3-yaml)")
        return SKIP
    shutil.rmtree(a.tmp, ignore_errors=True)
    os.makedirs(a.tmp)
    one, two = os.path.join(a.tmp, "one"), os.path.join(a.tmp, "two")
    # A group algorithm with the beacon and the thesis's obstacles: every kind of picture.
    make_run(a.bin, one, 1, "algorithm=concentric", "beacon.enabled=true", "obstacles=thesis_gaps")
    make_run(a.bin, two, 2, "algorithm=concentric", "beacon.enabled=true", "obstacles=thesis_gaps")

    r = run([sys.executable, a.report, one])
    check(r.returncode == 0, f"report of one run: {r.stderr}")
    out = os.path.join(one, "report")
    text = check_report(out, {f"snapshot-{s}.svg": (one, s) for s in (0, 1500, 3000)}, 1)
    for plot in ("mindist.png", "group_distance.png", "taxis.png", "odometry.png", "area.png"):
        check(os.path.isfile(os.path.join(out, plot)), f"{plot} drawn")
    check(not os.path.exists(os.path.join(out, "localisation_share.png")), "no localisation plot for a group run")
    svg = open(os.path.join(out, "snapshot-0.svg")).read()
    check('class="obstacle"' in svg and 'class="beacon"' in svg, "obstacles and beacon drawn")
    check("<h3>run 0" not in text, "one run: no per-run headings")

    several = os.path.join(a.tmp, "several")
    r = run([sys.executable, a.report, one, two, "--out", several, "--steps", "0,1400,2999"])
    check(r.returncode == 0, f"report of two runs: {r.stderr}")
    snaps = {f"snapshot-{k}-{s}.svg": (d, s) for k, d in enumerate((one, two)) for s in (0, 1500, 3000)}
    text = check_report(several, snaps, 2)
    check("mean and one standard deviation across runs" in text, "several runs: mean and spread explained")

    r = run([sys.executable, a.report, os.path.join(a.tmp, "missing")])
    check(r.returncode == 2 and "not a run folder" in r.stderr, f"a missing folder: exit 2 ({r.returncode})")
    r = run([sys.executable, a.report, one, "--steps", "x"])
    check(r.returncode == 2, "bad --steps: exit 2")
    # A partition from 1000 to 2000: shaded on every time plot; the delivered graph's figure.
    cut = os.path.join(a.tmp, "cut")
    make_run(a.bin, cut, 4, "faults=[{at: 1000, duration: 1000, kind: partition, line: {angle: 90}}]")
    r = run([sys.executable, a.report, cut])
    check(r.returncode == 0, f"report of a run with a partition: {r.stderr}")
    check(os.path.isfile(os.path.join(cut, "report", "delivered.png")), "delivered.png drawn")
    for plot in ("delivered.png", "connectivity.png", "area.png", "odometry.png"):
        shaded = shaded_pixels(os.path.join(cut, "report", plot))
        check(shaded > 2000, f"{plot}: the fault's steps are shaded ({shaded} px)")
        plain = shaded_pixels(os.path.join(out, plot)) if os.path.isfile(os.path.join(out, plot)) else 0
        check(plain < 50, f"{plot} of a run without faults: nothing shaded ({plain} px)")
    # The user's own robot program: named instead of the algorithm, in the table and the subtitles.
    own = os.path.join(a.tmp, "own")
    make_run(a.bin, own, 3, "agent_command=[neighbour_keeper, --k, 2]")
    r = run([sys.executable, a.report, own])
    check(r.returncode == 0, f"report of an own program's run: {r.stderr}")
    index = os.path.join(own, "report", "index.html")
    text = open(index).read() if os.path.isfile(index) else ""
    check("program neighbour_keeper" in text, "index.html names the robot program")
    check("<td>beta</td>" not in text, "not the algorithm the program did not run")
    print("report_test: " + ("ok" if not failures else f"{len(failures)} failures"))
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
