#!/usr/bin/python3
"""A golden trace on a real SocketCAN bus, with can-utils on one side and excavator-trace on
the other. Runs inside tools/vcan-sandbox (vcan0 up; one boot for every part below).

1. `excavator-trace monitor --can vcan9` (no such interface) exits 2 naming the interface and
   tools/vcan-sandbox.
2. can-utils' `canplayer` plays tests/traces/lockstep-homogeneous (decompressed, interface
   mapping vcan0=vcan0) onto vcan0 while can-utils' `candump -l -r 16777216 -n FRAMES` records
   it (a large receive buffer: inside the sandbox a plain candump loses frames of a fast sender;
   -n: it ends by itself once it has read as many frames as the trace holds) and
   `excavator-trace monitor` watches it until SIGINT, sent once a table counts every frame:
   - candump's recording holds every frame of the trace, its message streams are equal to the
     trace's (`excavator-trace diff`), and replayed into the controller
     (`excavator-trace replay --node controller`) no frame differs;
   - the monitor ends with exit 0 on SIGINT; its last table has every DBC message, per message
     as many frames as the trace holds and the E2E counts `excavator-trace stats --json` gives
     for the trace; the last values of the joint angles and of a force set-point are the ones
     this script decodes by hand from the trace's last frames (bit positions and scales of
     hal/excavator.dbc, written out below), at the DBC's resolution.
3. The trace's CylinderCommand and status frames alone (about 120 frames per second, a pace
   canplayer keeps under user-mode Linux, where it falls behind the whole dig's 3700: that took
   it 3.4 to 10 s instead of 2.5 s, with the host's load) are played while `monitor --duration 3.5 --interval 0.5` runs:
   the rates of the snapshots inside the playback are near the DBC's cycle times (0x100:
   100 Hz within 30 %, 0x710 and 0x711: 10 Hz within 50 %), and the monitor ends by itself
   with exit 0.

Usage: bus_tools_in_sandbox.py --trace-tool EXCAVATOR_TRACE --golden TRACE.log.xz --work DIR
"""
import argparse
import glob
import json
import lzma
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import time

IFACE = os.environ.get("VCAN_SANDBOX_IFACE", "vcan0")
HEADER = re.compile(r"^(?P<iface>\S+) at (?P<t>[0-9.]+) s: (?P<frames>\d+) frames, ")
MESSAGE_IDS = {"0x080": "Sync", "0x100": "CylinderCommand", "0x181": "EncoderBoomArm", "0x182": "EncoderBucket",
               "0x183": "BucketForce", "0x710": "ControllerStatus", "0x711": "PlantStatus"}


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)
    print("  ok:", message)


def snapshots(text):
    """The monitor's tables: a list of (header match, {(id, signal): row dict})."""
    tables = []
    columns = None
    for line in text.splitlines():
        header = HEADER.match(line)
        if header:
            tables.append((header, {}))
            columns = None
            continue
        fields = line.split()
        if not fields or not tables:
            continue
        if fields[0] == "id":
            columns = fields
            continue
        if columns is None or len(fields) != len(columns):
            raise Failure(f"a monitor row with {len(fields)} fields under the columns {columns}: {line!r}")
        row = dict(zip(columns, fields))
        tables[-1][1][(row["id"], row["signal"])] = row
    return tables


def field(data, start_bit, length, signed):
    """A little-endian (Intel, @1) DBC field of the payload DATA, by hand."""
    raw = (int.from_bytes(data, "little") >> start_bit) & ((1 << length) - 1)
    if signed and raw >> (length - 1):
        raw -= 1 << length
    return raw


def last_frames(log):
    """The last payload of each identifier in the log, and the frame count per identifier."""
    last, counts = {}, {}
    with open(log) as f:
        for line in f:
            ident, data = line.split()[2].split("#")
            key = "0x" + ident
            last[key] = bytes.fromhex(data)
            counts[key] = counts.get(key, 0) + 1
    return last, counts


def hand_decoded(last):
    """Signal values of the last frames, from hal/excavator.dbc's layout (start|length@1±
    (scale, offset)), as the monitor prints them: at the resolution of the scale."""
    boom_arm, bucket, command = last["0x181"], last["0x182"], last["0x100"]
    return {
        ("0x181", "Theta2"): field(boom_arm, 12, 18, True) * 1e-5,           # 12|18@1- (1E-005,0)
        ("0x181", "Theta3"): field(boom_arm, 30, 18, False) * 1e-5 - 2.86,   # 30|18@1+ (1E-005,-2.86)
        ("0x182", "Theta4"): field(bucket, 12, 19, False) * 1e-5 - 3.75,     # 12|19@1+ (1E-005,-3.75)
        ("0x100", "BoomForceSetpoint"): field(command, 12, 17, True) * 16.0,  # 12|17@1- (16,0)
    }


def run(*command, **kwargs):
    return subprocess.run(command, capture_output=True, text=True, check=False, **kwargs)


def part_missing_interface(args):
    print("1. a missing interface")
    result = run(args.trace_tool, "monitor", "--can", "vcan9", "--duration", "1")
    check(result.returncode == 2, f"monitor --can vcan9 exits 2 (got {result.returncode}: {result.stderr.strip()})")
    check("vcan9: no such CAN interface" in result.stderr and "tools/vcan-sandbox" in result.stderr,
          f"the message names vcan9 and tools/vcan-sandbox: {result.stderr.strip()}")


def wait_for_table_with(path, frames, timeout_s):
    """Waits until the monitor's output at PATH has a table that counts FRAMES frames."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        with open(path) as f:
            if any(int(header["frames"]) >= frames for header, _ in snapshots(f.read())):
                return True
        time.sleep(0.2)
    return False


def part_whole_dig(args, trace):
    print("2. the whole dig: canplayer -> vcan0 -> candump -l and excavator-trace monitor")
    last, counts = last_frames(trace)
    total = sum(counts.values())
    record_dir = os.path.join(args.work, "candump")
    os.makedirs(record_dir)
    # candump ends by itself after the trace's frames (-n): under user-mode Linux it reads slower
    # than canplayer sends, and on SIGINT it would exit at once, leaving what its socket still
    # holds unread. A frame lost on the bus shows as a candump that does not end.
    candump = subprocess.Popen(["candump", "-l", "-r", "16777216", "-n", str(total), IFACE], cwd=record_dir,
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    monitor_out = os.path.join(args.work, "monitor-dig.txt")
    with open(monitor_out, "w") as out:
        monitor = subprocess.Popen([args.trace_tool, "monitor", "--can", IFACE, "--interval", "1"], stdout=out,
                                   stderr=subprocess.PIPE, text=True)
        time.sleep(0.5)  # both sockets bound before the first frame
        started = time.monotonic()
        player = run("canplayer", "-I", trace, f"{IFACE}={IFACE}")
        print(f"  canplayer played the dig in {time.monotonic() - started:.1f} s")
        try:
            _, candump_errors = candump.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            candump.send_signal(signal.SIGINT)
            _, candump_errors = candump.communicate(timeout=30)
        # SIGINT once the monitor has shown every frame, so the stop is the only thing tested.
        monitor_saw_all = wait_for_table_with(monitor_out, total, 30)
        monitor.send_signal(signal.SIGINT)
        _, monitor_errors = monitor.communicate(timeout=30)
    check(player.returncode == 0, f"canplayer exits 0 ({player.stderr.strip()})")
    check(monitor_saw_all, f"within 30 s after the playback a monitor table counts all {total} frames")
    check(monitor.returncode == 0, f"the monitor ends on SIGINT with exit 0 (got {monitor.returncode}: "
                                   f"{monitor_errors.strip()})")
    recordings = glob.glob(os.path.join(record_dir, "candump-*.log"))
    check(len(recordings) == 1, f"candump -l wrote one log ({recordings}; {candump_errors.strip()})")
    recording = recordings[0]

    with open(recording) as f:
        recorded = sum(1 for line in f if line.strip())
    check(recorded == total, f"candump recorded every frame ({recorded} of {total})")
    diff = run(args.trace_tool, "diff", trace, recording)
    check(diff.returncode == 0, f"excavator-trace diff: every message stream as in the trace ({diff.stdout.strip()})")
    replay_dir = os.path.join(args.work, "replay")
    replay = run(args.trace_tool, "replay", recording, "--node", "controller", "--scenario", "homogeneous",
                 "--out", replay_dir)
    print(replay.stdout, end="")
    check(replay.returncode == 0, f"candump's recording replays into the controller with exit 0 "
                                  f"(got {replay.returncode}: {replay.stderr.strip()})")
    with open(os.path.join(replay_dir, "replay.json")) as f:
        report = json.load(f)
    controller_frames = sum(counts[i] for i in ("0x080", "0x100", "0x710"))
    check(report["mismatches"] == 0 and report["frames_compared"] == controller_frames,
          f"no mismatch in {report['frames_compared']} controller frames ({controller_frames} in the trace)")

    with open(monitor_out) as f:
        tables = snapshots(f.read())
    check(len(tables) >= 2, f"the monitor printed a table every second and one at the end ({len(tables)})")
    header, rows = tables[-1]
    check(int(header["frames"]) == total and header["iface"] == IFACE,
          f"its last table counts every frame of the trace on {IFACE} ({header.group(0)})")
    seen = {ident for ident, _ in rows}
    check(seen == set(MESSAGE_IDS), f"it shows every DBC message and nothing else ({sorted(seen)})")
    stats = json.loads(run(args.trace_tool, "stats", trace, "--json").stdout)["by_id"]
    for ident, name in MESSAGE_IDS.items():
        message_rows = [row for (i, _), row in rows.items() if i == ident]
        expected_counts = ",".join(f"{k}={v}" for k, v in stats[ident]["e2e"].items() if v)
        got = message_rows[0]
        check(all(r["message"] == name and r["frames"] == str(counts[ident]) for r in message_rows)
              and sorted(got["e2e_counts"].split(",")) == sorted(expected_counts.split(",")),
              f"{ident} {name}: {got['frames']} frames, E2E {got['e2e_counts']} (the trace: {counts[ident]}, "
              f"stats --json: {expected_counts})")
    for (ident, name), value in hand_decoded(last).items():
        shown = rows[(ident, name)]["value"]
        check(abs(float(shown) - value) < 1e-9 * max(1.0, abs(value)),
              f"{ident} {name}: the last value {shown} {rows[(ident, name)]['unit']} is the hand-decoded {value:.5f}")


def part_rates(args, trace):
    print("3. rates: the trace's commands and status frames while monitor --duration runs")
    subset = os.path.join(args.work, "commands-and-status.log")
    with open(trace) as f, open(subset, "w") as out:
        out.writelines(line for line in f if line.split()[2][:3] in ("100", "710", "711"))
    monitor_out = os.path.join(args.work, "monitor-rates.txt")
    with open(monitor_out, "w") as out:
        monitor = subprocess.Popen([args.trace_tool, "monitor", "--can", IFACE, "--duration", "3.5", "--interval",
                                    "0.5"], stdout=out, stderr=subprocess.PIPE, text=True)
        time.sleep(0.3)
        player = run("canplayer", "-I", subset, f"{IFACE}={IFACE}")
        _, monitor_errors = monitor.communicate(timeout=30)
    check(player.returncode == 0, f"canplayer exits 0 ({player.stderr.strip()})")
    check(monitor.returncode == 0, f"monitor --duration ends by itself with exit 0 (got {monitor.returncode}: "
                                   f"{monitor_errors.strip()})")
    with open(monitor_out) as f:
        tables = snapshots(f.read())
    check(len(tables) >= 6, f"a table every 0.5 s for 3.5 s ({len(tables)})")
    for ident, dbc_hz, tolerance in (("0x100", 100.0, 0.3), ("0x710", 10.0, 0.5), ("0x711", 10.0, 0.5)):
        rates = [float(next(r for (i, _), r in rows.items() if i == ident)["rate_Hz"])
                 for _, rows in tables if any(i == ident for i, _ in rows)]
        # The first and the last table with the message cover the start and the end of the playback.
        inside = [rate for rate in rates if rate > 0][1:-1]
        check(len(inside) >= 2, f"{ident}: snapshots inside the playback ({rates})")
        median = statistics.median(inside)
        check(abs(median - dbc_hz) <= tolerance * dbc_hz,
              f"{ident}: {median:.1f} Hz during the playback, the DBC's {dbc_hz:.0f} Hz within "
              f"{tolerance * 100:.0f} % (per snapshot: {inside})")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--trace-tool", required=True, help="excavator-trace")
    parser.add_argument("--golden", required=True, help="tests/traces/lockstep-homogeneous.log.xz")
    parser.add_argument("--work", required=True, help="a scratch directory")
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    trace = os.path.join(args.work, os.path.basename(args.golden).removesuffix(".xz"))
    with lzma.open(args.golden, "rb") as packed, open(trace, "wb") as plain:
        shutil.copyfileobj(packed, plain)
    try:
        part_missing_interface(args)
        part_whole_dig(args, trace)
        part_rates(args, trace)
    except Failure as e:
        print("FAILED:", e)
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
