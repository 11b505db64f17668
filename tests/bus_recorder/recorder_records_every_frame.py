#!/usr/bin/python3
"""excavator-bus-recorder records every kind of frame on the bus, as candump -L does.

Runs inside tools/vcan-sandbox (vcan0 up, root in user-mode Linux). vcan0 is switched to the
CAN FD MTU, then can-utils' cansend puts a mix on the bus: standard and extended data frames,
remote requests with and without a length, the largest 29-bit identifier, an 8-byte frame, an
empty one and CAN FD frames (with and without bit-rate switch). candump -L -r 16777216 (a
large receive buffer: inside the sandbox a plain candump loses frames of a fast sender)
records the same bus beside the recorder. Checked: the recorder's log has the same lines as
candump's, byte for byte apart from the timestamps; its frame count equals what vcan0 says
it received (statistics/rx_packets); its summary line says so; and its exit status is 0.

Usage: recorder_records_every_frame.py --bin BIN_DIR --work DIR
"""
import argparse
import os
import re
import signal
import subprocess
import sys
import time

IFACE = os.environ.get("VCAN_SANDBOX_IFACE", "vcan0")
# What cansend sends (its syntax) and what candump -L logs for it.
FRAMES = [
    ("123#DEADBEEF", "123#DEADBEEF"),
    ("123#R", "123#R"),
    ("123#R5", "123#R5"),
    ("12345678#DEADBEEF", "12345678#DEADBEEF"),
    ("1FFFFFFF#00", "1FFFFFFF#00"),
    ("7FF#", "7FF#"),
    ("000#0011223344556677", "000#0011223344556677"),
    # CAN FD: 11 bytes are padded to the FD length 12, and the kernel (6.x) marks every FD
    # frame with CANFD_FDF (flag 4) beside the bit-rate switch (flag 1).
    ("181##1112233445566778899AABB", "181##5112233445566778899AABB00"),
    ("1ABCDEF0##0CAFE", "1ABCDEF0##4CAFE"),
]
LINE = re.compile(r"^\((\d+\.\d{6})\) (\S+) (\S+)$")


def fail(message):
    print(f"FAIL: {message}", file=sys.stderr)
    sys.exit(1)


def run(*command):
    subprocess.run(command, check=True)


def rx_packets():
    with open(f"/sys/class/net/{IFACE}/statistics/rx_packets") as f:
        return int(f.read())


def frames_of(path):
    """The frame column of each line of a candump log, checking the line's shape."""
    out = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            match = LINE.match(line.rstrip("\n"))
            if not match:
                fail(f"{path}:{number}: not a candump -L line: {line!r}")
            if match.group(2) != IFACE:
                fail(f"{path}:{number}: interface {match.group(2)!r}, expected {IFACE!r}")
            out.append(match.group(3))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    recorder_log = os.path.join(args.work, "recorder.log")
    candump_log = os.path.join(args.work, "candump.log")

    run("ip", "link", "set", IFACE, "down")
    run("ip", "link", "set", IFACE, "mtu", "72")  # CAN FD frames on vcan0
    run("ip", "link", "set", IFACE, "up")

    before = rx_packets()
    recorder = subprocess.Popen([os.path.join(args.bin, "excavator-bus-recorder"), "--can", IFACE, "--out",
                                 recorder_log, "--period-ms", "5"], stderr=subprocess.PIPE, text=True)
    with open(candump_log, "w") as out:
        candump = subprocess.Popen(["candump", "-L", "-r", "16777216", IFACE], stdout=out)
        time.sleep(0.5)  # both sockets bound before the first frame
        for sent, _ in FRAMES:
            run("cansend", IFACE, sent)
        time.sleep(0.3)
        candump.send_signal(signal.SIGINT)
        candump.wait()
    recorder.send_signal(signal.SIGINT)
    _, summary = recorder.communicate(timeout=30)
    after = rx_packets()
    print(summary.strip())
    if recorder.returncode != 0:
        fail(f"the recorder exited {recorder.returncode}: {summary.strip()}")

    expected = [logged for _, logged in FRAMES]
    got = frames_of(recorder_log)
    reference = frames_of(candump_log)
    if reference != expected:
        fail(f"candump logged {reference}, expected {expected} (the test's own table is wrong?)")
    if got != reference:
        fail(f"the recorder logged {got}, candump -L logged {reference}")
    received = after - before
    if received != len(FRAMES):
        fail(f"{IFACE} counted {received} received frames, {len(FRAMES)} were sent")
    if f"{len(got)} frames recorded" not in summary or f"{IFACE} received {received}" not in summary:
        fail(f"the recorder's summary does not say {len(got)} frames and {IFACE} received {received}: {summary!r}")
    print(f"ok: {len(got)} frames of every kind, equal to candump -L and to {IFACE}'s rx_packets")


if __name__ == "__main__":
    main()
