#!/usr/bin/env bash
# End-to-end timing of `skyaero run` on a sample (read workbook, fly, write workbook + JSON):
# prints the median and minimum wall time of N runs of the release binary and appends them to
# docs/performance.md's Measurements with the command, the date and the core count (this script's
# own figure for the manual rocket is the reference the other figures are read against).
#   scripts/bench-run.sh [--no-record] [samples/manual-single-stage.xlsx] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
record=1
if [ "${1:-}" = "--no-record" ]; then record=0; shift; fi
input=${1:-samples/manual-single-stage.xlsx}
n=${2:-20}
cargo build --release --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
times=()
for _ in $(seq "$n"); do
  t0=$(date +%s%N)
  ./target/release/skyaero run "$input" -o "$out/out.xlsx" --json "$out/s.json" > /dev/null
  t1=$(date +%s%N)
  times+=($(( (t1 - t0) / 1000 )))
done
sorted=($(printf '%s\n' "${times[@]}" | sort -n))
median=${sorted[$(( n / 2 ))]}
line="skyaero run $input: median $(( median / 1000 )).$(( median % 1000 / 100 )) ms, min $(( sorted[0] / 1000 )).$(( sorted[0] % 1000 / 100 )) ms over $n runs"
echo "$line"
if [ "$record" = 1 ]; then
  echo "- $(date -u +%Y-%m-%d), \`scripts/bench-run.sh $input $n\`, $(nproc) cores: $line" \
    >> docs/performance.md
fi
