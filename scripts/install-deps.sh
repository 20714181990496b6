#!/usr/bin/env bash
# Installs the Debian packages sonodem needs, only those that are missing (run as root or via sudo).
# --mpi adds what the MPI build needs (`make mpi`).
set -euo pipefail
pkgs=(g++ cmake ninja-build make libtomlplusplus-dev libcli11-dev libfmt-dev nlohmann-json3-dev zlib1g-dev
      libgtest-dev libbenchmark-dev libeigen3-dev python3-numpy python3-matplotlib python3-vtk9
      python3-dev pybind11-dev python3-pybind11 python3-pandas python3-pytest python3-tqdm)
mpi_pkgs=(libopenmpi-dev openmpi-bin)
[ "${1:-}" = "--mpi" ] && pkgs+=("${mpi_pkgs[@]}")
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0
echo "installing: ${missing[*]}"
SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
