#!/usr/bin/env python3
"""The reproduction record's data and its generated tables (deploy/experiments/README.md).

  record.py collect NAME SWEEP_DIR     data/NAME/runs.csv and check.csv from a finished sweep folder
  record.py tables [NAME...]           data/NAME/cells.csv, and the README's generated sections rewritten
  record.py walltime SWEEP_DIR...      each sweep's wall time with --engine inprocess (the sum of its runs'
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
from stats import fisher_two_sided, kendall_strata  # noqa: E402

README = os.path.join(HERE, "README.md")
DATA = os.path.join(HERE, "data")
ALPHA = 0.05
HIGH = 0.8  # "most runs": at least 24 of 30 (or 8 of 10), as in readings/README.md
RUN_FIXED = ["seed", "engine", "status", "successful", "disconnected_at"]


# ------------------------------------------------------------------ data

def collect(name, sweep_dir):
    """data/NAME/runs.csv from SWEEP_DIR/results.csv and sweep.json; check.csv copied."""
    import json
    with open(os.path.join(sweep_dir, "sweep.json")) as f:
        plan = json.load(f)
    keys = [k for a in plan["axes"] for k in a["keys"]]
    windowed = [w["column"] for w in plan.get("windows", [])]
    with open(os.path.join(sweep_dir, "results.csv"), newline="") as f:
        results = list(csv.DictReader(f))
    out_dir = os.path.join(DATA, name)
    os.makedirs(out_dir, exist_ok=True)
    columns = keys + RUN_FIXED + windowed
    with open(os.path.join(out_dir, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
        w.writeheader()
        for r in results:
            w.writerow({c: r.get(c, "") for c in columns})
    check = os.path.join(sweep_dir, "check.csv")
    if os.path.exists(check):
        with open(check) as src, open(os.path.join(out_dir, "check.csv"), "w") as dst:
            dst.write(src.read())
    return len(results)


def read_runs(name):
    with open(os.path.join(DATA, name, "runs.csv"), newline="") as f:
        return [r for r in csv.DictReader(f) if r["status"] == "completed"]


def num(r, c):
    v = r.get(c, "")
    return float(v) if v not in ("", None) else None


def values(runs, column, **where):
    out = []
    for r in runs:
        if all(float(r[k]) == v for k, v in where.items()):
            v = num(r, column)
            if v is not None:
                out.append(v)
    return out


def pairs(runs, x, y, **where):
    xs, ys = [], []
    for r in runs:
        if all(float(r[k]) == v for k, v in where.items()):
            v = num(r, y)
            if v is not None:
                xs.append(float(r[x]))
                ys.append(v)
    return xs, ys


def levels(runs, key):
    return sorted({float(r[key]) for r in runs})


def g(v):
    """A value as the tables print it."""
    if v is None:
        return "-"
    if v == int(v) and abs(v) < 1e6:
        return str(int(v))
    return f"{v:.3g}" if abs(v) < 1000 else f"{v:,.0f}"


def pv(p):
    return f"{p:.2g}"


def mean_text(v, spec):
    """The mean of v in the format spec, or "-" when v is empty."""
    return format(sum(v) / len(v), spec) if v else "-"


def mean_sd(v):
    if not v:
        return "-"
    m = sum(v) / len(v)
    if len(v) < 2:
        return f"{m:.2f}"
    sd = math.sqrt(sum((a - m) ** 2 for a in v) / (len(v) - 1))
    return f"{m:.2f} ± {sd:.2f}"


def share(runs, column, **where):
    v = values(runs, column, **where)
    return int(sum(v)), len(v)


# ------------------------------------------------------------------ tests as claims

class Claim:
    """One statement of the thesis, the rule that decides it, and what the data gave."""

    def __init__(self, figure, words, rule, ours, holds):
        self.figure, self.words, self.rule, self.ours, self.holds = figure, words, rule, ours, holds

    def row(self):
        return f"| {self.figure} | {self.words} | {self.rule} | {self.ours} | {'holds' if self.holds else '**no**'} |"


def _strata(runs, x, y, within, where):
    """(x, y) pairs per level of `within` (one stratum when None)."""
    keys = levels(runs, within) if within else [None]
    out = []
    for k in keys:
        w = dict(where)
        if within:
            w[within] = k
        out.append(pairs(runs, x, y, **w))
    return out


NAMES = {"robots": "swarm size", "noise.level": "noise"}


def _rule_words(x, y, within, where):
    cond = ", ".join(f"{k} {g(v)}" for k, v in where.items())
    scope = [f"within each {NAMES.get(within, within)}"] if within else []
    if cond:
        scope.append(cond)
    return f"Kendall tau of {y} against {x}" + (f" ({'; '.join(scope)})" if scope else "")


def _kendall_claim(runs, x, y, sign, within, where):
    """Kendall's test of y against x within strata: (tau, p, runs counted, the rule's words)."""
    st = _strata(runs, x, y, within, where)
    tau, p = kendall_strata(st)
    words = f"{_rule_words(x, y, within, where)} {'> 0' if sign > 0 else '< 0'}"
    return tau, p, sum(len(a) for a, _ in st), words


def trend(runs, x, y, sign, claim_words, figure, within=None, over="", **where):
    """Holds when Kendall's tau of y against x (within strata) has the sign and p < ALPHA.
    `over` names the subset of runs given, when it is one ("over cadence 50-150")."""
    tau, p, n, words = _kendall_claim(runs, x, y, sign, within, where)
    rule = f"{over + ', ' if over else ''}{words}, p < {ALPHA}"
    return Claim(figure, claim_words, rule, f"tau {tau:+.2f}, p {pv(p)}, {n} runs", tau * sign > 0 and p < ALPHA)


def no_trend(runs, x, y, sign, claim_words, figure, within=None, over="", **where):
    """Holds when there is no trend of the sign: not (tau has the sign and p < ALPHA)."""
    tau, p, n, words = _kendall_claim(runs, x, y, sign, within, where)
    rule = f"no {'rise' if sign > 0 else 'fall'}{' ' + over if over else ''}: not ({words} with p < {ALPHA})"
    return Claim(figure, claim_words, rule, f"tau {tau:+.2f}, p {pv(p)}, {n} runs", not (tau * sign > 0 and p < ALPHA))


def verdict(claims):
    held = sum(c.holds for c in claims)
    return "reproduced" if held == len(claims) else "not reproduced" if held == 0 else "partly"


def claims_table(claims):
    lines = ["| figure | the thesis says | holds when | ours | |", "|---|---|---|---|---|"]
    return lines + [c.row() for c in claims]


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

EXPERIMENTS = {
    # name: (sweep file, tables, claims, what the figure group is called in the README)
    "beta": ("beta.yaml", beta_tables, beta_claims, "beta x swarm size (figs. 4.16, 4.18, 4.19, 4.45, 4.46)"),
    "noise": ("noise.yaml", noise_tables, noise_claims, "noise (figs. 4.20, 4.21, 4.22)"),
    "cadence": ("cadence.yaml", cadence_tables, cadence_claims, "cadence (figs. 4.23, 4.24)"),
    "alpha": ("alpha.yaml", alpha_tables, alpha_claims, "alpha x swarm size (figs. 4.5, 4.6, 4.7)"),
    "alpha_size": ("alpha_size.yaml", alpha_size_tables, alpha_size_claims, "alpha = 6 x swarm size (figs. 4.8, 4.9)"),
}


def section(name):
    """The generated Markdown of one experiment, and its claims."""
    file, tables, claims_of, _ = EXPERIMENTS[name]
    runs = read_runs(name)
    claims = claims_of(runs)
    engines = sorted({r["engine"] for r in runs})
    lines = [f"Data: [data/{name}/runs.csv](data/{name}/runs.csv) ({len(runs)} completed runs of `{file}`, "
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
    source = "data/*/runs.csv" if name == "verdicts" else f"data/{name}/runs.csv"
    return f"<!-- record {name}: generated by record.py tables from {source}; do not edit -->"


def end(name):
    return f"<!-- end record {name} -->"


def cells_csv(name):
    runs = read_runs(name)
    file, *_ = EXPERIMENTS[name]
    with open(os.path.join(DATA, name, "runs.csv"), newline="") as f:
        header = next(csv.reader(f))
    keys = header[:header.index("seed")]
    measures = header[header.index("disconnected_at") + 1:]
    groups = {}
    for r in runs:
        groups.setdefault(tuple(r[k] for k in keys), []).append(r)
    lines = [",".join(keys + ["n", "successful"] + [f"{m}_{s}" for m in measures for s in ("mean", "sd")])]
    for key in sorted(groups, key=lambda t: tuple(float(v) for v in t)):
        rs = groups[key]
        row = list(key) + [str(len(rs)), str(sum(int(r["successful"]) for r in rs))]
        for m in measures:
            v = [num(r, m) for r in rs if num(r, m) is not None]
            mean = sum(v) / len(v) if v else None
            sd = math.sqrt(sum((a - mean) ** 2 for a in v) / (len(v) - 1)) if len(v) > 1 else None
            row += [repr(round(mean, 12)) if mean is not None else "", repr(round(sd, 12)) if sd is not None else ""]
        lines.append(",".join(row))
    return "\n".join(lines) + "\n"


def present():
    return [n for n in EXPERIMENTS if os.path.exists(os.path.join(DATA, n, "runs.csv"))]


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


def walltime(dirs):
    import json
    import statistics
    total_floor, total_proc, lines = 0.0, 0.0, []
    for d in dirs:
        with open(os.path.join(d, "results.csv"), newline="") as f:
            res = {r["run_dir"]: float(r["wall_s"]) for r in csv.DictReader(f) if r["wall_s"]}
        ratios = []
        if os.path.exists(os.path.join(d, "check.csv")):
            with open(os.path.join(d, "check.csv"), newline="") as f:
                for c in csv.DictReader(f):
                    with open(os.path.join(d, c["check_dir"], "summary.json")) as g:
                        proc = json.load(g).get("wall_s")
                    if proc and res.get(c["run_dir"]):
                        ratios.append(proc / res[c["run_dir"]])
        floor = sum(res.values())
        ratio = statistics.median(ratios) if ratios else float("nan")
        total_floor += floor
        total_proc += floor * ratio
        lines.append(f"{os.path.basename(os.path.normpath(d))}: {len(res)} runs, inprocess {floor / 60:.1f} min of run time, "
                     f"processes x{ratio:.2f} (median of {len(ratios)} pairs) = {floor * ratio / 60:.1f} min")
    lines.append(f"all: inprocess {total_floor / 3600:.2f} h, processes {total_proc / 3600:.2f} h of run time "
                 "(divide by --jobs for the wall time)")
    return lines


def main(argv):
    if len(argv) >= 3 and argv[1] == "walltime":
        print("\n".join(walltime(argv[2:])))
        return 0
    if len(argv) == 4 and argv[1] == "collect":
        print(f"data/{argv[2]}/runs.csv: {collect(argv[2], argv[3])} runs")
        return 0
    if len(argv) >= 2 and argv[1] in ("tables", "check"):
        with open(README) as f:
            text = f.read()
        new = render(text)
        differ = []
        for name in present():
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
