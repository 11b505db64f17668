#!/usr/bin/python3
"""Tests of hal/codegen/dbc_codegen.py as a program: what it refuses, and its other modes.

Every refusal must be exit code 2 with a compiler-style "FILE:LINE: error: ..." message that
points at the offending line, so that a DBC edit the C++ codec cannot honour fails the build
where it was made instead of generating something subtly different. Each case takes the
project's DBC and changes one statement.

Run: /usr/bin/python3 tests/hal_protocol/test_dbc_codegen.py  (ctest: hal_protocol_codegen)
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
CODEGEN = Path(os.environ.get("DBC_CODEGEN", ROOT / "hal" / "codegen" / "dbc_codegen.py"))
DBC = Path(os.environ.get("EXCAVATOR_DBC", ROOT / "hal" / "excavator.dbc"))
DOC = Path(os.environ.get("PROTOCOL_DOC", ROOT / "docs" / "PROTOCOL.md"))
PYTHON = sys.executable


def run(*args: object) -> subprocess.CompletedProcess[str]:
    # The timeout turns a hang (a number the generator once expanded digit by digit) into a
    # failure instead of a stuck suite.
    return subprocess.run([PYTHON, str(CODEGEN), *map(str, args)], capture_output=True,
                          text=True, check=False, timeout=60)


class Refusals(unittest.TestCase):
    """One unsupported or inconsistent DBC feature per case."""

    def setUp(self) -> None:
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.good = DBC.read_text(encoding="utf-8")

    def mutated(self, old: str, new: str) -> tuple[Path, int]:
        """The project DBC with the one line containing `old` replaced by `new`; returns the
        file and the line number where `new` starts."""
        self.assertEqual(self.good.count(old), 1, f"test setup: {old!r} must occur exactly once")
        text = self.good.replace(old, new)
        line = text[:text.index(new)].count("\n") + 1
        path = Path(self.tmp.name) / "bad.dbc"
        path.write_text(text, encoding="utf-8")
        return path, line

    def appended(self, statement: str) -> tuple[Path, int]:
        """The project DBC with `statement` (one or more lines) added at the end; returns the
        file and the line number of the statement's first line."""
        head = self.good.rstrip("\n") + "\n"
        path = Path(self.tmp.name) / "bad.dbc"
        path.write_text(head + statement + "\n", encoding="utf-8")
        return path, head.count("\n") + 1

    def line_of(self, path: Path, text: str) -> int:
        lines = path.read_text(encoding="utf-8").splitlines()
        matching = [n for n, line in enumerate(lines, start=1) if line.startswith(text)]
        self.assertEqual(len(matching), 1, f"test setup: {text!r}")
        return matching[0]

    def spare_message(self, header: str) -> str:
        """A message that is valid apart from `header` (its BO_ line)."""
        return (f"{header}\n"
                ' SG_ E2eCrc : 0|8@1+ (1,0) [0|255] "" CONTROLLER\n'
                ' SG_ E2eCounter : 8|4@1+ (1,0) [0|15] "" CONTROLLER')

    def mutated_all(self, *replacements: tuple[str, str]) -> Path:
        """The project DBC with several statements replaced (each `old` occurring once)."""
        text = self.good
        for old, new in replacements:
            self.assertEqual(text.count(old), 1, f"test setup: {old!r} must occur exactly once")
            text = text.replace(old, new)
        path = Path(self.tmp.name) / "bad.dbc"
        path.write_text(text, encoding="utf-8")
        return path

    def assert_refused(self, where: tuple[Path, int], fragment: str, header: bool = True) -> None:
        path, line = where
        args = [path] + ([f"--header={Path(self.tmp.name) / 'out.hpp'}"] if header else [])
        result = run(*args)
        self.assertEqual(result.returncode, 2, f"expected exit 2, got {result.returncode}; "
                                               f"stderr: {result.stderr}")
        match = re.match(rf"^{re.escape(str(path))}:(\d+): error: (.*)$", result.stderr.strip())
        self.assertIsNotNone(match, f"not a 'file:line: error:' message: {result.stderr!r}")
        self.assertEqual(int(match.group(1)), line, result.stderr)
        self.assertIn(fragment, match.group(2))
        self.assertFalse((Path(self.tmp.name) / "out.hpp").exists(), "no header on a refusal")

    # -- frame format
    def test_extended_identifier(self) -> None:
        self.assert_refused(self.mutated("BO_ 256 CylinderCommand: 8 CONTROLLER",
                                         "BO_ 2147483904 CylinderCommand: 8 CONTROLLER"),
                            "extended (29-bit) IDs are not supported")

    def test_identifier_beyond_11_bits(self) -> None:
        self.assert_refused(self.appended(self.spare_message("BO_ 2048 Spare: 2 PLANT")),
                            "does not fit 11 bits")

    def test_can_fd_length(self) -> None:
        self.assert_refused(self.mutated("BO_ 256 CylinderCommand: 8 CONTROLLER",
                                         "BO_ 256 CylinderCommand: 12 CONTROLLER"),
                            "DLC 12 outside 2..8")

    def test_duplicate_identifier(self) -> None:
        self.assert_refused(self.appended(self.spare_message("BO_ 385 Spare: 2 PLANT")),
                            "already used by EncoderBoomArm")

    def test_message_named_like_a_support_type(self) -> None:
        self.assert_refused(self.appended(self.spare_message("BO_ 1 PackedFrame: 2 PLANT")),
                            "would clash with a name of hal/protocol")

    def test_sender_not_a_node(self) -> None:
        self.assert_refused(self.mutated("BO_ 386 EncoderBucket: 4 PLANT",
                                         "BO_ 386 EncoderBucket: 4 GATEWAY"),
                            "sender GATEWAY is not listed in BU_")

    # -- signals
    def test_multiplexed_signal(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ Theta4 : 12|19@1+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER',
            ' SG_ Theta4 m0 : 12|19@1+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER'),
            "multiplexed signals are not supported")

    def test_float_signal(self) -> None:
        self.assert_refused(self.appended("SIG_VALTYPE_ 386 Theta4 : 1;"),
                            "SIG_VALTYPE_ is not supported")

    def test_extended_multiplexing(self) -> None:
        self.assert_refused(self.appended("SG_MUL_VAL_ 386 Theta4 Theta4 0-0;"),
                            "SG_MUL_VAL_ is not supported")

    def test_environment_variable(self) -> None:
        self.assert_refused(self.appended('EV_ Pressure: 0 [0|400] "bar" 0 1 DUMMY_NODE_VECTOR0 '
                                          "Vector__XXX;"),
                            "EV_ is not supported")

    def test_limit_off_the_resolution_grid(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ BoomForceSetpoint : 12|17@1- (16,0) [-1000000|1000000] "N" PLANT',
            ' SG_ BoomForceSetpoint : 12|17@1- (16,0) [-1000000|1000001] "N" PLANT'),
            "is not offset + k * scale")

    def test_limits_wider_than_the_field(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (10,0) [-700000|700000] "N" CONTROLLER'),
            "a 17-bit signed field holds")

    def test_minimum_above_maximum(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (10,0) [600000|-600000] "N" CONTROLLER'),
            "min > max")

    def test_non_positive_scale(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (-10,0) [-600000|600000] "N" CONTROLLER'),
            "scale must be positive")

    def test_overlapping_signals(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 28|17@1- (10,0) [-600000|600000] "N" CONTROLLER'),
            "bit 28 overlaps ForceTangential")

    def test_signal_beyond_the_dlc(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ Theta4 : 12|19@1+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER',
            ' SG_ Theta4 : 14|19@1+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER'),
            "bit 32 lies beyond DLC 4")

    def test_motorola_signal_off_the_frame(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ Theta4 : 12|19@1+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER',
            ' SG_ Theta4 : 63|19@0+ (1E-005,-3.75) [-3|0.7] "rad" CONTROLLER'),
            "runs off the 8-byte frame")

    def test_unit_without_identifier_form(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N·m" CONTROLLER'),
            "has no identifier form")

    def test_receiver_not_a_node(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" LOGGER'),
            "receiver LOGGER is not listed in BU_")

    # -- E2E header and attributes
    def test_frame_without_alive_counter(self) -> None:
        path, _ = self.mutated(
            ' SG_ E2eCounter : 8|4@1+ (1,0) [0|15] "" PLANT\n SG_ BoomForceSetpoint',
            ' SG_ BoomForceSetpoint')
        self.assert_refused((path, self.line_of(path, "BO_ 256 CylinderCommand")),
                            "CylinderCommand: every frame needs the E2E signal E2eCounter")

    def test_misplaced_crc(self) -> None:
        path, _ = self.mutated(
            'BO_ 387 BucketForce: 6 PLANT\n SG_ E2eCrc : 0|8@1+ (1,0) [0|255] "" CONTROLLER',
            'BO_ 387 BucketForce: 6 PLANT\n SG_ E2eCrc : 0|8@1- (1,0) [-128|127] "" CONTROLLER')
        self.assert_refused((path, self.line_of(path, " SG_ E2eCrc : 0|8@1-")),
                            "BucketForce.E2eCrc: must be exactly 0|8@1+ (1,0)")

    def test_missing_cycle_time(self) -> None:
        path, _ = self.mutated('BA_ "GenMsgCycleTime" BO_ 387 1;\n', "")
        self.assert_refused((path, self.line_of(path, "BO_ 387 BucketForce")),
                            "BucketForce: needs a positive integer GenMsgCycleTime")

    def test_zero_cycle_time(self) -> None:
        self.assert_refused(self.mutated('BA_ "GenMsgCycleTime" BO_ 387 1;',
                                         'BA_ "GenMsgCycleTime" BO_ 387 0;'),
                            "BucketForce: needs a positive integer GenMsgCycleTime")

    def test_data_id_without_the_protocol_version(self) -> None:
        self.assert_refused(self.mutated('BA_ "E2EDataID" BO_ 387 4483;',
                                         'BA_ "E2EDataID" BO_ 387 387;'),
                            "E2EDataID must be ProtocolMajorVersion << 12 | ID")

    # -- value tables
    def test_value_table_on_a_scaled_signal(self) -> None:
        self.assert_refused(self.appended('VAL_ 387 ForceNormal 0 "zero" ;'),
                            "a VAL_ table needs scale 1 and offset 0")

    def test_shared_value_tables_that_differ(self) -> None:
        self.assert_refused(self.mutated(
            'VAL_ 1809 FaultCode 0 "none" 1 "sensor_timeout"',
            'VAL_ 1809 FaultCode 0 "none" 1 "sensor_lost"'),
            "their VAL_ tables and fields must be identical")

    def test_value_outside_the_limits(self) -> None:
        self.assert_refused(self.mutated('2 "locked" ;', '2 "locked" 3 "exploded" ;'),
                            "VAL_ value 3 outside [min|max]")

    # -- malformed input: each of these once ended in a Python traceback (exit 1), a hang, or a
    # header that did not compile; now each is refused with its line.
    def test_cycle_time_defined_as_a_string(self) -> None:
        path = self.mutated_all(('BA_DEF_ BO_  "GenMsgCycleTime" INT 0 65535;', 'BA_DEF_ BO_  "GenMsgCycleTime" STRING ;'),
                                ('BA_DEF_DEF_  "GenMsgCycleTime" 0;', 'BA_DEF_DEF_  "GenMsgCycleTime" "0";'),
                                ('BA_ "GenMsgCycleTime" BO_ 256 10;', 'BA_ "GenMsgCycleTime" BO_ 256 "ten";'))
        self.assert_refused((path, self.line_of(path, 'BA_DEF_ BO_  "GenMsgCycleTime"')),
                            "attribute GenMsgCycleTime must be defined as INT or HEX, not STRING")

    def test_string_where_an_attribute_needs_a_number(self) -> None:
        self.assert_refused(self.mutated('BA_ "GenMsgCycleTime" BO_ 256 10;', 'BA_ "GenMsgCycleTime" BO_ 256 "ten";'),
                            "expected a number, got 'ten'")

    def test_data_id_defined_as_words(self) -> None:
        path = self.mutated_all(('BA_DEF_ BO_  "E2EDataID" INT 0 65535;', 'BA_DEF_ BO_  "E2EDataID" ENUM "low","high";'),
                                ('BA_DEF_DEF_  "E2EDataID" 0;', 'BA_DEF_DEF_  "E2EDataID" "low";'))
        self.assert_refused((path, self.line_of(path, 'BA_DEF_ BO_  "E2EDataID"')),
                            "attribute E2EDataID must be defined as INT or HEX, not ENUM")

    def test_protocol_version_that_is_a_word(self) -> None:
        path = self.mutated_all(('BA_DEF_  "ProtocolMajorVersion" INT 1 15;', 'BA_DEF_  "ProtocolMajorVersion" STRING ;'),
                                ('BA_DEF_DEF_  "ProtocolMajorVersion" 1;', 'BA_DEF_DEF_  "ProtocolMajorVersion" "one";'),
                                ('BA_ "ProtocolMajorVersion" 1;', 'BA_ "ProtocolMajorVersion" "one";'))
        self.assert_refused((path, self.line_of(path, 'BA_DEF_  "ProtocolMajorVersion"')),
                            "attribute ProtocolMajorVersion must be defined as INT or HEX, not STRING")

    def test_bytes_that_are_not_utf8(self) -> None:
        path, line = self.mutated("Classical CAN, 11-bit identifiers", "Classical CAN, 11-bit identifiers")
        path.write_bytes(path.read_bytes().replace(b"Classical CAN", b"Classical \xffCAN"))
        self.assert_refused((path, line), "not UTF-8 (byte 0xff)")

    def test_scale_with_a_huge_exponent(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (1e99999999,0) [-600000|600000] "N" CONTROLLER'),
            "number '1e99999999' is out of range")

    def test_dlc_with_a_huge_exponent(self) -> None:
        self.assert_refused(self.mutated("BO_ 256 CylinderCommand: 8 CONTROLLER",
                                         "BO_ 256 CylinderCommand: 1e99999999 CONTROLLER"),
                            "number '1e99999999' is out of range")

    def test_identifier_with_a_huge_exponent(self) -> None:
        self.assert_refused(self.mutated("BO_ 256 CylinderCommand: 8 CONTROLLER",
                                         "BO_ 1e99999999 CylinderCommand: 8 CONTROLLER"),
                            "number '1e99999999' is out of range")

    def test_value_table_on_a_signal_named_like_a_keyword(self) -> None:
        path = self.mutated_all((' SG_ CycleOverruns : 56|8@1+ (1,0) [0|255] "" PLANT',
                                 ' SG_ union : 56|8@1+ (1,0) [0|255] "" PLANT'),
                                ("CM_ SG_ 1808 CycleOverruns", "CM_ SG_ 1808 union"))
        path.write_text(path.read_text(encoding="utf-8") + 'VAL_ 1808 union 0 "none" ;\n', encoding="utf-8")
        self.assert_refused((path, self.line_of(path, "VAL_ 1808 union")), "union is a C++ keyword")

    def test_value_table_on_a_signal_named_like_a_standard_type(self) -> None:
        path = self.mutated_all((' SG_ CycleOverruns : 56|8@1+ (1,0) [0|255] "" PLANT',
                                 ' SG_ size_t : 56|8@1+ (1,0) [0|255] "" PLANT'),
                                ("CM_ SG_ 1808 CycleOverruns", "CM_ SG_ 1808 size_t"))
        path.write_text(path.read_text(encoding="utf-8") + 'VAL_ 1808 size_t 0 "none" ;\n', encoding="utf-8")
        self.assert_refused((path, self.line_of(path, "VAL_ 1808 size_t")),
                            "size_t is a name of the C++ standard library")

    def test_two_signals_that_become_one_member(self) -> None:
        path = self.mutated_all((" SG_ ArmForceSetpoint : 29", " SG_ Boom_ForceSetpoint : 29"),
                                ("CM_ SG_ 256 ArmForceSetpoint", "CM_ SG_ 256 Boom_ForceSetpoint"))
        self.assert_refused((path, self.line_of(path, " SG_ Boom_ForceSetpoint")),
                            "becomes the C++ member boom_force_setpoint_N, like CylinderCommand.BoomForceSetpoint")

    def test_comment_ending_in_a_backslash(self) -> None:
        # A generated "/// ...\" line would continue the comment onto the next line.
        self.assert_refused(self.mutated('CM_ BO_ 386 "Bucket joint encoder', 'CM_ BO_ 386 "Bucket joint\\\\ encoder'),
                            "EncoderBucket: the CM_ comment has a word ending in a backslash")

    def test_zero_baudrate_outside_its_definition(self) -> None:
        path, line = self.mutated('BA_ "Baudrate" 1000000;', 'BA_ "Baudrate" 0;')
        self.assert_refused((path, line), "Baudrate = 0 outside its BA_DEF_ range 10000..1000000")

    def test_zero_baudrate_without_a_range(self) -> None:
        path = self.mutated_all(('BA_DEF_  "Baudrate" INT 10000 1000000;', 'BA_DEF_  "Baudrate" INT 0 0;'),
                                ('BA_ "Baudrate" 1000000;', 'BA_ "Baudrate" 0;'))
        self.assert_refused((path, self.line_of(path, 'BA_DEF_  "Baudrate"')),
                            "Baudrate must be a positive number of bit/s, got 0")

    # -- syntax
    def test_unknown_keyword(self) -> None:
        self.assert_refused(self.appended('BO_TX_ 256 : CONTROLLER;'), "unknown keyword 'BO_TX_'")

    def test_bit_timing(self) -> None:
        self.assert_refused(self.mutated("BS_:", "BS_: 500 : 12,34"), "BS_ bit timing is obsolete")

    def test_unreadable_signal(self) -> None:
        self.assert_refused(self.mutated(
            ' SG_ ForceNormal : 29|17@1- (10,0) [-600000|600000] "N" CONTROLLER',
            ' SG_ ForceNormal : 29|17@1- (10,0) "N" CONTROLLER'),
            "expected 'SG_ <name> :")


class OtherModes(unittest.TestCase):
    def setUp(self) -> None:
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def test_header_is_deterministic_and_names_its_source(self) -> None:
        first = Path(self.tmp.name) / "a.hpp"
        second = Path(self.tmp.name) / "b.hpp"
        self.assertEqual(run(DBC, "--header", first).returncode, 0)
        self.assertEqual(run(DBC, "--header", second).returncode, 0)
        text = first.read_text(encoding="utf-8")
        self.assertEqual(text, second.read_text(encoding="utf-8"))
        self.assertIn("GENERATED by hal/codegen/dbc_codegen.py from excavator.dbc", text)
        self.assertIn("PackedFrame pack(const CylinderCommand& msg", text)
        self.assertIn("Unpacked<CylinderCommand> unpack_payload(", text)

    def test_bus_load_budget(self) -> None:
        within = run(DBC, "--max-load-percent", 40)
        self.assertEqual(within.returncode, 0, within.stderr)
        self.assertRegex(within.stdout, r"real-time mode: nominal \d+\.\d\d %, worst case \d+\.\d\d %")
        beyond = run(DBC, "--max-load-percent", 10)
        self.assertEqual(beyond.returncode, 1)
        self.assertIn("exceeds 10.0 %", beyond.stderr)

    def test_stale_doc_is_detected_and_update_fixes_it(self) -> None:
        doc = Path(self.tmp.name) / "PROTOCOL.md"
        text = DOC.read_text(encoding="utf-8")
        doc.write_text(text.replace("| 0x100 | CylinderCommand | 8 |", "| 0x100 | CylinderCommand | 7 |"),
                       encoding="utf-8")
        stale = run(DBC, "--check-doc", doc)
        self.assertEqual(stale.returncode, 1)
        self.assertIn("section 'frame-table' is out of date", stale.stderr)
        self.assertEqual(run(DBC, "--update-doc", doc).returncode, 0)
        self.assertEqual(doc.read_text(encoding="utf-8"), text)
        self.assertEqual(run(DBC, "--check-doc", doc).returncode, 0)

    def test_doc_must_give_a_reaction_to_every_fault_code(self) -> None:
        doc = Path(self.tmp.name) / "PROTOCOL.md"
        text = DOC.read_text(encoding="utf-8")
        self.assertEqual(len(re.findall(r"^\| 6 \| `bus_off` \|.*$", text, re.M)), 1)
        doc.write_text(re.sub(r"^\| 6 \| `bus_off` \|.*\n", "", text, flags=re.M), encoding="utf-8")
        result = run(DBC, "--check-doc", doc)
        self.assertEqual(result.returncode, 1)
        self.assertIn("fault code `bus_off` has no row", result.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
