#!/usr/bin/env bash
# welleng's covariances for the OWSG models on the oracle well (tests/oracle/welleng_owsg.py),
# in a pinned venv under target/ (tests/oracle/welleng_venv.sh); then the Rust comparison.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
py="$(bash "$root/tests/oracle/welleng_venv.sh")"
"$py" "$root/tests/oracle/welleng_owsg.py"
cd "$root" && cargo test --quiet --test owsg welleng
