#!/usr/bin/env bash
# Runs every test: native (cargo test), the same core tests in headless Chromium
# (wasm-bindgen-test), formatting and lints, and the browser end-to-end suite (Playwright).
# Fails when any suite fails or when a suite that should run tests ran none.
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
LOG=$(mktemp -d)
status=0
total_pass=0
total_fail=0

bash scripts/setup.sh || { echo "test: setup failed" >&2; exit 1; }

suite() { # name, expected minimum of tests, log file, passed, failed
  local name=$1 min=$2 pass=$3 fail=$4
  total_pass=$((total_pass + pass)); total_fail=$((total_fail + fail))
  if [ "$fail" -gt 0 ]; then echo "FAIL  $name: $fail failed"; status=1;
  elif [ "$pass" -lt "$min" ]; then echo "FAIL  $name: ran $pass tests, expected at least $min"; status=1;
  else echo "ok    $name: $pass passed"; fi
}

count() { # sum "N passed" / "N failed" over cargo-style "test result:" lines
  grep -E '^test result:' "$1" | sed -E "s/.* ([0-9]+) $2.*/\1/" | awk '{s+=$1} END {print s+0}'
}

echo "== native tests (cargo test --release)"
cargo test --release --all-targets --no-fail-fast 2>&1 | tee "$LOG/native.txt" | grep -E '^(test result|error|failures:)|panicked' || true
[ "${PIPESTATUS[0]}" -eq 0 ] || status=1
cargo test --release --doc 2>&1 | tee "$LOG/doc.txt" | grep -E '^test result' || true
suite "native" 40 "$(($(count "$LOG/native.txt" passed) + $(count "$LOG/doc.txt" passed)))" "$(($(count "$LOG/native.txt" failed) + $(count "$LOG/doc.txt" failed)))"

echo "== format and lints (cargo fmt --check; clippy -D warnings natively and for wasm32; no-panic in library code; Biome and tsc for the page)"
lint() { # name, command...
  local name=$1; shift
  if "$@" > "$LOG/lint.txt" 2>&1; then echo "ok    $name"; else
    grep -E '^(error|warning|Diff in|types)|error TS' -A6 "$LOG/lint.txt" | head -40
    echo "FAIL  $name"; status=1
  fi
}
lint "cargo fmt --check" cargo fmt --check
lint "biome check (page JS: format + lint, biome.json)" biome check --error-on-warnings
lint "www/types matches the Rust types (scripts/types.sh --check)" bash scripts/types.sh --check
lint "tsc (page JS checked against the core's types, tsconfig.json)" tsc -p tsconfig.json
lint "the type check bites (a wrong field planted in a view: scripts/types-bite.mjs)" node scripts/types-bite.mjs
lint "the core's JSON matches www/types (the CLI's on the fixtures: scripts/types-json.mjs)" node scripts/types-json.mjs
lint "clippy, all targets" cargo clippy --release --all-targets --quiet -- -D warnings
lint "clippy, wasm32 (library and its tests)" cargo clippy --release --target wasm32-unknown-unknown --lib --tests --quiet -- -D warnings
lint "clippy no-panic (unwrap/expect/panic denied in library code)" cargo clippy --release --lib --quiet -- -D warnings \
  -D clippy::unwrap_used -D clippy::expect_used -D clippy::panic -D clippy::unimplemented -D clippy::todo

echo "== wasm tests in headless Chromium (wasm-pack test --chrome)"
WASM_BINDGEN_USE_BROWSER=1 wasm-pack test --headless --chrome --release 2>&1 | tee "$LOG/wasm.txt" | grep -E '^(test result|error)|Running tests/|panicked' || true
[ "${PIPESTATUS[0]}" -eq 0 ] || status=1
for t in accuracy adaptive apply calfile calibration compare correct csv_errors dip errormodel_family golden intake ipm iscwsa model optimize outliers owsg paper temperature verdict web web_acquire web_handheld well; do
  grep -q "Running tests/$t.rs" "$LOG/wasm.txt" || { echo "FAIL  wasm suite tests/$t.rs did not run"; status=1; }
done
suite "wasm (Chromium)" 30 "$(count "$LOG/wasm.txt" passed)" "$(count "$LOG/wasm.txt" failed)"

echo "== independent oracle (welleng 0.30.0 from PyPI in a venv under target/, test-only)"
# the IPM export read by welleng and propagated on two wells that are not ISCWSA examples
# (within 2 % of drillcal at every station), and welleng's OWSG covariances recomputed:
# the figures tests/owsg.rs compares with must be what welleng gives today
oracle_pass=0; oracle_fail=0
if bash tests/oracle/ipm.sh target/release/drillcal > "$LOG/oracle-ipm.txt" 2>&1; then oracle_pass=$((oracle_pass + 1)); else oracle_fail=$((oracle_fail + 1)); tail -20 "$LOG/oracle-ipm.txt"; fi
if "$(bash tests/oracle/welleng_venv.sh)" tests/oracle/welleng_owsg.py > "$LOG/oracle-owsg.txt" 2>&1 && git diff --quiet -- tests/data/owsg; then
  oracle_pass=$((oracle_pass + 1))
else
  oracle_fail=$((oracle_fail + 1)); tail -20 "$LOG/oracle-owsg.txt"; git diff --stat -- tests/data/owsg
fi
suite "oracle (welleng)" 2 "$oracle_pass" "$oracle_fail"

echo "== ISCWSA's model schema (jsonschema 4.26.0 + referencing 0.37.0 from PyPI in a venv under target/, test-only)"
# ISCWSA's published models (0 errors: the validator works) and drillcal's plain,
# MWD+SRGM+AX, MWD+IFR1+AX, MWD+IFR1+MS and MWD+IFR2 exports against schemas/model.json,
# with each file's hash_value and model_uuid recomputed by ISCWSA's rules
if "$(bash tests/oracle/schema_venv.sh)" tests/oracle/iscwsa_schema.py target/release/drillcal > "$LOG/oracle-schema.txt" 2>&1; then
  schema_fail=0
else
  schema_fail=1; grep -v '^ok' "$LOG/oracle-schema.txt" | tail -30
fi
# one test per file validated
suite "ISCWSA model schema" 25 "$(grep -c '^ok ' "$LOG/oracle-schema.txt")" "$(grep -c '^FAIL' "$LOG/oracle-schema.txt")"
[ "$schema_fail" -eq 0 ] || status=1

echo "== browser end-to-end (Playwright + Chromium)"
if bash scripts/build-web.sh && node scripts/single-file.mjs; then
  node --test tests/e2e/ 2>&1 | tee "$LOG/e2e.txt" | grep -E '^# (tests|pass|fail)|^not ok' || true
  [ "${PIPESTATUS[0]}" -eq 0 ] || status=1
  suite "e2e" 5 "$(sed -nE 's/^# pass ([0-9]+).*/\1/p' "$LOG/e2e.txt" | tail -1)" "$(sed -nE 's/^# fail ([0-9]+).*/\1/p' "$LOG/e2e.txt" | tail -1)"
else
  echo "FAIL  web build"; status=1
fi
bash scripts/check-release.sh || status=1

echo
echo "tests: $total_pass passed, $total_fail failed"
[ "$status" -eq 0 ] && echo "all suites passed" || echo "SOME SUITES FAILED (logs in $LOG)"
exit "$status"
