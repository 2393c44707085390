#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs tilth's build and test dependencies from Debian's archive.
# Runs as root directly, or through sudo for a normal user. Does nothing when all are present.
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libboost-dev libfmt-dev libyaml-cpp-dev doctest-dev
  libnlopt-cxx-dev   # optimisation to a target (calibration example)
  gnuplot-nox        # figures of the calibration example
  libsqlite3-dev     # transactional campaign store
  libstb-dev         # PNG/JPEG reading and writing for the pile measurement (photos, silhouettes)
  libopenmpi-dev openmpi-bin   # the calibration campaign's MPI back end
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
as_root=()
[ "$(id -u)" -eq 0 ] || as_root=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${as_root[@]}" apt-get update -qq
"${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
