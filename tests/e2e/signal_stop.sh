#!/usr/bin/env bash
# Every catchable terminating signal ends a real-clock run the same orderly
# way (daemon/stop_signals.hpp): the safe value written within 50 ms of the
# signal's arrival, by cmracd's own clock (the summary's stop_latency_ms),
# so no stop waits for the next deadline (the heater's period is 10 s); the
# process gone within 2 s (its exit, the log's flush, a sanitizer's teardown
# and a loaded CI machine's scheduling: a wall bound of a period + 100 ms was
# missed by 10-50 ms under ctest -j2 with ASan); the last logged row at the
# safe value, every row with every field, the JSON summary written and
# naming the signal, the documented exit code (0 for TERM/INT, 4 for
# PIPE/XFSZ, 5 for the others).
#   signal_stop.sh CMRACD PROFILE PERIOD_S SAFE_VALUE WAIT_S [--set ...]
set -euo pipefail
cmracd=$1 profile=$2 period=$3 safe=$4 wait_s=$5
shift 5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
for sig in TERM INT QUIT USR1 USR2 PIPE ALRM XFSZ; do  # HUP reloads (tests/e2e/service_test.py)
  case $sig in TERM | INT) want=0 ;; PIPE | XFSZ) want=4 ;; *) want=5 ;; esac
  log=$work/$sig.csv summary=$work/$sig.json
  "$cmracd" --config "$profile" --clock real --duration 1000 --log "$log" --summary "$summary" \
    --set loop.period_s="$period" "$@" >"$work/$sig.out" 2>&1 &
  pid=$!
  # Ready: the log's header is written once the outputs are open (the signal
  # handlers are installed before that; a process not yet started would not
  # hear the signal at all). Then WAIT_S of running.
  for _ in $(seq 200); do [ -s "$log" ] && break; sleep 0.05; done
  sleep "$wait_s"
  sent=$(date +%s.%N)
  kill -s "$sig" "$pid"
  set +e
  wait "$pid"
  got=$?
  set -e
  took=$(awk -v a="$sent" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')
  problems=""
  [ "$got" -eq "$want" ] || problems+=" exit $got (want $want);"
  awk -v t="$took" 'BEGIN { exit !(t <= 2.0) }' || problems+=" the process took $took s to end;"
  latency=$(sed -n 's/.*"stop_latency_ms": \([0-9.e+-]*\).*/\1/p' "$summary")
  [ -n "$latency" ] || latency=missing
  awk -v l="$latency" 'BEGIN { exit !(l != "missing" && l + 0 <= 50) }' || problems+=" safe value $latency ms after the signal;"
  # The log is whole: every row has the header's field count; the last row is at the safe value.
  fields=$(head -1 "$log" | awk -F, '{ print NF }')
  bad=$(awk -F, -v n="$fields" 'NF != n' "$log" | wc -l)
  [ "$bad" -eq 0 ] || problems+=" $bad rows without every field;"
  ucol=$(head -1 "$log" | tr ',' '\n' | grep -nx u | cut -d: -f1)
  last_u=$(tail -1 "$log" | cut -d, -f"$ucol")
  awk -v u="$last_u" -v s="$safe" 'BEGIN { exit !(u + 0 == s + 0) }' || problems+=" last u $last_u (safe $safe);"
  grep -q "\"ended_by\": \"SIG$sig\"" "$summary" || problems+=" the summary does not name SIG$sig;"
  if [ -n "$problems" ]; then
    echo "SIG$sig:$problems"
    cat "$work/$sig.out"
    fail=1
  else
    echo "ok: SIG$sig exit $got, safe $latency ms after the signal, gone in $took s, $(($(wc -l <"$log") - 1)) rows, last u $last_u"
  fi
done
exit $fail
