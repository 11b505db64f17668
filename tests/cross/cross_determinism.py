#!/usr/bin/python3
"""Does the ARM build of the digging experiment give the host's results?

Runs excavator-sim from a host bin directory and from a cross-compiled bin directory (under
qemu-user) for the homogeneous and the bilayered soil, compares their trajectory.csv and
summary.json, and prints the largest difference of every column and summary figure. Also runs
`--help` of the cross-built bus programs under the emulator: they must start on the target.

  cross_determinism.py HOST_BIN CROSS_BIN QEMU [--sysroot DIR | --no-sysroot [--dynamic-reference EXE]]
                       [--expect MODE] [--work DIR]
  cross_determinism.py HOST_BIN --measure-host-spread N

--expect bit-identical   both files byte for byte equal (what aarch64 gives, toolchains/).
--expect tolerance       the tolerances below (what armhf gives; see WHY below).
--measure-host-spread N  how much the host's own run moves under N one-ulp changes of a plant
                         parameter: the measurement the tolerances come from.
--no-sysroot             the cross programs are fully static (preset aarch64-static): run them
                         under QEMU without -L, i.e. with no target loader or C library at all.
                         Each must be an ELF without a program interpreter; with
                         --dynamic-reference, that dynamic program must fail to start the same
                         way (proof that nothing of the target's libc was within reach).

Exit codes: 0 the results agree as expected; 1 they do not; 2 bad arguments or a program failed.

WHY NOT ALWAYS BIT-IDENTICAL (measured on Debian 12, glibc 2.36, GCC 12, Eigen 3.4.0):
the three builds round differently in exactly two places, both outside the project's code.
  * glibc's libm comes in two numeric families: compiled with fused multiply-add (x86-64's
    ifunc variants chosen on CPUs with FMA, and all of aarch64) and without (x86-64's baseline
    variants, armhf). sin, cos, atan2, acos and pow differ between the families by one ulp on
    0.03-0.08 % of arguments; sqrt and log agree.
  * Eigen vectorises double products with SSE2 on x86-64 and NEON on aarch64 (made unfused by
    toolchains/aarch64-linux-gnu.cmake, so it matches SSE2), and not at all on armhf, where
    the scalar order of the sums differs in the last bit.
Proof: a host build with -DEIGEN_DONT_VECTORIZE run under
GLIBC_TUNABLES=glibc.cpu.hwcaps=-AVX2,-FMA equals the armhf build bit for bit, both soils.
The closed loop then amplifies these last-bit differences: they grow about e-fold every 40 ms
through the drag and the curl (samples 100-180) until the bus codec's quantizers (1e-5 rad
encoders, 10 N force sensor, 16 N set-points) round them to whole steps. The host's own run
does the same under a one-ulp change of the plant's bucket inertia or arm mass: over 60 such
runs per soil (--measure-host-spread 30), ||e_i||2/N moved by up to 3.3 %, theta by up to
7.6e-4 rad, the tip by up to 1.4 mm, the soil volume by 1.2e-4 relative, the largest cylinder
force by 16 % and the largest tip error by 28 %. The tolerances are 1.5 x that spread: a
tighter one would fail because libm rounded one sin() the other way, not because the target
computes anything differently. The figures that do not pass through the loop (the plan, the
controller's feedforward and expectations) must agree to 1e-12 of their scale (measured:
2.3e-16), and both builds must meet the paper's table.
"""

import argparse
import csv
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile

SCENARIOS = ("homogeneous", "bilayered")

# Columns computed from the plan alone (desired trajectory, expected load, feedforward): no
# feedback, so libm's one-ulp differences stay one ulp. Relative to the column's largest value.
OPEN_LOOP_COLUMNS = (
    "t", "theta2_d", "theta3_d", "theta4_d", "dtheta2_d", "dtheta3_d", "dtheta4_d",
    "ddtheta2_d", "ddtheta3_d", "ddtheta4_d", "x_tip_d", "z_tip_d", "fx_d", "fz_d",
    "tau_ff2", "tau_ff3", "tau_ff4", "bucket_mass_d")
OPEN_LOOP_RELATIVE_TOLERANCE = 1e-12

# Closed-loop columns with an absolute tolerance (1.5 x the host's own one-ulp spread, above).
CLOSED_LOOP_ABSOLUTE_TOLERANCE = {
    "theta2": 1.2e-3, "theta3": 1.2e-3, "theta4": 1.2e-3,  # rad
    "x_tip": 2.1e-3, "z_tip": 2.1e-3,                       # m
}

# Summary figures with a relative tolerance (1.5 x the host's own one-ulp spread, above).
SUMMARY_RELATIVE_TOLERANCE = {
    "error_norm_over_n_rad": 5e-2,
    "soil_volume_m3": 2e-4,
}
# Printed, not gated: maxima that fall in the loop's most sensitive phase (one-ulp spread on
# the host: max_tip_error_m 28 %, max_abs_cylinder_force_N 16 %, max_abs_error_rad 1e-7).
SUMMARY_PRINTED_ONLY = ("max_abs_error_rad", "max_tip_error_m", "max_abs_cylinder_force_N")

# ELF e_machine -> the Debian cross sysroot qemu-user needs for the dynamic loader and libc.
SYSROOT_OF_ELF_MACHINE = {183: "/usr/aarch64-linux-gnu", 40: "/usr/arm-linux-gnueabihf"}

BUS_PROGRAMS = ("excavator-controller", "excavator-plant")


class RunFailed(Exception):
    pass


def elf_machine(path):
    with open(path, "rb") as f:
        header = f.read(20)
    if header[:4] != b"\x7fELF":
        raise RunFailed(f"{path}: not an ELF executable")
    byte_order = "<" if header[5] == 1 else ">"
    return struct.unpack(byte_order + "H", header[18:20])[0]


def run(command, what):
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    if result.returncode != 0:
        raise RunFailed(f"{what}: exit {result.returncode}\n  command: {' '.join(command)}\n"
                        f"  stderr: {result.stderr.strip()[:2000]}")
    return result


def run_sim(prefix, bin_dir, scenario, out_dir, extra=()):
    command = [*prefix, os.path.join(bin_dir, "excavator-sim"), "--scenario", scenario,
               "--out", out_dir, "--quiet", *extra]
    run(command, f"excavator-sim --scenario {scenario} ({bin_dir})")
    return out_dir


def read_trajectory(run_dir):
    with open(os.path.join(run_dir, "trajectory.csv"), newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, [[float(x) for x in row] for row in body]


def read_summary(run_dir):
    with open(os.path.join(run_dir, "summary.json")) as f:
        return json.load(f)


def as_list(value):
    return value if isinstance(value, list) else [value]


def column_differences(host_dir, cross_dir):
    """Per column: (largest |difference|, largest |host value|, first differing sample)."""
    header, host = read_trajectory(host_dir)
    cross_header, cross = read_trajectory(cross_dir)
    if header != cross_header or len(host) != len(cross):
        raise RunFailed(f"trajectory.csv layouts differ: {len(host)} rows of {len(header)} columns "
                        f"vs {len(cross)} rows of {len(cross_header)}")
    table = {}
    for j, name in enumerate(header):
        diffs = [abs(h[j] - c[j]) for h, c in zip(host, cross)]
        first = next((k for k, d in enumerate(diffs) if d != 0.0), None)
        table[name] = (max(diffs), max(abs(h[j]) for h in host), first)
    return table


def summary_differences(host_dir, cross_dir):
    """Per summary figure: (largest relative difference, host values, cross values)."""
    host, cross = read_summary(host_dir), read_summary(cross_dir)
    table = {}
    for key in (*SUMMARY_RELATIVE_TOLERANCE, *SUMMARY_PRINTED_ONLY):
        h, c = as_list(host[key]), as_list(cross[key])
        table[key] = (max(abs(a - b) / abs(a) if a != 0 else abs(b) for a, b in zip(h, c)), h, c)
    return table, host, cross


def files_identical(host_dir, cross_dir):
    same = {}
    for name in ("trajectory.csv", "summary.json"):
        with open(os.path.join(host_dir, name), "rb") as a, open(os.path.join(cross_dir, name), "rb") as b:
            same[name] = a.read() == b.read()
    return same


def meets_paper(summary):
    return all(e <= p for e, p in zip(summary["error_norm_over_n_rad"], summary["paper_error_norm_over_n_rad"]))


def compare_scenario(scenario, host_dir, cross_dir, expect):
    """Prints the figures of one scenario; returns the list of failed checks."""
    failures = []
    same = files_identical(host_dir, cross_dir)
    columns = column_differences(host_dir, cross_dir)
    summary, host_summary, cross_summary = summary_differences(host_dir, cross_dir)
    print(f"== {scenario}: trajectory.csv {'bit-identical' if same['trajectory.csv'] else 'differs'}, "
          f"summary.json {'bit-identical' if same['summary.json'] else 'differs'}")
    print(f"   {'column':14s} {'max |diff|':>10s} {'relative':>9s} {'first':>5s}  check")
    for name, (diff, scale, first) in columns.items():
        check = ""
        if expect == "tolerance" and name in OPEN_LOOP_COLUMNS:
            limit = OPEN_LOOP_RELATIVE_TOLERANCE * scale
            ok = diff <= limit
            check = f"<= {limit:.1e} (1e-12 of scale) {'ok' if ok else 'FAIL'}"
            if not ok:
                failures.append(f"{scenario}: open-loop column {name} differs by {diff:.3e} > {limit:.3e}")
        elif expect == "tolerance" and name in CLOSED_LOOP_ABSOLUTE_TOLERANCE:
            limit = CLOSED_LOOP_ABSOLUTE_TOLERANCE[name]
            ok = diff <= limit
            check = f"<= {limit:.1e} {'ok' if ok else 'FAIL'}"
            if not ok:
                failures.append(f"{scenario}: column {name} differs by {diff:.3e} > {limit:.1e}")
        relative = diff / scale if scale else 0.0
        print(f"   {name:14s} {diff:10.3e} {relative:9.2e} {first if first is not None else '-':>5}  {check}")
    print(f"   {'summary':26s} {'max rel diff':>12s}  host -> cross")
    for key, (rel, h, c) in summary.items():
        check = ""
        if expect == "tolerance" and key in SUMMARY_RELATIVE_TOLERANCE:
            limit = SUMMARY_RELATIVE_TOLERANCE[key]
            ok = rel <= limit
            check = f"  <= {limit:.0e} {'ok' if ok else 'FAIL'}"
            if not ok:
                failures.append(f"{scenario}: {key} differs by {rel:.3e} relative > {limit:.0e}")
        values = ", ".join(f"{a:.6g}->{b:.6g}" for a, b in zip(h, c))
        print(f"   {key:26s} {rel:12.2e}  {values}{check}")
    for who, s in (("host", host_summary), ("cross", cross_summary)):
        if not meets_paper(s):
            failures.append(f"{scenario}: the {who} build misses the paper's table: "
                            f"{s['error_norm_over_n_rad']} > {s['paper_error_norm_over_n_rad']}")
    if expect == "bit-identical":
        for name, equal in same.items():
            if not equal:
                failures.append(f"{scenario}: {name} is not bit-identical to the host's")
    return failures


def program_interpreter(path):
    """The PT_INTERP path of an ELF executable (its dynamic loader), or None if it is static."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:4] != b"\x7fELF":
        raise RunFailed(f"{path}: not an ELF executable")
    order = "<" if data[5] == 1 else ">"
    # ELF header: e_phoff, e_phentsize, e_phnum; program header: p_type, p_offset, p_filesz.
    if data[4] == 2:  # ELFCLASS64
        word, phoff_at, phnum_at, offset_at, size_at = "Q", 32, 54, 8, 32
    else:
        word, phoff_at, phnum_at, offset_at, size_at = "I", 28, 42, 4, 16
    phoff, = struct.unpack_from(order + word, data, phoff_at)
    phentsize, phnum = struct.unpack_from(order + "HH", data, phnum_at)
    for k in range(phnum):
        entry = phoff + k * phentsize
        p_type, = struct.unpack_from(order + "I", data, entry)
        if p_type == 3:  # PT_INTERP
            offset, = struct.unpack_from(order + word, data, entry + offset_at)
            size, = struct.unpack_from(order + word, data, entry + size_at)
            return data[offset:offset + size].rstrip(b"\0").decode()
    return None


def check_static(cross_bin, qemu, dynamic_reference):
    """--no-sysroot: every program static, and a dynamic one cannot start without -L."""
    failures = []
    for program in ("excavator-sim", *BUS_PROGRAMS):
        interpreter = program_interpreter(os.path.join(cross_bin, program))
        print(f"== {program}: {'static, no program interpreter' if interpreter is None else 'dynamic: ' + interpreter}")
        if interpreter is not None:
            failures.append(f"{program} is not static: it needs {interpreter}")
    if dynamic_reference:
        result = subprocess.run([qemu, dynamic_reference, "--version"], capture_output=True, text=True, check=False)
        print(f"== the dynamic {dynamic_reference} under {os.path.basename(qemu)} without -L: exit "
              f"{result.returncode} ({result.stderr.strip()[:120]!r})")
        if result.returncode == 0:
            failures.append(f"{dynamic_reference} starts without -L: the target's libc is reachable, so the "
                            "static check proves nothing")
    result = subprocess.run([qemu, os.path.join(cross_bin, "excavator-sim"), "--version"],
                            capture_output=True, text=True, check=False)
    print(f"== static excavator-sim --version under {os.path.basename(qemu)} without -L: exit {result.returncode}, "
          f"{result.stdout.strip()!r}")
    if result.returncode != 0 or not result.stdout.startswith("excavator-sim"):
        failures.append(f"static excavator-sim --version: exit {result.returncode}, {result.stderr.strip()[:200]!r}")
    return failures


def check_bus_programs_start(prefix, cross_bin):
    """The bus programs' --help under the emulator: exit 0 and their usage line."""
    failures = []
    for program in BUS_PROGRAMS:
        path = os.path.join(cross_bin, program)
        if not os.path.exists(path):
            failures.append(f"{path} was not built")
            continue
        result = subprocess.run([*prefix, path, "--help"], capture_output=True, text=True, check=False)
        ok = result.returncode == 0 and result.stdout.startswith(f"usage: {program}")
        print(f"== {program} --help under {os.path.basename(prefix[0])}: exit {result.returncode}, "
              f"{len(result.stdout.splitlines())} lines{'' if ok else ' FAIL'}")
        if not ok:
            failures.append(f"{program} --help: exit {result.returncode}, stdout starts "
                            f"{result.stdout[:60]!r}, stderr {result.stderr.strip()[:200]!r}")
    return failures


def host_libm_is_fma_family():
    """glibc picks its FMA-compiled libm on x86-64 CPUs with FMA, unless tunables forbid it."""
    if "-FMA" in os.environ.get("GLIBC_TUNABLES", ""):
        return False
    try:
        with open("/proc/cpuinfo") as f:
            flags = next((line for line in f if line.startswith("flags")), "")
    except OSError:
        return False
    return " fma" in flags


def measure_host_spread(host_bin, perturbations, work):
    """Largest change of the host's own results under one-ulp changes of plant parameters."""
    ulp = 2.0 ** -52
    for scenario in SCENARIOS:
        base = run_sim([], host_bin, scenario, os.path.join(work, f"spread-{scenario}-base"))
        header, base_rows = read_trajectory(base)
        base_summary = read_summary(base)
        column_spread = [0.0] * len(header)
        summary_spread = {k: 0.0 for k in (*SUMMARY_RELATIVE_TOLERANCE, *SUMMARY_PRINTED_ONLY)}
        runs = 0
        for k in range(1, perturbations + 1):
            for table, key, value in (("bucket", "inertia_about_com_kg_m2", 60.0), ("arm", "mass_kg", 735.0)):
                config = os.path.join(work, "one_ulp.toml")
                with open(config, "w") as f:
                    f.write(f"[plant.model.{table}]\n{key} = {value * (1.0 + k * ulp)!r}\n")
                out = run_sim([], host_bin, scenario, os.path.join(work, f"spread-{scenario}"), ("--config", config))
                _, rows = read_trajectory(out)
                summary = read_summary(out)
                for j in range(len(header)):
                    column_spread[j] = max(column_spread[j], max(abs(a[j] - b[j]) for a, b in zip(base_rows, rows)))
                for s in summary_spread:
                    summary_spread[s] = max(summary_spread[s], max(
                        abs(a - b) / abs(a) for a, b in zip(as_list(base_summary[s]), as_list(summary[s])) if a != 0))
                runs += 1
        print(f"== {scenario}: {runs} runs, plant bucket inertia / arm mass changed by k ulp, k = 1..{perturbations}")
        print("   " + "  ".join(f"{n}={v:.1e}" for n, v in zip(header, column_spread) if v > 0))
        print("   " + "  ".join(f"{n}={v:.1e} (relative)" for n, v in summary_spread.items()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("host_bin", help="bin directory of the host build")
    parser.add_argument("cross_bin", nargs="?", help="bin directory of the cross build")
    parser.add_argument("qemu", nargs="?", help="qemu-user binary, e.g. /usr/bin/qemu-aarch64-static")
    parser.add_argument("--sysroot", help="target root for qemu -L (default: Debian's, from the ELF machine)")
    parser.add_argument("--no-sysroot", action="store_true",
                        help="fully static cross programs: run them without -L (no target libc)")
    parser.add_argument("--dynamic-reference", metavar="EXE",
                        help="with --no-sysroot: a dynamic target program that must fail to start without -L")
    parser.add_argument("--expect", choices=("bit-identical", "tolerance"), default="tolerance")
    parser.add_argument("--work", help="keep the runs in this directory (default: a temporary one, removed)")
    parser.add_argument("--measure-host-spread", type=int, metavar="N")
    args = parser.parse_args()

    work = args.work or tempfile.mkdtemp(prefix="cross-determinism-")
    os.makedirs(work, exist_ok=True)
    try:
        if args.measure_host_spread:
            measure_host_spread(args.host_bin, args.measure_host_spread, work)
            return 0
        if not args.cross_bin or not args.qemu:
            parser.error("CROSS_BIN and QEMU are needed unless --measure-host-spread is given")
        expect = args.expect
        if expect == "bit-identical" and not host_libm_is_fma_family():
            # Measured equal only against the FMA-compiled libm family (docstring): on an x86-64
            # host without FMA the host itself rounds like armhf, so only the tolerances hold.
            print("NOTE: this host's libm is glibc's non-FMA family; checking the tolerances instead "
                  "of bit identity")
            expect = "tolerance"
        if args.no_sysroot:
            prefix = [args.qemu]
            print(f"host {args.host_bin}  vs  static cross {args.cross_bin} under {args.qemu} without -L; expect {expect}")
            failures = check_static(args.cross_bin, args.qemu, args.dynamic_reference)
        else:
            sysroot = args.sysroot or SYSROOT_OF_ELF_MACHINE.get(elf_machine(os.path.join(args.cross_bin, "excavator-sim")))
            if sysroot is None:
                raise RunFailed("unknown target architecture: give --sysroot")
            prefix = [args.qemu, "-L", sysroot]
            print(f"host {args.host_bin}  vs  cross {args.cross_bin} under {args.qemu} -L {sysroot}; expect {expect}")
            failures = []
        failures += check_bus_programs_start(prefix, args.cross_bin)
        for scenario in SCENARIOS:
            host_dir = run_sim([], args.host_bin, scenario, os.path.join(work, f"host-{scenario}"))
            cross_dir = run_sim(prefix, args.cross_bin, scenario, os.path.join(work, f"cross-{scenario}"))
            failures += compare_scenario(scenario, host_dir, cross_dir, expect)
        if failures:
            print("FAILED:\n  " + "\n  ".join(failures))
            return 1
        print(f"PASSED ({expect})")
        return 0
    except RunFailed as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    finally:
        if not args.work:
            shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())
