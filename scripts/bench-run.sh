#!/usr/bin/env bash
# End-to-end timing of `skyaero run` on a sample (read workbook, fly, write workbook + JSON):
# prints the median and minimum wall time of N runs of the release binary.
#   scripts/bench-run.sh [samples/manual-single-stage.xlsx] [N]
set -euo pipefail
cd "$(dirname "$0")/.."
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
echo "skyaero run $input: median $(( median / 1000 )).$(( median % 1000 / 100 )) ms, min $(( sorted[0] / 1000 )).$(( sorted[0] % 1000 / 100 )) ms over $n runs"
