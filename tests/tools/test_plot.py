#!/usr/bin/python3
"""Tests for tools/plot: figures from a synthetic run directory, and the
exit-code-2 diagnostics for unusable input.

The tool is run as a subprocess, exactly as a user or CI would run it. Its
path comes from $EXCAVATOR_PLOT_TOOL (set by tests/tools/CMakeLists.txt), else
from this file's place in the source tree, so the test works from any cwd.
"""

import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import tomllib
import unittest

PLOT = os.environ.get("EXCAVATOR_PLOT_TOOL") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir, "tools", "plot")
PLOT = os.path.abspath(PLOT)

COLUMNS = (
    "t",
    "theta2_d", "theta3_d", "theta4_d",
    "dtheta2_d", "dtheta3_d", "dtheta4_d",
    "ddtheta2_d", "ddtheta3_d", "ddtheta4_d",
    "theta2", "theta3", "theta4",
    "dtheta2", "dtheta3", "dtheta4",
    "x_tip_d", "z_tip_d", "x_tip", "z_tip",
    "ft", "fn", "fx", "fz", "fx_d", "fz_d",
    "tau_ff2", "tau_ff3", "tau_ff4",
    "tau2", "tau3", "tau4",
    "f_boom", "f_arm", "f_bucket",
    "soil_volume", "bucket_mass", "bucket_mass_d",
)
RUN_FIGURES = (
    "fig04_desired_path.png",
    "fig05_joint_positions.png",
    "fig07_cartesian_error.png",
    "fig11_joint_torques.png",
    "fig_tip_forces.png",
    "fig_joint_errors.png",
    "fig_cylinder_forces.png",
)
COMPARE_FIGURES = ("compare_joint_errors.png", "compare_paths.png")
# The paper's ||e_i||_2/N per soil, from the one file that holds them.
PAPER_REFERENCE = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, os.pardir,
                               "tools", "common", "paper_reference.toml")
with open(PAPER_REFERENCE, "rb") as _f:
    PAPER_NORMS = tomllib.load(_f)["error_norm_over_n_rad"]

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
MIN_PNG_BYTES = 10 * 1024  # a gridded, labelled 150-dpi figure is far larger
ROWS = 50
DT = 0.01


def sample(k, gain=1.0):
    """One row of smooth, loosely plausible dig data at sample k.

    Not a simulation: just continuous curves with the right units and
    magnitudes (angles ~1 rad, errors ~0.1 mrad, tip path ~metres, forces
    ~10 kN), enough to exercise every plot.
    """
    t = k * DT
    s = t / ((ROWS - 1) * DT)  # 0..1 over the run
    bump = math.sin(math.pi * s)
    theta_d = (0.45 - 0.05 * bump, -1.75 - 0.35 * s, 0.35 - 1.4 * s)
    dtheta_d = (-0.05 * math.pi * math.cos(math.pi * s) / 0.49, -0.35 / 0.49, -1.4 / 0.49)
    ddtheta_d = (0.05 * math.pi ** 2 * bump / 0.49 ** 2, 0.0, 0.0)
    decay = math.exp(-6.0 * t)
    error = tuple(gain * a * decay * math.sin(2 * math.pi * 4 * t + p)
                  for a, p in ((1.5e-4, 0.3), (8e-4, 1.0), (1e-4, 0.0)))
    theta = tuple(q + e for q, e in zip(theta_d, error))
    x_d, z_d = 6.8 - 3.2 * s, -1.3 - 0.6 * bump + 0.5 * s ** 3
    x, z = x_d + 2.0 * error[1], z_d - 1.5 * error[0]
    depth = max(0.0, -1.5 - z_d)
    ft, fn = -60e3 * depth, 20e3 * depth
    fx_d, fz_d = 0.8 * ft - 0.6 * fn, 0.6 * ft + 0.8 * fn
    tau_ff = (-180e3 - 40e3 * bump, -60e3 + 10e3 * s, -15e3 + 5e3 * bump)
    tau = tuple(v + 3e3 * math.sin(3 * t + i) for i, v in enumerate(tau_ff))
    volume = 0.4 * s ** 2
    values = (t, *theta_d, *dtheta_d, *ddtheta_d, *theta, *(d + 0.0 for d in dtheta_d),
              x_d, z_d, x, z, ft, fn, 1.02 * fx_d, 0.98 * fz_d, fx_d, fz_d,
              *tau_ff, *tau, -tau[0] / 0.9, tau[1] / 0.6, tau[2] / 0.35,
              volume, 1800 * volume, 1800 * volume)
    assert len(values) == len(COLUMNS)
    return values


def make_run(directory, scenario="homogeneous", reduced=False, separator=", ",
             drop_column=None, break_row=None, summary_edit=None):
    """Write a run directory the way excavator-sim does.

    break_row=(row_index, column, text) replaces one field; text None removes
    that field altogether (a short row).
    """
    os.makedirs(directory, exist_ok=True)
    names = [c for c in COLUMNS if c != drop_column]
    lines = [separator.join(names)]
    for k in range(ROWS):
        row = dict(zip(COLUMNS, (f"{v:.9g}" for v in sample(k, 0.5 if scenario == "free" else 1.0))))
        if break_row is not None and break_row[0] == k:
            _, column, text = break_row
            if text is None:
                del row[column]
            else:
                row[column] = text
        lines.append(",".join(row[c] for c in names if c in row))
    with open(os.path.join(directory, "trajectory.csv"), "w", encoding="utf-8") as f:
        f.write("\n".join(lines) + "\n")

    summary = {
        "scenario": scenario,
        "samples": ROWS,
        "sample_period_s": DT,
        "subinterval_s": 0.001,
        "reduced_model": reduced,
        "error_norm_over_n_rad": [1.1e-4, 6.0e-4, 7.9e-5],
        "paper_error_norm_over_n_rad": PAPER_NORMS.get(scenario),
        "max_abs_error_rad": [1.5e-4, 8e-4, 1e-4],
        "max_tip_error_m": 0.0016,
        "soil_volume_m3": 0.4,
        "max_abs_cylinder_force_N": [2.4e5, 9e4, 4e4],
        "heap_allocations_in_loop": 0,
        "loop": {"note": "unknown keys must be ignored"},
    }
    if summary_edit is not None:
        summary_edit(summary)
    with open(os.path.join(directory, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=2)
    return directory


def png_problem(path):
    """None if `path` is a complete PNG of figure size, else what is wrong."""
    if not os.path.isfile(path):
        return "missing"
    with open(path, "rb") as f:
        data = f.read()
    if not data.startswith(PNG_SIGNATURE):
        return "no PNG signature"
    if data[12:16] != b"IHDR":
        return "first chunk is not IHDR"
    width, height = struct.unpack(">II", data[16:24])
    if width < 600 or height < 300:
        return f"only {width}x{height} pixels"
    if not data.endswith(b"IEND\xaeB`\x82"):
        return "truncated (no IEND chunk at the end)"
    if len(data) < MIN_PNG_BYTES:
        return f"only {len(data)} bytes"
    return None


class PlotToolTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="test_plot_")
        self.tmp = self._tmp.name

    def tearDown(self):
        self._tmp.cleanup()

    def plot(self, *args):
        # cwd is the temp dir on purpose: nothing may depend on where the
        # tool or the test is started from.
        return subprocess.run([PLOT, *args], cwd=self.tmp, capture_output=True, text=True,
                              timeout=600)

    def assertPngs(self, directory, names):
        for name in names:
            problem = png_problem(os.path.join(directory, name))
            self.assertIsNone(problem, f"{name}: {problem}")

    def assertInputError(self, result, *fragments):
        self.assertEqual(result.returncode, 2, result.stderr)
        self.assertEqual(result.stdout, "")
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)

    def pngs_in(self, directory):
        return sorted(n for n in os.listdir(directory) if n.endswith(".png"))

    # -- success ------------------------------------------------------------

    def test_tool_is_an_executable_python3_script(self):
        self.assertTrue(os.access(PLOT, os.X_OK), f"{PLOT} is not executable")
        with open(PLOT, encoding="utf-8") as f:
            self.assertEqual(f.readline().rstrip("\n"), "#!/usr/bin/python3")

    def test_help_documents_every_figure(self):
        result = self.plot("--help")
        self.assertEqual(result.returncode, 0, result.stderr)
        for name in RUN_FIGURES + COMPARE_FIGURES:
            self.assertIn(name, result.stdout)

    def test_writes_every_figure_and_lists_it(self):
        run = make_run(os.path.join(self.tmp, "homogeneous"))
        result = self.plot(run)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertPngs(run, RUN_FIGURES)
        self.assertEqual(self.pngs_in(run), sorted(RUN_FIGURES))
        listed = result.stdout.split()
        self.assertEqual(sorted(listed), sorted(os.path.join(run, n) for n in RUN_FIGURES))
        self.assertFalse([n for n in os.listdir(run) if n.endswith(".partial")])

    def test_compare_overlays_runs_quietly(self):
        # Also covers: header without spaces after commas, the reduced model,
        # and a free-motion run whose paper reference is null.
        runs = [make_run(os.path.join(self.tmp, "a"), "bilayered", reduced=True, separator=","),
                make_run(os.path.join(self.tmp, "b"), "free"),
                make_run(os.path.join(self.tmp, "c"), "bilayered", reduced=True)]
        out = os.path.join(self.tmp, "cmp", "nested")  # created by the tool
        result = self.plot("-q", *runs, "--compare", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "")
        self.assertPngs(out, COMPARE_FIGURES)
        for run in runs:
            self.assertPngs(run, RUN_FIGURES)

    def test_unwritable_figure_is_exit_code_1(self):
        # A directory squatting on a figure's name cannot be replaced by a
        # file, even for root; the earlier figure is still reported.
        run = make_run(os.path.join(self.tmp, "run"))
        os.mkdir(os.path.join(run, RUN_FIGURES[1]))
        result = self.plot(run)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn(f"cannot write {os.path.join(run, RUN_FIGURES[1])}", result.stderr)
        self.assertEqual(result.stdout.split(), [os.path.join(run, RUN_FIGURES[0])])
        self.assertFalse([n for n in os.listdir(run) if n.endswith(".partial")])

    # -- unusable input -------------------------------------------------------

    def test_missing_directory(self):
        missing = os.path.join(self.tmp, "no_such_run")
        self.assertInputError(self.plot(missing), missing, "no such directory")

    def test_missing_column_is_named(self):
        run = make_run(os.path.join(self.tmp, "run"), drop_column="tau3")
        self.assertInputError(self.plot(run), "trajectory.csv:1:", "tau3")
        self.assertEqual(self.pngs_in(run), [])

    def test_bad_number_names_line_and_column(self):
        # Row index 10 is line 12: the header is line 1.
        run = make_run(os.path.join(self.tmp, "run"), break_row=(10, "theta3", "oops"))
        self.assertInputError(self.plot(run), "trajectory.csv:12:", "theta3", "oops")

    def test_short_row_names_line(self):
        run = make_run(os.path.join(self.tmp, "run"), break_row=(3, "fn", None))
        self.assertInputError(self.plot(run), "trajectory.csv:5:", "37 fields")

    def test_missing_trajectory_file(self):
        run = make_run(os.path.join(self.tmp, "run"))
        os.remove(os.path.join(run, "trajectory.csv"))
        self.assertInputError(self.plot(run), os.path.join(run, "trajectory.csv"), "not found")

    def test_missing_summary_key_is_named(self):
        run = make_run(os.path.join(self.tmp, "run"),
                       summary_edit=lambda s: s.pop("error_norm_over_n_rad"))
        self.assertInputError(self.plot(run), "summary.json", "error_norm_over_n_rad")

    def test_malformed_summary(self):
        run = make_run(os.path.join(self.tmp, "run"))
        with open(os.path.join(run, "summary.json"), "w", encoding="utf-8") as f:
            f.write('{"scenario": "homogeneous",\n  "samples": }\n')
        self.assertInputError(self.plot(run), "summary.json:2:", "malformed JSON")

    def test_nothing_written_when_a_later_dir_is_bad(self):
        good = make_run(os.path.join(self.tmp, "good"))
        bad = make_run(os.path.join(self.tmp, "bad"), drop_column="z_tip")
        self.assertInputError(self.plot(good, bad), "z_tip")
        self.assertEqual(self.pngs_in(good), [])


if __name__ == "__main__":
    if not os.path.isfile(PLOT):
        sys.exit(f"test_plot.py: tools/plot not found at {PLOT} (set EXCAVATOR_PLOT_TOOL)")
    unittest.main(verbosity=2)
