#!/usr/bin/env bash
# The Khronos glTF-Validator on the user's character before and after kine writes an action
# into it (retarget onto the GLB and the .gltf, each also into the other container, export --character): 0 errors, and no warning
# the character did not already have. Usage: gltf_character_validator_test.sh KINE VALIDATOR_DIR DATA_DIR
set -euo pipefail
kine=$1
validator=$2
data=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
counts() {  # prints "errors warnings" for a file
  node "$validator/validate.mjs" "$1" | head -1 | sed -E 's/.*: ([0-9]+) errors, ([0-9]+) warnings.*/\1 \2/'
}
check() {  # input output
  read -r in_errors in_warnings < <(counts "$1")
  read -r out_errors out_warnings < <(counts "$2")
  echo "$1: $in_errors errors, $in_warnings warnings -> $2: $out_errors errors, $out_warnings warnings"
  if [ "$out_errors" != 0 ] || [ "$out_warnings" -gt "$in_warnings" ]; then
    node "$validator/validate.mjs" "$2" || true
    status=1
  fi
}
"$kine" learn --out "$work/learned" > /dev/null
for ext in glb gltf; do
  character="$data/character/textured_character.$ext"
  "$kine" retarget "$work/learned/action.json" --to "$character" -o "$work/door.$ext" > /dev/null 2>&1
  check "$character" "$work/door.$ext"
  "$kine" retarget "$work/learned/action.json" --to "$character" -o "$work/idle.$ext" --replace Idle > /dev/null 2>&1
  check "$character" "$work/idle.$ext"
  other=$([ "$ext" = glb ] && echo gltf || echo glb)
  "$kine" retarget "$work/learned/action.json" --to "$character" -o "$work/cross_from_$ext.$other" > /dev/null 2>&1
  check "$character" "$work/cross_from_$ext.$other"
  "$kine" retarget "$work/learned/action.json" --to "$character" --contacts --with-scene -o "$work/scene.$ext" > /dev/null 2>&1
  check "$character" "$work/scene.$ext"
done
"$kine" learn --character "$data/character/textured_character.glb" --scene "$data/scenes/near_door.json" --out "$work/on_character" > /dev/null 2>&1
"$kine" export "$work/on_character/action.json" --character "$data/character/textured_character.glb" -o "$work/exported.glb" > /dev/null 2>&1
check "$data/character/textured_character.glb" "$work/exported.glb"
"$kine" export "$work/learned/action.json" --character "$data/character/textured_character.glb" --with-scene -o "$work/exported_scene.glb" > /dev/null 2>&1
check "$data/character/textured_character.glb" "$work/exported_scene.glb"
exit $status
