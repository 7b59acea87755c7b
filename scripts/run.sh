#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, and runs the
# daemon on the simulated air heater (config/profiles/air_heater_sim.yaml)
# for one simulated hour on the virtual clock, writing its log and summary
# under out/ and printing the summary. Extra arguments go to cmracd, e.g.
#   bash scripts/run.sh --duration 600 --set reference.program.amplitude=3
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build/release -j "$(nproc)" --target cmracd
mkdir -p out
exec build/release/daemon/cmracd --config config/profiles/air_heater_sim.yaml --clock virtual --duration 3600 \
  --log out/air_heater_sim.csv --summary out/air_heater_sim.json "$@"
