#!/usr/bin/env bash
# Installs, builds and runs every test: the Release build (unit tests, and the OpenGL
# conformance tests against Mesa), then the same suite built with AddressSanitizer and
# UndefinedBehaviorSanitizer, then the fuzzers (a short run of each) and the multi-threaded
# tests built with ThreadSanitizer (docs/fuzzing.md).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
jobs="$(nproc)"
bash "$root/scripts/install-deps.sh"

echo "== Formatting (.clang-format)"
bash "$root/scripts/check-format.sh"

echo "== Release build and tests"
bash "$root/scripts/build.sh" "$root/build"
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"

echo "== AddressSanitizer + UndefinedBehaviorSanitizer build and tests"
bash "$root/scripts/build.sh" "$root/build-sanitize" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DILLUM_SANITIZE=ON -DILLUM_BUILD_BENCH=OFF
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$root/build-sanitize" --output-on-failure -j "$jobs"

echo "== Fuzzers (libFuzzer, clang, ASan + UBSan): the checked-in corpus and a short run of each"
bash "$root/scripts/fuzz.sh"

echo "== ThreadSanitizer build of the multi-threaded tests"
bash "$root/scripts/build.sh" "$root/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DILLUM_TSAN=ON -DILLUM_BUILD_BENCH=OFF -DILLUM_BUILD_VIEWER=OFF
# history_size=7: the longest history, so that the worker stacks (and their TBB frames) of
# the suppressed reports can be restored.
export TSAN_OPTIONS="halt_on_error=1:history_size=7:suppressions=$root/tests/tsan.supp"
ctest --test-dir "$root/build-tsan" --output-on-failure -j "$jobs"
