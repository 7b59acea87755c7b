#!/usr/bin/env bash
# The real clock end to end: a short run of a profile in real time exits 0,
# takes about its duration of wall time, and its JSON summary carries the
# wake-up latency of every tick (daemon/latency_histogram.hpp).
#   real_clock_run.sh CMRACD PROFILE DURATION_S EXPECTED_TICKS [--set ...]
set -euo pipefail
cmracd=$1 profile=$2 duration=$3 ticks=$4
shift 4
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s.%N)
"$cmracd" --config "$profile" --clock real --duration "$duration" --summary "$work/s.json" "$@" >"$work/out" ||
  { echo "cmracd exited $?"; cat "$work/out"; exit 1; }
wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
samples=$(sed -n 's/.*"wake_up_latency_us": {"samples": \([0-9]*\),.*/\1/p' "$work/s.json")
missed=$(sed -n 's/.*"missed_deadlines": \([0-9]*\),.*/\1/p' "$work/s.json")
# Every tick's deadline is either run (one latency sample) or skipped (a missed deadline).
[ -n "$samples" ] && [ -n "$missed" ] && [ $((samples + missed)) -eq "$ticks" ] ||
  { echo "latency samples '$samples' + missed '$missed', expected $ticks"; cat "$work/s.json"; exit 1; }
grep -q "wake-up latency: mean" "$work/out" || { echo "no latency line in the summary"; cat "$work/out"; exit 1; }
# Real time: not faster than the duration (a virtual-clock run of this profile takes ~1 ms).
awk -v w="$wall" -v d="$duration" 'BEGIN { exit !(w + 0 >= d * 0.95) }' || { echo "wall time $wall s < $duration s"; exit 1; }
echo "ok: $samples latency samples in $wall s"
