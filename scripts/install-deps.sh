#!/usr/bin/env bash
# Installs the Debian 12 packages musculus needs to build, test and plot.
# Idempotent: prints nothing and changes nothing when every package is present.
set -euo pipefail

packages=(
  build-essential cmake make pkg-config git clang-format ninja-build
  libdeal.ii-dev          # finite elements; brings PETSc, Trilinos, p4est, MPI, SUNDIALS, UMFPACK, ADOL-C
  libsundials-dev         # CVODE
  libxsimd-dev            # SIMD batches for the cell model
  libeigen3-dev
  libxml2-dev             # CellML reader
  libcli11-dev            # command line
  nlohmann-json3-dev      # summary.json
  libgtest-dev libgmock-dev libbenchmark-dev
  openmpi-bin libopenmpi-dev
  libopenblas0-serial     # optimized BLAS/LAPACK for MUMPS (src/mechanics/README.md); serial: no threads
  python3 python3-matplotlib python3-numpy
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "install-deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"
