#!/usr/bin/env bash
# Writes every kind of glTF file multimorph exports into DIR, with the frames `animate` computes
# for the animated ones (the positions a client must reproduce):
#   static.glb and static.gltf (shapes -f glb|gltf), blend.glb (blend -o .glb), set.glb (compat),
#   partial.glb (a set whose targets move part of the base, written here), and anim_NAME.glb
#   with frames_NAME/ at 4 fps (t = 0, 0.25, ..., 2 s) for NAME in linear, step, cubic
#   (relative mode), average (key sums differ: resampled), average_cubic (equal sums:
#   CUBICSPLINE), sparse (partial.glb, cubic), inbetween, inbetween_cubic (letter_g an
#   in-between of the cylinder) and rigid (--method rigid, baked: one morph target per sample).
# Usage: make_files.sh MULTIMORPH DIR
set -euo pipefail
mm=$(realpath "$1") dir=$2
here=$(cd "$(dirname "$0")" && pwd)
[[ -x $mm ]] || { echo "make_files.sh: no multimorph binary at '$mm'" >&2; exit 1; }
rm -rf "$dir"
mkdir -p "$dir"
cd "$dir"
run() { "$mm" "$@" >>make_files.log 2>&1 || { cat make_files.log >&2; echo "make_files.sh: failed: multimorph $*" >&2; exit 1; }; }

run shapes cube cylinder letter_g -r 12 -o in
run shapes cube -r 8 -f glb -o static_dir
run shapes cube -r 8 -f gltf -o static_dir
mv static_dir/cube.glb static.glb
mv static_dir/cube.gltf static.gltf
run compat in/cube.obj in/letter_g.obj in/cylinder.obj -g octa:16 --no-measure -o set_dir
mv set_dir/set.glb set.glb
run blend set.glb --weights 0.2,0.3,0.5 -o blend.glb
node "$here/partial_set.mjs" in/cube.obj partial.glb

# Keys at 0, 0.5, 1 and 2 s; the sampled times 0.25, 0.75 and 1.5 s lie between keys.
cat >keys.xml <<'EOF'
<multimorph-animation version="1" objects="3" interpolation="linear" mode="relative" base="0">
  <key time="0" weights="1,0,0"/>
  <key time="0.5" point="0.2,0.1"/>
  <key time="1" weights="0,0.5,1"/>
  <key time="2" weights="0.3,-0.2,0.6"/>
</multimorph-animation>
EOF
# Every key sums to 1: average mode stays affine, so cubic is exported as CUBICSPLINE.
sed -e 's/"0,0.5,1"/"0,0.5,0.5"/' -e 's/"0.3,-0.2,0.6"/"0.3,0.1,0.6"/' keys.xml >keys_unit.xml

anim() {  # NAME SET KEYS OPTIONS...
  local name=$1 set=$2 keys=$3
  shift 3
  run animate "$set" --keys "$keys" "$@" --fps 4 -o "anim_$name.glb" --frames "frames_$name"
}
anim linear set.glb keys.xml --interpolation linear
anim step set.glb keys.xml --interpolation step
anim cubic set.glb keys.xml --interpolation cubic
anim average set.glb keys.xml --mode average
anim average_cubic set.glb keys_unit.xml --mode average --interpolation cubic
anim sparse partial.glb keys.xml --interpolation cubic
# In-betweens: letter_g is the cylinder's shape at weight 0.4, and the cylinder's weight goes 0 → 1 →
# 0.2, crossing 0.4 at 0.4 s and 1.75 s, between the sampled times: the track needs a key at each.
cat >keys_inbetween.xml <<'EOF'
<multimorph-animation version="1" objects="3" interpolation="linear" mode="relative" base="0">
  <key time="0" weights="1,0,0"/>
  <key time="1" weights="0,0,1"/>
  <key time="2" weights="0,0,0.2"/>
</multimorph-animation>
EOF
anim inbetween set.glb keys_inbetween.xml --inbetween letter_g=cylinder@0.4
anim inbetween_cubic set.glb keys_inbetween.xml --inbetween letter_g=cylinder@0.4 --interpolation cubic
# The rigid path, baked by default (within 0.1 % of the diagonal, exact at its samples, the keys
# among them). The default halves key intervals, so the keys move to 0.6 and 1.3 s to keep the
# sampled times 0.25, 0.75 and 1.5 s between samples.
sed -e 's/time="0.5"/time="0.6"/' -e 's/time="1"/time="1.3"/' keys.xml >keys_rigid.xml
anim rigid set.glb keys_rigid.xml --method rigid
grep -q "baked the rigid path: .* chosen to stay within 0.1 %" <(grep -B1 anim_rigid.glb make_files.log) || { echo "make_files.sh: the rigid animation was not baked" >&2; exit 1; }
grep -q "at in-betweens' weights" <(grep anim_inbetween.glb make_files.log) || { echo "make_files.sh: no key at the in-between" >&2; exit 1; }
grep -q 'resampled' <(grep anim_average.glb make_files.log) || { echo "make_files.sh: average mode was not resampled" >&2; exit 1; }
grep -q 'CUBICSPLINE' <(grep anim_average_cubic.glb make_files.log) || { echo "make_files.sh: average cubic is not CUBICSPLINE" >&2; exit 1; }
