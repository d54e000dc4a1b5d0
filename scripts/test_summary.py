#!/usr/bin/python3
"""Counts the test cases in a catkin test_results folder from the XML files themselves.

  scripts/test_summary.py RESULTS_DIR    prints "tests: N passed, M failed, K skipped",
                                         then the failed and skipped cases by name;
                                         exit 1 when any failed or none was found

Why not catkin_test_results' "Summary:" line: it adds a gtest file's <testsuites>
totals to those of each <testsuite> in it, so every gtest case counts twice, and its
"skipped" adds gtest's disabled= and skipped= attributes (also twice) while "tests"
still includes them. Here each <testcase> counts once:
  failed   it has a <failure> or <error> child (catkin's MISSING-*.xml for a test that
           wrote no results is such a case);
  skipped  gtest's DISABLED_ cases (status="notrun", result="suppressed") and GTEST_SKIP
           (result="skipped", a <skipped> child); never counted as passed;
  passed   the rest.
A rostest's own entry (rostest-*.xml, class rostest.runner.RosTest: the launch and the
test node's exit) counts only when it failed: its test cases are counted from the test
node's own file (rosunit-*.xml), and rostest passes that entry even when they fail.
"""

import os
import sys
import xml.etree.ElementTree as ET


def cases(path):
    """(name, outcome) of each test case in one result file."""
    root = ET.parse(path).getroot()
    out = []
    for case in root.iter("testcase"):
        name = "%s.%s" % (case.get("classname", "?"), case.get("name", "?"))
        children = {c.tag for c in case}
        if children & {"failure", "error"}:
            outcome = "failed"
        elif "skipped" in children or case.get("status") == "notrun" or \
                case.get("result") in ("suppressed", "skipped"):
            outcome = "disabled" if case.get("result") == "suppressed" or \
                case.get("status") == "notrun" else "skipped"
        else:
            outcome = "passed"
        if case.get("classname") == "rostest.runner.RosTest" and outcome == "passed":
            continue
        out.append((name, outcome))
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    results = sys.argv[1]
    counts = {"passed": 0, "failed": 0, "skipped": 0, "disabled": 0}
    listed = []
    unreadable = []
    for dirpath, _, files in sorted(os.walk(results)):
        for f in sorted(files):
            if not f.endswith(".xml"):
                continue
            path = os.path.join(dirpath, f)
            try:
                found = cases(path)
            except ET.ParseError as e:
                unreadable.append("%s (%s)" % (os.path.relpath(path, results), e))
                continue
            for name, outcome in found:
                counts[outcome] += 1
                if outcome != "passed":
                    listed.append("  %s: %s (%s)" % (outcome, name, os.path.relpath(path, results)))
    failed = counts["failed"] + len(unreadable)
    skipped = counts["skipped"] + counts["disabled"]
    print("tests: %d passed, %d failed, %d skipped" % (counts["passed"], failed, skipped) +
          (" (%d disabled, %d skipped at run time)" % (counts["disabled"], counts["skipped"])
           if skipped else ""))
    for row in listed:
        print(row)
    for u in unreadable:
        print("  failed: unreadable result file %s" % u)
    if counts["passed"] + failed + skipped == 0:
        print("test_summary: no test cases in %s" % results, file=sys.stderr)
        return 1
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
