#!/usr/bin/env python3
"""The reproduction record's data and its generated tables (deploy/experiments/README.md).

  record.py collect NAME SWEEP_DIR [CHECK_DIR...]
                                       data/NAME/runs.csv and check.csv from a finished sweep folder;
                                       check.csv from the cross-check sweeps CHECK_DIR (checks/NAME.yaml)
                                       when given, each run also compared with SWEEP_DIR's of its scenario
  record.py tables [NAME...]           data/NAME/cells.csv, and the README's generated sections rewritten
  record.py walltime SWEEP_DIR[:CHECK_DIR]...
                                       each sweep's wall time with --engine inprocess (the sum of its runs'
                                       wall_s over its --jobs) and with --engine processes, extrapolated
                                       from its cross-checked pairs (the median ratio of swarm run to
                                       swarm_floor of the same run, times the floor's wall)
  record.py check                      exit 1 when a generated section or a cells.csv differs from
                                       what the committed runs.csv give (the default suite runs it)

runs.csv has one row per run: the varied keys, seed, engine, status, the monitor's
`successful`, `disconnected_at`, and every windowed measure of the sweep file
(`windows:`; e.g. connected_final, edge_connectivity_whole). Every number of a
generated section is computed here from runs.csv, and every verdict by the rule
written beside its claim in EXPERIMENTS below (tests: deploy/experiments/stats.py).
"""
import csv
import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from claims import *  # noqa: E402,F401,F403  (the rules and helpers of every claim)
from stats import fisher_two_sided  # noqa: E402

sys.path.insert(0, os.path.join(HERE, "readings"))
from forensics import components  # noqa: E402  (the range graph's components, centre distance <= r, smallest first)

README = os.path.join(HERE, "README.md")
DATA = os.path.join(HERE, "data")
RUN_FIXED = ["seed", "engine", "status", "successful", "disconnected_at"]


# ------------------------------------------------------------------ data

def _metrics_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def _share(rows, test):
    return sum(1 for r in rows if test(r)) / len(rows) if rows else None


def _connected_rows(rows):
    return [r for r in rows if r.get("connected") == "1" and r.get("edge_connectivity", "") != ""]


def derive_brittleness(rows):
    """4.17's "dynamicity": over the samples where the swarm is connected, the share with a bridge
    (edge connectivity 1) and the standard deviation of edge connectivity."""
    c = _connected_rows(rows)
    return {"bridge_share": _share(c, lambda r: float(r["edge_connectivity"]) <= 1),
            "edge_connectivity_sd": sd([float(r["edge_connectivity"]) for r in c])}


def derive_area_bounds(rows):
    """4.56: the share of samples (after step 0) where the area is above the upper estimate or
    below the lower one (the monitor's area_packed, the thesis's appendix B estimate)."""
    low = "area_packed" if rows and "area_packed" in rows[0] else "area_lower"  # its name before 2026-12-18
    rs = [r for r in rows if r["step"] != "0" and r.get("area_upper", "") != "" and r.get(low, "") != ""]
    return {"area_above_upper_share": _share(rs, lambda r: float(r["area"]) > float(r["area_upper"])),
            "area_below_packed_share": _share(rs, lambda r: float(r["area"]) < float(r[low]))}


def derive_lost(run_dir, row):
    """Figs. 4.37-4.41's "which robot gets lost": the robots outside the largest component of the range
    graph at the first split (the monitor's disconnected_at, a multiple of pose_interval), from the
    run's poses.csv and its scenario's comm_range. lost: their ids, space separated; empty without a
    split, or when two components tie for the largest."""
    step = row.get("disconnected_at", "")
    if row.get("status") != "completed" or step == "":
        return {"lost": "", "lost_count": ""}
    import yaml
    with open(os.path.join(run_dir, "scenario.yaml")) as f:
        r = float((yaml.safe_load(f) or {}).get("comm_range", 40))
    points = {}
    with open(os.path.join(run_dir, "poses.csv"), newline="") as f:
        for p in csv.DictReader(f):
            if p["step"] == step and p.get("alive", "1") == "1":
                points[int(p["robot"])] = (float(p["x"]), float(p["y"]))
    if not points:
        raise ValueError(f"{run_dir}: no poses at step {step} (disconnected_at)")
    comps = components(points, r * r)[::-1]  # largest first
    if len(comps) < 2 or len(comps[0]) == len(comps[1]):
        return {"lost": "", "lost_count": "0" if len(comps) < 2 else ""}
    lost = sorted(i for c in comps[1:] for i in c)
    return {"lost": " ".join(str(i) for i in lost), "lost_count": str(len(lost))}


# Per experiment, columns computed from each run's metrics.csv when it is collected (beside the
# sweep's windowed measures): name -> [function(metrics rows) -> {column: value}].
DERIVED = {"beta": [derive_brittleness], "area_estimators": [derive_area_bounds], "area_noise": [derive_area_bounds]}
# The same from the whole run folder: name -> [function(run folder, results row) -> {column: value}].
DERIVED_RUN = {"real_robots_lost": [derive_lost], "real_robots_lost_replication": [derive_lost]}
# Derived columns that are not numbers (no mean in cells.csv).
TEXT_COLUMNS = {"lost"}


def collect(name, sweep_dir, check_dirs=()):
    """data/NAME/runs.csv from SWEEP_DIR/results.csv and sweep.json (and each run's metrics.csv for
    DERIVED columns); check.csv copied."""
    import json
    if os.path.exists(os.path.join(sweep_dir, "generations.csv")):
        return collect_evolution(name, sweep_dir)
    with open(os.path.join(sweep_dir, "sweep.json")) as f:
        plan = json.load(f)
    keys = [k for a in plan["axes"] for k in a["keys"]]
    windowed = [w["column"] for w in plan.get("windows", [])]
    with open(os.path.join(sweep_dir, "results.csv"), newline="") as f:
        results = list(csv.DictReader(f))
    derived = []
    for r in results:
        extra = {}
        metrics = os.path.join(sweep_dir, r["run_dir"], "metrics.csv")
        for fn in DERIVED.get(name, []):
            if r.get("status") == "completed" and os.path.exists(metrics):
                extra.update({k: ("" if v is None else repr(round(v, 12))) for k, v in fn(_metrics_rows(metrics)).items()})
            else:
                extra.update({k: "" for k in fn([]).keys()})
        for fn in DERIVED_RUN.get(name, []):
            extra.update(fn(os.path.join(sweep_dir, r["run_dir"]), r))
        r.update(extra)
        derived = list(extra) if extra else derived
    out_dir = os.path.join(DATA, name)
    os.makedirs(out_dir, exist_ok=True)
    columns = keys + RUN_FIXED + windowed + derived
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
        w.writeheader()
        for r in results:
            w.writerow({c: r.get(c, "") for c in columns})
    check = os.path.join(sweep_dir, "check.csv")
    if os.path.exists(check):
        with open(check) as src, open(os.path.join(out_dir, "check.csv"), "w") as dst:
            dst.write(src.read())
    if check_dirs:
        write_checks(out_dir, sweep_dir, results, check_dirs)
    return len(results)


def collect_evolution(name, evolve_dir):
    """data/NAME/runs.csv from a `swarm evolve` folder: one row per generation of generations.csv
    (the genome itself left out), with the fixed columns (seed: the GA's seed; successful empty)."""
    import json
    with open(os.path.join(evolve_dir, "evolve.json")) as f:
        plan = json.load(f)
    seed, engine = plan.get("seed", ""), plan.get("engine", "processes")  # no engine: before inprocess existed
    with open(os.path.join(evolve_dir, "generations.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    measures = [c for c in rows[0] if c not in ("generation", "best_genome")] if rows else []
    out_dir = os.path.join(DATA, name)
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["generation"] + RUN_FIXED + measures)
        for r in rows:
            w.writerow([r["generation"], seed, engine, "completed", "", ""] + [r[m] for m in measures])
    return len(rows)


def write_checks(out_dir, sweep_dir, results, check_dirs):
    """data/NAME/check.csv from cross-check sweeps (checks/NAME.yaml run with --engine inprocess):
    each of their in-process runs against its multi-process twin (their check.csv), and against the
    main sweep's run of the same scenario (scenario.yaml byte for byte equal), metrics.csv and
    poses.csv compared byte for byte."""
    import filecmp
    by_scenario = {}
    for r in results:
        path = os.path.join(sweep_dir, r["run_dir"], "scenario.yaml")
        if os.path.exists(path):
            with open(path) as f:
                by_scenario[f.read()] = r["run_dir"]
    rows = []
    for d in check_dirs:
        with open(os.path.join(d, "check.csv"), newline="") as f:
            for c in csv.DictReader(f):
                with open(os.path.join(d, c["run_dir"], "scenario.yaml")) as g:
                    main = by_scenario.get(g.read())
                same = main is not None and all(
                    filecmp.cmp(os.path.join(d, c["run_dir"], n), os.path.join(sweep_dir, main, n), shallow=False)
                    for n in ("metrics.csv", "poses.csv"))
                rows.append([c["cell"], c["seed"], main or "", os.path.join(os.path.basename(os.path.normpath(d)),
                                                                          c["check_dir"]),
                             c["metrics_identical"], c["poses_identical"], int(same)])
    with open(os.path.join(out_dir, "check.csv"), "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["cell", "seed", "run_dir", "check_dir", "metrics_identical", "poses_identical", "main_run_identical"])
        w.writerows(rows)


def read_runs(name):
    with open(os.path.join(DATA, name, "runs.csv"), newline="") as f:
        return [r for r in csv.DictReader(f) if r["status"] == "completed"]


# ------------------------------------------------------------------ beta (figs. 4.16, 4.18, 4.19, 4.45, 4.46)

def beta_claims(runs):
    sizes = levels(runs, "robots")
    out = []
    out.append(trend(runs, "beta", "edge_connectivity_whole", +1, "edge connectivity rises with beta", "4.16", within="robots"))
    high = [r for r in runs if float(r["beta"]) >= 10]
    out.append(no_trend(high, "beta", "edge_connectivity_whole", +1, "connectivity levels out at beta between 5 and 10",
                        "4.16", within="robots", over="over beta 10, 20, 40"))
    spread = []
    for b in (2, 3, 4, 5):
        ms = [sum(v) / len(v) for v in (values(runs, "edge_connectivity_whole", beta=b, robots=n) for n in sizes if n >= 10) if v]
        if ms:
            spread.append((b, max(ms) / min(ms) if min(ms) > 0 else float("inf")))
    out.append(Claim("4.16", "connectivity nearly constant against swarm size",
                     "at beta 2-5, the largest cell mean over sizes 10-100 at most 1.25 x the smallest",
                     ", ".join(f"beta {b}: {s:.2f}" for b, s in spread), bool(spread) and all(s <= 1.25 for _, s in spread)))
    k1, n1 = share(runs, "connected_final", beta=1)
    k2, n2 = share(runs, "connected_final", beta=2)
    p12 = fisher_two_sided(k1, n1, k2, n2) if n1 and n2 else 1.0
    out.append(Claim("4.18", "beta = 1 is insufficient for reliable coherence",
                     f"beta 1 connected at the end in under half its runs and below beta 2 (Fisher p < {ALPHA})",
                     f"beta 1: {k1}/{n1}, beta 2: {k2}/{n2}, p {pv(p12)}",
                     n1 > 0 and n2 > 0 and k1 < n1 / 2 and k1 / n1 < k2 / n2 and p12 < ALPHA))
    out.append(Claim("4.18", "beta = 2 is already very good: most runs end connected",
                     f"beta 2 connected at the end in at least {HIGH:.0%} of its runs (all sizes)",
                     f"{k2}/{n2}", n2 > 0 and k2 >= HIGH * n2))
    brittle = [r for r in runs if float(r["beta"]) >= 2]
    out.append(trend(brittle, "robots", "bridge_share", -1,
                     "smaller swarms are more dynamic and so more brittle (fewer of their samples 2-edge-connected)",
                     "4.16, 4.17", within="beta",
                     over="beta 2-40; bridge_share = share of the connected samples with edge connectivity 1"))
    out.append(trend(runs, "beta", "forward_whole", -1, "the forward share falls with beta", "4.19", within="robots"))
    out.append(trend(runs, "beta", "turn_whole", +1, "the turning share rises with beta", "4.19", within="robots"))
    out.append(trend(runs, "beta", "area_whole", -1, "the area falls as beta rises", "4.45", within="robots"))
    out.append(trend(runs, "robots", "area_whole", +1, "the area grows with swarm size", "4.45", within="beta"))
    out.append(trend(runs, "robots", "area_per_robot_whole", -1, "the area per robot falls with swarm size", "4.46",
                     within="beta"))
    return out


def beta_tables(runs):
    betas = levels(runs, "beta")
    sizes = levels(runs, "robots")
    lines = ["Connected at the end (the thesis's success) / the monitor's `successful`, of the runs per cell:", "",
             "| beta | " + " | ".join(f"{g(n)} robots" for n in sizes) + " |",
             "|---|" + "---|" * len(sizes)]
    for b in betas:
        cells = []
        for n in sizes:
            k, m = share(runs, "connected_final", beta=b, robots=n)
            s, _ = share(runs, "successful", beta=b, robots=n)
            cells.append(f"{k}/{m} / {s}")
        lines.append(f"| {g(b)} | " + " | ".join(cells) + " |")
    lines += ["", "Edge connectivity averaged over the whole run (mean ± sd over the runs):", "",
              "| beta | " + " | ".join(f"{g(n)} robots" for n in sizes) + " |", "|---|" + "---|" * len(sizes)]
    for b in betas:
        lines.append(f"| {g(b)} | " + " | ".join(mean_sd(values(runs, "edge_connectivity_whole", beta=b, robots=n)) for n in sizes) + " |")
    lines += ["", "Forward and turning shares, area and area per robot (whole run; mean over all sizes):", "",
              "| beta | forward | turn | area per robot, " + " / ".join(g(n) for n in sizes) + " robots |", "|---|---|---|---|"]
    for b in betas:
        f = values(runs, "forward_whole", beta=b)
        t = values(runs, "turn_whole", beta=b)
        apr = []
        for n in sizes:
            v = values(runs, "area_per_robot_whole", beta=b, robots=n)
            apr.append(mean_text(v, ",.0f"))
        lines.append(f"| {g(b)} | {mean_text(f, '.2f')} | {mean_text(t, '.2f')} | {' / '.join(apr)} |")
    return lines


# ------------------------------------------------------------------ noise (figs. 4.20, 4.21, 4.22)

def noise_claims(runs):
    noises = levels(runs, "noise.level")
    out = []
    out.append(trend(runs, "noise.level", "edge_connectivity_whole", -1, "connectivity drops with noise, clearly at beta 5",
                     "4.20", beta=5))
    out.append(no_trend(runs, "noise.level", "edge_connectivity_whole", -1, "the drop is hardly noticeable at beta 2", "4.20",
                        beta=2))
    for b in (2, 5):
        k0, n0 = share(runs, "connected_final", beta=b, **{"noise.level": 0.0})
        cells, lowest = [], None
        for x in noises:
            k, n = share(runs, "connected_final", beta=b, **{"noise.level": x})
            cells.append(f"{g(100 * x)} %: {k}/{n}")
            if x > 0 and n and n0 and k / n < k0 / n0:
                p = fisher_two_sided(k, n, k0, n0)
                lowest = p if lowest is None else min(lowest, p)
        holds = n0 > 0 and k0 >= HIGH * n0 and (lowest is None or lowest >= ALPHA)
        out.append(Claim("4.21", f"no difference in the proportion of success with noise (beta {b})",
                         f"beta {b} without noise connected at the end in at least {HIGH:.0%}, and no noisy cell below it "
                         f"with Fisher p < {ALPHA}", ", ".join(cells) + (f"; lowest p {pv(lowest)}" if lowest is not None else ""),
                         holds))
    for b in (2, 5):
        out.append(trend(runs, "noise.level", "forward_whole", -1, f"the forward share falls with noise (beta {b})", "4.22", beta=b))
        out.append(trend(runs, "noise.level", "turn_whole", +1, f"the turning share rises with noise (beta {b})", "4.22", beta=b))
    return out


def noise_tables(runs):
    noises = levels(runs, "noise.level")
    betas = levels(runs, "beta")
    lines = ["| noise (radio, IR, actuators) | " + " | ".join(
        f"beta {g(b)}: connected at end / successful; edge connectivity; forward" for b in betas) + " |",
        "|---|" + "---|" * len(betas)]
    for x in noises:
        cells = []
        for b in betas:
            w = {"beta": b, "noise.level": x}
            k, n = share(runs, "connected_final", **w)
            s, _ = share(runs, "successful", **w)
            f = values(runs, "forward_whole", **w)
            cells.append(f"{k}/{n} / {s}; {mean_sd(values(runs, 'edge_connectivity_whole', **w))}; {mean_text(f, '.2f')}")
        lines.append(f"| {g(100 * x)} % | " + " | ".join(cells) + " |")
    return lines


# ------------------------------------------------------------------ alpha (figs. 4.5-4.9)

def successful_only(runs):
    """The thesis's alpha figures show "only results of successful runs" (ch. 4.2): connected at the end."""
    return [r for r in runs if r.get("connected_final") == "1"]


def alpha_claims(runs):
    ok = successful_only(runs)
    out = [trend(ok, "robots", "edge_connectivity_whole", -1, "connectivity drops from 20 to 60 robots (successful runs)",
                 "4.5", within="alpha"),
           trend(ok, "alpha", "area_per_robot_whole", -1, "a higher alpha packs the swarm closer (successful runs)", "4.6",
                 within="robots")]
    k20, n20 = share(runs, "connected_final", robots=20)
    k60, n60 = share(runs, "connected_final", robots=60)
    p = fisher_two_sided(k20, n20, k60, n60) if n20 and n60 else 1.0
    out.append(Claim("4.7", "the share of finished runs is apparently independent of swarm size",
                     f"20 and 60 robots (all alphas) not different by Fisher's test (p >= {ALPHA})",
                     f"20: {k20}/{n20}, 60: {k60}/{n60}, p {pv(p)}", p >= ALPHA))
    hi = [r for r in runs if float(r["alpha"]) >= 6]
    k, n = share(hi, "connected_final")
    out.append(Claim("4.7", "coherence is more or less maintained for alpha = 6 or above",
                     "alpha >= 6: at least half of the runs connected at the end", f"{k}/{n}", n > 0 and k >= n / 2))
    return out


def alpha_tables(runs):
    alphas, sizes = levels(runs, "alpha"), levels(runs, "robots")
    ok = successful_only(runs)
    lines = ["| alpha | " + " | ".join(f"{g(n)} robots: connected at end; edge connectivity; area per robot (successful runs)"
                                      for n in sizes) + " |", "|---|" + "---|" * len(sizes)]
    for a in alphas:
        cells = []
        for n in sizes:
            k, m = share(runs, "connected_final", alpha=a, robots=n)
            apr = values(ok, "area_per_robot_whole", alpha=a, robots=n)
            cells.append(f"{k}/{m}; {mean_sd(values(ok, 'edge_connectivity_whole', alpha=a, robots=n))}; "
                         f"{mean_text(apr, ',.0f')}")
        lines.append(f"| {g(a)} | " + " | ".join(cells) + " |")
    return lines


def alpha_size_claims(runs):
    ok = successful_only(runs)
    return [trend(ok, "robots", "edge_connectivity_whole", -1, "at alpha 6 connectivity falls as the swarm grows", "4.8"),
            trend(ok, "robots", "area_per_robot_whole", -1, "the area per robot decreases (slightly) with size", "4.9")]


def alpha_size_tables(runs):
    ok = successful_only(runs)
    lines = ["| robots | connected at the end | edge connectivity (successful runs) | area per robot (successful runs) |",
             "|---|---|---|---|"]
    for n in levels(runs, "robots"):
        k, m = share(runs, "connected_final", robots=n)
        apr = values(ok, "area_per_robot_whole", robots=n)
        lines.append(f"| {g(n)} | {k}/{m} | {mean_sd(values(ok, 'edge_connectivity_whole', robots=n))} | "
                     f"{mean_text(apr, ',.0f')} |")
    return lines


# ------------------------------------------------------------------ cadence (figs. 4.23, 4.24)

def cadence_claims(runs):
    up = [r for r in runs if float(r["cadence"]) <= 150]
    at = [r for r in runs if float(r["cadence"]) in (150, 200)]
    late = [r for r in runs if float(r["cadence"]) >= 200]
    c1 = trend(up, "cadence", "edge_connectivity_whole", +1, "connectivity rises with the cadence up to 150", "4.23",
               within="beta", over="over cadence 50-150")
    c2 = trend(at, "cadence", "edge_connectivity_whole", -1, "then drops suddenly at 200, for every beta", "4.23",
               within="beta", over="between cadence 150 and 200")
    c3 = trend(up, "cadence", "forward_whole", +1, "the forward share rises with the cadence", "4.24", within="beta",
               over="over cadence 50-150")
    c4 = no_trend(late, "cadence", "forward_whole", +1, "then reaches a plateau where connectivity drops", "4.24",
                  within="beta", over="over cadence 200-300")
    return [c1, c2, c3, c4]


def cadence_tables(runs):
    betas = levels(runs, "beta")
    lines = ["| cadence | " + " | ".join(f"beta {g(b)}: connected at end; edge connectivity; forward" for b in betas) + " |",
             "|---|" + "---|" * len(betas)]
    for c in levels(runs, "cadence"):
        cells = []
        for b in betas:
            k, m = share(runs, "connected_final", beta=b, cadence=c)
            f = values(runs, "forward_whole", beta=b, cadence=c)
            cells.append(f"{k}/{m}; {mean_sd(values(runs, 'edge_connectivity_whole', beta=b, cadence=c))}; "
                         f"{mean_text(f, '.2f')}")
        lines.append(f"| {g(c)} | " + " | ".join(cells) + " |")
    return lines


# ------------------------------------------------------------------ the record

from record_ch4 import (area_estimators_claims, area_estimators_tables, area_noise_claims,  # noqa: E402
                        area_noise_tables, localisation_claims, localisation_noise_claims, localisation_noise_tables,
                        localisation_tables, real_robots_claims, real_robots_tables, real_robots_turn_claims,
                        real_robots_turn_tables, real_robots_lost_claims, real_robots_lost_tables, transition_claims, transition_tables, area_vs_noise_claims,
                        area_vs_noise_tables, area_vs_cadence_claims, area_vs_cadence_tables)
from record_ch5 import (taxis_claims, taxis_noise_claims, taxis_noise_tables, taxis_obstacles_claims,  # noqa: E402
                        taxis_obstacles_tables, taxis_tables)
import record_ch6 as ch6  # noqa: E402

EXPERIMENTS = {
    # name: (sweep file, tables, claims, what the figure group is called in the README)
    "beta": ("beta.yaml", beta_tables, beta_claims, "beta x swarm size (figs. 4.16-4.19, 4.45, 4.46)"),
    "noise": ("noise.yaml", noise_tables, noise_claims, "noise (figs. 4.20, 4.21, 4.22)"),
    "cadence": ("cadence.yaml", cadence_tables, cadence_claims, "cadence (figs. 4.23, 4.24)"),
    "alpha": ("alpha.yaml", alpha_tables, alpha_claims, "alpha x swarm size (figs. 4.5, 4.6, 4.7)"),
    "alpha_size": ("alpha_size.yaml", alpha_size_tables, alpha_size_claims, "alpha = 6 x swarm size (figs. 4.8, 4.9)"),
    # Figure groups drawn from another experiment's runs: a fifth element names its data folder.
    "area_vs_noise": ("noise.yaml", area_vs_noise_tables, area_vs_noise_claims, "area x noise (fig. 4.47)", "noise"),
    "area_vs_cadence": ("cadence.yaml", area_vs_cadence_tables, area_vs_cadence_claims, "area x cadence (fig. 4.48)",
                        "cadence"),
    "real_robots": ("real_robots.yaml", real_robots_tables, lambda runs: real_robots_claims(runs, read_runs("beta")),
                    "the real-robot chapter, emulated (figs. 4.26-4.36, 4.49-4.51)"),
    "real_robots_lost": ("real_robots.yaml", real_robots_lost_tables, real_robots_lost_claims,
                         "the real robots' differential loss (figs. 4.37-4.41)"),
    "real_robots_lost_replication": ("real_robots_lost_replication.yaml",
                                     lambda runs: real_robots_lost_tables(runs, fixed=7),
                                     lambda runs: real_robots_lost_claims(runs, fixed=7),
                                     "the real robots' differential loss, fresh seeds (figs. 4.37-4.41)"),
    "real_robots_turn": ("real_robots_turn.yaml", real_robots_turn_tables, real_robots_turn_claims,
                         "the real robots' turning speed (ch. 4.3.4's hypothesis)"),
    "transition": ("transition.py", transition_tables, transition_claims,
                   "the beta transition 1 -> 20 -> 1 during a run (figs. 4.43, 4.44)"),
    "area_estimators": ("area_estimators.yaml", area_estimators_tables, area_estimators_claims,
                        "area estimators x swarm size and beta (figs. 4.53-4.56)"),
    "area_noise": ("area_noise.yaml", area_noise_tables, area_noise_claims, "area estimators x noise (fig. 4.57)"),
    "localisation": ("localisation.yaml", localisation_tables, localisation_claims,
                     "spatial selection x swarm size and beta (figs. 4.58-4.61)"),
    "localisation_noise": ("localisation_noise.yaml", localisation_noise_tables, localisation_noise_claims,
                           "spatial selection x noise (figs. 4.62, 4.63)"),
    "taxis": ("taxis.yaml", taxis_tables, taxis_claims, "taxis x beta and swarm size (figs. 5.7, 5.8, 5.12, 5.13)"),
    "taxis_obstacles": ("taxis_obstacles.yaml", taxis_obstacles_tables,
                        lambda runs: taxis_obstacles_claims(runs, read_runs("taxis")),
                        "taxis through obstacles (figs. 5.9-5.14)"),
    "taxis_noise": ("taxis_noise.yaml", taxis_noise_tables, taxis_noise_claims, "taxis x noise, two steps (figs. 5.15-5.20)"),
    "concentric": ("concentric.yaml", ch6.concentric_tables, ch6.concentric_claims,
                   "concentric segregation, two groups (figs. 6.8, 6.9)"),
    "concentric_noise": ("concentric_noise.yaml", ch6.concentric_noise_tables, ch6.concentric_noise_claims,
                         "concentric segregation, two groups, x noise (fig. 6.10)"),
    "concentric3": ("concentric3.yaml", ch6.concentric3_tables, ch6.concentric3_claims,
                    "concentric segregation, three groups (figs. 6.11, 6.12)"),
    "concentric3_noise": ("concentric3_noise.yaml", ch6.concentric3_noise_tables, ch6.concentric3_noise_claims,
                          "concentric segregation, three groups, x noise (fig. 6.13)"),
    "radial": ("radial.yaml", ch6.radial_tables, ch6.radial_claims, "radial segregation (figs. 6.15, 6.18)"),
    "radial_size": ("radial_size.yaml", ch6.radial_size_tables,
                    lambda runs: ch6.radial_size_claims(runs, read_runs("radial")),
                    "radial segregation x swarm size (figs. 6.16, 6.19)"),
    "radial_noise": ("radial_noise.yaml", ch6.radial_noise_tables, ch6.radial_noise_claims,
                     "radial segregation x noise (figs. 6.17, 6.20)"),
    "axis": ("axis.yaml", ch6.axis_tables, ch6.axis_claims, "axis formation x speed ratio, N = 20 (figs. 6.32-6.35)"),
    "axis60": ("axis60.yaml", ch6.axis60_tables, lambda runs: ch6.axis60_claims(runs, read_runs("axis")),
               "axis formation x speed ratio, N = 60 (figs. 6.32-6.34)"),
    "axis_size_beta": ("axis_size_beta.yaml", ch6.axis_size_beta_tables, ch6.axis_size_beta_claims,
                       "axis formation x swarm size and beta (figs. 6.25-6.31)"),
    "axis_noise": ("axis_noise.yaml", ch6.axis_noise_tables, ch6.axis_noise_claims,
                   "axis formation x noise (figs. 6.36-6.39)"),
    "evolution": ("evolution/evolve.yaml", ch6.evolution_tables, ch6.evolution_claims,
                  "evolution, reduced (fig. 6.42)"),
    "evolution_p90": ("evolution/evolve_p90.yaml", ch6.evolution_tables, ch6.evolution_claims,
                      "evolution at the thesis's population, 50 generations (fig. 6.42)"),
}


def section(name):
    """The generated Markdown of one experiment, and its claims."""
    file, tables, claims_of = EXPERIMENTS[name][:3]
    data = data_of(name)
    runs = read_runs(data)
    claims = claims_of(runs)
    engines = sorted({r["engine"] for r in runs})
    lines = [f"Data: [data/{data}/runs.csv](data/{data}/runs.csv) ({len(runs)} completed runs of `{file}`, "
             f"engine {', '.join(engines)}).", ""]
    lines += tables(runs)
    lines += ["", f"Claims, each decided by the rule beside it (verdict: **{verdict(claims)}**):", ""]
    lines += claims_table(claims)
    return "\n".join(lines) + "\n", claims


def verdict_table(names):
    if not names:
        return "No experiment has committed data yet.\n"
    lines = ["| figure group | claims holding | verdict |", "|---|---|---|"]
    for name in names:
        _, claims = section(name)
        lines.append(f"| {EXPERIMENTS[name][3]} | {sum(c.holds for c in claims)} of {len(claims)} | {verdict(claims)} |")
    return "\n".join(lines) + "\n"


def begin(name):
    source = "data/*/runs.csv" if name == "verdicts" else f"data/{data_of(name)}/runs.csv"
    return f"<!-- record {name}: generated by record.py tables from {source}; do not edit -->"


def end(name):
    return f"<!-- end record {name} -->"


def _order(v):
    """A cell key's sort order: numbers as numbers, before text (labels, lists as written)."""
    try:
        return (0, float(v), "")
    except ValueError:
        return (1, 0.0, v)


def cells_csv(name):
    runs = read_runs(name)
    file, *_ = EXPERIMENTS[name]
    with open(os.path.join(DATA, name, "runs.csv"), newline="") as f:
        header = next(csv.reader(f))
    keys = header[:header.index("seed")]
    measures = [m for m in header[header.index("disconnected_at") + 1:] if m not in TEXT_COLUMNS]
    groups = {}
    for r in runs:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    import io
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    w.writerow(keys + ["n", "successful"] + [f"{m}_{s}" for m in measures for s in ("mean", "sd")])
    for key in sorted(groups, key=lambda t: tuple(_order(v) for v in t)):
        rs = groups[key]
        row = list(key) + [str(len(rs)), str(sum(int(r["successful"]) for r in rs if r["successful"] != ""))]
        for m in measures:
            v = [num(r, m) for r in rs if num(r, m) is not None]
            m_, s_ = mean(v), sd(v)
            row += [repr(round(m_, 12)) if m_ is not None else "", repr(round(s_, 12)) if s_ is not None else ""]
        w.writerow(row)
    return out.getvalue()


def data_of(name):
    """The data folder of an experiment: its own, or the one its fifth element names."""
    e = EXPERIMENTS[name]
    return e[4] if len(e) > 4 else name


def present():
    """The experiments whose data is committed (and whose claims' other data, if any, too)."""
    return [n for n in EXPERIMENTS if os.path.exists(os.path.join(DATA, data_of(n), "runs.csv"))]


def own_data():
    return [n for n in present() if data_of(n) == n]


def render(readme_text):
    out = readme_text
    names = present()
    parts = {n: section(n)[0] for n in names}
    parts["verdicts"] = verdict_table(names)
    for name, text in parts.items():
        b, e = begin(name), end(name)
        if b not in out or e not in out:
            raise SystemExit(f"record.py: {README}: no section markers for '{name}' ({b})")
        head, rest = out.split(b, 1)
        out = head + b + "\n" + text + e + rest.split(e, 1)[1]
    return out


def _wall_s(d):
    with open(os.path.join(d, "results.csv"), newline="") as f:
        return {r["run_dir"]: float(r["wall_s"]) for r in csv.DictReader(f) if r["wall_s"]}


def _ratios(d):
    """swarm run's wall over swarm_floor's for each cross-checked pair of sweep folder d."""
    import json
    res, ratios = _wall_s(d), []
    if os.path.exists(os.path.join(d, "check.csv")):
        with open(os.path.join(d, "check.csv"), newline="") as f:
            for c in csv.DictReader(f):
                with open(os.path.join(d, c["check_dir"], "summary.json")) as g:
                    proc = json.load(g).get("wall_s")
                if proc and res.get(c["run_dir"]):
                    ratios.append(proc / res[c["run_dir"]])
    return ratios


def walltime(dirs):
    """DIR or DIR:CHECK_DIR (the ratio taken from the cross-check sweep CHECK_DIR)."""
    import statistics
    total_floor, total_proc, lines, pooled = 0.0, 0.0, [], []
    for arg in dirs:
        d, _, check = arg.partition(":")
        floor = sum(_wall_s(d).values())
        ratios = _ratios(check or d)
        pooled += ratios
        ratio = statistics.median(ratios) if ratios else float("nan")
        total_floor += floor
        total_proc += floor * ratio
        lines.append(f"{os.path.basename(os.path.normpath(d))}: {len(_wall_s(d))} runs, inprocess {floor / 60:.1f} min of run "
                     f"time, processes x{ratio:.2f} (median of {len(ratios)} pairs) = {floor * ratio / 60:.1f} min")
    lines.append(f"all: inprocess {total_floor / 3600:.2f} h, processes {total_proc / 3600:.2f} h of run time "
                 "(divide by --jobs for the wall time)")
    if pooled:
        q = sorted(pooled)
        med = statistics.median(q)
        lines.append(f"pooled: processes / inprocess median x{med:.2f} over {len(q)} pairs (quartiles x{q[len(q) // 4]:.2f}"
                     f"-x{q[(3 * len(q)) // 4]:.2f}): processes {total_floor * med / 3600:.2f} h of run time")
    return lines


def main(argv):
    if len(argv) >= 3 and argv[1] == "walltime":
        print("\n".join(walltime(argv[2:])))
        return 0
    if len(argv) >= 4 and argv[1] == "collect":
        print(f"data/{argv[2]}/runs.csv: {collect(argv[2], argv[3], argv[4:])} runs")
        return 0
    if len(argv) >= 2 and argv[1] in ("tables", "check"):
        with open(README) as f:
            text = f.read()
        new = render(text)
        differ = []
        for name in own_data():
            path = os.path.join(DATA, name, "cells.csv")
            want = cells_csv(name)
            have = open(path).read() if os.path.exists(path) else ""
            if have != want:
                differ.append(path)
                if argv[1] == "tables":
                    with open(path, "w") as f:
                        f.write(want)
        if new != text:
            differ.append(README)
            if argv[1] == "tables":
                with open(README, "w") as f:
                    f.write(new)
        if argv[1] == "check" and differ:
            print("record.py: generated from runs.csv, these differ from what is committed: " + ", ".join(differ)
                  + " (run: deploy/experiments/record.py tables)")
            return 1
        print(("rewrote: " + ", ".join(differ)) if differ else "up to date: the generated sections and cells.csv are what runs.csv gives")
        return 0
    print(__doc__)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
