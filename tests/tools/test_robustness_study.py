#!/usr/bin/python3
"""tools/robustness-study as a user runs it: the grid's files, their columns, and what the grid
must show (the paper's law unstable under a 10 ms lag and failing 2^-16 rev encoders; the robust
law meeting the paper's table under every condition at once); its usage errors.

The tool is run as a subprocess; its path comes from $ROBUSTNESS_STUDY and excavator-sim's
directory from $EXCAVATOR_BIN (set by tests/tools/CMakeLists.txt)."""

import csv
import os
import subprocess
import tempfile
import unittest

TOOL = os.environ.get("ROBUSTNESS_STUDY")
BIN = os.environ.get("EXCAVATOR_BIN")
COLUMNS = ["law", "scenario", "condition", "value", "e2", "e3", "e4", "meets_table", "saturated_commands"]


class RobustnessStudy(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        if not TOOL or not BIN:
            raise unittest.SkipTest("ROBUSTNESS_STUDY and EXCAVATOR_BIN are not set")
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = os.path.join(cls.tmp.name, "grid")
        cls.result = subprocess.run(["/usr/bin/python3", TOOL, "--out", cls.out, "--bin", BIN, "--jobs", "1"],
                                    capture_output=True, text=True, check=False)
        with open(os.path.join(cls.out, "study.csv"), newline="", encoding="utf-8") as f:
            reader = csv.reader(f)
            cls.header = next(reader)
            cls.rows = [dict(zip(cls.header, r)) for r in reader]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def row(self, law, scenario, condition, value):
        found = [r for r in self.rows if (r["law"], r["scenario"], r["condition"], r["value"]) ==
                 (law, scenario, condition, value)]
        self.assertEqual(len(found), 1, f"{law} {scenario} {condition}={value}")
        return found[0]

    def test_exits_zero_and_writes_the_csv_the_table_and_the_figures(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(self.header, COLUMNS)
        self.assertTrue(os.path.getsize(os.path.join(self.out, "study.md")) > 0)
        for condition in ("lag_ms", "encoder_bits", "mass_pct", "soil_pct", "force_noise_kN", "combined_mass_pct"):
            self.assertTrue(os.path.exists(os.path.join(self.out, f"{condition}.png")), condition)

    def test_every_condition_runs_for_both_laws_in_both_soils(self):
        for condition in ("lag_ms", "encoder_bits", "mass_pct", "soil_pct", "force_noise_kN", "combined_mass_pct"):
            for law in ("paper", "robust"):
                for scenario in ("homogeneous", "bilayered"):
                    n = sum(1 for r in self.rows if (r["law"], r["scenario"], r["condition"]) ==
                            (law, scenario, condition))
                    self.assertGreaterEqual(n, 2, f"{law} {scenario} {condition}")
        values = sorted(float(r["value"]) for r in self.rows if r["condition"] == "lag_ms" and r["law"] == "paper"
                        and r["scenario"] == "homogeneous")
        self.assertEqual((values[0], values[-1]), (0.0, 50.0))
        bits = sorted(int(r["value"]) for r in self.rows if r["condition"] == "encoder_bits" and r["law"] == "paper"
                      and r["scenario"] == "homogeneous")
        self.assertEqual(bits, list(range(12, 21)))

    def test_the_nominal_rows_are_the_default_digs(self):
        # The paper's law at no lag is excavator-sim's default dig: ||e_4||2/N 3.1069e-5 rad
        # (homogeneous, docs/CONTROL.md).
        r = self.row("paper", "homogeneous", "lag_ms", "0")
        self.assertAlmostEqual(float(r["e4"]), 3.1069483869240645e-05, delta=1e-12)
        self.assertEqual(r["meets_table"], "yes")

    def test_the_papers_law_fails_a_ten_millisecond_lag_and_two_to_the_minus_sixteen_rev(self):
        for scenario in ("homogeneous", "bilayered"):
            lag = self.row("paper", scenario, "lag_ms", "10")
            self.assertEqual(lag["meets_table"], "no")
            self.assertGreater(int(lag["saturated_commands"]), 100)
            self.assertEqual(self.row("paper", scenario, "encoder_bits", "16")["meets_table"], "no")

    def test_the_robust_law_meets_the_table_under_every_condition_at_once(self):
        for scenario in ("homogeneous", "bilayered"):
            for value in ("-10", "10"):
                r = self.row("robust", scenario, "combined_mass_pct", value)
                self.assertEqual(r["meets_table"], "yes", r)
                self.assertEqual(r["saturated_commands"], "0")

    def test_meets_table_agrees_with_the_papers_values(self):
        paper = {"homogeneous": (1.0825e-4, 6.2551e-4, 7.5729e-5), "bilayered": (6.8592e-5, 5.9203e-4, 7.2126e-5)}
        for r in self.rows:
            meets = all(float(r[k]) <= p for k, p in zip(("e2", "e3", "e4"), paper[r["scenario"]]))
            self.assertEqual(r["meets_table"], "yes" if meets else "no", r)

    def test_a_missing_simulator_is_a_usage_error(self):
        with tempfile.TemporaryDirectory() as empty:
            result = subprocess.run(["/usr/bin/python3", TOOL, "--out", empty, "--bin", empty],
                                    capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("no excavator-sim there", result.stderr)

    def test_zero_jobs_is_a_usage_error(self):
        result = subprocess.run(["/usr/bin/python3", TOOL, "--jobs", "0", "--bin", BIN],
                                capture_output=True, text=True, check=False)
        self.assertEqual(result.returncode, 2)
        self.assertIn("--jobs must be at least 1", result.stderr)


if __name__ == "__main__":
    unittest.main()
