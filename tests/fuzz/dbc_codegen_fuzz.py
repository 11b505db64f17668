#!/usr/bin/python3
"""Mutation fuzzer of hal/codegen/dbc_codegen.py: random mutations of the real hal/excavator.dbc.

Each case mutates the DBC one to three times (a token replaced by a number, a word, a C++
keyword or a string; a line deleted, duplicated or moved; bytes inserted, invalid UTF-8
included; a signal renamed or given a value table; a comment ending in a backslash), runs the
generator on it with --header and asserts what its documentation promises:

  exit 0   a header was written, and (for the first --compile-limit such cases) it compiles
           with the project's warnings as errors;
  exit 2   one message on stderr of the form "FILE:LINE: error: ..." naming the mutated file;
  never    any other exit code, a Python traceback, or a run longer than --case-timeout.

Failing mutants are written to --work as failure-N.dbc (with the reason in failure-N.txt),
and the run exits 1. Cases are reproducible: case K of --seed S always makes the same mutant.

Run: tests/fuzz/dbc_codegen_fuzz.py --cases 150            (ctest: fuzz_dbc_codegen_smoke)
     tests/fuzz/dbc_codegen_fuzz.py --time 600             (tools/fuzz: the long campaign)
"""
from __future__ import annotations

import argparse
import random
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
WARNINGS = ["-Wall", "-Wextra", "-Wpedantic", "-Wshadow", "-Wconversion", "-Wsign-conversion",
            "-Wdouble-promotion", "-Werror"]

TOKEN_RE = re.compile(r'"(?:[^"\\]|\\.)*"|[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?|[A-Za-z_]\w*|\S')
NUMBERS = ["0", "-1", "1", "2", "7", "8", "9", "15", "16", "63", "64", "65", "255", "2047", "2048",
           "65535", "65536", "4294967295", "9223372036854775808", "0.5", "1E-005", "-0.001", "1e300",
           "1e-300", "1e99999999", "-1e99999999", "1e-99999999", "123456789012345678901234567890",
           "0" * 60 + "1", "3.", ".5", "+4", "1e5"]
WORDS = ["union", "size_t", "int", "class", "std", "uint8_t", "int64_t", "span", "array",
         "CodecResult", "PackedFrame", "Unpacked", "kId", "msg", "payload", "Sync",
         "CylinderCommand", "BoomForceSetpoint", "Boom_ForceSetpoint", "boom_force_setpoint",
         "E2eCrc", "E2eCounter", "CONTROLLER", "PLANT", "Vector__XXX", "BO_", "SG_", "VAL_",
         "CM_", "BA_", "BA_DEF_", "BA_DEF_DEF_", "VERSION", "BU_", "NS_", "BS_", "INT", "HEX",
         "FLOAT", "STRING", "ENUM", "EV_", "SIG_VALTYPE_", "word", "x", "_", "A" * 200]
STRINGS = ['""', '"x"', '"ten"', '"N"', '"m/s"', '"%"', '"a b"', '"\\"quoted\\""', '"back\\\\"',
           '"ends with a backslash\\"', '"line\nbreak"', '"tab\there"', '"Yes"', '"No"', '"Cyclic"',
           '"GenMsgCycleTime"', '"E2EDataID"', '"Baudrate"', '"ProtocolMajorVersion"',
           '"HilLockstepOnly"', '"BusType"', '"\u00e9t\u00e9"']
JUNK = [b"\xff", b"\xc3", b"\xe2\x82", b"\x00", b"\x80abc", b"\xed\xa0\x80", b";", b":", b"|", b"@",
        b"(", b")", b"[", b"]", b",", b"\\", b"\"", b"\n", b"\t", b"#", b"{", b"/*", b"*/"]


def tokens_with_spans(text: str) -> list[tuple[int, int]]:
    return [(m.start(), m.end()) for m in TOKEN_RE.finditer(text)]


def replace_token(rng: random.Random, text: str) -> str:
    spans = tokens_with_spans(text)
    start, end = rng.choice(spans)
    pool = rng.choice([NUMBERS, WORDS, STRINGS, [""], [text[start:end] * 2]])
    return text[:start] + rng.choice(pool) + text[end:]


def line_edit(rng: random.Random, text: str) -> str:
    lines = text.split("\n")
    i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
    kind = rng.randrange(3)
    if kind == 0:
        del lines[i]
    elif kind == 1:
        lines.insert(j, lines[i])
    else:
        lines[i], lines[j] = lines[j], lines[i]
    return "\n".join(lines)


def signal_edit(rng: random.Random, text: str) -> str:
    """The structural mutants: rename a signal, give it a value table, end a comment in '\\'."""
    signals = re.findall(r"^ SG_ (\w+) ", text, re.M)
    name = rng.choice(signals)
    kind = rng.randrange(4)
    if kind == 0:
        return re.sub(rf"\b{name}\b", rng.choice(WORDS), text)
    if kind == 1:
        owner = re.search(rf"^BO_ (\d+) \w+:[^\n]*\n(?: SG_[^\n]*\n)*? SG_ {name} ", text, re.M)
        if owner:
            return text + f'VAL_ {owner.group(1)} {name} 0 "zero" 1 "one" ;\n'
        return text
    if kind == 2:
        other = rng.choice(signals)
        return re.sub(rf"^ SG_ {other} ", f" SG_ {name[:1]}_{name[1:]} ", text, count=1, flags=re.M)
    return re.sub(r'(CM_ [^"\n]*"[^"\n]*)"', r'\1\\\\"', text, count=1)


def bytes_edit(rng: random.Random, data: bytes) -> bytes:
    at = rng.randrange(len(data) + 1)
    if rng.random() < 0.5:
        return data[:at] + rng.choice(JUNK) + data[at:]
    return data[:at] + bytes([rng.randrange(256)]) + data[at + 1:]


def mutant(good: str, seed: int, case: int) -> bytes:
    rng = random.Random(seed * 1_000_003 + case)
    text = good
    for _ in range(rng.randint(1, 3)):
        choice = rng.random()
        if choice < 0.45:
            text = replace_token(rng, text)
        elif choice < 0.65:
            text = line_edit(rng, text)
        elif choice < 0.85:
            text = signal_edit(rng, text)
        else:
            return bytes_edit(rng, text.encode("utf-8"))
    return text.encode("utf-8")


def compiles(header: Path, work: Path, compiler: str) -> tuple[bool, str]:
    source = work / "include_header.cpp"
    source.write_text(f'#include "{header.name}"\nint main() {{ return 0; }}\n', encoding="utf-8")
    result = subprocess.run([compiler, "-std=c++20", "-fsyntax-only", *WARNINGS, "-ffp-contract=off",
                             "-I", str(header.parent), "-I", str(ROOT), str(source)],
                            capture_output=True, text=True, timeout=120, check=False)
    return result.returncode == 0, result.stderr[-2000:]


def judge(result: subprocess.CompletedProcess[str], path: Path, header: Path) -> str | None:
    """None if the generator kept its promise, else what went wrong."""
    if "Traceback" in result.stderr:
        return "Python traceback:\n" + result.stderr[-3000:]
    if result.returncode == 0:
        if not header.is_file() or header.stat().st_size == 0:
            return "exit 0 without a header"
        return None
    if result.returncode != 2:
        return f"exit {result.returncode} (only 0 and 2 are documented):\n{result.stderr[-3000:]}"
    message = result.stderr.strip()
    if not re.match(rf"^{re.escape(str(path))}:\d+: error: \S", message):
        return f"exit 2 without a 'FILE:LINE: error:' message: {message[:500]!r}"
    return None


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--codegen", type=Path, default=ROOT / "hal" / "codegen" / "dbc_codegen.py")
    parser.add_argument("--dbc", type=Path, default=ROOT / "hal" / "excavator.dbc")
    parser.add_argument("--cases", type=int, default=None, help="stop after this many cases")
    parser.add_argument("--time", type=float, default=None, help="stop after this many seconds")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--compile-limit", type=int, default=20,
                        help="compile the headers of at most this many accepted mutants")
    parser.add_argument("--case-timeout", type=float, default=60.0, help="seconds one run may take")
    parser.add_argument("--compiler", default=shutil.which("g++") or "c++")
    parser.add_argument("--work", type=Path, default=None, help="where failing mutants are kept")
    args = parser.parse_args()
    if args.cases is None and args.time is None:
        args.cases = 150
    good = args.dbc.read_text(encoding="utf-8")
    work = args.work or Path(tempfile.mkdtemp(prefix="dbc-codegen-fuzz-"))
    work.mkdir(parents=True, exist_ok=True)
    scratch = Path(tempfile.mkdtemp(prefix="dbc-codegen-fuzz-case-"))
    started = time.monotonic()
    failures = accepted = refused = compiled = 0
    case = 0
    try:
        while ((args.cases is None or case < args.cases)
               and (args.time is None or time.monotonic() - started < args.time)):
            data = mutant(good, args.seed, case)
            path = scratch / "mutant.dbc"
            header = scratch / "mutant_messages.hpp"
            header.unlink(missing_ok=True)
            path.write_bytes(data)
            try:
                result = subprocess.run([sys.executable, str(args.codegen), str(path), "--header", str(header)],
                                        capture_output=True, text=True, errors="replace",
                                        timeout=args.case_timeout, check=False)
                problem = judge(result, path, header)
            except subprocess.TimeoutExpired:
                result = None
                problem = f"no answer within {args.case_timeout:g} s (a hang)"
            if problem is None and result is not None and result.returncode == 0:
                accepted += 1
                if compiled < args.compile_limit:
                    compiled += 1
                    ok, errors = compiles(header, scratch, args.compiler)
                    if not ok:
                        problem = "exit 0, but the header does not compile:\n" + errors
            elif problem is None:
                refused += 1
            if problem is not None:
                failures += 1
                (work / f"failure-{failures}.dbc").write_bytes(data)
                (work / f"failure-{failures}.txt").write_text(f"seed {args.seed} case {case}\n{problem}\n",
                                                              encoding="utf-8")
                print(f"dbc_codegen_fuzz: case {case} (seed {args.seed}): {problem.splitlines()[0]} "
                      f"-> {work / f'failure-{failures}.dbc'}", file=sys.stderr)
                if failures >= 10:
                    break
            case += 1
    finally:
        shutil.rmtree(scratch, ignore_errors=True)
    elapsed = time.monotonic() - started
    print(f"dbc_codegen_fuzz: {case} mutants of seed {args.seed} in {elapsed:.0f} s: {accepted} accepted "
          f"({compiled} compiled), {refused} refused with file:line, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
