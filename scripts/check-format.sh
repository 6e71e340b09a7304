#!/usr/bin/env bash
# Checks that every C++ file of the repository is formatted as .clang-format says (STYLE.md):
# clang-format --dry-run -Werror on each tracked .cpp and .h. Exits non-zero listing the files
# that are not; `clang-format -i FILE` fixes one.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root"
format="$(command -v clang-format-14 || command -v clang-format || true)"
if [[ -z "$format" ]]; then
    echo "check-format: clang-format is not installed (scripts/install-deps.sh installs it)" >&2
    exit 2
fi
mapfile -t files < <(git ls-files '*.cpp' '*.h')
bad=()
for f in "${files[@]}"; do
    "$format" --dry-run -Werror "$f" > /dev/null 2>&1 || bad+=("$f")
done
if [[ ${#bad[@]} -gt 0 ]]; then
    echo "check-format: ${#bad[@]} of ${#files[@]} files are not formatted (clang-format -i FILE):" >&2
    printf '  %s\n' "${bad[@]}" >&2
    exit 1
fi
echo "check-format: all ${#files[@]} C++ files formatted as .clang-format says"
