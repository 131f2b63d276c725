#!/bin/sh
# Every C++ source of the repository is formatted as .clang-format says (issue 18: clang-format
# applied once, checked here). Usage: check_format.sh CLANG_FORMAT SOURCE_DIR
set -u
cf="$1"
cd "$2" || exit 2
bad=""
n=0
for f in $(find app core dem calibration constitutive study tests \
             \( -name '*.cpp' -o -name '*.hpp' -o -name '*.h' \) -type f | sort); do
  n=$((n + 1))
  "$cf" --style=file --dry-run --Werror "$f" >/dev/null 2>&1 || bad="$bad $f"
done
if [ -n "$bad" ]; then
  echo "not formatted by .clang-format ($("$cf" --version)):"
  for f in $bad; do echo "  $f"; done
  echo "fix: $cf -i$bad"
  exit 1
fi
echo "$n C++ files formatted by .clang-format ($("$cf" --version))"
