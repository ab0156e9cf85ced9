#!/usr/bin/env bash
# Coverage-guided fuzzing of every parser that reads a user's file:
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]
# Targets: workbook (bytes → open → deck), eng, rse, thrust_csv, drag_csv, deck (JSON/TOML).
# Default: 60 s for each target, one after the other, under `nice -n 19` (FUZZ_NICE=0 to give
# it a core on a busy machine).
#
# Why this way: the targets are plain libfuzzer-sys binaries built with the stable toolchain's
# sanitizer-coverage instrumentation (`-C passes=sancov-module` and LLVM options, all stable
# rustc flags); only AddressSanitizer (`-Z sanitizer`) needs nightly, and safe Rust does not need
# it to find panics, aborts, overflows, hangs and runaway allocation, which libFuzzer reports
# through -rss_limit_mb and -timeout. So no nightly, no cargo-fuzz install.
#
# Seeds are in fuzz/corpus/TARGET (committed); what the fuzzer learns goes to fuzz/work/TARGET;
# a crash is saved in fuzz/artifacts/TARGET/ — add it as a regression test (tests/suite/fuzz_regressions.rs)
# and to the seeds. A run's log and libFuzzer's final stats are in fuzz/work/TARGET.log.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-60}
shift || true
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(workbook eng rse thrust_csv drag_csv deck)
fi
export RUSTFLAGS="-C passes=sancov-module \
-C llvm-args=-sanitizer-coverage-level=4 \
-C llvm-args=-sanitizer-coverage-inline-8bit-counters \
-C llvm-args=-sanitizer-coverage-pc-table \
-C llvm-args=-sanitizer-coverage-trace-compares \
--cfg fuzzing -C debug-assertions -C overflow-checks"
# An explicit --target keeps the instrumentation out of build scripts and proc macros.
# FUZZ_NO_BUILD=1 runs the binaries already built.
host=$(rustc -vV | sed -n 's/^host: //p')
[ -n "${FUZZ_NO_BUILD:-}" ] || nice -n "${FUZZ_NICE:-19}" cargo build --release --manifest-path fuzz/Cargo.toml --target-dir fuzz/target \
  --target "$host" --bins
for t in "${targets[@]}"; do
  mkdir -p "fuzz/work/$t" "fuzz/artifacts/$t" "fuzz/corpus/$t"
  echo "== $t: ${secs}s"
  nice -n "${FUZZ_NICE:-19}" "fuzz/target/$host/release/$t" \
    -max_total_time="$secs" -rss_limit_mb=2048 -timeout=10 -max_len=65536 \
    -artifact_prefix="fuzz/artifacts/$t/" -print_final_stats=1 \
    "fuzz/work/$t" "fuzz/corpus/$t" 2>&1 | tee "fuzz/work/$t.log" | grep -E "^(Done|stat::number_of_executed_units|==|.*(crash|deadly|leak|timeout|oom))" || true
done
