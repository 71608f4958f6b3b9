#!/usr/bin/env bash
# Builds the wasm core into www/pkg (wasm-pack --target web; wasm-opt from npm's binaryen; the
# glue's .d.ts too, so that tsc reads it instead of checking the glue's JS)
# the page's HTML (www/index.html from www/page.html and the views' markup in www/views/*.html)
# and the service worker's file list (www/sw-files.js). Arguments go to cargo (--locked).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
# grep only filters the log; wasm-pack's own status decides (an old www/pkg must not pass)
set +e
wasm-pack build --target web --release --out-dir www/pkg --no-pack -- "$@" 2>&1 \
  | grep -v -e "failed to get wasm-pack version" -e "^\s*$"
status=${PIPESTATUS[0]}
set -e
[ "$status" -eq 0 ] || { echo "build-web: wasm-pack failed (status $status)" >&2; exit 1; }
test -s www/pkg/drillcal_bg.wasm || { echo "build-web: www/pkg/drillcal_bg.wasm was not produced" >&2; exit 1; }
printf '[build-web] www/pkg/drillcal_bg.wasm: %s bytes, %s bytes gzipped\n' \
  "$(wc -c < www/pkg/drillcal_bg.wasm)" "$(gzip -9c www/pkg/drillcal_bg.wasm | wc -c)"
node scripts/page-html.mjs
node scripts/sw-files.mjs
