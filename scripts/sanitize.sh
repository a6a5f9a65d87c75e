#!/usr/bin/env bash
# Builds the whole suite (library, tools, tests; the benchmarks are left out: they test no contract) under AddressSanitizer and
# UndefinedBehaviorSanitizer (g++, -fno-sanitize-recover=undefined: every finding fails its test)
# in its own build folder, build-asan/ (or $SANITIZE_BUILD_DIR), and runs ctest there once.
# Debian's PCL and VTK are not instrumented; that is fine for ASan (their memory is still checked
# where our code touches it). Leak reports from inside the uninstrumented libraries are suppressed
# narrowly in scripts/sanitizers/lsan.supp (each entry says why).
#   bash scripts/sanitize.sh            # JOBS=2 to limit the parallelism
#   bash scripts/sanitize.sh build; bash scripts/sanitize.sh test   # the two steps apart (scripts/test.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
step=${1:-all}
case $step in all|build|test) ;; *) echo "usage: $0 [build|test]" >&2; exit 2 ;; esac
build_dir=${SANITIZE_BUILD_DIR:-build-asan}
jobs=${JOBS:-$(nproc)}
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
start=$(date +%s)
if [ "$step" != test ]; then
echo "sanitize: configuring $build_dir (g++, -O1 -g1, asserts on, $flags)"
# No Python module: an ASan-instrumented extension needs the ASan runtime preloaded into the interpreter.
# The stages only for the point types the tests and tools run (PointXYZ, PointXYZL): the other three
# are instantiations that no test runs, compiled in the Release build.
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE=Sanitize -DPCL_DECORATION_BUILD_BENCHMARKS=OFF -DPCL_DECORATION_BUILD_PYTHON=OFF \
  -DPCL_DECORATION_RUN_POINT_TYPES_ONLY=ON \
  -DCMAKE_C_FLAGS_SANITIZE="-O1 -g1 $flags" -DCMAKE_CXX_FLAGS_SANITIZE="-O1 -g1 $flags" \
  -DCMAKE_EXE_LINKER_FLAGS_SANITIZE="$flags" -DCMAKE_SHARED_LINKER_FLAGS_SANITIZE="$flags" >/dev/null
echo "sanitize: building everything with -j $jobs"
cmake --build "$build_dir" -j "$jobs" >/dev/null
echo "sanitize: built in $(( $(date +%s) - start )) s"
[ "$step" = build ] && exit 0
fi
built=$(date +%s)
echo "sanitize: running ctest once under ASan + UBSan"
# detect_leaks: LSan on, with the narrow suppressions; abort_on_error gives a core-free failure;
# the install test is left out: it builds an outside, uninstrumented project against the
# instrumented library (a link against the ASan runtime it does not load), which tests packaging, not memory.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1:check_initialization_order=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export LSAN_OPTIONS="suppressions=$PWD/scripts/sanitizers/lsan.supp:print_suppressions=0${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
# The accuracy tests (ctest label `accuracy`: sweeps of the stages and the pipeline over full-size
# clouds against accuracy bars, and the real meshes' bars) are left out: they check accuracy, not
# memory, and the same stages at the same sizes run here in the pipeline's invariant, determinism,
# robustness and bead-row tests. (Run under the sanitizers by hand, `ctest -L accuracy`, they take
# their first cases only, sweepCases.)
# Under the sanitizers the sweeps run fewer cases (test/test_support.h): the invariants' motions
# their first case only (sweepCases); the robustness
# sweeps over tools, bad files, awkward clouds, options, parameters and the pipeline's two methods
# a share of the cases per item, in turn (sweepShare: every case still tried by some item, every
# item still trying some), and the tools' option sweeps every sixth option (the library's checks
# of every parameter run in-process here, RobustnessParameters.*).
# The cases left out take the same code, each a whole instrumented run (for a tool, a sanitized
# program that loads PCL and VTK first); the Release run has them all. The awkward clouds are a
# third as big here, the parameter sweeps' arm half, and the determinism and generator checks
# run on fewer points (each test says so where it asks sanitized()): the same code on fewer points.
export PCL_DECORATION_SANITIZED=1
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
# The rendering tests run without leak detection: at exit, VTK and OpenGL under Xvfb
# leaves two 56-byte callocs made inside uninstrumented Debian libraries, with no frame of ours on
# their stacks; its memory errors are still checked.
no_leak_check='^Render\.'
status=0
bash scripts/with_display.sh ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" \
  -E "^InstallConsumer\$|$no_leak_check" -LE accuracy --timeout 3000 || status=$?
ASAN_OPTIONS="$ASAN_OPTIONS:detect_leaks=0" bash scripts/with_display.sh ctest --test-dir "$build_dir" \
  --output-on-failure -j "$jobs" -R "$no_leak_check" --timeout 3000 || status=$?
echo "sanitize: ctest took $(( $(date +%s) - built )) s (total $(( $(date +%s) - start )) s), exit $status"
exit $status
