#!/usr/bin/env bash
# The test command: installs what is missing, builds, and runs every test through ctest.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build_dir=${BUILD_DIR:-build}
bash scripts/with_display.sh ctest --test-dir "$build_dir" --output-on-failure -j "${JOBS:-$(nproc)}"
