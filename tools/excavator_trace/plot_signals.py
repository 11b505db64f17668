#!/usr/bin/python3
"""tools/trace plot: the decoded signals of a CAN bus log over time, one subplot per signal.

usage: tools/trace plot LOG [--signal NAME]... -o PNG [--width-px W] [--title TEXT]

LOG is a bus log in the candump log format (what tools/dig, excavator-bus-recorder and
candump -L write). Its numbers come from `excavator-trace decode LOG --csv --signal NAMES`,
the program that reads every log of this project with the codec generated from
hal/excavator.dbc: this script parses no log and no DBC itself. x is the time in s after the
log's first frame (as `excavator-trace cut --from/--to` counts it), y the signal's physical
value in its DBC unit (an enum signal: its raw value); each subplot's title names the signal,
its message, identifier and unit, and each value holds until the message's next frame.

  --signal NAME  a DBC signal (repeat, or comma separate): Theta2 (in every message that has
                 it: FaultCode is in ControllerStatus and PlantStatus, one subplot each) or
                 Message.Signal (PlantStatus.FaultCode). Default: the three joint angles and
                 the bucket force, Theta2, Theta3, Theta4, ForceTangential, ForceNormal.
                 An unknown name is exit 2, and every signal of the DBC is listed.
  -o, --out PNG  the figure to write (replaced)
  --width-px W   the PNG's width in pixels (default 1200, 400..6000); its height is 80 px
                 plus 220 px per subplot
  --title TEXT   the figure's title (default: the log's file name)
  --tool PATH    the excavator-trace to read LOG with (default: $EXCAVATOR_TRACE, else
                 build/bin/excavator-trace beside this script's tree)

Frames E2E rejected (repeated, wrong_sequence, bad_crc, wrong_length: excavator-trace's
verdict, hal/protocol's E2E receiver) are not plotted as values: each is a red tick at the
bottom of its subplot, and the legend counts them by verdict. Frames E2E accepted (ok,
ok_some_lost, initial) are the line. A selected signal without any frame in LOG gets an empty
subplot that says so.

exit codes: 0 written; 2 bad usage, an unknown signal, a malformed line in LOG (excavator-
trace's message: LOG:LINE: column C: reason); 4 LOG cannot be read, PNG cannot be written,
or matplotlib is missing.
"""
from __future__ import annotations

import argparse
import csv
import io
import os
import subprocess
import sys

DEFAULT_SIGNALS = ["Theta2", "Theta3", "Theta4", "ForceTangential", "ForceNormal"]
ACCEPTED = {"ok", "ok_some_lost", "initial"}  # hal/protocol/e2e_receiver.hpp: is_accepted()
EXIT_USAGE = 2
EXIT_RUNTIME = 4
DPI = 100
HEIGHT_PER_SUBPLOT_PX = 220
HEIGHT_MARGIN_PX = 80


class PlotError(Exception):
    def __init__(self, message: str, code: int) -> None:
        super().__init__(message)
        self.code = code


def default_tool() -> str:
    if os.environ.get("EXCAVATOR_TRACE"):
        return os.environ["EXCAVATOR_TRACE"]
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return os.path.join(root, "build", "bin", "excavator-trace")


def run_tool(tool: str, *arguments: str, stdin: str | None = None) -> str:
    """excavator-trace's standard output; its own message and exit status on failure."""
    try:
        result = subprocess.run([tool, *arguments], input=stdin, capture_output=True, text=True, check=False)
    except OSError as e:
        raise PlotError(f"cannot run {tool}: {e.strerror} (build it: tools/build)", EXIT_RUNTIME) from e
    if result.returncode != 0:
        message = result.stderr.strip() or f"{tool} {arguments[0]} exited {result.returncode}"
        raise PlotError(message, result.returncode if result.returncode in (EXIT_USAGE, EXIT_RUNTIME) else EXIT_RUNTIME)
    return result.stdout


def microseconds(seconds_text: str) -> int:
    """'1700000000.000123' -> 1700000000000123, exact (a double has too few digits for epoch µs)."""
    whole, _, fraction = seconds_text.partition(".")
    return int(whole) * 1_000_000 + int((fraction + "000000")[:6])


def first_frame_us(tool: str, log: str) -> int | None:
    """Time of the log's first frame: `cut --to 0` keeps the frames of its first instant."""
    first = run_tool(tool, "cut", log, "--to", "0")
    rows = list(csv.DictReader(io.StringIO(run_tool(tool, "frames", "-", stdin=first))))
    return microseconds(rows[0]["t_s"]) if rows else None


class Series:
    """One subplot: a signal of one message (or a requested name no frame of LOG carries)."""

    def __init__(self, name: str, message: str | None = None, identifier: str = "", unit: str = "") -> None:
        self.name = name
        self.message = message
        self.identifier = identifier
        self.unit = unit
        self.times_us: list[int] = []
        self.values: list[float] = []
        self.rejected_us: list[int] = []
        self.rejected_by_verdict: dict[str, int] = {}

    def title(self) -> str:
        if self.message is None:
            return f"{self.name}: no frame in this log"
        unit = self.unit if self.unit else "no unit"
        return f"{self.message}.{self.name} ({self.identifier}) [{unit}]"


def read_series(tool: str, log: str, names: list[str]) -> list[Series]:
    text = run_tool(tool, "decode", log, "--csv", "--signal", ",".join(names))
    series: dict[tuple[str, str], Series] = {}
    verdict = ""
    for row in csv.DictReader(io.StringIO(text)):
        if row["signal"] == "e2e":
            verdict = row["value"]  # the frame's verdict; its signal rows follow
            continue
        key = (row["message"], row["signal"])
        if key not in series:
            series[key] = Series(row["signal"], row["message"], row["id"], row["unit"])
        s = series[key]
        t_us = microseconds(row["t"])
        if verdict in ACCEPTED:
            s.times_us.append(t_us)
            s.values.append(float(row["value"]))
        else:
            s.rejected_us.append(t_us)
            s.rejected_by_verdict[verdict] = s.rejected_by_verdict.get(verdict, 0) + 1
    ordered: list[Series] = []
    for name in names:
        message, _, signal = name.rpartition(".")
        matching = [s for (m, sig), s in series.items() if sig == signal and (not message or m == message)]
        if not matching:
            ordered.append(Series(name))
        ordered.extend(s for s in matching if s not in ordered)
    return ordered


def draw(series: list[Series], origin_us: int, out: str, width_px: int, title: str) -> tuple[int, int]:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        raise PlotError(f"matplotlib is missing ({e}): install python3-matplotlib (tools/install-deps)",
                        EXIT_RUNTIME) from e
    height_px = HEIGHT_MARGIN_PX + HEIGHT_PER_SUBPLOT_PX * len(series)
    figure, axes = plt.subplots(len(series), 1, sharex=True, squeeze=False,
                                figsize=(width_px / DPI, height_px / DPI), dpi=DPI)
    for ax, s in zip(axes[:, 0], series):
        ax.set_title(s.title(), fontsize=9, loc="left")
        ax.grid(True, linewidth=0.3)
        ax.set_ylabel(s.unit if s.unit else "value", fontsize=8)
        ax.tick_params(labelsize=8)
        if s.message is None:
            ax.text(0.5, 0.5, f"no frame of LOG carries {s.name}", transform=ax.transAxes, ha="center", va="center")
            continue
        if s.values:
            x = [(t - origin_us) / 1e6 for t in s.times_us]
            ax.plot(x, s.values, drawstyle="steps-post", linewidth=0.9, color="tab:blue",
                    label=f"{len(s.values)} frames accepted by E2E")
        else:
            ax.text(0.5, 0.5, "no frame accepted by E2E", transform=ax.transAxes, ha="center", va="center")
        if s.rejected_us:
            verdicts = ", ".join(f"{v} {n}" for v, n in sorted(s.rejected_by_verdict.items()))
            ax.scatter([(t - origin_us) / 1e6 for t in s.rejected_us], [0.0] * len(s.rejected_us),
                       transform=ax.get_xaxis_transform(), marker="|", s=60, color="tab:red", clip_on=False,
                       label=f"{len(s.rejected_us)} frames rejected by E2E, not plotted ({verdicts})")
        ax.legend(loc="upper right", fontsize=7)
    axes[-1, 0].set_xlabel("time after the log's first frame (s)", fontsize=8)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    try:
        figure.savefig(out, dpi=DPI, format="png")
    except OSError as e:
        raise PlotError(f"cannot write {out}: {e.strerror}", EXIT_RUNTIME) from e
    finally:
        plt.close(figure)
    return width_px, height_px


def signal_names(arguments: list[str] | None) -> list[str]:
    if not arguments:
        return list(DEFAULT_SIGNALS)
    names: list[str] = []
    for argument in arguments:
        for name in argument.split(","):
            if not name.strip():
                raise PlotError(f"--signal {argument!r}: an empty signal name", EXIT_USAGE)
            if name.strip() not in names:
                names.append(name.strip())
    return names


def main() -> int:
    parser = argparse.ArgumentParser(prog="tools/trace plot", description=__doc__.split("\n\n")[0],
                                     epilog="\n\n".join(__doc__.split("\n\n")[2:]),
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("log", metavar="LOG", help="a bus log in the candump log format (a file)")
    parser.add_argument("--signal", action="append", metavar="NAME", help="a DBC signal (repeat, or comma separate)")
    parser.add_argument("-o", "--out", required=True, metavar="PNG", help="the figure to write")
    parser.add_argument("--width-px", type=int, default=1200, metavar="W", help="the PNG's width (default 1200)")
    parser.add_argument("--title", help="the figure's title (default: the log's file name)")
    parser.add_argument("--tool", default=default_tool(), help="excavator-trace (default: $EXCAVATOR_TRACE)")
    args = parser.parse_args()
    try:
        if args.log == "-":
            raise PlotError("plot needs LOG as a file (it is read twice), not standard input", EXIT_USAGE)
        if not 400 <= args.width_px <= 6000:
            raise PlotError(f"--width-px must be 400..6000 (got {args.width_px})", EXIT_USAGE)
        names = signal_names(args.signal)
        series = read_series(args.tool, args.log, names)
        origin_us = first_frame_us(args.tool, args.log)
        if origin_us is None:
            raise PlotError(f"{args.log}: the log holds no frame", EXIT_USAGE)
        width, height = draw(series, origin_us, args.out, args.width_px, args.title or os.path.basename(args.log))
    except PlotError as e:
        print(f"tools/trace plot: {e}", file=sys.stderr)
        return e.code
    print(f"{args.out}: {width}x{height} px, {len(series)} subplots")
    for s in series:
        print(f"  {s.title()}: {len(s.values)} frames plotted, {len(s.rejected_us)} rejected by E2E (marked)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
