#!/usr/bin/env bash
# A 60 s real-clock run of the 1 kHz brake with a scripted 300 ms loop stall
# at 20 s (the sim's `stall` fault): the missed deadlines are skipped (not
# run in a burst), counted and reported, and the overrun detector trips at
# the stall, where the profile's max_consecutive (250 here) says: the run
# ends in FAULT with the valve safe, exit 3.
#   overrun_stall.sh CMRACD PROFILE
set -euo pipefail
cmracd=$1 profile=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
set +e
"$cmracd" --config "$profile" --clock real --duration 60 --summary "$work/s.json" --log "$work/log.csv" \
  --set "hal.sim.faults=[{kind: stall, start_s: 20, value: 0.3}]" \
  --set "supervisor.overrun={max_consecutive: 250, max_in_window: 64, window_ticks: 10}" >"$work/out" 2>&1
got=$?
set -e
fail() { echo "$1"; cat "$work/out"; exit 1; }
[ "$got" -eq 3 ] || fail "exit $got, expected 3 (a latched fault)"
missed=$(sed -n 's/.*"missed_deadlines": \([0-9]*\),.*/\1/p' "$work/s.json")
[ "${missed:-0}" -ge 299 ] || fail "missed deadlines '$missed' < 299"
first=$(grep -o '"overrun": {"raised": [0-9]*, "first_t_s": [0-9.]*' "$work/s.json" | sed 's/.*first_t_s": //')
[ -n "$first" ] || fail "no overrun fault in the summary"
awk -v t="$first" 'BEGIN { exit !(t >= 20.29 && t <= 20.35) }' || fail "overrun tripped at $first s, not at the stall"
grep -q '"final_state": "FAULT"' "$work/s.json" || fail "did not end in FAULT"
# Skipped, not burst: the log (10 ms rows) has no row inside the stall's 300 ms.
rows=$(awk -F, 'NR > 1 && $1 > 20.01 && $1 < 20.29' "$work/log.csv" | wc -l)
[ "$rows" -eq 0 ] || fail "$rows log rows inside the stall: ticks were run late instead of skipped"
echo "ok: $missed missed deadlines, overrun at $first s, FAULT, exit 3"
