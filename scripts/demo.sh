#!/usr/bin/env bash
# The demo: the whole chain at quick scale. Runs the paper's three studies (1D ring, 2D periodic
# box, disk; homeostasis for every E and four informative pairs) in small domains, analyses
# them and writes every figure into demo-output/figures (about 10 minutes on 2 cores after the
# first build). Extra arguments go to `turnover demo`, e.g. `--workers 1`. A rerun continues.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh
.venv/bin/turnover demo --out demo-output "$@"
