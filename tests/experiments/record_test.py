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
THESIS_GRIDS = {
    "beta.yaml": {"beta": ["1", "2", "3", "4", "5", "10", "20", "40"],
                  "robots": ["7", "10", "20", "40", "60", "80", "100"],
                  "fixed": {"cadence": "100", "noise.level": "0.02", "steps": "100000"}, "seeds": 10},
    "noise.yaml": {"beta": ["2", "5"], "noise.level": ["0", "0.02", "0.04", "0.06", "0.08", "0.1"],
                   "fixed": {"robots": "20", "cadence": "100", "steps": "100000"}, "seeds": 30},
}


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
            "turn_whole": str(1 - fwd), "area_whole": str(area * robots), "area_per_robot_whole": str(area)}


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
            cells = [line.split(": ", 1)[1].split() for line in out.splitlines()[1:] if ": " in line]
            grid = {}
            for c in cells:
                kv = dict(a.split("=", 1) for a in c)
                for k in want:
                    if k in ("fixed", "seeds"):
                        continue
                    grid.setdefault(k, [])
                    if kv[k] not in grid[k]:
                        grid[k].append(kv[k])
                for k, v in want["fixed"].items():
                    self.assertEqual(kv.get(k), v, f"{file}: {k}")
            for k in grid:
                self.assertEqual(sorted(grid[k], key=float), want[k], f"{file}: {k}")
            self.assertEqual(int(m.group(2)), want["seeds"], file)


class CommittedRecord(unittest.TestCase):
    def test_the_readme_and_cells_are_what_runs_csv_gives(self):
        with open(record.README) as f:
            text = f.read()
        self.assertEqual(record.render(text), text, "deploy/experiments/README.md: run deploy/experiments/record.py tables")
        for name in record.present():
            with open(os.path.join(record.DATA, name, "cells.csv")) as f:
                self.assertEqual(f.read(), record.cells_csv(name), f"data/{name}/cells.csv")


if __name__ == "__main__":
    if len(sys.argv) > 1:
        SWARM = sys.argv.pop(1)
    unittest.main()
