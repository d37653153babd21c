#!/usr/bin/env bash
# The demo: one competition run in the 2D periodic box (H with E = 20 against L with E = 0).
# Writes demo-output/snapshot.png, fractions.png, fractions.csv and config.toml.
# Extra arguments go to `turnover demo`, e.g. `bash scripts/demo.sh --quick`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
.venv/bin/turnover demo --out demo-output --overwrite "$@"
