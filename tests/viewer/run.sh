#!/usr/bin/env bash
# One viewer test (CTest: ViewerSecurity, ViewerApi, ViewerLoad, ViewerBrowser, ViewerPaths): makes a compatible
# set of three built-in shapes with the built multimorph in WORK_DIR, then runs the check against
# `multimorph view` on it. The browser and paths checks get a set of four (the tetrahedron picker
# needs four objects; the paths check an in-between beside two targets) and the shapes' directory
# (plain meshes, for the original-over-remesh overlay).
# The browser check drives Debian's Chromium with tools/viewer's playwright-core (both installed
# by scripts/setup.sh); a missing one fails.
# Usage: run.sh security|api|load|browser|paths MULTIMORPH WORK_DIR
set -euo pipefail
check=$1 mm=$(realpath "$2") work=$3
here=$(cd "$(dirname "$0")" && pwd)
command -v node >/dev/null || { echo "run.sh: node is not installed: run scripts/setup.sh" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work"
cd "$work"
if [ "$check" = browser ] || [ "$check" = paths ]; then
  "$mm" shapes cube sphere cone cylinder -r 8 -o shapes >shapes.log
  "$mm" compat shapes/cube.obj shapes/sphere.obj shapes/cone.obj shapes/cylinder.obj -g octa:16 --no-measure -o set4 >compat.log
  node "$here/$check.mjs" "$mm" "$work/set4/set.glb" "$work"
else
  "$mm" shapes cube sphere cone -r 8 -o shapes >shapes.log
  "$mm" compat shapes/cube.obj shapes/sphere.obj shapes/cone.obj -g octa:16 --no-measure -o set >compat.log
  node "$here/$check.mjs" "$mm" "$work/set/set.glb" "$work"
fi
