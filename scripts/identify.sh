#!/usr/bin/env bash
# Identification of a recorded (t, u, y) run (docs/identification.md).
#
#   scripts/identify.sh [FILE] [cmracd-ident options]
#       the demo: batch ARX / IV and the online identifiers on FILE
#       (default: the bundled data/water_brake_prbs.csv)
#   scripts/identify.sh record-sim [OUT]
#       records the daemon's own run of the simulated water brake under a PI
#       with a PRBS set-point (the excitation the profiles' prior comes from),
#       keeping the columns t, u (applied), y; default OUT out/water_brake_sim_pi.csv
#       (its residual is the loop's update noise; see docs/identification.md)
#   scripts/identify.sh profile-prior
#       prints the water-brake profiles' identifier theta0 and p0: runs the
#       command written in config/profiles/water_brake_sim.yaml (on the
#       bundled run; tests/tools checks that all three profiles hold its output)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
build=build/release
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null

# The excitation (see docs/identification.md, "Commissioning a profile's prior"):
# water_brake_sim.yaml with its CMRAC replaced by the slowest PI of the trial
# grid (kp 0.0025 V/Nm, Ti 0.05 s: it needs no model) and the staircase by a
# PRBS set-point 1500 +- 250 Nm held 0.2 s, no prefilter, 20 s at 1 ms.
# Measured after the first second (the empty brake's start): torque 1056-1938 Nm,
# valve 0-5.7 V, at its 0 V stop on 1 tick of 19001; at +- 500 Nm or kp 0.005
# the valve hit its stops on 4-29 % of the ticks. The virtual clock and seed 1 make it reproducible.
record_sim() {
  local out=${1:-out/water_brake_sim_pi.csv}
  mkdir -p "$(dirname "$out")"
  cmake --build "$build" -j "$(nproc)" --target cmracd >/dev/null
  local log
  log=$(mktemp)
  "$build/daemon/cmracd" --config config/profiles/water_brake_sim.yaml --clock virtual --duration 20 --log "$log" \
    --set 'controller={type: pi, kp: 0.0025, ki_per_s: 0.05, tracking_time_s: 0.05,
                       reference_model: {order: 2, poles: [0.70, 0.990049833749168], b_m0: 0}}' \
    --set 'reference={program: {kind: prbs, offset: 1500, amplitude: 250, hold_s: 0.2, seed: 1},
                      prefilter_time_constant_s: 0}' \
    --set log.decimation=1 >/dev/null
  # Only t, u, y (found by name): what the identifier may see, and small.
  {
    echo "# The daemon's run of the simulated water brake (scripts/identify.sh record-sim): PI kp 0.0025, Ti 0.05 s,"
    echo "# set-point PRBS 1500 +- 250 Nm held 0.2 s, 20 s at 1 ms, sim seed 1; columns t (s), u (valve V, applied), y (Nm)"
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; print "t,u,y"; next }
             /^#/ { next }
             { print $c["t"] "," $c["u"] "," $c["y"] }' "$log"
  } >"$out"
  rm -f "$log"
  echo "wrote $out"
}

case "${1:-}" in
  record-sim)
    shift
    record_sim "$@"
    ;;
  profile-prior)
    cmake --build "$build" -j "$(nproc)" --target cmracd-ident >/dev/null
    # One source of truth: the command is the one the profile names.
    args=$(grep -m1 '#   cmracd-ident --profile-prior' config/profiles/water_brake_sim.yaml | sed 's/.*#   cmracd-ident //')
    # shellcheck disable=SC2086  # the profile's arguments, split as the shell would
    exec "$build/tools/ident_demo/cmracd-ident" $args
    ;;
  *)
    cmake --build "$build" -j "$(nproc)" --target cmracd-ident
    if [ $# -eq 0 ]; then set -- data/water_brake_prbs.csv; fi
    exec "$build/tools/ident_demo/cmracd-ident" "$@"
    ;;
esac
