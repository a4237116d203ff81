"""The claims and tables of chapter 5's figure groups (taxis), for record.py.

Progress is the centroid's northward move toward the beacon since step 0 (the
monitor's `progress`), taken at the run's end (`progress_final`), as ch. 5.3
takes it. Each rule below was written before its sweep's results were seen.
"""
from claims import (beyond, cell_table, connected_only, few, levels, matches, most, no_difference, no_trend, trend,
                    with_column)

# The thesis's obstacles (`obstacles: thesis_gaps`): discs of radius 40 centred on the line y = 150.
# A swarm whose centroid ends more than 190 north of its start has passed them.
PAST_GAPS = 190.0


def _moves(runs, claim_words, figure, words, threshold=0.0):
    """Holds when progress_final > threshold in significantly more runs than not (sign test)."""
    return beyond(runs, "progress_final", threshold, claim_words, figure, words)


def taxis_claims(runs):
    ok = connected_only(runs)
    b1 = [r for r in runs if matches(r, {"beta": 1.0})]
    b23 = [r for r in runs if float(r["beta"]) in (2.0, 3.0)]
    out = [few(b1, "connected_final", "beta = 1: almost all runs finish disconnected", "5.8", "beta 1, all sizes"),
           most(b23, "connected_final", "beta = 2 or 3: most runs end connected", "5.8", "beta 2 and 3, all sizes"),
           _moves([r for r in ok if float(r["beta"]) in (2.0, 3.0)], "with beta 2 or 3, a net movement toward the beacon",
                  "5.7", "beta 2 and 3, runs connected at the end")]
    up = [r for r in ok if float(r["robots"]) <= 20]
    down = [r for r in ok if float(r["robots"]) >= 20]
    c_up = trend(up, "robots", "progress_final", +1, "an optimal swarm size near N = 20: progress rises up to 20", "5.7",
                 over="runs connected at the end, sizes 7-20", beta=2.0)
    c_down = trend(down, "robots", "progress_final", -1, "... and falls beyond it", "5.7",
                   over="runs connected at the end, sizes 20-60", beta=2.0)
    out += [c_up, c_down]
    out.append(trend([r for r in ok if float(r["beta"]) >= 2], "beta", "progress_final", -1,
                     "an optimal beta = 2: progress lower at beta 3", "5.7", within="robots",
                     over="runs connected at the end, beta 2-3"))
    out.append(trend(runs, "beta", "edge_connectivity_whole", +1, "connectivity keeps its tunability by beta", "5.12",
                     within="robots"))
    out.append(trend(runs, "beta", "turn_whole", +1, "odometry as without the beacon: turning rises with beta", "5.13",
                     within="robots"))
    return out


def taxis_tables(runs):
    return cell_table(runs, ["beta", "robots"], ["progress_final", "edge_connectivity_whole", "forward_whole", "turn_whole"],
                      ["progress (final)", "edge connectivity", "forward", "turn"])


def _flagged(runs, flag):
    return with_column(runs, "obstacles", lambda r: flag)


def taxis_obstacles_claims(runs, free):
    """free: taxis.yaml's runs (no obstacles), for the comparisons of 5.12 and 5.14."""
    ok = connected_only(runs)
    both = _flagged(runs, 1) + _flagged([r for r in free if float(r["robots"]) in levels(runs, "robots")], 0)
    out = [few([r for r in runs if matches(r, {"beta": 1.0})], "connected_final", "beta = 1 shows the same brittleness",
               "5.9", "beta 1, all sizes, with obstacles")]
    through = [r for r in ok if float(r["beta"]) == 2 and float(r["robots"]) in (10.0, 20.0)]
    out.append(_moves(through, "swarms of 10 and 20 robots at beta = 2 move through the obstacles", "5.9",
                      "beta 2, 10 and 20 robots, connected at the end", PAST_GAPS))
    trapped = [r for r in ok if float(r["beta"]) == 3 and float(r["robots"]) > 7]
    out.append(beyond(trapped, "progress_final", PAST_GAPS,
                      "at beta = 3, swarms larger than N = 7 are trapped in front of the gaps", "5.9",
                      "beta 3, > 7 robots, connected at the end", above=False))
    n7 = [r for r in both if float(r["robots"]) == 7 and float(r["beta"]) == 3]
    out.append(trend(n7, "obstacles", "progress_final", +1, "N = 7 at beta = 3 progresses better with than without obstacles",
                     "5.9", over="7 robots, beta 3, with (1) and without (0) obstacles"))
    out.append(trend(runs, "robots", "connected_final", -1, "larger swarms at beta = 2 tend to break through the obstacles",
                     "5.10", beta=2.0))
    out.append(no_difference(both, "obstacles", "edge_connectivity_whole", "connectivity not affected by the obstacles",
                             "5.12", within="beta", over="with (1) and without (0) obstacles, same sizes"))
    out.append(no_difference(both, "obstacles", "turn_whole", "odometry not sensitive to the obstacles", "5.14",
                             within="beta", over="with (1) and without (0) obstacles, same sizes"))
    return out


def taxis_obstacles_tables(runs):
    return cell_table(runs, ["beta", "robots"], ["progress_final", "edge_connectivity_whole", "turn_whole"],
                      ["progress (final)", "edge connectivity", "turn"])


def taxis_noise_claims(runs):
    allsrc = [r for r in runs if r["label"] == "all"]
    radio = [r for r in runs if r["label"] == "radio_2"]
    out = [trend(connected_only(allsrc), "noise.level", "progress_final", -1,
                 "every source noisier: a strong degradation of progress", "5.15",
                 over="every source, runs connected at the end"),
           no_trend(connected_only(allsrc), "noise.level", "edge_connectivity_whole", -1,
                    "connectivity is maintained (a slight decrease at most)", "5.16",
                    over="every source, runs connected at the end"),
           trend(allsrc, "noise.level", "turn_whole", +1, "turning rises with noise, as in ch. 4", "5.17", over="every source"),
           no_trend(connected_only(radio), "noise.level", "progress_final", -1,
                    "message loss fixed at 2 %: the degradation is greatly reduced", "5.18",
                    over="message loss 2 %, runs connected at the end")]
    hi = [r for r in connected_only(runs) if float(r["noise.level"]) >= 0.05]
    flagged = with_column(hi, "radio_fixed", lambda r: 1 if r["label"] == "radio_2" else 0)
    out.append(trend(flagged, "radio_fixed", "progress_final", +1,
                     "the degradation is mainly due to the communication noise", "5.18",
                     within="noise.level",
                     over="noise 5 and 10 %, runs connected at the end, every source (0) against loss fixed at 2 % (1)"))
    out.append(no_trend(connected_only(radio), "noise.level", "edge_connectivity_whole", -1,
                        "no decrease of connectivity with loss at 2 %", "5.19",
                        over="message loss 2 %, runs connected at the end"))
    out.append(no_difference(radio, "noise.level", "turn_whole", "odometry strikingly constant with loss at 2 %", "5.20",
                             over="message loss 2 %"))
    return out


def taxis_noise_tables(runs):
    return cell_table(runs, ["label", "noise.level"], ["progress_final", "edge_connectivity_whole", "turn_whole"],
                      ["progress (final)", "edge connectivity", "turn"])
