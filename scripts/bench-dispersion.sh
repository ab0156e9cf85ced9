#!/usr/bin/env bash
# End-to-end dispersion throughput and peak memory of the release binary, for several study
# sizes: read the workbook, fly every run, write the runs CSV and the workbook (Runs sheet,
# statistics, chart). Prints wall time, runs/s, flights/s and peak resident memory (GNU time's
# maximum RSS) per N, so "memory flat in N" and the flights/s figure can be checked on any
# machine. Two studies, every uncertainty of samples/manual-uncertainties.toml on:
#   * samples/manual-single-stage.xlsx: the manual rocket, drogue and main, no wind
#     (one flight per run);
#   * samples/manual-wind.xlsx: the same rocket under a measured wind, both components
#     (in-plane, cross-plane and no-wind runs: three flights per run).
# The figures are appended to docs/performance.md's Measurements with the command, the reference
# and the date (--no-record: printed only).
#   scripts/bench-dispersion.sh [--no-record] [N...]        (default: 2000 20000 100000)
set -euo pipefail
cd "$(dirname "$0")/.."
record=1
if [ "${1:-}" = "--no-record" ]; then record=0; shift; fi
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(2000 20000 100000)
[ -x /usr/bin/time ] || { echo "needs GNU time (/usr/bin/time) for the peak memory" >&2; exit 1; }
cargo build --release --quiet
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "$(nproc) cores"
# A reference for the machine's state: one `run` of the manual rocket end to end (79 ms median on
# an idle development machine, docs/performance.md). A VM sharing or throttling its cores shows
# here first.
cp samples/manual-single-stage.xlsx "$out/ref.xlsx"
/usr/bin/time -f '%e' -o "$out/time" ./target/release/skyaero run "$out/ref.xlsx" > /dev/null
reference="skyaero run samples/manual-single-stage.xlsx took $(cat "$out/time") s"
echo "reference: $reference"
printf '%-28s %8s %8s %9s %10s %9s\n' study N wall_s runs/s flights/s peak_MB | tee "$out/table"
for input in samples/manual-single-stage.xlsx samples/manual-wind.xlsx; do
  for n in "${sizes[@]}"; do
    /usr/bin/time -f '%e %M' -o "$out/time" ./target/release/skyaero dispersion "$input" \
      --uncertainties samples/manual-uncertainties.toml --runs "$n" --seed 1 \
      -o "$out/d.xlsx" > "$out/stdout"
    read -r wall kb < "$out/time"
    # "... flights/s (3 per run: in-plane, ...)": the flights each run took.
    per=$(sed -n 's/.*flights\/s (\([0-9]*\) per run.*/\1/p' "$out/stdout")
    awk -v s="$(basename "$input")" -v n="$n" -v w="$wall" -v k="$kb" -v p="$per" 'BEGIN {
      printf "%-28s %8d %8.2f %9.0f %10.0f %9.1f\n", s, n, w, n / w, n * p / w, k / 1024 }' \
      | tee -a "$out/table"
  done
done
if [ "$record" = 1 ]; then
  {
    echo "- $(date -u +%Y-%m-%d), \`scripts/bench-dispersion.sh ${sizes[*]}\`, $(nproc) cores," \
      "reference: $reference:"
    echo
    sed 's/^/      /' "$out/table"
    echo
  } >> docs/performance.md
fi
