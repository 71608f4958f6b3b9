#!/usr/bin/env bash
# Makes (once) a venv under target/ with a pinned welleng, the independent ISCWSA/OWSG
# engine the oracle scripts compare drillcal with. Test-only: never a dependency of drillcal.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="$root/target/venv-welleng"
pin="welleng==0.30.0"
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import importlib.metadata as m, sys; sys.exit(m.version("welleng") != "0.30.0")' 2>/dev/null; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "$pin"
fi
echo "$venv/bin/python"
