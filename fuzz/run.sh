#!/usr/bin/env bash
# Builds the fuzz preset and runs every fuzzer for SECONDS each (default 60): the mesh readers
# (read_*), seeded with the matching files of Debian's assimp-testmodels, and the other parsers
# (parse_*: set files, settings, masks, CSV, landmarks, the viewer's blend request), seeded with
# fuzz/seeds. Exits non-zero when a fuzzer finds a crash, a leak, a timeout or an out-of-memory
# input; the inputs are kept in build/fuzz/artifacts/.
set -uo pipefail

seconds=${1:-60}
root=$(cd "$(dirname "$0")/.." && pwd)
models=${MM_FUZZ_SEEDS:-/usr/share/assimp/models}
build=$root/build/fuzz
artifacts=$build/artifacts
targets=(read_obj read_ply read_off read_stl read_wrl read_ase read_assimp
         parse_set_glb parse_settings parse_mask parse_csv parse_landmarks parse_http_blend)
# Optional: fuzz only some targets, e.g. `fuzz/run.sh 10 read_obj parse_csv`.
(($# > 1)) && targets=("${@:2}")

cd "$root"
cmake --preset fuzz >/dev/null || exit 2
cmake --build "$build" -j "$(nproc)" --target "${targets[@]/#/fuzz_}" || exit 2

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$artifacts"

seed_extensions() {
  case $1 in
    read_assimp) echo "3ds ase dae x ms3d ac lwo md2 md3 nff smd obj ply gltf glb fbx b3d cob q3o irrmesh xgl off stl" ;;
    read_*) echo "${1#read_}" ;;
    parse_set_glb) echo "glb gltf" ;;
    parse_settings) echo "xml json" ;;
    parse_mask) echo "mask" ;;
    parse_csv) echo "csv" ;;
    parse_landmarks | parse_http_blend) echo "json" ;;
  esac
}

failed=()
for t in "${targets[@]}"; do
  corpus=$work/$t
  mkdir -p "$corpus"
  for ext in $(seed_extensions "$t"); do
    # Small seeds only: libFuzzer mutates faster on short inputs.
    while IFS= read -r -d '' f; do
      cp "$f" "$corpus/$(printf '%s' "$f" | md5sum | cut -c1-16).$ext"
    done < <(find "$models" "$root/fuzz/seeds" -type f -iname "*.$ext" -size -256k -print0)
  done
  echo "== fuzz_$t: $(ls "$corpus" | wc -l) seeds, ${seconds}s"
  # Assimp (Debian's 5.2) leaks on some malformed files; that is not ours to fix.
  leaks=1
  [[ $t == read_assimp ]] && leaks=0
  if ! "$build/fuzz/fuzz_$t" "$corpus" -max_total_time="$seconds" -max_len=65536 -timeout=10 -detect_leaks=$leaks \
      -rss_limit_mb=2048 -malloc_limit_mb=1024 -artifact_prefix="$artifacts/$t-" -print_final_stats=1 \
      >"$work/$t.log" 2>&1; then
    failed+=("$t")
    grep -E "ERROR|SUMMARY|Test unit written" "$work/$t.log" | head -5
    # Whose bug: the innermost stack frame that is ours or Assimp's.
    where=$(grep -E "^ +#[0-9]+ " "$work/$t.log" | grep -m1 -oE "libassimp|mm::" || true)
    [[ $where == libassimp ]] && echo "   (the failing frame is inside libassimp, not multimorph)"
  fi
  grep -E "stat::number_of_executed_units|stat::peak_rss_mb" "$work/$t.log" | tr '\n' ' '
  echo
done

if ((${#failed[@]})); then
  echo "fuzzers with findings: ${failed[*]} (inputs in $artifacts)"
  exit 1
fi
echo "no findings"
