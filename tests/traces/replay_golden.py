#!/usr/bin/python3
"""Golden-trace regression tests: a dig recorded over vcan (tests/traces/*.log.xz, recorded by
tools/traces-regenerate) replayed into one node with `excavator-trace replay`, in virtual time
and without a bus, and compared frame for frame. Registered by tests/traces/CMakeLists.txt.

    replay_golden.py --tool excavator-trace --work DIR equal TRACE NODE SCENARIO
        every frame of NODE reproduced bit for bit (exit 0, replay.json mismatches 0)
    replay_golden.py --tool excavator-trace --work DIR status-counts TRACE plant SCENARIO
        a trace with a third node's frames replayed into the plant: every sensor frame bit for
        bit; the PlantStatus frames equal but for what the plant had counted when it sent them
        (RejectedFrames within 3, FaultCode: the last rejection of that drain), since the trace
        cannot show where the plant drained part of a SYNC burst (docs/TRACES.md)
    replay_golden.py --tool excavator-trace --work DIR realtime TRACE NODE SCENARIO
        a real-time trace: the replayed node ends its dig as the recorded one did; the plant's
        sensor frames bit for bit (its status frames carry the recorded overrun counts, which a
        replay does not reproduce); the controller's share of frames reproduced is printed and
        must stay above 50 % (docs/TRACES.md says why it is not 100 %)
    replay_golden.py --tool excavator-trace --work DIR changed-gain TRACE OVERLAY
        the controller with a changed gain (OVERLAY, a --config file) differs from the trace:
        exit 1, the first difference is a CylinderCommand, named and decoded on stdout and in
        replay.json, with at least one force signal that differs
    replay_golden.py --tool excavator-trace --work DIR bad-input TRACE
        a malformed line, a log of one node only and a log without SYNC or command frames are
        refused with exit 2, naming the file (and the line), and nothing is written
"""
import argparse
import json
import lzma
import os
import shutil
import subprocess
import sys


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)
    print("  ok:", message)


def unpacked(trace, work):
    """The trace, decompressed into WORK (Python's lzma: an independent reader of the .xz)."""
    path = os.path.join(work, os.path.basename(trace).removesuffix(".xz"))
    with lzma.open(trace, "rb") as packed, open(path, "wb") as plain:
        shutil.copyfileobj(packed, plain)
    return path


def replay(args, log, *options):
    result = subprocess.run([args.tool, "replay", log, *options], capture_output=True, text=True, check=False)
    print(result.stdout, end="")
    print(result.stderr, end="", file=sys.stderr)
    return result


def recorded_frames(log, ids):
    """Frames of the log with these identifiers, counted from the text (candump -L lines)."""
    with open(log) as f:
        return sum(1 for line in f if line.split()[2].split("#")[0] in ids)


def case_equal(args, trace, node, scenario):
    log = unpacked(trace, args.work)
    out = os.path.join(args.work, f"{node}")
    result = replay(args, log, "--node", node, "--scenario", scenario, "--out", out)
    check(result.returncode == 0, f"replay into the {node} exits 0 (got {result.returncode})")
    with open(os.path.join(out, "replay.json")) as f:
        report = json.load(f)
    check(report["mismatches"] == 0 and report["first_mismatch"] is None, "no frame differs")
    ids = {"controller": {"080", "100", "710"}, "plant": {"181", "182", "183", "711"}}[node]
    in_log = recorded_frames(log, ids)
    third = report["third_party_frames"]
    check(report["frames_compared"] == in_log - third,
          f"every frame of the {node} in the trace was compared ({report['frames_compared']} = {in_log} in the log"
          f" - {third} from a third node)")
    check(report["frames_compared"] > 2000, f"the whole dig ({report['frames_compared']} frames)")
    replayed = os.path.join(out, "replayed.log")
    diff = subprocess.run([args.tool, "diff", replayed, log, "--id", ",".join(sorted(ids))],
                          capture_output=True, text=True, check=False)
    if third == 0:
        check(diff.returncode == 0, f"excavator-trace diff: replayed.log equals the trace's {node} streams "
                                    f"({diff.stdout.strip().splitlines()[0] if diff.stdout else diff.stderr.strip()})")


SENSOR_IDS = ("0x181", "0x182", "0x183")


def decoded_rows(args, log, ids):
    """excavator-trace decode --csv rows (t, id, message, signal, value, unit) of these IDs."""
    result = subprocess.run([args.tool, "decode", log, "--csv", "--id", ids], capture_output=True, text=True,
                            check=True)
    return [line.split(",") for line in result.stdout.splitlines()[1:]]


def replay_report(args, log, node, scenario, out):
    result = replay(args, log, "--node", node, "--scenario", scenario, "--out", out)
    check(result.returncode in (0, 1), f"replay into the {node} runs (exit {result.returncode})")
    with open(os.path.join(out, "replay.json")) as f:
        return json.load(f)


def case_status_counts(args, trace, node, scenario):
    log = unpacked(trace, args.work)
    out = os.path.join(args.work, node)
    report = replay_report(args, log, node, scenario, out)
    for key in SENSOR_IDS:
        stream = report["streams"][key]
        check(stream["mismatches"] == 0 and stream["recorded"] == stream["replayed"] > 2000,
              f"{key}: all {stream['recorded']} sensor frames bit for bit")
    status = report["streams"]["0x711"]
    check(status["recorded"] == status["replayed"], f"0x711: as many status frames ({status['recorded']})")
    recorded = decoded_rows(args, log, "711")
    replayed = decoded_rows(args, os.path.join(out, "replayed.log"), "711")
    recorded = [r for r in recorded if r[3] not in ("e2e",)]
    replayed = [r for r in replayed if r[3] not in ("e2e",)]
    check(len(recorded) == len(replayed), "the status frames decode to as many signal values")
    others = [(a, b) for a, b in zip(recorded, replayed)
              if a[3] != b[3] or (a[3] not in ("RejectedFrames", "FaultCode") and a[4] != b[4])]
    check(not others, "every other signal of every status frame is equal" + (f" (first: {others[0]})" if others else ""))
    counts = [abs(int(a[4]) - int(b[4])) for a, b in zip(recorded, replayed) if a[3] == "RejectedFrames"]
    check(max(counts) <= 3 and counts[-1] == 0,
          f"RejectedFrames differ by at most {max(counts)} (<= 3) and not at the end")


def case_realtime(args, trace, node, scenario):
    log = unpacked(trace, args.work)
    out = os.path.join(args.work, node)
    report = replay_report(args, log, node, scenario, out)
    print(f"  note: {report['share_reproduced'] * 100:.2f} % of the {node}'s {report['frames_compared']} frames "
          f"reproduced bit for bit")
    check("safe_hold" not in report["node_run"], f"the replayed {node} ends its dig ({report['node_run']})")
    if node == "plant":
        for key in SENSOR_IDS:
            stream = report["streams"][key]
            check(stream["mismatches"] == 0 and stream["recorded"] == stream["replayed"] > 2000,
                  f"{key}: all {stream['recorded']} sensor frames bit for bit")
    else:
        check(report["share_reproduced"] > 0.5, "more than half of the controller's frames reproduced")


def case_changed_gain(args, trace, overlay):
    log = unpacked(trace, args.work)
    out = os.path.join(args.work, "changed-gain")
    result = replay(args, log, "--node", "controller", "--config", overlay, "--out", out)
    check(result.returncode == 1, f"replay with the changed gain exits 1 (got {result.returncode})")
    check("first difference: 0x100 CylinderCommand" in result.stdout,
          "the first difference printed is a CylinderCommand")
    with open(os.path.join(out, "replay.json")) as f:
        first = json.load(f)["first_mismatch"]
    check(first is not None and first["id"] == "0x100" and first["message"] == "CylinderCommand",
          f"replay.json's first_mismatch names 0x100 CylinderCommand ({first and first['id']})")
    forces = {name: pair for name, pair in first["signals"].items() if name not in ("alive_counter", "crc")}
    check(any(a != b for a, b in forces.values()),
          f"a force signal differs, recorded against replayed: {forces}")
    check(first["signals"]["alive_counter"][0] == first["signals"]["alive_counter"][1],
          "the alive counters agree: the same frame of the stream, with other values")


def case_bad_input(args, trace):
    log = unpacked(trace, args.work)
    with open(log) as f:
        lines = f.readlines()
    broken = os.path.join(args.work, "broken.log")
    with open(broken, "w") as f:
        f.writelines(lines[:99] + ["(1700000000.000000) vcan0 18Z#00\n"] + lines[99:])
    out = os.path.join(args.work, "broken-out")
    result = replay(args, broken, "--node", "controller", "--out", out)
    check(result.returncode == 2, f"a malformed line: exit 2 (got {result.returncode})")
    check(f"{broken}:100: column" in result.stderr, "the message names the file, the line (100) and the column")
    check(not os.path.exists(out), "nothing was replayed or written")

    plant_only = os.path.join(args.work, "plant-only.log")
    with open(plant_only, "w") as f:
        f.writelines(line for line in lines if line.split()[2][:3] in ("181", "182", "183", "711"))
    result = replay(args, plant_only, "--node", "plant")
    check(result.returncode == 2, f"a log of the plant's frames only: exit 2 (got {result.returncode})")
    check("cannot tell the mode" in result.stderr and plant_only in result.stderr,
          "... because the mode cannot be told, naming the file")
    controller_only = os.path.join(args.work, "controller-only.log")
    with open(controller_only, "w") as f:
        f.writelines(line for line in lines if line.split()[2][:3] in ("080", "100", "710"))
    result = replay(args, controller_only, "--node", "controller")
    check(result.returncode == 2 and "no frame of the plant" in result.stderr,
          f"a log without the plant's frames, replayed into the controller: exit 2, 'no frame of the plant' "
          f"(got {result.returncode}: {result.stderr.strip()})")
    result = replay(args, log, "--node", "valve")
    check(result.returncode == 2 and "--node must be controller or plant" in result.stderr, "--node valve: exit 2")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--tool", required=True, help="excavator-trace")
    parser.add_argument("--work", required=True, help="a scratch directory")
    parser.add_argument("case", choices=["equal", "status-counts", "realtime", "changed-gain", "bad-input"])
    parser.add_argument("arguments", nargs="+")
    args = parser.parse_args()
    shutil.rmtree(args.work, ignore_errors=True)
    os.makedirs(args.work)
    try:
        if args.case == "equal":
            case_equal(args, *args.arguments)
        elif args.case == "status-counts":
            case_status_counts(args, *args.arguments)
        elif args.case == "realtime":
            case_realtime(args, *args.arguments)
        elif args.case == "changed-gain":
            case_changed_gain(args, *args.arguments)
        else:
            case_bad_input(args, *args.arguments)
    except Failure as e:
        print("FAILED:", e)
        return 1
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
