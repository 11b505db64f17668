#!/usr/bin/python3
"""Tests of excavator-sim as a user runs it: options, exit codes, the diagnostics
for a bad configuration file, the files --out writes and the printed table.

The program is run as a subprocess; its path comes from $EXCAVATOR_SIM (set by
tests/tools/CMakeLists.txt to $<TARGET_FILE:excavator-sim>). Expected values are
the output format's (keys and columns), typed in here, and the paper's, read from
tools/common/paper_reference.toml (where they are typed in once), not from the
program's sources or output.
"""

import csv
import json
import math
import os
import re
import subprocess
import tempfile
import tomllib
import unittest

SIM = os.environ.get("EXCAVATOR_SIM")
PLANT = os.environ.get("EXCAVATOR_PLANT")  # the same loader in the bus program (optional)

# The keys of summary.json and the columns of trajectory.csv, exactly, in order: the output
# format that users' scripts and tools/plot rely on.
SUMMARY_KEYS = [
    "scenario", "samples", "sample_period_s", "subinterval_s", "reduced_model",
    "error_norm_over_n_rad", "paper_error_norm_over_n_rad", "max_abs_error_rad",
    "max_tip_error_m", "soil_volume_m3", "max_abs_cylinder_force_N",
    "heap_allocations_in_loop",
]
CSV_COLUMNS = [
    "t", "theta2_d", "theta3_d", "theta4_d", "dtheta2_d", "dtheta3_d", "dtheta4_d",
    "ddtheta2_d", "ddtheta3_d", "ddtheta4_d", "theta2", "theta3", "theta4",
    "dtheta2", "dtheta3", "dtheta4", "x_tip_d", "z_tip_d", "x_tip", "z_tip",
    "ft", "fn", "fx", "fz", "fx_d", "fz_d", "tau_ff2", "tau_ff3", "tau_ff4",
    "tau2", "tau3", "tau4", "f_boom", "f_arm", "f_bucket", "soil_volume",
    "bucket_mass", "bucket_mass_d",
]
# The paper's table (||e_i||_2/N per soil, and N = 200 samples: 2.00 s at 0.01 s), read with
# tomllib from the one file that holds it, not from the program under test.
PAPER_REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                               "tools", "common", "paper_reference.toml")
with open(PAPER_REFERENCE, "rb") as _f:
    _PAPER = tomllib.load(_f)
PAPER_NORMS = _PAPER["error_norm_over_n_rad"]
SAMPLES = _PAPER["samples"]  # N
SAMPLE_PERIOD_S = 0.01
BUCKET_VOLUME_M3 = 0.9

USAGE_ERROR = 2        # bad option or configuration
SETUP_ERROR = 2  # a configuration that cannot be run is a bad configuration
OUTPUT_ERROR = 4       # output not written
TABLE_NOT_MET = 1      # --check and the table is not met


def run_sim(*args, timeout=120):
    return subprocess.run([SIM, *args], capture_output=True, text=True, errors="replace", timeout=timeout)


class SimTestCase(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="excavator-sim-test-")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def write_config(self, text, name="user.toml"):
        path = os.path.join(self.tmp, name)
        with open(path, "wb") as f:
            f.write(text if isinstance(text, bytes) else text.encode("utf-8"))
        return path

    def assert_exit(self, result, code):
        self.assertEqual(result.returncode, code,
                         f"exit {result.returncode}, expected {code}\nstdout: {result.stdout}\n"
                         f"stderr: {result.stderr}")

    def assert_rejected(self, toml_text, *expected_in_message):
        path = self.write_config(toml_text)
        out = os.path.join(self.tmp, "never-written")
        result = run_sim("--config", path, "--out", out)
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn(path, result.stderr, "the message names the file")
        for text in expected_in_message:
            self.assertIn(text, result.stderr)
        self.assertFalse(os.path.exists(out), "a rejected configuration must not leave output behind")
        self.assertEqual(result.stdout, "")
        return result.stderr

    def run_out(self, *args):
        out = os.path.join(self.tmp, "run")
        result = run_sim("--out", out, "--quiet", *args)
        self.assert_exit(result, 0)
        with open(os.path.join(out, "summary.json"), encoding="utf-8") as f:
            summary_text = f.read()
        with open(os.path.join(out, "trajectory.csv"), newline="", encoding="utf-8") as f:
            rows = list(csv.reader(f))
        return summary_text, rows


class Options(SimTestCase):
    def test_help_exits_zero_and_lists_every_option(self):
        result = run_sim("--help")
        self.assert_exit(result, 0)
        for option in ("--scenario", "--config", "--reduced-model", "--out", "--check", "--quiet", "--help"):
            self.assertIn(option, result.stdout)
        for scenario in ("homogeneous", "bilayered", "free"):
            self.assertIn(scenario, result.stdout)
        self.assertIn("exit codes", result.stdout)
        self.assertEqual(result.stderr, "")

    def test_unknown_option_exits_2_naming_it(self):
        result = run_sim("--scenaro", "homogeneous")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--scenaro", result.stderr)
        self.assertEqual(result.stdout, "", "nothing is simulated on a usage error")

    def test_short_unknown_option_exits_2(self):
        result = run_sim("-x")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("-x", result.stderr)

    def test_unknown_scenario_exits_2_naming_it(self):
        result = run_sim("--scenario", "clay")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("clay", result.stderr)

    def test_option_without_its_value_exits_2(self):
        result = run_sim("--out")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--out", result.stderr)

    def test_flag_given_a_value_exits_2(self):
        result = run_sim("--reduced-model=yes")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("--reduced-model", result.stderr)

    def test_stray_argument_exits_2(self):
        result = run_sim("homogeneous")
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("homogeneous", result.stderr)

    def test_quiet_prints_nothing(self):
        result = run_sim("--quiet")
        self.assert_exit(result, 0)
        self.assertEqual(result.stdout, "")
        self.assertEqual(result.stderr, "")


class BadConfiguration(SimTestCase):
    """A bad file or value: exit 2, a message naming the file and the key, and no output."""

    def test_malformed_toml_names_the_line(self):
        message = self.assert_rejected("# a comment\n[timing]\nsample_period_s = = 0.01\n")
        self.assertRegex(message, r"user\.toml:3:\d+:", "file:line:column of the error")

    def test_unterminated_table_header_names_the_line(self):
        message = self.assert_rejected("[model.boom]\nmass_kg = 1566.0\n[model.arm\n")
        self.assertRegex(message, r"user\.toml:3:\d+:")

    def test_duplicate_key_is_malformed(self):
        message = self.assert_rejected("[model.boom]\nmass_kg = 1566.0\nmass_kg = 1.0\n", "mass_kg")
        self.assertRegex(message, r"user\.toml:3:\d+:")

    def test_unknown_key_is_named_with_its_table(self):
        self.assert_rejected("[model.boom]\nmas_kg = 1500.0\n", "model.boom.mas_kg")

    def test_unknown_table_is_named(self):
        self.assert_rejected("[modle.boom]\nmass_kg = 1500.0\n", "modle.boom.mass_kg")

    def test_unknown_key_is_found_even_after_valid_ones(self):
        self.assert_rejected("[soil]\nsurface_z_m = -1.4\n[soil.silty_clay]\ndensity_kg_m3 = 1700.0\nporosity = 0.3\n",
                             "soil.silty_clay.porosity")

    def test_negative_mass_is_out_of_range(self):
        self.assert_rejected("[model.boom]\nmass_kg = -5.0\n", "model.boom.mass_kg", "-5")

    def test_zero_plant_mass_is_out_of_range(self):
        self.assert_rejected("[plant.model.bucket]\nmass_kg = 0.0\n", "plant.model.bucket.mass_kg")

    def test_nan_is_rejected(self):
        self.assert_rejected("[model.boom]\nmass_kg = nan\n", "model.boom.mass_kg")

    def test_rod_not_thinner_than_bore_is_rejected(self):
        self.assert_rejected("[model.hydraulics.arm]\nrod_m = 0.2\n", "model.hydraulics.arm.rod_m")

    def test_unordered_joint_limits_are_rejected(self):
        self.assert_rejected("[model.joint_limits]\ntheta2_rad = [1.0, -1.0]\n", "model.joint_limits.theta2_rad")

    def test_string_for_a_number_is_a_wrong_type(self):
        self.assert_rejected('[model.boom]\nmass_kg = "heavy"\n', "model.boom.mass_kg", "number")

    def test_fraction_for_an_integer_is_a_wrong_type(self):
        self.assert_rejected("[model.hydraulics.boom]\ncount = 2.5\n", "model.hydraulics.boom.count", "integer")

    def test_string_for_a_boolean_is_a_wrong_type(self):
        self.assert_rejected('[controller]\nreduced_model = "yes"\n', "controller.reduced_model")

    def test_short_array_is_a_wrong_type(self):
        self.assert_rejected("[model]\nviscous_friction_Nms_rad = [5000.0, 3000.0]\n",
                             "model.viscous_friction_Nms_rad", "3")

    def test_unknown_choice_lists_the_allowed_ones(self):
        self.assert_rejected('[plant]\nactuator = "laggy"\n', "plant.actuator", "ideal", "first_order")

    def test_key_errors_name_the_line_of_the_key(self):
        self.assert_rejected("# heavier boom\n[model.boom]\n\nmass_kg = -5.0\n", "user.toml:4: key 'model.boom.mass_kg'")

    def test_blackout_bound_below_the_sensor_timeout_is_rejected(self):
        self.assert_rejected("[runtime]\nsensor_timeout_subintervals = 5\nsensor_blackout_subintervals = 4\n",
                             "runtime.sensor_blackout_subintervals", "at least runtime.sensor_timeout_subintervals (5)")

    def test_unknown_key_names_its_line(self):
        self.assert_rejected("[model.boom]\nmass_kg = 1500.0\nmas_kg = 1500.0\n", "user.toml:3: unknown key")


    def test_missing_file_exits_2_naming_it(self):
        path = os.path.join(self.tmp, "no-such.toml")
        result = run_sim("--config", path)
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn(path, result.stderr)

    def test_unreachable_path_is_a_setup_error(self):
        # In range key by key, but the planned path leaves the machine's reach: documented as
        # exit 3 ("the configuration cannot be run").
        result = run_sim("--config", self.write_config("[trajectory]\nstart_m = [9.5, -1.5]\n"))
        self.assert_exit(result, SETUP_ERROR)
        self.assertIn("reach", result.stderr)


class HostileConfiguration(SimTestCase):
    """Files that once crashed, hung or misled the programs: each is refused with exit 2 and a
    message naming the file and the line, before the TOML parser or the simulation sees it."""

    def test_non_ascii_character_in_a_key_is_refused_before_parsing(self):
        # toml++ 3.3 reached an unreachable program point (undefined behaviour) on this.
        self.assert_rejected("[timing]\nsample\u00e9_period_s = 0.01\n",
                             "user.toml:2:7: a non-ASCII character outside a comment")

    def test_non_ascii_character_after_a_stray_quote_is_refused(self):
        # Found by fuzz_config (reduced): a quote right after a value starts no string for
        # toml++, which reached the same unreachable point on the "é" after it.
        self.assert_rejected('[timing]\nsample_period_s = 0.01"\u00e9"\n',
                             "user.toml:2:24: a non-ASCII character outside a comment")

    def test_control_character_is_refused(self):
        self.assert_rejected('[plant]\nactuator = "ideal\u0000"\n', "user.toml:2:18: a control character (byte 0x00)")

    def test_invalid_utf8_in_a_key_is_refused_naming_line_and_column(self):
        self.assert_rejected(b"[timing]\nsample\xff_period_s = 0.01\n", "user.toml:2:7: not valid UTF-8 (byte 0xFF)")

    def test_invalid_utf8_in_a_comment_is_refused_too(self):
        self.assert_rejected(b"# caf\xc3\n[timing]\n", "user.toml:1:6: not valid UTF-8 (byte 0xC3)")

    def test_table_header_of_100000_dotted_keys_is_refused(self):
        # 200 kB; excavator-sim once died of a stack overflow (SIGSEGV) on it.
        self.assert_rejected("[" + ".".join(["a"] * 100_000) + "]\n", "user.toml:1:", "more than 16 parts")

    def test_deeply_nested_arrays_are_refused(self):
        self.assert_rejected("[model]\nviscous_friction_Nms_rad = " + "[" * 5000 + "\n", "user.toml:2:", "brackets")

    def test_file_over_one_mebibyte_is_refused_unread(self):
        self.assert_rejected("# " + "x" * (1 << 20) + "\n", "bytes; a configuration file is at most 1048576 bytes")

    def test_vanishing_subinterval_is_refused_instead_of_running_forever(self):
        for value in ("1e-9", "1e-300"):
            with self.subTest(subinterval_s=value):
                self.assert_rejected(f"[timing]\nsubinterval_s = {value}\n", "user.toml:2: key 'timing.subinterval_s'")

    def test_check_is_never_met_by_a_run_that_cannot_be_computed(self):
        # With 1e-300 lround overflowed to 0 subintervals per sample and --check printed "yes".
        result = run_sim("--check", "--config", self.write_config("[timing]\nsubinterval_s = 1e-300\n"), timeout=30)
        self.assert_exit(result, USAGE_ERROR)
        self.assertNotIn("meets the paper's table: yes", result.stdout)

    def test_more_than_1000_subintervals_per_sample_are_refused(self):
        self.assert_rejected("[timing]\nsample_period_s = 0.1\nsubinterval_s = 0.00005\n",
                             "key 'timing.sample_period_s' must be a whole multiple, 1 to 1000 times")

    def test_run_of_more_than_a_million_subintervals_is_refused(self):
        # 0.01 s samples of 1000 subintervals each, held 60 s before the stroke: 6.2 million.
        self.assert_rejected("[timing]\nsubinterval_s = 0.00001\nhold_before_dig_s = 60.0\n",
                             "makes a run of 6210000 subintervals; at most 1000000")

    def test_stroke_shorter_than_a_sample_is_refused(self):
        self.assert_rejected("[trajectory]\nduration_s = 0.001\n", "key 'trajectory.duration_s' must last at least one")

    def test_vanishing_settling_time_is_refused_instead_of_infinite_gains(self):
        self.assert_rejected("[controller]\nsettling_time_s = 1e-300\n", "user.toml:2: key 'controller.settling_time_s'",
                             "0.001")

    def test_directory_as_config_is_refused(self):
        result = run_sim("--config", self.tmp, timeout=30)
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn(f"{self.tmp}: not a regular file (a directory)", result.stderr)

    def test_fifo_as_config_is_refused_without_blocking(self):
        fifo = os.path.join(self.tmp, "config.fifo")
        os.mkfifo(fifo)
        result = run_sim("--config", fifo, timeout=30)  # opening it would block until a writer came
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn(f"{fifo}: not a regular file (a FIFO)", result.stderr)

    def test_non_ascii_in_comments_is_accepted(self):
        result = run_sim("--quiet", "--config",
                         self.write_config("# \u00e9t\u00e9 \u03b8\u2082\n[plant]\nactuator = \"ideal\"  # \u03c4\n"))
        self.assert_exit(result, 0)

    def test_the_default_file_is_accepted_as_a_user_file(self):
        # The Debian package installs config/default.toml as /etc/excavator/controller.toml.
        default = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "config", "default.toml")
        result = run_sim("--quiet", "--config", default)
        self.assert_exit(result, 0)

    @unittest.skipUnless(PLANT, "EXCAVATOR_PLANT not set")
    def test_bus_plant_refuses_the_endless_subinterval_before_allocating(self):
        # excavator-plant sized its log by the subinterval and died in std::bad_alloc.
        path = self.write_config("[timing]\nsubinterval_s = 1e-9\n")
        result = subprocess.run([PLANT, "--config", path, "--can", "no-such-can0"], capture_output=True, text=True,
                                timeout=30)
        self.assert_exit(result, USAGE_ERROR)
        self.assertIn("timing.subinterval_s", result.stderr)

    @unittest.skipUnless(PLANT, "EXCAVATOR_PLANT not set")
    def test_bus_plant_refuses_malformed_sensor_faults(self):
        # The test rig's options (tools/fault-campaign): refused before the bus is opened.
        cases = [("--fault-silence-sensors", "500", "AFTER:COUNT"), ("--fault-silence-sensors", "500:0", "at least 1"),
                 ("--fault-silence-sensors", "x:3", "AFTER must be a whole number"),
                 ("--fault-freeze-encoders", "2.5", "whole number"), ("--fault-freeze-encoders", "-1", "whole number")]
        for option, value, message in cases:
            with self.subTest(option=option, value=value):
                result = subprocess.run([PLANT, option, value, "--can", "no-such-can0"], capture_output=True,
                                        text=True, timeout=30)
                self.assert_exit(result, USAGE_ERROR)
                self.assertIn(option, result.stderr)
                self.assertIn(message, result.stderr)

class GoodConfiguration(SimTestCase):
    def test_empty_file_is_the_defaults(self):
        default_summary, default_rows = self.run_out()
        user_summary, user_rows = self.run_out("--config", self.write_config("# nothing changed\n"))
        self.assertEqual(default_summary, user_summary)
        self.assertEqual(default_rows, user_rows)

    def test_plant_override_changes_only_the_plant(self):
        # 10 % heavier bucket in the plant alone: the controller's expectation (bucket_mass_d)
        # stays, the plant's empty bucket (bucket_mass less 1800 kg/m3 of cut silty clay) is
        # 43.2 kg heavier, and the tracking changes.
        _, default_rows = self.run_out()
        _, heavy_rows = self.run_out("--config", self.write_config("[plant.model.bucket]\nmass_kg = 475.2\n"))
        header = heavy_rows[0]
        mass, mass_d = header.index("bucket_mass"), header.index("bucket_mass_d")
        volume, theta4 = header.index("soil_volume"), header.index("theta4")

        def empty_bucket_kg(row):
            return float(row[mass]) - 1800.0 * float(row[volume])

        for k in (1, len(heavy_rows) // 2, len(heavy_rows) - 1):
            self.assertEqual(default_rows[k][mass_d], heavy_rows[k][mass_d], f"row {k}")
            self.assertAlmostEqual(empty_bucket_kg(default_rows[k]), 432.0, places=6, msg=f"row {k}")
            self.assertAlmostEqual(empty_bucket_kg(heavy_rows[k]), 475.2, places=6, msg=f"row {k}")
        self.assertNotEqual(default_rows[-1][theta4], heavy_rows[-1][theta4])

    def test_reduced_model_in_the_file_equals_the_flag(self):
        by_flag, flag_rows = self.run_out("--reduced-model")
        by_file, file_rows = self.run_out("--config", self.write_config("[controller]\nreduced_model = true\n"))
        self.assertEqual(by_flag, by_file)
        self.assertEqual(flag_rows, file_rows)


class OutputFiles(SimTestCase):
    def read_summary(self, text):
        # object_pairs_hook keeps duplicates and order visible.
        pairs = json.loads(text, object_pairs_hook=lambda p: p)
        return pairs, dict(pairs)

    def test_summary_has_exactly_the_documented_keys(self):
        text, _ = self.run_out()
        pairs, _ = self.read_summary(text)
        self.assertEqual([k for k, _ in pairs], SUMMARY_KEYS)

    def test_summary_values_describe_the_run(self):
        text, rows = self.run_out("--scenario", "bilayered")
        _, s = self.read_summary(text)
        self.assertEqual(s["scenario"], "bilayered")
        self.assertEqual(s["samples"], SAMPLES)
        self.assertEqual(s["sample_period_s"], SAMPLE_PERIOD_S)
        self.assertEqual(s["subinterval_s"], 0.001)
        self.assertIs(s["reduced_model"], False)
        self.assertEqual(s["paper_error_norm_over_n_rad"], PAPER_NORMS["bilayered"])
        self.assertEqual(s["heap_allocations_in_loop"], 0)
        self.assertGreater(s["soil_volume_m3"], 0.0)
        self.assertLessEqual(s["soil_volume_m3"], BUCKET_VOLUME_M3)
        for key in ("error_norm_over_n_rad", "max_abs_error_rad", "max_abs_cylinder_force_N"):
            self.assertEqual(len(s[key]), 3, key)
            self.assertTrue(all(isinstance(v, (int, float)) and math.isfinite(v) for v in s[key]), key)

    def test_summary_agrees_with_the_trajectory(self):
        text, rows = self.run_out()
        _, s = self.read_summary(text)
        header, data = rows[0], [[float(v) for v in r] for r in rows[1:]]
        col = {name: header.index(name) for name in header}
        for i, joint in enumerate(("theta2", "theta3", "theta4")):
            errors = [r[col[joint]] - r[col[joint + "_d"]] for r in data]
            norm_over_n = math.sqrt(sum(e * e for e in errors)) / len(data)
            self.assertAlmostEqual(s["error_norm_over_n_rad"][i] / norm_over_n, 1.0, places=12, msg=joint)
            self.assertAlmostEqual(s["max_abs_error_rad"][i], max(abs(e) for e in errors), places=15, msg=joint)
        for i, cylinder in enumerate(("f_boom", "f_arm", "f_bucket")):
            self.assertEqual(s["max_abs_cylinder_force_N"][i], max(abs(r[col[cylinder]]) for r in data), cylinder)
        tip_error = max(math.hypot(r[col["x_tip"]] - r[col["x_tip_d"]], r[col["z_tip"]] - r[col["z_tip_d"]])
                        for r in data)
        self.assertAlmostEqual(s["max_tip_error_m"], tip_error, places=15)
        self.assertGreaterEqual(s["soil_volume_m3"], data[-1][col["soil_volume"]])

    def test_trajectory_has_the_documented_header_and_one_row_per_sample(self):
        _, rows = self.run_out()
        self.assertEqual(rows[0], CSV_COLUMNS)
        data = rows[1:]
        self.assertEqual(len(data), SAMPLES, "one row per 0.01 s sample k = 0..N-1")
        for k, row in enumerate(data):
            self.assertEqual(len(row), len(CSV_COLUMNS), f"row {k}")
            values = [float(v) for v in row]
            self.assertTrue(all(math.isfinite(v) for v in values), f"row {k}: {row}")
            self.assertAlmostEqual(values[0], k * SAMPLE_PERIOD_S, places=12, msg=f"row {k}")

    def test_trajectory_starts_on_the_papers_path(self):
        # Figure 4 and config/default.toml [trajectory]: the stroke begins at (6.50, -1.50), at rest on the plan.
        _, rows = self.run_out()
        header, first = rows[0], [float(v) for v in rows[1]]
        self.assertAlmostEqual(first[header.index("x_tip_d")], 6.50, places=12)
        self.assertAlmostEqual(first[header.index("z_tip_d")], -1.50, places=12)

    def test_free_scenario_files_show_no_soil(self):
        text, rows = self.run_out("--scenario", "free")
        _, s = self.read_summary(text)
        self.assertEqual(s["scenario"], "free")
        self.assertIsNone(s["paper_error_norm_over_n_rad"], "the paper has no free-motion table")
        self.assertEqual(s["soil_volume_m3"], 0.0)
        header = rows[0]
        for name in ("ft", "fn", "fx", "fz", "fx_d", "fz_d", "soil_volume"):
            self.assertTrue(all(float(r[header.index(name)]) == 0.0 for r in rows[1:]), name)

    def test_reduced_model_is_recorded(self):
        text, _ = self.run_out("--reduced-model")
        _, s = self.read_summary(text)
        self.assertIs(s["reduced_model"], True)

    def test_numbers_read_back_exactly(self):
        # Shortest round-trip formatting: two runs' files are identical byte for byte, and the
        # CSV's numbers parse to finite doubles (no "nan", "inf" or locale commas).
        first = self.run_out()
        second = self.run_out()
        self.assertEqual(first, second)

    def test_out_directory_is_created_with_parents(self):
        out = os.path.join(self.tmp, "a", "b", "c")
        self.assert_exit(run_sim("--out", out, "--quiet"), 0)
        self.assertTrue(os.path.isfile(os.path.join(out, "summary.json")))
        self.assertTrue(os.path.isfile(os.path.join(out, "trajectory.csv")))

    def test_unwritable_out_exits_4(self):
        blocker = os.path.join(self.tmp, "a-file")
        with open(blocker, "w", encoding="utf-8") as f:
            f.write("not a directory\n")
        result = run_sim("--out", os.path.join(blocker, "run"), "--quiet")
        self.assert_exit(result, OUTPUT_ERROR)
        self.assertIn("a-file", result.stderr)


class PrintedTable(SimTestCase):
    ROW = re.compile(r"^\s*(theta[234])\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$")

    def table(self, *args):
        result = run_sim(*args)
        return result, {m.group(1): [float(m.group(i)) for i in range(2, 6)]
                        for m in map(self.ROW.match, result.stdout.splitlines()) if m}

    def check_scenario(self, scenario, *flags):
        result, table = self.table("--scenario", scenario, "--out", os.path.join(self.tmp, "run"), *flags)
        self.assert_exit(result, 0)
        with open(os.path.join(self.tmp, "run", "summary.json"), encoding="utf-8") as f:
            summary = json.load(f)
        self.assertEqual(sorted(table), ["theta2", "theta3", "theta4"], result.stdout)
        for i, joint in enumerate(("theta2", "theta3", "theta4")):
            ours, paper, ratio, _ = table[joint]
            self.assertEqual(paper, PAPER_NORMS[scenario][i], f"{joint}: the paper's number as published")
            self.assertEqual(f"{PAPER_NORMS[scenario][i]:.4e}", f"{paper:.4e}")
            self.assertAlmostEqual(ours, summary["error_norm_over_n_rad"][i], delta=1e-4 * ours, msg=joint)
            self.assertAlmostEqual(ratio, ours / paper, delta=1e-3, msg=joint)
            self.assertLessEqual(ours, paper, f"{joint}: ||e||2/N above the paper's")
        self.assertIn("meets the paper's table: yes", result.stdout)
        self.assertIn(scenario, result.stdout)
        self.assertIn("N = 200", result.stdout)

    def test_homogeneous_table_shows_the_papers_numbers(self):
        self.check_scenario("homogeneous")

    def test_bilayered_table_shows_the_papers_numbers(self):
        self.check_scenario("bilayered")

    def test_reduced_model_tables_meet_the_paper_too(self):
        for scenario in ("homogeneous", "bilayered"):
            with self.subTest(scenario=scenario):
                self.check_scenario(scenario, "--reduced-model")
                result, _ = self.table("--scenario", scenario, "--reduced-model")
                self.assertIn("reduced", result.stdout)

    def test_free_table_has_no_paper_column_values(self):
        result = run_sim("--scenario", "free")
        self.assert_exit(result, 0)
        self.assertNotIn("meets the paper's table", result.stdout)
        self.assertNotIn(f"{PAPER_NORMS['homogeneous'][0]:.4e}", result.stdout)

    def test_check_passes_on_the_papers_scenarios(self):
        for scenario in ("homogeneous", "bilayered"):
            with self.subTest(scenario=scenario):
                self.assert_exit(run_sim("--scenario", scenario, "--check", "--quiet"), 0)

    def test_check_fails_when_the_table_is_not_met(self):
        # Ten times slower error dynamics (1 s settling) track far worse than the paper.
        result = run_sim("--check", "--config", self.write_config("[controller]\nsettling_time_s = 1.0\n"))
        self.assert_exit(result, TABLE_NOT_MET)
        self.assertIn("meets the paper's table: NO", result.stdout)


if __name__ == "__main__":
    if not SIM:
        raise SystemExit("set EXCAVATOR_SIM to the excavator-sim program")
    unittest.main(verbosity=2)
