#!/usr/bin/python3
"""The controller's footprint per target: what docs/PERFORMANCE.md ("Footprint") reports.

    tools/vcan-sandbox -- tests/cross/footprint.py --host-bin BUILD/bin
        [--cross aarch64=build-aarch64/bin] [--cross armhf=build-armhf/bin] [--work DIR]
        [--max-text-bytes N] [--max-stack-bytes N]

For the host build and every --cross build of excavator-controller:
  size      text, data and bss of the stripped program (binutils `size` of the target)
  peak RSS  the peak resident set of the controller's process over a whole lockstep dig on
            vcan0 against the host's plant (/usr/bin/time's maximum RSS). The program locks
            all its memory (mlockall), so natively this is everything it maps. Under qemu-user
            it is the emulator's process, whose mlockall also locks qemu's own buffers: a
            figure about qemu, printed next to qemu running the program's --version (no lock).
  images    what mlockall locks of the program's files: the loadable segments of the program
            and of every shared library it needs (the target's, from /usr/<triple>/lib), page
            by page. Computed from the ELF files, not measured.
  target    the resident estimate for the target: its images plus what the host's measured
            peak RSS holds beyond the host's images (heap, stack, the loader's data), which the
            same program allocates alike on every architecture.
  stack     the high-water mark of the control loop's thread (the main thread) over a second
            dig, by fill and scan: tests/cross/stack_high_water.cpp, preloaded, paints 1 MiB
            below main()'s caller and finds the deepest word the dig overwrote. A separate
            dig, because the painted pages are locked into memory and would count as resident.
The ARM controllers run through tools/hil/cross-controller-bin (with its socket shim).
Runs inside tools/vcan-sandbox (it needs vcan0). With --max-text-bytes / --max-stack-bytes,
exits 1 if a controller exceeds them (the resident figure is printed, never gated: under
qemu it measures the emulator).

Exit codes: 0 measured (and within the limits); 1 a limit exceeded; 2 bad arguments or a run failed.
"""
import argparse
import os
import shutil
import subprocess
import sys

ROOT = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
RUN_ON_BUS = os.path.join(ROOT, "tools", "hil", "run-on-bus")
CROSS_BIN_DIR = os.path.join(ROOT, "tools", "hil", "cross-controller-bin")
STACK_PROBE_SOURCE = os.path.join(os.path.dirname(os.path.realpath(__file__)), "stack_high_water.cpp")
TRIPLES = {"aarch64": "aarch64-linux-gnu", "armhf": "arm-linux-gnueabihf"}
QEMU = {"aarch64": "qemu-aarch64-static", "armhf": "qemu-arm-static"}
DIG_TIMEOUT_S = 600


class RunFailed(Exception):
    pass


def run(command, what, env=None):
    result = subprocess.run(command, capture_output=True, text=True, check=False, env=env)
    if result.returncode != 0:
        raise RunFailed(f"{what}: exit {result.returncode}\n  command: {' '.join(command)}\n"
                        f"  output: {(result.stdout + result.stderr).strip()[-2000:]}")
    return result


def tool(arch, name):
    return name if arch == "host" else f"{TRIPLES[arch]}-{name}"


def stripped_size(arch, program, work):
    stripped = os.path.join(work, f"excavator-controller.{arch}.stripped")
    shutil.copyfile(program, stripped)
    run([tool(arch, "strip"), stripped], f"strip {program}")
    lines = run([tool(arch, "size"), stripped], f"size {stripped}").stdout.splitlines()
    text, data, bss = (int(x) for x in lines[1].split()[:3])
    return {"text": text, "data": data, "bss": bss, "file": os.path.getsize(stripped)}


LIBRARY_DIRS = {"host": ("/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu", "/lib64"),
                "aarch64": ("/usr/aarch64-linux-gnu/lib",), "armhf": ("/usr/arm-linux-gnueabihf/lib",)}
PAGE = 4096


def mapped_images_kib(arch, program):
    """Loadable segments of PROGRAM and of the shared libraries it needs, in whole pages, KiB."""
    def find(name):
        for directory in LIBRARY_DIRS[arch]:
            if os.path.exists(os.path.join(directory, name)):
                return os.path.realpath(os.path.join(directory, name))
        raise RunFailed(f"{name}, needed by the {arch} controller, is in none of {LIBRARY_DIRS[arch]}")

    total, seen, pending = 0, set(), [os.path.realpath(program)]
    while pending:
        path = pending.pop()
        if path in seen:
            continue
        seen.add(path)
        for line in run(["readelf", "-lW", path], f"readelf -l {path}").stdout.splitlines():
            fields = line.split()
            if fields and fields[0] == "LOAD":  # Type Offset VirtAddr PhysAddr FileSiz MemSiz Flg Align
                start, size = int(fields[2], 16), int(fields[5], 16)
                total += (start + size + PAGE - 1) // PAGE * PAGE - start // PAGE * PAGE
            elif "[Requesting program interpreter:" in line:
                pending.append(find(os.path.basename(line.split(":", 1)[1].strip(" ]"))))
        for line in run(["readelf", "-dW", path], f"readelf -d {path}").stdout.splitlines():
            if "(NEEDED)" in line:
                pending.append(find(line.split("[", 1)[1].rstrip("]")))
    return total // 1024


def stack_probe_library(arch, work):
    library = os.path.join(work, f"libstack_high_water.{arch}.so")
    run([tool(arch, "g++"), "-std=c++20", "-O2", "-Wall", "-Wextra", "-Werror", "-shared", "-fPIC", "-o", library,
         STACK_PROBE_SOURCE],
        f"building {os.path.basename(library)}")
    return library


def host_bin_dir(host_bin, work, wrap_env):
    """HOST_BIN's programs, with excavator-controller wrapped like cross-controller-bin does."""
    out = os.path.join(work, "host-bin")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(out)
    for name in os.listdir(host_bin):
        if name.startswith("excavator-") and name != "excavator-controller":
            os.symlink(os.path.join(host_bin, name), os.path.join(out, name))
    script = os.path.join(out, "excavator-controller")
    with open(script, "w") as f:
        f.write("#!/bin/sh\n# The host's controller, wrapped for tests/cross/footprint.py.\n"
                f"exec env ${{{wrap_env}:-}} ${{CROSS_CONTROLLER_WRAP:-}} {os.path.join(host_bin, 'excavator-controller')} \"$@\"\n")
    os.chmod(script, 0o755)
    return out


def dig(bin_dir, out, env):
    shutil.rmtree(out, ignore_errors=True)
    try:
        result = subprocess.run([RUN_ON_BUS, bin_dir, out, "lockstep", "homogeneous"], capture_output=True, text=True,
                                check=False, env=env, timeout=DIG_TIMEOUT_S)
    except subprocess.TimeoutExpired as expired:
        raise RunFailed(f"the lockstep dig in {out} did not end within {DIG_TIMEOUT_S} s (see {out}/controller.out)") \
            from expired
    if result.returncode != 0:
        raise RunFailed(f"the lockstep dig in {out} did not finish: run-on-bus exit {result.returncode}\n"
                        f"  {result.stderr.strip()[-1500:]}")


def max_rss_kib(path):
    with open(path) as f:
        return int(f.read().split()[-1])


def measure(arch, bin_dir, host_bin, work):
    program = os.path.join(bin_dir, "excavator-controller")
    figures = stripped_size(arch, program, work)
    library = stack_probe_library(arch, work)
    rss_file = os.path.join(work, f"rss.{arch}")
    stack_file = os.path.join(work, f"stack.{arch}")
    env = dict(os.environ)
    if arch == "host":
        dig_bin = host_bin_dir(host_bin, work, "FOOTPRINT_PRELOAD")
    else:
        dig_bin = os.path.join(work, f"{arch}-bin")
        run([CROSS_BIN_DIR, arch, host_bin, bin_dir, dig_bin], f"cross-controller-bin {arch}")
        baseline = os.path.join(work, f"rss-version.{arch}")
        run(["/usr/bin/time", "-f", "%M", "-o", baseline, QEMU[arch], "-L", f"/usr/{TRIPLES[arch]}", program, "--version"],
            f"{arch} excavator-controller --version under qemu")
        figures["qemu_version_rss_kib"] = max_rss_kib(baseline)

    dig(dig_bin, os.path.join(work, f"dig-rss.{arch}"),
        dict(env, CROSS_CONTROLLER_WRAP=f"/usr/bin/time -f %M -o {rss_file}"))
    figures["rss_kib"] = max_rss_kib(rss_file)

    if os.path.exists(stack_file):
        os.remove(stack_file)
    stack_env = dict(env, STACK_HIGH_WATER_REPORT=stack_file)
    if arch == "host":
        stack_env["FOOTPRINT_PRELOAD"] = f"LD_PRELOAD={library}"
    else:
        stack_env["CROSS_CONTROLLER_PRELOAD"] = library
        stack_env["CROSS_CONTROLLER_QEMU_ARGS"] = f"-E STACK_HIGH_WATER_REPORT={stack_file}"
    dig(dig_bin, os.path.join(work, f"dig-stack.{arch}"), stack_env)
    with open(stack_file) as f:
        words = f.read().split()
    figures["stack_bytes"], figures["painted_bytes"] = int(words[1]), int(words[3])
    figures["images_kib"] = mapped_images_kib(arch, program)
    return figures


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--host-bin", required=True, help="the host build's bin directory (plant, recorder)")
    parser.add_argument("--cross", action="append", default=[], metavar="ARCH=BIN",
                        help="a cross build's bin directory: aarch64=… or armhf=…")
    parser.add_argument("--work", default="/tmp/excavator-footprint")
    parser.add_argument("--max-text-bytes", type=int)
    parser.add_argument("--max-stack-bytes", type=int)
    args = parser.parse_args()
    targets = [("host", os.path.realpath(args.host_bin))]
    for item in args.cross:
        arch, _, path = item.partition("=")
        if arch not in TRIPLES or not path:
            parser.error(f"--cross {item!r}: expected aarch64=BIN or armhf=BIN")
        targets.append((arch, os.path.realpath(path)))
    os.makedirs(args.work, exist_ok=True)
    failures = []
    try:
        print(f"{'target':8s} {'text':>8s} {'data':>6s} {'bss':>5s} {'stripped':>9s} {'peak RSS (time -v)':>19s} "
              f"{'qemu --version':>15s} {'images':>10s} {'target est.':>12s} {'stack high water':>17s}")
        host_beyond_images_kib = None
        for arch, bin_dir in targets:
            f = measure(arch, bin_dir, targets[0][1], args.work)
            if arch == "host":
                host_beyond_images_kib = f["rss_kib"] - f["images_kib"]
            qemu = f"{f['qemu_version_rss_kib']} KiB" if "qemu_version_rss_kib" in f else "(native)"
            estimate = f["images_kib"] + host_beyond_images_kib
            bound = " (lower bound)" if f["stack_bytes"] >= f["painted_bytes"] else ""
            print(f"{arch:8s} {f['text']:8d} {f['data']:6d} {f['bss']:5d} {f['file']:9d} {f['rss_kib']:15d} KiB "
                  f"{qemu:>15s} {f['images_kib']:6d} KiB {estimate:8d} KiB {f['stack_bytes']:11d} bytes{bound}")
            if args.max_text_bytes and f["text"] > args.max_text_bytes:
                failures.append(f"{arch}: text {f['text']} bytes > {args.max_text_bytes}")
            if args.max_stack_bytes and (f["stack_bytes"] > args.max_stack_bytes or bound):
                failures.append(f"{arch}: stack high water {f['stack_bytes']} bytes > {args.max_stack_bytes}")
    except (RunFailed, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
