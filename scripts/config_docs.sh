#!/usr/bin/env bash
# Rewrites the generated key tables of docs/configuration*.md from config/'s
# declarations (config/key_table.hpp). ctest fails (config.docs_tables) while
# the docs and the declarations differ; run this after changing a key.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD_DIR:-build/release}
cmake -S . -B "$build" -G Ninja >/dev/null
cmake --build "$build" --target cmracd-config-docs
"$build/tools/config_docs/cmracd-config-docs" docs/configuration*.md docs/supervisor.md
