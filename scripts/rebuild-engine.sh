#!/usr/bin/env bash
# Rebuild the extension module and swap it in atomically (a rename), so that a running sweep
# or test keeps the module it loaded and a new import never sees a half-written file.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
cargo build --release -p turnover-py --features pyo3/extension-module --quiet
cp target/release/lib_core.so python/turnover/_core.abi3.so.new
mv -f python/turnover/_core.abi3.so.new python/turnover/_core.abi3.so
