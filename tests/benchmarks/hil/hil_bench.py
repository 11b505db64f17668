"""hil_bench.py: what the HIL benchmark scripts in this folder share.

Paths of the project's tools, one sandbox session (a bash script run inside tools/vcan-sandbox,
with the host's load sampled while it runs), the median/min/max of repeated runs, percentiles
from a latency histogram, and markdown tables. Standard library only (/usr/bin/python3).
"""
from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
VCAN_SANDBOX = ROOT / "tools" / "vcan-sandbox"
RUN_ON_BUS = ROOT / "tools" / "hil" / "run-on-bus"
DBC = ROOT / "hal" / "excavator.dbc"
CODEGEN_DIR = ROOT / "hal" / "codegen"
SUBINTERVAL_S = 0.001          # config/default.toml [timing] subinterval_s
SUBINTERVALS_PER_SAMPLE = 10   # sample_period_s / subinterval_s
HIL_PROGRAMS = ("excavator-controller", "excavator-plant", "excavator-bus-recorder")


def common_arguments(description: str, default_runs: int) -> argparse.ArgumentParser:
    """The options every benchmark script takes; the caller adds its own."""
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--runs", type=int, default=default_runs,
                        help=f"repetitions (default {default_runs}); figures are medians over them")
    parser.add_argument("--bin", type=Path, default=ROOT / "build" / "bin",
                        help="directory of the built programs (default: build/bin of the checkout)")
    parser.add_argument("--out", type=Path, default=None,
                        help="where runs and results.json go (default: out/bench-hil/<benchmark>)")
    parser.add_argument("--timeout", type=int, default=1200,
                        help="seconds one sandbox session may take (default 1200)")
    return parser


def output_dir(args: argparse.Namespace, benchmark: str) -> Path:
    out = args.out if args.out is not None else ROOT / "out" / "bench-hil" / benchmark
    out.mkdir(parents=True, exist_ok=True)
    return out.resolve()


def require_programs(bin_dir: Path, names: tuple[str, ...] = HIL_PROGRAMS) -> None:
    missing = [n for n in names if not os.access(bin_dir / n, os.X_OK)]
    if missing:
        sys.exit(f"missing {', '.join(missing)} in {bin_dir}: build them first, e.g.\n"
                 f"  cmake --build {bin_dir.parent} -j2 --target {' '.join(missing)}")


def host_load() -> tuple[float, float, float]:
    with open("/proc/loadavg", encoding="ascii") as f:
        one, five, fifteen = f.read().split()[:3]
    return float(one), float(five), float(fifteen)


def machine_facts() -> dict:
    """Where the figures were measured: they depend on the machine and on what else runs."""
    cpu = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="ascii", errors="replace").splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    try:
        commit = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", "HEAD"], capture_output=True,
                                text=True, check=False).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(ROOT), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, check=False).stdout.strip() != ""
    except OSError:
        commit, dirty = "", False
    return {"date": time.strftime("%Y-%m-%d %H:%M:%S %Z"), "nproc": os.cpu_count(), "cpu": cpu,
            "kernel": platform.release(), "load_at_start": host_load(),
            "commit": commit + ("+local changes" if dirty else "")}


@dataclass
class SessionResult:
    status: int
    stdout: str
    stderr: str
    wall_s: float
    load_samples: list[float] = field(default_factory=list)  # host 1-min load average, every 2 s
    host_cpu_s: tuple[float, float] = (0.0, 0.0)  # user, system CPU time of the sandbox on the host


def run_session(lines: list[str], workdir: Path, name: str, timeout_s: int) -> SessionResult:
    """Runs the bash lines inside tools/vcan-sandbox (one boot of user-mode Linux here) and
    samples the host's load average meanwhile: the sandbox shares the host's CPUs with
    everything else, so a figure is only meaningful next to the load it was measured under."""
    script = workdir / f"{name}.session.sh"
    script.write_text("set -u\n" + "\n".join(lines) + "\n", encoding="utf-8")
    samples: list[float] = []
    done = threading.Event()

    def sample_load() -> None:
        while not done.is_set():
            samples.append(host_load()[0])
            done.wait(2.0)

    sampler = threading.Thread(target=sample_load, daemon=True)
    sampler.start()
    started = time.monotonic()
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    proc = subprocess.run([str(VCAN_SANDBOX), "--timeout", str(timeout_s), "--", "bash", str(script)],
                          capture_output=True, text=True, check=False)
    wall = time.monotonic() - started
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    done.set()
    sampler.join()
    (workdir / f"{name}.stdout").write_text(proc.stdout, encoding="utf-8")
    (workdir / f"{name}.stderr").write_text(proc.stderr, encoding="utf-8")
    return SessionResult(proc.returncode, proc.stdout, proc.stderr, wall, samples,
                         (after.ru_utime - before.ru_utime, after.ru_stime - before.ru_stime))


def quote(*words: object) -> str:
    return " ".join(shlex.quote(str(w)) for w in words)


@dataclass
class Spread:
    """Median and range of one figure over repeated runs."""
    values: list[float]

    @property
    def median(self) -> float:
        return statistics.median(self.values)

    @property
    def low(self) -> float:
        return min(self.values)

    @property
    def high(self) -> float:
        return max(self.values)

    def as_dict(self) -> dict:
        return {"median": self.median, "min": self.low, "max": self.high, "runs": len(self.values),
                "values": self.values}

    def text(self, digits: int = 1, unit: str = "") -> tuple[str, str]:
        """(median, "min–max") formatted for a table."""
        return (f"{self.median:.{digits}f}{unit}", f"{self.low:.{digits}f}–{self.high:.{digits}f}{unit}")


def spread_of(values: list[float]) -> Spread | None:
    return Spread(list(values)) if values else None


def histogram_percentile(counts: dict[int, int], overflow: int, max_us: float, fraction: float) -> float:
    """The percentile of a 1-µs-bin latency histogram (bin k holds [k, k+1) µs), by the rule the
    controller's LatencyHistogram uses (firmware/app/latency_histogram.hpp): the upper edge of
    the bin in which the ceil(fraction·n)-th record lies, never more than the maximum; a rank in
    the overflow bucket gives the maximum."""
    total = sum(counts.values()) + overflow
    if total == 0:
        return 0.0
    wanted = max(math.ceil(fraction * total), 1)
    seen = 0
    for bin_us in sorted(counts):
        seen += counts[bin_us]
        if seen >= wanted:
            return min(float(bin_us + 1), max_us)
    return max_us


def markdown_table(headers: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(h), *(len(r[i]) for r in rows)) if rows else len(h) for i, h in enumerate(headers)]
    def line(cells: list[str]) -> str:
        return "| " + " | ".join(c.ljust(w) for c, w in zip(cells, widths)) + " |"
    return "\n".join([line(headers), "|" + "|".join("-" * (w + 2) for w in widths) + "|", *map(line, rows)])


def load_text(samples: list[float]) -> str:
    if not samples:
        return "n/a"
    return f"{statistics.mean(samples):.2f} mean, {max(samples):.2f} max"


def write_results(workdir: Path, results: dict) -> Path:
    """WORKDIR/results.json, and OUT/latest pointing at WORKDIR."""
    path = workdir / "results.json"
    path.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    latest = workdir.parent / "latest"
    if latest.is_symlink() or not latest.exists():
        latest.unlink(missing_ok=True)
        latest.symlink_to(workdir.name)
    return path


def new_workdir(out: Path, prefix: str) -> Path:
    """A fresh directory for one invocation's runs, so results of earlier invocations stay."""
    return Path(tempfile.mkdtemp(prefix=prefix + time.strftime("-%Y%m%d-%H%M%S-"), dir=out))
