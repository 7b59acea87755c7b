#!/usr/bin/env bash
# Measures cmracd's 1 kHz wake-up latency against cyclictest's on this
# machine and writes docs/jitter.md (scripts/jitter/compare_jitter.py).
# Needs root (SCHED_FIFO, mlockall, /dev/cpu_dma_latency); installs rt-tests.
#   bash scripts/jitter.sh [--duration 60] [--rounds 2] [--cpu N] [--priority 80]
# Run it on an otherwise idle machine: a build next to it measures the build.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --with-rt-tests
cmake -S . -B build/tools -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMRACD_BUILD_TESTS=OFF -DCMRACD_BUILD_BENCH=OFF >/dev/null
cmake --build build/tools --target cmracd -j "$(nproc)"
exec /usr/bin/python3 scripts/jitter/compare_jitter.py --cmracd build/tools/daemon/cmracd "$@"
