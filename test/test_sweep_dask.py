#!/usr/bin/python3
"""The sweep through a Dask scheduler gives the same results as the local runner.

Runs scripts/sweep.py --quick --world grid twice, once with local processes (--jobs 2) and
once through a LocalCluster of two Dask workers (--scheduler local:2), and compares every
setting's CSV row for row and its JSON summary, ignoring only the timing columns
(sweep.TIMING_COLUMNS, sweep.TIMING_SUMMARY_KEYS). Exits 1 on any difference.

  test/test_sweep_dask.py [--bin PATH/ape_experiment] [--junit results.xml] [--keep DIR]

Needs python3-distributed (Debian) and a built ape_experiment (default: the workspace's).
"""
import argparse
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts"))
import sweep  # noqa: E402


def run_sweep(bin_path, out, extra):
    cmd = [sys.executable, os.path.join(ROOT, "scripts/sweep.py"), "--quick", "--world", "grid",
           "--bin", bin_path, "--out", out] + extra
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    return p.returncode, p.stdout, time.time() - t0


def read_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return (rows[0], rows[1:]) if rows else ([], [])


def strip_timing(x):
    if isinstance(x, dict):
        return {k: strip_timing(v) for k, v in x.items() if k not in sweep.TIMING_SUMMARY_KEYS}
    if isinstance(x, list):
        return [strip_timing(v) for v in x]
    return x


def compare_setting(local_dir, dask_dir, rel):
    """The differences (a list of messages) between the two runs' CSV and JSON of a setting."""
    problems = []
    hl, rl = read_rows(os.path.join(local_dir, rel))
    hd, rd = read_rows(os.path.join(dask_dir, rel))
    if hl != hd:
        return ["headers differ: %s vs %s" % (hl, hd)]
    if not rl:
        problems.append("no rows in the local run")
    if len(rl) != len(rd):
        problems.append("%d rows locally, %d through Dask" % (len(rl), len(rd)))
    keep = [i for i, h in enumerate(hl) if h not in sweep.TIMING_COLUMNS]
    for n, (a, b) in enumerate(zip(rl, rd)):
        diff = [hl[i] for i in keep if a[i] != b[i]]
        if diff:
            problems.append("row %d differs in %s" % (n, ", ".join(diff)))
    jl, jd = (os.path.join(d, rel[:-4] + ".json") for d in (local_dir, dask_dir))
    with open(jl) as f1, open(jd) as f2:
        if strip_timing(json.load(f1)) != strip_timing(json.load(f2)):
            problems.append("JSON summaries differ (timing keys ignored)")
    return problems


def write_junit(path, cases, wall):
    suite = ET.Element("testsuite", name="sweep_dask", tests=str(len(cases)),
                       failures=str(sum(1 for _, p, _ in cases if p)), errors="0", time="%.1f" % wall)
    for name, problems, t in cases:
        c = ET.SubElement(suite, "testcase", classname="sweep_dask", name=name, time="%.1f" % t)
        if problems:
            ET.SubElement(c, "failure", message=problems[0][:200]).text = "\n".join(problems)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    ET.ElementTree(suite).write(path, encoding="utf-8", xml_declaration=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--bin", help="ape_experiment (default: the build workspace's)")
    ap.add_argument("--junit", help="write a JUnit XML result file here")
    ap.add_argument("--workers", type=int, default=2, help="Dask workers of the LocalCluster")
    ap.add_argument("--keep", help="write both sweeps under this directory and keep them")
    a = ap.parse_args()
    bin_path = a.bin or sweep.default_bin()
    t0 = time.time()
    base = a.keep or tempfile.mkdtemp(prefix="ape_sweep_dask_")
    local_dir, dask_dir = os.path.join(base, "local"), os.path.join(base, "dask")
    cases = []
    try:
        rc, log, t = run_sweep(bin_path, local_dir, ["--jobs", "2"])
        cases.append(("local_runner", [] if rc == 0 else ["exit code %d\n%s" % (rc, log[-3000:])], t))
        print("local runner: exit %d, %.1f s" % (rc, t))
        rc, log, t = run_sweep(bin_path, dask_dir, ["--scheduler", "local:%d" % a.workers])
        cases.append(("dask_runner", [] if rc == 0 else ["exit code %d\n%s" % (rc, log[-3000:])], t))
        print("Dask runner (local:%d): exit %d, %.1f s" % (a.workers, rc, t))
        if all(not p for _, p, _ in cases):
            with open(os.path.join(local_dir, "sweep.json")) as f:
                settings = [s["csv"] for s in json.load(f)["settings"]]
            if not settings:
                cases.append(("settings", ["the quick sweep has no settings"], 0.0))
            for rel in settings:
                t1 = time.time()
                try:
                    problems = compare_setting(local_dir, dask_dir, rel)
                except (OSError, ValueError) as e:  # a missing or unreadable file
                    problems = ["cannot compare: %s" % e]
                cases.append((rel[:-4].replace("/", "."), problems, time.time() - t1))
                print("%-55s %s" % (rel, "identical" if not problems else "DIFFERENT: " + "; ".join(problems)))
    finally:
        if not a.keep:
            shutil.rmtree(base, ignore_errors=True)
    wall = time.time() - t0
    failed = [n for n, p, _ in cases if p]
    for n, p, _ in cases:
        if p and n.endswith("runner"):
            print("FAILED %s: %s" % (n, p[0]))
    print("sweep_dask: %d cases, %d failed, %.1f s (timing columns ignored: %s)" % (
        len(cases), len(failed), wall, ", ".join(sweep.TIMING_COLUMNS)))
    if a.junit:
        write_junit(a.junit, cases, wall)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
