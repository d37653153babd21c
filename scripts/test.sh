#!/usr/bin/env bash
# The whole test suite: formatting and lints (Rust and Python), the Rust tests, the Python tests,
# and the documentation site built with warnings as errors.
# Exits non-zero when any step fails. Slow tests are skipped; run them with
# `.venv/bin/pytest -m slow`.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
bash scripts/setup.sh

step() { echo; echo "== $*"; "$@"; }
step cargo fmt --all --check
step cargo clippy --workspace --all-targets -- -D warnings
step cargo test --workspace --release
step env RUSTDOCFLAGS="-D warnings" cargo doc -p turnover-core --no-deps --quiet
step .venv/bin/ruff check python tests benchmarks validation docs/conf.py docs/_ext
step .venv/bin/ruff format --check python tests benchmarks validation docs/conf.py docs/_ext
step .venv/bin/pytest
step .venv/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html
