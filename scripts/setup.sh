#!/usr/bin/env bash
# Installs every Debian package sheetflow needs to build, test and plot (run as root on Debian 12).
#   scripts/setup.sh          what building, running and plotting need
#   scripts/setup.sh --test   also what only the test suite needs (scripts/test.sh): a one-node Slurm for the
#                             check of the README's cluster recipe (scripts/slurm_check.sh, test SweepSlurm.*)
set -euo pipefail

packages=(
  build-essential cmake g++ pkg-config
  libtomlplusplus-dev libcli11-dev
  libgtest-dev googletest libbenchmark-dev
  libhdf5-dev zlib1g-dev
  libopenmpi-dev openmpi-bin   # sheetflow sweep under mpirun or srun (MPI ranks)
  python3 python3-matplotlib python3-numpy python3-h5py
  paraview python3-paraview xvfb xauth   # the test that opens snapshots in ParaView (pvbatch under xvfb-run)
  clang libclang-rt-14-dev libomp-dev llvm   # scripts/fuzz.sh: libFuzzer, OpenMP for clang, llvm-symbolizer
)
if [ "${1:-}" = --test ]; then
  packages+=(slurm-wlm munge)
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi
