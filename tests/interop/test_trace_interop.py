#!/usr/bin/python3
"""The golden traces (tests/traces/*.log.xz) through third-party tools, and back into the
controller. No CAN interface is needed (the bus half is bus_tools_in_sandbox.py).

tests/hal_can/test_candump_third_party.py proves the line format on a dozen hand-made frames
of every kind; this proves it on whole digs, where a tool that rounds a timestamp, drops a
line or reorders frames would change what a replay feeds the firmware:

- python-can (Debian's python3-can 4.1): its CanutilsLogReader reads every golden trace to as
  many frames as `excavator-trace stats --json` counts; the lockstep homogeneous dig read by
  python-can and written again by its CanutilsLogWriter (which adds the direction " R" and
  prints the time with %f) replays into the controller with no frame different.
- can-utils: the same dig through `log2asc` (Vector ASC: times relative to the first frame,
  channels by number) and back through `asc2log` replays into the controller with no frame
  different, and every message stream is equal to the original's (`excavator-trace diff`).

Run: EXCAVATOR_TRACE=build/bin/excavator-trace /usr/bin/python3 tests/interop/test_trace_interop.py
(ctest: interop_trace_third_party)
"""
from __future__ import annotations

import glob
import json
import lzma
import os
import shutil
import subprocess
import tempfile
import unittest

TRACE = os.environ.get("EXCAVATOR_TRACE", "")
GOLDEN = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "traces")
CONTROLLER_IDS = ("080", "100", "710")

try:
    import can  # python3-can, installed by tools/install-deps
except ImportError:  # reported by the tests below, not as an import error of the whole file
    can = None


def require(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        raise AssertionError(f"{tool} is missing: install can-utils (tools/install-deps --hil)")
    return path


class GoldenTraces(unittest.TestCase):
    def setUp(self) -> None:
        self.assertTrue(TRACE and os.access(TRACE, os.X_OK),
                        f"EXCAVATOR_TRACE must name the excavator-trace binary (got {TRACE!r})")
        self.dir = tempfile.mkdtemp(prefix="trace-interop-")

    def tearDown(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def unpacked(self, name: str) -> str:
        """tests/traces/NAME.log.xz decompressed with Python's lzma (not the project's code)."""
        path = os.path.join(self.dir, f"{name}.log")
        with lzma.open(os.path.join(GOLDEN, f"{name}.log.xz"), "rb") as packed, open(path, "wb") as plain:
            shutil.copyfileobj(packed, plain)
        return path

    def tool(self, *arguments: str) -> subprocess.CompletedProcess:
        return subprocess.run([TRACE, *arguments], capture_output=True, text=True, check=False)

    def assert_replays_into_the_controller(self, log: str, original: str) -> None:
        """LOG replayed into the controller: exit 0, no mismatch, every controller frame of
        ORIGINAL (counted from its text) compared."""
        out = os.path.join(self.dir, os.path.basename(log) + "-replay")
        result = self.tool("replay", log, "--node", "controller", "--scenario", "homogeneous", "--out", out)
        self.assertEqual(result.returncode, 0, f"replay of {log} into the controller: {result.stdout}{result.stderr}")
        with open(os.path.join(out, "replay.json")) as f:
            report = json.load(f)
        self.assertEqual(report["mismatches"], 0, report["first_mismatch"])
        with open(original) as f:
            controller_frames = sum(1 for line in f if line.split()[2][:3] in CONTROLLER_IDS)
        self.assertEqual(report["frames_compared"], controller_frames,
                         "every controller frame of the original trace was compared")


class PythonCan(GoldenTraces):
    def test_python_can_reads_every_golden_trace_to_the_frames_excavator_trace_counts(self) -> None:
        self.assertIsNotNone(can, "python3-can is missing: install it (tools/install-deps)")
        traces = sorted(os.path.basename(p).removesuffix(".log.xz") for p in glob.glob(os.path.join(GOLDEN, "*.log.xz")))
        self.assertGreaterEqual(len(traces), 5, f"the golden traces of docs/TRACES.md, found {traces}")
        for name in traces:
            with self.subTest(trace=name):
                log = self.unpacked(name)
                read_by_python_can = sum(1 for _ in can.CanutilsLogReader(log))
                stats = self.tool("stats", log, "--json")
                self.assertEqual(stats.returncode, 0, stats.stderr)
                counted = json.loads(stats.stdout)["frames"]
                self.assertGreater(counted, 7000, "a whole dig")
                self.assertEqual(read_by_python_can, counted,
                                 f"{name}: python-can read {read_by_python_can} frames, excavator-trace {counted}")

    def test_a_trace_rewritten_by_python_can_replays_into_the_controller(self) -> None:
        self.assertIsNotNone(can, "python3-can is missing: install it (tools/install-deps)")
        original = self.unpacked("lockstep-homogeneous")
        rewritten = os.path.join(self.dir, "python-can.log")
        with can.CanutilsLogWriter(rewritten) as writer:
            for message in can.CanutilsLogReader(original):
                writer.on_message_received(message)
        with open(rewritten) as f:
            first = f.readline()
        self.assertTrue(first.rstrip().endswith(" R"), f"python-can's own line (with a direction): {first!r}")
        self.assert_replays_into_the_controller(rewritten, original)


class CanUtils(GoldenTraces):
    def test_log2asc_then_asc2log_replays_into_the_controller(self) -> None:
        log2asc, asc2log = require("log2asc"), require("asc2log")
        original = self.unpacked("lockstep-homogeneous")
        asc = os.path.join(self.dir, "bus.asc")
        subprocess.run([log2asc, "-I", original, "-O", asc, "vcan0"], capture_output=True, check=True)
        back = os.path.join(self.dir, "asc2log.log")
        subprocess.run([asc2log, "-I", asc, "-O", back], capture_output=True, check=True)
        diff = self.tool("diff", original, back)
        self.assertEqual(diff.returncode, 0, f"every message stream survives ASC: {diff.stdout}{diff.stderr}")
        self.assert_replays_into_the_controller(back, original)


if __name__ == "__main__":
    unittest.main(verbosity=2)
