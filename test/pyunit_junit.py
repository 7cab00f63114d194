"""The Python tests' runner (test/test_*.py): unittest cases, their outcomes written as a JUnit
file for scripts/count_results.py, the exit status 1 on any failure.

  pyunit_junit.main(SomeTestCase, "SuiteName")   # parses --junit FILE from sys.argv
"""
import os
import sys
import time
import unittest
import xml.etree.ElementTree as ET


class JUnitResult(unittest.TextTestResult):
    """Collects each case's outcome for a JUnit file."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.cases = []
        self._start = 0.0

    def startTest(self, test):
        self._start = time.time()
        super().startTest(test)

    def _record(self, test, kind, text=""):
        self.cases.append((test.id().split(".")[-1], kind, text, time.time() - self._start))

    def addSuccess(self, test):
        super().addSuccess(test)
        self._record(test, "pass")

    def addFailure(self, test, err):
        super().addFailure(test, err)
        self._record(test, "failure", self._exc_info_to_string(err, test))

    def addError(self, test, err):
        super().addError(test, err)
        self._record(test, "error", self._exc_info_to_string(err, test))

    def addSkip(self, test, reason):
        super().addSkip(test, reason)
        self._record(test, "skipped", reason)


def write_junit(path, result, suite_name):
    suite = ET.Element("testsuite", name=suite_name, tests=str(len(result.cases)),
                       failures=str(len(result.failures)), errors=str(len(result.errors)))
    for name, kind, text, seconds in result.cases:
        case = ET.SubElement(suite, "testcase", name=name, classname=suite_name,
                             time=f"{seconds:.3f}")
        if kind != "pass":
            ET.SubElement(case, kind, message=text.splitlines()[-1] if text else kind).text = text
    root = ET.Element("testsuites")
    root.append(suite)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)


def main(case_class, suite_name):
    junit = None
    if "--junit" in sys.argv:
        i = sys.argv.index("--junit")
        junit = sys.argv[i + 1]
        del sys.argv[i:i + 2]
    runner = unittest.TextTestRunner(resultclass=JUnitResult, verbosity=2)
    result = runner.run(unittest.defaultTestLoader.loadTestsFromTestCase(case_class))
    if junit:
        os.makedirs(os.path.dirname(os.path.abspath(junit)), exist_ok=True)
        write_junit(junit, result, suite_name)
    sys.exit(0 if result.wasSuccessful() else 1)
