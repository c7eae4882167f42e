#!/usr/bin/env bash
# The unit tests of the torch-free layers under AddressSanitizer + UndefinedBehaviorSanitizer (issue 23;
# docs/RELIABILITY.md "Fuzzing and sanitizers").
# Usage: scripts/sanitize.sh [layer ...]   (default: core scene nav render sim lang task synth)
# Builds build-asan/ with clang (-O1 -g, -fsanitize=address,undefined, UBSan aborting at its first report,
# no LibTorch), the CLI (some tests run it) and tests/<layer>'s unit binaries, then `ctest -L unit` on them
# (LeakSanitizer on; leaks that system libraries keep are suppressed in scripts/lsan.supp).
# Environment: JOBS (build jobs, default 1), NICE (default 19), CTEST_JOBS (default 1).
set -euo pipefail
cd "$(dirname "$0")/.."

layers=("$@")
[ ${#layers[@]} -gt 0 ] || layers=(core scene nav render sim lang task synth)
jobs=${JOBS:-1}
nice_level=${NICE:-19}
build=build-asan

san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
nice -n "$nice_level" cmake -S . -B "$build" -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_BUILD_TYPE=Debug -DRVINAV_WITH_TORCH=OFF -DRVINAV_BUILD_TESTS=ON -DRVINAV_BUILD_FUZZ=OFF \
  "-DCMAKE_CXX_FLAGS=-O1 -g $san" "-DCMAKE_C_FLAGS=-O1 -g $san" "-DCMAKE_EXE_LINKER_FLAGS=$san" >/dev/null
targets=(rvinav)
for l in "${layers[@]}"; do targets+=("${l}_unit_tests"); done
nice -n "$nice_level" cmake --build "$build" -j"$jobs" --target "${targets[@]}"

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$(pwd)/scripts/lsan.supp:print_suppressions=0}
# Every unit binary built in build-asan/ runs (the layers not built register only unlabelled *_NOT_BUILT
# placeholders, which -L unit leaves out).
if ! nice -n "$nice_level" ctest --test-dir "$build" -L unit --output-on-failure -j"${CTEST_JOBS:-1}" --timeout 900 \
     --output-log "$build/ctest.log"; then
  echo "sanitize.sh: failures above (full log: $build/ctest.log)" >&2
  exit 1
fi
echo "sanitize.sh: ${layers[*]}: unit tests pass under ASan + UBSan"
