#!/usr/bin/env bash
# The whole test suite on a fresh machine: set-up, formatting, lints, every test (the
# cross-reader tests against h5py and the Python mcap reader included, and the Python
# package's own tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --python
cargo fmt --all -- --check
# --workspace throughout: the library, its tests and the Python package's binding crate in
# one feature resolution, so the library is compiled once for all of them
# (python/Cargo.toml)
cargo clippy --workspace --all-targets --locked -- -D warnings
# the API documentation's links resolve (docs/ARCHITECTURE.md; the command line's flag
# docs are its --help text, not links, so the private items are not held to it)
RUSTDOCFLAGS="-D rustdoc::broken_intra_doc_links" cargo doc --workspace --no-deps --locked --quiet
export BLASTLAB_PYTHON="$PWD/.venv-xtest/bin/python"
export BLASTLAB_REQUIRE_PYTHON=1
export BLASTLAB_REQUIRE_CHROMIUM=1
cargo test --workspace --locked --all-targets
cargo test --workspace --locked --doc
# the Python package (python/): built by maturin into the test venv, then its tests
# against the command built above (docs/python.md); the dev profile (optimised
# dependencies) links the library the tests built, where `pip install ./python` (release) would
# compile it all again
MATURIN_PEP517_ARGS="--profile dev" PATH="$PWD/.venv-xtest/bin:$PATH" .venv-xtest/bin/pip install -q --disable-pip-version-check --no-build-isolation ./python
BLASTLAB_BIN="${CARGO_TARGET_DIR:-$PWD/target}/debug/blastlab" .venv-xtest/bin/python -m pytest -q python/tests
