#!/usr/bin/env bash
# Builds the page (wasm + single-file HTML) and serves www/ on 127.0.0.1:${PORT:-8000}.
set -euo pipefail
cd "$(dirname "$0")/.."
PORT="${PORT:-8000}"
bash scripts/setup.sh
bash scripts/build-web.sh
node scripts/single-file.mjs
echo "[serve] open http://127.0.0.1:${PORT}/  (Ctrl-C stops)"
echo "[serve] no server needed: $PWD/dist/drillcal.html"
exec python3 -m http.server "$PORT" --bind 127.0.0.1 --directory www
