#!/usr/bin/env bash
# The test command of README.md and of CI: installs what is missing, builds
# with warnings as errors, runs every test, then does the same under
# AddressSanitizer + UndefinedBehaviorSanitizer. Exits non-zero on any failure.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh

jobs=$(nproc)

run_suite() {  # $1 build dir, rest: extra cmake args
  local dir=$1; shift
  cmake -S . -B "$dir" -G Ninja -DCMRACD_WERROR=ON "$@" >/dev/null
  cmake --build "$dir" -j "$jobs"
  ctest --test-dir "$dir" --output-on-failure -j "$jobs"
}

echo "== release build and tests =="
run_suite build/release -DCMAKE_BUILD_TYPE=RelWithDebInfo

echo "== systemd unit and Debian package (docs/service.md) =="
# Reuses the release build: the unit is verified against its cmracd, and the
# .deb is packed from its install rules, with no third build.
bash scripts/check_unit.sh build/release
bash scripts/package.sh --reuse build/release

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests =="
# Benchmarks are not built here: they measure speed, which sanitizers distort.
run_suite build/asan -DCMAKE_BUILD_TYPE=Debug -DCMRACD_SANITIZE=ON -DCMRACD_BUILD_BENCH=OFF
