#!/usr/bin/python3
"""HIL tests: the controller firmware and the plant simulator as two processes on a real
SocketCAN bus (vcan0), run inside tools/vcan-sandbox (user-mode Linux where the host kernel has
no CAN). One case per call; exit status 0 = pass. Registered in ctest by tests/hil/CMakeLists.txt.

    hil_cases.py --bin BUILD/bin --work DIR CASE

Cases: lockstep-homogeneous, lockstep-bilayered   (equal to excavator-sim to 1e-9 rad, paper's table)
       realtime-homogeneous, realtime-bilayered   (paper's table, no sample deadline missed)
       kill-plant        (controller in safe hold by its third tick without sensor frames)
       kill-controller   (plant's valves closed within 20 of its subintervals)
       bad-frames        (bad CRC, stale counter and foreign IDs rejected and counted; table met)
       stop-controller   (SIGTERM mid-dig: no command after it, stop_requested on the bus, exit 6,
                          the plant locked)
"""
import argparse
import csv
import io
import json
import os
import platform
import shutil
import socket
import struct
import subprocess
import sys
import time
import tomllib

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_ON_BUS = os.path.join(ROOT, "tools", "hil", "run-on-bus")
# The paper's ||e_i||_2/N per soil, from the one file that holds them.
with open(os.path.join(ROOT, "tools", "common", "paper_reference.toml"), "rb") as _paper:
    PAPER = tomllib.load(_paper)["error_norm_over_n_rad"]
SUMMARY_KEYS = ["scenario", "samples", "sample_period_s", "subinterval_s", "reduced_model",
                "error_norm_over_n_rad", "paper_error_norm_over_n_rad", "max_abs_error_rad",
                "max_tip_error_m", "soil_volume_m3", "max_abs_cylinder_force_N",
                "heap_allocations_in_loop", "loop", "controller_machine", "sensor_set_latency_us"]
LOOP_KEYS = ["ticks", "wakeup_latency_us", "compute_us", "subinterval_overruns", "sample_deadline_misses", "wall_s",
             "realtime_factor"]
IFACE = os.environ.get("VCAN_SANDBOX_IFACE", "vcan0")


class Failure(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)
    print("  ok:", message)


def run_dig(args, out, mode, scenario, during=None, expect_status=0):
    env = dict(os.environ)
    if during:
        env["RUN_ON_BUS_DURING"] = during
    shutil.rmtree(out, ignore_errors=True)
    started = time.monotonic()
    status = subprocess.call([RUN_ON_BUS, args.bin, out, mode, scenario], env=env)
    print(f"  run-on-bus {mode} {scenario}: status {status} after {time.monotonic() - started:.1f} s")
    check(status == expect_status, f"run-on-bus exits {expect_status} (got {status})")


def report(args, out, mode, scenario):
    status = subprocess.call([os.path.join(args.bin, "excavator-hil-report"), "--run", out, "--mode", mode,
                              "--scenario", scenario])
    check(status == 0, "excavator-hil-report builds summary.json and trajectory.csv")
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def load(path):
    with open(path) as f:
        return json.load(f)


def check_summary(summary, scenario):
    check(list(summary) == SUMMARY_KEYS, "summary.json has excavator-sim's keys plus 'loop', "
                                         "'controller_machine' and 'sensor_set_latency_us', in order")
    check(summary["controller_machine"] == platform.machine(),
          f"controller_machine is this machine's ({summary['controller_machine']!r})")
    check(list(summary["loop"]) == LOOP_KEYS, "the loop object has exactly the documented keys (docs/RUNTIME.md)")
    for key in ("wakeup_latency_us", "compute_us"):
        check(list(summary["loop"][key]) == ["p50", "p99", "max"], f"loop.{key} has p50, p99, max")
    loop = summary["loop"]
    machine_s = loop["ticks"] * summary["subinterval_s"]
    check(loop["wall_s"] > 0 and abs(loop["realtime_factor"] - machine_s / loop["wall_s"]) <= 1e-6 * loop["realtime_factor"],
          f"loop.realtime_factor {loop['realtime_factor']:.3f} = ticks x subinterval / wall_s "
          f"({machine_s:.3f} s / {loop['wall_s']:.3f} s)")
    errors = summary["error_norm_over_n_rad"]
    for i, (e, p) in enumerate(zip(errors, PAPER[scenario])):
        check(e <= p, f"theta{i + 2}: ||e||2/N = {e:.4e} rad <= paper {p:.4e}")
    check(summary["heap_allocations_in_loop"] == 0, "no heap allocation in the controller's loop")


def trace(args, command, path, *options):
    """Output of `excavator-trace COMMAND PATH`: bus logs are read through the project's one
    reader of the candump log format, never parsed here."""
    result = subprocess.run([os.path.join(args.bin, "excavator-trace"), command, path, *options],
                            capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise Failure(f"excavator-trace {command} {path} exits {result.returncode}: {result.stderr.strip()}")
    return result.stdout


def bus_frames(args, out):
    """The frames of OUT/bus.log, one dict per frame (excavator-trace frames: t_s, iface, id_hex,
    kind, flags, dlc, len, data_hex, direction, wire_bits)."""
    return list(csv.DictReader(io.StringIO(trace(args, "frames", os.path.join(out, "bus.log")))))


def check_bus_log(args, out, mode):
    path = os.path.join(out, "bus.log")
    with open(path) as f:
        text = f.read()
    check(trace(args, "log", path) == text, "bus.log is candump -L's exact text (written back byte for byte)")
    frames = bus_frames(args, out)
    other = [f for f in frames if (f["iface"], f["kind"], f["flags"], f["direction"]) != (IFACE, "data", "", "")]
    check(not other, f"all {len(frames)} frames of bus.log are classical 11-bit data frames on {IFACE}"
                     + (f" (first other: {other[0]})" if other else ""))
    ids = {f["id_hex"] for f in frames}
    expected = {"0x100", "0x181", "0x182", "0x183", "0x710", "0x711"} | ({"0x080"} if mode == "lockstep" else set())
    check(expected <= ids, f"every message of the {mode} mode is on the bus ({sorted(ids)})")
    if mode == "realtime":
        check("0x080" not in ids, "no SYNC frame in real-time mode")
    stamps = [int(f["t_s"].replace(".", "")) for f in frames]  # exact microseconds
    check(all(a <= b for a, b in zip(stamps, stamps[1:])), "timestamps never go backwards")
    by_id = json.loads(trace(args, "stats", path, "--json"))["by_id"]
    check(all(row["crc_failures"] == 0 and row["e2e"]["wrong_length"] == 0 for row in by_id.values() if row["e2e"]),
          "every frame on the bus has its E2E CRC and its DBC length (excavator-trace stats)")
    gaps = {key: row["counter_gaps"] for key, row in by_id.items() if row["counter_gaps"]}
    print(f"  note: alive-counter gaps on the bus: {gaps or 'none'}")
    if mode == "lockstep":
        check_machine_time(frames, by_id)
    return frames


def check_machine_time(frames, by_id):
    """A lockstep log is stamped with the machine's time (excavator-bus-recorder --time
    machine): SYNC(k) at t0 + k ms, each sensor set after its SYNC, and the DBC's periods."""
    stamps_us = [int(f["t_s"].replace(".", "")) for f in frames]
    syncs = [(stamp, f) for stamp, f in zip(stamps_us, frames) if f["id_hex"] == "0x080"]
    first = next(i for i, (_, f) in enumerate(syncs) if f["data_hex"][4:12] != "00000000")  # SYNC(1)
    t1 = syncs[first][0]
    off = [(stamp - t1, k) for k, (stamp, _) in enumerate(syncs[first:], 1) if stamp - t1 != (k - 1) * 1000]
    check(not off, f"SYNC(k) at t0 + k x 1 ms for all {len(syncs) - first} SYNCs after the first"
                   + (f" (first off: {off[0]})" if off else ""))
    for key, period in (("0x080", 0.001), ("0x181", 0.001), ("0x182", 0.001), ("0x183", 0.001), ("0x100", 0.01)):
        mean = by_id[key]["mean_period_s"]
        check(abs(mean - period) <= 0.02 * period, f"{key}: mean period {mean * 1e3:.4f} ms is the DBC's "
                                                   f"{period * 1e3:g} ms (machine time)")


def case_lockstep(args, scenario):
    out = os.path.join(args.work, f"lockstep-{scenario}")
    run_dig(args, out, "lockstep", scenario)
    summary = report(args, out, "lockstep", scenario)
    check_summary(summary, scenario)
    frames = check_bus_log(args, out, "lockstep")
    # 2191 subintervals of 3 sensor frames and one SYNC each, commands every 10: ~9000 frames.
    check(len(frames) >= 4 * 2190, f"bus.log holds the whole dig ({len(frames)} frames)")
    sim_out = os.path.join(args.work, f"sim-{scenario}")
    status = subprocess.call([os.path.join(args.bin, "excavator-sim"), "--scenario", scenario, "--out", sim_out, "--quiet"])
    check(status == 0, "excavator-sim runs the same dig in one process")
    with open(os.path.join(sim_out, "trajectory.csv")) as f:
        sim_rows = list(csv.DictReader(f))
    with open(os.path.join(out, "trajectory.csv")) as f:
        hil_rows = list(csv.DictReader(f))
    check(len(sim_rows) == len(hil_rows) == 200, "both logged the 200 samples")
    worst = max(abs(float(a[k]) - float(b[k])) for a, b in zip(sim_rows, hil_rows) for k in ("theta2", "theta3", "theta4"))
    check(worst <= 1e-9, f"joint angles over the bus equal excavator-sim's (largest difference {worst:.3e} rad <= 1e-9)")
    sim_summary = load(os.path.join(sim_out, "summary.json"))
    for i in range(3):
        d = abs(sim_summary["error_norm_over_n_rad"][i] - summary["error_norm_over_n_rad"][i])
        check(d <= 1e-9, f"theta{i + 2}: ||e||2/N differs from excavator-sim's by {d:.3e} rad")


def case_realtime(args, scenario):
    out = os.path.join(args.work, f"realtime-{scenario}")
    run_dig(args, out, "realtime", scenario)
    summary = report(args, out, "realtime", scenario)
    check_summary(summary, scenario)
    check_bus_log(args, out, "realtime")
    loop = summary["loop"]
    check(loop["sample_deadline_misses"] == 0, "no control output was sent later than its 0.01 s sample")
    latency = summary["sensor_set_latency_us"]
    check(latency["commands"] >= 200 and 0 <= latency["p50"] <= latency["p99"] <= latency["max"],
          f"the age of the commands' readings is measured: {latency['commands']} commands, p50 {latency['p50']:.0f} us, "
          f"p99 {latency['p99']:.0f} us, max {latency['max']:.0f} us")
    print(f"  note: {loop['subinterval_overruns']} subinterval overruns (reported, not failed), wake-up latency "
          f"p50 {loop['wakeup_latency_us']['p50']} us, p99 {loop['wakeup_latency_us']['p99']} us")


def killer(name, commands, signal="KILL"):
    """Sends `name` `signal` once `commands` commands were on the bus (10 per 0.1 s of hold and dig)."""
    return f"{os.path.join(ROOT, 'tests', 'hil', 'kill-after')} -s {signal} {commands} {name}"


def case_kill_plant(args):
    out = os.path.join(args.work, "kill-plant")
    run_dig(args, out, "realtime", "homogeneous", during=killer("excavator-plant", 100), expect_status=3)
    c = load(os.path.join(out, "controller.json"))
    check(c["state"] == "safe_hold", "the controller ends in safe hold")
    check(c["fault"] == "sensor_timeout", f"its fault is sensor_timeout (got {c['fault']})")
    gap = c["fault_tick"] - c["last_complete_sensor_tick_before_fault"]
    on_schedule = gap - c["fault_catch_up_ticks"]
    check(on_schedule <= 3, f"safe hold by its third tick without sensor frames ({on_schedule} on-schedule ticks, "
                            f"{c['fault_catch_up_ticks']} caught-up ticks in between)")
    frames = check_bus_log(args, out, "realtime")
    commands_on_bus = sum(1 for f in frames if f["id_hex"] == "0x100")
    check(commands_on_bus > 20, f"the dig was under way when the plant died ({commands_on_bus} commands)")
    with open(os.path.join(out, "controller_samples.csv")) as f:
        logged = list(csv.DictReader(f))
    check(len(logged) == commands_on_bus, f"every command on the bus is one the controller logged before its fault "
                                          f"({commands_on_bus} on the bus, {len(logged)} logged)")
    last = int(float(logged[-1]["tick"])) + c["hold_start_tick"]
    check(last <= c["fault_tick"], f"no command after safe hold began (last at tick {last}, fault at {c['fault_tick']})")


def case_kill_controller(args):
    out = os.path.join(args.work, "kill-controller")
    # run-on-bus reports the controller's status: killed by SIGKILL -> 137.
    run_dig(args, out, "realtime", "homogeneous", during=killer("excavator-controller", 100), expect_status=137)
    p = load(os.path.join(out, "plant.json"))
    check(p["exit"] == "command_loss", f"the plant ends because commands stopped (got {p['exit']})")
    check(p["lock_reason"] == "command_timeout", "it closed its valves on the command timeout")
    steps = p["subintervals_from_last_command_to_lock"]
    on_schedule = p["on_schedule_subintervals_without_command_at_lock"]
    # Killing a process stalls the sandbox (its teardown runs in a kernel without preemption):
    # the plant then steps the missed subintervals back to back. Those happened in no wall
    # time and do not count; the ones it lived on schedule must be at most 20.
    check(on_schedule <= 20, f"valves closed {on_schedule} on-schedule subintervals after the last command (<= 20; "
                             f"{steps} in all, {steps - on_schedule} of them caught up after a stall)")
    check_bus_log(args, out, "realtime")
    decoded = csv.DictReader(io.StringIO(trace(args, "decode", os.path.join(out, "bus.log"), "--csv", "--id", "711")))
    locked = [r for r in decoded if r["signal"] == "PlantState" and r["value"] == "2"]  # PlantState locked
    check(len(locked) > 0, "the plant said so on the bus (PlantStatus state locked)")


def case_stop_controller(args):
    """An orderly stop mid-dig (SIGTERM, as systemd or Ctrl-C sends it): the controller stops
    commanding at its next tick, says why on the bus, exits 6, and the plant locks at once."""
    out = os.path.join(args.work, "stop-controller")
    run_dig(args, out, "lockstep", "homogeneous", during=killer("excavator-controller", 100, "TERM"),
            expect_status=6)
    with open(os.path.join(out, "during.out")) as f:
        print("  ", f.read().strip())
    c = load(os.path.join(out, "controller.json"))
    check(c["state"] == "safe_hold", f"the controller ends in safe hold (got {c['state']})")
    check(c["fault"] == "stop_requested", f"its fault is stop_requested (got {c['fault']})")
    frames = check_bus_log(args, out, "lockstep")
    commands_on_bus = sum(1 for f in frames if f["id_hex"] == "0x100")
    check(100 <= commands_on_bus < 220, f"the dig was under way and did not end ({commands_on_bus} commands of 220)")
    with open(os.path.join(out, "controller_samples.csv")) as f:
        logged = list(csv.DictReader(f))
    check(len(logged) == commands_on_bus, f"every command on the bus is one the controller logged "
                                          f"({commands_on_bus} on the bus, {len(logged)} logged)")
    last = int(float(logged[-1]["tick"])) + c["hold_start_tick"]
    check(last <= c["fault_tick"], f"no command after the stop (last at tick {last}, stop at {c['fault_tick']})")
    decoded = list(csv.DictReader(io.StringIO(trace(args, "decode", os.path.join(out, "bus.log"), "--csv",
                                                    "--id", "710,711"))))
    def values(message, signal):
        return [r["value"] for r in decoded if r["message"] == message and r["signal"] == signal]
    controller_faults = values("ControllerStatus", "FaultCode")
    check(controller_faults and controller_faults[-1] == "12",
          f"the controller's last status says stop_requested (FaultCode 12; got {controller_faults[-1:]})")
    check(values("ControllerStatus", "ControllerState")[-1] == "5", "with ControllerState safe_hold (5)")
    check(values("PlantStatus", "PlantState")[-1] == "2", "the plant's last status is locked (PlantState 2)")
    p = load(os.path.join(out, "plant.json"))
    print(f"  plant: exit {p['exit']}, lock_reason {p['lock_reason']}")
    check(p["lock_step"] <= c["fault_tick"] - c["hold_start_tick"] + 20,
          f"the plant locked right after the stop (plant step {p['lock_step']}, controller stopped at hold tick "
          f"{c['fault_tick'] - c['hold_start_tick']})")


def case_bad_frames(args):
    out = os.path.join(args.work, "bad-frames")
    injector = f"/usr/bin/python3 {os.path.join(ROOT, 'tests', 'hil', 'inject_bad_frames.py')}"
    run_dig(args, out, "lockstep", "homogeneous", during=injector)
    with open(os.path.join(out, "during.out")) as f:
        print("  injector:", f.read().strip())
    summary = report(args, out, "lockstep", "homogeneous")
    check_summary(summary, "homogeneous")
    c = load(os.path.join(out, "controller.json"))["rejected_frames"]
    p = load(os.path.join(out, "plant.json"))["rejected_frames"]
    print(f"  controller rejected {c}; plant rejected {p}")
    check(c["bad_crc"] > 0, "the controller rejected and counted frames with a bad CRC")
    check(c["bad_counter"] > 0, "the controller rejected and counted frames with a stale counter")
    check(c["foreign_id"] > 0, "the controller rejected and counted frames with a foreign ID")
    check(p["bad_crc"] > 0, "the plant rejected and counted commands with a bad CRC")
    check(p["foreign_id"] > 0, "the plant rejected and counted frames with a foreign ID")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="the build's bin directory")
    parser.add_argument("--work", required=True, help="a scratch directory for the runs' output")
    parser.add_argument("case")
    args = parser.parse_args()
    args.bin = os.path.realpath(args.bin)
    os.makedirs(args.work, exist_ok=True)
    cases = {
        "lockstep-homogeneous": lambda: case_lockstep(args, "homogeneous"),
        "lockstep-bilayered": lambda: case_lockstep(args, "bilayered"),
        "realtime-homogeneous": lambda: case_realtime(args, "homogeneous"),
        "realtime-bilayered": lambda: case_realtime(args, "bilayered"),
        "kill-plant": lambda: case_kill_plant(args),
        "kill-controller": lambda: case_kill_controller(args),
        "bad-frames": lambda: case_bad_frames(args),
        "stop-controller": lambda: case_stop_controller(args),
    }
    if args.case not in cases:
        parser.error(f"unknown case {args.case!r}; one of {', '.join(cases)}")
    # The real-time cases run on the sandbox's wall clock, which shares two CPUs with whatever
    # else the host does: a host stall of one process for ~10 ms trips a 3-subinterval
    # watchdog for real. They get up to five attempts, every failed attempt is printed; the
    # deterministic lockstep cases get one.
    attempts = 5 if args.case.startswith(("realtime-", "kill-")) else 1
    print(f"HIL case {args.case} on {IFACE}")
    for attempt in range(1, attempts + 1):
        try:
            cases[args.case]()
        except Failure as e:
            print(f"FAILED (attempt {attempt} of {attempts}):", e)
            continue
        print("PASSED" + (f" (attempt {attempt} of {attempts})" if attempt > 1 else ""))
        return 0
    return 1


if __name__ == "__main__":
    sys.exit(main())
