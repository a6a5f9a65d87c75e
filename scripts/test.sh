#!/usr/bin/env bash
# The test command: installs what is missing, builds, checks the formatting (scripts/check_format.sh)
# and runs every test through ctest; then the
# whole suite once more under AddressSanitizer + UndefinedBehaviorSanitizer (scripts/sanitize.sh)
# and a bounded libFuzzer run over file -> pipeline (scripts/fuzz.sh, $FUZZ_RUNS executions).
# SANITIZE=0 or FUZZ=0 leave those out (a quick local run); CI runs everything.
# The sanitizer build runs during the Release build and suite, and the fuzzer's build and run during
# the sanitizer suite, in the background, started with setsid (so that it can be stopped as one
# group) at nice 19. Under the kernel's autogroup scheduling (on in Debian's kernels) each setsid
# group shares the CPU evenly with the others, so the background build takes about half of it, not only
# what the foreground leaves idle: the work is the same and the cores stay busy either way. It gets
# the normal priority back when the suite ends, and its output is shown when it is waited for.
set -euo pipefail
cd "$(dirname "$0")/.."
start=$(date +%s)
logs=$(mktemp -d)
background=""
trap '[ -z "$background" ] || kill -- -"$background" 2>/dev/null; rm -rf "$logs"' EXIT
start_build() {  # start_build <name> <command...>: in its own process group, at nice 19
  build_name=$1
  shift
  setsid nice -n 19 "$@" >"$logs/$build_name.log" 2>&1 &
  background=$!
}
finish_build() {  # waits for the background build at the normal priority; fails when it failed
  renice -n 0 -g "$background" >/dev/null 2>&1 || true
  local status=0
  wait "$background" || status=$?
  background=""
  cat "$logs/$build_name.log"
  return $status
}

PCL_DECORATION_TESTS=1 bash scripts/setup.sh packages
[ "${SANITIZE:-1}" = 0 ] || start_build sanitize bash scripts/sanitize.sh build
PCL_DECORATION_TESTS=1 bash scripts/setup.sh
bash scripts/check_format.sh
built=$(date +%s)
build_dir=${BUILD_DIR:-build}
bash scripts/with_display.sh ctest --test-dir "$build_dir" --output-on-failure -j "${JOBS:-$(nproc)}"
echo "test: Release build $(( built - start )) s, suite $(( $(date +%s) - built )) s"
export FUZZ_RUNS=${FUZZ_RUNS:-500} FUZZ_SECONDS=${FUZZ_SECONDS:-300}
if [ "${SANITIZE:-1}" != 0 ]; then
  finish_build
  [ "${FUZZ:-1}" = 0 ] || start_build fuzz bash scripts/fuzz.sh
  bash scripts/sanitize.sh test
fi
if [ "${FUZZ:-1}" != 0 ]; then
  if [ -n "$background" ]; then
    finish_build
  else
    bash scripts/fuzz.sh
  fi
fi
echo "test: everything passed in $(( $(date +%s) - start )) s"
