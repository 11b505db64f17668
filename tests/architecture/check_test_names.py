#!/usr/bin/env python3
"""Checks that every ctest name of a build says what it tests: no parameterised test named by
the bytes of its parameter (`…/48-byte object <25-00 …>`, what GoogleTest prints for a type
it cannot print) or by its index alone (`…/0`, `…/1`), the two marks of an
INSTANTIATE_TEST_SUITE_P without a name generator.

Before the build's names it checks a few planted ones, so a pattern that stops matching fails
the test rather than passing everything.

Exit 0 readable, 1 unreadable names (one line each), 2 bad usage or ctest failing.
Usage: check_test_names.py --ctest CTEST --build-dir DIR
"""

import argparse
import re
import subprocess
import sys

UNREADABLE = [
    (re.compile(r"\d+-byte object <"), "named by the bytes of its parameter"),
    (re.compile(r"/\d+$"), "named by its index"),
]
PLANTED = {
    "Suite/Fixture.Test/48-byte object <25-00 00-00>": True,
    "Suite/Fixture.Test/0": True,
    "Suite/Fixture.Test/12": True,
    "DefaultExcavator/PaperTable.EveryJointErrorNorm/homogeneous_full": False,
    "CandumpLog.ReadsCanFd64": False,
}
TEST_LINE = re.compile(r"^\s*Test\s+#\d+: (.*)$")


def reason(name):
    for pattern, why in UNREADABLE:
        if pattern.search(name):
            return why
    return None


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ctest", required=True)
    parser.add_argument("--build-dir", required=True)
    options = parser.parse_args()

    for name, bad in PLANTED.items():
        if (reason(name) is not None) != bad:
            print(f"check_test_names.py: the planted name {name!r} was "
                  f"{'not ' if bad else ''}flagged: the patterns are broken", file=sys.stderr)
            return 1

    run = subprocess.run([options.ctest, "--test-dir", options.build_dir, "-N"],
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(f"check_test_names.py: ctest -N failed: {run.stderr.strip()}", file=sys.stderr)
        return 2
    names = [m.group(1).rstrip() for m in map(TEST_LINE.match, run.stdout.splitlines()) if m]
    if not names:
        print(f"check_test_names.py: ctest -N listed no test in {options.build_dir}", file=sys.stderr)
        return 2
    bad = [(n, reason(n)) for n in names if reason(n)]
    for name, why in bad:
        print(f"{name}: {why} (give its INSTANTIATE_TEST_SUITE_P a name generator)")
    if bad:
        print(f"check_test_names.py: {len(bad)} of {len(names)} test names are unreadable",
              file=sys.stderr)
        return 1
    print(f"check_test_names.py: {len(names)} test names, each readable")
    return 0


if __name__ == "__main__":
    sys.exit(main())
