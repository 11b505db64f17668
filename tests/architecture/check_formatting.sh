#!/usr/bin/env bash
# Fails, listing the files, when a C++ source of the tree differs from what .clang-format makes
# of it. Usage: check_formatting.sh SOURCE_DIR CLANG_FORMAT
# Fix: git ls-files '*.cpp' '*.hpp' '*.cpp.in' | xargs clang-format -i
set -uo pipefail
root=$1 clang_format=$2
cd "$root" || exit 2
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "check_formatting: $root is not a git checkout; nothing to check" >&2
  exit 0
fi
bad=()
while IFS= read -r file; do
  [ -f "$file" ] || continue
  "$clang_format" --dry-run --Werror "$file" >/dev/null 2>&1 || bad+=("$file")
done < <(git ls-files '*.cpp' '*.hpp' '*.cpp.in' | grep -v '^tests/architecture/fixtures/')
if [ ${#bad[@]} -gt 0 ]; then
  printf 'not formatted as .clang-format says:\n'; printf '  %s\n' "${bad[@]}"
  exit 1
fi
echo "every C++ file is formatted as .clang-format says"
