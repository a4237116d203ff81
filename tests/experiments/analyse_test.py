#!/usr/bin/env python3
"""deploy/experiments/readings/analyse.py: the success definitions on synthetic metrics,
Fisher's exact test against values computed by hand, and the committed record's tables
against its committed runs.csv (fails when a number of the README drifts from its data)."""
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
READINGS = os.path.join(HERE, "..", "..", "deploy", "experiments", "readings")
sys.path.insert(0, READINGS)
import analyse  # noqa: E402


def samples(pattern, every=1000):
    """'1' connected, '0' not, one character per sample from step 0."""
    return [(i * every, c == "1") for i, c in enumerate(pattern)]


class SuccessDefinitions(unittest.TestCase):
    def test_a_break_of_two_samples_is_longer_than_1000_steps(self):
        self.assertTrue(analyse._success_sampled(samples("1111011110"), 1000))   # breaks of one sample
        self.assertTrue(analyse._success_sampled(samples("11100111"), 1000))     # 2 samples: 1000 steps, not longer
        self.assertFalse(analyse._success_sampled(samples("111000111"), 1000))   # 3 samples: 2000 > 1000

    def test_the_break_that_ended_success(self):
        s = samples("1110001101")
        self.assertEqual(analyse._break(s, 5000), (3000, 3))
        self.assertEqual(analyse._break(s, None), ("", ""))
        self.assertEqual(analyse._break(samples("11000"), 4000), (2000, 3))


class Fisher(unittest.TestCase):
    def test_against_hand_computed_values(self):
        # 10/10 against 26/50: the p = 0.004.
        self.assertAlmostEqual(analyse.fisher_two_sided(10, 10, 26, 50), 0.00402, places=4)
        # 1/2 against 1/2: every table is as likely or likelier: p = 1.
        self.assertAlmostEqual(analyse.fisher_two_sided(1, 2, 1, 2), 1.0)
        # 3/3 against 0/3: p = 2 / C(6, 3) = 0.1.
        self.assertAlmostEqual(analyse.fisher_two_sided(3, 3, 0, 3), 0.1)
        self.assertAlmostEqual(analyse.fisher_two_sided(0, 3, 3, 3), 0.1)


class Findings(unittest.TestCase):
    def runs(self, table):
        rows = []
        for (beta, noise), (k, n, turn) in table.items():
            for i in range(n):
                rows.append({"label": "x", "robots": "20", "beta": str(beta), "noise": str(noise), "seed": str(i),
                             "status": "completed", "successful": "1" if i < k else "0",
                             "success_1000": "1" if i < k else "0", "success_end": "1" if i < k else "0",
                             "edge_connectivity": "2", "turn": str(turn)})
        return rows

    def test_a_reading_that_reproduces_beta_2_and_noise(self):
        cs = analyse.cells(self.runs({(1, 0.02): (5, 30, .2), (2, 0.0): (29, 30, .2), (2, 0.02): (28, 30, .25),
                                      (2, 0.1): (27, 30, .35)}))
        f = analyse.findings(cs, "x", "successful")
        self.assertEqual(f, {"4.18 beta 2 very good": True, "4.18 beta 1 not enough": True, "beta 1 is enough": False,
                             "4.21 no drop with noise": True, "over-reactive, no loss": True})

    def test_the_literal_reading_as_measured_before(self):
        cs = analyse.cells(self.runs({(1, 0.02): (0, 30, .2), (2, 0.0): (30, 30, .2), (2, 0.02): (17, 30, .25),
                                      (2, 0.1): (15, 30, .35)}))
        f = analyse.findings(cs, "x", "successful")
        self.assertFalse(f["4.18 beta 2 very good"])
        self.assertFalse(f["4.21 no drop with noise"])
        self.assertFalse(f["over-reactive, no loss"])


class CommittedRecord(unittest.TestCase):
    def test_readme_tables_are_the_data_s(self):
        runs = os.path.join(READINGS, "runs.csv")
        readme = os.path.join(READINGS, "README.md")
        if not os.path.exists(runs):
            self.skipTest("no committed runs.csv")
        self.assertEqual(analyse.main(["analyse.py", "check", runs, readme]), 0)


if __name__ == "__main__":
    unittest.main()
