#!/usr/bin/env bash
# Claim 7 of docs/validation.md: the sensitivity studies (resumable: rerun to continue).
#   bash validation/run_sensitivity.sh [WORKERS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
turnover_bin=${TURNOVER:-.venv/bin/turnover}
workers=${1:-2}
for study in sensitivity-growth sensitivity-w1 sensitivity-rate sensitivity-steepness; do
  out=validation/data/$study
  resume=()
  [[ -e $out/index.json ]] && resume=(--resume)
  "$turnover_bin" sweep "validation/studies/$study.toml" --out "$out" --workers "$workers" "${resume[@]}"
done
