#!/usr/bin/env bash
# The whole test suite: formatting and lints (Rust and Python), the Rust tests, the Python tests.
# Exits non-zero when any step fails. Slow tests are skipped; run them with
# `.venv/bin/pytest -m slow`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh

step() { echo; echo "== $*"; "$@"; }
step cargo fmt --all --check
step cargo clippy --workspace --all-targets -- -D warnings
step cargo test --workspace --release
step .venv/bin/ruff check python tests benchmarks
step .venv/bin/ruff format --check python tests benchmarks
step .venv/bin/pytest
