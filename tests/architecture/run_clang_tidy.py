#!/usr/bin/env python3
"""Runs clang-tidy (the project's .clang-tidy) on every source of the given folders, with the
flags of the build's compile_commands.json, a few files at a time, and fails on any finding.

Every .cpp of the folders must be in the compile database: a source the build does not compile
(a stale database, a file missing from its CMakeLists) is reported rather than checked with
guessed flags. Prints each file's findings and a closing line.

Exit 0 clean, 1 findings (or clang-tidy failing on a file), 2 bad usage: no compile database,
a folder that does not exist, no source to check, or sources the database does not know.

--expect-findings CHECK,... is the self-test of this check: exit 0 only when every named check
reported a finding (on a fixture with planted ones), 1 otherwise.

Usage: run_clang_tidy.py --clang-tidy EXE --build-dir DIR --root SRC [--jobs N]
                         [--expect-findings CHECK,...] FOLDER...
"""

import argparse
import concurrent.futures
import json
import os
import subprocess
import sys
import time


def run_one(clang_tidy, build_dir, source):
    started = time.monotonic()
    run = subprocess.run([clang_tidy, "-p", build_dir, "--quiet", source],
                         capture_output=True, text=True, check=False)
    # clang-tidy prints "N warnings generated." (those it suppressed in system headers) on
    # stderr; the findings themselves are on stdout.
    findings = run.stdout.strip()
    errors = "\n".join(line for line in run.stderr.splitlines()
                       if "warnings generated" not in line and "warning generated" not in line
                       and "Suppressed" not in line and "Use -header-filter" not in line
                       and "Use -system-headers" not in line and line.strip())
    return source, run.returncode, findings, errors, time.monotonic() - started


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--clang-tidy", required=True)
    parser.add_argument("--build-dir", required=True, help="holds compile_commands.json")
    parser.add_argument("--root", required=True, help="the project's source tree")
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--expect-findings", metavar="CHECK,...",
                        help="pass only if each of these checks reported a finding")
    parser.add_argument("folders", nargs="+", help="folders of the source tree to check")
    options = parser.parse_args()

    database_file = os.path.join(options.build_dir, "compile_commands.json")
    if not os.path.isfile(database_file):
        print(f"run_clang_tidy.py: no {database_file} (configure with "
              "CMAKE_EXPORT_COMPILE_COMMANDS=ON)", file=sys.stderr)
        return 2
    with open(database_file, encoding="utf-8") as f:
        database = {os.path.realpath(os.path.join(entry["directory"], entry["file"]))
                    for entry in json.load(f)}

    root = os.path.realpath(options.root)
    sources, unknown = [], []
    for folder in options.folders:
        directory = os.path.join(root, folder)
        if not os.path.isdir(directory):
            print(f"run_clang_tidy.py: {folder}: no such folder under {root}", file=sys.stderr)
            return 2
        for name in sorted(os.listdir(directory)):
            if name.endswith(".cpp"):
                path = os.path.realpath(os.path.join(directory, name))
                (sources if path in database else unknown).append(path)
    if unknown:
        for path in unknown:
            print(f"run_clang_tidy.py: {os.path.relpath(path, root)} is not in {database_file}: "
                  "not built (re-run cmake, or add it to its CMakeLists.txt)", file=sys.stderr)
        return 2
    if not sources:
        print(f"run_clang_tidy.py: no .cpp under {' '.join(options.folders)}", file=sys.stderr)
        return 2

    started = time.monotonic()
    failed = []
    reported = ""
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, options.jobs)) as pool:
        # Largest files first, so that the last file to finish is a short one.
        by_size = sorted(sources, key=os.path.getsize, reverse=True)
        futures = [pool.submit(run_one, options.clang_tidy, options.build_dir, s) for s in by_size]
        for future in concurrent.futures.as_completed(futures):
            source, code, findings, errors, seconds = future.result()
            name = os.path.relpath(source, root)
            reported += findings + "\n"
            if code != 0 or findings:
                failed.append(name)
                print(f"--- {name}: clang-tidy exit {code}")
                if findings:
                    print(findings)
                if errors:
                    print(errors)
            else:
                print(f"{name}: clean ({seconds:.0f} s)")
    elapsed = time.monotonic() - started
    if options.expect_findings is not None:
        expected = [c for c in options.expect_findings.split(",") if c]
        missed = [c for c in expected if f"[{c}" not in reported]
        if not expected or missed:
            print(f"run_clang_tidy.py: expected findings of {' '.join(missed) or '(no check given)'}; "
                  "none came", file=sys.stderr)
            return 1
        print(f"run_clang_tidy.py: each of {' '.join(expected)} reported its planted finding")
        return 0
    if failed:
        print(f"run_clang_tidy.py: findings in {len(failed)} of {len(sources)} files "
              f"({elapsed:.0f} s): {' '.join(failed)}", file=sys.stderr)
        return 1
    print(f"run_clang_tidy.py: {len(sources)} files clean ({elapsed:.0f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
