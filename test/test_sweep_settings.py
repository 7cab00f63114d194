#!/usr/bin/env python3
"""Unit test of scripts/sweep.py's settings: the shipped sweep expands, the planner's settings
keep the names they had before policies existed, each policy of a group is its own setting
with its own name and --policy, a group's start is every command's --start and its
continuous --continuous, distractor_colour --distractor-colour, and an unknown policy or
distractor colour stops the sweep with a message.

Run: test_sweep_settings.py [--junit FILE]  (registered by ape_add_pyunit).
"""
import argparse
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import pyunit_junit  # noqa: E402  (test/pyunit_junit.py)
import sweep  # noqa: E402  (scripts/sweep.py)

SWEEP = os.path.join(HERE, "..", "config", "sweep.yaml")


def args():
    return argparse.Namespace(search_config="ape.yaml", bin="ape_experiment", objects="o.yaml",
                              urdf="p.urdf", world="grid")


class SweepSettingsTest(unittest.TestCase):
    def test_the_shipped_sweep_has_the_policies_side_by_side(self):
        settings = sweep.expand(sweep.load_config(SWEEP))
        names = {(s["group"], s["name"]) for s in settings}
        self.assertEqual(len(names), len(settings), "two settings of a group share a name")
        for group in ("policies", "policies_mid"):
            mine = [s for s in settings if s["group"] == group]
            self.assertEqual(sorted(s["policy"] for s in mine), ["greedy", "oracle", "pomcp",
                                                                  "sweep"])
            self.assertEqual(len({s["seed"] for s in mine}), 1, "the policies see other scenes")
        # The planner's settings keep their names: no suffix for pomcp.
        self.assertIn(("letters_pose", "search_pose_grid_n200_k200_d0"), names)
        self.assertIn(("policies", "search_pose_grid_n200_k200_d0"), names)
        self.assertIn(("policies", "search_pose_grid_n200_k200_d0_oracle"), names)

    def test_commands_name_the_policy_and_the_start(self):
        cfg = {"defaults": {"objects": [], "phase": "search", "observation": "grid",
                            "placement": "flat", "distractors": 0, "n_sim": 20, "particles": 20,
                            "episodes": 1, "seed": 3, "shards": 1},
               "groups": [{"name": "p", "policy": ["pomcp", "greedy"], "start": "4,5"},
                          {"name": "q"}, {"name": "c", "continuous": True},
                          {"name": "s", "distractor_colour": "same"}]}
        by_name = {(s["group"], s["name"]): sweep.command(args(), s, 0, 1)
                   for s in sweep.expand(cfg)}
        greedy = by_name[("p", "search_grid_n20_k20_d0_greedy")]
        self.assertEqual(greedy[greedy.index("--policy") + 1], "greedy")
        self.assertEqual(greedy[greedy.index("--start") + 1], "4,5")
        pomcp = by_name[("p", "search_grid_n20_k20_d0")]
        self.assertNotIn("--policy", pomcp)  # the planner's commands are what they were
        self.assertIn("--start", pomcp)
        plain = by_name[("q", "search_grid_n20_k20_d0")]
        self.assertNotIn("--policy", plain)
        self.assertNotIn("--start", plain)
        self.assertNotIn("--continuous", plain)
        self.assertIn("--continuous", by_name[("c", "search_grid_n20_k20_d0")])
        self.assertNotIn("--distractor-colour", plain)
        same = by_name[("s", "search_grid_n20_k20_d0")]
        self.assertEqual(same[same.index("--distractor-colour") + 1], "same")

    def test_an_unknown_distractor_colour_stops_the_sweep_by_name(self):
        cfg = {"defaults": {"phase": "search", "observation": "grid", "placement": "flat",
                            "distractors": 2, "n_sim": 20, "particles": 20, "episodes": 1,
                            "seed": 3},
               "groups": [{"name": "bad", "distractor_colour": "red"}]}
        with self.assertRaises(SystemExit) as e:
            sweep.expand(cfg)
        self.assertIn("group bad: distractor_colour 'red'", str(e.exception.code))

    def test_an_unknown_policy_stops_the_sweep_by_name(self):
        cfg = {"defaults": {"phase": "search", "observation": "grid", "placement": "flat",
                            "distractors": 0, "n_sim": 20, "particles": 20, "episodes": 1,
                            "seed": 3},
               "groups": [{"name": "bad", "policy": ["pomcp", "psychic"]}]}
        with self.assertRaises(SystemExit) as e:
            sweep.expand(cfg)
        self.assertIn("group bad: policy 'psychic'", str(e.exception.code))


if __name__ == "__main__":
    pyunit_junit.main(SweepSettingsTest, "SweepSettings")
