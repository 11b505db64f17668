#!/usr/bin/env python3
"""Proves check_layers.py catches upward dependencies: runs it on fixtures/, a small tree with
violations planted in it (each fixture file says PLANTED), and passes only when it exits 1 and
prints exactly the planted violations: each of them, and no complaint about the allowed
includes and links the fixtures hold as well (the generated codec header, a header included
beside its user, an angle include of a project header, third-party targets).

Usage: test_check_layers_catches.py   (exit 0 passed, 1 failed)
"""

import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CHECKER = os.path.join(HERE, "check_layers.py")
FIXTURES = os.path.join(HERE, "fixtures")

# Written by hand from the fixture files, one per PLANTED line.
EXPECTED = {
    "hal/can/bus.hpp:4: hal/can includes hal/protocol (hal/protocol/codec.hpp)",
    "hal/link/link.hpp:5: hal/link includes firmware/app (firmware/app/app.hpp)",
    "hal/os/clock.hpp:4: hal/os includes hal/can (hal/can/bus.hpp)",
    "firmware/app/app.hpp:5: firmware/app includes plant_sim (plant_sim/plant.hpp)",
    "firmware/app/app.hpp:6: firmware/app includes firmware/program (firmware/program/main.hpp)",
    "firmware/config/config.cpp:3: firmware/config includes a header that does not exist "
    "(firmware/config/missing.hpp)",
    "firmware/model/model.hpp:4: firmware/model includes hal/link (hal/link/link.hpp)",
    "plant_sim/plant.hpp:4: plant_sim includes tools (tools/tool.hpp)",
    "tools/tool.hpp:4: tools includes tests (tests/helper.hpp)",
    "firmware/CMakeLists.txt:3: firmware/model target fixture_model links firmware/program "
    "target fixture_program",
    "hal/CMakeLists.txt:3: hal target fixture_ports links plant_sim target fixture_plant",
    "hal/CMakeLists.txt:5: hal/link target fixture_link links firmware/app target fixture_app",
}


def main():
    run = subprocess.run([sys.executable, CHECKER, "--root", FIXTURES],
                         capture_output=True, text=True, check=False)
    printed = {line for line in run.stdout.splitlines() if line.strip()}
    failures = []
    if run.returncode != 1:
        failures.append(f"exit code: expected 1 (violations found), got {run.returncode}")
    for line in sorted(EXPECTED - printed):
        failures.append(f"planted violation not reported: {line}")
    for line in sorted(printed - EXPECTED):
        failures.append(f"unexpected report (an allowed dependency flagged?): {line}")
    if failures:
        print("check_layers.py on tests/architecture/fixtures:", file=sys.stderr)
        for f in failures:
            print(f"  {f}", file=sys.stderr)
        print(f"--- its stdout:\n{run.stdout}--- its stderr:\n{run.stderr}", file=sys.stderr)
        return 1
    print(f"check_layers.py reported each of the {len(EXPECTED)} planted violations, nothing else")
    return 0


if __name__ == "__main__":
    sys.exit(main())
