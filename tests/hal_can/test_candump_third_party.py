#!/usr/bin/python3
"""The candump log format as third-party tools write and read it, through excavator-trace
(hal/can/candump_log's reader and writer). No CAN interface is needed.

- python-can (Debian's python3-can 4.1): a log written with its CanutilsLogWriter, holding
  standard, extended, remote, error and CAN FD frames, reads in excavator-trace to the same
  number of frames with the same fields; and python-can's CanutilsLogReader reads the log
  excavator-trace writes back (`excavator-trace log`) to the messages that were written.
- can-utils: `log2long` (can-utils' own parser, lib.c parse_canframe) reads the lines
  excavator-trace writes to the same frames; `log2asc` then `asc2log` (Vector ASC and back)
  of such a log reads back to the same frames.

Run: EXCAVATOR_TRACE=build/bin/excavator-trace /usr/bin/python3 tests/hal_can/test_candump_third_party.py
(ctest: hal_can_candump_third_party)
"""
from __future__ import annotations

import csv
import io
import os
import re
import shutil
import subprocess
import tempfile
import unittest

TRACE = os.environ.get("EXCAVATOR_TRACE", "")

try:
    import can  # python3-can, installed by tools/install-deps
except ImportError:  # reported by the test below, not as an import error of the whole file
    can = None


def trace(command: str, path: str, *options: str) -> str:
    result = subprocess.run([TRACE, command, path, *options], capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise AssertionError(f"excavator-trace {command} {path} exited {result.returncode}: {result.stderr}")
    return result.stdout


def frames(path: str) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO(trace("frames", path))))


def require(tool: str) -> str:
    path = shutil.which(tool)
    if path is None:
        raise AssertionError(f"{tool} is missing: install can-utils (tools/install-deps --hil)")
    return path


# A log of every kind, written as candump would; the frames below survive Vector ASC (which
# has no raw DLCs, no error classes beyond "ErrorFrame", and marks every frame Rx).
EVERY_KIND = """\
(1700000000.000000) vcan0 123#DEADBEEF
(1700000000.001000) vcan0 000#
(1700000000.002500) vcan0 1ABCDE12#C0FFEE
(1700000000.003000) vcan0 00000001#0102030405060708
(1700000000.004000) vcan0 123#R
(1700000000.005000) vcan0 7FF#R4
(1700000000.006000) vcan0 12345678#R8
(1700000000.007000) vcan0 20000080#0000000000000000
(1700000000.008000) vcan0 123##1AABBCCDDEEFF001122334455
(1700000000.009000) vcan0 1ABCDE12##3{fd64}
(1700000000.010000) vcan0 456##0
(1700000000.011000) vcan0 7FF#1122334455667788
""".format(fd64="".join(f"{i:02X}" for i in range(64)))


class WorkDir(unittest.TestCase):
    def setUp(self) -> None:
        self.assertTrue(TRACE and os.access(TRACE, os.X_OK),
                        f"EXCAVATOR_TRACE must name the excavator-trace binary (got {TRACE!r})")
        self.dir = tempfile.mkdtemp(prefix="candump-third-party-")

    def tearDown(self) -> None:
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, name: str) -> str:
        return os.path.join(self.dir, name)

    def write(self, name: str, text: str) -> str:
        with open(self.path(name), "w") as f:
            f.write(text)
        return self.path(name)


class PythonCan(WorkDir):
    def messages(self) -> list:
        m = can.Message
        return [
            m(timestamp=1700000000.0, arbitration_id=0x123, is_extended_id=False, data=bytes.fromhex("DEADBEEF"),
              channel="vcan0", is_rx=True),
            m(timestamp=1700000000.001, arbitration_id=0x000, is_extended_id=False, data=b"", channel="vcan0",
              is_rx=False),
            m(timestamp=1700000000.0025, arbitration_id=0x1ABCDE12, is_extended_id=True, data=bytes([0xC0, 0xFF, 0xEE]),
              channel="vcan0", is_rx=True),
            m(timestamp=1700000000.003, arbitration_id=0x7FF, is_extended_id=False, is_remote_frame=True, dlc=4,
              channel="vcan0", is_rx=False),
            m(timestamp=1700000000.004, arbitration_id=0x12345678, is_extended_id=True, is_remote_frame=True, dlc=0,
              channel=1, is_rx=True),
            m(timestamp=1700000000.005, is_error_frame=True, channel="vcan0"),
            m(timestamp=1700000000.006, arbitration_id=0x123, is_extended_id=False, is_fd=True, bitrate_switch=True,
              data=bytes(range(12)), channel="vcan0", is_rx=True),
            m(timestamp=1700000000.007, arbitration_id=0x1ABCDE12, is_extended_id=True, is_fd=True,
              bitrate_switch=True, error_state_indicator=True, data=bytes(range(64)), channel="vcan0", is_rx=False),
            m(timestamp=1700000000.008, arbitration_id=0x456, is_extended_id=False, is_fd=True, data=b"",
              channel="vcan0", is_rx=True),
        ]

    def test_python_can_is_installed(self) -> None:
        self.assertIsNotNone(can, "python3-can is missing: install it (tools/install-deps)")

    def test_a_log_python_can_writes_reads_to_the_same_frames(self) -> None:
        self.assertIsNotNone(can, "python3-can is missing: install it (tools/install-deps)")
        written = self.messages()
        path = self.path("python-can.log")
        with can.CanutilsLogWriter(path) as writer:
            for message in written:
                writer.on_message_received(message)
        rows = frames(path)
        self.assertEqual(len(rows), len(written))
        for message, row in zip(written, rows):
            with self.subTest(row=row):
                self.assertEqual(row["t_s"], f"{message.timestamp:.6f}")
                channel = message.channel if isinstance(message.channel, str) else f"can{message.channel}"
                self.assertEqual(row["iface"], channel)
                if message.is_error_frame:
                    # python-can writes CAN_ERR_FLAG | CAN_ERR_BUSERROR, no data, no direction.
                    self.assertEqual((row["id_hex"], row["kind"], row["len"], row["direction"]),
                                     ("0x20000080", "error", "0", ""))
                    continue
                digits = 8 if message.is_extended_id else 3
                self.assertEqual(row["id_hex"], f"0x{message.arbitration_id:0{digits}X}")
                kind = "remote" if message.is_remote_frame else "fd" if message.is_fd else "data"
                self.assertEqual(row["kind"], kind)
                flags = [name for name, on in (("ext", message.is_extended_id), ("brs", message.bitrate_switch),
                                               ("esi", message.error_state_indicator)) if on]
                self.assertEqual(row["flags"], "+".join(flags))
                # python-can 4.1 writes a remote request without its length ("123#R").
                self.assertEqual(int(row["len"]), 0 if message.is_remote_frame else len(message.data))
                self.assertEqual(row["data_hex"], "" if message.is_remote_frame else message.data.hex().upper())
                self.assertEqual(row["direction"], "R" if message.is_rx else "T")

    def test_python_can_reads_the_log_excavator_trace_writes(self) -> None:
        self.assertIsNotNone(can, "python3-can is missing: install it (tools/install-deps)")
        source = self.write("every-kind.log", EVERY_KIND.replace("vcan0 123#DEADBEEF", "vcan0 123#DEADBEEF T"))
        canonical = self.write("canonical.log", trace("log", source))
        rows = frames(source)
        read = list(can.CanutilsLogReader(canonical))
        self.assertEqual(len(read), len(rows))
        for row, message in zip(rows, read):
            with self.subTest(row=row):
                self.assertAlmostEqual(message.timestamp, float(row["t_s"]), places=6)
                if row["kind"] == "error":
                    self.assertTrue(message.is_error_frame)
                    continue
                self.assertEqual(message.channel, row["iface"])
                self.assertEqual(message.arbitration_id, int(row["id_hex"], 16))
                self.assertEqual(message.is_extended_id, "ext" in row["flags"])
                self.assertEqual(message.is_remote_frame, row["kind"] == "remote")
                self.assertEqual(message.is_fd, row["kind"] == "fd")
                self.assertEqual(message.bitrate_switch, "brs" in row["flags"])
                self.assertEqual(message.error_state_indicator, "esi" in row["flags"])
                self.assertEqual(message.dlc, int(row["len"]))
                if row["kind"] != "remote":
                    self.assertEqual(bytes(message.data).hex().upper(), row["data_hex"])
                self.assertEqual(message.is_rx, row["direction"] != "T")


class CanUtils(WorkDir):
    LONG_LINE = re.compile(r"^\((?P<t>\d+\.\d{6})\)\s+(?P<iface>\S+)\s+(?P<id>[0-9A-F]+)\s+\[(?P<len>\d+)\]\s+(?P<rest>.*)$")

    def test_log2long_reads_the_lines_excavator_trace_writes(self) -> None:
        log2long = require("log2long")
        source = self.write("every-kind.log", EVERY_KIND.replace("#1122334455667788\n", "#1122334455667788_C\n"))
        canonical = trace("log", source)
        long_form = subprocess.run([log2long], input=canonical, capture_output=True, text=True, check=True).stdout
        lines = long_form.splitlines()
        rows = frames(source)
        self.assertEqual(len(lines), len(rows))
        for row, line in zip(rows, lines):
            with self.subTest(line=line):
                match = self.LONG_LINE.match(line)
                self.assertIsNotNone(match, line)
                self.assertEqual(match["t"], row["t_s"])
                self.assertEqual("0x" + match["id"], row["id_hex"])
                self.assertEqual(int(match["len"]), int(row["len"]))
                if row["kind"] == "remote":
                    self.assertEqual(match["rest"], "remote request")
                else:
                    data = "".join(match["rest"].split()[:int(row["len"])])
                    self.assertEqual(data, row["data_hex"])
                if row["kind"] == "error":
                    self.assertIn("ERRORFRAME", match["rest"])

    def test_log2asc_then_asc2log_gives_the_same_frames(self) -> None:
        log2asc, asc2log = require("log2asc"), require("asc2log")
        source = self.write("every-kind.log", EVERY_KIND)
        canonical = self.write("canonical.log", trace("log", source))
        asc = self.path("bus.asc")
        subprocess.run([log2asc, "-I", canonical, "-O", asc, "vcan0"], capture_output=True, check=True)
        back = self.path("back.log")
        subprocess.run([asc2log, "-I", asc, "-O", back], capture_output=True, check=True)
        before, after = frames(canonical), frames(back)
        self.assertEqual(len(after), len(before))

        def micros(row: dict[str, str]) -> int:
            return int(row["t_s"].replace(".", ""))

        # ASC keeps the times relative to the first frame, and names channels by number.
        for old, new in zip(before, after):
            with self.subTest(frame=old):
                self.assertEqual(micros(new) - micros(after[0]), micros(old) - micros(before[0]))
                for field in ("id_hex", "kind", "flags", "dlc", "len", "data_hex", "wire_bits"):
                    self.assertEqual(new[field], old[field], field)


if __name__ == "__main__":
    unittest.main(verbosity=2)
