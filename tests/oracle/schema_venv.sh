#!/usr/bin/env bash
# Makes (once) a venv under target/ with a pinned jsonschema and referencing (PyPI), the
# independent validator tests/oracle/iscwsa_schema.py checks drillcal's ISCWSA model JSON
# with. Idempotent: an existing venv with the pinned versions is reused. Test-only: never a
# dependency of drillcal. Prints the venv's python.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
venv="$root/target/venv-jsonschema"
want='jsonschema=4.26.0 referencing=0.37.0'
have() {
  "$venv/bin/python" -c 'import importlib.metadata as m, sys
sys.exit(" ".join(f"{p}={m.version(p)}" for p in ("jsonschema", "referencing")) != sys.argv[1])' "$want" 2>/dev/null
}
if [ ! -x "$venv/bin/python" ] || ! have; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check "jsonschema==4.26.0" "referencing==0.37.0"
  have || { echo "the venv at $venv does not have $want" >&2; exit 1; }
fi
echo "$venv/bin/python"
