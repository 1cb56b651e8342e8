#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan) and runs each for a fixed time.
# Exits non-zero if a target crashes (the input is kept under <build>/artifacts/<target>/), if a
# kept regression input (tests/fuzz/regressions/<target>/) crashes again, or on a build failure.
#
#   scripts/fuzz.sh                          # 60 s per target, every target
#   scripts/fuzz.sh 300                      # 300 s per target
#   scripts/fuzz.sh 120 snapshot_json        # one target
#   FUZZ_BUILD_DIR=/tmp/fuzz scripts/fuzz.sh # build folder (default build/fuzz)
#
# Targets: snapshot_json (world::load_snapshot), scenario (sim::load_scenario, no SUMO).
# The working corpus <build>/corpus/<target>/ starts from the seeds in tests/fuzz/corpus/<target>/
# and keeps what the runs find, so later runs continue where earlier ones stopped.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
shift $(($# > 0 ? 1 : 0))
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(snapshot_json scenario)
build_dir=${FUZZ_BUILD_DIR:-build/fuzz}
cxx=${FUZZ_CXX:-$(command -v clang++-14 || command -v clang++ || true)}
[[ -n "$cxx" ]] || { echo "fuzz.sh: clang++ not found (Debian: apt-get install clang-14 libfuzzer-14-dev)" >&2; exit 2; }
[[ "$seconds" =~ ^[0-9]+$ && "$seconds" -gt 0 ]] || { echo "fuzz.sh: seconds must be a positive integer, got '$seconds'" >&2; exit 2; }

export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
cmake -S . -B "$build_dir" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSWARMDRIVE_SANITIZE=ON -DSWARMDRIVE_BUILD_FUZZ=ON -DSWARMDRIVE_BUILD_TESTS=OFF \
  -DSWARMDRIVE_BUILD_BENCH=OFF >/dev/null
cmake --build "$build_dir" -j "${JOBS:-2}" --target "${targets[@]/#/fuzz_}"

# Leak detection stays on here: the readers do not touch SUMO (see scripts/asan.sh).
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
  bin="$build_dir/tests/fuzz/fuzz_$t"
  seeds="tests/fuzz/corpus/$t"
  work="$build_dir/corpus/$t"
  artifacts="$build_dir/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  # Regression inputs first: each is run once and must not crash.
  regressions=(tests/fuzz/regressions/"$t"/*)
  if [[ -e "${regressions[0]}" ]]; then
    if ! "$bin" -runs=1 "${regressions[@]}" >"$artifacts/regressions.log" 2>&1; then
      echo "fuzz.sh: $t: a regression input crashes again, see $artifacts/regressions.log" >&2
      status=1
      continue
    fi
  fi
  echo "fuzz.sh: $t for $seconds s (corpus $work, crashes into $artifacts/)"
  if "$bin" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$artifacts/" "$work" "$seeds" >"$artifacts/fuzz.log" 2>&1; then
    grep -E '^stat::number_of_executed_units|^#[0-9]+.*DONE' "$artifacts/fuzz.log" | tail -2 || true
  else
    echo "fuzz.sh: $t: CRASH, see $artifacts/fuzz.log; input(s):" >&2
    ls -1 "$artifacts"/crash-* "$artifacts"/leak-* "$artifacts"/timeout-* "$artifacts"/oom-* 2>/dev/null >&2 || true
    grep -m1 -E 'ERROR: |runtime error|abort|==[0-9]+==' "$artifacts/fuzz.log" >&2 || true
    status=1
  fi
done
exit "$status"
