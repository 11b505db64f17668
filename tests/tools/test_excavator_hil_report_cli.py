#!/usr/bin/python3
"""Tests of excavator-hil-report on damaged run folders: every malformed log is refused with
exit 4 and a message naming the file, the line and the column; a --mode or --scenario the run
did not have is a usage error (exit 2); a well-formed run is reported (exit 0).

The run folders are written here by hand in the format excavator-controller and
excavator-plant write (their column lists are typed in below, not taken from the sources).
The program's path comes from $EXCAVATOR_HIL_REPORT (tests/tools/CMakeLists.txt).
"""

import json
import os
import subprocess
import tempfile
import unittest

REPORT = os.environ.get("EXCAVATOR_HIL_REPORT")
USAGE_ERROR = 2
MALFORMED_LOG = 4

CONTROLLER_COLUMNS = (
    "task_sample,plan_sample,tick,source_tick,time_ns,state,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,"
    "sensor_ft,sensor_fn,u_boom,u_arm,u_bucket,status,tau_ff2,tau_ff3,tau_ff4,tau_cmd2,tau_cmd3,tau_cmd4,"
    "fx_d,fz_d,fx_meas,fz_meas,saturated").split(",")
PLANT_COLUMNS = (
    "step,time_ns,locked,theta2,theta3,theta4,dtheta2,dtheta3,dtheta4,actuator_boom,actuator_arm,"
    "actuator_bucket,x_tip,z_tip,soil_depth,soil_load,ft,fn,fx,fz,tau2,tau3,tau4,f_boom,f_arm,f_bucket,"
    "soil_volume,bucket_mass").split(",")
SAMPLES = 200            # the default stroke: 2.00 s at 0.01 s (config/default.toml)
SUBINTERVALS = 10        # per sample
HOLD_SAMPLES = 10        # hold_before_dig_s 0.10 s


def controller_row(plan_sample):
    row = ["0"] * len(CONTROLLER_COLUMNS)
    task_sample = plan_sample + HOLD_SAMPLES
    tick = task_sample * SUBINTERVALS
    row[0], row[1], row[2], row[3], row[4] = str(task_sample), str(plan_sample), str(tick), str(tick), str(tick * 1000000)
    row[5] = "3"  # dig
    row[7], row[8] = "-1.5", "-1.2"
    return row


def plant_row(step):
    row = ["0"] * len(PLANT_COLUMNS)
    row[0], row[1] = str(step), str(step * 1000000)
    row[4], row[5] = "-1.5", "-1.2"
    return row


class RunFolder(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="excavator-hil-report-test-")
        self.run_dir = self._tmp.name
        self.controller = [controller_row(k) for k in range(SAMPLES)]
        self.plant = [plant_row(s) for s in range((SAMPLES + 2 * HOLD_SAMPLES) * SUBINTERVALS + 1)]
        self.mode, self.scenario = "lockstep", "homogeneous"

    def tearDown(self):
        self._tmp.cleanup()

    def write(self):
        with open(os.path.join(self.run_dir, "controller_samples.csv"), "w", encoding="utf-8") as f:
            f.write(",".join(CONTROLLER_COLUMNS) + "\n" + "".join(",".join(r) + "\n" for r in self.controller))
        with open(os.path.join(self.run_dir, "plant_steps.csv"), "w", encoding="utf-8") as f:
            f.write(",".join(PLANT_COLUMNS) + "\n" + "".join(",".join(r) + "\n" for r in self.plant))
        histogram = {"p50": 10.0, "p99": 20.0, "max": 30.0}
        controller_json = {"mode": self.mode, "scenario": self.scenario, "controller_machine": "x86_64",
                           "heap_allocations_in_loop": 0,
                           "loop": {"ticks": 2200, "subinterval_overruns": 0, "sample_deadline_misses": 0,
                                    "wakeup_latency_us": histogram, "compute_us": histogram}}
        with open(os.path.join(self.run_dir, "controller.json"), "w", encoding="utf-8") as f:
            json.dump(controller_json, f)

    def report(self, *args):
        self.write()
        out = os.path.join(self.run_dir, "report")
        return subprocess.run([REPORT, "--run", self.run_dir, "--out", out, "--quiet", *args],
                              capture_output=True, text=True, timeout=120)

    def assert_exit(self, result, code):
        self.assertEqual(result.returncode, code, f"exit {result.returncode}, expected {code}\n"
                                                  f"stdout: {result.stdout}\nstderr: {result.stderr}")

    def assert_malformed(self, file, line, column, *fragments):
        result = self.report()
        self.assert_exit(result, MALFORMED_LOG)
        self.assertIn(f"{os.path.join(self.run_dir, file)}:{line}: column {column}: ", result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.run_dir, "report", "summary.json")))


class WellFormedRun(RunFolder):
    def test_a_whole_run_is_reported(self):
        result = self.report("--mode", "lockstep", "--scenario", "homogeneous")
        self.assert_exit(result, 0)
        with open(os.path.join(self.run_dir, "report", "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        self.assertEqual(summary["samples"], SAMPLES)
        self.assertEqual(summary["controller_machine"], "x86_64")

    def test_mode_and_scenario_default_to_the_runs(self):
        self.assert_exit(self.report(), 0)

    def test_integers_in_exponent_form_are_whole_numbers(self):
        # CsvWriter prints %.17g: large counts come out as 1.0000000000000000e+16 and read back.
        self.controller[0][4] = "1e15"
        self.assert_exit(self.report(), 0)


class MalformedLogs(RunFolder):
    def test_nan_in_an_integer_column(self):
        self.controller[0][2] = "nan"
        self.assert_malformed("controller_samples.csv", 2, "3 (tick)", "'nan' is not a whole number")

    def test_infinity_in_an_integer_column(self):
        self.plant[5][0] = "inf"
        self.assert_malformed("plant_steps.csv", 7, "1 (step)", "'inf' is not a whole number")

    def test_huge_number_in_an_integer_column(self):
        self.controller[3][4] = "1e300"
        self.assert_malformed("controller_samples.csv", 5, "5 (time_ns)", "'1e300' is not a whole number in")

    def test_fraction_in_an_integer_column(self):
        self.plant[0][2] = "0.5"
        self.assert_malformed("plant_steps.csv", 2, "3 (locked)", "'0.5' is not a whole number in [0, 1]")

    def test_negative_count(self):
        self.controller[1][2] = "-10"
        self.assert_malformed("controller_samples.csv", 3, "3 (tick)", "not a whole number in [0, ")

    def test_number_with_trailing_text(self):
        self.controller[2][6] = "0.1xyz"
        self.assert_malformed("controller_samples.csv", 4, "7 (theta2)", "not a number: '0.1xyz'")

    def test_empty_cell(self):
        self.plant[1][10] = ""
        self.assert_malformed("plant_steps.csv", 3, "11 (actuator_arm)", "not a number: ''")

    def test_missing_column(self):
        self.controller[4] = self.controller[4][:-1]
        result = self.report()
        self.assert_exit(result, MALFORMED_LOG)
        self.assertIn("controller_samples.csv:6: 28 columns, expected 29", result.stderr)


class WrongOptions(RunFolder):
    def test_mode_the_run_did_not_have(self):
        result = self.report("--mode", "realtime")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--mode realtime does not match the run", result.stderr)
        self.assertIn("records mode 'lockstep'", result.stderr)

    def test_scenario_the_run_did_not_have(self):
        result = self.report("--scenario", "bilayered")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--scenario bilayered does not match the run", result.stderr)

    def test_unknown_mode(self):
        result = self.report("--mode", "fast")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--mode must be realtime or lockstep (got 'fast')", result.stderr)


if __name__ == "__main__":
    if not REPORT:
        raise SystemExit("set EXCAVATOR_HIL_REPORT to the excavator-hil-report program")
    unittest.main(verbosity=2)
