#!/usr/bin/env bash
# Installs pistongap's build and run dependencies (Debian packages) if any is missing.
# Idempotent: when everything is present it does nothing; otherwise it runs
# `apt-get update` once and installs only what is missing.
set -euo pipefail

packages=(
  cmake ninja-build g++ git
  libeigen3-dev libsundials-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy python3-scipy python3-pandas
  pybind11-dev python3-pybind11 python3-pytest
  libopenmpi-dev openmpi-bin
  clang-format clang-tidy clang libclang-rt-dev
  libdeal.ii-dev libfftw3-dev libgmsh-dev libsuitesparse-dev pkg-config
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "setup: installing missing Debian packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
