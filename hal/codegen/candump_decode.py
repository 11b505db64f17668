#!/usr/bin/env python3
"""candump_decode.py: a can-utils candump log read with the bus protocol's DBC.

Prints every frame of LOG ("(1700000000.000000) vcan0 100#58A58661793E1900" lines, as
`candump -l` and tools/dig write them) with its message name, alive counter, E2E verdict and
signals in physical units:

  (1700000000.000000) vcan0 100 CylinderCommand ctr=5 e2e=ok BoomForceSetpoint=100000 N ...

The E2E verdict is judged per ID as hal/protocol's E2eReceiver does with max_delta_counter 1 and
no timeout: initial, ok, repeated, wrong_sequence(+N lost), bad_crc, wrong_length. A value
outside its DBC limits (or an enum value without VAL_ entry) is marked "!out_of_range"; IDs the
DBC does not know are "foreign". Standard library only; the DBC is read by dbc_codegen.py's
parser, so anything it refuses is refused here too.

Usage: candump_decode.py DBC [LOG|-] [--id ID]... [--summary] [--bus-load] [--quiet]
  --summary   per message: frames, mean period, E2E outcomes, out-of-range frames
  --bus-load  measured load at the DBC's bit rate over the log's time span, with the exact
              stuff bits of every frame (and the worst case the protocol budget assumes)
  --quiet     no per-frame lines (with --summary or --bus-load)
Exit codes: 0 done; 2 bad DBC, log line or option.
"""
from __future__ import annotations

import argparse
import re
import sys
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from fractions import Fraction
from pathlib import Path
from typing import Iterable, TextIO

sys.path.insert(0, str(Path(__file__).resolve().parent))
import dbc_codegen  # noqa: E402  (sibling module: the DBC parser and validator)

CAN_ERR_FLAG = 0x20000000
CAN_EFF_FLAG = 0x80000000
LINE_RE = re.compile(r"^\((?P<time>\d+(?:\.\d+)?)\)\s+(?P<iface>\S+)\s+"
                     r"(?P<id>[0-9A-Fa-f]{1,8})#(?P<data>[0-9A-Fa-f]*)\s*$")


# --------------------------------------------------------------------------------------------
# One frame

@dataclass(frozen=True)
class LogFrame:
    time_s: Fraction
    time_text: str
    iface: str
    can_id: int
    extended: bool  # 8 hex digits: extended ID or error frame (flags in the top bits)
    data: bytes


def parse_line(line: str, where: str) -> LogFrame:
    match = LINE_RE.match(line)
    if match is None or len(match.group("data")) % 2:
        raise ValueError(f"{where}: error: not a candump log line: {line.rstrip()!r}")
    raw_id = int(match.group("id"), 16)
    data = bytes.fromhex(match.group("data"))
    if len(data) > 8:
        raise ValueError(f"{where}: error: more than 8 data bytes (CAN FD is not supported)")
    return LogFrame(Fraction(match.group("time")), match.group("time"), match.group("iface"),
                    raw_id, len(match.group("id")) == 8, data)


def raw_value(sig: dbc_codegen.Signal, data: bytes) -> int:
    """The signal's raw field value, sign-extended, read bit by bit along the DBC numbering."""
    bits = sig.frame_bits()  # Intel: LSB first; Motorola: MSB first
    if not sig.little_endian:
        bits = list(reversed(bits))
    value = 0
    for k, bit in enumerate(bits):
        if bit // 8 < len(data) and (data[bit // 8] >> (bit % 8)) & 1:
            value |= 1 << k
    if sig.signed and value & (1 << (sig.length - 1)):
        value -= 1 << sig.length
    return value


def e2e_crc(data_id: int, data: bytes) -> int:
    """AUTOSAR profile 1 CRC as in hal/protocol/e2e_frame.hpp: register 0x00, polynomial 0x1D,
    over data ID low byte, high byte and data[1:], no final XOR."""
    reg = 0
    for byte in bytes((data_id & 0xFF, data_id >> 8)) + data[1:]:
        reg ^= byte
        for _ in range(8):
            reg = ((reg << 1) ^ 0x1D) & 0xFF if reg & 0x80 else (reg << 1) & 0xFF
    return reg


def physical_text(sig: dbc_codegen.Signal, raw: int) -> str:
    if sig.values:
        return f"{sig.values.get(raw, 'unlisted')}({raw})"
    value = raw * sig.scale + sig.offset
    places = 0
    while (sig.scale * 10 ** places).denominator != 1 and places < 12:
        places += 1
    text = f"{float(value):.{places}f}"
    return f"{text} {sig.unit}" if sig.unit else text


# --------------------------------------------------------------------------------------------
# E2E sequence judgement, per ID

@dataclass
class SequenceState:
    last_counter: int | None = None


def judge(msg: dbc_codegen.Message, data_id: int, data: bytes, state: SequenceState) -> str:
    if len(data) != msg.dlc:
        return "wrong_length"
    if data[0] != e2e_crc(data_id, data):
        return "bad_crc"
    counter = data[1] & 0x0F
    if state.last_counter is None:
        state.last_counter = counter
        return "initial"
    delta = (counter - state.last_counter) % 16
    if delta == 0:
        return "repeated"
    state.last_counter = counter
    return "ok" if delta == 1 else f"wrong_sequence(+{delta - 1} lost)"


# --------------------------------------------------------------------------------------------
# Exact bit count of a classical base frame on the wire

def can_crc15(bits: Iterable[int]) -> int:
    reg = 0
    for bit in bits:
        top = ((reg >> 14) & 1) ^ bit
        reg = (reg << 1) & 0x7FFF
        if top:
            reg ^= 0x4599
    return reg


def wire_bits(can_id: int, data: bytes) -> int:
    """Bits of one 11-bit data frame including its actual stuff bits and the 3-bit intermission."""
    fields = [0]                                             # SOF
    fields += [(can_id >> (10 - i)) & 1 for i in range(11)]  # identifier, MSB first
    fields += [0, 0, 0]                                      # RTR, IDE, r0
    fields += [(len(data) >> (3 - i)) & 1 for i in range(4)]  # DLC
    for byte in data:
        fields += [(byte >> (7 - i)) & 1 for i in range(8)]
    crc = can_crc15(fields)
    fields += [(crc >> (14 - i)) & 1 for i in range(15)]
    stuff = 0
    run_bit, run_length = None, 0
    for bit in fields:
        if bit == run_bit:
            run_length += 1
        else:
            run_bit, run_length = bit, 1
        if run_length == 5:  # a complementary stuff bit follows and starts the next run
            stuff += 1
            run_bit, run_length = 1 - bit, 1
    return len(fields) + stuff + 1 + 2 + 7 + 3  # CRC delimiter, ACK slot+delimiter, EOF, IFS


# --------------------------------------------------------------------------------------------

@dataclass
class MessageStats:
    frames: int = 0
    first_s: Fraction | None = None
    last_s: Fraction | None = None
    outcomes: Counter = field(default_factory=Counter)
    out_of_range: int = 0
    bits: int = 0
    worst_bits: int = 0


def decode(net: dbc_codegen.Network, lines: Iterable[str], source: str, only: set[int],
           out: TextIO, quiet: bool) -> tuple[dict[str, MessageStats], list[Fraction]]:
    by_id = {m.can_id: m for m in net.messages}
    states: dict[int, SequenceState] = defaultdict(SequenceState)
    stats: dict[str, MessageStats] = defaultdict(MessageStats)
    span: list[Fraction] = []
    for number, line in enumerate(lines, start=1):
        if not line.strip():
            continue
        frame = parse_line(line, f"{source}:{number}")
        span = [span[0] if span else frame.time_s, frame.time_s]
        head = f"({frame.time_text}) {frame.iface}"
        if frame.extended:
            kind = "error frame" if frame.can_id & CAN_ERR_FLAG else "extended ID"
            name = "error" if frame.can_id & CAN_ERR_FLAG else "foreign"
            stats[name].frames += 1
            if not quiet and not only:
                print(f"{head} {frame.can_id:08X} {kind} {frame.data.hex().upper()}", file=out)
            continue
        if only and frame.can_id not in only:
            continue
        msg = by_id.get(frame.can_id)
        bits = wire_bits(frame.can_id, frame.data)
        worst_bits = (dbc_codegen.nominal_bits(len(frame.data)) +
                      dbc_codegen.worst_stuff_bits(len(frame.data)))
        if msg is None:
            stats["foreign"].frames += 1
            stats["foreign"].bits += bits
            stats["foreign"].worst_bits += worst_bits
            if not quiet:
                print(f"{head} {frame.can_id:03X} foreign {frame.data.hex().upper()}", file=out)
            continue
        s = stats[msg.name]
        s.frames += 1
        s.bits += bits
        s.worst_bits += worst_bits
        s.first_s = frame.time_s if s.first_s is None else s.first_s
        s.last_s = frame.time_s
        verdict = judge(msg, int(net.attribute(msg, "E2EDataID")), frame.data, states[msg.can_id])
        s.outcomes[verdict.split("(")[0]] += 1
        parts = [f"{head} {frame.can_id:03X} {msg.name}"]
        if len(frame.data) >= 2:
            parts.append(f"ctr={frame.data[1] & 0x0F}")
        parts.append(f"e2e={verdict}")
        if verdict != "wrong_length":
            flagged = False
            for sig in msg.payload_signals:
                raw = raw_value(sig, frame.data)
                bad = not sig.raw_min <= raw <= sig.raw_max or (sig.values and raw not in sig.values)
                flagged = flagged or bool(bad)
                parts.append(f"{sig.name}={physical_text(sig, raw)}"
                             + (" !out_of_range" if bad else ""))
            s.out_of_range += flagged
        if not quiet:
            print(" ".join(parts), file=out)
    return stats, span


def print_summary(net: dbc_codegen.Network, stats: dict[str, MessageStats], out: TextIO) -> None:
    print("summary:", file=out)
    for msg in net.messages:
        s = stats.get(msg.name)
        if not s or not s.frames:
            continue
        period = ""
        if s.frames > 1:
            mean_ms = (s.last_s - s.first_s) * 1000 / (s.frames - 1)
            period = (f", mean period {float(mean_ms):.3f} ms "
                      f"(DBC {net.attribute(msg, 'GenMsgCycleTime')} ms)")
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(s.outcomes.items()))
        print(f"  {msg.can_id:03X} {msg.name}: frames {s.frames}{period}; {outcomes}; "
              f"out of range {s.out_of_range}", file=out)
    for name in ("foreign", "error"):
        if stats.get(name) and stats[name].frames:
            print(f"  {name}: frames {stats[name].frames}", file=out)


def print_bus_load(net: dbc_codegen.Network, stats: dict[str, MessageStats], span: list[Fraction],
                   out: TextIO) -> None:
    bitrate = int(net.network_attribute("Baudrate") or 1_000_000)
    if len(span) < 2 or span[1] <= span[0]:
        print("bus load: the log spans no time", file=out)
        return
    seconds = span[1] - span[0]
    total = sum(s.bits for s in stats.values())
    worst = sum(s.worst_bits for s in stats.values())
    print(f"bus load over {float(seconds):.3f} s at {bitrate} bit/s:", file=out)
    for name, s in sorted(stats.items()):
        if s.bits:
            print(f"  {name:<18} {float(s.frames / seconds):8.1f} frames/s "
                  f"{float(s.bits * 100 / (seconds * bitrate)):6.2f} %", file=out)
    print(f"  total: {float(total * 100 / (seconds * bitrate)):.2f} % with the frames' actual stuff "
          f"bits ({float(worst * 100 / (seconds * bitrate)):.2f} % with worst-case stuffing)",
          file=out)


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("dbc", type=Path)
    parser.add_argument("log", nargs="?", default="-", help="candump log file, - for stdin")
    parser.add_argument("--id", action="append", default=[], help="only this CAN ID (hex)")
    parser.add_argument("--summary", action="store_true")
    parser.add_argument("--bus-load", action="store_true")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    try:
        only = {int(text, 16) for text in args.id}
    except ValueError:
        parser.error(f"--id takes hexadecimal CAN IDs, got {args.id}")
    try:
        net = dbc_codegen.parse_dbc(args.dbc)
    except (dbc_codegen.DbcError, OSError) as error:
        print(error, file=sys.stderr)
        return 2
    try:
        if args.log == "-":
            stats, span = decode(net, sys.stdin, "<stdin>", only, sys.stdout, args.quiet)
        else:
            with open(args.log, encoding="utf-8") as log:
                stats, span = decode(net, log, args.log, only, sys.stdout, args.quiet)
    except (ValueError, OSError) as error:
        print(error, file=sys.stderr)
        return 2
    if args.summary:
        print_summary(net, stats, sys.stdout)
    if args.bus_load:
        print_bus_load(net, stats, span, sys.stdout)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BrokenPipeError:  # e.g. piped into head
        sys.exit(0)
