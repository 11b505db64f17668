#!/usr/bin/env python3
"""Checks that a static library calls nothing outside itself but an explicit list of symbols.

Lists the archive with nm and fails (exit 1) on every symbol an object file of the archive
references that no object of the archive defines and that is not allowed: one line each,

  ARCHIVE[OBJECT]: references SYMBOL (demangled name) from outside the library

so an OS call (clock_gettime, read, write, pthread_*), printf, file I/O, the allocator (operator
new, malloc) or the exception runtime (__cxa_throw) sneaking into the library fails the test.

  --allow SYMBOL            may be referenced by any object (e.g. libm's sin)
  --allow-in OBJECT:SYMBOL  may be referenced by that object only (e.g. start-up code);
                            the same symbol referenced by any other object still fails
  --expect-violations SYM,… the self-test of this check: exit 0 only when the archive fails
                            the check and every listed symbol is among the reported ones

An allowance that no object uses today is noted (a list to trim?), but does not fail.
Exit 0 clean, 1 references from outside, 2 bad usage, nm failing, or an archive with no
symbols (nothing would have been checked).

Usage: check_archive_symbols.py --nm NM --archive LIB.a [--allow SYM]... [--allow-in OBJ:SYM]...
                                [--expect-violations SYM,...]
"""

import argparse
import re
import shutil
import subprocess
import sys

# nm -A --format=posix on an archive: "lib.a[object.o]: symbol type [value size]"
LINE_RE = re.compile(r"^(?P<archive>.*)\[(?P<object>[^\]]+)\]: (?P<symbol>\S+) (?P<type>[A-Za-z])\b")


def demangled(symbols):
    """Symbol -> demangled name, by c++filt where binutils has one (else the symbol itself)."""
    tool = shutil.which("c++filt")
    if not tool or not symbols:
        return {s: s for s in symbols}
    run = subprocess.run([tool], input="\n".join(symbols) + "\n", capture_output=True, text=True,
                         check=False)
    names = run.stdout.splitlines()
    if run.returncode != 0 or len(names) != len(symbols):
        return {s: s for s in symbols}
    return dict(zip(symbols, names))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--nm", required=True, help="the nm of the toolchain that built the archive")
    parser.add_argument("--archive", required=True, help="the static library to check")
    parser.add_argument("--allow", action="append", default=[], metavar="SYMBOL")
    parser.add_argument("--allow-in", action="append", default=[], metavar="OBJECT:SYMBOL")
    parser.add_argument("--expect-violations", metavar="SYMBOL,...",
                        help="pass only if these symbols are reported (proves the check fails)")
    options = parser.parse_args()

    allowed_in = {}
    for item in options.allow_in:
        obj, sep, symbol = item.partition(":")
        if not sep or not obj or not symbol:
            print(f"check_archive_symbols.py: --allow-in {item!r}: expected OBJECT:SYMBOL",
                  file=sys.stderr)
            return 2
        allowed_in.setdefault(symbol, set()).add(obj)
    allowed = set(options.allow)

    run = subprocess.run([options.nm, "-A", "--format=posix", options.archive],
                         capture_output=True, text=True, check=False)
    if run.returncode != 0:
        print(f"check_archive_symbols.py: {options.nm} failed on {options.archive}: "
              f"{run.stderr.strip()}", file=sys.stderr)
        return 2

    defined = set()
    references = []  # (object, symbol)
    for line in run.stdout.splitlines():
        match = LINE_RE.match(line)
        if not match:
            continue
        if match["type"] in "Uw":  # undefined, or a weak reference
            references.append((match["object"], match["symbol"]))
        else:
            defined.add(match["symbol"])
    if not defined:
        print(f"check_archive_symbols.py: {options.nm} listed no defined symbol in "
              f"{options.archive}: nothing was checked", file=sys.stderr)
        return 2

    external = sorted({(o, s) for o, s in references if s not in defined})
    used = {s for _, s in external}
    violations = [(o, s) for o, s in external
                  if s not in allowed and o not in allowed_in.get(s, set())]
    names = demangled(sorted({s for _, s in violations}))
    for obj, symbol in violations:
        name = names[symbol]
        shown = symbol if name == symbol else f"{symbol} ({name})"
        print(f"{options.archive}[{obj}]: references {shown} from outside the library")

    stale = sorted((allowed | set(allowed_in)) - used)
    if stale:
        print(f"note: allowed, but referenced by no object today: {' '.join(stale)}", file=sys.stderr)

    if options.expect_violations is not None:
        expected = {s for s in options.expect_violations.split(",") if s}
        missed = sorted(expected - {s for _, s in violations})
        if not expected or missed:
            print(f"check_archive_symbols.py: expected {options.archive} to be reported for "
                  f"{' '.join(missed) or '(no symbol given)'}; it was not", file=sys.stderr)
            return 1
        print(f"check_archive_symbols.py: {options.archive} reported for each of "
              f"{' '.join(sorted(expected))}, as expected")
        return 0
    if violations:
        print(f"check_archive_symbols.py: {len(violations)} references from outside "
              f"{options.archive} that are not allowed", file=sys.stderr)
        return 1
    print(f"{options.archive}: {len(defined)} symbols defined, {len(used)} external ones "
          f"referenced, each allowed: {' '.join(sorted(used))}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
