#!/usr/bin/env bash
# The thesis's trials (config/trials/thesis_trials.yaml) on the simulated
# benches: builds cmracd (Release), runs every trial on the virtual clock and
# writes docs/results.md with its figures (docs/results/*.png). Logs and
# summaries stay in out/trials/. Installs what is missing, plots included.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh --with-plots
cmake -S . -B build/tools -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMRACD_BUILD_TESTS=OFF -DCMRACD_BUILD_BENCH=OFF >/dev/null
cmake --build build/tools --target cmracd -j "$(nproc)"
# Debian's python3 (python3-yaml, python3-matplotlib), not a pyenv/venv one on PATH.
/usr/bin/python3 scripts/trials/run_trials.py --cmracd build/tools/daemon/cmracd "$@"
