#!/usr/bin/env bash
# Fuzzes the CSV reader, the dip / angle / axis-map parsers and the calibrator with
# cargo-fuzz (libFuzzer) on the stable toolchain (no sanitizer: `-s none`; debug
# assertions and overflow checks on: `-a`). Each target starts from its committed seed
# corpus fuzz/corpus/TARGET (read only); new inputs go to fuzz/work/TARGET (ignored by
# git), crashes to fuzz/artifacts/TARGET.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET ...]    # default: 600 s each, all targets
#
# Prints executions and crashes per target; exits 1 when any target crashed (a panic,
# a timeout of more than 10 s on one input, or more than 2 GiB of memory). A crash's
# reproducer: cargo fuzz run -s none -a TARGET fuzz/artifacts/TARGET/crash-…
# (then minimize with `cargo fuzz tmin -s none -a TARGET FILE`).
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"

CARGO_FUZZ_VERSION=0.13.2
SECS=${1:-600}
shift || true
TARGETS=("$@")
[ ${#TARGETS[@]} -gt 0 ] || TARGETS=(csv_parse dip_parse calibrate)
case $SECS in '' | *[!0-9]*) echo "fuzz: SECONDS must be a whole number, got '$SECS'" >&2; exit 2 ;; esac

if [ "$(cargo fuzz --version 2>/dev/null | awk '{print $2}')" != "$CARGO_FUZZ_VERSION" ]; then
  echo "[fuzz] installing cargo-fuzz $CARGO_FUZZ_VERSION"
  cargo install cargo-fuzz --version "=$CARGO_FUZZ_VERSION" --locked || exit 1
fi

echo "[fuzz] building ${TARGETS[*]} (cargo fuzz build -s none -a)"
cargo fuzz build -s none -a >/dev/null 2>fuzz/build.log || { cat fuzz/build.log >&2; exit 1; }
rm -f fuzz/build.log

mkdir -p fuzz/work/logs
status=0
summary=()
for t in "${TARGETS[@]}"; do
  [ -d "fuzz/corpus/$t" ] || { echo "fuzz: no seed corpus fuzz/corpus/$t" >&2; exit 2; }
  mkdir -p "fuzz/work/$t" "fuzz/artifacts/$t"
  before=$(find "fuzz/artifacts/$t" -type f | wc -l)
  log="fuzz/work/logs/$t.log"
  echo "[fuzz] $t: ${SECS} s from $(find "fuzz/corpus/$t" -type f | wc -l) seeds (log: $log)"
  start=$(date +%s)
  cargo fuzz run -s none -a "$t" "fuzz/work/$t" "fuzz/corpus/$t" -- \
    -max_total_time="$SECS" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 >"$log" 2>&1
  rc=$?
  took=$(($(date +%s) - start))
  execs=$(sed -nE 's/^stat::number_of_executed_units: *([0-9]+).*/\1/p' "$log" | tail -1)
  [ -n "$execs" ] || execs=$(sed -nE 's/^#([0-9]+).*/\1/p' "$log" | tail -1)
  [ -n "$execs" ] || execs=0
  rate=$(sed -nE 's/^stat::average_exec_per_sec: *([0-9]+).*/\1/p' "$log" | tail -1)
  cov=$(sed -nE 's/^#[0-9]+.*cov: ([0-9]+).*/\1/p' "$log" | tail -1)
  crashes=$(($(find "fuzz/artifacts/$t" -type f | wc -l) - before))
  if [ "$rc" -ne 0 ] && [ "$crashes" -eq 0 ]; then crashes=1; fi
  line="$t: ${took} s, ${execs} executions (${rate:-?}/s), coverage ${cov:-?} edges, ${crashes} crashes"
  if [ "$crashes" -gt 0 ]; then
    status=1
    line="$line  <- see $log and fuzz/artifacts/$t"
    grep -m3 -E "panicked at|ERROR: libFuzzer|SUMMARY" "$log" | sed 's/^/    /'
  fi
  echo "[fuzz] $line"
  summary+=("$line")
done

echo
echo "fuzz summary (${SECS} s per target):"
printf '  %s\n' "${summary[@]}"
[ "$status" -eq 0 ] && echo "fuzz: no crashes" || echo "fuzz: CRASHES FOUND"
exit "$status"
