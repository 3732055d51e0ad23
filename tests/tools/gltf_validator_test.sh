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
exit $status
