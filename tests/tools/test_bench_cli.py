#!/usr/bin/python3
"""Tests of tools/bench as a user runs it, without building or timing anything for real:
exit code 2 and a message naming the option for every bad argument (checked before any
build), and the table it prints from fake benchmark programs whose times are known here, so
that the medians, the ratios and the "n/a" of a figure the other build lacks can be checked.

The tool's path comes from $EXCAVATOR_BENCH_TOOL (tests/tools/CMakeLists.txt).
"""

import json
import os
import re
import stat
import subprocess
import tempfile
import textwrap
import time
import unittest
from pathlib import Path

BENCH = os.environ.get("EXCAVATOR_BENCH_TOOL")
USAGE_ERROR = 2

# A Google Benchmark program as tools/bench calls it: --benchmark_list_tests=true lists the
# names; otherwise it prints a JSON report with --benchmark_repetitions iterations of every
# name --benchmark_filter matches, each with the times given (and the plant's counter).
FAKE_BENCHMARK = textwrap.dedent('''\
    #!/usr/bin/python3
    import json, re, sys
    NAMES = {names!r}
    args = dict(a[2:].split("=", 1) for a in sys.argv[1:] if a.startswith("--") and "=" in a)
    if args.get("benchmark_list_tests") == "true":
        print("\\n".join(NAMES))
        sys.exit(0)
    assert args.get("benchmark_enable_random_interleaving") == "true", "random interleaving expected"
    assert args.get("benchmark_format") == "json"
    pattern = re.compile(args["benchmark_filter"])
    out = []
    for name, (real, cpu, unit, per_subinterval) in NAMES.items():
        if not pattern.search(name):
            continue
        for _ in range(int(args["benchmark_repetitions"])):
            b = {{"name": name, "run_type": "iteration", "iterations": 7, "real_time": real, "cpu_time": cpu,
                  "time_unit": unit}}
            if per_subinterval:
                b["per_subinterval"] = per_subinterval
            out.append(b)
        out.append({{"name": name + "_median", "run_type": "aggregate", "real_time": 1e9, "cpu_time": 1e9,
                    "time_unit": unit}})
    print(json.dumps({{"context": {{}}, "benchmarks": out}}))
''')

FAKE_SIM = "#!/bin/sh\nexit 0\n"

CONTROL = "BM_ControlStepWholeDig/reduced_model:0/bilayered:0"
PLANT = "BM_PlantWholeDig/bilayered:0"
CORE = "BM_CoreLoop/bilayered:0/reduced_model:0"
RUN_SIM = "BM_RunSimulation/bilayered:0/reduced_model:0"


def run_bench(*args, timeout=60):
    return subprocess.run([BENCH, *args], capture_output=True, text=True, timeout=timeout)


def write_program(path, text):
    path.write_text(text)
    path.chmod(path.stat().st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)


def fake_build(root, times, sim=True):
    """A build folder whose bin/ holds fake programs. `times`: program → {name: (real, cpu, unit, counter)}."""
    bin_dir = root / "bin"
    bin_dir.mkdir(parents=True)
    for program, names in times.items():
        write_program(bin_dir / program, FAKE_BENCHMARK.format(names=names))
    if sim:
        write_program(bin_dir / "excavator-sim", FAKE_SIM)
    return root


class BenchTestCase(unittest.TestCase):
    def assert_exit(self, result, code):
        self.assertEqual(result.returncode, code,
                         f"exit {result.returncode}, expected {code}\nstdout: {result.stdout}\nstderr: {result.stderr}")

    def assert_usage_error(self, args, message):
        result = run_bench(*args)
        self.assert_exit(result, USAGE_ERROR)
        self.assertRegex(result.stderr, message, f"tools/bench {' '.join(args)}")


class BadArguments(BenchTestCase):
    def test_unknown_option(self):
        self.assert_usage_error(["--frobnicate"], r"unrecognized arguments: --frobnicate")

    def test_counts_below_one(self):
        for option in ("--rounds", "--repetitions", "--sim-runs", "--jobs"):
            with self.subTest(option=option):
                self.assert_usage_error([option, "0"], rf"{option} must be at least 1, not 0")

    def test_not_a_number(self):
        self.assert_usage_error(["--rounds", "two"], r"--rounds: invalid int value: 'two'")
        self.assert_usage_error(["--min-time", "fast"], r"--min-time: invalid float value: 'fast'")

    def test_times_out_of_range(self):
        self.assert_usage_error(["--min-time", "0"], r"--min-time must be positive, not 0")
        self.assert_usage_error(["--wait-for-load", "-1"], r"--wait-for-load must be positive, not -1")
        self.assert_usage_error(["--max-wait", "-5"], r"--max-wait must not be negative, not -5")

    def test_baseline_and_against_exclude_each_other(self):
        self.assert_usage_error(["--baseline", "HEAD", "--against", "/tmp"], r"not allowed with argument")

    def test_against_a_folder_that_does_not_exist(self):
        self.assert_usage_error(["--against", "/nonexistent/build"], r"--against /nonexistent/build: not a folder")

    def test_json_into_a_folder_that_does_not_exist(self):
        self.assert_usage_error(["--json", "/nonexistent/out/bench.json"], r"--json .*does not exist")

    def test_a_baseline_that_is_no_commit_fails_before_anything_is_built(self):
        with tempfile.TemporaryDirectory() as tmp:
            build_dir = Path(tmp) / "never-made"
            start = time.monotonic()
            result = run_bench("--baseline", "no-such-revision-7f3a", "--build-dir", str(build_dir))
            self.assert_exit(result, USAGE_ERROR)
            self.assertIn("--baseline no-such-revision-7f3a: not a commit", result.stderr)
            self.assertFalse(build_dir.exists(), "the current tree was configured before the baseline was checked")
            self.assertLess(time.monotonic() - start, 30.0)

    def test_no_build_where_there_are_no_programs(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = run_bench("--no-build", "--build-dir", tmp)
            self.assert_exit(result, USAGE_ERROR)
            self.assertRegex(result.stderr, r"the current tree: .* has no bench_control_step, bench_plant_step, "
                                            r"bench_whole_scenario, excavator-sim")


class TableFromFakePrograms(BenchTestCase):
    """Known times in, the printed medians, ratios and n/a out."""

    CURRENT = {
        "bench_control_step": {CONTROL: (300.0, 250.0, "ns", None), "BM_ControlStepAtSample/reduced_model:0/sample:0":
                               (1.0, 1.0, "ns", None)},
        # 2000 subintervals per iteration: 1.6 ms / 2000 = 0.8 µs, CPU 1.4 ms / 2000 = 0.7 µs.
        "bench_plant_step": {PLANT: (1600.0, 1400.0, "us", 1.4e-3 / 2000)},
        "bench_whole_scenario": {CORE: (1.5, 1.25, "ms", None), RUN_SIM: (1.75, 1.5, "ms", None)},
    }
    # An older revision: its control step is twice as slow, and it has no BM_CoreLoop and no plant program.
    BASELINE = {
        "bench_control_step": {CONTROL: (600.0, 500.0, "ns", None)},
        "bench_whole_scenario": {RUN_SIM: (3.5, 2.0, "ms", None)},
    }

    def run_fakes(self, tmp, *extra):
        current = fake_build(Path(tmp) / "current", self.CURRENT)
        baseline = fake_build(Path(tmp) / "old", self.BASELINE, sim=False)
        result = run_bench("--no-build", "--build-dir", str(current), "--against", str(baseline), "--rounds", "2",
                           "--repetitions", "3", "--sim-runs", "1", *extra)
        self.assert_exit(result, 0)
        return result

    def row(self, result, label):
        rows = [line for line in result.stdout.splitlines() if line.startswith(f"| {label}")]
        self.assertEqual(len(rows), 1, f"one row '{label}' in\n{result.stdout}")
        return [cell.strip() for cell in rows[0].strip("|").split("|")]

    def test_medians_spread_and_ratios_of_figures_both_have(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = self.run_fakes(tmp)
            control = self.row(result, "control step")
            # figure | median | IQR | min–max | CPU | baseline median | baseline IQR | ratio wall | ratio CPU
            self.assertEqual(control[1:], ["**300 ns**", "300–300", "300–300", "250 ns", "600 ns", "600–600",
                                           "**0.500×**", "0.500×"])
            run_sim = self.row(result, "whole 2-s stroke, run_simulation")
            self.assertEqual(run_sim[1], "**1.75 ms** (1143× real time)")  # 2 s / 1.75 ms
            self.assertEqual(run_sim[5:], ["3.5 ms", "3.5–3.5", "**0.500×**", "0.750×"])
            plant = self.row(result, "plant subinterval")
            self.assertEqual(plant[1], "**0.8 µs**")  # per subinterval, from the counter
            self.assertEqual(plant[4], "0.7 µs")

    def test_figures_the_baseline_lacks_are_not_available(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = self.run_fakes(tmp)
            for label in ("plant subinterval", "whole 2-s stroke, core loop", "excavator-sim process"):
                with self.subTest(figure=label):
                    cells = self.row(result, label)
                    self.assertNotEqual(cells[1], "n/a")
                    self.assertEqual(cells[5:], ["n/a"] * 4)
            self.assertIn(f"has no {CORE}; that figure is n/a", result.stderr)
            self.assertIn("has no bench_plant_step; its figures are n/a", result.stderr)

    def test_json_holds_every_sample_and_null_for_what_is_missing(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "bench.json"
            self.run_fakes(tmp, "--json", str(out))
            d = json.loads(out.read_text())
            self.assertEqual(len(d["samples"]["current"]["control_step"]), 2 * 3)  # rounds × repetitions
            self.assertAlmostEqual(d["summary"]["current"]["control_step"]["median_s"], 300e-9, delta=1e-15)
            self.assertIsNone(d["summary"]["baseline"]["core_loop"])
            self.assertEqual(len(d["load_average"]), 2)

    def test_a_current_tree_without_a_figure_is_an_error(self):
        with tempfile.TemporaryDirectory() as tmp:
            lacking = {k: v for k, v in self.CURRENT.items()}
            lacking["bench_whole_scenario"] = {RUN_SIM: (1.75, 1.5, "ms", None)}
            current = fake_build(Path(tmp) / "current", lacking)
            result = run_bench("--no-build", "--build-dir", str(current), "--rounds", "1", "--repetitions", "1")
            self.assert_exit(result, 1)
            self.assertRegex(result.stderr, rf"bench_whole_scenario has no benchmark {re.escape(CORE)}")


if __name__ == "__main__":
    unittest.main()
