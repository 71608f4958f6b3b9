#!/usr/bin/env bash
# The page's TypeScript declarations of what the core sends and takes (www/types/*.ts),
# generated from the Rust types by ts-rs (feature `ts`: `#[ts(export)]` makes a test per
# type that writes its file). `scripts/types.sh` rewrites www/types; `--check` generates
# into a temporary folder and fails when the committed declarations differ.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
out=$PWD/www/types
if [ "${1:-}" = "--check" ]; then out=$(mktemp -d); trap 'rm -rf "$out"' EXIT; fi
rm -rf "${out:?}"/*.ts
# u64/usize cross as JSON numbers (serde-wasm-bindgen's json_compatible), not bigint
export TS_RS_EXPORT_DIR="$out" TS_RS_LARGE_INT=number
cargo test --quiet --features ts --lib export_bindings > "$out/.log" 2>&1 || { cat "$out/.log" >&2; exit 1; }
rm -f "$out/.log"
# one file per type: two types of one name would write one file (give one a ts rename)
made=$(ls "$out"/*.ts | wc -l)
marked=$(grep -rho 'ts(export' src | wc -l)
[ "$made" -eq "$marked" ] || { echo "types: $marked types marked for export, $made files written: two share a name" >&2; exit 1; }
if [ "${1:-}" = "--check" ]; then
  if ! diff -ru www/types "$out" > /dev/null; then
    diff -ru www/types "$out" | head -40 >&2 || true
    echo "types: www/types differs from the Rust types; run scripts/types.sh and commit" >&2
    exit 1
  fi
  echo "types: www/types matches the Rust types ($(ls www/types | wc -l) files)"
else
  echo "types: wrote $(ls "$out" | wc -l) declarations to www/types"
fi
