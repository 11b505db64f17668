#!/usr/bin/env python3
"""One dig taught and repeated over the CAN bus in lockstep (tools/teach-and-repeat, which runs
inside tools/vcan-sandbox), checked against independent expectations:

- the teach dug: the bucket force sensor saw soil force, and at the end the bucket is out of
  the soil (no force, the tip above the surface);
- the taught path is not the planned stroke: its tip (forward kinematics computed here from
  config/default.toml's link lengths, not by the firmware) goes deeper than the planned 0.30 m
  and its drag ends farther from the machine than the planned x = 4.0 m;
- the repeat meets the paper's table against the taught path (summary.json);
- trajectory.csv's theta*_d is the taught plan, row for row, bit for bit;
- the repeat over the bus equals excavator-sim's in-process run of the taught plan, bit for bit.
"""
import argparse
import csv
import json
import math
import pathlib
import subprocess
import sys
import tomllib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def fail(message):
    print("FAIL: " + message, file=sys.stderr)
    sys.exit(1)


def tip_m(links, theta):
    """Eq. (1) in the X0Z0 plane: a1 + boom + arm + bucket along their absolute angles."""
    phi2 = theta[0]
    phi3 = phi2 + theta[1]
    phi4 = phi3 + theta[2]
    x = links["a1"] + links["a2"] * math.cos(phi2) + links["a3"] * math.cos(phi3) + links["a4"] * math.cos(phi4)
    z = links["a2"] * math.sin(phi2) + links["a3"] * math.sin(phi3) + links["a4"] * math.sin(phi4)
    return x, z


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--bin", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    out = pathlib.Path(args.work)
    run = subprocess.run([str(ROOT / "tools/teach-and-repeat"), "--out", str(out), "--bin", args.bin, "--mode",
                          "lockstep", "--no-build", "--no-plots"], capture_output=True, text=True, timeout=240)
    print(run.stdout)
    print(run.stderr, file=sys.stderr)
    if run.returncode != 0:
        fail(f"tools/teach-and-repeat exited {run.returncode}, expected 0")

    config = tomllib.loads((ROOT / "config/default.toml").read_text())
    model = config["model"]
    links = {"a1": model["swing_offset_a1_m"], "a2": model["boom"]["length_m"], "a3": model["arm"]["length_m"],
             "a4": model["bucket"]["length_m"]}
    surface_z = config["soil"]["surface_z_m"]
    planned = config["trajectory"]
    planned_deepest_z = planned["start_m"][1] - planned["depth_m"]  # -1.80 m: the chord is level
    planned_reach_x = planned["end_m"][0]                           # 4.0 m

    # The teach dug into the soil and came out.
    teach = list(csv.DictReader(open(out / "teach/teleop_samples.csv")))
    largest_force = max(math.hypot(float(r["force_tangential_N"]), float(r["force_normal_N"])) for r in teach)
    if largest_force < 10e3:
        fail(f"the force sensor saw at most {largest_force:.0f} N during the teach; a dig needs soil force (> 10 kN)")
    last = teach[-1]
    if float(last["force_tangential_N"]) != 0.0 or float(last["force_normal_N"]) != 0.0:
        fail(f"the bucket is still in the soil at the end of the teach (force {last['force_tangential_N']} N)")

    # The taught path differs from the planned stroke in depth and reach.
    plan = list(csv.DictReader(open(out / "taught_plan.csv")))
    tips = [tip_m(links, [float(r["theta2_rad"]), float(r["theta3_rad"]), float(r["theta4_rad"])]) for r in plan]
    deepest_z = min(z for _, z in tips)
    reach_in_soil_x = min(x for x, z in tips if z < surface_z)
    end_z = tips[-1][1]
    print(f"taught: deepest tip z {deepest_z:.3f} m (planned {planned_deepest_z:.3f}), drag to x "
          f"{reach_in_soil_x:.3f} m in the soil (planned {planned_reach_x:.3f}), end z {end_z:.3f} m")
    if not deepest_z < planned_deepest_z - 0.05:
        fail(f"the taught dig goes to z = {deepest_z:.3f} m, not deeper than the planned {planned_deepest_z:.3f} m")
    if not reach_in_soil_x > planned_reach_x + 0.3:
        fail(f"the taught drag ends at x = {reach_in_soil_x:.3f} m, not short of the planned {planned_reach_x:.3f} m")
    if not end_z > surface_z:
        fail(f"the taught path ends at z = {end_z:.3f} m, below the soil surface {surface_z} m")

    # The repeat meets the paper's table against the taught path.
    summary = json.load(open(out / "repeat/summary.json"))
    errors = summary["error_norm_over_n_rad"]
    paper = summary["paper_error_norm_over_n_rad"]
    for joint, (e, p) in enumerate(zip(errors, paper)):
        if not e <= p:
            fail(f"theta{joint + 2}: ||e||/N = {e:.4e} rad exceeds the paper's {p:.4e} rad")
    if summary["samples"] != len(plan) - 1:
        fail(f"the repeat has {summary['samples']} samples, the taught plan {len(plan) - 1} (+ its rest pose)")

    # trajectory.csv's desired path is the taught plan.
    trajectory = list(csv.DictReader(open(out / "repeat/trajectory.csv")))
    for k, (t, p) in enumerate(zip(trajectory, plan)):
        for j in (2, 3, 4):
            if float(t[f"theta{j}_d"]) != float(p[f"theta{j}_rad"]):
                fail(f"trajectory.csv row {k + 2}: theta{j}_d = {t[f'theta{j}_d']}, the taught plan has "
                     f"{p[f'theta{j}_rad']}")
    # The repeat over the bus in lockstep is the in-process simulation of the taught plan, bit for bit.
    sim = subprocess.run([str(pathlib.Path(args.bin) / "excavator-sim"), "--config", str(out / "taught.toml"),
                          "--out", str(out / "sim"), "--quiet"], capture_output=True, text=True, timeout=60)
    if sim.returncode != 0:
        fail(f"excavator-sim with the taught plan exited {sim.returncode}: {sim.stderr}")
    simulated = list(csv.DictReader(open(out / "sim/trajectory.csv")))
    if len(simulated) != len(trajectory):
        fail(f"excavator-sim has {len(simulated)} samples, the repeat over the bus {len(trajectory)}")
    for k, (a, b) in enumerate(zip(trajectory, simulated)):
        for column in ("theta2", "theta3", "theta4", "dtheta2", "dtheta3", "dtheta4", "x_tip", "z_tip", "fx", "fz"):
            if a[column] != b[column]:
                fail(f"trajectory.csv row {k + 2}: {column} is {a[column]} over the bus, {b[column]} in excavator-sim")
    print(f"ok: repeat ||e||/N = {errors} rad (paper {paper}), theta_d = the taught plan for {len(trajectory)} rows")


if __name__ == "__main__":
    main()
