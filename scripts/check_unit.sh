#!/usr/bin/env bash
# Checks systemd/cmracd@.service (docs/service.md) against systemd itself:
#   1. systemd-analyze verify, on the template and on an instance, with
#      ExecStart= pointed at the executable just built (verify refuses a unit
#      whose executable does not exist, and /usr/bin/cmracd need not be
#      installed); any message at all fails, an unknown key included (verify
#      only warns about those);
#   2. systemd-analyze security --offline=yes on the instance: its exposure
#      must stay at or below THRESHOLD (systemd >= 250);
#   3. systemd-sysusers --dry-run on systemd/cmracd.sysusers in an empty root.
# Exits non-zero on any failure.
#   check_unit.sh [BUILD_DIR]     default build/release (BUILD_DIR/daemon/cmracd)
set -euo pipefail
cd "$(dirname "$0")/.."

# Exposure 1.8 ("OK") on systemd 252, as 10x: --threshold=18. What is left is
# what the bench needs (docs/service.md "Security score"): the host's network
# (can0) 0.5, AF_INET/AF_INET6 (Modbus-TCP) 0.3, AF_CAN ("exotic") 0.3,
# PrivateDevices=no (/dev/comedi*) 0.2, PrivateUsers=no 0.2, @resources
# (sched_setscheduler) 0.2, and 0.1 each for real-time scheduling, AF_UNIX, the
# device ACL, the private IP allow list, the group-readable UMask and the
# host's root directory. Lower it when the unit gets stricter; never raise it
# without saying why in docs/service.md.
threshold=18

build=${1:-build/release}
unit=systemd/cmracd@.service
bin=$(realpath -e "$build/daemon/cmracd" 2>/dev/null) || {
  echo "check_unit: no $build/daemon/cmracd: build it first (cmake --build $build --target cmracd)" >&2
  exit 1
}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

grep -q '^ExecStart=/usr/bin/cmracd ' "$unit" || { echo "check_unit: $unit: no 'ExecStart=/usr/bin/cmracd ' line" >&2; exit 1; }
sed "s|^ExecStart=/usr/bin/cmracd |ExecStart=$bin |" "$unit" >"$tmp/cmracd@.service"
cp "$tmp/cmracd@.service" "$tmp/cmracd@check.service"

echo "check_unit: systemd-analyze verify $unit (ExecStart=$bin)"
if ! out=$(systemd-analyze verify "$tmp/cmracd@.service" "$tmp/cmracd@check.service" 2>&1); then
  echo "$out" >&2
  echo "check_unit: systemd-analyze verify failed" >&2
  exit 1
fi
if [ -n "$out" ]; then
  echo "$out" >&2
  echo "check_unit: systemd-analyze verify printed the messages above; the unit must verify silently" >&2
  exit 1
fi

echo "check_unit: systemd-analyze security --offline=yes --threshold=$threshold"
if ! out=$(systemd-analyze security --offline=yes --threshold="$threshold" --no-pager "$tmp/cmracd@check.service" 2>&1); then
  echo "$out" | grep -F '✗' >&2 || true
  echo "$out" | tail -n 1 >&2
  echo "check_unit: the unit's exposure is above the threshold (--threshold=$threshold, i.e. $((threshold / 10)).$((threshold % 10))); the ✗ lines above are what it allows" >&2
  exit 1
fi
echo "$out" | tail -n 1

echo "check_unit: systemd-sysusers --dry-run systemd/cmracd.sysusers"
mkdir "$tmp/root"
if ! out=$(systemd-sysusers --root="$tmp/root" --dry-run "$PWD/systemd/cmracd.sysusers" 2>&1) ||
   ! grep -q "Creating user 'cmracd'" <<<"$out"; then
  echo "$out" >&2
  echo "check_unit: systemd/cmracd.sysusers does not create user cmracd" >&2
  exit 1
fi
echo "check_unit: ok"
