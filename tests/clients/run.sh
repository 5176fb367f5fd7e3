#!/usr/bin/env bash
# One real-client test (CTest: GltfValidator, ThreeJsLoader, BlenderImport): makes our files with
# the built multimorph in WORK_DIR (make_files.sh), then has the client check them. A missing
# client fails: scripts/setup.sh installs them all.
# Usage: run.sh validator|threejs|blender MULTIMORPH WORK_DIR
set -euo pipefail
client=$1 mm=$2 work=$3
here=$(cd "$(dirname "$0")" && pwd)
need() { command -v "$1" >/dev/null || { echo "run.sh: '$1' is not installed: run scripts/setup.sh" >&2; exit 1; }; }

need node  # make_files.sh writes one set with node
[[ $client != blender ]] || need blender
"$here/make_files.sh" "$mm" "$work"
case $client in
  validator) node "$here/gltf_validator.mjs" "$work"/static.glb "$work"/static.gltf "$work"/blend.glb "$work"/set.glb "$work"/anim_*.glb ;;
  threejs) node "$here/threejs_loader.mjs" "$work" ;;
  blender) blender --background --factory-startup --python-exit-code 1 --python "$here/blender_import.py" -- "$work" ;;
  *) echo "run.sh: unknown client '$client'" >&2; exit 2 ;;
esac
