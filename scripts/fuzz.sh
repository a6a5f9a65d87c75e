#!/usr/bin/env bash
# Builds the libFuzzer target fuzz/segment_fuzzer (clang, -fsanitize=fuzzer,address,undefined) in
# its own build folder, build-fuzz/ (or $FUZZ_BUILD_DIR), writes a fresh seed corpus from the
# generator (fuzz/make_seed_corpus: small limbs as PCD / PLY in every encoding, a PLY mesh) and
# runs the fuzzer for a bounded number of executions, $FUZZ_RUNS (default 500), and at most
# $FUZZ_SECONDS (default 600) seconds, over it (an input that loads runs the whole pipeline: seconds
# each under the sanitizers).
# Installs clang and its runtime (Debian: clang, libclang-rt-dev, libomp-dev) when missing.
# A crash, a sanitizer finding, a broken contract, an input slower than 60 s or above 4 GB fails
# the run; libFuzzer then leaves the input as build-fuzz/crash-* (or timeout-*, oom-*).
#   FUZZ_RUNS=20000 bash scripts/fuzz.sh
#   bash scripts/fuzz.sh build; bash scripts/fuzz.sh run    # the two steps apart (scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
step=${1:-all}
case $step in all|build|run) ;; *) echo "usage: $0 [build|run]" >&2; exit 2 ;; esac
build_dir=${FUZZ_BUILD_DIR:-build-fuzz}
jobs=${JOBS:-$(nproc)}
runs=${FUZZ_RUNS:-500}
seconds=${FUZZ_SECONDS:-600}
start=$(date +%s)
if [ "$step" != run ]; then
missing=()
for p in clang libclang-rt-dev libomp-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "fuzz: configuring $build_dir (clang++, the library instrumented, -O1 -g1)"
cmake -S fuzz -B "$build_dir" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Fuzz -DCMAKE_C_FLAGS_FUZZ="-O1 -g1" -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g1" >/dev/null
echo "fuzz: building segment_fuzzer and make_seed_corpus with -j $jobs"
cmake --build "$build_dir" -j "$jobs" --target segment_fuzzer make_seed_corpus >/dev/null
echo "fuzz: built in $(( $(date +%s) - start )) s"
[ "$step" = build ] && exit 0
fi
built=$(date +%s)
corpus="$build_dir/corpus"
rm -rf "$corpus"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
"$build_dir/make_seed_corpus" "$corpus"
echo "fuzz: running $build_dir/segment_fuzzer -runs=$runs -max_total_time=$seconds over $(ls "$corpus" | wc -l) seeds"
status=0
(cd "$build_dir" && ./segment_fuzzer -runs="$runs" -max_total_time="$seconds" -seed=1 -timeout=60 -rss_limit_mb=4096 -max_len=131072 \
  -print_final_stats=1 corpus) 2>&1 | grep -v -E '^#[0-9]+.*(NEW|REDUCE|pulse)' || status=${PIPESTATUS[0]}
echo "fuzz: at most $runs executions (stat::number_of_executed_units above) in $(( $(date +%s) - built )) s (total $(( $(date +%s) - start )) s), exit $status"
exit $status
