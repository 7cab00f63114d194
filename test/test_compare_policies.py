#!/usr/bin/env python3
"""Unit test of scripts/compare_policies.py on made-up runs: the rows pair by episode, the
success and moves columns are what the rows say, the paired differences are against the
first run, and a CSV it cannot read is refused with a message, not a traceback.

Run: test_compare_policies.py [--junit FILE]  (registered by ape_add_pyunit).
"""
import contextlib
import io
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import compare_policies as cp  # noqa: E402  (scripts/compare_policies.py)
import pyunit_junit  # noqa: E402  (test/pyunit_junit.py)

HEADER = "episode,object,seed,steps,success,policy\n"


def write(d, name, rows, header=HEADER):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        f.write(header)
        for r in rows:
            f.write(",".join(str(x) for x in r) + "\n")
    return path


class ComparePoliciesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        d = self.tmp.name
        # Ten episodes of two letters; the reference succeeds in all at 40 moves, the other
        # fails episode 3 and takes 30 moves elsewhere (10 fewer in each pair).
        self.ref = write(d, "a.csv", [(i, "QJ"[i % 2], 100 + i, 40, 1, "pomcp") for i in range(10)])
        self.other = write(d, "b.csv", [(i, "QJ"[i % 2], 100 + i, 100 if i == 3 else 30,
                                         0 if i == 3 else 1, "sweep") for i in range(10)])

    def tearDown(self):
        self.tmp.cleanup()

    def run_main(self, *args):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            code = cp.main(list(args))
        return code, out.getvalue(), err.getvalue()

    def test_the_table_says_what_the_rows_say(self):
        code, out, _ = self.run_main(self.ref, self.other, "--per-object")
        self.assertEqual(code, 0)
        lines = out.splitlines()
        ref = next(line for line in lines if line.startswith("| pomcp |"))
        other = next(line for line in lines if line.startswith("| sweep |"))
        self.assertIn("| 10 | 1.000 [", ref)
        self.assertIn("| 40.0 [40.0, 40.0] |", ref)
        self.assertIn("| 10 | 0.900 [", other)
        self.assertIn("| 30.0 [30.0, 30.0] |", other)
        self.assertIn("-0.100 [", other)          # success against the reference
        self.assertIn("of 10, p = 1", other)      # one discordant pair: McNemar p = 1
        self.assertIn("-10.0 [-10.0, -10.0] over 9 |", other)  # moves, both succeeded
        # Every episode: nine at -10 and the failure at +60 (100 against 40): -3.0.
        self.assertIn("over 9 | -3.0 [", other)
        self.assertIn("| J | 5/5, 40.0 moves | 4/5, 30.0 moves |", lines)
        self.assertIn("| Q | 5/5, 40.0 moves | 5/5, 30.0 moves |", lines)

    def test_rows_pair_by_episode_not_by_line(self):
        d = self.tmp.name
        rows = [(i, "QJ"[i % 2], 100 + i, 40 - i, 1, "greedy") for i in range(10)]
        shuffled = write(d, "c.csv", rows[5:] + rows[:5])
        _, out, _ = self.run_main(self.ref, shuffled)
        # 40 - i against 40: the mean difference is -4.5 whatever the order of the lines.
        self.assertIn("-4.5 [", out)

    def test_a_csv_it_cannot_read_is_refused_by_name(self):
        d = self.tmp.name
        bad = write(d, "bad.csv", [(1, 2)], header="episode,steps\n")
        mixed = write(d, "mixed.csv", [(0, "Q", 1, 40, 1, "pomcp"), (1, "Q", 2, 40, 1, "sweep")])
        for path, words in ((bad, "no rows with the columns"), (mixed, "several policies"),
                            (os.path.join(d, "missing.csv"), "No such file")):
            code, out, err = self.run_main(self.ref, path)
            self.assertEqual(code, 2, path)
            self.assertIn(words, err)
            self.assertEqual(out, "")

    def test_old_rows_without_a_policy_column_take_the_file_name(self):
        d = self.tmp.name
        old = write(d, "sweep_run.csv", [(i, "Q", 100 + i, 40, 1) for i in range(10)],
                    header="episode,object,seed,steps,success\n")
        _, out, _ = self.run_main(self.ref, old)
        self.assertIn("| sweep_run | 10 |", out)


if __name__ == "__main__":
    pyunit_junit.main(ComparePoliciesTest, "ComparePolicies")
