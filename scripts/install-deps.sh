#!/usr/bin/env bash
# Installs the Debian packages dbm needs that are missing (Debian 12, as root).
# What each is for: see README.md, "Dependencies".
set -euo pipefail
packages=(
  g++ make cmake pkgconf            # toolchain
  libeigen3-dev                     # core headers (the only dependency of dbm::dbm)
  libgsl-dev                        # opt-in adaptive reference rule (dbm::gsl, GPL)
  voro++-dev                        # specimen builder (Voronoi cells)
  doctest-dev                       # tests
  libbenchmark-dev                  # benchmarks
  libcli11-dev nlohmann-json3-dev   # example programs: options, summary.json
  python3 python3-matplotlib python3-numpy  # PNG plots from the CSV files
  clang-14 libclang-rt-14-dev       # fuzzing: libFuzzer and the sanitizer runtimes (test.sh --fuzz)
  lammps liblammps-dev libopenmpi-dev openmpi-bin  # lammps_tension: dbm on LAMMPS's MPI engine (docs/lammps.md)
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "dbm: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
