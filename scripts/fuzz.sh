#!/usr/bin/env bash
# Builds the libFuzzer fuzzers (build-fuzz/, clang, ASan + UBSan) and runs each one briefly:
# every input of its checked-in corpus (fuzz/corpus/TARGET), then a fixed number of mutations
# from a fixed seed (at most 60 s of them per fuzzer, to bound CI's time). Exits non-zero on
# any crash, leak, timeout or out-of-memory; the input that failed is left in
# build-fuzz/findings/TARGET/. docs/fuzzing.md has the long runs.
#
# Usage: scripts/fuzz.sh [--runs N] [--seconds S] [--max-len BYTES] [TARGET...]
#          (targets: scene_toml obj ply texture assimp; default all)
#        scripts/fuzz.sh --merge-seeds [TARGET...]
#          (rebuilds fuzz/corpus/ from the seeds of fuzz/collect_seeds.py)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${ILLUM_FUZZ_BUILD:-$root/build-fuzz}"
runs=20000
seconds=60
max_len=65536
merge=0
targets=()
while [ $# -gt 0 ]; do
  case "$1" in
    --runs) runs="$2"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --max-len) max_len="$2"; shift 2 ;;
    --merge-seeds) merge=1; shift ;;
    *) targets+=("$1"); shift ;;
  esac
done
[ ${#targets[@]} -gt 0 ] || targets=(scene_toml obj ply texture assimp)

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER=ccache -DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DILLUM_FUZZ=ON -DILLUM_BUILD_TESTS=OFF -DILLUM_BUILD_BENCH=OFF -DILLUM_BUILD_VIEWER=OFF \
  "${launcher[@]}" >/dev/null
cmake --build "$build" --target $(printf 'fuzz_%s ' "${targets[@]}")

# The same bounds as the long runs: illum's readers must refuse what would need more.
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=0"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/fuzz/lsan.supp"
common=(-rss_limit_mb=2048 -timeout=10 -max_len="$max_len")

dict() {
  case "$1" in
    scene_toml) echo "-dict=$root/fuzz/dict/scene_toml.dict" ;;
    obj) echo "-dict=$root/fuzz/dict/obj.dict" ;;
    ply) echo "-dict=$root/fuzz/dict/ply.dict" ;;
    assimp) echo "-dict=$root/fuzz/dict/gltf.dict" ;;
  esac
}

status=0
for t in "${targets[@]}"; do
  exe="$build/fuzz/fuzz_$t"
  corpus="$root/fuzz/corpus/$t"
  if [ "$merge" = 1 ]; then
    seeds="$(mktemp -d)"
    python3 "$root/fuzz/collect_seeds.py" "$seeds" >/dev/null
    mkdir -p "$corpus"
    "$exe" -merge=1 "${common[@]}" "$corpus" "$seeds/$t"
    rm -rf "$seeds"
    continue
  fi
  findings="$build/findings/$t"
  mkdir -p "$findings"
  if [ "$t" = assimp ] && [ "${ILLUM_FUZZ_ASSIMP_MUTATE:-0}" = 0 ]; then
    # Only the corpus: a few hundred mutations find one of the crashes inside Debian's assimp
    # 5.2.5 that illum cannot fix yet (docs/fuzzing.md, "Found, not fixed here").
    echo "== fuzz_$t: the corpus ($(ls "$corpus" | wc -l) inputs)"
    if ! "$exe" "${common[@]}" -artifact_prefix="$findings/" "$corpus"/* \
        >"$build/findings/$t.log" 2>&1; then
      echo "fuzz_$t FAILED; the log is in $build/findings/$t.log"
      tail -40 "$build/findings/$t.log"
      status=1
    fi
    continue
  fi
  echo "== fuzz_$t: the corpus ($(ls "$corpus" | wc -l) inputs), then $runs mutations"
  # Copy the corpus, so that new inputs found here do not land in the checked-in folder.
  work="$build/corpus-run/$t"
  rm -rf "$work" && mkdir -p "$work" && cp "$corpus"/* "$work"/
  if ! "$exe" "${common[@]}" $(dict "$t") -seed=1 -runs="$runs" \
      -max_total_time="$seconds" -artifact_prefix="$findings/" \
      -print_final_stats=1 "$work" 2>"$build/findings/$t.log"; then
    echo "fuzz_$t FAILED; the input is in $findings/, the log in $build/findings/$t.log"
    tail -40 "$build/findings/$t.log"
    status=1
  else
    grep -E "^(Done|stat::number_of_executed_units)" "$build/findings/$t.log" || true
  fi
done
exit $status
