#!/usr/bin/env python3
"""Unit test of scripts/intervals.py, the study's intervals and paired tests: known values,
the edge cases (no trials, no discordant pairs), and the sizes of the default sweep (more than
a thousand discordant pairs, which once overflowed the exact McNemar test).

Run: test_intervals.py [--junit FILE]  (registered by ape_add_pyunit; scripts/test runs it).
"""
import math
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import intervals as iv  # noqa: E402  (scripts/intervals.py)
import pyunit_junit  # noqa: E402  (test/pyunit_junit.py)


class IntervalsTest(unittest.TestCase):
    def test_wilson_known_values_and_edges(self):
        lo, hi = iv.wilson(10, 10)  # 10 of 10 only says the rate is above 0.72
        self.assertAlmostEqual(lo, 0.7225, places=3)
        self.assertAlmostEqual(hi, 1.0, places=9)
        lo, hi = iv.wilson(5, 10)
        self.assertAlmostEqual(lo, 0.2366, places=3)
        self.assertAlmostEqual(hi, 0.7634, places=3)
        lo, hi = iv.wilson(0, 700)
        self.assertEqual(lo, 0.0)
        self.assertLess(hi, 0.006)
        self.assertTrue(all(math.isnan(x) for x in iv.wilson(0, 0)))

    def test_mcnemar_exact_small_and_at_the_sweeps_size(self):
        self.assertAlmostEqual(iv.mcnemar_exact(0, 5), 2 / 32)  # all five pairs one way
        self.assertEqual(iv.mcnemar_exact(0, 0), 1.0)
        self.assertEqual(iv.mcnemar_exact(7, 7), 1.0)
        p = iv.mcnemar_exact(520, 580)  # 1100 discordant pairs: finite, two-sided, < 0.1
        self.assertTrue(0.05 < p < 0.1, p)
        self.assertEqual(iv.mcnemar_exact(1500, 0), 0.0)  # underflows to 0, no overflow
        self.assertAlmostEqual(iv.mcnemar_exact(3, 9), iv.mcnemar_exact(9, 3))

    def test_newcombe_paired_contains_the_difference_and_stays_in_range(self):
        theta, lo, hi = iv.newcombe_paired(90, 8, 1, 1)
        self.assertAlmostEqual(theta, 0.07)
        self.assertTrue(-1.0 <= lo < theta < hi <= 1.0)
        self.assertGreater(lo, 0.0)  # 8 against 1 discordant pairs out of 100
        theta, lo, hi = iv.newcombe_paired(100, 0, 0, 0)
        self.assertEqual(theta, 0.0)
        self.assertTrue(lo < 0.0 < hi)

    def test_bootstrap_is_seeded_and_covers_the_mean(self):
        xs = [float(i % 17) for i in range(200)]
        a, b = iv.boot_ci(xs), iv.boot_ci(xs)
        self.assertEqual(a, b)
        m = sum(xs) / len(xs)
        self.assertTrue(a[0] < m < a[1])
        d = iv.paired_boot_diff([(x + 1.0, x) for x in xs])
        self.assertAlmostEqual(d[0], 1.0)
        self.assertAlmostEqual(d[1], 1.0)
        self.assertAlmostEqual(d[2], 1.0)


if __name__ == "__main__":
    pyunit_junit.main(IntervalsTest, "Intervals")
