#!/usr/bin/env bash
# Installs, from Debian 12's own packages, everything aic needs to build, test and plot.
# Run as root (or with sudo). Packages already present are left as they are. clang builds the
# fuzz targets; libclang-rt-dev holds its libFuzzer and sanitizer runtimes, which clang only
# recommends (through libclang-common-14-dev), so --no-install-recommends would leave them out.
# liburdfdom-dev reads URDF arms (lib/chain), with TinyXML (libtinyxml-dev, the parser urdfdom is
# built on) for the lines of elements and console_bridge for urdfdom's messages; liborocos-kdl-dev
# is the tests' independent kinematics and dynamics (tests/chain). libmujoco-dev is the MuJoCo
# plant (lib/mujoco); its CMake package names libqhull-dev's headers and finds OpenGL
# (libopengl-dev, libglx-dev, libgl-dev), none of which it depends on. pybind11 and the Python
# headers build the Python module; tqdm draws its progress bars.
set -euo pipefail

packages=(
  g++ cmake make git pkg-config clang-format
  libeigen3-dev libyaml-cpp-dev libhdf5-dev hdf5-tools libboost-program-options-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  liburdfdom-dev libtinyxml-dev libconsole-bridge-dev liborocos-kdl-dev
  python3 python3-h5py python3-numpy python3-matplotlib python3-yaml
  python3-xarray python3-h5netcdf dpkg-dev file
  clang libclang-rt-dev
  libmujoco-dev libqhull-dev libopengl-dev libglx-dev libgl-dev
  pybind11-dev python3-dev python3-pybind11 python3-tqdm
)
if [[ "${AIC_WITH_SLURM:-1}" == 1 ]]; then
  packages+=(slurm-wlm munge)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all packages present"
  exit 0
fi

SUDO=""
if [[ $(id -u) != 0 ]]; then SUDO=sudo; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
