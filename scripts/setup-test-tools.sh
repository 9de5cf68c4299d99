#!/usr/bin/env bash
# Installs the external tools the tests use to check our outputs without our own code: the HDF5
# C library's h5dump (Debian hdf5-tools), ffprobe (Debian ffmpeg: an independent decoder for the
# movies), a headless browser and its WebDriver (Debian chromium, chromium-driver: the viewer's
# tests) and the Python readers of requirements-test.txt (h5py; MDAnalysis and pyh5md for H5MD
# run files; gsd and ASE for the GSD and XYZ exports), and a C++ compiler (Debian g++: libFuzzer,
# which the fuzz harness builds from source, `fuzz/run.sh`).
# Idempotent: does nothing for tools already present.
set -euo pipefail
cd "$(dirname "$0")/.."
missing=()
command -v h5dump >/dev/null 2>&1 || missing+=(hdf5-tools)
command -v ffprobe >/dev/null 2>&1 || missing+=(ffmpeg)
command -v chromium >/dev/null 2>&1 || missing+=(chromium)
command -v chromedriver >/dev/null 2>&1 || missing+=(chromium-driver)
command -v c++ >/dev/null 2>&1 || missing+=(g++)
if [ ${#missing[@]} -gt 0 ]; then
  sudo_=""
  [ "$(id -u)" -ne 0 ] && sudo_="sudo"
  echo "test tools: installing ${missing[*]} (apt)"
  $sudo_ apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_ apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# One import per package of requirements-test.txt; any missing one installs the pinned set.
for module in h5py MDAnalysis pyh5md gsd.hoomd ase.io; do
  if ! python3 -c "import $module" >/dev/null 2>&1; then
    python3 -m pip install -q --only-binary=:all: -r requirements-test.txt
    break
  fi
done
echo "test tools: $(h5dump --version | head -1); $(ffprobe -version | head -1 | cut -d' ' -f1-3); $(chromium --version); $(chromedriver --version | cut -d' ' -f1-2); $(python3 -c 'import h5py, MDAnalysis, pyh5md, gsd.version as g, ase; print(f"h5py {h5py.__version__}, MDAnalysis {MDAnalysis.__version__}, pyh5md, gsd {g.version}, ase {ase.__version__}")')"
