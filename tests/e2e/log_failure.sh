#!/usr/bin/env bash
# A failing log is reported, never silent (issue 9): --log /dev/full, a
# file-size limit mid-run and a closed pipe each exit 4 (data lost) with the
# lost rows counted in the JSON summary; the same file for log and summary
# is refused before anything is written (exit 2).
#   log_failure.sh CMRACD PROFILE
set -uo pipefail
cmracd=$1 profile=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail=0
check() {  # name, exit code, want, summary file
  local lost
  lost=$(sed -n 's/.*"log_rows_lost": \([0-9]*\).*/\1/p' "$4")
  if [ "$2" -ne "$3" ] || [ "${lost:-0}" -le 0 ]; then
    echo "$1: exit $2 (want $3), log_rows_lost '${lost}'"
    fail=1
  else
    echo "ok: $1 exit $2, $lost rows lost and counted"
  fi
}
run=("$cmracd" --config "$profile" --clock virtual --duration 20)
"${run[@]}" --log /dev/full --summary "$work/full.json" >/dev/null 2>&1
check "/dev/full" $? 4 "$work/full.json"
(ulimit -f 50; "${run[@]}" --log "$work/big.csv" --summary "$work/fsize.json" >/dev/null 2>&1)
check "file-size limit" $? 4 "$work/fsize.json"
bad=$(awk -F, 'NR == 1 { n = NF } NF != n' "$work/big.csv" | wc -l)
[ "$bad" -eq 0 ] || { echo "the log past the limit has $bad cut rows"; fail=1; }
"${run[@]}" --log /dev/stdout --summary "$work/pipe.json" 2>/dev/null | head -c 100 >/dev/null
check "closed pipe" "${PIPESTATUS[0]}" 4 "$work/pipe.json"
out=$("${run[@]}" --log "$work/same" --summary "$work/same" 2>&1 >/dev/null)
code=$?
if [ "$code" -ne 2 ] || [ -e "$work/same" ]; then
  echo "same file: exit $code (want 2), file left: $([ -e "$work/same" ] && echo yes || echo no): $out"
  fail=1
else
  echo "ok: the same file for both refused: $out"
fi
exit $fail
