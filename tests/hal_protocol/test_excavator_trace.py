#!/usr/bin/python3
"""Tests of excavator-trace (tools/excavator_trace), the bus-log viewer of docs/PROTOCOL.md.

The frames are the hand-computed ones of docs/PROTOCOL.md ("Worked example"), which the C++
test codec_worked_example_test.cpp pins too, so viewer and codec agree on the wire format.
Frames of other contents get their CRC from an independent implementation of the E2E CRC here
(AUTOSAR profile 1 as docs/PROTOCOL.md describes it), checked against published and
hand-computed values first; bit counts are checked against a hand count and against an
independent bit-by-bit count of the frame on the wire (CRC-15 checked against its catalogue
check value).

Run: EXCAVATOR_TRACE=build/bin/excavator-trace /usr/bin/python3 tests/hal_protocol/test_excavator_trace.py
(ctest: hal_protocol_excavator_trace, which sets EXCAVATOR_TRACE)
"""
from __future__ import annotations

import csv
import io
import json
import os
import random
import subprocess
import tempfile
import unittest
from typing import Iterable

TRACE = os.environ.get("EXCAVATOR_TRACE", "")

COMMAND = "(1700000000.000000) vcan0 100#58A58661793E1900"
ENCODERS = "(1700000000.001000) vcan0 181#AF8F1A06D084"


# ---------------------------------------------------------------------------------------------
# Independent references

def e2e_crc(data_id: int, data: bytes) -> int:
    """AUTOSAR profile 1 CRC as docs/PROTOCOL.md states it: register 0x00, polynomial 0x1D,
    over data ID low byte, high byte and data[1:], no final XOR."""
    reg = 0
    for byte in bytes((data_id & 0xFF, data_id >> 8)) + data[1:]:
        reg ^= byte
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg


def can_crc15(bits: Iterable[int]) -> int:
    reg = 0
    for bit in bits:
        top = ((reg >> 14) & 1) ^ bit
        reg = (reg << 1) & 0x7FFF
        if top:
            reg ^= 0x4599
    return reg


def msb_first(value: int, width: int) -> list[int]:
    return [(value >> (width - 1 - i)) & 1 for i in range(width)]


def wire_bits(can_id: int, data: bytes, extended: bool = False, remote: bool = False,
              length: int | None = None) -> int:
    """Bits of one classical frame with its actual stuff bits and the 3-bit intermission."""
    fields = [0]                                                   # SOF
    if extended:
        fields += msb_first(can_id >> 18, 11) + [1, 1]             # base ID, SRR, IDE
        fields += msb_first(can_id & 0x3FFFF, 18) + [int(remote), 0, 0]  # ID ext, RTR, r1, r0
    else:
        fields += msb_first(can_id, 11) + [int(remote), 0, 0]      # ID, RTR, IDE, r0
    fields += msb_first(len(data) if length is None else length, 4)  # DLC
    for byte in b"" if remote else data:
        fields += msb_first(byte, 8)
    fields += msb_first(can_crc15(fields), 15)
    stuff = 0
    run_bit, run_length = None, 0
    for bit in fields:
        if bit == run_bit:
            run_length += 1
        else:
            run_bit, run_length = bit, 1
        if run_length == 5:  # a complementary stuff bit follows and starts the next run
            stuff += 1
            run_bit, run_length = 1 - bit, 1
    return len(fields) + stuff + 1 + 2 + 7 + 3  # CRC delimiter, ACK slot+delimiter, EOF, IFS


def with_crc(can_id: int, data_id: int, data: bytes, time: str = "1700000000.010000") -> str:
    frame = bytes([e2e_crc(data_id, data)]) + data[1:]
    return f"({time}) vcan0 {can_id:03X}#{frame.hex().upper()}"


# ---------------------------------------------------------------------------------------------

def run(log_text: str, *arguments: str) -> subprocess.CompletedProcess[str]:
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as log:
        log.write(log_text)
    try:
        command, *options = arguments
        return subprocess.run([TRACE, command, log.name, *options], capture_output=True, text=True, check=False)
    finally:
        os.unlink(log.name)


def table(log_text: str, *options: str) -> list[list[str]]:
    """decode's rows (header dropped), split into t_s, iface, id, message, ctr, e2e, signals."""
    result = run(log_text, "decode", *options)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].split()[:6] == ["t_s", "iface", "id", "message", "ctr", "e2e"], lines[0]
    return [line.split(None, 6) for line in lines[1:]]


def csv_rows(log_text: str, command: str, *options: str) -> list[dict[str, str]]:
    result = run(log_text, command, *options)
    assert result.returncode == 0, result.stderr
    return list(csv.DictReader(io.StringIO(result.stdout)))


def stats(log_text: str, *options: str) -> dict:
    result = run(log_text, "stats", "--json", *options)
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


class Setup(unittest.TestCase):
    def test_the_program_is_given(self) -> None:
        self.assertTrue(TRACE and os.access(TRACE, os.X_OK),
                        f"EXCAVATOR_TRACE must name the excavator-trace binary (got {TRACE!r})")


class Decoding(unittest.TestCase):
    def test_crc_reference_matches_the_published_and_hand_computed_values(self) -> None:
        self.assertEqual(e2e_crc(0x0123, bytes(8)), 0xCC)   # autosar-e2e
        self.assertEqual(e2e_crc(0x0123, bytes([0, 1] + [0] * 6)), 0x91)
        self.assertEqual(e2e_crc(0x1100, bytes.fromhex("00A58661793E1900")), 0x58)
        self.assertEqual(e2e_crc(0x1181, bytes.fromhex("008F1A06D084")), 0xAF)

    def test_worked_example_frames_decode_to_their_physical_values(self) -> None:
        self.assertEqual(table(f"{COMMAND}\n{ENCODERS}\n"), [
            ["1700000000.000000", "vcan0", "100", "CylinderCommand", "5", "initial",
             "BoomForceSetpoint=100000 N, ArmForceSetpoint=-50000 N, BucketForceSetpoint=1600 N"],
            ["1700000000.001000", "vcan0", "181", "EncoderBoomArm", "15", "initial",
             "Theta2=0.25000 rad, Theta3=-1.50000 rad"],
        ])

    def test_csv_is_long_form_in_physical_units_with_the_e2e_verdict(self) -> None:
        result = run(f"{COMMAND}\n{ENCODERS}\n", "decode", "--csv")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout.splitlines(), [
            "t,id,message,signal,value,unit",
            "1700000000.000000,0x100,CylinderCommand,e2e,initial,",
            "1700000000.000000,0x100,CylinderCommand,BoomForceSetpoint,100000,N",
            "1700000000.000000,0x100,CylinderCommand,ArmForceSetpoint,-50000,N",
            "1700000000.000000,0x100,CylinderCommand,BucketForceSetpoint,1600,N",
            "1700000000.001000,0x181,EncoderBoomArm,e2e,initial,",
            "1700000000.001000,0x181,EncoderBoomArm,Theta2,0.25000,rad",
            "1700000000.001000,0x181,EncoderBoomArm,Theta3,-1.50000,rad",
        ])

    def test_e2e_verdicts_per_id(self) -> None:
        ok_next = with_crc(0x181, 0x1181, bytes.fromhex("00801A06D084"))         # counter 0
        jump = with_crc(0x181, 0x1181, bytes.fromhex("00831A06D084"))            # counter 3
        corrupted = ENCODERS[:-1] + "5"
        short = "(1700000000.020000) vcan0 181#AF8F1A06D0"
        log = "\n".join([COMMAND, ENCODERS, ENCODERS, corrupted, ok_next, jump, short]) + "\n"
        rows = table(log)
        self.assertEqual([row[5] for row in rows], ["initial", "initial", "repeated", "bad_crc", "ok",
                                                    "wrong_sequence(lost=2)", "wrong_length"])
        self.assertEqual(rows[6][6], "5 bytes, the DBC's DLC is 6: not decoded")
        verdicts = [r["value"] for r in csv_rows(log, "decode", "--csv") if r["signal"] == "e2e"]
        self.assertEqual(verdicts, ["initial", "initial", "repeated", "bad_crc", "ok", "wrong_sequence",
                                    "wrong_length"])
        encoders = stats(log)["by_id"]["0x181"]
        self.assertEqual(encoders["e2e"], {"ok": 1, "ok_some_lost": 0, "initial": 1, "repeated": 1,
                                           "wrong_sequence": 1, "bad_crc": 1, "wrong_length": 1})
        self.assertEqual((encoders["counter_gaps"], encoders["lost_frames"], encoders["crc_failures"]), (1, 2, 1))
        self.assertEqual(stats(log)["by_id"]["0x100"]["counter_gaps"], 0)

    def test_values_beyond_the_limits_foreign_ids_and_error_frames_are_marked(self) -> None:
        # Theta2 raw 120001 (limit 120000) at bits 12..29, Theta3 raw 150000 at bits 30..47.
        word = (1 << 8) | (120001 << 12) | (150000 << 30)
        beyond = with_crc(0x181, 0x1181, word.to_bytes(6, "little"))
        state = with_crc(0x710, 0x1710, bytes([0, 0x70] + [0] * 6))  # ControllerState 7: unlisted
        lines = [beyond, state, "(1700000000.030000) vcan0 123#DEADBEEF",
                 "(1700000000.040000) vcan0 20000080#0000000000000000",
                 "(1700000000.050000) vcan0 1ABCDE12#C0FFEE",
                 "(1700000000.060000) vcan0 100#R8",
                 "(1700000000.070000) vcan0 181##1AF8F1A06D084 T"]
        log = "\n".join(lines) + "\n"
        rows = table(log)
        self.assertIn("Theta2=1.20001 rad !out_of_range", rows[0][6])
        self.assertIn("Theta3=-1.36000 rad", rows[0][6])
        self.assertNotIn("Theta3=-1.36000 rad !out_of_range", rows[0][6])
        self.assertIn("ControllerState=unlisted(7) !out_of_range", rows[1][6])
        self.assertIn("FaultCode=none(0)", rows[1][6])
        self.assertEqual(rows[2][2:], ["123", "foreign", "-", "-", "data DEADBEEF"])
        self.assertEqual(rows[3][2:], ["20000080", "error", "-", "-", "error frame: bus-error; data 0000000000000000"])
        self.assertEqual(rows[4][2:], ["1ABCDE12", "foreign", "-", "-", "ext data C0FFEE"])
        self.assertEqual(rows[5][2:], ["100", "foreign", "-", "-", "remote request, length 8"],
                         "a remote request for a DBC ID is no message")
        self.assertEqual(rows[6][2:], ["181", "foreign", "-", "-", "fd brs data AF8F1A06D084"],
                         "an FD frame with a DBC ID is no message either")
        foreign = [r for r in csv_rows(log, "decode", "--csv") if r["signal"] == "frame"]
        self.assertEqual([(r["id"], r["message"], r["value"]) for r in foreign], [
            ("0x123", "foreign", "123#DEADBEEF"), ("0x20000080", "error", "20000080#0000000000000000"),
            ("0x1ABCDE12", "foreign", "1ABCDE12#C0FFEE"), ("0x100", "foreign", "100#R8"),
            ("0x181", "foreign", "181##1AF8F1A06D084")])
        by_id = stats(log)["by_id"]
        self.assertEqual((by_id["0x181"]["frames"], by_id["0x181"]["out_of_range"]), (1, 1))
        self.assertEqual((by_id["0x710"]["message"], by_id["0x710"]["out_of_range"]), ("ControllerStatus", 1))
        self.assertEqual((by_id["0x123"]["message"], by_id["0x123"]["out_of_range"]), ("foreign", None))
        self.assertEqual((by_id["0x20000080"]["message"], by_id["0x20000080"]["kind"]), ("error", "error"))
        self.assertEqual(by_id["0x100 remote"]["kind"], "remote")
        self.assertEqual((by_id["0x181 fd"]["kind"], by_id["0x181 fd"]["wire_bits"]), ("fd", None))
        self.assertEqual(stats(log)["frames_not_in_bus_load"], 2, "the error and the FD frame")

    def test_id_filter_keeps_the_listed_identifiers(self) -> None:
        log = "\n".join([COMMAND, ENCODERS, "(1700000000.030000) vcan0 123#DEADBEEF",
                         "(1700000000.040000) vcan0 20000080#"]) + "\n"
        self.assertEqual([row[2] for row in table(log, "--id", "0x181,123")], ["181", "123"])
        self.assertEqual([r["id_hex"] for r in csv_rows(log, "frames", "--id", "100")], ["0x100"])
        filtered = stats(log, "--id", "0x181")
        self.assertEqual((filtered["frames"], list(filtered["by_id"])), (1, ["0x181"]))
        self.assertAlmostEqual(filtered["span_s"], 0.04, places=12, msg="the span stays the whole log's")

    def test_standard_input_is_read_for_dash(self) -> None:
        result = subprocess.run([TRACE, "frames", "-"], input=COMMAND + "\n", capture_output=True, text=True,
                                check=False)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout.splitlines()[1],
                         f"1700000000.000000,vcan0,0x100,data,,8,8,58A58661793E1900,,{wire_bits(0x100, bytes.fromhex('58A58661793E1900'))}")


class Refusals(unittest.TestCase):
    def test_malformed_line_is_refused_with_its_line_and_column(self) -> None:
        for command in ("decode", "frames", "stats", "log"):
            result = run(f"{COMMAND}\nvcan0 100#58\n", command)
            self.assertEqual(result.returncode, 2, command)
            self.assertRegex(result.stderr, r"\.log:2: column 1: expected '\(' opening the timestamp", command)
        result = run(f"{COMMAND}\n\n(1700000000.000000) vcan0 100#58A5866179X\n", "decode")
        self.assertEqual(result.returncode, 2)
        self.assertRegex(result.stderr, r"\.log:3: column 41: data must be pairs of hex digits")

    def test_bad_usage_and_unreadable_logs_have_their_exit_codes(self) -> None:
        for arguments in (["decode"], ["summary", "x.log"], ["stats", "x.log", "--csv"],
                          ["frames", "x.log", "--json"], ["decode", "x.log", "--id", "0x2000000G"],
                          ["decode", "x.log", "--id", "0x20000000"], ["decode", "x.log", "y.log"]):
            result = subprocess.run([TRACE, *arguments], capture_output=True, text=True, check=False)
            self.assertEqual(result.returncode, 2, f"{arguments}: {result.stderr}")
            self.assertTrue(result.stderr.startswith("excavator-trace: "), result.stderr)
        missing = subprocess.run([TRACE, "decode", "/nonexistent/bus.log"], capture_output=True, text=True,
                                 check=False)
        self.assertEqual(missing.returncode, 4, missing.stderr)
        self.assertIn("cannot read /nonexistent/bus.log", missing.stderr)
        helped = subprocess.run([TRACE, "--help"], capture_output=True, text=True, check=False)
        self.assertEqual(helped.returncode, 0)
        self.assertIn("t,id,message,signal,value,unit", helped.stdout)


class WireBits(unittest.TestCase):
    def test_can_crc15_reference_check_value(self) -> None:
        # CRC-15/CAN of ASCII "123456789" is 0x059E (Rocksoft model catalogue).
        bits = [(byte >> (7 - i)) & 1 for byte in b"123456789" for i in range(8)]
        self.assertEqual(can_crc15(bits), 0x059E)

    def test_all_zero_frame_by_hand(self) -> None:
        # ID 0, DLC 0: SOF..DLC and the CRC-15 (0 for all-zero input) are 34 zero bits, so a
        # stuff bit follows every fifth: 6. Total 34 + 6 + 13 (delimiters, ACK, EOF, IFS) = 53.
        self.assertEqual(wire_bits(0x000, b""), 53)
        rows = csv_rows("(1.000000) vcan0 000#\n", "frames")
        self.assertEqual(rows[0]["wire_bits"], "53")

    def test_every_classical_kind_counts_as_the_reference_and_between_nominal_and_worst_case(self) -> None:
        rng = random.Random(5)
        lines, expected = [], []
        for n in range(2000):
            extended, remote = rng.random() < 0.3, rng.random() < 0.15
            length = rng.randrange(9)
            data = bytes(rng.randrange(256) for _ in range(0 if remote else length))
            can_id = rng.randrange(0x20000000 if extended else 0x800)
            ident = f"{can_id:08X}" if extended else f"{can_id:03X}"
            body = (f"R{length:X}" if length else "R") if remote else data.hex().upper()
            lines.append(f"({n}.000000) vcan0 {ident}#{body}")
            bits = wire_bits(can_id, data, extended, remote, length)
            stuffable = (54 if extended else 34) + 8 * len(data)
            self.assertGreaterEqual(bits, stuffable + 13)
            self.assertLessEqual(bits, stuffable + 13 + (stuffable - 1) // 4)
            expected.append(str(bits))
        got = [row["wire_bits"] for row in csv_rows("\n".join(lines) + "\n", "frames")]
        self.assertEqual(got, expected)

    def test_bus_load_of_a_log(self) -> None:
        # 1001 EncoderBucket frames 1 ms apart: 1000 frames per second of at least 79 bits.
        # Theta4 = 0 rad: raw (0 + 3.75) / 1e-5 = 375000 at bits 12..30.
        lines, bits = [], 0
        for n in range(1001):
            data = ((n % 16) << 8 | 375000 << 12).to_bytes(4, "little")
            frame = bytes([e2e_crc(0x1182, data)]) + data[1:]
            lines.append(f"({1700000000 + n / 1000:.6f}) vcan0 182#" + frame.hex())
            bits += wire_bits(0x182, frame)
        log = "\n".join(lines) + "\n"
        summary = stats(log)
        self.assertEqual((summary["frames"], summary["bit_rate_bit_per_s"]), (1001, 1_000_000))
        self.assertAlmostEqual(summary["span_s"], 1.0, places=9)
        self.assertAlmostEqual(summary["bus_load"], bits / 1e6, places=12)
        self.assertGreaterEqual(summary["bus_load"], 1001 * 79 / 1e6)
        self.assertLessEqual(summary["bus_load"], 1001 * 95 / 1e6)
        # Worst case 47 + 32 + floor((34 + 32 - 1) / 4) = 95 bits per frame.
        self.assertAlmostEqual(summary["bus_load_worst_case"], 1001 * 95 / 1e6, places=12)
        bucket = summary["by_id"]["0x182"]
        self.assertEqual((bucket["message"], bucket["frames"], bucket["wire_bits"]), ("EncoderBucket", 1001, bits))
        self.assertAlmostEqual(bucket["mean_period_s"], 0.001, places=12)
        self.assertLess(bucket["jitter_s"], 1e-9)
        self.assertAlmostEqual(bucket["dbc_period_s"], 0.001, places=12)
        self.assertEqual((bucket["counter_gaps"], bucket["crc_failures"], bucket["out_of_range"]), (0, 0, 0))
        self.assertEqual((bucket["e2e"]["initial"], bucket["e2e"]["ok"]), (1, 1000))
        self.assertEqual(table(lines[0] + "\n")[0][6], "Theta4=0.00000 rad")
        text = run(log, "stats").stdout
        self.assertIn(f"bus load at 1000000 bit/s over 1.000000 s: {summary['bus_load'] * 100:.2f} % with the "
                      f"frames' actual stuff bits, {summary['bus_load_worst_case'] * 100:.2f} % with worst-case "
                      "stuffing", text)

    def test_jitter_is_the_standard_deviation_of_the_intervals(self) -> None:
        # Intervals 1, 3, 1, 3 ms: mean 2 ms, deviations ±1 ms, so the jitter is 1 ms.
        times = [0.000, 0.001, 0.004, 0.005, 0.008]
        log = "".join(f"({t:.6f}) vcan0 7FF#\n" for t in times)
        row = stats(log)["by_id"]["0x7FF"]
        self.assertAlmostEqual(row["mean_period_s"], 0.002, places=12)
        self.assertAlmostEqual(row["jitter_s"], 0.001, places=12)


def run_two(a_text: str, b_text: str, *options: str) -> subprocess.CompletedProcess[str]:
    paths = []
    try:
        for text in (a_text, b_text):
            with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as log:
                log.write(text)
            paths.append(log.name)
        return subprocess.run([TRACE, "diff", *paths, *options], capture_output=True, text=True, check=False)
    finally:
        for path in paths:
            os.unlink(path)


def boom_arm(counter: int, theta2_raw: int, time: str) -> str:
    """An EncoderBoomArm frame (0x181, data ID 0x1181, hal/excavator.dbc): counter in bits
    8-11, Theta2 at bit 12 (18 bits, 1e-5 rad), Theta3 at bit 30 (raw 1000: -2.85 rad), CRC
    computed here."""
    value = (counter & 0xF) << 8 | theta2_raw << 12 | 1000 << 30
    return with_crc(0x181, 0x1181, value.to_bytes(6, "little"), time)


class Diff(unittest.TestCase):
    # Two runs: the same streams, interleaved and stamped differently.
    A = "\n".join([COMMAND, boom_arm(1, 25000, "1700000000.001000"), boom_arm(2, 25100, "1700000000.002000")]) + "\n"
    B = "\n".join([boom_arm(1, 25000, "1800000000.000500"), COMMAND.replace("1700000000.000000", "1800000000.000900"),
                   boom_arm(2, 25100, "1800000000.001500")]) + "\n"

    def test_equal_streams_are_equal_whatever_the_interleaving_and_the_times(self) -> None:
        result = run_two(self.A, self.B)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("equal: 3 frames in 2 streams", result.stdout)

    def test_first_difference_is_decoded_signal_by_signal_with_both_times(self) -> None:
        changed = self.B.replace(boom_arm(2, 25100, "1800000000.001500"), boom_arm(2, 25101, "1800000000.001500"))
        result = run_two(self.A, changed)
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        out = result.stdout
        self.assertIn("different: 1 of 2 streams", out)
        self.assertIn("first difference: 0x181 EncoderBoomArm, frame 2 of the stream (2 in A, 2 in B)", out)
        self.assertRegex(out, r"A \S+\.log:3 at 1700000000\.002000 s")
        self.assertRegex(out, r"B \S+\.log:3 at 1800000000\.001500 s")
        rows = {line[2:].split()[0]: line for line in out.splitlines() if line[:2] in ("* ", "  ") and line[2:].strip()}
        self.assertTrue(rows["Theta2"].startswith("* "), out)
        self.assertEqual(rows["Theta2"][2:].split(), ["Theta2", "0.25100", "rad", "0.25101", "rad"])
        self.assertTrue(rows["Theta3"].startswith("  "), "an equal signal is not marked")
        self.assertTrue(rows["crc"].startswith("* "), "the CRC changes with the value")

    def test_a_missing_frame_ends_one_stream_early(self) -> None:
        shorter = "\n".join(self.B.splitlines()[:2]) + "\n"
        result = run_two(self.A, shorter)
        self.assertEqual(result.returncode, 1)
        self.assertIn("0x181: from frame 2 (A has 2, B 1)", result.stdout)
        self.assertIn("(the stream has ended)", result.stdout)

    def test_bad_input_is_exit_2_and_names_the_line(self) -> None:
        result = run_two(self.A, "garbage\n")
        self.assertEqual(result.returncode, 2)
        self.assertRegex(result.stderr, r"\.log:1: column 1: ")
        alone = subprocess.run([TRACE, "diff", "a.log"], capture_output=True, text=True, check=False)
        self.assertEqual(alone.returncode, 2)
        self.assertIn("diff needs two logs", alone.stderr)


class Cut(unittest.TestCase):
    LOG = "".join(f"(1700000000.{k * 1000:06d}) vcan0 7FF#{k:02X}\n" for k in range(10))

    def test_keeps_the_window_after_the_first_frame_inclusive(self) -> None:
        result = run(self.LOG, "cut", "--from", "0.002", "--to", "0.004")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "".join(self.LOG.splitlines(keepends=True)[2:5]))

    def test_writes_out_and_checks_its_options(self) -> None:
        with tempfile.TemporaryDirectory() as work:
            out = os.path.join(work, "cut.log")
            result = run(self.LOG, "cut", "--from", "0.008", "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(out) as f:
                self.assertEqual(f.read(), "".join(self.LOG.splitlines(keepends=True)[8:]))
        for options in (["--from", "2", "--to", "1"], ["--from", "-1"], ["--to", "x"]):
            result = run(self.LOG, "cut", *options)
            self.assertEqual(result.returncode, 2, f"{options}: {result.stderr}")
        self.assertEqual(run(self.LOG, "decode", "--from", "1").returncode, 2, "--from is cut's")


if __name__ == "__main__":
    unittest.main(verbosity=2)
