"""The claims and tables of chapter 6's figure groups (segregation, axis formation), for record.py.

As the thesis does for this chapter ("all values are recorded only for successful
runs"), the measures count the runs connected at the end; success counts all.
Segregation is the mean of the last 10 samples (`last:10`), radial segregation
also over its first 10 samples (`over_first:10`: 1 is the unsegregated start),
the axial ratio the second half of the run. Each rule below was written before its
sweep's results were seen.
"""
import json

from claims import (MIN_RUNS, Claim, below, beyond, cell_table, connected_only, fewer, levels, matches, mean,
                    no_difference, no_trend, ordered, paired_counts, trend, values, with_column, g, pv, ALPHA)
from stats import sign_test


def _second(key, i):
    """The i-th value of a list key as written in runs.csv ("[7, 3, 1]")."""
    return lambda r: float(json.loads(r[key])[i])


def _diff(a, b):
    def f(r):
        va, vb = r.get(a, ""), r.get(b, "")
        return float(va) - float(vb) if va not in ("", None) and vb not in ("", None) else None
    return f


def _cells_order(runs, keys, columns):
    """[(cell name, [mean of each column over the cell's runs connected at the end])] for every
    combination of the keys' levels among all runs: a cell without a connected run has None means
    (so a rule over "every cell" fails on it rather than skipping it)."""
    import itertools
    out = []
    for combo in itertools.product(*(levels(runs, k) for k in keys)):
        where = dict(zip(keys, combo))
        rs = [r for r in runs if matches(r, where)]
        if rs:
            ok = connected_only(rs)
            out.append((" ".join(f"{k} {v if isinstance(v, str) else g(v)}" for k, v in where.items()),
                        [mean(values(ok, c)) for c in columns]))
    return out


# ------------------------------------------------------------------ concentric, two groups (6.8-6.10)

def _groups(runs, beta_name, connected=True):
    """Runs (those connected at the end, unless connected is False) with the second group's beta as
    `beta_name` and the gap, group 1's distance to the centroid minus group 0's."""
    rs = with_column(connected_only(runs) if connected else runs, beta_name, _second("group_betas", 1))
    return with_column(rs, "gap", _diff("group1_distance_last10", "group0_distance_last10"))


def _two(runs, connected=True):
    return _groups(runs, "low_beta", connected)


def concentric_claims(runs):
    ok = _two(runs)
    return [below(ok, "group0_distance_last10", "group1_distance_last10",
                  "the beta-7 group ends nearer the centre of mass (n = 60)", "6.8", over="connected at the end",
                  robots=60.0),
            trend(ok, "low_beta", "gap", -1, "the difference levels down as the betas get closer (n = 60)", "6.8",
                  over="gap = group 1's distance minus group 0's, connected at the end", robots=60.0),
            ordered(_cells_order(_two(runs, False), ["robots", "low_beta"],
                                 ["group0_distance_last10", "group1_distance_last10"]),
                    "the difference is observable over the whole parameter space", "6.9",
                    "in every cell (size x lower beta), group 0's mean distance below group 1's")]


def concentric_tables(runs):
    rs = with_column(runs, "low_beta", _second("group_betas", 1))
    return cell_table(rs, ["robots", "low_beta"], ["group0_distance_last10", "group1_distance_last10",
                                                   "swarm_distance_last10"],
                      ["group 0 (beta 7)", "group 1 (the lower beta)", "whole swarm"])


def concentric_noise_claims(runs):
    ok = connected_only(runs)  # group_betas is fixed here ([7, 1]): no lower beta to derive
    return [ordered(_cells_order(runs, ["noise.level"], ["group0_distance_last10", "group1_distance_last10"]),
                    "the influence of noise on the segregation is limited (n = 60)", "6.10",
                    "at every noise level, group 0's mean distance below group 1's (connected at the end)"),
            below(ok, "group0_distance_last10", "group1_distance_last10", "... in the runs, over every noise level",
                  "6.10", over="connected at the end")]


def concentric_noise_tables(runs):
    return cell_table(runs, ["noise.level"], ["group0_distance_last10", "group1_distance_last10"],
                      ["group 0 (beta 7)", "group 1 (beta 1)"])


# ------------------------------------------------------------------ concentric, three groups (6.11-6.13)

def _three(runs, connected=True):
    return _groups(runs, "mid_beta", connected)


def concentric3_claims(runs):
    ok = _three(runs)
    cols = ["group0_distance_last10", "group1_distance_last10", "group2_distance_last10"]
    return [below(ok, cols[0], cols[1], "group 0 (beta 7) nearer than the intermediate group", "6.11",
                  over="connected at the end", robots=20.0),
            below(ok, cols[1], cols[2], "the intermediate group nearer than group 2 (beta 1)", "6.11",
                  over="connected at the end", robots=20.0),
            trend(ok, "mid_beta", "gap", +1, "the difference between the intermediate and the beta-7 group levels down",
                  "6.11", over="gap = group 1's distance minus group 0's, connected at the end", robots=20.0),
            ordered(_cells_order(_three(runs, False), ["robots", "mid_beta"], cols),
                    "the order is independent of swarm size", "6.12",
                    "in every cell (size x middle beta), mean distances group 0 < group 1 < group 2")]


def concentric3_tables(runs):
    rs = with_column(runs, "mid_beta", _second("group_betas", 1))
    return cell_table(rs, ["robots", "mid_beta"], ["group0_distance_last10", "group1_distance_last10",
                                                   "group2_distance_last10"],
                      ["group 0 (beta 7)", "group 1 (the middle beta)", "group 2 (beta 1)"])


def concentric3_noise_claims(runs):
    cols = ["group0_distance_last10", "group1_distance_last10", "group2_distance_last10"]
    return [ordered(_cells_order(runs, ["noise.level"], cols), "with noise, on average the general character is conserved",
                    "6.13", "at every noise level, mean distances group 0 < group 1 < group 2 (connected at the end)")]


def concentric3_noise_tables(runs):
    return cell_table(runs, ["noise.level"], ["group0_distance_last10", "group1_distance_last10",
                                              "group2_distance_last10"],
                      ["group 0 (beta 7)", "group 1 (beta 3)", "group 2 (beta 1)"])


# ------------------------------------------------------------------ radial (6.15-6.20)

PAIRS = ["0_1", "1_2", "0_2"]


def _radial(runs):
    return with_column(connected_only(runs), "pref_beta", _second("radial_betas", 1))


def _above_start(runs, column, claim_words, figure, over):
    return beyond(runs, column, 1.0, claim_words, figure, over, note=" (the last sample above the first 10's mean)")


def radial_claims(runs):
    ok = _radial(runs)
    a = [r for r in ok if r["radial_preset"] == "topology_a"]
    b = [r for r in ok if r["radial_preset"] == "topology_b"]
    return [_above_start(a, "mindist_0_1_over_first10", "topology A: distances between groups differ from the "
                         "non-segregated case", "6.15", "topology A, pair 0-1, connected at the end"),
            _similar_pairs(a),
            trend(a, "pref_beta", "mindist_0_1_over_first10", -1,
                  "topology A: the segregation diminishes toward the default as the intermediate beta rises", "6.15",
                  over="topology A, connected at the end"),
            below(b, "mindist_0_1_last10", "mindist_0_2_last10", "topology B: pair 0-2 farther apart than pair 0-1",
                  "6.18", over="topology B, connected at the end"),
            below(b, "mindist_1_2_last10", "mindist_0_2_last10", "topology B: pair 0-2 farther apart than pair 1-2",
                  "6.18", over="topology B, connected at the end"),
            no_trend(b, "pref_beta", "mindist_0_2_over_first10", -1,
                     "topology B: pair 0-2 does not level down with the intermediate beta", "6.18",
                     over="topology B, connected at the end")]


def _similar_pairs(a):
    """Topology A's central symmetry: the three pairs' last-10 distances do not differ (each pair
    against the next, two-sided sign tests, all p >= ALPHA)."""
    ps, words, counts = [], [], []
    for x, y in (("0_1", "1_2"), ("1_2", "0_2"), ("0_1", "0_2")):
        lo, hi = paired_counts(a, f"mindist_{x}_last10", f"mindist_{y}_last10")
        p = sign_test(lo, lo + hi)
        ps.append(p)
        counts.append(lo + hi)
        words.append(f"{x.replace('_', '-')} < {y.replace('_', '-')} in {lo} of {lo + hi}, p {pv(p)}")
    return Claim("6.15", "topology A: every pair of groups shows similar values",
                 f"no pair's last-10 distance below another's in more runs than not (sign tests, every p >= {ALPHA}; "
                 f"topology A, connected at the end; at least {MIN_RUNS} runs)", "; ".join(words),
                 all(p >= ALPHA for p in ps) and min(counts) >= MIN_RUNS)


def radial_tables(runs):
    rs = with_column(runs, "pref_beta", _second("radial_betas", 1))
    cols = [f"mindist_{p}_last10" for p in PAIRS] + [f"mindist_{p}_over_first10" for p in PAIRS]
    return cell_table(rs, ["radial_preset", "pref_beta"], cols,
                      [f"{p.replace('_', '-')} (last 10)" for p in PAIRS] + [f"{p.replace('_', '-')} / start" for p in PAIRS])


def radial_size_claims(runs, at60):
    """at60: radial.yaml's runs (60 robots), whose preferred beta 3 cells complete the sizes."""
    pref = _second("radial_betas", 1)
    # radial_size.yaml fixes radial_betas [7, 3, 1] (not a column of its runs.csv)
    # (and radial.yaml fixes 60 robots)
    at60 = with_column(with_column(at60, "pref_beta", pref), "robots", lambda r: 60.0)
    every = with_column(runs, "pref_beta", lambda r: 3.0) + [r for r in at60 if float(r["pref_beta"]) == 3]
    a = [r for r in every if r["radial_preset"] == "topology_a"]
    b = [r for r in every if r["radial_preset"] == "topology_b"]
    cells_a = _cells_order(a, ["robots"], ["mindist_0_1_over_first10"])
    ok_a = [n for n, (m,) in cells_a if m is not None and m > 1]
    return [Claim("6.16", "topology A: the behaviour is similar for all swarm sizes",
                  "at every size, the mean of mindist_0_1_over_first10 above 1 (segregated; connected at the end)",
                  f"{len(ok_a)} of {len(cells_a)} sizes: " + ", ".join(f"{n}: {g(m) if m is not None else '-'}"
                                                                    for n, (m,) in cells_a), len(ok_a) == len(cells_a) > 0),
            ordered(_cells_order(b, ["robots"], ["mindist_0_1_last10", "mindist_0_2_last10"])
                    + [(n + " (1-2)", m) for n, m in _cells_order(b, ["robots"], ["mindist_1_2_last10",
                                                                                  "mindist_0_2_last10"])],
                    "topology B scales: pair 0-2 farthest apart at every size", "6.19",
                    "at every size (20, 40, 60), mean 0-2 distance above 0-1's and 1-2's (connected at the end)")]


def radial_size_tables(runs):
    cols = [f"mindist_{p}_last10" for p in PAIRS] + ["mindist_0_1_over_first10"]
    return cell_table(runs, ["radial_preset", "robots"], cols,
                      [f"{p.replace('_', '-')} (last 10)" for p in PAIRS] + ["0-1 / start"])


def radial_noise_claims(runs):
    a = [r for r in connected_only(runs) if r["radial_preset"] == "topology_a"]
    b_all = [r for r in runs if r["radial_preset"] == "topology_b"]
    return [trend(a, "noise.level", "mindist_0_1_over_first10", -1,
                  "topology A: noise diminishes the segregation toward the non-segregated case", "6.17",
                  over="topology A, connected at the end"),
            ordered(_cells_order(b_all, ["noise.level"], ["mindist_0_1_last10", "mindist_0_2_last10"])
                    + [(n + " (1-2)", m) for n, m in _cells_order(b_all, ["noise.level"], ["mindist_1_2_last10",
                                                                                            "mindist_0_2_last10"])],
                    "topology B: pair 0-2 always stays above the others with noise", "6.20",
                    "at every noise level, mean 0-2 distance above 0-1's and 1-2's (connected at the end)")]


def radial_noise_tables(runs):
    cols = [f"mindist_{p}_last10" for p in PAIRS] + ["mindist_0_1_over_first10"]
    return cell_table(runs, ["radial_preset", "noise.level"], cols,
                      [f"{p.replace('_', '-')} (last 10)" for p in PAIRS] + ["0-1 / start"])


# ------------------------------------------------------------------ axis formation (6.25-6.39)

AXIS_COLS = ["axial_ratio_second_half", "edge_connectivity_whole", "area_per_robot_whole", "forward_whole"]
AXIS_HEADS = ["axial ratio (2nd half)", "edge connectivity", "area per robot", "forward"]


def _between_neutral(ok):
    neg = mean([x for r in ok if float(r["speed_ratio"]) < 0 for x in values([r], "axial_ratio_second_half")])
    pos = mean([x for r in ok if float(r["speed_ratio"]) > 0 for x in values([r], "axial_ratio_second_half")])
    zero = mean(values(ok, "axial_ratio_second_half", speed_ratio=0.0))
    holds = None not in (neg, pos, zero) and min(neg, pos) < zero < max(neg, pos)
    return Claim("6.32", "the neutral speed ratio stands as a middle point between the two states",
                 "the mean axial ratio at 0 between the means over negative and over positive ratios (connected at the end)",
                 f"negative {g(neg)}, 0: {g(zero)}, positive {g(pos)}" if holds is not None else "-", bool(holds))


def axis_claims(runs):
    ok = connected_only(runs)
    return [trend(ok, "speed_ratio", "axial_ratio_second_half", -1,
                  "a phase transition: a high axial ratio for negative speed ratios, low for positive (N = 20)", "6.32",
                  over="connected at the end"),
            _between_neutral(ok),
            no_difference([r for r in ok if float(r["speed_ratio"]) <= 0], "speed_ratio", "edge_connectivity_whole",
                          "connectivity stays relatively constant for negative speed ratios", "6.33",
                          over="ratios -20 to 0, connected at the end"),
            trend([r for r in ok if float(r["speed_ratio"]) >= 0], "speed_ratio", "edge_connectivity_whole", +1,
                  "for positive ratios the smaller swarm (N = 20) has increasing connectivity", "6.33",
                  over="ratios 0 to 20, connected at the end")]


def axis_tables(runs):
    return cell_table(runs, ["speed_ratio"], AXIS_COLS, AXIS_HEADS)


def axis60_claims(runs, n20):
    """n20: axis.yaml's runs (N = 20), for 6.34's comparison."""
    ok = connected_only(runs)
    pos60 = [r for r in runs if float(r["speed_ratio"]) > 0]
    pos20 = [r for r in n20 if float(r["speed_ratio"]) in levels(pos60, "speed_ratio")]
    return [trend(ok, "speed_ratio", "axial_ratio_second_half", -1, "the same transition at N = 60", "6.32",
                  over="connected at the end"),
            no_difference([r for r in ok if float(r["speed_ratio"]) >= 0], "speed_ratio", "edge_connectivity_whole",
                          "for positive ratios the larger swarm's connectivity remains more or less constant", "6.33",
                          over="ratios 0 to 20, connected at the end"),
            fewer(pos60, pos20, "connected_final", "fewer good runs for positive ratios in the larger swarm", "6.34",
                  "60 robots, ratios 10 and 20", "20 robots, ratios 10 and 20")]


def axis60_tables(runs):
    return cell_table(runs, ["speed_ratio"], AXIS_COLS, AXIS_HEADS)


def axis_size_beta_claims(runs):
    ok = connected_only(runs)
    neg = [r for r in ok if float(r["speed_ratio"]) < 0]
    return [trend(ok, "speed_ratio", "axial_ratio_second_half", -1,
                  "a clear separation between speed ratios -10 and 10 over sizes and betas", "6.25", within="robots",
                  over="connected at the end"),
            trend(neg, "robots", "axial_ratio_second_half", -1, "the stretched shape (-10) drops with swarm size", "6.25",
                  within="beta", over="ratio -10, connected at the end"),
            trend(neg, "beta", "axial_ratio_second_half", -1, "... and with beta", "6.25", within="robots",
                  over="ratio -10, connected at the end"),
            trend(ok, "beta", "edge_connectivity_whole", +1, "connectivity rises with beta", "6.26, 6.27", within="robots",
                  over="connected at the end"),
            trend([r for r in runs if float(r["speed_ratio"]) > 0], "robots", "connected_final", -1,
                  "for ratio 10, fewer finished runs as the swarm grows", "6.28", within="beta", over="ratio 10"),
            no_difference(ok, "speed_ratio", "area_per_robot_whole",
                          "the normalised area is very similar for both speed ratios", "6.31", within="robots",
                          over="connected at the end"),
            no_trend(ok, "beta", "area_per_robot_whole", -1, "no decrease of the area for increasing beta", "6.31",
                     within="robots", over="connected at the end")]


def axis_size_beta_tables(runs):
    return cell_table(runs, ["speed_ratio", "beta", "robots"], AXIS_COLS[:3], AXIS_HEADS[:3])


def axis_noise_claims(runs):
    ok = connected_only(runs)
    return [trend([r for r in ok if float(r["speed_ratio"]) < 0], "noise.level", "axial_ratio_second_half", -1,
                  "noise levels down the difference between the speed ratios (the stretched shape falls)", "6.36",
                  over="ratio -10, connected at the end"),
            no_trend(ok, "noise.level", "edge_connectivity_whole", -1, "connectivity largely conserved with noise", "6.37",
                     within="speed_ratio", over="connected at the end"),
            trend(runs, "noise.level", "connected_final", -1, "a sensible decrease of successful runs with noise", "6.38",
                  within="speed_ratio"),
            trend(ok, "noise.level", "forward_whole", -1, "the forward share falls with noise", "6.39", within="speed_ratio",
                  over="connected at the end")]


def axis_noise_tables(runs):
    cols = [c for c in AXIS_COLS if c != "area_per_robot_whole"]  # axis_noise.yaml has no area window
    return cell_table(runs, ["speed_ratio", "noise.level"], cols, [h for c, h in zip(AXIS_COLS, AXIS_HEADS) if c in cols])


# ------------------------------------------------------------------ evolution (6.42), reduced

def evolution_claims(runs):
    return [no_trend(runs, "generation", "best", +1, "despite many generations the fitness does not increase (best)",
                     "6.42", over="one row per generation"),
            no_trend(runs, "generation", "mean", +1, "... nor the population's mean fitness", "6.42",
                     over="one row per generation"),
            trend(runs, "generation", "mean_genes", -1, "the population's number of genes falls (40 toward 20)", "6.42",
                  over="one row per generation")]


def evolution_tables(runs):
    lines = ["| generation | best fitness | mean fitness | mean genes | best's genes | mean persistence |",
             "|---|---|---|---|---|---|"]
    gens = levels(runs, "generation")
    shown = [x for i, x in enumerate(gens) if i % 5 == 0 or i == len(gens) - 1]
    for x in shown:
        r = next(r for r in runs if float(r["generation"]) == x)
        lines.append(f"| {g(x)} | {g(float(r['best']))} | {g(float(r['mean']))} | {g(float(r['mean_genes']))} | "
                     f"{r['best_genes']} | {g(float(r['persistence']))} |")
    return lines + ["", "(every 5th generation and the last; all of them in runs.csv.)"]
