#!/usr/bin/env bash
# The README's pictures of the rotation tests half way (docs/rotation_turn.png, rotation_bend.png,
# rotation_knight.png): each a row of five renders at one scale, left to right the straight-line
# blend, in-betweens at 1/3 and 2/3 on their straight path, the same in-betweens on the smooth
# path, the rigid blend, and the answer (the shape turned or bent half way).
# Usage: docs/rotation_pictures.sh [BUILD_DIR]   (from the repository root; default build/release)
set -euo pipefail
build=${1:-build/release}
mm=$build/bin/multimorph
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
PYTHONPATH=$build/python /usr/bin/python3 docs/rotation_sets.py "$work" >/dev/null
inbetweens=(--inbetween third=full@0.3333333333333333 --inbetween two_thirds=full@0.6666666666666666)
for shape in turn bend knight; do
  set=$work/$shape.glb
  common=(--frame-box "$(cat "$work/$shape.box")" --view 0,0 --size 240x200)
  "$mm" render "$set" --weights full=0.5 "${common[@]}" -o "$work/1.png" >/dev/null
  "$mm" render "$set" --weights full=0.5 "${inbetweens[@]}" "${common[@]}" -o "$work/2.png" >/dev/null
  "$mm" render "$set" --weights full=0.5 "${inbetweens[@]}" --inbetween-path smooth "${common[@]}" -o "$work/3.png" >/dev/null
  "$mm" render "$set" --weights full=0.5 --method rigid "${common[@]}" -o "$work/4.png" >/dev/null
  "$mm" render "$set" --weights half=1 "${common[@]}" -o "$work/5.png" >/dev/null
  ffmpeg -loglevel error -y -i "$work/1.png" -i "$work/2.png" -i "$work/3.png" -i "$work/4.png" -i "$work/5.png" \
    -filter_complex hstack=inputs=5 "docs/rotation_$shape.png"
  echo "wrote docs/rotation_$shape.png"
done
