#!/usr/bin/env bash
# Installs every Debian package multimorph needs to build, test and benchmark, and the npm
# packages of the real-client tests (tools/clients: glTF-Validator, three.js).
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
  # real clients of our files (tests/clients) and video encoding
  blender python3-numpy ffmpeg  # Blender's glTF importer needs numpy (not a Depends)
)
# Node and npm for tools/clients: Debian's unless the machine already has them (a nodejs
# package from elsewhere ships its own npm, which Debian's npm would conflict with).
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)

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

# npm packages at the versions of the committed lock file; skipped when node_modules was
# installed from this very lock file (a copy of it is kept there as a stamp).
clients="$(cd "$(dirname "$0")/.." && pwd)/tools/clients"
if cmp -s "$clients/package-lock.json" "$clients/node_modules/.multimorph-lock"; then
  echo "setup: npm packages in tools/clients up to date" >&2
else
  echo "setup: npm ci in tools/clients" >&2
  (cd "$clients" && npm ci --no-audit --no-fund --loglevel=error)
  cp "$clients/package-lock.json" "$clients/node_modules/.multimorph-lock"
fi
