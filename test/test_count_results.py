#!/usr/bin/env python3
"""Unit test of scripts/count_results.py on made-up result folders: each way a run can look
good without being good must end in a failure that names it.

Run: test_count_results.py [--junit FILE]  (registered by ape_add_pyunit; scripts/test runs it).
"""
import contextlib
import importlib.util
import io
import json
import os
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import pyunit_junit  # noqa: E402  (test/pyunit_junit.py)
SCRIPT = os.path.join(HERE, "..", "scripts", "count_results.py")
spec = importlib.util.spec_from_file_location("count_results", SCRIPT)
count_results = importlib.util.module_from_spec(spec)
spec.loader.exec_module(count_results)

PKG = "active_pose_estimation"


def gtest_xml(cases):
    """cases: [(name, kind)] with kind in pass | fail | skip | disabled."""
    out = ['<?xml version="1.0"?>', '<testsuites name="AllTests">', '<testsuite name="S">']
    for name, kind in cases:
        if kind == "pass":
            out.append(f'<testcase name="{name}" status="run" result="completed" classname="S"/>')
        elif kind == "fail":
            out.append(f'<testcase name="{name}" status="run" classname="S">'
                       '<failure message="x"/></testcase>')
        elif kind == "skip":
            out.append(f'<testcase name="{name}" status="run" result="skipped" classname="S">'
                       '<skipped message="x"/></testcase>')
        elif kind == "disabled":
            out.append(f'<testcase name="{name}" status="notrun" result="suppressed" '
                       'classname="S"/>')
    out += ["</testsuite>", "</testsuites>"]
    return "\n".join(out)


class Tree:
    """A package with test sources, a manifest, registered tests, results and a ctest report."""

    def __init__(self, root):
        self.root = root
        self.src = os.path.join(root, "pkg")
        self.results = os.path.join(root, "results")
        self.res = os.path.join(self.results, PKG)
        os.makedirs(os.path.join(self.src, "test", "ros"))
        os.makedirs(self.res)
        self.manifest = []
        self.tests = []
        self.status = {}

    def write(self, path, text):
        full = os.path.join(self.src, path) if not os.path.isabs(path) else path
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w") as fh:
            fh.write(text)
        return full

    def gtest(self, target, source, cases, exit_ok=True, results=True, text=None):
        self.write(source, text or "#include <gtest/gtest.h>\nTEST(S, A) {}\n")
        self.manifest.append((target, "gtest", source))
        result = os.path.join(self.res, f"gtest-{target}.xml")
        name = f"_ctest_{PKG}_gtest_{target}"
        self.tests.append({"name": name, "command": [
            "env.sh", "python3", "run_tests.py", result, "--return-code",
            f"/bin/{target} --gtest_output=xml:{result}"]})
        if results:
            self.write(result, gtest_xml(cases))
        self.status[name] = exit_ok

    def rostest(self, launch, test_name, cases, exit_status="0", results=True):
        full = self.write(launch, f'<launch><test test-name="{test_name}" pkg="{PKG}" '
                                  'type="t" launch-prefix="$(optenv X)"/></launch>')
        self.manifest.append(("rostest", "rostest", launch))
        flat = launch.replace("/", "_")
        result = os.path.join(self.res, f"rostest-{flat}.xml")
        name = f"_ctest_{PKG}_rostest_{flat}"
        self.tests.append({"name": name, "command": [
            "env.sh", "python3", "run_tests.py", result, "--return-code",
            f"/usr/bin/python3 /usr/bin/rostest --pkgdir={self.src} --package={PKG} "
            f"--results-filename {flat}.xml --results-base-dir \"{self.results}\" {full} "]})
        # rostest's own file: one case, "the process ran".
        self.write(result, gtest_xml([(test_name, "pass")]))
        if results:
            inner = os.path.join(self.res, f"rosunit-{test_name}.xml")
            self.write(inner, gtest_xml(cases))
            if exit_status is not None:
                self.write(inner[:-4] + ".exit", exit_status + "\n")
        self.status[name] = True

    def rostest_source(self, target, source, text):
        """The gtest source of a rostest's test node (ape_add_rostest_gtest)."""
        self.write(source, text)
        self.manifest.append((target, "rostest_gtest", source))

    def sanitizers(self, expected, files):
        """The sanitizer step's folder: its list of expected files, and the files it left."""
        folder = os.path.join(self.results, "sanitizers")
        os.makedirs(folder, exist_ok=True)
        manifest = os.path.join(folder, "expected.txt")
        with open(manifest, "w") as fh:
            fh.write("".join(f"{e}\n" for e in expected))
        for name, text in files.items():
            self.write(os.path.join(folder, name), text)
        return manifest

    def run(self, *extra, ctest_report=True):
        with open(os.path.join(self.root, "manifest.tsv"), "w") as fh:
            for row in self.manifest:
                fh.write("\t".join(row) + "\n")
        with open(os.path.join(self.root, "registered.json"), "w") as fh:
            json.dump({"kind": "ctestInfo", "tests": self.tests}, fh)
        ctest = os.path.join(self.root, "ctest.xml")
        if ctest_report:
            with open(ctest, "w") as fh:
                fh.write("<testsuite>")
                for name, ok in self.status.items():
                    status = "run" if ok else "fail"
                    failure = "" if ok else '<failure message="Failed"/>'
                    fh.write(f'<testcase name="{name}" status="{status}">{failure}</testcase>')
                fh.write("</testsuite>")
        elif os.path.exists(ctest):
            os.remove(ctest)
        argv = [self.results, "--registered", os.path.join(self.root, "registered.json"),
                "--ctest-junit", os.path.join(self.root, "ctest.xml"),
                "--manifest", os.path.join(self.root, "manifest.tsv"),
                "--source-dir", self.src, "--require-exit-status", *extra]
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            rc = count_results.main(argv)
        return rc, out.getvalue()


class CountResultsTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="count_results_")
        self.t = Tree(self.dir)

    def tearDown(self):
        shutil.rmtree(self.dir)

    def good_tree(self):
        self.t.gtest("test_a", "test/test_a.cpp", [("A", "pass"), ("B", "pass")])
        self.t.rostest("test/ros/node.test", "test_node", [("C", "pass")])

    def last_line(self, out):
        return out.strip().splitlines()[-1]

    def test_a_good_run_passes_and_counts_only_real_cases(self):
        self.good_tree()
        rc, out = self.t.run("--check", "layering=0")
        self.assertEqual(rc, 0, out)
        # 3 cases; rostest's own "the process ran" case and the check are not passes.
        self.assertEqual(self.last_line(out), "3 passed, 0 failed")
        self.assertIn("checks passed (not counted as tests): layering", out)

    def test_an_empty_results_folder_fails_naming_each_missing_file(self):
        self.good_tree()
        shutil.rmtree(self.t.results)
        os.makedirs(self.t.results)
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("no result file", out)
        self.assertIn("gtest-test_a.xml", out)
        self.assertIn("rosunit-test_node.xml", out)
        self.assertTrue(self.last_line(out).startswith("0 passed"), out)

    def test_a_failing_case_is_named(self):
        self.t.gtest("test_a", "test/test_a.cpp", [("A", "pass"), ("B", "fail")], exit_ok=False)
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: S.B", out)
        # The exit status that goes with the failure is not a second failure.
        self.assertEqual(self.last_line(out), "1 passed, 1 failed")

    def test_a_binary_exiting_non_zero_after_passing_results_fails(self):
        self.t.gtest("test_a", "test/test_a.cpp", [("A", "pass")], exit_ok=False)
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn(f"FAILED: _ctest_{PKG}_gtest_test_a: exited non-zero although", out)

    def test_a_rostest_node_exiting_non_zero_after_passing_results_fails(self):
        self.t.rostest("test/ros/node.test", "test_node", [("C", "pass")], exit_status="134")
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: test_node: the test node exited with status 134", out)

    def test_a_rostest_node_failing_a_case_is_one_failure_not_two(self):
        self.t.rostest("test/ros/node.test", "test_node", [("C", "fail")], exit_status="1")
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: S.C", out)
        self.assertNotIn("exited with status", out)
        self.assertEqual(self.last_line(out), "0 passed, 1 failed")

    def test_a_rostest_node_without_a_recorded_exit_status_fails(self):
        self.t.rostest("test/ros/node.test", "test_node", [("C", "pass")], exit_status=None)
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("no exit status recorded", out)

    def test_a_test_node_that_wrote_nothing_fails(self):
        self.t.rostest("test/ros/node.test", "test_node", [], results=False)
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("rosunit-test_node.xml", out)

    def test_an_unregistered_test_source_fails(self):
        self.good_tree()
        self.t.write("test/test_forgotten.cpp", "#include <gtest/gtest.h>\nTEST(F, X) {}\n")
        self.t.write("test/ros/forgotten.test", "<launch/>")
        self.t.write("test/helper.h", "// no tests here\n")
        self.t.write("test/util.cpp", "int f() { return 1; }\n")
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: test/test_forgotten.cpp: a test source that no registered", out)
        self.assertIn("FAILED: test/ros/forgotten.test: a test source", out)
        self.assertNotIn("helper.h", out)
        self.assertNotIn("util.cpp", out)

    def test_a_manifest_entry_ctest_does_not_know_fails(self):
        self.good_tree()
        self.t.manifest.append(("test_b", "gtest", "test/test_a.cpp"))
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("test_b: in the manifest but not registered", out)

    def test_a_registered_test_ctest_did_not_run_fails(self):
        self.good_tree()
        del self.t.status[f"_ctest_{PKG}_gtest_test_a"]
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("registered but not run by ctest", out)

    def test_no_ctest_report_fails(self):
        self.good_tree()
        rc, out = self.t.run(ctest_report=False)
        self.assertEqual(rc, 1)
        self.assertIn("the ctest report", out)

    def test_skipped_cases_fail_and_disabled_ones_are_named(self):
        self.t.gtest("test_a", "test/test_a.cpp",
                     [("A", "pass"), ("B", "skip"), ("DISABLED_C", "disabled")])
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: S.B was skipped", out)
        self.assertIn("DISABLED: S.DISABLED_C", out)
        self.assertIn("1 skipped, 1 disabled", out)
        self.assertEqual(self.last_line(out), "1 passed, 1 failed")
        rc, out = self.t.run("--allow-skipped")
        self.assertEqual(rc, 0, out)
        self.assertIn("SKIPPED: S.B", out)

    def test_a_failed_check_and_a_failed_wrapper_case_count(self):
        self.good_tree()
        # rostest's own file records a node that did not generate results.
        wrapper = os.path.join(self.t.res, "rostest-test_ros_node.test.xml")
        self.t.write(wrapper, gtest_xml([("test_node", "fail")]))
        rc, out = self.t.run("--check", "catkin_lint=1")
        self.assertEqual(rc, 1)
        self.assertIn("FAILED: catkin_lint (exit code 1)", out)
        self.assertIn("FAILED: S.test_node", out)

    def test_unreadable_and_empty_result_files_fail(self):
        self.good_tree()
        self.t.write(os.path.join(self.t.res, "gtest-test_a.xml"), "<testsuites><testsu")
        self.t.write(os.path.join(self.t.res, "extra.xml"), "<testsuites/>")
        rc, out = self.t.run()
        self.assertEqual(rc, 1)
        self.assertIn("unreadable result file", out)
        self.assertIn("extra.xml holds no test case", out)

    def test_no_passing_case_at_all_fails(self):
        with contextlib.redirect_stdout(io.StringIO()) as out:
            rc = count_results.main([self.t.results])
        self.assertEqual(rc, 1)
        self.assertEqual(self.last_line(out.getvalue()), "0 passed, 0 failed")

    def test_the_smoke_run_must_report_its_rate(self):
        self.good_tree()
        smoke = os.path.join(self.dir, "smoke.json")
        self.t.write(smoke, json.dumps({"episodes": 14, "success_rate": 0.5}) + "\n")
        rc, out = self.t.run("--smoke", smoke)
        self.assertEqual(rc, 1)
        self.assertIn("smoke run: episodes 14, success_rate 0.5", out)
        self.t.write(smoke, json.dumps({"episodes": 14, "success_rate": 0.9}) + "\n")
        rc, out = self.t.run("--smoke", smoke)
        self.assertEqual(rc, 0, out)
        self.assertEqual(self.last_line(out), "3 passed, 0 failed")
        # 11 of 14: a planner with a twentieth of its simulations at seed 7 (the bound was 0.75).
        self.t.write(smoke, json.dumps({"episodes": 14, "success_rate": 11 / 14}) + "\n")
        rc, out = self.t.run("--smoke", smoke)
        self.assertEqual(rc, 1, out)
        self.assertIn("smoke run: episodes 14, success_rate 0.785", out)
        # 12 of 14, one failure more than the worst of 100 seeds: passes.
        self.t.write(smoke, json.dumps({"episodes": 14, "success_rate": 12 / 14}) + "\n")
        rc, out = self.t.run("--smoke", smoke)
        self.assertEqual(rc, 0, out)


    # ---------------------------------------------------------- the sanitizer step's results

    def test_a_good_sanitizer_run_passes_and_counts_its_cases(self):
        self.good_tree()
        manifest = self.t.sanitizers(
            ["test_core.xml", "test_core.exit", "fuzz_scene.xml"],
            {"test_core.xml": gtest_xml([("A", "pass"), ("B", "pass")]), "test_core.exit": "0\n",
             "fuzz_scene.xml": gtest_xml([("fuzz_scene", "pass")])})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 0, out)
        self.assertEqual(self.last_line(out), "6 passed, 0 failed")

    def test_a_sanitizer_unit_test_exiting_non_zero_after_passing_results_fails(self):
        # No sanitizer report, a passing XML, and exit status 3 (a crash in a destructor).
        self.good_tree()
        manifest = self.t.sanitizers(
            ["test_core.xml", "test_core.exit"],
            {"test_core.xml": gtest_xml([("A", "pass")]), "test_core.exit": "3\n"})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: sanitizers: test_core exited with status 3 although its results "
                      "show no failure", out)

    def test_a_sanitizer_unit_test_whose_results_show_the_failure_is_one_failure(self):
        self.good_tree()
        # A failing case (exit 1), and a sanitizer report after passing cases (exit 1).
        manifest = self.t.sanitizers(
            ["test_core.xml", "test_core.exit", "test_sim.xml", "test_sim.exit"],
            {"test_core.xml": gtest_xml([("A", "pass"), ("B", "fail")]), "test_core.exit": "1\n",
             "test_sim.xml": gtest_xml([("C", "pass")]), "test_sim.exit": "1\n",
             "test_sim.sanitizer.xml": gtest_xml([("clean_exit", "fail")])})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 1, out)
        self.assertNotIn("exited with status", out)
        self.assertIn("FAILED: S.B", out)
        self.assertIn("FAILED: S.clean_exit", out)
        self.assertTrue(self.last_line(out).endswith(" 2 failed"), out)

    def test_a_sanitizer_result_that_was_never_written_fails(self):
        # A fuzz target killed before its JUnit file, a unit test whose exit was not recorded.
        self.good_tree()
        manifest = self.t.sanitizers(
            ["test_core.xml", "test_core.exit", "fuzz_objects.xml", "fuzz_cloud.xml"],
            {"test_core.xml": gtest_xml([("A", "pass")]),
             "fuzz_objects.xml": gtest_xml([("fuzz_objects", "pass")])})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: sanitizers: no result file fuzz_cloud.xml", out)
        self.assertIn("FAILED: sanitizers: no exit status test_core.exit", out)
        self.assertNotIn("fuzz_objects.xml", out)

    def test_no_list_of_the_sanitizer_results_fails(self):
        self.good_tree()
        missing = os.path.join(self.t.results, "sanitizers", "expected.txt")
        rc, out = self.t.run("--sanitizer-manifest", missing)
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: sanitizers: no list of the expected results", out)
        manifest = self.t.sanitizers([], {})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 1, out)
        self.assertIn("is empty", out)

    # ---------------------------------------------------------- every case of a source ran

    def test_a_case_that_no_launch_filter_selects_fails(self):
        # One gtest source, two launch files with filters Search* and Pose*: a third case runs
        # nowhere. Its disabled case does not count.
        self.t.rostest_source("test_io", "test/ros/test_io.cpp",
                              "TEST(SearchIo, A) {}\nTEST_F(PoseIo, B) {}\n"
                              "TEST(OtherIo, C) {}\nTEST(SearchIo, DISABLED_D) {}\n"
                              "TEST(DISABLED_Io, E) {}\n")
        self.t.rostest("test/ros/search.test", "test_search_io", [("A", "pass")])
        self.t.rostest("test/ros/pose.test", "test_pose_io", [("B", "pass")])
        # gtest_xml names every suite "S": the cases as gtest writes them.
        for name, cls, case in (("test_search_io", "SearchIo", "A"),
                                ("test_pose_io", "PoseIo", "B")):
            self.t.write(os.path.join(self.t.res, f"rosunit-{name}.xml"),
                         f'<testsuites><testsuite name="{cls}"><testcase name="{case}" '
                         f'status="run" result="completed" classname="{cls}"/></testsuite>'
                         '</testsuites>')
        rc, out = self.t.run()
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: OtherIo.C (test/ros/test_io.cpp): in no result file", out)
        self.assertNotIn("SearchIo.A (", out)
        self.assertNotIn("PoseIo.B (", out)
        self.assertNotIn("DISABLED_", out)
        self.assertEqual(self.last_line(out), "2 passed, 1 failed")

    def test_a_case_that_ran_only_under_the_sanitizers_fails(self):
        self.t.gtest("test_a", "test/test_a.cpp", [("A", "pass")],
                     text="TEST(S, A) {}\nTEST(S, Z) {}\n")
        manifest = self.t.sanitizers(["test_a.xml"],
                                     {"test_a.xml": gtest_xml([("A", "pass"), ("Z", "pass")])})
        rc, out = self.t.run("--sanitizer-manifest", manifest)
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: S.Z (test/test_a.cpp): in no result file", out)

    def test_parameterised_and_typed_cases_match_their_instances(self):
        text = ("TEST_P(Sweep, Holds) {}\nINSTANTIATE_TEST_SUITE_P(Cams, Sweep, x);\n"
                "TYPED_TEST(Typed, Works) {}\nTEST(S,\n     Multi) {}\n")
        self.t.gtest("test_a", "test/test_a.cpp", [], text=text)
        result = os.path.join(self.t.res, "gtest-test_a.xml")
        cases = [("Cams/Sweep", "Holds/0"), ("Cams/Sweep", "Holds/1"), ("Typed/0", "Works"),
                 ("S", "Multi")]
        self.t.write(result, "<testsuites><testsuite name='x'>" + "".join(
            f'<testcase name="{n}" status="run" result="completed" classname="{c}"/>'
            for c, n in cases) + "</testsuite></testsuites>")
        rc, out = self.t.run()
        self.assertEqual(rc, 0, out)
        self.assertEqual(self.last_line(out), "4 passed, 0 failed")
        # Without the parameterised instances: named.
        self.t.write(result, "<testsuites><testsuite name='x'>" + "".join(
            f'<testcase name="{n}" status="run" result="completed" classname="{c}"/>'
            for c, n in cases[2:]) + "</testsuite></testsuites>")
        rc, out = self.t.run()
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: Sweep.Holds (test/test_a.cpp): in no result file", out)

    def test_a_target_without_results_is_one_line_not_one_per_case(self):
        self.t.gtest("test_a", "test/test_a.cpp", [], results=False,
                     text="TEST(T, A) {}\nTEST(T, B) {}\nTEST(T, C) {}\n")
        self.t.gtest("test_b", "test/test_b.cpp", [("A", "pass")])
        rc, out = self.t.run()
        self.assertEqual(rc, 1, out)
        self.assertIn("FAILED: test_a: none of its 3 test cases is in the results", out)
        self.assertNotIn("T.B (", out)


if __name__ == "__main__":
    pyunit_junit.main(CountResultsTest, "CountResults")
