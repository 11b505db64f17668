#!/usr/bin/python3
"""Install tests: what `cmake --install` and the Debian packages ship works where it lands.

    install_test.py downstream --build-dir B --work W [--cmake CMAKE] [--cxx CXX]
    install_test.py unit       --build-dir B --work W [--cmake CMAKE]
    install_test.py privileges --build-dir B --work W      (inside tools/vcan-sandbox)

downstream  installs build B into a fresh prefix, checks the layout (programs, the
            configuration conffile equal to config/default.toml, the DBC, the unit, the CMake
            package), then configures, builds and runs tests/install/downstream against it:
            find_package(Excavator), every installed header compiled on its own, and a
            program whose kinematics, gains, controller step and CRC are checked by hand.
unit        installs the controller component, checks that the unit names the installed
            program and configuration, and runs `systemd-analyze verify` on an instance
            (excavator-controller@can0): it must print nothing at all. A copy with an unknown
            key must make it complain, or the check proves nothing.
privileges  runs the installed controller the way the unit does: an unprivileged user with
            no capabilities, under the unit's LimitRTPRIO and LimitMEMLOCK. It must open its
            CAN_RAW socket on vcan0 and get both SCHED_FIFO and locked memory; without the
            limits SCHED_FIFO must be refused (so the limits are what grant it).

Exit codes: 0 passed; 1 a check failed; 2 bad arguments or a step could not run.
"""
import argparse
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys

SOURCE = os.path.realpath(os.path.join(os.path.dirname(__file__), "..", ".."))
UNIT = "excavator-controller@.service"
PROGRAMS = ("excavator-controller", "excavator-plant", "excavator-sim", "excavator-bus-recorder",
            "excavator-hil-report", "excavator-gains")
NOBODY = "65534"


class Failure(Exception):
    pass


class CannotRun(Exception):
    pass


def check(condition, message):
    if not condition:
        raise Failure(message)
    print("  ok:", message)


def run(command, what, **kwargs):
    result = subprocess.run(command, capture_output=True, text=True, check=False, **kwargs)
    if result.returncode != 0:
        raise CannotRun(f"{what}: exit {result.returncode}\n  command: {' '.join(command)}\n"
                        f"  output: {(result.stdout + result.stderr).strip()[-3000:]}")
    return result


def fresh(path):
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def configured_prefix(build_dir):
    with open(os.path.join(build_dir, "CMakeCache.txt")) as f:
        for line in f:
            if line.startswith("CMAKE_INSTALL_PREFIX:"):
                return line.split("=", 1)[1].strip()
    raise CannotRun(f"{build_dir}: no CMAKE_INSTALL_PREFIX in CMakeCache.txt (not a configured build?)")


def install(args, prefix, component=None):
    # A build configured for /usr (tools/package) installs its configuration to the absolute
    # /etc whatever --prefix says (GNUInstallDirs): installing it here would change this machine.
    configured = configured_prefix(args.build_dir)
    if configured in ("/", "/usr") or configured.startswith("/opt"):
        raise CannotRun(f"{args.build_dir} is configured for CMAKE_INSTALL_PREFIX={configured}, whose configuration "
                        "goes to the absolute /etc: use a build with another prefix (the default /usr/local)")
    command = [args.cmake, "--install", args.build_dir, "--prefix", prefix]
    if component:
        command += ["--component", component]
    run(command, f"cmake --install {args.build_dir}" + (f" --component {component}" if component else ""))


def unit_settings(unit_file):
    """The unit's [Service] assignments, last one wins (systemd's rule for these keys)."""
    settings = {}
    with open(unit_file) as f:
        for line in f:
            match = re.match(r"^([A-Za-z]+)=(.*)$", line.strip())
            if match:
                settings[match.group(1)] = match.group(2)
    return settings


def case_downstream(args):
    prefix = fresh(os.path.join(args.work, "prefix"))
    install(args, prefix)
    for program in PROGRAMS:
        path = os.path.join(prefix, "bin", program)
        check(os.access(path, os.X_OK), f"bin/{program} is installed and executable")
    config = os.path.join(prefix, "etc", "excavator", "controller.toml")
    check(os.path.isfile(config) and filecmp.cmp(config, os.path.join(SOURCE, "config", "default.toml"), shallow=False),
          "etc/excavator/controller.toml is config/default.toml")
    check(filecmp.cmp(os.path.join(prefix, "share", "excavator", "excavator.dbc"),
                      os.path.join(SOURCE, "hal", "excavator.dbc"), shallow=False),
          "share/excavator/excavator.dbc is hal/excavator.dbc")
    check(os.path.isfile(os.path.join(prefix, "lib", "systemd", "system", UNIT)), f"lib/systemd/system/{UNIT}")
    configs = [os.path.join(d, f) for d, _, files in os.walk(prefix) for f in files if f == "ExcavatorConfig.cmake"]
    check(len(configs) == 1, f"one ExcavatorConfig.cmake ({[os.path.relpath(c, prefix) for c in configs]})")
    # The configuration is read before the bus is opened: exit 5 (no such interface) means the
    # installed file was accepted, 2 that it was refused.
    result = subprocess.run([os.path.join(prefix, "bin", "excavator-controller"), "--config", config,
                             "--can", "nosuchcan0", "--quiet"], capture_output=True, text=True, check=False)
    check(result.returncode == 5, f"the installed controller accepts the installed configuration (exit "
                                  f"{result.returncode}: {result.stderr.strip()[:160]!r})")

    build = fresh(os.path.join(args.work, "downstream-build"))
    configure = [args.cmake, "-S", os.path.join(SOURCE, "tests", "install", "downstream"), "-B", build,
                 f"-DCMAKE_PREFIX_PATH={prefix}", "-DCMAKE_BUILD_TYPE=Release"]
    if args.cxx:
        configure.append(f"-DCMAKE_CXX_COMPILER={args.cxx}")
    run(configure, "configuring the downstream project with find_package(Excavator)")
    print("  ok: the downstream project finds the package")
    run([args.cmake, "--build", build, "-j", "2"], "building the downstream project")
    print("  ok: every installed header compiles on its own; the downstream program links")
    result = subprocess.run([os.path.join(build, "downstream")], capture_output=True, text=True, check=False)
    print("  " + result.stdout.strip().replace("\n", "\n  "))
    check(result.returncode == 0, f"the downstream program's checks pass (exit {result.returncode})")


def verify_output(unit_file, instance_dir):
    """systemd-analyze verify on the unit as instance @can0; its complete output."""
    instance = os.path.join(fresh(instance_dir), UNIT.replace("@.", "@can0."))
    shutil.copyfile(unit_file, instance)
    result = subprocess.run(["systemd-analyze", "verify", instance], capture_output=True, text=True, check=False)
    return result.returncode, (result.stdout + result.stderr).strip()


def case_unit(args):
    prefix = fresh(os.path.join(args.work, "prefix-unit"))
    install(args, prefix, component="controller")
    unit_file = os.path.join(prefix, "lib", "systemd", "system", UNIT)
    check(os.path.isfile(unit_file), f"the controller component installs lib/systemd/system/{UNIT}")
    settings = unit_settings(unit_file)
    exec_start = settings.get("ExecStart", "")
    check(exec_start.startswith(os.path.join(prefix, "bin", "excavator-controller") + " --can %i "),
          f"ExecStart runs the installed program on the instance's interface ({exec_start[:80]}…)")
    check(f"--config {os.path.join(prefix, 'etc', 'excavator', 'controller.toml')} " in exec_start,
          "ExecStart reads the installed etc/excavator/controller.toml")
    check(settings.get("DynamicUser") == "yes" and settings.get("CapabilityBoundingSet") == "",
          "a dynamic user without any capability")

    status, output = verify_output(unit_file, os.path.join(args.work, "verify"))
    print("  systemd-analyze verify: exit", status, "output:", output or "(none)")
    check(status == 0 and output == "", "systemd-analyze verify excavator-controller@can0.service: clean")

    broken = os.path.join(args.work, "broken.service")
    with open(unit_file) as f, open(broken, "w") as g:
        g.write(f.read().replace("[Service]\n", "[Service]\nNoSuchSetting=1\n", 1))
    status, output = verify_output(broken, os.path.join(args.work, "verify-broken"))
    check("NoSuchSetting" in output, "the same check catches a unit with an unknown key")


def controller_json(path):
    with open(os.path.join(path, "controller.json")) as f:
        return json.load(f)


def run_unprivileged(program, out, limits):
    """The controller as the unit starts it: a user of its own, no capabilities, the limits."""
    fresh(out)
    os.chmod(out, 0o777)
    overlay = os.path.join(out, "short_wait.toml")
    with open(overlay, "w") as f:
        f.write("[runtime]\nplant_wait_timeout_s = 0.5\n")  # no plant here: give up quickly
    drop = ["setpriv", f"--reuid={NOBODY}", f"--regid={NOBODY}", "--clear-groups", "--inh-caps=-all",
            "--bounding-set=-all", "--no-new-privs", "--"]
    command = drop + [program, "--can", os.environ.get("VCAN_SANDBOX_IFACE", "vcan0"), "--mode", "realtime",
                      "--config", overlay, "--fifo-priority", limits["fifo_priority"], "--out", out, "--quiet"]
    if limits.get("rtprio"):
        command = ["prlimit", f"--rtprio={limits['rtprio']}:{limits['rtprio']}",
                   f"--memlock={limits['memlock']}:{limits['memlock']}"] + command
    result = subprocess.run(command, capture_output=True, text=True, check=False)
    print(f"  {'with' if limits.get('rtprio') else 'without'} the unit's limits: exit {result.returncode}, "
          f"stderr {result.stderr.strip()!r}")
    # Exit 3: no plant answered, safe hold: the bus was open and the loop ran.
    check(result.returncode == 3 and "cannot open CAN" not in result.stderr,
          "the unprivileged controller opened its CAN_RAW socket and ran its loop (safe hold: no plant)")
    return controller_json(out)


def case_privileges(args):
    if os.geteuid() != 0:
        raise CannotRun("the privileges case must start as root to drop to another user (run it in tools/vcan-sandbox)")
    prefix = fresh(os.path.join(args.work, "prefix-privileges"))
    install(args, prefix, component="controller")
    os.chmod(args.work, 0o755)
    settings = unit_settings(os.path.join(prefix, "lib", "systemd", "system", UNIT))
    memlock = settings.get("LimitMEMLOCK", "")
    limits = {"rtprio": settings.get("LimitRTPRIO", ""), "memlock": "unlimited" if memlock == "infinity" else memlock,
              "fifo_priority": re.search(r"EXCAVATOR_FIFO_PRIORITY=(\d+)", open(
                  os.path.join(prefix, "lib", "systemd", "system", UNIT)).read()).group(1)}
    check(limits["rtprio"] and limits["memlock"], f"the unit sets LimitRTPRIO={limits['rtprio']} and LimitMEMLOCK={memlock}")
    program = os.path.join(prefix, "bin", "excavator-controller")
    granted = run_unprivileged(program, os.path.join(args.work, "out-with-limits"), limits)
    check(granted["fifo_scheduling"], f"SCHED_FIFO {limits['fifo_priority']} granted under LimitRTPRIO={limits['rtprio']}")
    check(granted["memory_locked"], f"memory locked under LimitMEMLOCK={memlock}")
    refused = run_unprivileged(program, os.path.join(args.work, "out-without-limits"),
                               {"fifo_priority": limits["fifo_priority"]})
    check(not refused["fifo_scheduling"], "without LimitRTPRIO the same request is refused")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("case", choices=("downstream", "unit", "privileges"))
    parser.add_argument("--build-dir", required=True, help="the host build to install")
    parser.add_argument("--work", required=True, help="scratch directory (emptied per case)")
    parser.add_argument("--cmake", default="cmake")
    parser.add_argument("--cxx", help="C++ compiler for the downstream project")
    args = parser.parse_args()
    args.work = os.path.realpath(args.work)
    os.makedirs(args.work, exist_ok=True)
    print(f"install test {args.case}: {args.build_dir}")
    try:
        {"downstream": case_downstream, "unit": case_unit, "privileges": case_privileges}[args.case](args)
    except Failure as e:
        print("FAILED:", e)
        return 1
    except (CannotRun, OSError) as e:
        print("error:", e, file=sys.stderr)
        return 2
    print("PASSED")
    return 0


if __name__ == "__main__":
    sys.exit(main())
