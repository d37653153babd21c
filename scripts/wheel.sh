#!/usr/bin/env bash
# Build the wheel that installs on most Linux clusters, check it, and try it in a clean venv.
#
#   bash scripts/wheel.sh              # target/wheels/turnover-<version>-cp310-abi3-manylinux2014_x86_64...whl
#   bash scripts/wheel.sh --no-test    # build and check the platform tag only
#
# The wheel is built by maturin with zig as the linker, against glibc 2.17 (manylinux2014), so it
# installs on RHEL/Rocky 7 and 8, Ubuntu 18.04 and newer; a plain `maturin build` links against
# this machine's glibc (2.34 or newer) and the wheel refuses older systems. `auditwheel show`
# then confirms the tag from the symbols the library really uses. Last, the wheel is installed
# into a new virtual environment (its dependencies from PyPI), which runs `turnover --version`
# and one short run. The build tools (maturin, ziglang, auditwheel) go into target/wheel-tools.
# A release build from scratch: several minutes on 2 cores, which is why CI does not run it.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

test_it=true
for arg in "$@"; do
    case "$arg" in
        --no-test) test_it=false ;;
        -h | --help) sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
        *) echo "wheel: unknown argument $arg (see --help)" >&2; exit 2 ;;
    esac
done

python_bin="$(command -v python3.11 || command -v python3)"
tools=target/wheel-tools
if [[ ! -x "$tools/bin/auditwheel" || ! -x "$tools/bin/maturin" ]]; then
    echo "wheel: installing maturin, ziglang and auditwheel into $tools"
    "$python_bin" -m venv "$tools"
    "$tools/bin/python" -m pip install --quiet --disable-pip-version-check \
        "maturin>=1.5,<2" "ziglang>=0.11" "auditwheel>=6"
fi

out=target/wheels
rm -f "$out"/turnover-*manylinux*.whl
echo "wheel: maturin build --release --zig --compatibility manylinux2014 (minutes)"
PATH="$PWD/$tools/bin:$PATH" "$tools/bin/maturin" build --release --zig \
    --compatibility manylinux2014 --out "$out"
wheel="$(ls "$out"/turnover-*manylinux*.whl)"
echo "wheel: built $wheel"

"$tools/bin/auditwheel" show "$wheel" | tee "$out/auditwheel.txt"
if ! grep -q 'manylinux_2_17_x86_64' "$out/auditwheel.txt"; then
    echo "wheel: auditwheel does not find the wheel consistent with manylinux_2_17 (above)" >&2
    exit 1
fi

"$test_it" || exit 0
venv="$(mktemp -d)"
trap 'rm -rf "$venv"' EXIT
echo "wheel: installing it into a clean virtual environment"
"$python_bin" -m venv "$venv/env"
"$venv/env/bin/python" -m pip install --quiet --disable-pip-version-check "$wheel"
"$venv/env/bin/turnover" --version
cat >"$venv/run.toml" <<'TOML'
[geometry]
kind = "periodic-2d"
size = [10.0, 10.0]

[[clones]]
name = "H"
degradation_factor = 20.0

[[clones]]
name = "L"
degradation_factor = 0.0

[run]
equilibration_time = 10.0
final_time = 10.0
TOML
# Outside the checkout, so that the installed package, not python/turnover, is imported.
(cd "$venv" && env/bin/turnover run run.toml --out run --seed 1 && env/bin/turnover info run)
echo "wheel: $wheel installs and runs"
