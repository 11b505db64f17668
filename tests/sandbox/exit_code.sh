#!/usr/bin/env bash
# Usage: exit_code.sh PATH/TO/vcan-sandbox
#
# Checks what tools/vcan-sandbox passes through between the caller and CMD:
# CMD's exit status; its stdout and stderr, each to its own stream and with no
# kernel messages mixed in; arguments with blanks and quotes; an environment
# variable; the working directory, and a file CMD writes there, which must be
# on the host afterwards (the HIL tests write their results that way).
set -euo pipefail

sandbox=${1:?usage: exit_code.sh PATH/TO/vcan-sandbox}
# The working directory is made under the current one (the build tree when
# run by ctest) rather than under $TMPDIR: the guest sees all of the host's
# file system except /dev, /proc and /sys, and $TMPDIR could be under /dev/shm.
work=$(mktemp -d "$PWD/vcan_sandbox_exit_code.XXXXXX")
trap 'rm -rf -- "$work"' EXIT
cd -- "$work"

failures=0
check() {
  local what=$1 got=$2 want=$3
  if [[ $got == "$want" ]]; then
    printf 'ok    %s\n' "$what"
  else
    printf 'FAIL  %s\n      want: %q\n      got:  %q\n' "$what" "$want" "$got"
    failures=$((failures + 1))
  fi
}

# The script CMD runs: single quotes, so that the guest's bash expands it.
# shellcheck disable=SC2016
script='printf "stdout line from %s\n" "$VCAN_SANDBOX"
printf "arg:<%s>\n" "$@"
printf "env:<%s>\n" "$EXIT_CODE_PROBE"
printf "cwd:<%s>\n" "$PWD"
printf "written inside\n" > "from inside.txt"
echo "stderr line" >&2
exit 7'

status=0
EXIT_CODE_PROBE='a "quoted" value' \
  "$sandbox" --timeout 60 -- bash -c "$script" bash 'two words' "it's" '' \
  >stdout.txt 2>stderr.txt || status=$?

mode=$(sed -n 's/^stdout line from //p' stdout.txt)
check "exit status" "$status" 7
check "stdout" "$(<stdout.txt)" "stdout line from $mode
arg:<two words>
arg:<it's>
arg:<>
env:<a \"quoted\" value>
cwd:<$work>"
check "mode is host or uml" "$([[ $mode == host || $mode == uml ]] && echo yes)" yes
check "stderr" "$(<stderr.txt)" "stderr line"
check "file written in the working directory" "$(cat -- "from inside.txt" 2>&1)" \
  "written inside"

if ((failures)); then
  echo "$failures check(s) failed"
  exit 1
fi
echo "all checks passed ($mode)"
