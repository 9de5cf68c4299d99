#!/usr/bin/env bash
# Installs the external readers the tests use to check our HDF5 files: the HDF5 C library's
# h5dump (Debian package hdf5-tools) and Python's h5py (requirements-test.txt).
# Idempotent: does nothing for tools already present.
set -euo pipefail
cd "$(dirname "$0")/.."
if ! command -v h5dump >/dev/null 2>&1; then
  sudo_=""
  [ "$(id -u)" -ne 0 ] && sudo_="sudo"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq hdf5-tools >/dev/null
fi
if ! python3 -c "import h5py" >/dev/null 2>&1; then
  python3 -m pip install -q -r requirements-test.txt
fi
echo "test tools: $(h5dump --version | head -1); h5py $(python3 -c 'import h5py; print(h5py.__version__)')"
