#!/usr/bin/env bash
# Build everything and run every test: the Rust tests (cargo test) and the Python tests (pytest)
# against a freshly built extension. Installs what it needs into .venv (maturin, numpy, scipy,
# pytest). Exits non-zero when any test fails.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "maturin>=1.9.4,<2" "numpy>=1.24" "scipy>=1.10" "pytest>=7" "meshio>=5"

echo "== cargo test (Rust) =="
cargo test --release --workspace --exclude ancf-py

echo "== maturin develop (Python extension) =="
maturin develop --release --quiet

echo "== pytest (Python) =="
python -m pytest -q tests
