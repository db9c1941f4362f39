"""Counts gtest/rostest results from catkin's JUnit XML files; prints 'N passed, N failed'.

Exit status 0 only when at least one test ran and none failed.
"""
import pathlib
import sys
import xml.etree.ElementTree as ET


def count(folder):
    passed, failed, names = 0, 0, []
    for xml in sorted(pathlib.Path(folder).rglob("*.xml")):
        try:
            root = ET.parse(xml).getroot()
        except ET.ParseError:
            failed += 1
            names.append(f"{xml.name} (unreadable result file)")
            continue
        for case in root.iter("testcase"):
            if case.find("skipped") is not None or case.get("status") == "notrun":
                continue
            if case.find("failure") is not None or case.find("error") is not None:
                failed += 1
                names.append(f"{case.get('classname')}.{case.get('name')}")
            else:
                passed += 1
    return passed, failed, names


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "build/test_results"
    passed, failed, names = count(folder)
    for n in names:
        print(f"FAILED: {n}")
    print(f"{passed} passed, {failed} failed")
    return 0 if passed > 0 and failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
