#!/usr/bin/python3
"""tools/trace plot on the golden traces (tests/traces/*.log.xz), run as a user runs it.

- The default figure of a golden trace: exit 0, a PNG (its signature and IHDR read here, not by
  matplotlib) of 1200 x (80 + 220 per subplot) px with the five default subplots.
- Frames E2E rejected are not plotted as values: on the trace with injected bad frames, each
  subplot's plotted and rejected counts equal what `excavator-trace stats --json` counts for
  its message (accepted: ok, ok_some_lost, initial; rejected: the rest), and the figure has
  red rejection marks; the clean lockstep trace has none (pixels read back with matplotlib).
- --signal: a qualified name and a name two messages share (FaultCode: two subplots), a width
  of its own: the PNG's size follows.
- What plot reads: `excavator-trace decode --csv --signal` keeps the chosen signals' frames and
  rows only, one Theta4 row per EncoderBucket frame, the first decoded here by hand from its bytes.
- Bad input: an unknown signal (exit 2, naming it and listing the DBC's signals), a malformed
  line (exit 2, LOG:LINE), an unreadable log (exit 4), an unwritable PNG (exit 4), standard
  input as LOG (exit 2); tools/trace --help lists plot.

Run: EXCAVATOR_TRACE=build/bin/excavator-trace /usr/bin/python3 tests/tools/test_trace_plot.py
(ctest: tools_trace_plot)
"""
from __future__ import annotations

import json
import lzma
import os
import re
import shutil
import struct
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TRACES = os.path.join(ROOT, "tests", "traces")
WRAPPER = os.path.join(ROOT, "tools", "trace")
TRACE = os.environ.get("EXCAVATOR_TRACE", "")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
# tab:red, what the script marks rejected frames with, as 8-bit RGB.
REJECTION_RED = (214, 39, 40)


def png_size(path: str) -> tuple[int, int]:
    """Width and height from the IHDR chunk (PNG spec: the first chunk, after the signature)."""
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != PNG_SIGNATURE or head[12:16] != b"IHDR":
        raise AssertionError(f"{path} is no PNG (starts {head[:16]!r})")
    return struct.unpack(">II", head[16:24])


def red_pixels(path: str) -> int:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image
    import numpy
    rgb = (matplotlib.image.imread(path)[:, :, :3] * 255).round().astype(int)
    return int(numpy.all(numpy.abs(rgb - numpy.array(REJECTION_RED)) <= 2, axis=2).sum())


class TracePlot(unittest.TestCase):
    @classmethod
    def setUpClass(cls) -> None:
        if not (TRACE and os.access(TRACE, os.X_OK)):
            raise AssertionError(f"EXCAVATOR_TRACE must name the excavator-trace binary (got {TRACE!r})")
        cls.dir = tempfile.mkdtemp(prefix="trace-plot-")
        cls.logs = {}
        for name in ("lockstep-homogeneous", "lockstep-bilayered-bad-frames"):
            path = os.path.join(cls.dir, f"{name}.log")
            with lzma.open(os.path.join(TRACES, f"{name}.log.xz"), "rb") as packed, open(path, "wb") as plain:
                shutil.copyfileobj(packed, plain)
            cls.logs[name] = path

    @classmethod
    def tearDownClass(cls) -> None:
        shutil.rmtree(cls.dir, ignore_errors=True)

    def plot(self, *arguments: str) -> subprocess.CompletedProcess:
        environment = dict(os.environ, EXCAVATOR_TRACE=TRACE)
        return subprocess.run([WRAPPER, "plot", *arguments], capture_output=True, text=True, check=False,
                              env=environment, timeout=120)

    def out(self, name: str) -> str:
        return os.path.join(self.dir, name)

    def subplot_counts(self, stdout: str) -> dict[str, tuple[int, int]]:
        """'  Message.Signal (0x...) [unit]: N frames plotted, M rejected by E2E (marked)' lines."""
        counts = {}
        for match in re.finditer(r"^  (\S+) \((0x[0-9A-F]+)\) \[[^]]*\]: (\d+) frames plotted, (\d+) rejected",
                                 stdout, re.MULTILINE):
            counts[match[1]] = (int(match[3]), int(match[4]))
        return counts

    def test_default_figure_of_a_golden_trace(self) -> None:
        png = self.out("default.png")
        result = self.plot(self.logs["lockstep-homogeneous"], "-o", png)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertGreater(os.path.getsize(png), 20_000, "a figure of five curves is more than an empty frame")
        self.assertEqual(png_size(png), (1200, 80 + 220 * 5))
        self.assertEqual(list(self.subplot_counts(result.stdout)),
                         ["EncoderBoomArm.Theta2", "EncoderBoomArm.Theta3", "EncoderBucket.Theta4",
                          "BucketForce.ForceTangential", "BucketForce.ForceNormal"], result.stdout)
        self.assertEqual(red_pixels(png), 0, "a clean lockstep trace has no rejected frame to mark")

    def test_rejected_frames_are_marked_not_plotted(self) -> None:
        log = self.logs["lockstep-bilayered-bad-frames"]
        png = self.out("bad-frames.png")
        result = self.plot(log, "-o", png)
        self.assertEqual(result.returncode, 0, result.stderr)
        stats = json.loads(subprocess.run([TRACE, "stats", log, "--json"], capture_output=True, text=True,
                                          check=True).stdout)["by_id"]
        identifiers = {"EncoderBoomArm": "0x181", "EncoderBucket": "0x182", "BucketForce": "0x183"}
        counts = self.subplot_counts(result.stdout)
        self.assertEqual(len(counts), 5, result.stdout)
        any_rejected = 0
        for subplot, (plotted, rejected) in counts.items():
            e2e = stats[identifiers[subplot.split(".")[0]]]["e2e"]
            accepted = e2e["ok"] + e2e["ok_some_lost"] + e2e["initial"]
            self.assertEqual((plotted, rejected), (accepted, sum(e2e.values()) - accepted), subplot)
            any_rejected += rejected
        self.assertGreater(any_rejected, 100, "the trace with injected frames has rejected sensor frames")
        self.assertGreater(red_pixels(png), 100, "the rejected frames are marked in red")

    def test_chosen_signals_and_width(self) -> None:
        png = self.out("chosen.png")
        result = self.plot(self.logs["lockstep-homogeneous"], "--signal", "EncoderBucket.Theta4",
                           "--signal", "FaultCode,ControllerState", "--width-px", "800", "-o", png)
        self.assertEqual(result.returncode, 0, result.stderr)
        subplots = list(self.subplot_counts(result.stdout))
        self.assertEqual(sorted(subplots), sorted(["EncoderBucket.Theta4", "ControllerStatus.FaultCode",
                                                   "PlantStatus.FaultCode", "ControllerStatus.ControllerState"]),
                         result.stdout)
        self.assertEqual(png_size(png), (800, 80 + 220 * 4))

    def test_unknown_signal_is_refused(self) -> None:
        png = self.out("unknown.png")
        result = self.plot(self.logs["lockstep-homogeneous"], "--signal", "Theta9", "-o", png)
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn("'Theta9'", result.stderr)
        self.assertIn("EncoderBucket.Theta4", result.stderr, "the known signals are listed")
        self.assertFalse(os.path.exists(png))

    def test_bad_input(self) -> None:
        broken = self.out("broken.log")
        with open(self.logs["lockstep-homogeneous"]) as f:
            lines = f.readlines()
        with open(broken, "w") as f:
            f.writelines(lines[:9] + ["(1700000000.000000) vcan0 18Z#00\n"] + lines[9:])
        result = self.plot(broken, "-o", self.out("broken.png"))
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertIn(f"{broken}:10:", result.stderr)
        result = self.plot(self.out("missing.log"), "-o", self.out("missing.png"))
        self.assertEqual(result.returncode, 4, result.stderr)
        self.assertIn("missing.log", result.stderr)
        result = self.plot(self.logs["lockstep-homogeneous"], "-o", os.path.join(self.dir, "no-such-dir", "x.png"))
        self.assertEqual(result.returncode, 4, result.stderr)
        self.assertIn("cannot write", result.stderr)
        result = self.plot("-", "-o", self.out("stdin.png"))
        self.assertEqual(result.returncode, 2, result.stderr)
        result = self.plot(self.logs["lockstep-homogeneous"])
        self.assertEqual(result.returncode, 2, "-o PNG is required")

    def test_decode_csv_keeps_only_the_chosen_signals(self) -> None:
        """What plot reads: `decode --csv --signal` keeps the chosen signals' frames and rows only."""
        log = self.logs["lockstep-homogeneous"]
        text = subprocess.run([TRACE, "decode", log, "--csv", "--signal", "EncoderBucket.Theta4,FaultCode"],
                              capture_output=True, text=True, check=True).stdout
        rows = [line.split(",") for line in text.splitlines()[1:]]
        self.assertEqual({(r[1], r[3]) for r in rows},
                         {("0x182", "e2e"), ("0x182", "Theta4"), ("0x710", "e2e"), ("0x710", "FaultCode"),
                          ("0x711", "e2e"), ("0x711", "FaultCode")})
        with open(log) as f:
            bucket = [line.split()[2].split("#")[1] for line in f if line.split()[2].startswith("182#")]
        theta4 = [r for r in rows if r[3] == "Theta4"]
        self.assertEqual(len(theta4), len(bucket), "one Theta4 row per EncoderBucket frame of the log")
        # hal/excavator.dbc: Theta4 : 12|19@1+ (1E-005,-3.75), Intel byte order, over the 4 bytes.
        raw = int.from_bytes(bytes.fromhex(bucket[0]), "little") >> 12 & (1 << 19) - 1
        self.assertEqual(theta4[0][4], f"{raw * 1e-5 - 3.75:.5f}")
        self.assertEqual(theta4[0][5], "rad")

    def test_help_lists_plot(self) -> None:
        environment = dict(os.environ, EXCAVATOR_TRACE=TRACE)
        listing = subprocess.run([WRAPPER, "--help"], capture_output=True, text=True, check=False, env=environment)
        self.assertEqual(listing.returncode, 0)
        self.assertIn("tools/trace plot LOG [--signal NAME]... -o PNG", listing.stdout)
        own = self.plot("--help")
        self.assertEqual(own.returncode, 0)
        self.assertIn("rejected", own.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
