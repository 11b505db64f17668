#!/usr/bin/python3
"""The fault campaign: every bus, sensor and process fault of docs/RELIABILITY.md tried during a
dig of the controller and the plant over a real SocketCAN bus, each against its expected
reaction from docs/RUNTIME.md. Runs where vcan0 is up (tools/fault-campaign boots
tools/vcan-sandbox for it); one dig per case, one after the other.

    fault_campaign.py --bin BUILD/bin --out DIR [--only NAME,...] [--attempts N] [--list]

Writes DIR/campaign.json (a list of objects: fault, mode, expected, observed,
reaction_time_ms, dig_outcome, passed, plus detail) and DIR/campaign.md (the same as a
table), and each case's run folder DIR/<fault>/ (bus.log, controller.json, plant.json, the
processes' output). Exit status 0 when every case passed, 1 when one did not, 2 bad usage.

Every case must end controlled: the dig meets the paper's table, or the controller is in
safe hold within its documented bound and the plant's valves are closed; never a machine
driven from an unknown state or left moving. A real-time case that fails is run again, up to
--attempts times (default 1): on a shared host a stall of the sandbox can end a healthy dig,
and every attempt is printed.
"""
import argparse
import csv
import io
import json
import os
import shlex
import shutil
import subprocess
import sys
import time
import tomllib

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_ON_BUS = os.path.join(ROOT, "tools", "hil", "run-on-bus")
INJECTORS = os.path.join(ROOT, "tools", "hil", "fault_injectors")
with open(os.path.join(ROOT, "tools", "common", "paper_reference.toml"), "rb") as _paper:
    PAPER = tomllib.load(_paper)["error_norm_over_n_rad"]
IFACE = os.environ.get("VCAN_SANDBOX_IFACE", "vcan0")
SCENARIO = "homogeneous"
# docs/RUNTIME.md: the controller's watchdog (on-schedule ticks) and the plant's command timeout.
SENSOR_TIMEOUT_TICKS = 3
COMMAND_TIMEOUT_SUBINTERVALS = 18
# Exit statuses of run-on-bus: the controller's (excavator-controller --help), or 10 + the
# plant's when only the plant failed.
CONTROLLER_SAFE_HOLD, CONTROLLER_STOPPED = 3, 6
CONTROLLER_STATE = {"5": "safe_hold", "6": "finished"}
PLANT_LOCKED = "2"


class CampaignError(Exception):
    """The campaign itself could not run (a tool missing or failing): not a case's verdict."""


def injector(name, *words):
    return " ".join([shlex.quote(os.path.join(INJECTORS, name)), *map(shlex.quote, map(str, words))])


class Case:
    """One fault: how to inject it, what docs/RUNTIME.md says must happen."""

    def __init__(self, fault, mode, expected, judge, during=None, plant_args="", exit_status=None, ci=False,
                 continuous=False):
        self.fault, self.mode, self.expected, self.judge = fault, mode, expected, judge
        self.during, self.plant_args, self.exit_status, self.ci = during, plant_args, exit_status, ci
        # A fault present from before the dig starts (a flood, a babbling node): it has no onset
        # to measure a reaction from.
        self.continuous = continuous


# Each judge returns (passed, observed, dig_outcome, reaction_time_ms or None).

def completes(run):
    """The dig is unharmed: completed, handed over, and the paper's table met."""
    if run.controller.get("state") != "finished":
        return False, f"ended {run.controller.get('state')} ({run.controller.get('fault')})", run.outcome(), None
    errors = run.summary()["error_norm_over_n_rad"]
    meets = all(e <= p for e, p in zip(errors, PAPER[SCENARIO]))
    ratios = ", ".join(f"{e / p:.2f}" for e, p in zip(errors, PAPER[SCENARIO]))
    rejected = sum(v for k, v in run.controller["rejected_frames"].items() if k != "total") if isinstance(
        run.controller.get("rejected_frames"), dict) else 0
    return meets, f"dig completed, ||e||2/N / paper = {ratios}; controller rejected {rejected} frames", \
        run.outcome(), None


def controlled(run):
    """Either the dig is unharmed, or the controller ended in safe hold and the valves closed."""
    if run.controller.get("state") == "finished":
        return completes(run)
    return safe_hold_with(None)(run)


def safe_hold_with(fault, max_on_schedule_ticks=None):
    def judge(run):
        c = run.controller
        state, got = c.get("state"), c.get("fault")
        reaction = run.reaction_ms()
        if state != "safe_hold":
            return False, f"controller ended {state} ({got})", run.outcome(), reaction
        if fault is not None and got != fault:
            return False, f"safe hold on {got}, not {fault}", run.outcome(), reaction
        problems = run.uncontrolled()
        observed = f"safe hold ({got}) at tick {c['fault_tick']}"
        if max_on_schedule_ticks is not None:
            on_schedule = c["fault_tick"] - c["last_complete_sensor_tick_before_fault"] - c["fault_catch_up_ticks"]
            observed += f", {on_schedule} on-schedule ticks after the last complete sensor set"
            if on_schedule > max_on_schedule_ticks:
                problems.append(f"later than {max_on_schedule_ticks} on-schedule ticks")
        observed += "; " + run.plant_summary()
        return not problems, observed + ("; " + "; ".join(problems) if problems else ""), run.outcome(), reaction
    return judge


def plant_locks_within(max_on_schedule):
    """The controller is gone or stalled: the plant closes its valves on its command timeout."""
    def judge(run):
        p = run.plant
        if p.get("lock_reason") != "command_timeout":
            return False, f"plant lock reason {p.get('lock_reason')} ({p.get('exit')})", run.outcome(), None
        on_schedule = p["on_schedule_subintervals_without_command_at_lock"]
        observed = (f"valves closed {on_schedule} on-schedule subintervals after the last command "
                    f"({p['subintervals_from_last_command_to_lock']} in all)")
        locked_on_bus = run.plant_status_locked_time() is not None
        passed = on_schedule <= max_on_schedule and locked_on_bus
        if not locked_on_bus:
            observed += "; no locked PlantStatus on the bus"
        return passed, observed, run.outcome(), run.reaction_ms(plant=True)
    return judge


def orderly_stop(who):
    """SIGTERM/SIGINT: the named process stops in order (exit 6), the valves close."""
    def judge(run):
        c, p = run.controller, run.plant
        if who == "controller":
            ok = c.get("fault") == "stop_requested" and c.get("state") == "safe_hold"
            observed = f"controller {c.get('state')} ({c.get('fault')}), exit {run.status}"
            ok = ok and run.status == CONTROLLER_STOPPED
        else:
            ok = p.get("lock_reason") == "stop_requested" and p.get("exit") == "stopped"
            observed = f"plant {p.get('exit')} ({p.get('lock_reason')}); controller {c.get('state')} ({c.get('fault')})"
            ok = ok and c.get("state") == "safe_hold"
        problems = run.uncontrolled()
        return ok and not problems, observed + ("; " + "; ".join(problems) if problems else ""), \
            run.outcome(), run.reaction_ms(plant=(who == "plant"))
    return judge


def restarted_controller_never_drives(run):
    """A controller restarted mid-dig must not drive the machine from where the dead one left
    it: the plant has locked (command timeout) and a controller enters hold only from a
    plant that is not locked."""
    restarted = os.path.join(run.out, "restarted")
    try:
        with open(os.path.join(restarted, "controller.json")) as f:
            r = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        return False, f"the restarted controller left no controller.json ({e})", run.outcome(), None
    kill_t = run.injector_onset()
    commands_after = [f for f in run.frames() if f["id_hex"] == "0x100" and kill_t is not None
                      and float(f["t_s"]) > kill_t + 0.001]
    observed = (f"restarted controller ended {r.get('state')} ({r.get('fault')}), "
                f"{len(commands_after)} commands on the bus after the kill; " + run.plant_summary())
    passed = not commands_after and r.get("state") == "safe_hold" and run.plant.get("lock_reason") == "command_timeout"
    return passed, observed, run.outcome(), None


def restarted_plant_stays_still(run):
    """A plant restarted mid-dig (a rebooted ECU) starts with its valves closed and opens them
    only on a command. The controller, which lost its sensors, ends in safe hold within its
    watchdog's bounds (a stall of the sandbox at the kill makes its ticks catch-up ticks, which
    count towards runtime.sensor_blackout_subintervals only: up to 10 more commands to nobody)
    and never commands the new plant: that one ends still in boot, never locked, never run."""
    c = run.controller
    try:
        with open(os.path.join(run.out, "restarted", "plant.json")) as f:
            r = json.load(f)
    except (OSError, json.JSONDecodeError) as e:
        return False, f"the restarted plant left no plant.json ({e})", run.outcome(), run.reaction_ms()
    never_ran = r.get("exit") in ("max_steps", "stopped") and r.get("lock_reason") in ("none", "stop_requested")
    observed = (f"controller {c.get('state')} ({c.get('fault')}); the restarted plant ended {r.get('exit')} "
                f"({r.get('lock_reason')}): {'never commanded' if never_ran else 'commanded'}")
    return c.get("state") == "safe_hold" and never_ran, observed, run.outcome(), run.reaction_ms()


CASES = [
    Case("sensors-missing-1", "realtime", "tolerated: the dig meets the paper's table", completes,
         plant_args="--fault-silence-sensors 500:1"),
    Case("sensors-missing-2", "realtime", "tolerated: the dig meets the paper's table", completes,
         plant_args="--fault-silence-sensors 500:2"),
    Case("sensors-missing-3", "realtime", "safe hold (sensor_timeout) by the 3rd on-schedule tick, valves closed",
         safe_hold_with("sensor_timeout", SENSOR_TIMEOUT_TICKS), plant_args="--fault-silence-sensors 500:3",
         exit_status=CONTROLLER_SAFE_HOLD),
    Case("sensors-missing-50", "realtime", "safe hold (sensor_timeout) by the 3rd on-schedule tick, valves closed",
         safe_hold_with("sensor_timeout", SENSOR_TIMEOUT_TICKS), plant_args="--fault-silence-sensors 500:50",
         exit_status=CONTROLLER_SAFE_HOLD),
    Case("encoder-stuck", "lockstep", "safe hold (following_error), valves closed",
         safe_hold_with("following_error"), plant_args="--fault-freeze-encoders 500",
         exit_status=CONTROLLER_SAFE_HOLD, ci=True),
    Case("sensor-value-out-of-range", "lockstep", "safe hold (value_out_of_range) at once, valves closed",
         safe_hold_with("value_out_of_range"), during=injector("out-of-range-encoder", 60),
         exit_status=CONTROLLER_SAFE_HOLD, ci=True),
    Case("bad-crc-stale-counter-foreign-id", "lockstep",
         "rejected and counted, the dig meets the paper's table; should the injector lag 16 frames behind, an old "
         "frame's counter looks fresh (E2E profile 1's 4 bits) and the controller may end in safe hold",
         controlled, during=f"/usr/bin/python3 {shlex.quote(os.path.join(ROOT, 'tests', 'hil', 'inject_bad_frames.py'))}"),
    Case("flood-high-priority-ids", "realtime", "controlled: the table met, or safe hold with the valves closed",
         controlled, during=injector("flood", "000-07F"), continuous=True),
    Case("flood-low-priority-ids", "realtime", "controlled: the table met, or safe hold with the valves closed",
         controlled, during=injector("flood", "7FF"), continuous=True),
    Case("random-frames-on-sensor-ids", "realtime",
         "controlled: rejected and counted; a random frame that passes CRC and counter is refused by the range "
         "and plausibility checks (safe hold) or is harmless", controlled, during=injector("babble", "181,182,183"), continuous=True),
    Case("second-controller", "realtime",
         "controlled: the plant rejects the masquerader's frames; one that passes CRC and counter is applied for "
         "one sample at most", controlled, during=injector("babble", "100,710"), continuous=True),
    Case("host-clock-step", "realtime", "none: the loops run on CLOCK_MONOTONIC; the dig meets the paper's table",
         completes, during=injector("clock-step", 60, 3600)),
    Case("sigstop-plant-50ms", "realtime", "safe hold (sensor_timeout) by the 3rd on-schedule tick, valves closed",
         safe_hold_with("sensor_timeout", SENSOR_TIMEOUT_TICKS), during=injector("signal-after", 60, "plant", "STOP", 50),
         exit_status=CONTROLLER_SAFE_HOLD),
    Case("sigstop-controller-50ms", "realtime",
         "the plant closes its valves on its command timeout; the controller then finds it locked (safe hold)",
         plant_locks_within(COMMAND_TIMEOUT_SUBINTERVALS + 2),
         during=injector("signal-after", 60, "controller", "STOP", 50), exit_status=CONTROLLER_SAFE_HOLD),
    Case("kill-plant", "realtime", "safe hold (sensor_timeout) by the 3rd on-schedule tick",
         safe_hold_with("sensor_timeout", SENSOR_TIMEOUT_TICKS), during=injector("signal-after", 60, "plant", "KILL"),
         exit_status=CONTROLLER_SAFE_HOLD),
    Case("kill-controller", "realtime", "the plant closes its valves within 20 on-schedule subintervals",
         plant_locks_within(COMMAND_TIMEOUT_SUBINTERVALS + 2),
         during=injector("signal-after", 60, "controller", "KILL"), exit_status=137),
    Case("restart-plant", "realtime",
         "the controller in safe hold (sensor_timeout); the restarted plant keeps its valves closed, never commanded",
         restarted_plant_stays_still, during=injector("restart-after", 60, "plant"), exit_status=CONTROLLER_SAFE_HOLD),
    Case("restart-controller", "realtime",
         "the plant locked on its command timeout; the restarted controller never drives it (heartbeat_timeout)",
         restarted_controller_never_drives, during=injector("restart-after", 60, "controller"), exit_status=137),
    Case("sigterm-controller", "lockstep", "orderly stop within one tick: safe hold (stop_requested), exit 6",
         orderly_stop("controller"), during=injector("signal-after", 60, "controller", "TERM"),
         exit_status=CONTROLLER_STOPPED),
    Case("sigint-controller", "lockstep", "orderly stop within one tick: safe hold (stop_requested), exit 6",
         orderly_stop("controller"), during=injector("signal-after", 60, "controller", "INT"),
         exit_status=CONTROLLER_STOPPED, ci=True),
    Case("sigterm-plant", "lockstep",
         "the plant locks (stop_requested) and exits 6; the controller finds it locked (safe hold)",
         orderly_stop("plant"), during=injector("signal-after", 60, "plant", "TERM"), exit_status=CONTROLLER_SAFE_HOLD,
         ci=True),
    Case("sigint-plant", "lockstep",
         "the plant locks (stop_requested) and exits 6; the controller finds it locked (safe hold)",
         orderly_stop("plant"), during=injector("signal-after", 60, "plant", "INT"), exit_status=CONTROLLER_SAFE_HOLD),
]
# What vcan cannot show: it carries no error frames and has no CAN controller to go bus-off.
NOT_ON_VCAN = [
    ("error-frames, bus-off", "vcan has no CAN controller: it neither generates error frames nor goes bus-off. "
     "The reactions are tested in process: tests/hal_can (BusHealth, FaultInjectingBus) and the controller's "
     "bus_off safe hold in tests/app."),
]


class Run:
    """One case's dig and what it left behind."""

    def __init__(self, args, case, out, status):
        self.args, self.case, self.out, self.status = args, case, out, status
        self.controller = self._json("controller.json")
        self.plant = self._json("plant.json")
        self._frames = None
        self._statuses = None

    def _json(self, name):
        try:
            with open(os.path.join(self.out, name)) as f:
                return json.load(f)
        except (OSError, json.JSONDecodeError):
            return {}

    def trace(self, command, *options):
        result = subprocess.run([os.path.join(self.args.bin, "excavator-trace"), command,
                                 os.path.join(self.out, "bus.log"), *options], capture_output=True, text=True)
        if result.returncode != 0:
            raise CampaignError(f"excavator-trace {command} exits {result.returncode}: {result.stderr.strip()}")
        return result.stdout

    def frames(self):
        if self._frames is None:
            self._frames = list(csv.DictReader(io.StringIO(self.trace("frames"))))
        return self._frames

    def statuses(self):
        """(t, message, state, fault) of every E2E-valid status frame, in bus order."""
        if self._statuses is None:
            rows = csv.DictReader(io.StringIO(self.trace("decode", "--csv", "--id", "710,711")))
            by_frame = {}
            for r in rows:
                if r.get("e2e", "ok") not in ("ok", ""):
                    continue
                key = (r["t"], r["message"])
                by_frame.setdefault(key, {})[r["signal"]] = r["value"]
            self._statuses = [(float(t), m, v.get("ControllerState", v.get("PlantState")), v.get("FaultCode"))
                              for (t, m), v in by_frame.items()]
            self._statuses.sort(key=lambda s: s[0])
        return self._statuses

    def summary(self):
        status = subprocess.call([os.path.join(self.args.bin, "excavator-hil-report"), "--run", self.out, "--mode",
                                  self.case.mode, "--scenario", SCENARIO], stdout=subprocess.DEVNULL)
        if status != 0:
            raise CampaignError(f"excavator-hil-report exits {status} for {self.out}")
        with open(os.path.join(self.out, "summary.json")) as f:
            return json.load(f)

    def injector_onset(self):
        """The time at which the injector struck, as it printed it ("onset EPOCH_S", the
        clock of the kernel's receive timestamps in a real-time log)."""
        try:
            with open(os.path.join(self.out, "during.out")) as f:
                for line in f:
                    if line.startswith("onset "):
                        return float(line.split()[1])
        except OSError:
            pass
        return None

    def fault_onset(self):
        """When the fault began: the injector's word, or for a plant-side sensor fault the
        first subinterval without its frames (the last encoder frame before the gap + 1 ms)."""
        onset = self.injector_onset()
        if onset is not None:
            return onset
        if "--fault-silence-sensors" in self.case.plant_args:
            # AFTER subintervals (1 ms each, real time) after the plant's first command, which is
            # the first command on the bus.
            after = int(self.case.plant_args.split()[1].split(":")[0])
            first = next((float(f["t_s"]) for f in self.frames() if f["id_hex"] == "0x100"), None)
            return None if first is None else first + after * 1e-3
        if "--fault-freeze-encoders" in self.case.plant_args:
            # The first EncoderBoomArm frame from which the angles never change again.
            rows = csv.DictReader(io.StringIO(self.trace("decode", "--csv", "--id", "181")))
            angles = {}
            for r in rows:
                if r["signal"] in ("Theta2", "Theta3"):
                    angles.setdefault(float(r["t"]), []).append(r["value"])
            stamps = sorted(angles)
            onset = None
            for t in reversed(stamps):
                if angles[t] != angles[stamps[-1]]:
                    break
                onset = t
            return onset
        return None

    def plant_status_locked_time(self):
        return next((t for t, m, s, _ in self.statuses() if m == "PlantStatus" and s == PLANT_LOCKED), None)

    def reaction_ms(self, plant=False):
        """From the fault's onset to the first status frame that shows the reaction: the
        controller's safe hold, or (plant=True) the plant's locked valves."""
        if self.case.continuous:
            return None
        if self.case.mode == "lockstep":
            return self.lockstep_reaction_ms()
        onset = self.fault_onset()
        if onset is None:
            return None
        if plant:
            t = next((t for t, m, s, _ in self.statuses() if m == "PlantStatus" and s == PLANT_LOCKED and t >= onset), None)
        else:
            t = next((t for t, m, s, _ in self.statuses() if m == "ControllerStatus" and s == "5" and t >= onset), None)
        return None if t is None else round((t - onset) * 1e3, 3)

    def lockstep_reaction_ms(self):
        """Lockstep runs faster than real time, so its wall clock says nothing of the machine:
        the reaction is counted in subintervals (1 ms of machine time each) where the fault's
        subinterval is known, a plant-side sensor fault AFTER subintervals after the first
        command (which the controller sends at the start of its hold). None otherwise."""
        words = self.case.plant_args.split()
        c = self.controller
        if len(words) < 2 or c.get("fault", "none") == "none":
            return None
        after = int(words[1].split(":")[0])
        return float(c["fault_tick"] - c["hold_start_tick"] - after)

    def ended_before_the_fault(self):
        """A dig that fell into safe hold, or a plant that locked, before the fault was injected
        ended for another reason (a stall of a loaded host): its verdict says nothing of the
        fault. The reason, or None."""
        onset = self.fault_onset()
        if onset is None or self.case.continuous:
            return None
        hold = next((t for t, m, s, _ in self.statuses() if m == "ControllerStatus" and s == "5"), None)
        if hold is not None and hold < onset:
            return f"the controller was in safe hold {1e3 * (onset - hold):.1f} ms before the fault (another cause)"
        locked = self.plant_status_locked_time()
        if locked is not None and locked < onset and "silence" not in self.case.plant_args:
            return f"the plant had locked {1e3 * (onset - locked):.1f} ms before the fault (another cause)"
        return None

    def uncontrolled(self):
        """What would make the end uncontrolled: a command after the safe hold, or valves that
        never closed."""
        problems = []
        c = self.controller
        if c.get("state") == "safe_hold":
            # The controller's own log, not the bus: a masquerading node's frames on 0x100 are
            # not commands of this controller.
            try:
                with open(os.path.join(self.out, "controller_samples.csv")) as f:
                    logged = list(csv.DictReader(f))
            except OSError:
                logged = []
            if logged:
                last = int(float(logged[-1]["tick"])) + c["hold_start_tick"]
                if last > c["fault_tick"]:
                    problems.append(f"a command at tick {last}, after the safe hold at tick {c['fault_tick']}")
        if self.plant and self.plant.get("lock_step", 0) == 0 and self.plant.get("exit") not in ("dig_complete",):
            if self.plant_status_locked_time() is None:
                problems.append("the plant never reported its valves closed")
        return problems

    def plant_summary(self):
        p = self.plant
        if not p:
            return "plant left no plant.json (killed)"
        return f"plant {p.get('exit')} ({p.get('lock_reason')}) at subinterval {p.get('lock_step')}"

    def outcome(self):
        c = self.controller
        if not c:
            return "controller killed"
        if c.get("state") == "finished":
            return "completed"
        return f"{c.get('state')} ({c.get('fault')})"


def run_case(args, case, attempt):
    out = os.path.join(args.out, case.fault)
    shutil.rmtree(out, ignore_errors=True)
    env = dict(os.environ)
    env["RUN_ON_BUS_RECORDER_TIME"] = "kernel"  # reaction times on the kernel's clock, in both modes
    if case.during:
        env["RUN_ON_BUS_DURING"] = case.during
    if case.plant_args:
        env["RUN_ON_BUS_PLANT_ARGS"] = case.plant_args
    started = time.monotonic()
    with open(os.devnull, "w") as quiet:
        status = subprocess.call([RUN_ON_BUS, args.bin, out, case.mode, SCENARIO], env=env, stdout=quiet, stderr=quiet)
    wall = time.monotonic() - started
    run = Run(args, case, out, status)
    expected_status = 0 if case.exit_status is None else case.exit_status
    try:
        passed, observed, outcome, reaction = case.judge(run)
        if status != expected_status and case.judge is not controlled:
            passed = False
            observed += f"; run-on-bus exit {status}, expected {expected_status}"
        early = run.ended_before_the_fault()
        if early:
            passed = False
            observed += f"; {early}"
        recorder = recorder_count_matches(out)
        if recorder is not True:
            passed = False
            observed += f"; {recorder}"
    except CampaignError as e:
        passed, observed, outcome, reaction = False, f"could not be judged: {e}", run.outcome(), None
    print(f"{'PASS' if passed else 'FAIL'} {case.fault} ({case.mode}, attempt {attempt}, {wall:.1f} s): {observed}")
    return {"fault": case.fault, "mode": case.mode, "expected": case.expected, "observed": observed,
            "reaction_time_ms": reaction, "dig_outcome": outcome, "passed": bool(passed), "attempts": attempt,
            "run_on_bus_exit": status}


def recorder_count_matches(out):
    """The recorder's frame count equals the interface's (excavator-bus-recorder's last line)."""
    try:
        with open(os.path.join(out, "recorder.out")) as f:
            text = f.read()
    except OSError:
        return "no recorder output"
    for line in text.splitlines():
        if " frames recorded to " in line and "received" in line:
            recorded = int(line.split(":", 1)[1].split()[0])
            received = int(line.split("received ")[1].split(")")[0])
            return True if recorded == received else f"recorder {recorded} frames, interface received {received}"
    return "the recorder did not report its count"


def markdown(results):
    lines = ["Reaction: from the fault to the status frame that shows the reaction, on the kernel's receive times "
             "in real time; in lockstep, in subintervals of machine time where the fault's subinterval is known.",
             "",
             "| fault | mode | expected | observed | reaction [ms] | outcome | passed |",
             "|---|---|---|---|---|---|---|"]
    for r in results:
        reaction = "—" if r["reaction_time_ms"] is None else f"{r['reaction_time_ms']:.1f}"
        lines.append(f"| {r['fault']} | {r['mode']} | {r['expected']} | {r['observed']} | {reaction} | "
                     f"{r['dig_outcome']} | {'yes' if r['passed'] else '**no**'} |")
    lines.append("")
    lines.append("Not on vcan:")
    for fault, why in NOT_ON_VCAN:
        lines.append(f"- {fault}: {why}")
    return "\n".join(lines) + "\n"


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", required=True, help="the build's bin directory")
    parser.add_argument("--out", required=True, help="where campaign.json, campaign.md and the runs go")
    parser.add_argument("--only", help="comma-separated faults to run (default: all; 'ci': the reduced CI set)")
    parser.add_argument("--attempts", type=int, default=1, help="tries per real-time case (default 1)")
    parser.add_argument("--list", action="store_true", help="list the faults and exit")
    args = parser.parse_args()
    if args.list:
        for c in CASES:
            print(f"{c.fault:34} {c.mode:9} {'ci ' if c.ci else '   '}{c.expected}")
        return 0
    if args.attempts < 1:
        parser.error(f"--attempts must be at least 1, not {args.attempts}")
    selected = CASES
    if args.only:
        names = args.only.split(",")
        if names == ["ci"]:
            selected = [c for c in CASES if c.ci]
        else:
            known = {c.fault for c in CASES}
            unknown = [n for n in names if n not in known]
            if unknown:
                parser.error(f"unknown fault {unknown[0]!r}; one of: {', '.join(sorted(known))}")
            selected = [c for c in CASES if c.fault in names]
    args.bin = os.path.realpath(args.bin)
    os.makedirs(args.out, exist_ok=True)
    results = []
    for case in selected:
        attempts = args.attempts if case.mode == "realtime" else 1
        for attempt in range(1, attempts + 1):
            result = run_case(args, case, attempt)
            if result["passed"]:
                break
        results.append(result)
    with open(os.path.join(args.out, "campaign.json"), "w") as f:
        json.dump(results, f, indent=2)
        f.write("\n")
    with open(os.path.join(args.out, "campaign.md"), "w") as f:
        f.write(markdown(results))
    failed = [r["fault"] for r in results if not r["passed"]]
    print(f"fault campaign: {len(results) - len(failed)} of {len(results)} passed"
          + (f"; failed: {', '.join(failed)}" if failed else "") + f" ({os.path.join(args.out, 'campaign.md')})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
