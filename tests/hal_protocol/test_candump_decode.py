#!/usr/bin/python3
"""Tests of hal/codegen/candump_decode.py, the bus-log viewer of docs/PROTOCOL.md.

The frames are the hand-computed ones of docs/PROTOCOL.md ("Worked example"), which the C++
test codec_worked_example_test.cpp pins too, so viewer and codec agree on the wire format.

Run: /usr/bin/python3 tests/hal_protocol/test_candump_decode.py  (ctest: hal_protocol_candump_decode)
"""
from __future__ import annotations

import os
import random
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
DECODER = Path(os.environ.get("CANDUMP_DECODE", ROOT / "hal" / "codegen" / "candump_decode.py"))
DBC = Path(os.environ.get("EXCAVATOR_DBC", ROOT / "hal" / "excavator.dbc"))

sys.path.insert(0, str(DECODER.parent))
import candump_decode  # noqa: E402

COMMAND = "(1700000000.000000) vcan0 100#58A58661793E1900"
ENCODERS = "(1700000000.001000) vcan0 181#AF8F1A06D084"


def run(log_text: str, *options: str) -> subprocess.CompletedProcess[str]:
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as log:
        log.write(log_text)
    try:
        return subprocess.run([sys.executable, str(DECODER), str(DBC), log.name, *options],
                              capture_output=True, text=True, check=False)
    finally:
        os.unlink(log.name)


def with_crc(can_id: int, data_id: int, data: bytes) -> str:
    frame = bytes([candump_decode.e2e_crc(data_id, data)]) + data[1:]
    return f"(1700000000.010000) vcan0 {can_id:03X}#{frame.hex().upper()}"


class Decoding(unittest.TestCase):
    def test_crc_matches_the_published_and_hand_computed_values(self) -> None:
        self.assertEqual(candump_decode.e2e_crc(0x0123, bytes(8)), 0xCC)   # autosar-e2e
        self.assertEqual(candump_decode.e2e_crc(0x0123, bytes([0, 1] + [0] * 6)), 0x91)
        self.assertEqual(candump_decode.e2e_crc(0x1100, bytes.fromhex("00A58661793E1900")), 0x58)
        self.assertEqual(candump_decode.e2e_crc(0x1181, bytes.fromhex("008F1A06D084")), 0xAF)

    def test_worked_example_frames_decode_to_their_physical_values(self) -> None:
        result = run(f"{COMMAND}\n{ENCODERS}\n")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout.splitlines(), [
            "(1700000000.000000) vcan0 100 CylinderCommand ctr=5 e2e=initial "
            "BoomForceSetpoint=100000 N ArmForceSetpoint=-50000 N BucketForceSetpoint=1600 N",
            "(1700000000.001000) vcan0 181 EncoderBoomArm ctr=15 e2e=initial "
            "Theta2=0.25000 rad Theta3=-1.50000 rad",
        ])

    def test_e2e_verdicts_per_id(self) -> None:
        ok_next = with_crc(0x181, 0x1181, bytes.fromhex("00801A06D084"))         # counter 0
        jump = with_crc(0x181, 0x1181, bytes.fromhex("00831A06D084"))            # counter 3
        corrupted = ENCODERS[:-1] + "5"
        short = "(1700000000.020000) vcan0 181#AF8F1A06D0"
        result = run("\n".join([ENCODERS, ENCODERS, corrupted, ok_next, jump, short]) + "\n")
        verdicts = [line.split(" e2e=")[1].split(" ")[0] for line in result.stdout.splitlines()]
        self.assertEqual(verdicts, ["initial", "repeated", "bad_crc", "ok",
                                    "wrong_sequence(+2", "wrong_length"])

    def test_values_beyond_the_limits_foreign_ids_and_error_frames_are_marked(self) -> None:
        # Theta2 raw 120001 (limit 120000) at bits 12..29, Theta3 raw 150000 at bits 30..47.
        word = (1 << 8) | (120001 << 12) | (150000 << 30)
        beyond = with_crc(0x181, 0x1181, word.to_bytes(6, "little"))
        state = with_crc(0x710, 0x1710, bytes([0, 0x70] + [0] * 6))  # ControllerState 7: unlisted
        lines = [beyond, state, "(1700000000.030000) vcan0 123#DEADBEEF",
                 "(1700000000.040000) vcan0 20000080#0000000000000000"]
        out = run("\n".join(lines) + "\n", "--summary").stdout.splitlines()
        self.assertIn("Theta2=1.20001 rad !out_of_range", out[0])
        self.assertNotIn("Theta3=-1.36000 rad !out_of_range", out[0])
        self.assertIn("ControllerState=unlisted(7) !out_of_range", out[1])
        self.assertEqual(out[2], "(1700000000.030000) vcan0 123 foreign DEADBEEF")
        self.assertEqual(out[3], "(1700000000.040000) vcan0 20000080 error frame 0000000000000000")
        self.assertIn("  181 EncoderBoomArm: frames 1; initial 1; out of range 1", out)

    def test_malformed_line_is_refused_with_its_line_number(self) -> None:
        result = run(f"{COMMAND}\nvcan0 100#58\n")
        self.assertEqual(result.returncode, 2)
        self.assertRegex(result.stderr, r":2: error: not a candump log line")


class WireBits(unittest.TestCase):
    def test_can_crc15_check_value(self) -> None:
        # CRC-15/CAN of ASCII "123456789" is 0x059E (Rocksoft model catalogue).
        bits = [(byte >> (7 - i)) & 1 for byte in b"123456789" for i in range(8)]
        self.assertEqual(candump_decode.can_crc15(bits), 0x059E)

    def test_all_zero_frame_by_hand(self) -> None:
        # ID 0, DLC 0: SOF..DLC and the CRC-15 (0 for all-zero input) are 34 zero bits, so a
        # stuff bit follows every fifth: 6. Total 34 + 6 + 13 (delimiters, ACK, EOF, IFS) = 53.
        self.assertEqual(candump_decode.wire_bits(0x000, b""), 53)

    def test_between_nominal_and_worst_case(self) -> None:
        rng = random.Random(5)
        for _ in range(2000):
            data = bytes(rng.randrange(256) for _ in range(rng.randrange(9)))
            bits = candump_decode.wire_bits(rng.randrange(0x800), data)
            nominal = 47 + 8 * len(data)
            self.assertGreaterEqual(bits, nominal)
            self.assertLessEqual(bits, nominal + (34 + 8 * len(data) - 1) // 4)

    def test_bus_load_of_a_log(self) -> None:
        # 1001 EncoderBucket frames 1 ms apart: 1000 frames per second of at least 79 bits.
        lines = []
        for n in range(1001):
            data = bytes([0, n % 16, 0, 0])
            lines.append(f"({1700000000 + n / 1000:.6f}) vcan0 182#"
                         + (bytes([candump_decode.e2e_crc(0x1182, data)]) + data[1:]).hex())
        out = run("\n".join(lines) + "\n", "--bus-load", "--quiet").stdout
        self.assertIn("bus load over 1.000 s at 1000000 bit/s", out)
        total = float(out.split("total: ")[1].split(" %")[0])
        self.assertGreaterEqual(total, 1001 * 79 / 1e6 * 100)
        self.assertLessEqual(total, 1001 * 95 / 1e6 * 100)


if __name__ == "__main__":
    unittest.main(verbosity=2)
