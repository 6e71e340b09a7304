#!/usr/bin/env bash
# Checks that a refactoring changed no output: builds the illum CLI at an old commit and at the
# working tree, renders every example scene and test scene with every renderer (float .pfm, so
# that a change in the last bit shows), runs `explain` on a few pixels, and compares the files
# byte by byte.
#
# Usage: scripts/render-identity.sh OLD_COMMIT
#   Builds OLD_COMMIT in a git worktree under $IDENTITY_DIR (default: ../illum-identity, beside
#   the checkout) and the working tree in build/. Exit 0 when every output is identical.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
old="${1:?usage: render-identity.sh OLD_COMMIT}"
work="${IDENTITY_DIR:-$(dirname "$root")/illum-identity}"
jobs="$(nproc)"

build_illum() {  # SOURCE BUILD: only the CLI; an existing build keeps its configuration
    if [[ ! -f "$2/CMakeCache.txt" ]]; then
        cmake -S "$1" -B "$2" -G Ninja -DCMAKE_BUILD_TYPE=Release -DILLUM_BUILD_TESTS=OFF \
            -DILLUM_BUILD_BENCH=OFF -DILLUM_BUILD_VIEWER=OFF >/dev/null || return 1
    fi
    cmake --build "$2" -j "$jobs" --target illum >/dev/null || return 1
}

mkdir -p "$work"
if [[ ! -d "$work/tree/.git" && ! -f "$work/tree/.git" ]]; then
    git -C "$root" worktree add --detach "$work/tree" "$old" >/dev/null || exit 2
fi
git -C "$work/tree" checkout --quiet --detach "$old" || exit 2
echo "render-identity: building $old and the working tree"
build_illum "$work/tree" "$work/tree/build" || { echo "render-identity: build of $old failed" >&2; exit 2; }
build_illum "$root" "$root/build" || { echo "render-identity: build of the working tree failed" >&2; exit 2; }

mapfile -t scenes < <(cd "$root" && { find examples -name '*.toml' -type f;
    echo tests/data/scenes/full.toml; echo tests/data/scenes/every_key.toml;
    echo tests/data/scenes/whitted_worst_case.toml; } | LC_ALL=C sort)

render_all() {  # ILLUM OUT_DIR
    local illum="$1" out="$2" scene name
    rm -rf "$out" && mkdir -p "$out"
    for scene in "${scenes[@]}"; do
        name="$(echo "${scene%.toml}" | tr / _)"
        (cd "$root" &&
        "$illum" render "$scene" -o "$out/$name.raster.pfm" --aa 2 --threads 2 &&
        "$illum" render "$scene" -o "$out/$name.raster.png" &&
        "$illum" render "$scene" --renderer whitted -o "$out/$name.whitted.pfm" --width 160 \
            --height 120 &&
        "$illum" render "$scene" --renderer path --spp 4 --width 96 --height 72 \
            -o "$out/$name.path.pfm" &&
        "$illum" explain "$scene" --pixel 10,10 --width 64 --height 48 > "$out/$name.explain.txt" &&
        "$illum" explain "$scene" --pixel 32,24 --width 64 --height 48 --json \
            > "$out/$name.explain.json" &&
        "$illum" explain "$scene" --renderer whitted --pixel 32,24 --width 64 --height 48 \
            > "$out/$name.whitted-explain.txt") > "$out/$name.log" 2>&1
        echo "exit $?" >> "$out/$name.log"
    done
}

echo "render-identity: rendering ${#scenes[@]} scenes with each build"
render_all "$work/tree/build/apps/illum/illum" "$work/out-old"
render_all "$root/build/apps/illum/illum" "$work/out-new"
# Logs name temporary paths and times: compare only their exit lines. A scene that only the
# new build reads (it uses keys added since OLD_COMMIT) is listed, not counted.
different=0
compared=0
declare -A only_new=()
for f in "$work/out-old"/*.log; do
    g="$work/out-new/$(basename "$f")"
    if [[ "$(tail -n 1 "$f")" != "exit 0" && "$(tail -n 1 "$g")" == "exit 0" ]]; then
        name="$(basename "$f" .log)"
        only_new[$name]=1
        echo "NEW: $name renders only with the working tree (it fails at $old: $(grep -m1 error "$f"))"
    fi
done
for f in "$work/out-old"/*; do
    g="$work/out-new/$(basename "$f")"
    base="$(basename "$f")"
    [[ -n "${only_new[${base%%.*}]:-}" ]] && continue
    compared=$((compared + 1))
    if [[ "$f" == *.log ]]; then
        cmp -s <(tail -n 1 "$f") <(tail -n 1 "$g") || { echo "DIFFERENT exit: $(basename "$f")"; different=$((different + 1)); }
    elif ! cmp -s "$f" "$g"; then
        echo "DIFFERENT: $(basename "$f")"
        different=$((different + 1))
    fi
done
if [[ $different -gt 0 ]]; then
    echo "render-identity: $different of $compared outputs differ between $old and the working tree"
    exit 1
fi
echo "render-identity: all $compared outputs identical between $old and the working tree"
