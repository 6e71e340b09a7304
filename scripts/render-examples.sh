#!/usr/bin/env bash
# Renders every example scene (examples/**/*.toml) into out/examples/NAME.png.
#
# Usage: scripts/render-examples.sh [OUT_DIR]
#   ILLUM=path   the illum binary (default: build/apps/illum/illum)
#   AA=N         anti-aliasing, N x N samples per pixel (default 3)
#
# Every scene is rendered even if one fails; the script exits non-zero if any render failed,
# if the binary is missing, or if two scenes would write the same NAME.png.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
illum="${ILLUM:-$root/build/apps/illum/illum}"
aa="${AA:-3}"
out="${1:-$root/out/examples}"

if [[ ! -x "$illum" ]]; then
    echo "render-examples: no illum binary at $illum (build it, or set ILLUM=path)" >&2
    exit 2
fi
mkdir -p "$out" || exit 2

mapfile -t scenes < <(find "$root/examples" -name '*.toml' -type f | LC_ALL=C sort)
if [[ ${#scenes[@]} -eq 0 ]]; then
    echo "render-examples: no scenes under $root/examples" >&2
    exit 2
fi

declare -A seen=()
failed=()
for scene in "${scenes[@]}"; do
    name="$(basename "$scene" .toml)"
    rel="${scene#"$root"/}"
    if [[ -n "${seen[$name]:-}" ]]; then
        echo "render-examples: $rel and ${seen[$name]} would both write $name.png" >&2
        failed+=("$rel")
        continue
    fi
    seen[$name]="$rel"
    if "$illum" render "$scene" -o "$out/$name.png" --aa "$aa"; then
        :
    else
        echo "render-examples: FAILED: $rel" >&2
        failed+=("$rel")
    fi
done

if [[ ${#failed[@]} -gt 0 ]]; then
    echo "render-examples: ${#failed[@]} of ${#scenes[@]} scenes failed: ${failed[*]}" >&2
    exit 1
fi
echo "render-examples: ${#scenes[@]} scenes rendered into $out"
