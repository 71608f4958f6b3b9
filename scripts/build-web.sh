#!/usr/bin/env bash
# Builds the wasm core into www/pkg (wasm-pack --target web; wasm-opt from npm's binaryen)
# and the service worker's file list (www/sw-files.js). Arguments go to cargo (--locked).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
wasm-pack build --target web --release --out-dir www/pkg --no-typescript --no-pack -- "$@" 2>&1 \
  | grep -v -e "failed to get wasm-pack version" -e "^\s*$" || true
test -s www/pkg/drillcal_bg.wasm || { echo "build-web: www/pkg/drillcal_bg.wasm was not produced" >&2; exit 1; }
printf '[build-web] www/pkg/drillcal_bg.wasm: %s bytes, %s bytes gzipped\n' \
  "$(wc -c < www/pkg/drillcal_bg.wasm)" "$(gzip -9c www/pkg/drillcal_bg.wasm | wc -c)"
node scripts/sw-files.mjs
