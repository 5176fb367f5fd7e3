#!/usr/bin/env bash
# Installs every Debian package multimorph needs to build, test and benchmark, and the npm
# packages of the real-client tests (tools/clients: glTF-Validator, three.js) and of the
# browser viewer (tools/viewer: three.js, esbuild, playwright-core).
# Idempotent and non-interactive; run as root (or with sudo available).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build g++ clang libclang-rt-14-dev pkg-config
  # libraries
  libeigen3-dev libsuitesparse-dev libembree-dev libtbb-dev libassimp-dev
  libtinygltf-dev nlohmann-json3-dev libstb-dev libcli11-dev libpugixml-dev
  libcgal-dev libgmp-dev libmpfr-dev libpng-dev
  # the labels' font (render/text.h)
  fonts-dejavu-core
  # an optimized BLAS behind CHOLMOD (Debian's default libblas.so.3 is the reference one):
  # the 1M-face conformal map's factorization 9.8 s -> 5.8-6.3 s
  libopenblas0-pthread
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev
  # real test data: CGAL's data meshes and Assimp's test models
  libcgal-demo assimp-testmodels
  # the README's glyphs example: the iris table (sklearn/datasets/data/iris.csv; no test needs it)
  python3-sklearn
  # real clients of our files (tests/clients) and video encoding
  blender python3-numpy ffmpeg  # Blender's glTF importer needs numpy (not a Depends)
  # the Python module (python/) and its tests
  pybind11-dev python3-dev python3-pytest
  # multimorph view: its HTTP server, and the browser of its end-to-end tests (tests/viewer)
  libcpp-httplib-dev chromium
)
# Node and npm for tools/clients and tools/viewer: Debian's unless the machine already has them (a nodejs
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

# npm packages at the versions of each folder's committed lock file (tools/clients: the real
# clients; tools/viewer: the viewer's bundler and browser driver); a folder is skipped when its
# node_modules was installed from this very lock file (a copy of it is kept there as a stamp).
npm_install() {
  local dir="$1"
  if cmp -s "$dir/package-lock.json" "$dir/node_modules/.multimorph-lock"; then
    echo "setup: npm packages in ${dir##*/tools/} up to date" >&2
  else
    echo "setup: npm ci in ${dir##*/tools/}" >&2
    (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error)
    cp "$dir/package-lock.json" "$dir/node_modules/.multimorph-lock"
  fi
}
tools="$(cd "$(dirname "$0")/.." && pwd)/tools"
for dir in "$tools/clients" "$tools/viewer"; do npm_install "$dir"; done
