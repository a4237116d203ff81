#!/usr/bin/env python3
"""The readings search's tables, from its sweep folders or from its committed runs.csv.

  analyse.py collect SWEEP_DIR... --out runs.csv [--exclude [FOLDER:]LABEL,...]   one row per run (reads each run's folder)
  analyse.py tables runs.csv                       cells.csv beside it, and the Markdown tables
  analyse.py check runs.csv README.md              fails when README.md's generated tables differ
  analyse.py figure runs.csv success.png           successful runs per reading and noise at beta 2

Success, three ways (README.md beside this file, "Success"):
  successful      the monitor's: never disconnected for longer than coherence_cadences
                  cadences, checked every check_interval (100) steps;
  success_1000    the same rule, checked only at the metrics.csv samples (every 1,000 steps,
                  the thesis's sampling);
  success_end     connected at the last sample (the thesis's "a run that ends with a
                  connected swarm", ch. 4.3.1).
Statistics: Fisher's exact test, two-sided (sum of the tables no likelier than the one seen),
written here so that nothing beyond the standard library is needed.
"""
import csv
import os
import sys

import yaml

DEFS = ("successful", "success_1000", "success_end")
RUN_COLUMNS = ["label", "robots", "beta", "noise", "seed", "engine", "status", "successful", "disconnected_at",
               "success_1000", "success_end", "break_start", "break_samples", "split_off", "edge_connectivity", "turn",
               "forward", "area_per_robot", "wall_s"]


# ------------------------------------------------------------------ statistics

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from stats import fisher_two_sided  # noqa: E402  (deploy/experiments/stats.py)


# ------------------------------------------------------------------ collect

def _metrics(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return [(int(r["step"]), r["connected"] == "1") for r in rows]


def _success_sampled(samples, limit):
    """The monitor's rule on the samples: declared when disconnected for longer than `limit` steps."""
    since = None
    for step, connected in samples:
        if connected:
            since = None
            continue
        if since is None:
            since = step
        if step - since > limit:
            return False
    return True


def _break(samples, declared_at):
    """First sampled step and length in samples of the disconnection that ended success."""
    if declared_at is None:
        return "", ""
    start, length = None, 0
    for step, connected in samples:
        if step > declared_at and start is not None and connected:
            break
        if not connected:
            if start is None:
                start, length = step, 0
            length += 1
        elif step <= declared_at:
            start, length = None, 0
    return ("" if start is None else start), (length if start is not None else "")


def _split_off(poses_path, step, comm_range):
    """Robots outside the largest component at `step` (poses.csv), e.g. 1: a single satellite."""
    pts = []
    with open(poses_path, newline="") as f:
        for r in csv.DictReader(f):
            if int(r["step"]) == step:
                pts.append((float(r["x"]), float(r["y"])))
    if not pts:
        return ""
    seen, best = [False] * len(pts), 0
    for i in range(len(pts)):
        if seen[i]:
            continue
        seen[i], todo, size = True, [i], 0
        while todo:
            a = todo.pop()
            size += 1
            for b in range(len(pts)):
                if not seen[b] and (pts[a][0] - pts[b][0]) ** 2 + (pts[a][1] - pts[b][1]) ** 2 <= comm_range ** 2:
                    seen[b] = True
                    todo.append(b)
        best = max(best, size)
    return len(pts) - best


def _excluded(exclude, folder, label):
    """`exclude` items: LABEL (in every folder) or FOLDER:LABEL (in the sweep folder of that name)."""
    return label in exclude or f"{os.path.basename(os.path.normpath(folder))}:{label}" in exclude


def collect(dirs, out, exclude=()):
    """runs.csv from sweep folders; runs whose label `exclude` names are left out."""
    rows = []
    for d in dirs:
        with open(os.path.join(d, "results.csv"), newline="") as f:
            results = list(csv.DictReader(f))
        for r in results:
            if _excluded(exclude, d, r.get("label", "")):
                continue
            run = os.path.join(d, r["run_dir"])
            with open(os.path.join(run, "scenario.yaml")) as f:
                sc = yaml.safe_load(f)
            row = {"label": r.get("label", ""), "robots": sc["robots"], "beta": sc["beta"],
                   "noise": sc["noise"]["level"], "seed": r["seed"], "engine": r.get("engine", "processes"),
                   "status": r["status"], "successful": r["successful"], "disconnected_at": r["disconnected_at"]}
            if r["status"] == "completed":
                samples = _metrics(os.path.join(run, "metrics.csv"))
                coherence = sc["coherence_cadences"] * sc["cadence"]
                row["success_1000"] = int(_success_sampled(samples, coherence))
                row["success_end"] = int(samples[-1][1])
                declared = int(r["disconnected_at"]) if r["disconnected_at"] else None
                row["break_start"], row["break_samples"] = _break(samples, declared)
                if row["break_start"] != "":
                    row["split_off"] = _split_off(os.path.join(run, "poses.csv"), row["break_start"], sc["comm_range"])
            for m in ("edge_connectivity", "turn", "forward", "area_per_robot", "wall_s"):
                row[m] = r.get(m, "")
            rows.append(row)
    # A run in two sweeps (stage 2 repeats stage 1's cells of the same seeds) is one run:
    # the same scenario and seed give the same record, so the first is kept.
    seen, unique = set(), []
    for row in rows:
        key = (row["label"], int(row["robots"]), int(row["beta"]), float(row["noise"]), int(row["seed"]))
        if key not in seen:
            seen.add(key)
            unique.append(row)
    rows = sorted(unique, key=lambda x: (x["label"], int(x["robots"]), int(x["beta"]), float(x["noise"]),
                                         int(x["seed"])))
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=RUN_COLUMNS, lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow({k: row.get(k, "") for k in RUN_COLUMNS})
    print(f"{out}: {len(rows)} runs from {len(dirs)} sweep folders")


# ------------------------------------------------------------------ cells and findings

def read_runs(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cells(runs):
    """(label, robots, beta, noise) -> counts and means."""
    out = {}
    for r in runs:
        if r["status"] != "completed":
            continue
        key = (r["label"], int(r["robots"]), int(r["beta"]), float(r["noise"]))
        c = out.setdefault(key, {"n": 0, **{d: 0 for d in DEFS}, "ec": [], "turn": []})
        c["n"] += 1
        for d in DEFS:
            c[d] += int(r[d])
        if r["successful"] == "1" and r["edge_connectivity"]:
            c["ec"].append(float(r["edge_connectivity"]))
        if r["turn"]:
            c["turn"].append(float(r["turn"]))
    return out


def _mean(v):
    return sum(v) / len(v) if v else float("nan")


def write_cells(cs, path):
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["label", "robots", "beta", "noise", "n"] + list(DEFS) +
                   [f"p_vs_noise0_{d}" for d in DEFS] + ["edge_connectivity_successful", "turn"])
        for key in sorted(cs):
            c = cs[key]
            base = cs.get((key[0], key[1], key[2], 0.0))
            ps = [f"{fisher_two_sided(c[d], c['n'], base[d], base['n']):.4g}" if base else "" for d in DEFS]
            w.writerow(list(key[:3]) + [f"{key[3]:g}", c["n"]] + [c[d] for d in DEFS] + ps +
                       [f"{_mean(c['ec']):.3f}", f"{_mean(c['turn']):.4f}"])


TARGET = 0.8  # "most runs": at least 24 of 30
ALPHA = 0.05


def findings(cs, label, d, robots=20):
    """The thesis's statements on beta's success, each True (holds), False (contradicted) or None (no data)."""
    def cell(beta, noise):
        return cs.get((label, robots, beta, noise))

    def high(c):
        return c is not None and c[d] >= TARGET * c["n"]

    def lower(a, b):  # a significantly below b
        return a[d] / a["n"] < b[d] / b["n"] and fisher_two_sided(a[d], a["n"], b[d], b["n"]) < ALPHA

    b1, b2 = cell(1, 0.02), cell(2, 0.02)
    f = {}
    f["4.18 beta 2 very good"] = None if b2 is None else high(b2)
    f["4.18 beta 1 not enough"] = None if b1 is None or b2 is None else lower(b1, b2)
    f["beta 1 is enough"] = None if b1 is None else high(b1)
    quiet = cell(2, 0.0)
    noisy = [cell(2, n) for n in (0.02, 0.05, 0.1) if cell(2, n) is not None]
    if quiet is None or not noisy:
        f["4.21 no drop with noise"] = None
        f["over-reactive, no loss"] = None
    else:
        f["4.21 no drop with noise"] = high(quiet) and not any(lower(c, quiet) for c in noisy)
        loud = cell(2, 0.1)
        f["over-reactive, no loss"] = (None if loud is None else
                                       _mean(loud["turn"]) > _mean(quiet["turn"]) and not lower(loud, quiet))
    return f


def pooled_beta2(cs, label, d, robots=20):
    k = n = 0
    for (lab, rb, beta, _), c in cs.items():
        if lab == label and rb == robots and beta == 2:
            k += c[d]
            n += c["n"]
    return k, n


def _mark(v):
    return "-" if v is None else ("holds" if v else "**no**")


def tables(runs):
    """The Markdown tables of the README, generated from runs.csv alone."""
    cs = cells(runs)
    labels = sorted({k[0] for k in cs})
    out = []
    for robots in sorted({k[1] for k in cs}):
        noises = sorted({k[3] for k in cs if k[1] == robots})
        betas = sorted({k[2] for k in cs if k[1] == robots})
        out.append(f"Successful runs ({robots} robots; today's definition / connected at the end), "
                   f"p: Fisher two-sided against noise 0 at the same beta:\n")
        head = "| reading | " + " | ".join(f"beta {b}, noise {n * 100:g} %" for b in betas for n in noises) + " |"
        out.append(head)
        out.append("|---" * (1 + len(betas) * len(noises)) + "|")
        for lab in labels:
            cols = []
            for b in betas:
                base = cs.get((lab, robots, b, 0.0))
                for n in noises:
                    c = cs.get((lab, robots, b, n))
                    if c is None:
                        cols.append("")
                        continue
                    txt = f"{c['successful']}/{c['n']} / {c['success_end']}"
                    if base is not None and n > 0:
                        txt += f" (p {fisher_two_sided(c['successful'], c['n'], base['successful'], base['n']):.2g})"
                    cols.append(txt)
            if any(cols):
                out.append(f"| {lab} | " + " | ".join(cols) + " |")
        out.append("")
    names = list(findings(cs, labels[0], DEFS[0]).keys()) if labels else []
    for d in ("successful", "success_end"):
        out.append(f"Findings against each reading (20 robots, success = {d}; pooled = beta 2 over its noise levels):\n")
        out.append("| reading | " + " | ".join(names) + " | contradicted | pooled beta 2 |")
        out.append("|---" * (len(names) + 3) + "|")
        rank = []
        for lab in labels:
            f = findings(cs, lab, d)
            k, n = pooled_beta2(cs, lab, d)
            if n == 0:
                continue
            bad = sum(1 for v in f.values() if v is False)
            rank.append((bad, -k / n, lab))
            out.append(f"| {lab} | " + " | ".join(_mark(v) for v in f.values()) + f" | {bad} | {k}/{n} |")
        rank.sort()
        if rank:
            out.append("")
            out.append(f"By the criterion (fewest contradicted, then the highest pooled beta 2 success): "
                       f"{', '.join(r[2] for r in rank[:3])}.")
        out.append("")
    return "\n".join(out).rstrip() + "\n"


def figure(runs, path, robots=20, beta=2):
    """Successful runs (today's definition) per reading and noise level at one beta: a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    cs = cells(runs)
    labels = sorted({k[0] for k in cs if k[1] == robots and k[2] == beta})
    noises = sorted({k[3] for k in cs if k[1] == robots and k[2] == beta})
    fig, ax = plt.subplots(figsize=(11, 4.5))
    width = 0.8 / max(1, len(noises))
    for j, n in enumerate(noises):
        ys = [cs[(lab, robots, beta, n)]["successful"] / cs[(lab, robots, beta, n)]["n"]
              if (lab, robots, beta, n) in cs else float("nan") for lab in labels]
        ax.bar([i + j * width for i in range(len(labels))], ys, width, label=f"noise {n * 100:g} %")
    ax.axhline(TARGET, color="grey", linestyle="--", linewidth=1)
    ax.set_xticks([i + 0.4 - width / 2 for i in range(len(labels))])
    ax.set_xticklabels(labels, rotation=30, ha="right")
    ax.set_ylabel("share of successful runs (of 30)")
    ax.set_ylim(0, 1.05)
    ax.set_title(f"beta = {beta}, {robots} robots: successful runs under each reading (dashed: 24 of 30)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


BEGIN = "<!-- tables: generated by analyse.py tables runs.csv; do not edit -->"
END = "<!-- end of generated tables -->"


def main(argv):
    if len(argv) >= 3 and argv[1] == "collect":
        out = argv[argv.index("--out") + 1]
        exclude = argv[argv.index("--exclude") + 1].split(",") if "--exclude" in argv else []
        dirs = [a for a in argv[2:] if a not in ("--out", out, "--exclude", ",".join(exclude))]
        collect(dirs, out, exclude)
        return 0
    if len(argv) == 3 and argv[1] == "tables":
        runs = read_runs(argv[2])
        write_cells(cells(runs), os.path.join(os.path.dirname(os.path.abspath(argv[2])), "cells.csv"))
        sys.stdout.write(tables(runs))
        return 0
    if len(argv) == 4 and argv[1] == "figure":
        figure(read_runs(argv[2]), argv[3])
        return 0
    if len(argv) == 4 and argv[1] == "check":
        want = tables(read_runs(argv[2]))
        with open(argv[3]) as f:
            text = f.read()
        if BEGIN not in text or END not in text:
            print(f"{argv[3]}: no generated tables between the markers", file=sys.stderr)
            return 1
        have = text.split(BEGIN, 1)[1].split(END, 1)[0].strip("\n") + "\n"
        if have != want:
            print(f"{argv[3]}: the tables differ from what {argv[2]} gives (run: analyse.py tables {argv[2]})",
                  file=sys.stderr)
            return 1
        print(f"{argv[3]}: tables match {argv[2]}")
        return 0
    print(__doc__, file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
