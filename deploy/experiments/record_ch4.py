"""The claims and tables of chapter 4's later figure groups (area estimators, spatial
selection, the real-robot chapter emulated, the beta transition), for record.py.
Each rule below was written before its sweep's results were seen.
"""
from claims import (Claim, below, cell_table, connected_only, fewer, levels, mean_sd, no_difference,
                    no_trend, pv, trend, values, with_column, g, ALPHA, MIN_RUNS)
from stats import chi_square_uniform


def _sep(r):
    a, b = r.get("outsider_distance_whole", ""), r.get("insider_distance_whole", "")
    return float(a) - float(b) if a not in ("", None) and b not in ("", None) else None


# ------------------------------------------------------------------ spatial selection (4.58-4.63)

LOC_COLS = ["insider_distance_whole", "swarm_distance_whole", "outsider_distance_whole", "insider_share_whole",
            "outsider_share_whole"]
LOC_HEADS = ["insiders' distance", "swarm's", "outsiders'", "insider share", "outsider share"]


def localisation_claims(runs):
    ok = with_column(connected_only(runs), "separation", _sep)
    at60 = [r for r in ok if float(r["robots"]) == 60 and float(r["beta"]) in (1.0, 3.0)]
    return [below(ok, "insider_distance_whole", "swarm_distance_whole",
                  "insiders lie nearer the centre of mass than the swarm's mean", "4.58", over="connected at the end"),
            below(ok, "swarm_distance_whole", "outsider_distance_whole",
                  "outsiders lie farther than the swarm's mean", "4.58", over="connected at the end"),
            below(ok, "insider_share_whole", "outsider_share_whole", "insiders are less frequent than outsiders", "4.59",
                  over="connected at the end"),
            trend(at60, "beta", "separation", +1,
                  "at n = 60 a smaller beta (1 against 3) reduces the difference between the distances", "4.60",
                  over="separation = outsiders' minus insiders' distance, 60 robots, beta 1 and 3, connected at the end")]


def localisation_tables(runs):
    return cell_table(runs, ["beta", "robots"], LOC_COLS, LOC_HEADS)


def localisation_noise_claims(runs):
    ok = connected_only(runs)
    per_level = [below(ok, "insider_distance_whole", "outsider_distance_whole", "", "", **{"noise.level": x})
                 for x in levels(ok, "noise.level")]
    return [Claim("4.62", "the selection is resilient to noise: insiders nearer than outsiders at every level",
                  f"at every noise level, insider_distance_whole < outsider_distance_whole in more runs than not "
                  f"(sign test p < {ALPHA}; connected at the end)",
                  "; ".join(f"{g(100 * x)} %: {c.ours}" for x, c in zip(levels(ok, "noise.level"), per_level)),
                  bool(per_level) and all(c.holds for c in per_level)),
            no_trend(with_column(ok, "separation", _sep), "noise.level", "separation", -1,
                     "the separation does not fall with noise", "4.62, 4.63",
                     over="separation = outsiders' minus insiders' distance, connected at the end")]


def localisation_noise_tables(runs):
    return cell_table(runs, ["noise.level"], LOC_COLS, LOC_HEADS)


# ------------------------------------------------------------------ area estimators (4.53-4.57)

AREA_COLS = ["area_packed_whole", "area_whole", "area_upper_whole", "area_above_upper_share", "area_below_packed_share"]
AREA_HEADS = ["lower estimate", "area", "upper estimate", "samples above the upper", "samples below the lower"]


def _per_robot(col):
    return lambda r: float(r[col]) / float(r["robots"]) if r.get(col, "") not in ("", None) else None


def area_estimators_claims(runs):
    rs = with_column(runs, "upper_per_robot", _per_robot("area_upper_whole"))
    rs = with_column(rs, "lower_per_robot", _per_robot("area_packed_whole"))
    outside = [r for r in runs if r.get("area_above_upper_share", "") not in ("", None)]
    k = sum(1 for r in outside if float(r["area_above_upper_share"]) + float(r["area_below_packed_share"]) > 0)
    c_beta_u = no_trend(runs, "beta", "area_upper_whole", -1, "the contraction with beta is not seen in the estimators",
                        "4.55", within="robots")
    c_beta_l = no_trend(runs, "beta", "area_packed_whole", -1, "", "4.55", within="robots")
    return [below(runs, "area_packed_whole", "area_whole", "averaged over a run, the lower estimate is below the area",
                  "4.53"),
            below(runs, "area_whole", "area_upper_whole", "... and the upper estimate above it", "4.53"),
            trend(rs, "robots", "upper_per_robot", +1, "normalised, the upper bound rises with size (opposite to the area)",
                  "4.54", within="beta", over="upper estimate / robots"),
            trend(rs, "robots", "lower_per_robot", -1, "the lower bound follows the area per robot's fall only slightly",
                  "4.54", within="beta", over="lower estimate / robots"),
            Claim("4.55", c_beta_u.words, f"{c_beta_u.rule}; and the same for area_packed_whole",
                  f"upper: {c_beta_u.ours}; lower: {c_beta_l.ours}", c_beta_u.holds and c_beta_l.holds),
            Claim("4.56", "during a run the estimators are not strict bounds",
                  "in at least half of the runs, at least one sample (after step 0) with the area above the upper or "
                  "below the lower estimate", f"{k} of {len(outside)} runs", bool(outside) and k >= len(outside) / 2)]


def area_estimators_tables(runs):
    return cell_table(runs, ["beta", "robots"], AREA_COLS, AREA_HEADS, connected=False)


def area_noise_claims(runs):
    return [no_difference(runs, "noise.level", "area_upper_whole", "noise has no substantial influence on the upper estimate",
                          "4.57"),
            no_difference(runs, "noise.level", "area_packed_whole", "... nor on the lower estimate", "4.57"),
            no_difference(runs, "noise.level", "area_whole", "which corresponds to the area itself in the presence of noise",
                          "4.57")]


def area_noise_tables(runs):
    return cell_table(runs, ["noise.level"], AREA_COLS, AREA_HEADS, connected=False)


# ------------------------------------------------------------------ the real-robot chapter, emulated (4.26-4.41)

STEPS = 100000  # real_robots*.yaml: a run without a split counts as split at its end (censored)


def _split(r):
    v = r.get("disconnected_at", "")
    return float(v) if v not in ("", None) else float(STEPS)


def real_robots_claims(runs, simulated):
    """simulated: beta.yaml's runs, whose 7-robot beta-2 cell is the thesis's simulation of the same swarm."""
    rs = with_column(runs, "split_step", _split)
    size = [r for r in rs if r["label"] == "size"]
    beta = [r for r in rs if r["label"] == "beta"]
    cad = [r for r in rs if r["label"] == "cadence" or (r["label"] == "beta" and float(r["beta"]) == 2)]
    em7 = [r for r in runs if r["label"] == "beta" and float(r["beta"]) == 2]
    sim7 = [r for r in simulated if float(r["robots"]) == 7 and float(r["beta"]) == 2]
    return [fewer(em7, sim7, "connected_final", "the real robots perform much worse than the simulation (7 robots)",
                  "4.29, 4.30", "emulated real robots, 7 robots, beta 2", "the simulation (beta.yaml), 7 robots, beta 2"),
            trend(size, "robots", "forward_whole", -1, "the forward share falls as the swarm grows", "4.31",
                  over="2-7 robots, beta 2"),
            trend(beta, "beta", "edge_connectivity_whole", +1, "beta still tunes the connectivity", "4.32",
                  over="7 robots, beta 0-6"),
            trend(cad, "cadence", "split_step", -1, "the runs get shorter as the cadence rises", "4.35",
                  over="7 robots, beta 2, cadence 50-200; split_step = disconnected_at, or the run's end without one"),
            trend(size, "robots", "area_per_robot_whole", -1, "the normalised area falls as the swarm grows", "4.49",
                  over="2-7 robots, beta 2"),
            trend(beta, "beta", "area_per_robot_whole", -1, "a decrease of the normalised area as beta rises", "4.50",
                  over="7 robots, beta 0-6"),
            no_difference(cad, "cadence", "area_per_robot_whole", "the area shows no sensitivity to the cadence", "4.51",
                          over="7 robots, beta 2, cadence 50-200")]


def real_robots_tables(runs):
    rs = with_column(runs, "split_step", _split)
    return cell_table(rs, ["label", "robots", "beta", "cadence"], ["split_step", "edge_connectivity_whole",
                                                                   "forward_whole", "turn_whole", "area_per_robot_whole"],
                      ["first split (step)", "edge connectivity", "forward", "turn", "area per robot"], connected=False)


def _size(r, fixed):
    return int(float(r["robots"])) if "robots" in r else fixed


def _first_lost(runs, robots, fixed=None):
    """Per robot id, the runs of `robots` robots whose first split left that robot alone outside the
    largest component (lost_count 1): one observation per run. fixed: the size of runs without a
    robots column (a sweep file that sets it)."""
    counts = [0] * robots
    for r in runs:
        if _size(r, fixed) == robots and r.get("lost_count") == "1":
            counts[int(r["lost"])] += 1
    return counts


def real_robots_lost_claims(runs, fixed=None):
    """Figs. 4.37-4.41: on the real robots "some robots get lost more often" (the thesis suspects their
    hardware: processors, IR towers' calibration, the avoidance sensors' interference and placement).
    The emulated robots are identical, so the rule asks whether the algorithm alone makes some robots
    the lost ones: Pearson's chi-square over the 7-robot runs whose first split left one robot alone."""
    counts = _first_lost(runs, 7, fixed)
    chi2, p = chi_square_uniform(counts)
    n = sum(counts)
    return [Claim("4.37-4.41", "some robots get lost more often than others (7 robots)",
                  f"the robot left alone at the first split is not equally likely to be any of the 7: chi-square "
                  f"over the runs whose first split left one robot alone, p < {ALPHA}",
                  f"{n} runs, per robot {'/'.join(str(c) for c in counts)}, chi-square {chi2:.2f}, p {pv(p)}",
                  n >= MIN_RUNS and p < ALPHA)]


def real_robots_lost_tables(runs, fixed=None):
    lines = ["Robot left alone at the first split, per robot id (runs whose first split left one robot alone):",
             "", "| robots | runs with a split | one robot alone | " + " | ".join(f"robot {i}" for i in range(7)) + " |",
             "|---|---|---|" + "---|" * 7]
    for n in sorted({_size(r, fixed) for r in runs}):
        rs = [r for r in runs if _size(r, fixed) == n]
        split = sum(1 for r in rs if r.get("disconnected_at", "") != "")
        counts = _first_lost(runs, n, fixed)
        cells = [str(counts[i]) if i < n else "" for i in range(7)]
        lines.append(f"| {n} | {split} | {sum(counts)} | " + " | ".join(cells) + " |")
    return lines


def real_robots_turn_claims(runs):
    rs = with_column(runs, "split_step", _split)
    return [trend(rs, "turn_rate", "split_step", -1, "dividing the turning speed by 3 or 4 delays the split", "4.3.4",
                  over="split_step = disconnected_at, or the run's end without one"),
            trend(runs, "turn_rate", "connected_final", -1, "... and more runs stay connected", "4.3.4")]


def real_robots_turn_tables(runs):
    rs = with_column(runs, "split_step", _split)
    return cell_table(rs, ["turn_rate"], ["split_step", "edge_connectivity_whole", "forward_whole", "turn_whole"],
                      ["first split (step)", "edge connectivity", "forward", "turn"], connected=False)


# ------------------------------------------------------------------ the beta transition 1 -> 20 -> 1 (4.43, 4.44)

def transition_claims(runs):
    return [below(runs, "area_2", "area_1", "raising beta from 1 to 20 contracts the swarm", "4.43",
                  over="area_k = mean of the last 10 samples of phase k"),
            below(runs, "area_2", "area_3", "back at beta 1 the swarm returns to its spread", "4.43"),
            below(runs, "spreading_steps", "aggregation_steps",
                  "the spreading is much faster than the aggregation (50,000 against 100,000 steps)", "4.43",
                  over="steps to go 90 % of the way to the next phase's area"),
            below(runs, "edge_connectivity_1", "edge_connectivity_2", "connectivity rises at beta 20 toward a plateau",
                  "4.44"),
            below(runs, "edge_connectivity_3", "edge_connectivity_2", "... then swiftly falls back at beta 1", "4.44")]


def transition_tables(runs):
    lines = ["| | beta 1 (steps 0-100,000) | beta 20 (to 300,000) | beta 1 again (to 500,000) |", "|---|---|---|---|"]
    lines.append("| area (last 10 samples) | " + " | ".join(mean_sd(values(runs, f"area_{i}")) for i in (1, 2, 3)) + " |")
    lines.append("| edge connectivity (last 10 samples) | "
                 + " | ".join(mean_sd(values(runs, f"edge_connectivity_{i}")) for i in (1, 2, 3)) + " |")
    lines += ["", f"Steps to go 90 % of the way to the new area: after the raise {mean_sd(values(runs, 'aggregation_steps'))}, "
              f"after the return {mean_sd(values(runs, 'spreading_steps'))} (mean ± sd over {len(runs)} chains)."]
    return lines


# ------------------------------------------------------------------ the area against noise and cadence (4.47, 4.48)

def area_vs_noise_claims(runs):
    """noise.yaml's runs (every source together)."""
    return [no_difference(runs, "noise.level", "area_per_robot_whole",
                          "the normalised area stays quite constant with noise at beta 2", "4.47", beta=2.0),
            trend(runs, "noise.level", "area_per_robot_whole", +1, "... and increases slightly at beta 5", "4.47",
                  beta=5.0)]


def area_vs_noise_tables(runs):
    return cell_table(runs, ["beta", "noise.level"], ["area_per_robot_whole", "edge_connectivity_whole", "turn_whole"],
                      ["area per robot", "edge connectivity", "turn"], connected=False)


def area_vs_cadence_claims(runs):
    """cadence.yaml's runs."""
    low = [r for r in runs if float(r["cadence"]) <= 150]
    step = [r for r in runs if float(r["cadence"]) in (150.0, 200.0)]
    return [no_difference(low, "cadence", "area_per_robot_whole", "the area barely moves with the cadence up to 150",
                          "4.48", within="beta", over="cadence 50-150"),
            trend(step, "cadence", "area_per_robot_whole", +1, "a very slight increase of the area at cadence 200",
                  "4.48", within="beta", over="cadence 150 against 200")]


def area_vs_cadence_tables(runs):
    return cell_table(runs, ["beta", "cadence"], ["area_per_robot_whole", "edge_connectivity_whole"],
                      ["area per robot", "edge connectivity"], connected=False)
