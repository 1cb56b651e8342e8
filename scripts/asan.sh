#!/usr/bin/env bash
# Builds swarmdrive and its unit tests with AddressSanitizer + UndefinedBehaviorSanitizer (CMake
# preset "asan", option SWARMDRIVE_SANITIZE) and runs the unit tests under them (ctest, label
# "integration" excluded). Exits non-zero on any build failure, test failure or sanitizer report.
#
#   scripts/asan.sh                 # build folder build/asan (the preset's)
#   scripts/asan.sh /tmp/asan       # another build folder
#   scripts/asan.sh DIR -R Planner  # further arguments go to ctest
#
# Leak detection is off: SUMO's XML parser (xerces-c) leaks its per-process state at exit, which
# says nothing about our code. UBSan reports abort the test (-fno-sanitize-recover=all).
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build/asan}
shift $(($# > 0 ? 1 : 0))
jobs=${JOBS:-2}
# ccache: paths relative to the checkout, so clones in other folders share the cache.
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
export SUMO_HOME=${SUMO_HOME:-/usr/share/sumo}
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=1:strict_string_checks=1:detect_stack_use_after_return=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}

start=$(date +%s)
cmake --preset asan -B "$build_dir" >/dev/null
cmake --build "$build_dir" -j "$jobs"
built=$(date +%s)
status=0
ctest --test-dir "$build_dir" -LE integration -j "$jobs" --output-on-failure "$@" || status=$?
end=$(date +%s)
echo "asan.sh: build $((built - start)) s, tests $((end - built)) s, exit $status"
exit "$status"
