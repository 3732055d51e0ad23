#!/usr/bin/env bash
# Write every output kine makes for every shipped scene and control into one folder, so that
# two builds can be compared file by file (a restructure must leave them byte-identical):
#
#   scripts/golden-outputs.sh build-before/kine /tmp/before
#   scripts/golden-outputs.sh build/kine /tmp/after
#   diff -r /tmp/before /tmp/after && echo identical
#
# Files that hold wall-clock times (curve.csv, the learn logs' timings, batch timings) are
# left out or have their times blanked; everything else is compared as written. Exit
# statuses are recorded in status.txt, so a command that starts failing shows too.
set -u
kine=$(realpath "$1")
out=$2
root=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$out" && mkdir -p "$out"
out=$(realpath "$out")
cd "$root"
status="$out/status.txt"

run() {  # run NAME CMD...: record the exit status and stdout (timings blanked)
  local name=$1; shift
  "$@" >"$out/$name.stdout" 2>"$out/$name.stderr"
  echo "$name $?" >>"$status"
  sed -i -E 's/[0-9]+(\.[0-9]+)? ?(s|ms|µs|MB|KB|files\/s)\b/T/g; s/"(elapsed|seconds|time|wall|heap|peak)[a-z_]*": [0-9.e+-]+/"\1": T/g' \
    "$out/$name.stdout" "$out/$name.stderr"
}

exports() {  # exports DIR ACTION: every format kine export and render write
  local d=$1 a=$2
  [ -f "$a" ] || return 0
  for f in bvh gltf glb ms; do run "$(basename "$d").export-$f" "$kine" export "$a" --format $f -o "$d/export.$f"; done
  run "$(basename "$d").export-bvh-cs-cm" "$kine" export "$a" --format bvh --names cs --units cm -o "$d/export-cs.bvh"
  run "$(basename "$d").render-png" "$kine" render "$a" -o "$d/strip.png" --frames 4 --size 800x300
  run "$(basename "$d").render-svg" "$kine" render "$a" -o "$d/strip.svg" --frames 4 --view side
  run "$(basename "$d").inspect" "$kine" inspect "$a" --verify
  run "$(basename "$d").inspect-json" "$kine" inspect "$a" --json
}

learn() {  # learn NAME ARGS...: learn into $out/NAME, then export it every way
  local name=$1; shift
  run "$name.learn" "$kine" learn "$@" --out "$out/$name"
  rm -f "$out/$name/curve.csv" "$out/$name/curve.svg"  # wall-clock times
  exports "$out/$name" "$out/$name/action.json"
}

for control in fk ik fk6; do
  learn "door-$control" --control $control
  for scene in furnished pull two_rooms; do
    learn "$scene-$control" --scene scenes/$scene.json --control $control
  done
  learn "grab-$control" --task grab --scene scenes/grab.json --control $control
done
learn door-fk-both --control fk --arm both
learn door-fk-variants --control fk --variants 3
learn mixamo-ik --control ik --character tests/data/foreign/mixamo_blender.glb
learn pull-fk6-long --scene scenes/pull.json --control fk6 --epochs 600000

# Retargeting onto foreign rigs, with and without contacts and the scene.
d="$out/retarget" && mkdir -p "$d"
a="$out/door-fk/action.json"
for rig in mixamo_blender rigify_blender fbx_two_skins facing_back_blender; do
  run "retarget.$rig" "$kine" retarget "$a" --to tests/data/foreign/$rig.glb -o "$d/$rig.glb" --contacts --with-scene
  run "retarget.$rig-json" "$kine" retarget "$a" --to tests/data/foreign/$rig.glb -o "$d/$rig-plain.glb" --json
done
run retarget.cmu "$kine" retarget "$a" --to tests/data/cmu_like.bvh -o "$d/cmu.bvh"
run retarget.grab "$kine" retarget "$out/grab-ik/action.json" --to tests/data/foreign/mixamo_blender.glb -o "$d/grab.glb" --contacts

# Version-1 action files: re-simulated on reading.
for v in fk ik grab; do
  mkdir -p "$out/v1-$v" && exports "$out/v1-$v" tests/data/action_v1/$v.action.json
done

# Conversions.
d="$out/convert" && mkdir -p "$d"
run convert.bvh-glb "$kine" convert tests/data/cmu_like.bvh -o "$d/cmu.glb"
run convert.bvh-mirror "$kine" convert tests/data/cmu_like.bvh -o "$d/cmu-mirror.bvh" --mirror
run convert.glb-bvh "$kine" convert tests/data/foreign/mixamo_blender.glb -o "$d/mixamo.bvh"
run convert.walk "$kine" convert tests/data/foreign/walk_blender.bvh -o "$d/walk.glb"

# A batch, its library and a crowd with scenes.
b="$out/batch" && mkdir -p "$b"
cp tests/data/batch/small.json "$b/manifest.json" && cp tests/data/cmu_like.bvh "$out/cmu_like.bvh"
run batch.plan "$kine" batch plan "$b/manifest.json" -o "$b/plan"
run batch.run "$kine" batch run "$b/plan" -j 2
run batch.merge "$kine" batch merge "$b/plan" -o "$b/library"
run crowd "$kine" crowd "$b/library" -n 6 -o "$b/crowd.glb" -o "$b/crowd.ms"
run crowd-gltf "$kine" crowd "$b/library" -n 4 -o "$b/crowd.gltf" --no-scene --layout line
find "$b/plan" -name 'result.json' -o -name '*.log' -o -name 'curve.*' | xargs rm -f
run view "$kine" view "$out/door-fk/action.json" -o "$out/view"

# What differs from run to run and is no output: the folder's own path (in messages, jobs.json
# and library.json), the lock files' process ids, the order in which parallel jobs finish and
# their throughput, and done.json's digests of the curves (which hold times).
find "$out" \( -name '*.lock' -o -name 'done.json' \) -delete
sort -o "$out/batch.run.stdout" "$out/batch.run.stdout"
sed -i -E "s/[0-9.]+ jobs per (minute|second)/T/g" "$out/batch.run.stdout"
grep -rlIF "$out" "$out" | xargs -r sed -i "s#$out#OUT#g"
echo "wrote $out ($(find "$out" -type f | wc -l) files)"
