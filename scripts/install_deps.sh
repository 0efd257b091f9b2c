#!/usr/bin/env bash
# install_deps.sh — installs detfrac's build and run dependencies from Debian's packages.
# Idempotent: checks each package with dpkg and calls apt-get only for what is missing,
# so a second run on a ready machine does nothing and needs no network.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libnanoflann-dev libtomlplusplus-dev libcli11-dev
  libspdlog-dev libfmt-dev nlohmann-json3-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libomp-dev
  python3-matplotlib python3-numpy
  python3-h5py   # scripts/validation/cohesive_ties.py reads checkpoint.h5
  xvfb   # a private X server for ParaView's pvbatch (tube_3d.png); the pictures fall back to matplotlib without it
)
# libomp-dev is only needed for clang; g++ ships libgomp. Keep the list to what g++ needs.
packages=("${packages[@]/libomp-dev}")

missing=()
for p in "${packages[@]}"; do
  [ -z "$p" ] && continue
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
