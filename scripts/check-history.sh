#!/usr/bin/env bash
# Comments, docs and samples state the rule, not its history: no issue numbers, commit hashes or
# references to the private source folder in the product. Lists every hit and fails if any.
#   scripts/check-history.sh
set -euo pipefail
cd "$(dirname "$0")/.."
paths=(src tests samples docs README.md)
# -I skips binary files (workbooks, images); -P for the hash pattern's look-ahead.
patterns=(
  '[Ii]ssues? #?[0-9]'
  '`(?=[0-9a-f]{7,40}`)[0-9]*[a-f][0-9a-f]*`'
  'seeds/'
)
hits=0
for pattern in "${patterns[@]}"; do
  if grep -rnIP --exclude-dir=target -e "$pattern" "${paths[@]}"; then
    hits=1
  fi
done
if [ "$hits" = 1 ]; then
  echo "error: the lines above cite history (an issue number, a commit hash or seeds/); say the rule instead" >&2
  exit 1
fi
echo "check-history: no issue numbers, commit hashes or seeds/ references"
