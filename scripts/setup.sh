#!/usr/bin/env bash
# Installs everything the build and the tests need. Idempotent: every step checks the
# installed version first and skips when it matches. Safe on a fresh machine of this kind
# (no GitHub downloads: only crates.io, npm and Debian's packages are used).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"

WASM_PACK_VERSION=0.15.1
BINDGEN_VERSION=$(awk '/^name = "wasm-bindgen"$/{getline; gsub(/version = |"/,""); print; exit}' Cargo.lock)

say() { printf '[setup] %s\n' "$*"; }

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

if [ "$(wasm-pack --version 2>/dev/null | awk '{print $2}')" != "$WASM_PACK_VERSION" ]; then
  say "installing wasm-pack $WASM_PACK_VERSION"
  cargo install wasm-pack --version "=$WASM_PACK_VERSION" --locked
fi

if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$BINDGEN_VERSION" ]; then
  say "installing wasm-bindgen-cli $BINDGEN_VERSION (matches Cargo.lock)"
  # its own lock pins a crate the registry lacks: try locked, fall back to unlocked
  cargo install wasm-bindgen-cli --version "=$BINDGEN_VERSION" --locked \
    || cargo install wasm-bindgen-cli --version "=$BINDGEN_VERSION" --force
fi

if [ ! -x /usr/bin/chromium ] || [ ! -x /usr/bin/chromedriver ]; then
  say "installing Debian's chromium and chromium-driver"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends chromium chromium-driver
fi

# npm: playwright-core (e2e), binaryen (wasm-opt; Debian's is broken), uplot, axe-core
if [ ! -f node_modules/.package-lock.json ] || [ package-lock.json -nt node_modules/.package-lock.json ]; then
  say "installing npm packages from package-lock.json"
  npm ci --no-audit --no-fund --loglevel=error
fi

# the page's vendored plotting library comes from node_modules, never from a CDN
mkdir -p www/vendor
cp node_modules/uplot/dist/uPlot.min.css www/vendor/uPlot.min.css
say "ready: wasm-pack $(wasm-pack --version | awk '{print $2}'), wasm-bindgen $BINDGEN_VERSION, $(wasm-opt --version | head -1), $(/usr/bin/chromium --version 2>/dev/null | head -1)"
