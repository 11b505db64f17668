#!/usr/bin/python3
"""Tests of excavator-gains as a user runs it: the paper's numbers for 10 %
overshoot and 0.1 s settling, other specifications against the textbook
second-order formulas computed here, and exit code 2 for anything invalid.

The program's path comes from $EXCAVATOR_GAINS (tests/tools/CMakeLists.txt).
"""

import json
import math
import os
import re
import subprocess
import unittest

GAINS = os.environ.get("EXCAVATOR_GAINS")
USAGE_ERROR = 2


def run_gains(*args):
    return subprocess.run([GAINS, *args], capture_output=True, text=True, timeout=60)


def textbook_gains(overshoot_fraction, settling_time_s):
    """zeta from the peak overshoot, wn from the 2 % rule t_s = 4/(zeta wn)."""
    log_os = math.log(overshoot_fraction)
    zeta = -log_os / math.sqrt(math.pi ** 2 + log_os ** 2)
    wn = 4.0 / (zeta * settling_time_s)
    return zeta, wn, wn * wn, 2.0 * zeta * wn


class GainsTestCase(unittest.TestCase):
    def assert_exit(self, result, code):
        self.assertEqual(result.returncode, code,
                         f"exit {result.returncode}, expected {code}\nstdout: {result.stdout}\n"
                         f"stderr: {result.stderr}")

    def printed(self, result):
        """The four numbers of the text output: zeta, wn, Kp, Kv."""
        def number(label):
            m = re.search(label + r"\s*=\s*([-+0-9.eE]+)", result.stdout)
            self.assertIsNotNone(m, f"'{label}' in {result.stdout!r}")
            return float(m.group(1))
        return number(r"zeta"), number(r"wn"), number(r"Kp = wn\^2"), number(r"Kv = 2 zeta wn")


class PaperSpecification(GainsTestCase):
    def test_ten_percent_and_a_tenth_of_a_second_give_the_papers_gains(self):
        result = run_gains("--overshoot", "0.10", "--settling-time", "0.1")
        self.assert_exit(result, 0)
        zeta, wn, kp, kv = self.printed(result)
        self.assertEqual(round(zeta, 4), 0.5912)   # the paper's zeta
        self.assertEqual(round(wn, 2), 67.66)      # the paper's wn, rad/s
        self.assertAlmostEqual(kp, 67.6641 ** 2, delta=0.02)
        self.assertAlmostEqual(kv, 80.0, places=3)  # 2 zeta wn = 8 / t_s exactly

    def test_defaults_are_the_papers_specification(self):
        self.assertEqual(run_gains().stdout, run_gains("--overshoot", "0.10", "--settling-time", "0.1").stdout)

    def test_equals_form_of_options(self):
        self.assertEqual(run_gains("--overshoot=0.1", "--settling-time=0.1").stdout,
                         run_gains("--overshoot", "0.1", "--settling-time", "0.1").stdout)

    def test_json_carries_full_precision(self):
        result = run_gains("--overshoot", "0.10", "--settling-time", "0.1", "--json")
        self.assert_exit(result, 0)
        d = json.loads(result.stdout)
        zeta, wn, kp, kv = textbook_gains(0.10, 0.1)
        self.assertEqual(d["overshoot_fraction"], 0.10)
        self.assertEqual(d["settling_time_s"], 0.1)
        self.assertAlmostEqual(d["damping_ratio"], zeta, places=14)
        self.assertAlmostEqual(d["natural_frequency_rad_s"] / wn, 1.0, places=14)
        self.assertAlmostEqual(d["kp_1_s2"] / kp, 1.0, places=14)
        self.assertAlmostEqual(d["kv_1_s"] / kv, 1.0, places=14)


class OtherSpecifications(GainsTestCase):
    def test_gains_follow_the_textbook_formulas(self):
        for overshoot, settling in ((0.05, 0.2), (0.20, 0.05), (0.01, 1.0), (0.5, 3.0)):
            with self.subTest(overshoot=overshoot, settling=settling):
                result = run_gains("--overshoot", str(overshoot), "--settling-time", str(settling), "--json")
                self.assert_exit(result, 0)
                d = json.loads(result.stdout)
                zeta, wn, kp, kv = textbook_gains(overshoot, settling)
                self.assertAlmostEqual(d["damping_ratio"], zeta, places=12)
                self.assertAlmostEqual(d["natural_frequency_rad_s"] / wn, 1.0, places=12)
                self.assertAlmostEqual(d["kp_1_s2"] / kp, 1.0, places=12)
                self.assertAlmostEqual(d["kv_1_s"] / kv, 1.0, places=12)

    def test_less_overshoot_means_more_damping(self):
        zetas = [json.loads(run_gains("--overshoot", str(o), "--json").stdout)["damping_ratio"]
                 for o in (0.3, 0.1, 0.02)]
        self.assertLess(zetas[0], zetas[1])
        self.assertLess(zetas[1], zetas[2])


class InvalidInput(GainsTestCase):
    def assert_rejected(self, *args, mentions=()):
        result = run_gains(*args)
        self.assert_exit(result, USAGE_ERROR)
        self.assertEqual(result.stdout, "", "no gains are printed for an invalid specification")
        for text in mentions:
            self.assertIn(text, result.stderr)
        return result

    def test_overshoot_must_be_a_fraction_strictly_inside_zero_and_one(self):
        for value in ("0", "1", "-0.1", "1.5"):
            with self.subTest(overshoot=value):
                self.assert_rejected("--overshoot", value, mentions=("overshoot",))

    def test_overshoot_given_in_percent_is_refused_with_a_hint(self):
        # "10" meant as 10 %: refused (it would be a 1000 % overshoot), and the message says
        # how to write it.
        self.assert_rejected("--overshoot", "10", mentions=("0.10 for 10 %",))

    def test_settling_time_must_be_positive(self):
        for value in ("0", "-0.1"):
            with self.subTest(settling=value):
                self.assert_rejected("--settling-time", value, mentions=("settling",))

    def test_vanishing_settling_time_is_refused_instead_of_printing_inf(self):
        # 1e-300 s once gave wn = 6.8e301 and Kp = inf with exit 0; controller.settling_time_s
        # accepts [0.001, 1000] s and so does the program.
        for value in ("1e-300", "0.0009", "1000.5", "1e300"):
            with self.subTest(settling=value):
                result = self.assert_rejected("--settling-time", value, "--json", mentions=("--settling-time",))
                self.assertNotIn("inf", result.stdout)

    def test_settling_time_range_ends_give_finite_gains(self):
        for value in ("0.001", "1000"):
            with self.subTest(settling=value):
                result = run_gains("--settling-time", value, "--json")
                self.assert_exit(result, 0)
                d = json.loads(result.stdout)
                self.assertTrue(all(math.isfinite(d[k]) for k in ("kp_1_s2", "kv_1_s")))
                _, wn, _, _ = textbook_gains(0.10, float(value))
                self.assertAlmostEqual(d["natural_frequency_rad_s"], wn, delta=1e-9 * wn)

    def test_non_numbers_are_refused_naming_the_option(self):
        for option, value in (("--overshoot", "abc"), ("--overshoot", "nan"), ("--settling-time", "inf"),
                              ("--settling-time", "0.1s"), ("--overshoot", "")):
            with self.subTest(option=option, value=value):
                self.assert_rejected(option, value, mentions=(option,))

    def test_missing_value_unknown_option_and_stray_argument_exit_2(self):
        self.assert_rejected("--overshoot", mentions=("--overshoot",))
        self.assert_rejected("--damping", "0.5", mentions=("--damping",))
        self.assert_rejected("0.1", mentions=("0.1",))

    def test_help_exits_zero_and_lists_the_options(self):
        result = run_gains("--help")
        self.assert_exit(result, 0)
        for option in ("--overshoot", "--settling-time", "--json", "exit codes"):
            self.assertIn(option, result.stdout)


if __name__ == "__main__":
    if not GAINS:
        raise SystemExit("set EXCAVATOR_GAINS to the excavator-gains program")
    unittest.main(verbosity=2)
