#!/usr/bin/env bash
# Runs inside tools/vcan-sandbox and proves that its CAN bus works: three
# frames sent with cansend (standard and extended identifiers, 4, 8 and 3 data
# bytes) come back from candump unchanged, in order, and in candump's log
# format "(SECONDS.MICROSECONDS) IFACE ID#DATA".
set -euo pipefail

iface=${VCAN_SANDBOX_IFACE:?run this through tools/vcan-sandbox}
frames=(123#DEADBEEF 456#0011223344556677 1ABCDE12#C0FFEE)
# candump listens to exactly these identifiers: in host mode the bus is the
# host's vcan0, which other programs may be using at the same time.
filters=123:7FF,456:7FF,1ABCDE12:1FFFFFFF

log=$(mktemp "${TMPDIR:-/tmp}/vcan-roundtrip.XXXXXX")
candump_pid=
cleanup() {
  if [[ -n $candump_pid ]]; then kill "$candump_pid" 2>/dev/null || true; fi
  rm -f -- "$log"
}
trap cleanup EXIT

# -n: exit after this many frames; timeout: never hang the test if one is lost.
timeout 20 candump -L -n "${#frames[@]}" "$iface,$filters" >"$log" &
candump_pid=$!

# A frame sent before candump has bound its socket would be lost, so wait
# until the kernel lists its three receive filters for the interface.
ready=0
for ((i = 0; i < 100; i++)); do
  if [[ $(grep -Ec "^ *$iface +(123 +000007ff|456 +000007ff|1abcde12 +1fffffff) " \
    /proc/net/can/rcvlist_fil 2>/dev/null) -ge 3 ]]; then
    ready=1
    break
  fi
  sleep 0.05
done
((ready)) || {
  echo "candump did not start listening on $iface within 5 s" >&2
  exit 1
}

for frame in "${frames[@]}"; do
  cansend "$iface" "$frame"
done

status=0
wait "$candump_pid" || status=$?
candump_pid=
if ((status != 0)); then
  echo "candump failed with status $status (124: it did not get all frames); it logged:" >&2
  cat -- "$log" >&2
  exit 1
fi

mapfile -t lines <"$log"
ok=1
((${#lines[@]} == ${#frames[@]})) || ok=0
for i in "${!frames[@]}"; do
  line=${lines[i]:-}
  re="^\([0-9]+\.[0-9]{6}\) $iface ${frames[i]}\$"
  [[ $line =~ $re ]] || ok=0
done
if ((!ok)); then
  echo "expected exactly these frames from candump -L:" >&2
  printf '  (SECONDS.MICROSECONDS) %s %s\n' "$iface" "${frames[@]}" >&2
  echo "got:" >&2
  sed 's/^/  /' -- "$log" >&2
  exit 1
fi
printf '%s\n' "${lines[@]}"
echo "roundtrip ok: ${#frames[@]} frames on $iface (${VCAN_SANDBOX:-?})"
