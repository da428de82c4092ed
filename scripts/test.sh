#!/usr/bin/env bash
# The whole test suite on a fresh machine: set-up, formatting, lints, every test (the
# cross-reader tests against h5py and the Python mcap reader included).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh --python
cargo fmt --all -- --check
cargo clippy --all-targets --locked -- -D warnings
export BLASTLAB_PYTHON="$PWD/.venv-xtest/bin/python"
export BLASTLAB_REQUIRE_PYTHON=1
export BLASTLAB_REQUIRE_CHROMIUM=1
cargo test --locked --all-targets
cargo test --locked --doc
