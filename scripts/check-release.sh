#!/usr/bin/env bash
# Checks that scripts/release.sh is reproducible: two builds of this tree, exported to two
# different directories, under different time zones and locales, must give the same bytes.
# Dependencies are shared (target/drillcal-release); the crate itself, the wasm-opt pass and
# the bundling run twice. Uncommitted changes are built as they are (stamped -dirty).
#
#   bash scripts/check-release.sh     # about a minute once dependencies are compiled
set -uo pipefail
cd "$(dirname "$0")/.."
WORK=$(mktemp -d "${TMPDIR:-/tmp}/drillcal-check-release.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
start=$(date +%s)
echo "== reproducible release (scripts/release.sh twice)"

build() { # name, TZ, locale
  if ! TZ=$2 LC_ALL=$3 bash scripts/release.sh --allow-dirty --out "$WORK/$1" >"$WORK/$1.log" 2>&1; then
    tail -n 15 "$WORK/$1.log" | sed 's/^/    /'
    echo "FAIL  release: build $1 failed"
    exit 1
  fi
}
build a UTC C
build b Pacific/Chatham C.UTF-8

sha() { cut -d' ' -f1 "$WORK/$1/drillcal.html.sha256"; }
took=$(($(date +%s) - start))
if cmp -s "$WORK/a/drillcal.html" "$WORK/b/drillcal.html"; then
  echo "ok    release: two builds identical ($(wc -c <"$WORK/a/drillcal.html") bytes, sha256 $(sha a) and $(sha b), ${took} s)"
else
  echo "FAIL  release: two builds differ (sha256 $(sha a) and $(sha b)); first differing bytes:"
  cmp -l "$WORK/a/drillcal.html" "$WORK/b/drillcal.html" | head -5 | sed 's/^/    /'
  exit 1
fi
