#!/usr/bin/env bash
# Build everything and run every test: first the lint gates (cargo fmt, cargo clippy with
# warnings as errors, ruff check and ruff format, scripts/check_structure.py), then the Rust
# tests (cargo test) and the Python tests (stubtest, pytest) against a freshly built extension.
# Installs what it needs into .venv (maturin, numpy, scipy, pytest, hypothesis, meshio, ruff,
# mypy for stubtest, tqdm for progress bars, matplotlib, dask[distributed] and pandas for the
# figures, the report and the Dask studies, jsonschema for the scene schema's tests, and
# pyproject.toml's `docs` extra for the documentation site), and finally builds the site in docs/
# with warnings as errors, its gallery executed in the fast mode (ANCF_DOCS_FAST=1).
# Exits non-zero when any gate or test fails.
set -euo pipefail
cd "$(dirname "$0")/.."

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
# shellcheck disable=SC1091
. .venv/bin/activate
python -m pip install --quiet --upgrade pip
python -m pip install --quiet "maturin>=1.9.4,<2" "numpy>=1.24" "scipy>=1.10" "pytest>=7" "hypothesis>=6" "meshio>=5" ruff mypy tqdm matplotlib "dask[distributed]" pandas "jsonschema>=4"
# the `docs` extra of pyproject.toml (Sphinx, furo, MyST, sphinx-gallery), read from the file so
# the two cannot drift apart
mapfile -t docs_deps < <(python - <<'PY'
import re
text = open("pyproject.toml").read()
print("\n".join(re.findall(r'"([^"]+)"', re.search(r"^docs = \[(.*?)\]", text, re.M).group(1))))
PY
)
python -m pip install --quiet "${docs_deps[@]}"

# The gates come first: they are fast and a formatting slip should not wait for the test suite.
# clippy runs on the release profile so the tests below reuse its build of the dependencies.
echo "== cargo fmt --check =="
cargo fmt --all --check

echo "== cargo clippy (warnings are errors) =="
cargo clippy --release --workspace --all-targets -- -D warnings

# The Rust API documentation of ancf-core: its lib.rs denies missing_docs (every public item is
# documented), and rustdoc's own lints (broken or private intra-doc links, bare URLs, invalid
# HTML) are errors here. (The first run checks the dependencies once more, with the library's
# features rather than clippy's --all-targets ones; later runs reuse that.)
echo "== cargo doc -p ancf-core (warnings are errors) =="
RUSTDOCFLAGS="-D warnings" cargo doc --release -p ancf-core --no-deps

echo "== ruff check / ruff format --check (config: pyproject.toml [tool.ruff]) =="
ruff check .
ruff format --check .

# No module import circle, no file over 800 lines, no Rust function over 150 lines, every
# `docs/design.md §n` citation names a section there, no path outside the repository.
echo "== structure (scripts/check_structure.py) =="
python scripts/check_structure.py

echo "== cargo test (Rust) =="
cargo test --release --workspace --exclude ancf-py

# The structured tangent's AVX-512 and AVX2 bodies are vector code (packed FMAs on zmm / ymm in
# the disassembly of examples/assembly_time, which the tests above built; a few seconds). Skips
# with a message on other architectures or without objdump.
echo "== SIMD kernels (scripts/check_simd.sh) =="
bash scripts/check_simd.sh

# The fluid, tank and extreme suites again with the Krylov solvers forced (CG / BiCGStab instead
# of the direct ones the small test meshes get); the whole dynamics suite passes this way too
# (ANCF_LINEAR_SOLVER=iterative cargo test --release -p ancf-core), but its slender beams take
# minutes with Krylov.
echo "== cargo test, Krylov solvers forced =="
ANCF_LINEAR_SOLVER=iterative cargo test --release -p ancf-core --test fluid --test container \
    --test tank --test extreme --test iterative

echo "== maturin develop (Python extension) =="
maturin develop --release --quiet

echo "== stubtest (python/ancf/_ancf.pyi against the compiled module) =="
python -m mypy.stubtest ancf._ancf --allowlist tests/stubtest_allowlist.txt

echo "== pytest (Python) =="
python -m pytest -q tests

# The site: the API pages import the extension built above, the gallery runs every example
# (fast mode: shorter runs, coarser meshes). -W: a warning fails the build.
echo "== sphinx-build (docs/, warnings are errors, gallery in fast mode) =="
ANCF_DOCS_FAST=1 python -m sphinx -W --keep-going -b html docs docs/_build/html
