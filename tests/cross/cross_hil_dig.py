#!/usr/bin/python3
"""The ARM controller in the loop: a lockstep dig over vcan0 with the cross-built
excavator-controller under qemu-user against the host's excavator-plant must equal the host's
own lockstep dig bit for bit.

    tools/vcan-sandbox -- cross_hil_dig.py --host-bin BUILD/bin --cross-bin CROSS/bin
                                           --arch aarch64|armhf --work DIR [--scenario NAME]

Both digs run through tools/hil/run-on-bus (the cross one with the bin directory of
tools/hil/cross-controller-bin), and excavator-hil-report (the host's) makes each summary.json.
Compared:
  bus.log       per CAN identifier, the sequence of payloads, E2E CRC and alive counter
                included (timestamps and the interleaving of different identifiers depend on
                the machine's speed; the payloads must not: even the status frames are sent per
                tick in lockstep, firmware/app/dig_controller_app.cpp and
                plant_sim/plant_node.cpp). The plant's start-up status frame is left out: the
                bus recorder starts at the same moment and catches it or not.
  summary.json  ||e_i||2/N, the largest errors, the soil volume, the forces: equal as numbers;
                trajectory.csv byte for byte
  machine       summary.json's controller_machine: the host's uname machine vs the ARM one
The one wall-clock step of a lockstep dig is its start: the controller repeats SYNC(0) every
runtime.lockstep_reply_timeout_s (0.2 s) until the plant answers. If the two digs needed a
different number of those (a loaded host), every later alive counter differs; that is said,
and both digs are run again, three attempts at most.
Exit codes: 0 equal; 1 they differ; 2 bad arguments or a dig failed.
"""
import argparse
import collections
import json
import os
import platform
import subprocess
import sys

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_ON_BUS = os.path.join(ROOT, "tools", "hil", "run-on-bus")
CROSS_BIN_DIR = os.path.join(ROOT, "tools", "hil", "cross-controller-bin")
# uname(2)'s machine for a process of each architecture (qemu-user reports the guest's).
MACHINE = {"aarch64": "aarch64", "armhf": "armv7l"}
SYNC_ID = "080"
PLANT_STATUS_ID = "711"
ATTEMPTS = 3
SUMMARY_NUMBERS = ("error_norm_over_n_rad", "max_abs_error_rad", "max_tip_error_m", "soil_volume_m3",
                   "max_abs_cylinder_force_N")


class Failed(Exception):
    pass


def dig(bin_dir, out, scenario):
    status = subprocess.call([RUN_ON_BUS, bin_dir, out, "lockstep", scenario], stderr=subprocess.DEVNULL)
    if status != 0:
        raise Failed(f"run-on-bus {bin_dir} lockstep {scenario}: exit {status} (see {out}/controller.out)")
    status = subprocess.call([os.path.join(bin_dir, "excavator-hil-report"), "--run", out, "--mode", "lockstep",
                              "--scenario", scenario, "--quiet"])
    if status != 0:
        raise Failed(f"excavator-hil-report --run {out}: exit {status}")


def payload_streams(bus_log):
    """Payloads per identifier, in order; without the plant's start-up status frame (its first
    PlantStatus, alive counter 0 and state boot, sent when it starts: a race with the bus
    recorder, which starts at the same moment and may or may not catch it; nothing of it
    depends on the controller)."""
    streams = collections.defaultdict(list)
    with open(bus_log) as f:
        for line in f:
            identifier, _, data = line.split()[2].partition("#")
            streams[identifier].append(data)
    plant_status = streams.get(PLANT_STATUS_ID, [])
    if plant_status and plant_status[0][2:4] == "00":  # byte 1: counter (bits 8-11), state (12-15)
        del plant_status[0]
    return streams


def start_handshakes(streams):
    """SYNC frames with tick 0 (payload bytes 2..5, little endian): the start-up handshake."""
    return sum(1 for payload in streams.get(SYNC_ID, []) if payload[4:12] == "00000000")


def compare_bus(host_log, cross_log):
    """(failures, handshakes differ)."""
    failures = []
    host, cross = payload_streams(host_log), payload_streams(cross_log)
    for identifier in sorted(set(host) | set(cross)):
        h, c = host.get(identifier, []), cross.get(identifier, [])
        first = next((k for k, (a, b) in enumerate(zip(h, c)) if a != b), None)
        same = len(h) == len(c) and first is None
        print(f"  {identifier}: {len(h)} host / {len(c)} cross frames, payloads "
              f"{'identical' if same else 'DIFFER' + (f' from frame {first}' if first is not None else ' in number')}")
        if not same:
            failures.append(f"CAN ID {identifier}: the payload streams differ"
                            + (f" from frame {first}: {h[first]} vs {c[first]}" if first is not None else
                               f" in length ({len(h)} vs {len(c)})"))
    handshakes = (start_handshakes(host), start_handshakes(cross))
    if handshakes[0] != handshakes[1]:
        print(f"  the start-up handshake took {handshakes[0]} SYNC(0) on the host, {handshakes[1]} on the "
              f"cross run (the plant answered late)")
    return failures, handshakes[0] != handshakes[1]


def compare_summary(host_dir, cross_dir, arch):
    failures = []
    with open(os.path.join(host_dir, "summary.json")) as f:
        host_text = f.read()
    with open(os.path.join(cross_dir, "summary.json")) as f:
        cross_text = f.read()
    host, cross = json.loads(host_text), json.loads(cross_text)
    for key in SUMMARY_NUMBERS:
        equal = host[key] == cross[key]
        print(f"  {key}: host {host[key]}, cross {cross[key]}: {'equal' if equal else 'DIFFER'}")
        if not equal:
            failures.append(f"summary.json {key}: {host[key]} vs {cross[key]}")
    for name in ("trajectory.csv",):
        with open(os.path.join(host_dir, name), "rb") as a, open(os.path.join(cross_dir, name), "rb") as b:
            if a.read() != b.read():
                failures.append(f"{name} differs")
            else:
                print(f"  {name}: byte for byte equal")
    for who, summary, expected in (("host", host, platform.machine()), ("cross", cross, MACHINE[arch])):
        machine = summary.get("controller_machine")
        print(f"  controller_machine ({who}): {machine!r}, expected {expected!r}")
        if machine != expected:
            failures.append(f"summary.json controller_machine of the {who} dig is {machine!r}, not {expected!r}")
    return failures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--host-bin", required=True)
    parser.add_argument("--cross-bin", required=True)
    parser.add_argument("--arch", choices=sorted(MACHINE), required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--scenario", default="homogeneous", choices=("homogeneous", "bilayered", "free"))
    args = parser.parse_args()
    host_bin = os.path.realpath(args.host_bin)
    work = os.path.realpath(args.work)
    os.makedirs(work, exist_ok=True)
    cross_bin_dir = os.path.join(work, f"{args.arch}-bin")
    try:
        if subprocess.call([CROSS_BIN_DIR, args.arch, host_bin, args.cross_bin, cross_bin_dir]) != 0:
            raise Failed("tools/hil/cross-controller-bin failed")
        host_dir, cross_dir = os.path.join(work, "host"), os.path.join(work, args.arch)
        for attempt in range(1, ATTEMPTS + 1):
            print(f"== lockstep {args.scenario} dig, host controller ({host_bin})")
            dig(host_bin, host_dir, args.scenario)
            print(f"== lockstep {args.scenario} dig, {args.arch} controller under qemu ({args.cross_bin})")
            dig(cross_bin_dir, cross_dir, args.scenario)
            print("== bus.log, per CAN identifier")
            failures, handshakes_differ = compare_bus(os.path.join(host_dir, "bus.log"), os.path.join(cross_dir, "bus.log"))
            if not (failures and handshakes_differ) or attempt == ATTEMPTS:
                break
            print(f"== attempt {attempt} of {ATTEMPTS}: the start-up handshakes differ, both digs again")
    except Failed as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print("== summary.json and trajectory.csv")
    failures += compare_summary(host_dir, cross_dir, args.arch)
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print(f"PASSED: the {args.arch} controller's lockstep dig over the bus equals the host's bit for bit")
    return 0


if __name__ == "__main__":
    sys.exit(main())
