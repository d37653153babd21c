#!/usr/bin/env bash
# Set up everything the demo and the tests need, on a machine with only Rust, Python 3 and pip:
# a virtual environment in .venv with the Python dependencies, and the engine built with
# `maturin develop --release` into it. Safe to run again: it only redoes what is missing or
# out of date (maturin rebuilds the Rust crates only when they changed).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

if [[ ! -x .venv/bin/python ]]; then
    python_bin="$(command -v python3.11 || command -v python3)"
    echo "setup: creating .venv with $("$python_bin" --version)"
    "$python_bin" -m venv .venv
fi

# The build tool; the package's own dependencies and its test extra (pyproject.toml, the one
# list of them) are installed by `maturin develop --extras test,docs` below.
if ! .venv/bin/python -c "import maturin" 2>/dev/null; then
    echo "setup: installing maturin into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check "maturin>=1.5,<2"
fi

echo "setup: building the engine (maturin develop --release; the first build takes minutes)"
# maturin installs into the active virtual environment: point it at .venv. Its output goes to a
# log that is shown only when the build fails.
log="$(mktemp)"
trap 'rm -f "$log"' EXIT
if ! VIRTUAL_ENV="$PWD/.venv" PATH="$PWD/.venv/bin:$PATH" \
    .venv/bin/maturin develop --release --extras test,docs >"$log" 2>&1; then
    cat "$log" >&2
    echo "setup: the engine build failed (output above)" >&2
    exit 1
fi
.venv/bin/python -c "import turnover; print('setup: turnover', turnover.__version__, 'ready')"
