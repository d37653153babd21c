#!/usr/bin/env bash
# Runs the validation studies one after the other (resumable: rerun to continue).
#   bash validation/run.sh [WORKERS]
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
turnover_bin=${TURNOVER:-.venv/bin/turnover}
workers=${1:-2}
for study in periodic-2d periodic-1d disk periodic-2d-pairs; do
  out=validation/data/$study
  resume=()
  [[ -e $out/index.json ]] && resume=(--resume)
  "$turnover_bin" sweep "validation/studies/$study.toml" --out "$out" --workers "$workers" "${resume[@]}"
done
