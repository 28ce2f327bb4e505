#!/usr/bin/env bash
# Installs the Debian 12 packages gcm needs to build, test and plot. Idempotent; run as root.
set -euo pipefail
packages=(
  build-essential cmake git pkg-config
  libeigen3-dev libgsl-dev libnlopt-cxx-dev libfmt-dev nlohmann-json3-dev libhdf5-dev
  libnanoflann-dev
  libsuitesparse-dev libopenblas0-serial  # CHOLMOD; one-threaded OpenBLAS keeps its bits per thread count
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  libssl-dev
  gnuplot-nox
  python3 python3-numpy python3-h5py python3-pandas python3-pytest python3-matplotlib  # python/ and its tests
)
missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" ||
    missing+=("$package")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "install-deps: missing ${missing[*]}; run this script as root" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "install-deps: all ${#packages[@]} packages present"
