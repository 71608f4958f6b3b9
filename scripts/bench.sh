#!/usr/bin/env bash
# Benchmarks the core and writes BENCHMARKS.md:
#   1. release build, the data: drillcal simulate --dip 73 --profile dual --seed 1
#      (24 rows) and the same with --repeats 41667 (1,000,008 rows) in bench/out/;
#   2. criterion (benches/core.rs) on those files;
#   3. the SciPy baseline (bench/scipy_baseline.py, venv in bench/.venv) on the same files;
#   4. the wasm core in node (a nodejs wasm-pack build in a temp dir; bench/wasm-node.mjs);
#   5. the page bench in headless Chromium (bench/wasm-bench.mjs), where present;
#   6. bench/report.py: BENCHMARKS.md from bench/out/*.json.
#
#   bash scripts/bench.sh            # everything (~6 min on 2 cores)
#   SKIP_CHROMIUM=1 bash scripts/bench.sh
# Numbers depend on the load of the machine: the report records it.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
export PATH="$HOME/.cargo/bin:$ROOT/node_modules/.bin:$PATH"
OUT=bench/out
mkdir -p "$OUT"
rm -f "$OUT"/*.json "$OUT"/*.jsonl "$OUT"/*.txt
say() { printf '[bench] %s\n' "$*"; }
uptime >"$OUT/load-start.txt"
date -u +%Y-%m-%dT%H:%M:%SZ >"$OUT/date.txt"

# Everything is built first, then measured from the built binaries, so that edits to
# src/ during the (minutes-long) measurements cannot mix versions; a change during the
# builds makes them start again (twice at most), and the report names the source.
fingerprint() { cat Cargo.toml Cargo.lock $(find src -type f | sort) | sha1sum | cut -c1-12; }
PKG=$(mktemp -d "${TMPDIR:-/tmp}/drillcal-wasm-node.XXXXXX")
trap 'rm -rf "$PKG"' EXIT
CHROMIUM=0
[ -f bench/wasm-bench.mjs ] && [ -z "${SKIP_CHROMIUM:-}" ] && CHROMIUM=1
for attempt in 1 2 3; do
  before=$(fingerprint)
  say "release build (native CLI, criterion bench, nodejs wasm$([ $CHROMIUM = 1 ] && echo ', www/pkg'))"
  cargo build --release --quiet
  BENCH_EXE=$(cargo bench --bench core --no-run --message-format=json 2>"$OUT/cargo-bench-build.txt" \
    | python3 -c 'import json, sys
for m in map(json.loads, sys.stdin):
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "core":
        print(m["executable"])')
  [ -x "$BENCH_EXE" ] || { cat "$OUT/cargo-bench-build.txt" >&2; echo "bench: building benches/core.rs failed" >&2; exit 1; }
  wasm-pack build --target nodejs --release --out-dir "$PKG" --no-typescript >"$OUT/wasm-pack.txt" 2>&1 || true
  test -s "$PKG/drillcal_bg.wasm" || { cat "$OUT/wasm-pack.txt" >&2; echo "bench: the nodejs wasm build failed" >&2; exit 1; }
  if [ $CHROMIUM = 1 ] && ! bash scripts/build-web.sh >"$OUT/build-web.txt" 2>&1; then
    say "www/pkg build failed: no Chromium numbers ($(tail -n 2 "$OUT/build-web.txt" | tr '\n' ' '))"
    CHROMIUM=0
  fi
  cp target/release/drillcal "$PKG/drillcal-cli"
  [ "$(fingerprint)" = "$before" ] && break
  say "src/ changed during the builds: building again"
done
printf '{"commit": "%s", "dirty": %s, "fingerprint": "%s", "consistent": %s}\n' "$(git rev-parse --short HEAD 2>/dev/null || echo '?')" \
  "$(git diff --quiet HEAD -- src Cargo.toml 2>/dev/null && echo false || echo true)" "$before" \
  "$([ "$(fingerprint)" = "$before" ] && echo true || echo false)" >"$OUT/source.json"

say "data: dual profile at 73°, 24 rows and 1,000,008 rows"
"$PKG/drillcal-cli" simulate --dip 73 --profile dual --seed 1 --out "$OUT/dual24.csv"
"$PKG/drillcal-cli" simulate --dip 73 --profile dual --seed 1 --repeats 41667 --out "$OUT/dual1m.csv"

say "CLI end to end, 1,000,008 rows (wall time, peak memory): best of 3"
for i in 1 2 3; do
  /usr/bin/time -f '{"wall_s": %e, "peak_rss_kb": %M}' -o "$OUT/cli-1m-$i.json" \
    "$PKG/drillcal-cli" calibrate "$OUT/dual1m.csv" --dip 73 --format json >/dev/null
done
python3 -c 'import json, os, sys
runs = [json.load(open(f"{sys.argv[1]}/cli-1m-{i}.json")) for i in (1, 2, 3)]
best = min(runs, key=lambda r: r["wall_s"])
best["file_bytes"] = os.path.getsize(f"{sys.argv[1]}/dual1m.csv")
best["peak_rss_kb_max"] = max(r["peak_rss_kb"] for r in runs)
json.dump(best, open(f"{sys.argv[1]}/cli-1m.json", "w"))' "$OUT"

say "criterion (benches/core.rs)"
rm -rf "${CARGO_TARGET_DIR:-target}/criterion" # no stale estimates in the report
DRILLCAL_BENCH_DATA="$ROOT/$OUT" "$BENCH_EXE" --bench 2>&1 | tee "$OUT/criterion.txt" | grep -E '^[a-z_0-9]+/[a-z_0-9/]+|time:' || true
[ "${PIPESTATUS[0]}" -eq 0 ] || { echo "bench: the criterion run failed (see $OUT/criterion.txt)" >&2; exit 1; }

say "SciPy baseline"
PY=bench/.venv/bin/python
if ! "$PY" -c 'import numpy, scipy, threadpoolctl' 2>/dev/null; then
  say "creating bench/.venv (numpy, scipy, threadpoolctl)"
  python3 -m venv bench/.venv
  "$PY" -m pip install --quiet --disable-pip-version-check numpy==2.4.6 scipy==1.17.1 threadpoolctl==3.8.0
fi
# OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE (set on some machines of this kind for old
# OpenBLAS builds) slow a current numpy: unset in this command only; the report records
# which kernel ran (threadpoolctl) and whether they were set.
printf '{"OPENBLAS_CORETYPE": "%s", "OPENBLAS_L2_SIZE": "%s"}\n' "${OPENBLAS_CORETYPE:-}" "${OPENBLAS_L2_SIZE:-}" >"$OUT/openblas-env.json"
env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE "$PY" bench/scipy_baseline.py "$OUT/dual24.csv" "$OUT/dual1m.csv" >"$OUT/scipy.jsonl"

say "wasm in node"
node bench/wasm-node.mjs "$PKG" "$OUT" >"$OUT/wasm-node.json"

if [ $CHROMIUM = 1 ]; then
  say "wasm in headless Chromium (bench/wasm-bench.mjs)"
  if ! node bench/wasm-bench.mjs >"$OUT/wasm-chromium.json" 2>"$OUT/wasm-chromium.err"; then
    say "Chromium bench failed (no Chromium column): $(tail -n 3 "$OUT/wasm-chromium.err" | tr '\n' ' ' | cut -c1-300)"
    rm -f "$OUT/wasm-chromium.json"
  fi
fi

uptime >"$OUT/load-end.txt"
say "writing BENCHMARKS.md"
python3 bench/report.py "$OUT" BENCHMARKS.md
