#!/usr/bin/env python3
"""deploy/experiments/record.py and stats.py: the tests against values computed by hand
or by SciPy, the claims' rules on synthetic runs, the sweep files' grids against the
thesis's, and the committed record against its committed runs.csv (fails when a number
between the README's markers drifts from its data).

  record_test.py [SWARM_BINARY]    with the binary, the --dry-run plans are checked too
"""
import os
import re
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
EXPERIMENTS = os.path.join(HERE, "..", "..", "deploy", "experiments")
sys.path.insert(0, EXPERIMENTS)
import record  # noqa: E402
import stats  # noqa: E402

SWARM = None

# The thesis's grids (the reference copy of the thesis: Figure captions at lines 3023
# (4.16), 3046 (4.18), 3477 (4.45) and table 4.15 at lines 2993-3003; the axes' values as
# read off the figures: n = 7 ... 100, beta = 1 ... 40), and noise 0-10 % at n = 20, beta
# 2 and 5 (fig. 4.20 caption, line 3053; ch. 4.3.2 names beta 2 and 5, lines 3048-3066).
# Where a file runs less than the thesis (fewer sizes or runs, for compute), the entry says
# so and the file's comment says why; the test holds the file to what it claims to run.
L = ["7", "10", "20", "40", "60"]
NOISE4 = ["0", "0.02", "0.05", "0.1"]
THESIS_GRIDS = {
    "beta.yaml": {"beta": ["1", "2", "3", "4", "5", "10", "20", "40"],
                  "robots": ["7", "10", "20", "40", "60", "80", "100"],
                  "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "100000"}, "seeds": 10},
    "noise.yaml": {"beta": ["2", "5"], "noise.level": ["0", "0.02", "0.04", "0.06", "0.08", "0.1"],
                   "fixed": {"robots": "20", "cadence": "100", "steps": "100000"}, "seeds": 30},
    # Figs. 4.5, 4.6: swarms of 20 and 60 robots over alpha (lines 2753-2757); table 4.4 (line 2749);
    # fig. 4.8: "increasing swarm size" at alpha 6 (line 2784); alpha's runs are 50,000 steps.
    "alpha.yaml": {"alpha": ["2", "4", "6", "8", "10", "12"], "robots": ["20", "60"],
                   "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "50000"}, "seeds": 10},
    "alpha_size.yaml": {"robots": ["7", "10", "20", "40", "60", "80", "100"],
                        "fixed": {"alpha": "6", "cadence": "100", "noise.level": "0.02", "steps": "50000"}, "seeds": 10},
    # Figs. 4.23, 4.24: cadence at n = 20 (lines 3078-3095), beta 2 and 5 as fig. 4.20.
    "cadence.yaml": {"cadence": ["50", "100", "150", "200", "250", "300"], "beta": ["2", "5"],
                     "fixed": {"robots": "20", "noise.level": "0.02", "steps": "100000"}, "seeds": 10},
    # Table 5.6 (lines 4198-4206: cadence 100, noise 2 %, 1,000,000 steps, 5 runs); sizes named
    # at lines 4219-4300 (N = 7 ... 60, fig. 5.10's 60 robots); beta 1-3 (lines 4222-4228).
    "taxis.yaml": {"beta": ["1", "2", "3"], "robots": L,
                   "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "1000000"}, "seeds": 5},
    # Fig. 5.9 (lines 4245-4265); reduced: 60 robots not run (the file says why).
    "taxis_obstacles.yaml": {"beta": ["1", "2", "3"], "robots": L[:4],
                             "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "1000000"}, "seeds": 5},
    # Ch. 5.4.2 (lines 4308-4312): every source, then communication fixed at 2 %; fig. 5.18's
    # beta = 2, n = 20 (line 4351); reduced: n = 60 not run.
    "taxis_noise.yaml": {"label": ["all", "radio_2"], "noise.level": NOISE4,
                         "fixed": {"robots": "20", "beta": "2", "steps": "1000000"}, "seeds": 5},
    # Ch. 4.5.3 (lines 3692-3712): size and beta; n = 60 at beta 1 and 3; 100,000 steps as ch.
    # 4.3 (line 3688); reduced: 5 runs (the thesis: 10).
    "localisation.yaml": {"beta": ["1", "2", "3", "5", "10"], "robots": L,
                          "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "100000"}, "seeds": 5},
    "localisation_noise.yaml": {"noise.level": NOISE4, "fixed": {"robots": "20", "beta": "2", "steps": "100000"},
                                "seeds": 10},
    # Ch. 4.4.4 (lines 3557-3559): 100,000 steps, 5 runs.
    "area_estimators.yaml": {"beta": ["1", "2", "3", "5", "10"], "robots": L + ["100"],
                             "fixed": {"noise.level": "0.02", "steps": "100000"}, "seeds": 5},
    "area_noise.yaml": {"noise.level": NOISE4, "fixed": {"robots": "20", "beta": "2", "steps": "100000"}, "seeds": 5},
    # Table 6.7 (lines 4660-4678): size 20 or 60, (7, 1..5) and (7, 2..5, 1), 500,000 steps, 5 runs.
    "concentric.yaml": {"group_betas": [f"[7, {b}]" for b in range(1, 6)], "robots": ["20", "60"],
                        "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    "concentric3.yaml": {"group_betas": [f"[7, {b}, 1]" for b in range(2, 6)], "robots": ["20", "60"],
                         "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    # Fig. 6.10 (n = 60, line 4708) and 6.13 (n = 20, line 4757).
    "concentric_noise.yaml": {"noise.level": ["0", "0.05", "0.1"],
                              "fixed": {"robots": "60", "group_betas": "[7, 1]", "steps": "500000"}, "seeds": 5},
    "concentric3_noise.yaml": {"noise.level": ["0", "0.05", "0.1"],
                               "fixed": {"robots": "20", "group_betas": "[7, 3, 1]", "steps": "500000"}, "seeds": 5},
    # Ch. 6.1.4 (lines 4770-4800): topologies A and B, n = 60 (6.15, 6.18), sizes (6.16, 6.19), noise.
    "radial.yaml": {"radial_betas": [f"[7, {b}, 1]" for b in range(2, 6)], "radial_preset": ["topology_a", "topology_b"],
                    "fixed": {"robots": "60", "noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    "radial_size.yaml": {"radial_preset": ["topology_a", "topology_b"], "robots": ["20", "40"],
                         "fixed": {"radial_betas": "[7, 3, 1]", "steps": "500000"}, "seeds": 5},
    "radial_noise.yaml": {"radial_preset": ["topology_a", "topology_b"], "noise.level": ["0", "0.05", "0.1"],
                          "fixed": {"robots": "60", "radial_betas": "[7, 3, 1]", "steps": "500000"}, "seeds": 5},
    # Table 6.24 (lines 4913-4922) and fig. 6.32's axis (-20 ... 20, line 4984), N = 20 and 60.
    "axis.yaml": {"speed_ratio": ["-20", "-10", "-5", "-2", "0", "2", "5", "10", "20"],
                  "fixed": {"robots": "20", "beta": "2", "noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    "axis60.yaml": {"speed_ratio": ["-20", "-10", "-5", "-2", "0", "2", "5", "10", "20"],
                    "fixed": {"robots": "60", "beta": "2", "noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    # Figs. 6.25-6.31 (lines 4925-4960), reduced (the file says so): 3 sizes x 3 betas x 5 runs.
    "axis_size_beta.yaml": {"speed_ratio": ["-10", "10"], "beta": ["1", "2", "3"], "robots": ["10", "20", "40"],
                            "fixed": {"noise.level": "0.02", "steps": "500000"}, "seeds": 5},
    "axis_noise.yaml": {"speed_ratio": ["-10", "10"], "noise.level": NOISE4,
                        "fixed": {"robots": "20", "beta": "2", "steps": "500000"}, "seeds": 5},
    # Table 4.26 (lines 3154-3168): 2, 4, 6, 7 robots; beta 0-6; cadence 50-200; r = 2.5 (line 3352).
    "real_robots.yaml": {"label": ["beta", "cadence", "size"], "robots": ["2", "4", "6", "7"],
                         "beta": ["0", "1", "2", "3", "4", "5", "6"], "cadence": ["50", "100", "150", "200"],
                         "fixed": {"ir_range": "16", "turn_rate": "4.2", "steps": "100000"}, "seeds": 20},
    # Line 3233: "dividing the turning speed of the real robot by 3 or 4".
    "real_robots_turn.yaml": {"turn_rate": ["1.05", "1.4", "2.1", "4.2"],
                              "fixed": {"robots": "7", "beta": "2", "ir_range": "16", "steps": "100000"}, "seeds": 20},
}


def _order(v):
    try:
        return (0, float(v), "")
    except ValueError:
        return (1, 0.0, v)


class Kendall(unittest.TestCase):
    def test_against_values_computed_by_hand(self):
        # x = 1, 2, 3; y = 1, 3, 2: 2 concordant, 1 discordant pair: tau = 1/3;
        # var S = n(n-1)(2n+5)/18 = 11/3, z = 1 / sqrt(11/3), p = erfc(z / sqrt 2) = 0.6015.
        tau, p = stats.kendall([1, 2, 3], [1, 3, 2])
        self.assertAlmostEqual(tau, 1 / 3)
        self.assertAlmostEqual(p, 0.601508, places=5)
        self.assertEqual(stats.kendall([1, 1, 1], [1, 2, 3]), (0.0, 1.0))

    def test_against_scipy_with_ties(self):
        # scipy.stats.kendalltau (tau-b, asymptotic p) on these values: 0.5487348336, 0.0025643864.
        x = [3, 1, 2, 2, 3, 1, 1, 3, 2, 2, 1, 3, 3, 2, 1, 1, 2, 3, 2, 1]
        y = [5.1, 0.3, 2.2, 2.0, 3.3, 1.9, 0.1, 6.0, 1.0, 2.2, 2.9, 4.0, 0.5, 3.1, 1.2, 0.7, 2.6, 3.0, 1.8, 1.4]
        tau, p = stats.kendall(x, y)
        self.assertAlmostEqual(tau, 0.5487348336, places=8)
        self.assertAlmostEqual(p, 0.0025643864, places=8)

    def test_strata_add_their_statistics(self):
        # Two strata that each rise, at different levels: pooled they need not rise, within they do.
        a = ([1, 2, 3, 4], [10, 11, 12, 13])
        b = ([1, 2, 3, 4], [0, 1, 2, 3])
        tau, p = stats.kendall_strata([a, b])
        self.assertAlmostEqual(tau, 1.0)
        # S = 6 + 6, var = 2 x 4*3*13/18 = 17.333: z = 12 / 4.1633 = 2.882, p = 0.00395.
        self.assertAlmostEqual(p, 0.003948, places=5)
        self.assertEqual(stats.kendall_strata([a]), stats.kendall(*a))


class Fisher(unittest.TestCase):
    def test_against_hand_computed_values(self):
        self.assertAlmostEqual(stats.fisher_two_sided(3, 3, 0, 3), 0.1)
        self.assertAlmostEqual(stats.fisher_two_sided(1, 2, 1, 2), 1.0)


def run(beta, robots, ok, ec, fwd, area):
    return {"beta": str(beta), "robots": str(robots), "seed": "1", "engine": "inprocess", "status": "completed",
            "successful": str(ok), "disconnected_at": "", "connected_final": str(ok),
            "edge_connectivity_whole": str(ec), "vertex_connectivity_whole": str(ec), "forward_whole": str(fwd),
            "turn_whole": str(1 - fwd), "area_whole": str(area * robots), "area_per_robot_whole": str(area),
            "bridge_share": str(1 / robots)}


class Claims(unittest.TestCase):
    def test_a_swarm_like_the_thesis_holds_every_beta_claim(self):
        runs = []
        for seed in range(10):
            for robots in (10, 20, 40):
                for beta in (1, 2, 3, 5, 10, 20, 40):
                    ec = min(beta, 7) + 0.1 * seed - 0.01 * robots / 10
                    ok = 0 if (beta == 1 and seed < 8) else 1
                    runs.append(run(beta, robots, ok, ec, 0.8 - 0.01 * min(beta, 20) - 0.001 * seed,
                                    2000 / (1 + robots / 10) - 5 * min(beta, 20) + seed))
        claims = record.beta_claims(runs)
        self.assertEqual([c.words for c in claims if not c.holds], [])
        self.assertEqual(record.verdict(claims), "reproduced")

    def test_beta_2_losing_half_its_runs_is_not_very_good(self):
        runs = [run(b, 20, 0 if (b <= 2 and s % 2) else 1, b, 0.5, 100) for b in (1, 2, 3) for s in range(30)]
        by = {c.words: c for c in record.beta_claims(runs)}
        self.assertFalse(by["beta = 2 is already very good: most runs end connected"].holds)
        self.assertIn("15/30", by["beta = 2 is already very good: most runs end connected"].ours)
        self.assertFalse(by["beta = 1 is insufficient for reliable coherence"].holds)  # 15/30 is not under half

    def test_a_drop_of_success_with_noise_is_seen(self):
        runs = []
        for b in (2, 5):
            for x in (0, 0.02, 0.1):
                for s in range(30):
                    ok = 1 if (b == 5 or x == 0 or s < 15) else 0
                    r = run(b, 20, ok, 3 - x * (10 if b == 5 else 0) + 0.01 * s, 0.7 - x, 100)
                    r["noise.level"] = str(x)
                    runs.append(r)
        by = {c.words: c for c in record.noise_claims(runs)}
        self.assertFalse(by["no difference in the proportion of success with noise (beta 2)"].holds)
        self.assertTrue(by["no difference in the proportion of success with noise (beta 5)"].holds)
        self.assertTrue(by["connectivity drops with noise, clearly at beta 5"].holds)
        self.assertTrue(by["the drop is hardly noticeable at beta 2"].holds)


class SignTest(unittest.TestCase):
    def test_against_scipy(self):
        # scipy.stats.binomtest(k, n).pvalue: 0.0625, 0.021484375, 0.34375, 0.04138946533203125.
        for k, n, p in ((5, 5, 0.0625), (9, 10, 0.021484375), (3, 10, 0.34375), (15, 20, 0.04138946533203125)):
            self.assertAlmostEqual(stats.sign_test(k, n), p, places=12)
        self.assertEqual(stats.sign_test(0, 0), 1.0)


class ChiSquare(unittest.TestCase):
    def test_against_scipy(self):
        # scipy.stats.chisquare(counts): statistic and p below.
        for counts, chi2, p in (([20, 5, 5, 5, 5, 5, 5], 27.0, 0.00014480755349931913),
                                ([31, 29, 35, 30, 28, 33, 34], 1.3272727272727274, 0.9701325789942089),
                                ([12, 3], 5.4, 0.02013675155034633),
                                ([40, 31, 25, 30, 38, 27, 29], 5.909090909090909, 0.4334505459917354)):
            c2, pv = stats.chi_square_uniform(counts)
            self.assertAlmostEqual(c2, chi2, places=10)
            self.assertAlmostEqual(pv, p, places=10)
        self.assertEqual(stats.chi_square_uniform([5]), (0.0, 1.0))
        self.assertEqual(stats.chi_square_uniform([0, 0, 0]), (0.0, 1.0))


class Rules(unittest.TestCase):
    """The rules of claims.py on runs made up so that the answer is known."""

    def rows(self, pairs):
        return [{"x": str(i % 3), "a": str(a), "b": str(b), "label": "l", "connected_final": "1"} for i, (a, b) in
                enumerate(pairs)]

    def test_below_needs_a_significant_majority(self):
        import claims
        self.assertTrue(claims.below(self.rows([(1, 2)] * 9 + [(2, 1)]), "a", "b", "", "").holds)    # 9 of 10: p 0.021
        self.assertFalse(claims.below(self.rows([(1, 2)] * 7 + [(2, 1)] * 3), "a", "b", "", "").holds)  # p 0.34
        self.assertFalse(claims.below(self.rows([(2, 1)] * 10), "a", "b", "", "").holds)
        # Ties and missing values do not count.
        self.assertEqual(claims.below(self.rows([(1, 1)] * 5 + [(1, 2)] * 5), "a", "b", "", "").ours, "5 of 5 runs, p 0.062")

    def test_no_difference_fails_on_a_clear_trend(self):
        import claims
        flat = [{"x": str(i % 4), "y": str((i * 7) % 5)} for i in range(40)]
        rising = [{"x": str(i % 4), "y": str(i % 4 + 0.01 * i)} for i in range(40)]
        self.assertTrue(claims.no_difference(flat, "x", "y", "", "").holds)
        self.assertFalse(claims.no_difference(rising, "x", "y", "", "").holds)

    def test_ordered_names_the_cells_out_of_order(self):
        import claims
        c = claims.ordered([("a", [1, 2, 3]), ("b", [1, 3, 2]), ("c", [1, None])], "", "", "")
        self.assertFalse(c.holds)
        self.assertEqual(c.ours, "1 of 3 cells (not: b, c)")
        self.assertTrue(claims.ordered([("a", [1, 2])], "", "", "").holds)

    def test_text_keys_select_as_text(self):
        import claims
        runs = [{"label": "all", "v": "1"}, {"label": "radio_2", "v": "2"}, {"label": "all", "v": "3"}]
        self.assertEqual(claims.values(runs, "v", label="all"), [1.0, 3.0])
        self.assertEqual(claims.levels(runs, "label"), ["all", "radio_2"])


class Grids(unittest.TestCase):
    def test_the_sweep_files_run_the_thesis_grids(self):
        if not SWARM or not os.path.exists(SWARM):
            self.skipTest(f"no swarm binary ({SWARM}): a build without it (the sanitizer build of unit tests only)")
        for file, want in THESIS_GRIDS.items():
            out = subprocess.run([SWARM, "sweep", os.path.join(EXPERIMENTS, file), "--dry-run"], capture_output=True,
                                 text=True, check=True).stdout
            head = out.splitlines()[0]
            m = re.search(r"(\d+) cells x (\d+) seeds", head)
            self.assertIsNotNone(m, head)
            cells = [line.strip().split(": ", 1) for line in out.splitlines()[1:] if ": " in line]
            grid = {}
            for name, c in cells:
                kv = dict(re.findall(r"(\S+?)=(\[[^\]]*\]|\S+)", c))
                label = re.search(r"label-([A-Za-z0-9_]+?)(_[a-z.]+-|$)", name)
                if label:  # `label` names the cell only (the runs never see it)
                    kv["label"] = label.group(1)
                for k in want:
                    if k in ("fixed", "seeds"):
                        continue
                    grid.setdefault(k, [])
                    if kv[k] not in grid[k]:
                        grid[k].append(kv[k])
                for k, v in want["fixed"].items():
                    self.assertEqual(kv.get(k), v, f"{file}: {k}")
            for k in grid:
                self.assertEqual(sorted(grid[k], key=_order), sorted(want[k], key=_order), f"{file}: {k}")
            self.assertEqual(int(m.group(2)), want["seeds"], file)


class CommittedRecord(unittest.TestCase):
    def test_the_readme_and_cells_are_what_runs_csv_gives(self):
        with open(record.README) as f:
            text = f.read()
        self.assertEqual(record.render(text), text, "deploy/experiments/README.md: run deploy/experiments/record.py tables")
        for name in record.own_data():
            with open(os.path.join(record.DATA, name, "cells.csv")) as f:
                self.assertEqual(f.read(), record.cells_csv(name), f"data/{name}/cells.csv")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        SWARM = sys.argv.pop(1)
    unittest.main()
