#!/usr/bin/env bash
# Everything blastlab needs on a fresh Debian machine (root, package registries only):
#   - Debian's HDF5 C library and headers, which the hdf5-metno crate links against
#     (chosen over the crate's static build: a 30 s package install instead of compiling
#     HDF5 from source with a newer cmake on every clean CI run, and the same library that
#     h5py users have);
#   - with --python (the test suite's set-up): the venv for the cross-reader tests (h5py,
#     mcap) and the Python package's tests (maturin builds it, pytest, pandas) at
#     .venv-xtest, and Debian's chromium, which renders the HTML reports in the
#     report tests (headless screenshots).
# Idempotent: whatever is already there is left alone.
set -euo pipefail
cd "$(dirname "$0")/.."

want_python=0
[ "${1:-}" = "--python" ] && want_python=1

pkgs=(libhdf5-dev pkg-config)
[ "$want_python" = 1 ] && pkgs+=(chromium)
need=()
for pkg in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || need+=("$pkg")
done
if [ ${#need[@]} -gt 0 ]; then
  echo "setup: installing ${need[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${need[@]}" >/dev/null
fi

if ! command -v cargo >/dev/null 2>&1; then
  echo "setup: cargo not found; install the Rust toolchain (rustup) first" >&2
  exit 1
fi

if [ "$want_python" = 1 ]; then
  if [ ! -x .venv-xtest/bin/python ] || ! .venv-xtest/bin/python -c "import h5py, mcap, zstandard, lz4, pandas, pytest, maturin, nptdms, scipy, openpyxl, odf, dask, distributed" 2>/dev/null; then
    echo "setup: creating .venv-xtest for the cross-reader and Python package tests"
    python3 -m venv .venv-xtest
    .venv-xtest/bin/pip install -q --disable-pip-version-check -r tests/python/requirements.txt
  fi
fi
