#!/usr/bin/env bash
# Installs the built kine into a scratch prefix and builds and runs tests/consumer against it:
# the README's "Use kine from C++" program (which must be tests/consumer/main.cc, byte for
# byte), run on motion files that foreign tools wrote, its output checked against three.js
# (check_hips.mjs), and on bad input (exit 2, the file named).
# Usage: run.sh BUILD_DIR SOURCE_DIR [NODE]
set -euo pipefail
build=$1
src=$2
node=${3:-node}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
awk '/^## Use kine from C\+\+/ { s = 1 } s && /^```cpp$/ { c = 1; next } c && /^```$/ { exit } c' "$src/README.md" > "$work/readme.cc"
if ! diff -u "$src/tests/consumer/main.cc" "$work/readme.cc"; then
  echo "run.sh: the README's \"Use kine from C++\" program differs from tests/consumer/main.cc (above)"
  exit 1
fi
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
cmake -S "$src/tests/consumer" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; exit 1; }
cmake --build "$work/build" > "$work/build.log" 2>&1 || { cat "$work/build.log"; exit 1; }
program="$work/build/hips_at_frame_10"
foreign="$src/tests/data/foreign"
# Blender's BVH (metres) and Assimp's glTF of an FBX (centimetres: 0.01 m a unit).
for case in "walk_blender.bvh 1" "fbx_two_skins.glb 0.01"; do
  set -- $case
  line=$("$program" "$foreign/$1" 2> "$work/err")
  echo "$line"
  "$node" "$src/tests/consumer/check_hips.mjs" "$foreign/$1" "$2" "$line"
done
grep -q "fbx_two_skins.glb: units: cm, not glTF's metres" "$work/err" || { echo "run.sh: no units note for fbx_two_skins.glb:"; cat "$work/err"; exit 1; }
# Bad input: exit 2, the file and what was expected named.
printf 'HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0\n' > "$work/bad.bvh"
status=0
"$program" "$work/bad.bvh" 2> "$work/err" || status=$?
[ "$status" = 2 ] && grep -q "bad.bvh:[0-9]*:[0-9]*: expected" "$work/err" || { echo "run.sh: bad.bvh: exit $status:"; cat "$work/err"; exit 1; }
status=0
"$program" "$work/missing.glb" 2> "$work/err" || status=$?
[ "$status" = 2 ] && grep -q "missing.glb" "$work/err" || { echo "run.sh: missing.glb: exit $status:"; cat "$work/err"; exit 1; }
echo "run.sh: the README's program agrees with three.js; bad input is exit 2"
