#!/usr/bin/env python3
"""Counts gtest/rostest JUnit results (and the experiment smoke run) honestly.

Prints each failure, then the line "N passed, N failed"; exits 1 on any failure or when no
test ran at all.
"""
import argparse
import glob
import json
import os
import sys
import xml.etree.ElementTree as ET


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("results")
    ap.add_argument("--smoke")
    ap.add_argument("--smoke-rc", type=int, default=0)
    ap.add_argument("--check", action="append", default=[],
                    help="NAME=RC: a further check that passed when RC is 0")
    a = ap.parse_args()
    passed = failed = 0
    files = sorted(glob.glob(os.path.join(a.results, "**", "*.xml"), recursive=True))
    for f in files:
        try:
            root = ET.parse(f).getroot()
        except ET.ParseError as e:
            print(f"FAILED: unreadable result file {f}: {e}")
            failed += 1
            continue
        cases = list(root.iter("testcase"))
        if not cases:
            # A test binary that crashed before writing any case.
            print(f"FAILED: {os.path.basename(f)} holds no test case")
            failed += 1
            continue
        for c in cases:
            name = f"{c.get('classname')}.{c.get('name')}"
            if c.find("failure") is not None or c.find("error") is not None:
                failed += 1
                print(f"FAILED: {name}")
            elif c.find("skipped") is not None or c.get("status") == "notrun":
                continue
            else:
                passed += 1
    if a.smoke:
        ok = a.smoke_rc == 0
        why = f"exit code {a.smoke_rc}"
        if ok:
            try:
                with open(a.smoke) as fh:
                    summary = json.loads(fh.read().strip().splitlines()[-1])
                # A smoke run: the tool works end to end and the planner finds the letters
                # (about 0.98 at the reference; a broken planner scores near 0).
                ok = summary["episodes"] >= 14 and summary["success_rate"] >= 0.75
                why = f"episodes {summary['episodes']}, success_rate {summary['success_rate']}"
            except (OSError, ValueError, KeyError, IndexError) as e:
                ok, why = False, f"no JSON summary ({e})"
        if ok:
            passed += 1
        else:
            failed += 1
            print(f"FAILED: ape_experiment smoke run: {why}")
    for check in a.check:
        name, _, rc = check.rpartition("=")
        if rc == "0":
            passed += 1
        else:
            failed += 1
            print(f"FAILED: {name} (exit code {rc})")
    print(f"{passed} passed, {failed} failed")
    return 1 if failed or passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
