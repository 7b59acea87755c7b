#!/usr/bin/env bash
# End-to-end: runs the built cmracd on a profile with the virtual clock and
# checks what a user would: exit code 0, the CSV header and its first
# columns, the row count, and the summary's RMS e_c against a threshold.
#   run_profile.sh CMRACD PROFILE DURATION_S EXPECTED_ROWS MAX_RMS [--set ...]
set -euo pipefail
cmracd=$1 profile=$2 duration=$3 rows_expected=$4 max_rms=$5
shift 5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cmracd" --config "$profile" --clock virtual --duration "$duration" --log "$work/log.csv" \
  --summary "$work/summary.json" "$@" > "$work/stdout" || { echo "exit code $? from cmracd"; cat "$work/stdout"; exit 1; }
header=$(head -1 "$work/log.csv")
case "$header" in
  t,r,ym,y,u,y_true,*) ;;
  *) echo "unexpected CSV header: $header"; exit 1 ;;
esac
# One row per logged tick, after the header, and last the orderly stop's row at the safe value.
rows=$(($(wc -l < "$work/log.csv") - 2))
[ "$rows" -eq "$rows_expected" ] || { echo "CSV has $rows tick rows, expected $rows_expected"; exit 1; }
ucol=$(echo "$header" | tr ',' '\n' | grep -nx u | cut -d: -f1)
last_u=$(tail -1 "$work/log.csv" | cut -d, -f"$ucol")
awk -v u="$last_u" 'BEGIN { exit !(u + 0 == 0) }' || { echo "the stop's row has u = $last_u, not the safe 0"; exit 1; }
fields=$(echo "$header" | tr ',' '\n' | wc -l)
bad=$(awk -F, -v n="$fields" 'NR > 1 && NF != n' "$work/log.csv" | wc -l)
[ "$bad" -eq 0 ] || { echo "$bad rows do not have $fields fields"; exit 1; }
rms=$(sed -n 's/.*"rms_error": \([^,]*\),/\1/p' "$work/summary.json")
awk -v r="$rms" -v m="$max_rms" 'BEGIN { exit !(r + 0 <= m + 0) }' || { echo "RMS e_c $rms > $max_rms"; exit 1; }
grep -q "ticks" "$work/stdout" || { echo "no summary printed"; exit 1; }
echo "ok: $rows rows, RMS e_c $rms <= $max_rms"
