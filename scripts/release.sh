#!/usr/bin/env bash
# Builds dist/drillcal.html and dist/drillcal.html.sha256 from the committed tree, the
# same bytes from the same commit (with the same toolchain: scripts/setup.sh pins it):
# the tree is exported to a fresh directory and built there with npm ci, cargo --locked,
# build paths remapped and nothing that depends on the time. The footer and buildInfo()
# say "drillcal <version> (<commit>)".
#
#   bash scripts/release.sh                 # refuses uncommitted changes
#   bash scripts/release.sh --allow-dirty   # builds the working tree, stamped <commit>-dirty
#   bash scripts/release.sh --out DIR       # writes DIR/drillcal.html{,.sha256} (default dist/)
#
# Dependencies are compiled once into target/drillcal-release (DRILLCAL_RELEASE_TARGET_DIR),
# kept apart from the development build whose flags differ.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
OUT=$ROOT/dist
ALLOW_DIRTY=0
while [ $# -gt 0 ]; do
  case $1 in
    --allow-dirty) ALLOW_DIRTY=1 ;;
    --out) OUT=${2:?--out needs a directory}; shift ;;
    --out=*) OUT=${1#--out=} ;;
    *) echo "release: unknown argument $1 (see the head of scripts/release.sh)" >&2; exit 2 ;;
  esac
  shift
done
say() { printf '[release] %s\n' "$*"; }

COMMIT=$(git rev-parse --short=12 HEAD)
STAMP=$COMMIT
if [ -n "$(git status --porcelain)" ]; then
  if [ "$ALLOW_DIRTY" = 0 ]; then
    git status --short | head -20 >&2
    echo "release: the tree has uncommitted changes (above); commit them, or pass --allow-dirty for a build stamped $COMMIT-dirty" >&2
    exit 2
  fi
  STAMP=$COMMIT-dirty
fi

SRC=$(mktemp -d "${TMPDIR:-/tmp}/drillcal-release.XXXXXX")
trap 'rm -rf "$SRC"' EXIT
if [ "$STAMP" = "$COMMIT" ]; then
  git archive HEAD | tar -x -C "$SRC"
else # tracked and untracked files as they are now, ignored ones left out
  git ls-files -z --cached --others --exclude-standard \
    | while IFS= read -r -d '' f; do [ -f "$f" ] && printf '%s\0' "$f"; done \
    | tar --null -T - -cf - | tar -xf - -C "$SRC"
fi
say "building $STAMP in $SRC"

TARGET=${DRILLCAL_RELEASE_TARGET_DIR:-$ROOT/target/drillcal-release}
mkdir -p "$TARGET" "$OUT"
TARGET=$(cd "$TARGET" && pwd)
OUT=$(cd "$OUT" && pwd)
CARGO_HOME_DIR=${CARGO_HOME:-$HOME/.cargo}
export CARGO_TARGET_DIR=$TARGET DRILLCAL_COMMIT=$STAMP
# The crate's own sources are passed to rustc relative to $SRC; dependencies and
# generated code would name these directories, so they get fixed names.
# RUSTFLAGS replaces .cargo/config.toml's target flags, so wasm SIMD is named here too.
export RUSTFLAGS="--remap-path-prefix=$CARGO_HOME_DIR=/cargo --remap-path-prefix=$TARGET=/target -C target-feature=+simd128"
unset CARGO_ENCODED_RUSTFLAGS CARGO_BUILD_RUSTFLAGS
export PATH="$HOME/.cargo/bin:$PATH"

cd "$SRC"
say "npm ci (from package-lock.json)"
npm ci --prefer-offline --ignore-scripts --no-audit --no-fund --loglevel=error
say "wasm ($(rustc --version), wasm-bindgen $(wasm-bindgen --version | awk '{print $2}'), $(node_modules/.bin/wasm-opt --version | head -1))"
# cargo would take the crate's artifacts of another export (same relative paths) as fresh
cargo clean --quiet --release --target wasm32-unknown-unknown -p drillcal
bash scripts/build-web.sh --locked
node scripts/single-file.mjs

# no directory of this machine may end up in the file (a different one would change its bytes)
for f in www/pkg/drillcal_bg.wasm dist/drillcal.html; do
  for dir in "$SRC" "$ROOT" "$TARGET" "$CARGO_HOME_DIR" "$HOME"; do
    if grep -qaF "$dir" "$f"; then
      echo "release: $f contains the build path $dir (add a --remap-path-prefix)" >&2
      exit 1
    fi
  done
done
grep -qF "$STAMP" www/pkg/drillcal_bg.wasm || { echo "release: the wasm does not carry the commit $STAMP" >&2; exit 1; }

cp dist/drillcal.html "$OUT/drillcal.html"
(cd "$OUT" && sha256sum drillcal.html >drillcal.html.sha256)
say "$OUT/drillcal.html: $(wc -c <"$OUT/drillcal.html") bytes, drillcal $(awk -F'"' '/^version = /{print $2; exit}' Cargo.toml) ($STAMP)"
say "sha256 $(cut -d' ' -f1 "$OUT/drillcal.html.sha256")"
