#!/usr/bin/env bash
# The Khronos glTF-Validator on every .gltf and .glb kine writes for the three controls:
# 0 errors and 0 warnings each. Usage: gltf_validator_test.sh KINE VALIDATOR_DIR
set -euo pipefail
kine=$1
validator=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
for control in fk ik fk6; do
  "$kine" learn --control "$control" --out "$work/$control" > /dev/null
  for format in gltf glb; do
    file="$work/$control/door.$format"
    "$kine" export "$work/$control/action.json" --format "$format" -o "$file" > /dev/null
    if ! node "$validator/validate.mjs" "$file"; then status=1; fi
  done
done
# A scene placed in a room (a start with a heading) with a second wall: the room's frame.
cat > "$work/room.json" <<'JSON'
{"format": "kine-scene", "version": 1, "start": {"position": [3, 0, -2], "heading_degrees": 90},
 "walls": [{"name": "hall", "distance": 1.9, "doorway": {"width": 1.0, "height": 2.1, "offset": 0.1}}],
 "obstacles": [{"name": "crate", "box": [0.4, 0.5, 0.4], "position": [3.2, 0.25, -1.1], "rotation_degrees": [0, 120, 0]}]}
JSON
"$kine" learn --scene "$work/room.json" --out "$work/room" > /dev/null
for format in gltf glb; do
  file="$work/room/room.$format"
  "$kine" export "$work/room/action.json" --format "$format" -o "$file" > /dev/null
  if ! node "$validator/validate.mjs" "$file"; then status=1; fi
done
# A door that swings toward the character, pulled open (its hinge track turns the other way).
"$kine" learn --scene "$(dirname "$0")/../../scenes/pull.json" --out "$work/pull" > /dev/null
for format in gltf glb; do
  file="$work/pull/pull.$format"
  "$kine" export "$work/pull/action.json" --format "$format" -o "$file" > /dev/null
  if ! node "$validator/validate.mjs" "$file"; then status=1; fi
done
exit $status
