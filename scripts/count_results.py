#!/usr/bin/env python3
"""Counts the results of scripts/test so that the count cannot pass what did not pass.

Inputs: the results folder (JUnit XML of every test, searched recursively), and what says which
results must be there:
  --registered  ctest --show-only=json-v1 of the build: every test catkin registered, with its
                result file (each runs through catkin's run_tests.py --return-code);
  --ctest-junit ctest --output-junit of the run: each test's exit status;
  --manifest    the manifest of cmake/test_helpers.cmake (target, kind, file a line);
  --source-dir  the package: every test source in test/ must be in the manifest;
  --require-exit-status  every rostest test node must have left its exit status beside its
                results (scripts/record_exit, the launch-prefix of each <test>);
  --sanitizer-manifest  the list scripts/test_sanitizers.sh writes before it runs anything: one
                file a line (relative to the list's folder) that the step must leave, a JUnit
                result (NAME.xml) or a unit test's exit status (NAME.exit).

With --manifest and --source-dir, every test case (TEST, TEST_F, TEST_P, TYPED_TEST, ...) of
every gtest source of a registered test must be in a result file of the normal run (not the
sanitizer step's folder): a case that no gtest filter of a launch file selects runs nowhere.
Disabled cases (DISABLED_) are exempt.

Counting: a test case passes when its result file says so and its binary exited 0. Failures,
errors, skipped cases (GTEST_SKIP, or every case of a fixture whose SetUpTestSuite failed),
missing result files, unregistered test sources, test cases of a registered source that ran
nowhere, non-zero exit statuses, results the sanitizer step listed but did not leave, and failed
--check steps each count as a failure and are named on a line "FAILED: ...". Disabled cases
(DISABLED_) are named and counted neither way. rostest's own result files (rostest-*.xml: one
case per <test> node, "the process ran") count their failures but not their passes; nor do the
checks (--check, --smoke), which are reported on their own line.

Prints each failure, then the line "N passed, N failed"; exits 1 on any failure or when no test
case passed.
"""
import argparse
import glob
import json
import os
import re
import shlex
import sys
import xml.etree.ElementTree as ET

TEST_MACRO = re.compile(r"^\s*(TEST|TEST_F|TEST_P|TYPED_TEST)\s*\(", re.M)
# A test case's definition: the macro, the suite (fixture) and the case name.
TEST_CASE = re.compile(
    r"^[ \t]*(TEST|TEST_F|TEST_P|TYPED_TEST|TYPED_TEST_P)\s*\(\s*(\w+)\s*,\s*(\w+)\s*\)", re.M)
# The smoke run's success rate (14 episodes; README "Tests" has the figures over 100 seeds).
SMOKE_MIN_RATE = 0.85
# The sanitizer step's results (scripts/test_sanitizers.sh), inside the results folder.
SANITIZER_DIR = "sanitizers"


class Count:
    def __init__(self):
        self.passed = 0
        self.failures = []
        self.skipped = []
        self.disabled = []
        self.checks_passed = []

    def fail(self, text):
        self.failures.append(text)


def rostest_launch(command):
    """The launch file of a registered rostest command, or None."""
    joined = " ".join(command)
    if "rostest" not in joined:
        return None
    tests = [t for t in shlex.split(joined) if t.endswith(".test")]
    return tests[-1] if tests else None


def registered_tests(path, count):
    """[(ctest name, result file, launch file or None)] from ctest --show-only=json-v1."""
    try:
        with open(path) as fh:
            info = json.load(fh)
    except (OSError, ValueError) as e:
        count.fail(f"the list of registered tests {path} is unreadable: {e}")
        return []
    tests = []
    for t in info.get("tests", []):
        cmd = t.get("command", [])
        result = None
        for i, part in enumerate(cmd):
            if part.endswith("run_tests.py") and i + 1 < len(cmd):
                result = cmd[i + 1]
        if result is None:
            count.fail(f"{t.get('name')}: registered without a result file (not through catkin)")
            continue
        tests.append((t.get("name"), result, rostest_launch(cmd)))
    if not tests:
        count.fail(f"no test is registered ({path})")
    return tests


def launch_test_names(launch, count):
    try:
        root = ET.parse(launch).getroot()
    except (OSError, ET.ParseError) as e:
        count.fail(f"{launch}: unreadable launch file: {e}")
        return []
    return [t.get("test-name") for t in root.iter("test")]


def read_manifest(path, count):
    rows = []
    try:
        with open(path) as fh:
            for line in fh:
                parts = line.rstrip("\n").split("\t")
                if len(parts) == 3:
                    rows.append(parts)
    except OSError as e:
        count.fail(f"the test manifest {path} is unreadable: {e}")
    return rows


def check_sources(source_dir, manifest, count):
    """Every test source in test/ is built or run by a registered test."""
    listed = {f for _, _, f in manifest}
    launch_types = set()
    for _, kind, f in manifest:
        if kind == "rostest":
            try:
                root = ET.parse(os.path.join(source_dir, f)).getroot()
                launch_types.update(t.get("type") for t in root.iter("test"))
            except (OSError, ET.ParseError):
                pass  # reported with the registered tests
    test_dir = os.path.join(source_dir, "test")
    for path in sorted(glob.glob(os.path.join(test_dir, "**", "*"), recursive=True)):
        rel = os.path.relpath(path, source_dir)
        name = os.path.basename(path)
        if path.endswith((".cpp", ".cc")):
            with open(path, errors="replace") as fh:
                if not TEST_MACRO.search(fh.read()):
                    continue
        elif path.endswith(".test"):
            pass
        elif path.endswith(".py") and name.startswith("test_"):
            if name in launch_types:
                continue
        else:
            continue
        if rel not in listed:
            count.fail(f"{rel}: a test source that no registered test builds or runs "
                       "(register it with ape_add_* in cmake/)")


def check_manifest_registered(manifest, tests, count):
    names = {n for n, _, _ in tests}
    launches = {os.path.realpath(l) for _, _, l in tests if l}
    for target, kind, f in manifest:
        if kind == "gtest" and not any(n.endswith(f"_gtest_{target}") for n in names):
            count.fail(f"{target}: in the manifest but not registered with ctest")
        if kind == "pyunit" and not any(n.endswith(f"_pyunit_{target}") for n in names):
            count.fail(f"{target}: in the manifest but not registered with ctest")
        if kind == "rostest" and not any(l.endswith(os.sep + f) for l in launches):
            count.fail(f"{f}: in the manifest but no registered rostest runs it")


def count_file(path, count, failed_files, seen=None):
    """Counts the cases of one result file; adds (classname, name) of each to `seen`."""
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        count.fail(f"unreadable result file {path}: {e}")
        failed_files.add(path)
        return
    wrapper = os.path.basename(path).startswith("rostest-")
    cases = list(root.iter("testcase"))
    if not cases:
        count.fail(f"{os.path.basename(path)} holds no test case")
        failed_files.add(path)
        return
    for c in cases:
        name = f"{c.get('classname')}.{c.get('name')}"
        if seen is not None and not wrapper:
            seen.add((c.get("classname") or "", c.get("name") or ""))
        if c.find("failure") is not None or c.find("error") is not None:
            count.fail(name)
            failed_files.add(path)
        elif c.get("status") == "notrun" or c.get("result") == "suppressed":
            count.disabled.append(name)
        elif c.find("skipped") is not None or c.get("result") == "skipped":
            count.skipped.append(name)
        elif not wrapper:
            count.passed += 1


def source_cases(path):
    """[(macro, suite, name)] of the test cases defined in a C++ source."""
    try:
        with open(path, errors="replace") as fh:
            text = fh.read()
    except OSError:
        return []
    return TEST_CASE.findall(text)


def case_ran(macro, suite, name, seen):
    """Whether a case of `suite`/`name` defined by `macro` is among the (classname, name) seen.
    TEST and TEST_F: exactly Suite.Name. TEST_P: Prefix/Suite.Name/k for its instantiations;
    TYPED_TEST(_P): (Prefix/)Suite/k.Name for its types."""
    if macro in ("TEST", "TEST_F"):
        return (suite, name) in seen
    for cls, n in seen:
        if suite not in cls.split("/"):
            continue
        if macro == "TEST_P" and n.split("/")[0] == name and cls.split("/")[-1] == suite:
            return True
        if macro.startswith("TYPED_TEST") and n == name:
            return True
    return False


def check_cases_ran(source_dir, manifest, seen, count):
    """Every case of every gtest source of the manifest is in a result file of the run."""
    sources = {}
    for target, kind, f in manifest:
        if kind in ("gtest", "rostest_gtest") and f.endswith((".cpp", ".cc", ".h")):
            sources.setdefault(target, [])
            if f not in sources[target]:
                sources[target].append(f)
    for target, files in sources.items():
        missing, total = [], 0
        for f in files:
            for macro, suite, name in source_cases(os.path.join(source_dir, f)):
                if suite.startswith("DISABLED_") or name.startswith("DISABLED_"):
                    continue
                total += 1
                if not case_ran(macro, suite, name, seen):
                    missing.append((f, suite, name))
        if total and len(missing) == total:
            # Its result files are missing (named above): one line, not one per case.
            count.fail(f"{target}: none of its {total} test cases is in the results")
            continue
        for f, suite, name in missing:
            count.fail(f"{suite}.{name} ({f}): in no result file of the run (does a launch "
                       "file's --gtest_filter leave it out?)")


def check_sanitizer_manifest(path, count, failed_real):
    """Every file the sanitizer step's list names is there; a unit test's exit status (NAME.exit)
    is 0 unless its results (NAME.xml, NAME.sanitizer.xml) show the failure."""
    try:
        with open(path) as fh:
            expected = [line.strip() for line in fh if line.strip()]
    except OSError as e:
        count.fail(f"sanitizers: no list of the expected results ({e}); did the step start?")
        return
    if not expected:
        count.fail(f"sanitizers: the list of expected results {path} is empty")
    folder = os.path.dirname(path)
    for rel in expected:
        f = os.path.join(folder, rel)
        if not os.path.exists(f):
            what = "exit status" if rel.endswith(".exit") else "result file"
            count.fail(f"sanitizers: no {what} {rel} (the run died before writing it?)")
            continue
        if not rel.endswith(".exit"):
            continue
        with open(f) as fh:
            rc = fh.read().strip()
        stem = f[:-len(".exit")]
        shown = {os.path.realpath(stem + ".xml"), os.path.realpath(stem + ".sanitizer.xml")}
        if rc != "0" and not shown & failed_real:
            count.fail(f"sanitizers: {os.path.basename(stem)} exited with status {rc or '?'} "
                       "although its results show no failure")


def ctest_statuses(path, count):
    """{ctest name: passed?} from ctest --output-junit."""
    try:
        root = ET.parse(path).getroot()
    except (OSError, ET.ParseError) as e:
        count.fail(f"the ctest report {path} is missing or unreadable: {e}")
        return None
    return {c.get("name"): c.get("status") == "run" and c.find("failure") is None
            for c in root.iter("testcase")}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("results")
    ap.add_argument("--registered")
    ap.add_argument("--ctest-junit")
    ap.add_argument("--manifest")
    ap.add_argument("--source-dir")
    ap.add_argument("--require-exit-status", action="store_true")
    ap.add_argument("--sanitizer-manifest")
    ap.add_argument("--allow-skipped", action="store_true",
                    help="report skipped cases without counting them as failures")
    ap.add_argument("--smoke")
    ap.add_argument("--smoke-rc", type=int, default=0)
    ap.add_argument("--check", action="append", default=[],
                    help="NAME=RC: a further step that passed when RC is 0")
    a = ap.parse_args(argv)
    count = Count()

    failed_files = set()
    files = sorted(glob.glob(os.path.join(a.results, "**", "*.xml"), recursive=True))
    sanitizer_dir = os.path.realpath(os.path.dirname(a.sanitizer_manifest) if a.sanitizer_manifest
                                     else os.path.join(a.results, SANITIZER_DIR))
    seen = set()  # (classname, name) of every case of the normal run
    for f in files:
        normal = not os.path.realpath(f).startswith(sanitizer_dir + os.sep)
        count_file(f, count, failed_files, seen if normal else None)
    real_files = {os.path.realpath(f) for f in files}
    failed_real = {os.path.realpath(f) for f in failed_files}

    tests = registered_tests(a.registered, count) if a.registered else []
    expected_of = {}
    for name, result, launch in tests:
        expected = [result]
        if launch:
            base = os.path.dirname(result)
            expected += [os.path.join(base, f"rosunit-{n}.xml")
                         for n in launch_test_names(launch, count)]
        expected_of[name] = expected
        for x in expected:
            if os.path.realpath(x) not in real_files:
                count.fail(f"{name}: no result file {x}")
                continue
            if launch and x != result and a.require_exit_status:
                status_file = x[:-len(".xml")] + ".exit"
                try:
                    with open(status_file) as fh:
                        rc = fh.read().strip()
                except OSError:
                    count.fail(f"{os.path.basename(x)}: no exit status recorded ({status_file}; "
                               "is launch-prefix=\"$(optenv APE_TEST_LAUNCH_PREFIX)\" set?)")
                    continue
                # A node whose results show a failure exits non-zero for it: not a second one.
                if rc != "0" and os.path.realpath(x) not in failed_real:
                    count.fail(f"{os.path.basename(x)[len('rosunit-'):-4]}: the test node exited "
                               f"with status {rc} after writing its results")

    if a.ctest_junit:
        statuses = ctest_statuses(a.ctest_junit, count)
        if statuses is not None:
            for name, _, _ in tests:
                if name not in statuses:
                    count.fail(f"{name}: registered but not run by ctest")
                elif not statuses[name]:
                    shown = [x for x in expected_of.get(name, [])
                             if os.path.realpath(x) in failed_real]
                    if not shown:
                        count.fail(f"{name}: exited non-zero although its results show no "
                                   "failure (a crash after the results were written?)")

    if a.manifest:
        manifest = read_manifest(a.manifest, count)
        if tests:
            check_manifest_registered(manifest, tests, count)
        if a.source_dir:
            check_sources(a.source_dir, manifest, count)
            check_cases_ran(a.source_dir, manifest, seen, count)
    if a.sanitizer_manifest:
        check_sanitizer_manifest(a.sanitizer_manifest, count, failed_real)

    if a.smoke:
        ok = a.smoke_rc == 0
        why = f"exit code {a.smoke_rc}"
        if ok:
            try:
                with open(a.smoke) as fh:
                    summary = json.loads(fh.read().strip().splitlines()[-1])
                # A smoke run: the tool works end to end and the planner finds the letters.
                # Measured (README "Tests"): 13 or 14 of 14 for every seed of 1..100, 14 at
                # seed 7; a planner with N_sim 1 or 4 at most 7 of 14, one with a twentieth
                # of its simulations (N_sim 10) 11 of 14 at seed 7. At least 12 of 14.
                ok = summary["episodes"] >= 14 and summary["success_rate"] >= SMOKE_MIN_RATE
                why = f"episodes {summary['episodes']}, success_rate {summary['success_rate']}"
            except (OSError, ValueError, KeyError, IndexError, TypeError) as e:
                ok, why = False, f"no JSON summary ({e})"
        if ok:
            count.checks_passed.append("smoke run")
        else:
            count.fail(f"ape_experiment smoke run: {why}")
    for check in a.check:
        name, _, rc = check.rpartition("=")
        if rc == "0":
            count.checks_passed.append(name)
        else:
            count.fail(f"{name} (exit code {rc})")

    for s in count.skipped:
        if a.allow_skipped:
            print(f"SKIPPED: {s}")
        else:
            count.fail(f"{s} was skipped")
    for d in count.disabled:
        print(f"DISABLED: {d}")
    for f in count.failures:
        print(f"FAILED: {f}")
    if count.skipped or count.disabled:
        print(f"{len(count.skipped)} skipped, {len(count.disabled)} disabled (not passes)")
    if count.checks_passed:
        print(f"checks passed (not counted as tests): {', '.join(count.checks_passed)}")
    failed = len(count.failures)
    print(f"{count.passed} passed, {failed} failed")
    return 1 if failed or count.passed == 0 else 0


if __name__ == "__main__":
    sys.exit(main())
