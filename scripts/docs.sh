#!/usr/bin/env bash
# Build the documentation site into docs/_build/html, with warnings as errors.
#
#   bash scripts/docs.sh           # the Sphinx site (open docs/_build/html/index.html)
#   bash scripts/docs.sh --rust    # also the Rust crate's API docs, at docs/_build/html/rust/
#
# Sets up .venv and the engine first (scripts/setup.sh), since the API reference is generated
# from the installed package, and installs the docs extra (Sphinx, MyST-NB, furo, MathJax) into
# .venv when it is missing.
# Needs no network once they are installed.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

rust=false
for arg in "$@"; do
    case "$arg" in
        --rust) rust=true ;;
        -h | --help) sed -n '2,10p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "docs: unknown argument $arg (see --help)" >&2; exit 2 ;;
    esac
done

bash scripts/setup.sh

if ! .venv/bin/python -c "import sphinx, myst_nb, furo, importlib.util as u; \
        assert u.find_spec('sphinx-mathjax-offline')" 2>/dev/null; then
    echo "docs: installing the docs extra into .venv"
    .venv/bin/python -m pip install --quiet --disable-pip-version-check \
        "sphinx>=7.2" "myst-parser>=3.0" "myst-nb>=1.1" "ipykernel>=6.25" "furo>=2024.1" \
        "sphinx-mathjax-offline>=0.0.2"
fi

rm -rf docs/_build/html
.venv/bin/sphinx-build -W --keep-going -q -b html docs docs/_build/html

if "$rust"; then
    echo "docs: building the Rust crate's API docs (cargo doc)"
    RUSTDOCFLAGS="-D warnings" cargo doc -p turnover-core --no-deps --quiet
    mkdir -p docs/_build/html/rust
    cp -r target/doc/. docs/_build/html/rust/
fi
echo "docs: built docs/_build/html/index.html"
