#!/usr/bin/env bash
# Installs the Debian 12 packages hexmatch needs, skipping those already installed.
# Run as root (or with sudo available). Safe to run again: it does nothing when all are present.
set -euo pipefail

packages=(
  # toolchain
  g++ make cmake ccache clang-format
  # libhexdual core and CLI
  libopenmesh-dev libeigen3-dev libcgal-dev libcli11-dev nlohmann-json3-dev
  # file formats: the Gmsh SDK, and ParaView's bundled VTK (with the exodusII library)
  libgmsh-dev gmsh paraview-dev libnetcdf-dev liblz4-dev zlib1g-dev liblzma-dev
  # what find_package(ParaView) needs on Debian 12 (see DESIGN.md "Dependencies")
  python3-paraview libqt5svg5-dev qttools5-dev libqt5x11extras5-dev libqt5opengl5-dev
  libhdf5-openmpi-dev qtxmlpatterns5-dev-tools
  # what ParaView's VTK targets name when the plugin is configured (measured on a fresh Debian 12)
  libutfcpp-dev libdouble-conversion-dev libglew-dev libtiff-dev libxml2-dev
  # the GUI test presses the plugin's toolbar action through ParaView's own Qt
  python3-pyqt5
  # tests and benchmarks; Xvfb for GUI tests; clang's libFuzzer (and symbolizer) for fuzzing
  libgtest-dev libgmock-dev libbenchmark-dev xvfb xauth clang libclang-rt-14-dev llvm-14
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages are installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "install-deps: missing packages: ${missing[*]}" >&2
    echo "install-deps: run as root: apt-get install ${missing[*]}" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"
