#!/usr/bin/env bash
# The resolved profile that --check-config prints is the same configuration:
# run the profile, then the printed profile, for the same simulated time, and
# the two logs must be byte-identical (every key the print dropped or rounded
# would change some column of some row).
#   resolved_roundtrip.sh CMRACD PROFILE DURATION_S [--set k=v ...]
set -u
cmracd=$1 profile=$2 duration=$3
shift 3
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$cmracd" --config "$profile" "$@" --check-config >"$dir/resolved.yaml" || { echo "check-config failed"; exit 1; }
# Exit 3 (the supervisor raised a fault, e.g. a seed-form law that fails as in
# the thesis) is a run too: both must end the same way.
"$cmracd" --config "$profile" "$@" --clock virtual --duration "$duration" --log "$dir/a.csv" >/dev/null
code_a=$?
[ "$code_a" -eq 0 ] || [ "$code_a" -eq 3 ] || { echo "the profile did not run (exit $code_a)"; exit 1; }
"$cmracd" --config "$dir/resolved.yaml" --clock virtual --duration "$duration" --log "$dir/b.csv" >/dev/null
code_b=$?
[ "$code_b" -eq "$code_a" ] || { echo "the resolved profile exits $code_b, the profile $code_a:"; cat "$dir/resolved.yaml"; exit 1; }
rows=$(wc -l <"$dir/a.csv")
[ "$rows" -gt 10 ] || { echo "log too short ($rows lines)"; exit 1; }
if ! cmp -s "$dir/a.csv" "$dir/b.csv"; then
  echo "the resolved profile runs differently; first differing lines:"
  diff "$dir/a.csv" "$dir/b.csv" | head -6
  echo "resolved profile:"; cat "$dir/resolved.yaml"
  exit 1
fi
echo "ok: $rows identical log lines"
