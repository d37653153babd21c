#!/usr/bin/env bash
# Claim 4, the key pair E = 2 vs -20 in 2D, and the two neutral pairs as the control of drift:
# the four runs of each in validation/data/periodic-2d continued from t = 1000 to 3000 (copies in
# validation/data/extension-2d/<pair>/, resumed from their checkpoints, so t <= 1000 is
# bit-identical to the study's runs).
#   bash validation/extend.sh
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
turnover_bin=${TURNOVER:-.venv/bin/turnover}
for pair in "H=2,L=-20" "H=0,L=0" "H=-20,L=-20"; do
  for r in r0000 r0001 r0002 r0003; do
    out=validation/data/extension-2d/$pair/$r
    if [[ ! -e $out ]]; then
      mkdir -p "validation/data/extension-2d/$pair"
      cp -r "validation/data/periodic-2d/runs/$pair/$r" "$out"
    fi
    "$turnover_bin" run "$out/config.toml" --out "$out" --resume --final-time 3000 --quiet &
  done
  wait
done
