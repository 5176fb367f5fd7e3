#!/usr/bin/env bash
# Installs every Debian package multimorph needs to build, test and benchmark.
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build g++ clang libclang-rt-14-dev pkg-config
  # libraries
  libeigen3-dev libsuitesparse-dev libembree-dev libtbb-dev libassimp-dev
  libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev libpugixml-dev
  libcgal-dev libgmp-dev libmpfr-dev libpng-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # real test data: CGAL's data meshes and Assimp's test models
  libcgal-demo assimp-testmodels
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if ((${#missing[@]})); then
  sudo_cmd=()
  [[ $(id -u) -eq 0 ]] || sudo_cmd=(sudo)
  echo "setup: installing ${#missing[@]} package(s): ${missing[*]}" >&2
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  "${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup: all ${#packages[@]} packages present" >&2
